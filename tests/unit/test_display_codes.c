/*
 * test_display_codes.c - render/display_codes.c: the tables give the
 * per-pixel path's 8-bit code (display_transform(), then rint(255 v))
 * for every float of a dense sweep, with no tolerance: a difference of one
 * code anywhere fails.  The sweep: every 257th float bit pattern from 0 to
 * 64 (4 million values, every octave from 2^-126 up), every float within
 * 2048 ulps of each of the 3 x 255 steps (where a table built from the
 * wrong side of a step, or a bin one off, would differ), and NaN, the
 * infinities, negatives and denormals.  Whole frames with partial
 * coverage come out bit for bit as the per-pixel path makes them, for one
 * thread or two; a view that mixes channels or falls as its input rises
 * is left to the per-pixel path.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/color.h"
#include "render/display.h"
#include "color_fixture.h"
#include "presets.h"
#include "scratch.h"
#include "test.h"

static struct color_config *cfg;

static int setup(void)
{
	if (!cfg) {
		presets_find("ocio/config.ocio");
		cfg = fixture_color_config();
	}
	return cfg ? 0 : -1;
}

static float from_bits(uint32_t b)
{
	float f;

	memcpy(&f, &b, sizeof(f));
	return f;
}

static uint32_t to_bits(float f)
{
	uint32_t b;

	memcpy(&b, &f, sizeof(b));
	return b;
}

/*
 * Values v[0 .. n) through both paths, in batches, channel c of pixel i
 * holding value i + c n / 3 (so every channel sees every value); returns
 * the number of disagreements and the largest difference in codes, and
 * counts the values the tables leave to the per-pixel path (a ragged step).
 */
static size_t compare(const struct display *d, const float *v, size_t n, int *max_diff,
		      size_t *unanswered)
{
	enum { BATCH = 65536 };
	static float rgb[3 * BATCH];
	struct error err = ERROR_INIT;
	size_t start, i, bad = 0;
	int c;

	for (start = 0; start < n; start += BATCH) {
		size_t m = n - start < BATCH ? n - start : BATCH;

		for (i = 0; i < m; i++)
			for (c = 0; c < 3; c++)
				rgb[3 * i + c] = v[start + (i + c * m / 3) % m];
		if (display_transform(d, rgb, m, &err)) {
			CHECK(!"display_transform failed");
			return n;
		}
		for (i = 0; i < m; i++)
			for (c = 0; c < 3; c++) {
				int want = (int)rintf(rgb[3 * i + c] * 255.0f);
				int got = display_codes_of(&d->codes, c, v[start + (i + c * m / 3) % m]);

				if (got < 0) {
					(*unanswered)++;
				} else if (got != want) {
					bad++;
					if (abs(got - want) > *max_diff)
						*max_diff = abs(got - want);
				}
			}
	}
	return bad;
}

/* The sweep of the file's comment for one display; prints what it found. */
static void sweep(const struct display *d, const char *what)
{
	static const float special[] = { NAN, -NAN, INFINITY, -INFINITY, -1.0f, -0.0f, 0.0f, 1e-45f,
					 1e-40f, FLT_MIN, 3e38f, 1.0f };
	const uint32_t stride = 257, top = to_bits(64.0f), near = 2048;
	size_t n = 0, cap = top / stride + 2 + 3 * 255 * 2 * near + sizeof(special) / sizeof(special[0]), bad;
	size_t unanswered = 0;
	float *v = malloc(cap * sizeof(float));
	uint32_t b;
	int k, c, j, max_diff = 0;

	CHECK(v != NULL);
	if (!v)
		return;
	for (b = 0; b <= top; b += stride)
		v[n++] = from_bits(b);
	for (c = 0; c < 3; c++)
		for (k = d->codes.low[c] + 1; k <= d->codes.high[c]; k++)
			for (j = -(int)near; j < (int)near; j++) {
				int64_t t = (int64_t)to_bits(d->codes.first[c][k]) + j;

				v[n++] = from_bits((uint32_t)(t < 0 ? 0 : t));
			}
	for (k = 0; k < (int)(sizeof(special) / sizeof(special[0])); k++)
		v[n++] = special[k];
	bad = compare(d, v, n, &max_diff, &unanswered);
	printf("display codes, %s: %zu values x 3 channels, %zu differ (max %d codes), %zu on a ragged "
	       "step left to the per-pixel path\n", what, n, bad, max_diff, unanswered);
	CHECK(bad == 0);
	/* the ragged parts are an ulp or two of a few steps: a tiny share even of this step-heavy sweep */
	CHECK(unanswered < n / 1000);
	free(v);
}

/* The bundled sRGB / Standard and Raw views at several exposures: tabulated, and exact. */
static void test_sweep(void)
{
	static const float evs[] = { 0.0f, -2.5f, 3.0f };
	struct error err = ERROR_INIT;
	struct display d;
	char what[64];
	int i;

	if (setup())
		CHECK(!"no bundled colour config");
	for (i = 0; cfg && i < 3; i++) {
		CHECK_OK(display_init(&d, cfg, NULL, "sRGB", "Standard", evs[i], &err), &err);
		CHECK(d.codes.exact == 1);
		/* the curve's 0 shows black, its white white */
		CHECK(d.codes.low[0] == 0 && d.codes.high[1] == 255);
		snprintf(what, sizeof(what), "sRGB / Standard, %+.1f EV", (double)evs[i]);
		if (d.codes.exact)
			sweep(&d, what);
	}
	if (cfg) {
		CHECK_OK(display_init(&d, cfg, NULL, "sRGB", "Raw", 0.0f, &err), &err);
		CHECK(d.codes.exact == 1);
		if (d.codes.exact)
			sweep(&d, "sRGB / Raw, +0.0 EV");
		/* an exposure that moves white to 2^-20: the bins still cover the steps */
		CHECK_OK(display_init(&d, cfg, NULL, NULL, NULL, 25.0f, &err), &err);
		CHECK(d.codes.exact == 1 && d.codes.first[0][255] < 1e-6f);
		if (d.codes.exact)
			sweep(&d, "sRGB / Standard, +25.0 EV");
	}
}

/*
 * A frame of every kind of pixel (deterministic pseudo-random values from
 * 2^-14 to 2^6, NaN, Inf, negatives; coverage 1, 0, partial, NaN),
 * displayed through the tables and through the per-pixel path (the same
 * display with exact cleared): the same floats, on one thread and on two.
 */
static void test_frames(void)
{
	const int w = 512, h = 64;
	struct error err = ERROR_INIT;
	struct display d, per_pixel;
	struct image in = { 0 }, a = { 0 }, b = { 0 }, c = { 0 };
	uint32_t state = 12345u;
	int x, y, k;

	if (setup())
		CHECK(!"no bundled colour config");
	if (!cfg)
		return;
	CHECK_OK(display_init(&d, cfg, NULL, NULL, NULL, 0.5f, &err), &err);
	per_pixel = d;
	per_pixel.codes.exact = 0;
	CHECK_OK(image_alloc(&in, w, h, 4, &err), &err);
	for (y = 0; in.data && y < h; y++)
		for (x = 0; x < w; x++) {
			float *p = image_at(&in, x, y), cov;
			int kind;

			state = state * 1664525u + 1013904223u;	/* Numerical Recipes' LCG */
			kind = (int)(state >> 28);
			cov = kind < 10 ? 1.0f : kind < 13 ? 0.0f : kind < 15 ? (float)(state & 1023) / 1024.0f : NAN;
			for (k = 0; k < 3; k++) {
				state = state * 1664525u + 1013904223u;
				p[k] = exp2f(-14.0f + 20.0f * (float)(state >> 8) / 16777216.0f) * (cov == cov ? cov : 1.0f);
			}
			if ((state & 63) == 0)
				p[state >> 6 & 1] = (state & 128) ? NAN : (state & 256) ? INFINITY : -1.0f;
			p[3] = cov;
		}
	CHECK_OK(image_alloc(&a, w, h, 3, &err), &err);
	CHECK_OK(image_alloc(&b, w, h, 3, &err), &err);
	CHECK_OK(image_alloc(&c, w, h, 3, &err), &err);
	CHECK_OK(display_apply_into(&d, &in, &a, 0, 0, 1, &err), &err);
	CHECK_OK(display_apply_into(&d, &in, &b, 0, 0, 2, &err), &err);
	CHECK_OK(display_apply_into(&per_pixel, &in, &c, 0, 0, 2, &err), &err);
	CHECK(a.data && b.data && c.data);
	if (a.data && b.data && c.data) {
		size_t bytes = sizeof(float) * 3 * (size_t)w * (size_t)h;

		CHECK(memcmp(a.data, b.data, bytes) == 0);
		CHECK(memcmp(a.data, c.data, bytes) == 0);
	}
	image_release(&in);
	image_release(&a);
	image_release(&b);
	image_release(&c);
}

/* Into a bigger image: only the frame's rectangle changes; one that does not fit is refused. */
static void test_into(void)
{
	struct error err = ERROR_INIT;
	struct display d;
	struct image in = { 0 }, out = { 0 }, alone = { 0 };
	int x, y, same = 1, kept = 1;

	if (setup())
		CHECK(!"no bundled colour config");
	if (!cfg)
		return;
	CHECK_OK(display_init(&d, cfg, NULL, NULL, NULL, 0.0f, &err), &err);
	CHECK_OK(image_alloc(&in, 7, 5, 3, &err), &err);
	CHECK_OK(image_alloc(&out, 20, 10, 3, &err), &err);
	for (x = 0; in.data && x < 7 * 5 * 3; x++)
		in.data[x] = 0.05f * (float)x;
	for (x = 0; out.data && x < 20 * 10 * 3; x++)
		out.data[x] = -1.0f;
	CHECK_OK(display_apply_into(&d, &in, &out, 11, 4, 2, &err), &err);
	CHECK_OK(display_apply(&d, &in, &alone, &err), &err);
	for (y = 0; out.data && alone.data && y < 10; y++)
		for (x = 0; x < 20; x++) {
			int inside = x >= 11 && x < 18 && y >= 4 && y < 9;

			if (inside)
				same &= !memcmp(image_at(&out, x, y), image_at(&alone, x - 11, y - 4), 3 * sizeof(float));
			else
				kept &= image_at(&out, x, y)[0] == -1.0f;
		}
	CHECK(same && kept);
	CHECK(display_apply_into(&d, &in, &out, 14, 4, 1, &err) == -1 && strstr(err.msg, "does not fit"));
	image_release(&in);
	image_release(&out);
	image_release(&alone);
}

/*
 * Views the tables cannot hold: one that mixes channels (a matrix) and
 * one that falls as its input rises (1 - x per channel): exact stays 0,
 * and the display is still the per-pixel path's.
 */
static void test_fallback(void)
{
	static const char *const config =
		"ocio_profile_version: 2.1\n"
		"roles: {scene_linear: linear, default: raw, data: raw}\n"
		"displays:\n"
		"  sRGB:\n"
		"    - !<View> {name: Mixed, colorspace: mixed}\n"
		"    - !<View> {name: Inverted, colorspace: inverted}\n"
		"colorspaces:\n"
		"  - !<ColorSpace> {name: linear, isdata: false}\n"
		"  - !<ColorSpace> {name: raw, isdata: true}\n"
		"  - !<ColorSpace>\n"
		"    name: mixed\n"
		"    from_scene_reference: !<MatrixTransform> {matrix: [0.8, 0.2, 0, 0, 0.1, 0.8, 0.1, 0, "
		"0, 0.2, 0.8, 0, 0, 0, 0, 1]}\n"
		"  - !<ColorSpace>\n"
		"    name: inverted\n"
		"    from_scene_reference: !<MatrixTransform> {matrix: [-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, -1, 0, "
		"0, 0, 0, 1], offset: [1, 1, 1, 0]}\n";
	static const char *const views[2] = { "Mixed", "Inverted" };
	struct error err = ERROR_INIT;
	struct color_config *studio;
	struct display d;
	struct image in = { 0 }, out = { 0 };
	float want[3];
	int i;

	if (setup())
		CHECK(!"no bundled colour config");
	scratch_open("lt_display_codes");
	studio = color_config_load(scratch_file("studio.ocio", config), &err);
	CHECK(studio != NULL);
	for (i = 0; studio && i < 2; i++) {
		CHECK_OK(display_init(&d, studio, NULL, "sRGB", views[i], 0.0f, &err), &err);
		CHECK(d.codes.exact == 0);
		CHECK_OK(image_alloc(&in, 1, 1, 3, &err), &err);
		in.data[0] = 0.1f;
		in.data[1] = 0.5f;
		in.data[2] = 2.0f;
		memcpy(want, in.data, sizeof(want));
		CHECK_OK(display_transform(&d, want, 1, &err), &err);
		CHECK_OK(display_apply(&d, &in, &out, &err), &err);
		CHECK(out.data && out.data[0] == rintf(want[0] * 255.0f) / 255.0f &&
		      out.data[2] == rintf(want[2] * 255.0f) / 255.0f);
		/* the matrix mixes: red's code is not red's alone */
		if (i == 0)
			CHECK(fabsf(want[0] - 0.1f) > 0.01f);
		image_release(&in);
		image_release(&out);
	}
	color_config_free(studio);
	scratch_close();
}

static void test_cleanup(void)
{
	color_config_free(cfg);
	cfg = NULL;
}

TEST_MAIN("display_codes", T(test_sweep), T(test_frames), T(test_into), T(test_fallback),
	  T(test_cleanup))
