/*
 * test_skin_12tap.c - the ShaderX7 12-tap kernel, separate and combined,
 * and the fit of its scale against skin.reference.
 *
 *   the kernel's response to a delta: mass 1 per channel (each bilinear
 *   tap spreads weight 1 over its texels; the weights are divided by
 *   their sum), the centroid at minus the weighted mean offset (taps
 *   read at p + O s: a delta at p0 reaches p = p0 - O s; +O_y is +v, i.e.
 *   up), and the second moment about the delta s^2 E|O|^2 plus the
 *   bilinear spread, sum_i w_i (fx (1 - fx) + fy (1 - fy)) in [0, 1/2]
 *   texel^2; E|O|^2 = 9.90, 1.88, 0.76 units^2 for R, G, B
 *   (SHADING-REFERENCE 2.3, 3 digits);
 *   combined at a texel centre is separate there;
 *   the packed lightmap (skin_lightmap_pack: validity in A, premultiplied)
 *   gives the per-corner reads' result on a map with holes and borders,
 *   to float rounding: a sum of at most 13 x 4 products of terms below 1
 *   and 2, relative error under 52 * 2^-24 = 3.1e-6 per sum, 2e-5 for the
 *   two sums and the division with margin;
 *   the fit recovers a known scale from the kernel's own output, and
 *   against skin.reference at a shadow edge lands between the per-channel
 *   edge fits SHADING-REFERENCE 2.3 reports (0.30 G, 0.35 B, 0.45 R mm per
 *   unit; a minimum of a sum of the channels' errors lies between the
 *   channels' minima), allowed 10 % for one edge orientation on a grid
 *   instead of 18 in the continuum; at 1 mm per unit the error is larger
 *   (the kernel 2-3 times too wide).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "render/skin_12tap.h"
#include "render/skin_reference.h"
#include "skin_fixture.h"
#include "test.h"

static void test_delta_response(void)
{
	enum { N = 121, C = 60 };	/* the taps reach 25 texels, and the texels reached 25 more */
	static const double moment[3] = { 9.90, 1.88, 0.76 };
	const double scale = 0.4, size = 0.1, k = scale / size;	/* 4 texels per unit */
	struct skin_lightmap lm;
	struct skin_stretch st;
	struct error err = ERROR_INIT;
	float *e = calloc(3 * N * N, sizeof(float)), *out = malloc(3 * N * N * sizeof(float));
	uint8_t *cov = malloc(N * N);
	int x, y, c, i;

	memset(cov, 1, N * N);
	e[3 * (C * N + C)] = e[3 * (C * N + C) + 1] = e[3 * (C * N + C) + 2] = 1.0f;
	CHECK_OK(skin_lightmap_prepare(&lm, N, N, e, cov, SKIN_PAD_ALL, &err), &err);
	CHECK_OK(skin_stretch_uniform(&st, N, N, (float)size, (float)size, &err), &err);
	CHECK_OK(skin_12tap_separate(&lm, &st, scale, 1e-6, 0, out, &err), &err);
	for (c = 0; c < 3; c++) {
		double m0 = 0, mx = 0, my = 0, m2 = 0, wsum = 0, ox = 0, oy = 0;
		for (i = 0; i < SKIN_12TAP; i++) {
			wsum += skin_12tap_weight[i][c];
			ox += skin_12tap_weight[i][c] * skin_12tap_offset[i][0];
			oy += skin_12tap_weight[i][c] * skin_12tap_offset[i][1];
		}
		for (y = 0; y < N; y++)
			for (x = 0; x < N; x++) {
				double v = out[3 * (y * N + x) + c];
				m0 += v;
				mx += v * (x - C);
				my += v * (y - C);
				m2 += v * ((x - C) * (x - C) + (y - C) * (y - C));
			}
		CHECK_NEAR(m0, 1.0, 1e-5);
		CHECK_NEAR(mx, -k * ox / wsum, 1e-4);
		CHECK_NEAR(my, k * oy / wsum, 1e-4);	/* +v is up: rows decrease */
		CHECK(m2 >= k * k * (moment[c] - 0.005) - 1e-4 && m2 <= k * k * (moment[c] + 0.005) + 0.5 + 1e-4);
	}
	skin_lightmap_release(&lm);
	skin_stretch_release(&st);
	free(e);
	free(cov);
	free(out);
}

/* A shadow edge at x = 12 mm and a spot, on a 24 x 24 mm patch. */
static void light_edge(const void *ctx, const double p[3], float e[3])
{
	double dx = p[0] - 8.0, dy = p[1] - 15.0, spot = 0.4 * exp(-(dx * dx + dy * dy) / 6.0);
	(void)ctx;
	e[0] = (float)((p[0] > 12.0 ? 1.0 : 0.05) + spot);
	e[1] = (float)((p[0] > 12.0 ? 0.8 : 0.04) + 0.5 * spot);
	e[2] = (float)(p[0] > 12.0 ? 0.7 : 0.03);
}

static void edge_scene(struct skin_builder *b, struct skin_scene *s, const struct skin_params *p, int n)
{
	struct sb_flat f = { 0, 0, 24, 0, 0, 24 };
	struct error err = ERROR_INIT;

	memset(b, 0, sizeof(*b));
	sb_patch(b, sb_flat_point, &f, 0, 0, 1, 1, 3, 3, UINT32_MAX, 0, 0);
	CHECK_OK(skin_scene_build(s, &b->m, n, n, 1.0, p, light_edge, NULL, &err), &err);
}

static void test_combined_is_separate(void)
{
	enum { N = 48 };
	struct skin_builder b;
	struct skin_scene s;
	struct skin_params p;
	struct error err = ERROR_INIT;
	float *sep = malloc(3 * N * N * sizeof(float));
	double worst = 0.0;
	float o[3];
	int x, y, c;

	skin_params_default(&p);
	edge_scene(&b, &s, &p, N);
	CHECK_OK(skin_12tap_separate(&s.lm, &s.st, 0.4, skin_size_floor_mm(&p), 0, sep, &err), &err);
	for (y = 0; y < N; y++)
		for (x = 0; x < N; x++) {
			CHECK(skin_12tap_at(&s.lm, &s.st, 0.4, skin_size_floor_mm(&p), (x + 0.5) / N,
					    1.0 - (y + 0.5) / N, o) == 1);
			for (c = 0; c < 3; c++)
				worst = fmax(worst, fabs(o[c] - sep[3 * (y * N + x) + c]));
		}
	CHECK(worst <= 1e-6);
	/* between texels it interpolates: bounded by the field, and finite off the map */
	CHECK(skin_12tap_at(&s.lm, &s.st, 0.4, skin_size_floor_mm(&p), 0.3333, 0.61, o) == 1);
	CHECK(o[0] >= 0.05f && o[0] <= 1.4f);
	CHECK(skin_12tap_at(&s.lm, &s.st, 0.4, skin_size_floor_mm(&p), NAN, 0.5, o) == 0 && o[0] == 0.0f);
	CHECK(skin_12tap_at(&s.lm, &s.st, 0.4, skin_size_floor_mm(&p), -5.0, 0.5, o) == 0 && o[1] == 0.0f);
	CHECK(skin_12tap_separate(&s.lm, &s.st, 0.0, skin_size_floor_mm(&p), 0, sep, &err) == -1);
	skin_scene_release(&s);
	sb_release(&b);
	free(sep);
}

static void test_packed_is_unpacked(void)
{
	enum { N = 40 };
	struct skin_lightmap lm;
	struct skin_stretch st;
	struct error err = ERROR_INIT;
	float *e = malloc(3 * N * N * sizeof(float)), *plain = malloc(3 * 97 * 97 * sizeof(float));
	uint8_t *cov = malloc(N * N);
	int x, y, c, i, j, ret[97 * 97], read = 0;
	double worst = 0.0;

	/* an island with a hole and ragged borders, gutters unpadded (renormalisation alone) */
	for (y = 0; y < N; y++)
		for (x = 0; x < N; x++) {
			int dx = x - 20, dy = y - 18;
			cov[y * N + x] = dx * dx + dy * dy < 17 * 17 && !(abs(dx - 3) < 3 && abs(dy + 2) < 2) &&
					 (x * 7 + y * 3) % 11 != 0;
			for (c = 0; c < 3; c++)
				e[3 * (y * N + x) + c] = cov[y * N + x] ? 0.1f + 0.9f * (float)((x * (c + 3) + y * 5) % 17) / 16.0f
							       : NAN;
		}
	CHECK_OK(skin_lightmap_prepare(&lm, N, N, e, cov, 0, &err), &err);
	CHECK_OK(skin_stretch_uniform(&st, N, N, 0.1f, 0.1f, &err), &err);
	/* 97 x 97 points from just off the map's left and top edges to past its right and bottom */
	for (j = 0; j < 97; j++)
		for (i = 0; i < 97; i++)
			ret[j * 97 + i] = skin_12tap_at(&lm, &st, 0.4, 1e-6, -0.01 + 1.02 * i / 96.0,
							-0.01 + 1.02 * j / 96.0, plain + 3 * (j * 97 + i));
	CHECK_OK(skin_lightmap_pack(&lm, 0, &err), &err);
	for (j = 0; j < 97; j++)
		for (i = 0; i < 97; i++) {
			float o[3];
			const float *q = plain + 3 * (j * 97 + i);

			CHECK(skin_12tap_at(&lm, &st, 0.4, 1e-6, -0.01 + 1.02 * i / 96.0, -0.01 + 1.02 * j / 96.0, o) ==
			      ret[j * 97 + i]);
			for (c = 0; c < 3; c++)
				worst = fmax(worst, fabs((double)o[c] - q[c]) / fmax(fabs((double)q[c]), 1e-3));
			read += ret[j * 97 + i];
		}
	CHECK(worst <= 2e-5);
	/* the fixture has what it is for: a hole texel, and points both on and off the island */
	CHECK(!lm.valid[16 * N + 23] && read > 0 && read < 97 * 97);
	skin_lightmap_release(&lm);
	skin_stretch_release(&st);
	free(e);
	free(cov);
	free(plain);
}

static void test_fit_known_scale(void)
{
	enum { N = 48 };
	struct skin_builder b;
	struct skin_scene s;
	struct skin_params p;
	struct skin_12tap_fit fit, fit2;
	struct error err = ERROR_INIT;
	float *target = malloc(3 * N * N * sizeof(float));

	skin_params_default(&p);
	edge_scene(&b, &s, &p, N);
	CHECK_OK(skin_12tap_separate(&s.lm, &s.st, 0.37, skin_size_floor_mm(&p), 0, target, &err), &err);
	CHECK_OK(skin_12tap_fit(&s.lm, &s.st, skin_size_floor_mm(&p), target, 0.1, 2.0, 1, &fit, &err), &err);
	CHECK_NEAR(fit.scale_mm, 0.37, 0.37e-3);
	CHECK(fit.rmse < 1e-4 && fit.evaluations > SKIN_12TAP_SWEEP);
	CHECK(fit.sweep_mm[0] == 0.1 && fabs(fit.sweep_mm[SKIN_12TAP_SWEEP - 1] - 2.0) < 1e-12);
	CHECK_OK(skin_12tap_fit(&s.lm, &s.st, skin_size_floor_mm(&p), target, 0.1, 2.0, 2, &fit2, &err), &err);
	CHECK(fit2.scale_mm == fit.scale_mm && fit2.rmse == fit.rmse);	/* any thread count */
	CHECK(skin_12tap_fit(&s.lm, &s.st, skin_size_floor_mm(&p), target, 2.0, 1.0, 1, &fit, &err) == -1);
	skin_scene_release(&s);
	sb_release(&b);
	free(target);
}

static void test_fit_against_reference(void)
{
	enum { N = 96 };	/* 0.25 mm texels */
	struct skin_builder b;
	struct skin_scene s;
	struct skin_params p;
	struct skin_12tap_fit fit;
	struct error err = ERROR_INIT;
	float *ref = malloc(3 * N * N * sizeof(float));
	double at_1mm;

	skin_params_default(&p);
	p.truncation_sigmas = 3.0;	/* 1.1 % of the range, far below the 12-tap's own error */
	edge_scene(&b, &s, &p, N);
	CHECK_OK(skin_reference(&s.lm, &s.st, &p, 0, ref, &err), &err);
	CHECK_OK(skin_12tap_fit(&s.lm, &s.st, skin_size_floor_mm(&p), ref, 0.1, 2.0, 0, &fit, &err), &err);
	CHECK_OK(skin_12tap_rmse(&s.lm, &s.st, 1.0, skin_size_floor_mm(&p), ref, 0, &at_1mm, &err), &err);
	if (getenv("TEST_VERBOSE")) {
		int j;
		printf("fitted scale %.4f mm per unit, rmse %.5f; at 1 mm %.5f; at the default %.2f: ", fit.scale_mm,
		       fit.rmse, at_1mm, p.scale_mm);
		for (j = 0; j < SKIN_12TAP_SWEEP; j++)
			printf("%s%.3f:%.5f", j ? " " : "", fit.sweep_mm[j], fit.sweep_rmse[j]);
		printf("\n");
	}
	CHECK(fit.scale_mm >= 0.9 * 0.30 && fit.scale_mm <= 1.1 * 0.45);
	CHECK(at_1mm > 2.0 * fit.rmse);
	skin_scene_release(&s);
	sb_release(&b);
	free(ref);
}

TEST_MAIN("skin_12tap",
	  T(test_delta_response), T(test_combined_is_separate), T(test_packed_is_unpacked),
	  T(test_fit_known_scale),
	  T(test_fit_against_reference))
