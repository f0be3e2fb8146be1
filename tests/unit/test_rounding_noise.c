/*
 * test_rounding_noise.c - the noise floor of 8-bit storage
 * (tool/check/rounding_noise.h) and the effective resolution's answer on
 * a map whose detail lies under it (issue 9.1): white noise's shares per
 * octave band, the rounding variance of codes through a table, a smooth
 * gradient enlarged and rounded (no detail to measure) and the same with
 * texture on top (measured).
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "check/band_energy.h"
#include "check/measure.h"
#include "check/rounding_noise.h"
#include "core/resample.h"
#include "core/sampling.h"
#include "test.h"

/* Uniform [0, 1) from a counter: the same map on every run. */
static double unit_hash(uint32_t seed, uint32_t i)
{
	return (hash_combine(seed, i) >> 8) * (1.0 / 16777216.0);
}

/*
 * Uniform white noise of variance 1/12 (a seed other than the
 * calibration's): each band's energy over 1/12 is its share.  The mean
 * square of N_b texels of level b (N_b = 512^2 / 4^b) has a relative
 * sampling error of about sqrt(2 / N_b) (chi-square), doubled for the
 * correlation the filters leave between neighbours: 4 of those (2.2% at
 * level 0, 18% at level 3) bound a share that is right.
 */
static void white_noise_shares(void)
{
	enum { N = 512 };
	float *p = malloc((size_t)N * N * sizeof(float));
	struct plane_src ps = { p, NULL, 0, N, N };
	struct band_energy_request req = { BAND_MAX, 0, NULL, NULL, 0 };
	struct band_energy b;
	struct error err = ERROR_INIT;
	int i, k;

	for (i = 0; i < N * N; i++)
		p[i] = (float)(unit_hash(91, (uint32_t)i) - 0.5);
	CHECK_OK(band_energy_measure(&ps, 1, NULL, &req, &b, &err), &err);
	CHECK(b.nbands >= 4);
	for (k = 0; k < 4 && k < b.nbands; k++) {
		double tol = 4.0 * 2.0 * sqrt(2.0 / ((double)N * N / ldexp(1.0, 2 * k)));

		CHECK_NEAR(b.energy_u[k] * 12.0 / rounding_noise_axis_share(k), 1.0, tol);
		CHECK_NEAR(b.energy_v[k] * 12.0 / rounding_noise_axis_share(k), 1.0, tol);
		CHECK_NEAR(b.energy[k] * 12.0 / rounding_noise_share(k), 1.0, tol);
	}
	band_energy_release(&b);
	free(p);
}

/* Code k through table t: a linear ramp's step is 1/255 everywhere, t[0] = 0 and t[255] = 1 kept. */
static void linear_tables(float t[3][256], double red_gain)
{
	int c, k;

	for (c = 0; c < 3; c++)
		for (k = 0; k < 256; k++)
			t[c][k] = (float)(k / 255.0 * (c == 0 ? red_gain : 1.0));
}

/*
 * Through linear tables each channel's step is 1/255, so a texel carries
 * (w_r^2 + w_g^2 + w_b^2) / (12 * 255^2) whatever its codes; doubling the
 * red table doubles red's step, quadrupling its term (and the whole of a
 * one-channel map's, except at its ends: codes 0 and 255 take a one-sided
 * step, the same here).  The tables are floats: a difference of two
 * entries near 1 is good to 2^-24 * 255 / 2 relative, its square to
 * about 2e-5, under the 1e-4 asked.
 */
static void rounding_through_tables(void)
{
	static const unsigned char rgb[4 * 3] = { 0, 0, 0, 255, 255, 255, 10, 200, 37, 128, 1, 254 };
	float t[3][256];
	double q2 = 1.0 / (12.0 * 255.0 * 255.0);
	double wr = 0.2126 * 0.2126, wg = 0.7152 * 0.7152, wb = 0.0722 * 0.0722;

	linear_tables(t, 1.0);
	CHECK_NEAR(rounding_noise_rgb8(rgb, 4, 3, -1, (const float (*)[256])t), (wr + wg + wb) * q2, 1e-4 * q2);
	linear_tables(t, 2.0);
	CHECK_NEAR(rounding_noise_rgb8(rgb, 4, 3, -1, (const float (*)[256])t), (4.0 * wr + wg + wb) * q2,
		   1e-4 * q2);
	/* one channel: red's table alone, unweighted */
	CHECK_NEAR(rounding_noise_rgb8(rgb, 12, 1, -1, (const float (*)[256])t), 4.0 * q2, 1e-4 * q2);
}

/*
 * Coverage: texels under half alpha (byte < 128) are left out, as check's
 * mask leaves them out.  Through t[k] = (k / 255)^2 code k's central step
 * is 2 k / 255^2 (exact for a parabola), its variance 4 k^2 / (12 *
 * 255^4): grey + alpha texels of codes 10 (opaque), 200 (transparent) and
 * 100 (alpha 128, kept) carry the mean of codes 10's and 100's.  None
 * kept: 0.  Tolerance as above (float tables, 1e-4 relative).
 */
static void rounding_leaves_out_transparent(void)
{
	static const unsigned char ga[3 * 2] = { 10, 255, 200, 0, 100, 128 };
	static const unsigned char clear[2 * 2] = { 10, 0, 200, 127 };
	float t[3][256];
	double s4 = 255.0 * 255.0 * 255.0 * 255.0, want = 0.5 * (4.0 * 100.0 + 4.0 * 10000.0) / (12.0 * s4);
	int k;

	for (k = 0; k < 256; k++)
		t[0][k] = t[1][k] = t[2][k] = (float)((k / 255.0) * (k / 255.0));
	CHECK_NEAR(rounding_noise_rgb8(ga, 3, 2, 1, (const float (*)[256])t), want, 1e-4 * want);
	CHECK(rounding_noise_rgb8(ga, 3, 2, -1, (const float (*)[256])t) > 1.5 * want);	/* 200 counted */
	CHECK(rounding_noise_rgb8(clear, 2, 2, 1, (const float (*)[256])t) == 0.0);
}

/*
 * A 64 x 64 smooth gradient spanning 'span' code values (a sky), with
 * 'texture' codes of uniform noise per source texel on top, enlarged 4x
 * by the bilinear filter to 256 and rounded to 8-bit grey codes; lum the
 * codes / 255 (a linear decode), *rounding what their rounding adds.
 */
static float *gradient_enlarged(double span, double texture, double *rounding)
{
	enum { M = 64, N = 256 };
	float *src = malloc((size_t)M * M * sizeof(float)), *lum = malloc((size_t)N * N * sizeof(float));
	unsigned char *codes = malloc((size_t)N * N * 3);
	float t[3][256];
	struct error err = ERROR_INIT;
	int x, y, i;

	for (y = 0; y < M; y++)
		for (x = 0; x < M; x++)
			src[y * M + x] = (float)(100.0 + span * (x + 0.5 * y) / (1.5 * M) +
						 texture * (unit_hash(5, (uint32_t)(y * M + x)) - 0.5));
	CHECK_OK(resample_plane(src, M, M, lum, N, N, RESAMPLE_BILINEAR, &err), &err);
	for (i = 0; i < N * N; i++) {
		long c = lrintf(lum[i]);

		c = c < 0 ? 0 : c > 255 ? 255 : c;
		codes[3 * i] = codes[3 * i + 1] = codes[3 * i + 2] = (unsigned char)c;
		lum[i] = (float)c / 255.0f;
	}
	linear_tables(t, 1.0);
	*rounding = rounding_noise_rgb8(codes, (size_t)N * N, 3, -1, (const float (*)[256])t);
	free(codes);
	free(src);
	return lum;
}

/*
 * A gradient of 6 code values enlarged 4x and rounded: what is above the
 * source's Nyquist is the rounding alone, its energy per octave rising
 * with frequency, so without the floor the bands read it sharp (above
 * 0.9, where its content is 0.25); with it both axes have no detail.
 */
static void gradient_under_rounding_is_not_measured(void)
{
	struct sharpness_result r;
	struct error err = ERROR_INIT;
	double rounding;
	float *lum = gradient_enlarged(6.0, 0.0, &rounding);

	CHECK_OK(measure_sharpness(lum, 256, 256, NULL, &r, &err), &err);
	CHECK(!r.axis[0].resampled && r.axis[0].blur_resolution > 0.9);
	CHECK_OK(measure_sharpness_rounded(lum, 256, 256, NULL, 0, rounding, &r, NULL, &err), &err);
	CHECK(r.axis[0].no_detail && r.axis[1].no_detail);
	CHECK(isnan(r.effective_resolution) && isnan(r.effective_resolution_uv[0]));
	free(lum);
}

/*
 * The same gradient with 24 codes of texture per source texel (well above
 * one code's rounding) still measures, and as enlarged: its u and v read
 * within 10% of 0.25 (the bench's tolerance) or the resampling part finds
 * the 4x.
 */
static void gradient_with_texture_measures(void)
{
	struct sharpness_result r;
	struct error err = ERROR_INIT;
	double rounding;
	float *lum = gradient_enlarged(6.0, 24.0, &rounding);
	int a;

	CHECK_OK(measure_sharpness_rounded(lum, 256, 256, NULL, 0, rounding, &r, NULL, &err), &err);
	for (a = 0; a < 2; a++) {
		CHECK(!r.axis[a].no_detail);
		CHECK_NEAR(r.effective_resolution_uv[a], 0.25, 0.025);
	}
	free(lum);
}

TEST_MAIN("rounding_noise", T(white_noise_shares), T(rounding_through_tables), T(rounding_leaves_out_transparent),
	  T(gradient_under_rounding_is_not_measured), T(gradient_with_texture_measures))
