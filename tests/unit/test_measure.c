/*
 * test_measure.c - the check measurements on synthetic maps whose answer is
 * known: white noise band-limited by resampling (effective resolution 1/k),
 * contrast and offset changes (no effect), masks (texels outside never
 * count), JPEG-like 8x8 block quantisation (no false detail), and
 * albedo * AO^k (the slope k comes back).  Real maps: test_measure_real.c.
 */
#include <math.h>
#include <omp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "check/measure.h"
#include "core/resample.h"
#include "core/sampling.h"
#include "measure_fixtures.h"
#include "test.h"

#define PI 3.14159265358979323846

/* Uniform [0, 1) from a counter: the same map on every run. */
static double unit_hash(uint32_t seed, uint32_t i)
{
	return (hash_combine(seed, i) >> 8) * (1.0 / 16777216.0);
}

static float *white_noise(int w, int h, uint32_t seed)
{
	float *p = malloc((size_t)w * h * sizeof(float));
	size_t i;

	for (i = 0; i < (size_t)w * h; i++)
		p[i] = (float)unit_hash(seed, (uint32_t)i);
	return p;
}

/* Band-limited copy: down by k and back up (measure_fixtures.h). */
static float *band_limited(const float *src, int w, int h, int k)
{
	float *out = malloc((size_t)w * h * sizeof(float));

	band_limit(src, out, w, h, k);
	return out;
}

static float *blurred(const float *src, int w, int h, double sigma)
{
	float *out = malloc((size_t)w * h * sizeof(float));

	gaussian_blur(src, out, w, h, sigma);
	return out;
}

/*
 * A "natural" texture: white noise shaped to a 1/f^2 power spectrum by
 * summing octaves (octave i uses seed + i: keep seeds of unrelated textures
 * far apart).
 */
static float *pink_texture(int w, int h, uint32_t seed)
{
	float *out = calloc((size_t)w * h, sizeof(float));
	int octave;

	for (octave = 0; (1 << octave) <= w / 8; octave++) {
		int f = 1 << octave, sw = w / f, sh = h / f;
		float *n = white_noise(sw, sh, seed + (uint32_t)octave);
		float *up = malloc((size_t)w * h * sizeof(float));
		struct error err = ERROR_INIT;
		size_t i;

		/* each octave's noise, interpolated up: equal energy per octave */
		CHECK_OK(resample_plane(n, sw, sh, up, w, h, RESAMPLE_LANCZOS3, &err), &err);
		for (i = 0; i < (size_t)w * h; i++)
			out[i] += up[i];
		free(n);
		free(up);
	}
	return out;
}

static double er_of(const float *p, int w, int h, const uint8_t *mask)
{
	struct sharpness_result r;
	struct error err = ERROR_INIT;

	if (measure_sharpness(p, w, h, mask, &r, &err)) {
		fprintf(stderr, "measure_sharpness: %s\n", err.msg);
		test_failures_in_case++;
		return NAN;
	}
	CHECK(isfinite(r.effective_resolution));
	return r.effective_resolution;
}

/* -- effective resolution ---------------------------------------------- */

static void white_noise_reads_its_band_limit(void)
{
	int w = 512, h = 512;
	float *n = white_noise(w, h, 1), *d2 = band_limited(n, w, h, 2), *d4 = band_limited(n, w, h, 4);

	CHECK_NEAR(er_of(n, w, h, NULL), 1.0, 0.02);
	CHECK_NEAR(er_of(d2, w, h, NULL), 0.5, 0.05);
	CHECK_NEAR(er_of(d4, w, h, NULL), 0.25, 0.03);
	free(n);
	free(d2);
	free(d4);
}

static void natural_texture_reads_its_band_limit(void)
{
	int w = 512, h = 512;
	float *t = pink_texture(w, h, 7), *d2 = band_limited(t, w, h, 2), *d4 = band_limited(t, w, h, 4);
	float *g1 = blurred(t, w, h, 1.0);

	CHECK(er_of(t, w, h, NULL) > 0.9);
	CHECK_NEAR(er_of(d2, w, h, NULL), 0.5, 0.125);
	CHECK_NEAR(er_of(d4, w, h, NULL), 0.25, 0.0625);
	CHECK(er_of(g1, w, h, NULL) < 0.5);
	free(t);
	free(d2);
	free(d4);
	free(g1);
}

static void contrast_and_offset_do_not_matter(void)
{
	int w = 256, h = 256;
	float *t = pink_texture(w, h, 3), *d = band_limited(t, w, h, 2);
	float *s = malloc((size_t)w * h * sizeof(float));
	double base = er_of(d, w, h, NULL);
	size_t i;

	for (i = 0; i < (size_t)w * h; i++)
		s[i] = 0.02f * d[i] + 0.6f;	/* a pale, low-contrast copy */
	CHECK_NEAR(er_of(s, w, h, NULL), base, 1e-3);
	for (i = 0; i < (size_t)w * h; i++)
		s[i] = 40.0f * d[i];
	CHECK_NEAR(er_of(s, w, h, NULL), base, 1e-3);
	free(t);
	free(d);
	free(s);
}

static void flat_and_bad_maps_fail(void)
{
	int w = 128, h = 128;
	float *c = malloc((size_t)w * h * sizeof(float));
	struct sharpness_result r;
	struct error err = ERROR_INIT;
	size_t i;

	for (i = 0; i < (size_t)w * h; i++)
		c[i] = 0.37f;
	CHECK(measure_sharpness(c, w, h, NULL, &r, &err) == -1);
	CHECK(err.code == ERR_FORMAT && strstr(err.msg, "flat"));
	CHECK(r.effective_resolution == 0.0);

	error_clear(&err);
	c[77] = NAN;
	CHECK(measure_sharpness(c, w, h, NULL, &r, &err) == -1);
	CHECK(err.code == ERR_FORMAT && strstr(err.msg, "NaN"));

	error_clear(&err);
	CHECK(measure_sharpness(c, 32, 32, NULL, &r, &err) == -1);
	CHECK(err.code == ERR_FORMAT && strstr(err.msg, "32x32"));

	error_clear(&err);
	CHECK(measure_sharpness(NULL, w, h, NULL, &r, &err) == -1);
	CHECK(err.code == ERR_INVALID);
	free(c);
}

/*
 * Left half sharp noise, right half blurred: with a mask over either half
 * the estimate is that half's, and the gutter between never reads as an edge.
 */
static void mask_decides_which_texels_count(void)
{
	int w = 512, h = 256, x, y;
	float *sharp = white_noise(w, h, 11), *soft = band_limited(sharp, w, h, 4);
	float *mix = malloc((size_t)w * h * sizeof(float));
	uint8_t *left = calloc((size_t)w * h, 1), *right = calloc((size_t)w * h, 1);

	for (y = 0; y < h; y++)
		for (x = 0; x < w; x++) {
			size_t i = (size_t)y * w + x;

			mix[i] = x < w / 2 ? sharp[i] : 10.0f * soft[i];
			/* islands end 8 texels short of the seam */
			left[i] = x < w / 2 - 8;
			right[i] = x >= w / 2 + 8;
		}
	CHECK(er_of(mix, w, h, left) > 0.95);
	CHECK_NEAR(er_of(mix, w, h, right), 0.25, 0.04);
	/* a flat island on a noisy background: flat, whatever is outside */
	for (y = 0; y < h; y++)
		for (x = 0; x < w; x++)
			if (right[(size_t)y * w + x])
				mix[(size_t)y * w + x] = 0.5f;
	{
		struct sharpness_result r;
		struct error err = ERROR_INIT;

		CHECK(measure_sharpness(mix, w, h, right, &r, &err) == -1 && strstr(err.msg, "flat"));
	}
	free(sharp);
	free(soft);
	free(mix);
	free(left);
	free(right);
}

/*
 * 8x8 DCT quantisation with the JPEG luminance table (ITU-T T.81 Annex K,
 * Table K.1) scaled as libjpeg does for quality q; coefficients rounded to
 * multiples of their step, as a baseline JPEG stores them.
 */
static void jpeg_like(float *p, int w, int h, int quality)
{
	static const int k1[64] = {
		16, 11, 10, 16, 24, 40, 51, 61, 12, 12, 14, 19, 26, 58, 60, 55,
		14, 13, 16, 24, 40, 57, 69, 56, 14, 17, 22, 29, 51, 87, 80, 62,
		18, 22, 37, 56, 68, 109, 103, 77, 24, 35, 55, 64, 81, 104, 113, 92,
		49, 64, 78, 87, 103, 121, 120, 101, 72, 92, 95, 98, 112, 100, 103, 99
	};
	double c[8][8], scale = quality < 50 ? 5000.0 / quality : 200.0 - 2.0 * quality;
	int u, v, x, y, bx, by;

	dct8_basis(c);
	for (by = 0; by + 8 <= h; by += 8)
		for (bx = 0; bx + 8 <= w; bx += 8) {
			double blk[8][8], coef[8][8];

			for (y = 0; y < 8; y++)
				for (x = 0; x < 8; x++)
					blk[y][x] = 255.0 * p[(size_t)(by + y) * w + bx + x] - 128.0;
			dct8_forward(c, blk, coef);
			for (v = 0; v < 8; v++)
				for (u = 0; u < 8; u++) {
					double step = floor((k1[v * 8 + u] * scale + 50) / 100);

					step = step < 1 ? 1 : step;
					coef[v][u] = step * floor(coef[v][u] / step + 0.5);
				}
			dct8_inverse(c, coef, blk);
			for (y = 0; y < 8; y++)
				for (x = 0; x < 8; x++)
					p[(size_t)(by + y) * w + bx + x] = (float)((blk[y][x] + 128.0) / 255.0);
		}
}

static void jpeg_blocks_are_not_detail(void)
{
	int w = 256, h = 256;
	float *t = pink_texture(w, h, 5), *d4;
	struct sharpness_result r;
	struct error err = ERROR_INIT;
	double clean;
	size_t i;

	for (i = 0; i < (size_t)w * h; i++)
		t[i] = 0.5f + 0.05f * (t[i] - 2.5f);
	d4 = band_limited(t, w, h, 4);
	clean = er_of(d4, w, h, NULL);
	jpeg_like(d4, w, h, 10);
	CHECK_OK(measure_sharpness(d4, w, h, NULL, &r, &err), &err);
	CHECK(r.blockiness > 3.0);	/* the blocks are there ... */
	CHECK_NEAR(r.effective_resolution, clean, 0.05);	/* ... and do not read as detail */
	free(t);
	free(d4);
}

static void deterministic(void)
{
	int w = 256, h = 192;
	float *t = pink_texture(w, h, 9);
	struct sharpness_result a, b;
	struct error err = ERROR_INIT;

	CHECK_OK(measure_sharpness(t, w, h, NULL, &a, &err), &err);
	CHECK_OK(measure_sharpness(t, w, h, NULL, &b, &err), &err);
	CHECK(memcmp(&a, &b, sizeof(a)) == 0);
	CHECK(a.nbands >= 3 && a.nbands <= 8);
	free(t);
}

/* Odd sizes and awkward masks: finite answers in range, or a clear refusal. */
static void odd_sizes_and_thin_masks(void)
{
	int w = 203, h = 131, x, y;
	float *t = white_noise(w, h, 23), *xyz = malloc((size_t)w * h * 3 * sizeof(float));
	uint8_t *mask = malloc((size_t)w * h);
	struct sharpness_result r;
	struct error err = ERROR_INIT;
	size_t i;

	for (y = 0; y < h; y++)
		for (x = 0; x < w; x++)
			mask[(size_t)y * w + x] = (x * x + y * y) % 7 != 0 || x > 150;
	CHECK_OK(measure_sharpness(t, w, h, mask, &r, &err), &err);
	CHECK(r.effective_resolution >= 0.25 && r.effective_resolution <= 1.0);
	for (i = 0; i < (size_t)w * h; i++) {
		xyz[3 * i] = 0.3f * (t[i] - 0.5f);
		xyz[3 * i + 1] = 0.1f;
		xyz[3 * i + 2] = 0.95f;
	}
	CHECK_OK(measure_normal_sharpness(xyz, w, h, mask, &r, &err), &err);
	CHECK(r.effective_resolution >= 0.25 && r.effective_resolution <= 1.0);
	/* a mask of thin stripes leaves nothing at quarter resolution */
	for (y = 0; y < h; y++)
		for (x = 0; x < w; x++)
			mask[(size_t)y * w + x] = x % 6 < 3;
	CHECK(measure_sharpness(t, w, h, mask, &r, &err) == -1);
	CHECK(err.code == ERR_FORMAT && strstr(err.msg, "too small"));
	error_clear(&err);
	memset(mask, 0, (size_t)w * h);
	CHECK(measure_sharpness(t, w, h, mask, &r, &err) == -1 && strstr(err.msg, "no texel"));
	free(t);
	free(xyz);
	free(mask);
}

/* Big enough (2^21 texels) for the passes to run threaded: 1 and 2 threads agree to the bit. */
static void thread_count_does_not_matter(void)
{
	int w = 2048, h = 1024, x, y;
	float *t = white_noise(w, h, 17);
	uint8_t *mask = malloc((size_t)w * h);
	struct sharpness_result one, two;
	struct error err = ERROR_INIT;

	for (y = 0; y < h; y++)
		for (x = 0; x < w; x++)
			mask[(size_t)y * w + x] = (x / 300 + y / 200) % 3 != 0;
	omp_set_num_threads(1);
	CHECK_OK(measure_sharpness(t, w, h, mask, &one, &err), &err);
	omp_set_num_threads(2);
	CHECK_OK(measure_sharpness(t, w, h, mask, &two, &err), &err);
	CHECK(memcmp(&one, &two, sizeof(one)) == 0);
	free(t);
	free(mask);
}

/* -- normal maps ------------------------------------------------------- */

/* Normals of the height field 'height' (texel units) scaled by 'gain'. */
static float *normals_of(const float *height, int w, int h, double gain)
{
	float *xyz = malloc((size_t)w * h * 3 * sizeof(float));
	int x, y;

	for (y = 0; y < h; y++)
		for (x = 0; x < w; x++) {
			int x0 = x > 0 ? x - 1 : x, x1 = x + 1 < w ? x + 1 : x;
			int y0 = y > 0 ? y - 1 : y, y1 = y + 1 < h ? y + 1 : y;
			double dx = gain * (height[(size_t)y * w + x1] - height[(size_t)y * w + x0]) / (x1 - x0);
			double dy = gain * (height[(size_t)y1 * w + x] - height[(size_t)y0 * w + x]) / (y1 - y0);
			double len = sqrt(dx * dx + dy * dy + 1.0);
			float *n = xyz + 3 * ((size_t)y * w + x);

			n[0] = (float)(-dx / len);
			n[1] = (float)(-dy / len);
			n[2] = (float)(1.0 / len);
		}
	return xyz;
}

static void normal_detail_goes_with_blur(void)
{
	int w = 256, h = 256;
	float *t = pink_texture(w, h, 21), *b = blurred(t, w, h, 1.0);
	float *n = normals_of(t, w, h, 0.1), *nb = normals_of(b, w, h, 0.1), *flat;
	struct sharpness_result rs, rb;
	struct error err = ERROR_INIT;
	double s, sb, sflat;
	size_t i;

	CHECK_OK(measure_normal_detail(n, w, h, NULL, &s, &err), &err);
	CHECK_OK(measure_normal_detail(nb, w, h, NULL, &sb, &err), &err);
	CHECK(s > 0.01 && s < 1.0);
	CHECK(sb < 0.2 * s);
	CHECK_OK(measure_normal_sharpness(n, w, h, NULL, &rs, &err), &err);
	CHECK_OK(measure_normal_sharpness(nb, w, h, NULL, &rb, &err), &err);
	CHECK(rs.effective_resolution > 0.8);
	CHECK(rb.effective_resolution < 0.6);	/* the face-map threshold flags it */
	CHECK_NEAR(sqrt(rs.band_energy[0]), s, 1e-9 + 1e-6 * s);

	/* a flat normal map has no detail (and no sharpness to measure) */
	flat = calloc((size_t)w * h * 3, sizeof(float));
	for (i = 0; i < (size_t)w * h; i++)
		flat[3 * i + 2] = 1.0f;
	CHECK_OK(measure_normal_detail(flat, w, h, NULL, &sflat, &err), &err);
	CHECK(sflat == 0.0);
	CHECK(measure_normal_sharpness(flat, w, h, NULL, &rs, &err) == -1 && strstr(err.msg, "flat"));
	free(t);
	free(b);
	free(n);
	free(nb);
	free(flat);
}

/* -- baked AO ---------------------------------------------------------- */

/*
 * A synthetic AO: a smooth field in [0.15, 1], and an albedo that varies
 * texel by texel independently of it (white noise: a smooth albedo would
 * correlate with a smooth AO by chance over so few independent patches).
 */
static void synthetic_pair(int w, int h, float **albedo, float **ao)
{
	float *a = white_noise(w, h, 31), *o = pink_texture(w, h, 1031), *ob;
	float lo = 1e9f, hi = -1e9f;
	size_t i, n = (size_t)w * h;

	ob = blurred(o, w, h, 3.0);
	for (i = 0; i < n; i++) {
		lo = ob[i] < lo ? ob[i] : lo;
		hi = ob[i] > hi ? ob[i] : hi;
	}
	for (i = 0; i < n; i++) {
		double t = (ob[i] - lo) / (hi - lo);

		ob[i] = (float)(0.15 + 0.85 * sqrt(t));
		a[i] = (float)(0.3 * exp(0.5 * (a[i] - 0.5)));
	}
	free(o);
	*albedo = a;
	*ao = ob;
}

static void baked_ao_slope_comes_back(void)
{
	static const double ks[] = { 0.0, 0.3, 0.7, 1.0 };
	int w = 256, h = 256, j;
	float *albedo, *ao, *d = malloc((size_t)256 * 256 * sizeof(float));
	size_t i;

	synthetic_pair(w, h, &albedo, &ao);
	for (j = 0; j < 4; j++) {
		struct baked_ao_result r;
		struct error err = ERROR_INIT;

		for (i = 0; i < (size_t)w * h; i++)
			d[i] = albedo[i] * powf(ao[i], (float)ks[j]);
		CHECK_OK(measure_baked_ao(d, ao, w, h, NULL, &r, &err), &err);
		CHECK_NEAR(r.k, ks[j], 0.02);
		CHECK(r.k_low <= r.k && r.k <= r.k_high);
		CHECK(r.k_high - r.k_low < 0.2);
		CHECK(isfinite(r.r) && fabs(r.r) <= 1.0);
		if (ks[j] >= 0.7)
			CHECK(r.r > 0.5);
		CHECK(r.texels > 10000);
	}
	free(albedo);
	free(ao);
	free(d);
}

static void baked_ao_mask_and_outliers(void)
{
	int w = 256, h = 256, x, y;
	float *albedo, *ao, *d = malloc((size_t)256 * 256 * sizeof(float));
	uint8_t *mask = malloc((size_t)256 * 256);
	struct baked_ao_result r;
	struct error err = ERROR_INIT;

	synthetic_pair(w, h, &albedo, &ao);
	for (y = 0; y < h; y++)
		for (x = 0; x < w; x++) {
			size_t i = (size_t)y * w + x;

			mask[i] = x < w / 2;
			/* inside: clean; outside: AO cubed in, which must not count */
			d[i] = mask[i] ? albedo[i] : albedo[i] * powf(ao[i], 3.0f);
			/* a few inside texels are decals far off the trend (robustness) */
			if (mask[i] && (x * 7 + y * 13) % 97 == 0)
				d[i] = 0.95f;
		}
	CHECK_OK(measure_baked_ao(d, ao, w, h, mask, &r, &err), &err);
	CHECK_NEAR(r.k, 0.0, 0.03);
	CHECK(r.texels <= (size_t)(w / 2) * h);
	free(albedo);
	free(ao);
	free(d);
	free(mask);
}

static void baked_ao_refuses_what_it_cannot_measure(void)
{
	int w = 64, h = 64;
	float *d = malloc((size_t)w * h * sizeof(float)), *ao = malloc((size_t)w * h * sizeof(float));
	uint8_t *mask = calloc((size_t)w * h, 1);
	struct baked_ao_result r;
	struct error err = ERROR_INIT;
	size_t i;

	for (i = 0; i < (size_t)w * h; i++) {
		d[i] = (float)(0.2 + 0.5 * unit_hash(3, (uint32_t)i));
		ao[i] = 1.0f;
	}
	/* AO all 1: nothing to regress on */
	CHECK(measure_baked_ao(d, ao, w, h, NULL, &r, &err) == -1);
	CHECK(err.code == ERR_FORMAT && strstr(err.msg, "AO"));
	/* a mask of 10 texels */
	for (i = 0; i < (size_t)w * h; i++)
		ao[i] = (float)(0.2 + 0.8 * unit_hash(4, (uint32_t)i));
	for (i = 0; i < 10; i++)
		mask[i * 7] = 1;
	error_clear(&err);
	CHECK(measure_baked_ao(d, ao, w, h, mask, &r, &err) == -1);
	CHECK(err.code == ERR_FORMAT && strstr(err.msg, "10 texels"));
	/* black diffuse and NaN are left out, never turned into numbers */
	for (i = 0; i < (size_t)w * h; i += 5)
		d[i] = 0.0f;
	d[1] = NAN;
	ao[2] = NAN;
	error_clear(&err);
	CHECK_OK(measure_baked_ao(d, ao, w, h, NULL, &r, &err), &err);
	CHECK(isfinite(r.k) && isfinite(r.k_low) && isfinite(r.k_high) && isfinite(r.r));
	CHECK(r.texels < (size_t)w * h * 4 / 5);
	error_clear(&err);
	CHECK(measure_baked_ao(NULL, ao, w, h, NULL, &r, &err) == -1 && err.code == ERR_INVALID);
	/* a blank map: varied AO, one luminance everywhere, is not measured (no k = 0 "clean") */
	for (i = 0; i < (size_t)w * h; i++)
		d[i] = 0.18f;
	error_clear(&err);
	CHECK(measure_baked_ao(d, ao, w, h, NULL, &r, &err) == -1);
	CHECK(err.code == ERR_FORMAT && strstr(err.msg, "a blank map"));
	free(d);
	free(ao);
	free(mask);
}

static void baked_ao_deterministic(void)
{
	int w = 256, h = 256;
	float *albedo, *ao;
	struct baked_ao_result a, b;
	struct error err = ERROR_INIT;

	synthetic_pair(w, h, &albedo, &ao);
	CHECK_OK(measure_baked_ao(albedo, ao, w, h, NULL, &a, &err), &err);
	CHECK_OK(measure_baked_ao(albedo, ao, w, h, NULL, &b, &err), &err);
	CHECK(memcmp(&a, &b, sizeof(a)) == 0);
	free(albedo);
	free(ao);
}

/* -- resampling -------------------------------------------------------- */

static void resample_keeps_constants_and_smooth_signals(void)
{
	int w = 96, h = 64, x, y;
	float *src = malloc((size_t)w * h * sizeof(float)), *dst = malloc((size_t)37 * 200 * sizeof(float));
	float *back = malloc((size_t)w * h * sizeof(float));
	struct error err = ERROR_INIT;
	double maxerr = 0.0;
	int f;

	for (f = RESAMPLE_BILINEAR; f <= RESAMPLE_LANCZOS3; f++) {
		for (x = 0; x < w * h; x++)
			src[x] = 0.25f;
		CHECK_OK(resample_plane(src, w, h, dst, 37, 200, (enum resample_filter)f, &err), &err);
		for (x = 0; x < 37 * 200; x++)
			CHECK_NEAR(dst[x], 0.25, 1e-6);
	}
	/* a slow sinusoid survives down by 2 and up again */
	for (y = 0; y < h; y++)
		for (x = 0; x < w; x++)
			src[(size_t)y * w + x] = (float)(sin(2 * PI * (x + 0.5) / w) * cos(2 * PI * (y + 0.5) / h));
	CHECK_OK(resample_plane(src, w, h, dst, w / 2, h / 2, RESAMPLE_LANCZOS3, &err), &err);
	CHECK_OK(resample_plane(dst, w / 2, h / 2, back, w, h, RESAMPLE_LANCZOS3, &err), &err);
	for (y = 8; y < h - 8; y++)
		for (x = 8; x < w - 8; x++) {
			double e = fabs(back[(size_t)y * w + x] - src[(size_t)y * w + x]);
			maxerr = e > maxerr ? e : maxerr;
		}
	CHECK(maxerr < 0.01);
	/* bilinear never overshoots */
	for (x = 0; x < w * h; x++)
		src[x] = (x / 7) % 2 ? 1.0f : 0.0f;
	CHECK_OK(resample_plane(src, w, h, dst, 37, 200, RESAMPLE_BILINEAR, &err), &err);
	for (x = 0; x < 37 * 200; x++)
		CHECK(dst[x] >= 0.0f && dst[x] <= 1.0f);
	CHECK(resample_plane(src, 0, h, dst, 37, 200, RESAMPLE_BILINEAR, &err) == -1 &&
	      err.code == ERR_INVALID);
	free(src);
	free(dst);
	free(back);
}

TEST_MAIN("measure",
	  T(white_noise_reads_its_band_limit),
	  T(natural_texture_reads_its_band_limit),
	  T(contrast_and_offset_do_not_matter),
	  T(flat_and_bad_maps_fail),
	  T(mask_decides_which_texels_count),
	  T(jpeg_blocks_are_not_detail),
	  T(deterministic),
	  T(thread_count_does_not_matter),
	  T(odd_sizes_and_thin_masks),
	  T(normal_detail_goes_with_blur),
	  T(baked_ao_slope_comes_back),
	  T(baked_ao_mask_and_outliers),
	  T(baked_ao_refuses_what_it_cannot_measure),
	  T(baked_ao_deterministic),
	  T(resample_keeps_constants_and_smooth_signals))
