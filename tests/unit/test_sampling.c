/*
 * test_sampling.c - core/sampling.c: the Owen-scrambled Sobol points are in
 * [0, 1), every power-of-two prefix is a (0, m, 2)-net, different seeds
 * give different sets, the same seed the same bits; the cosine map keeps
 * unit length, the hemisphere and the cosine distribution's moments.
 *
 * Seeds are made as the bake makes them, hash_combine(seed, texel), so the
 * moments are those of many texels' point sets; the bake's own path (one
 * set per bake, a digital shift per texel, the libm-free map) is tested
 * the same way.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/sampling.h"
#include "test.h"

#define TEXELS 4096
#define PER_TEXEL 64
#define PI 3.14159265358979323846

static uint32_t texel_seed(uint32_t texel)
{
	return hash_combine(hash_combine(0, texel), 0);
}

static void points_in_unit_square(void)
{
	uint32_t t, i;
	int bad = 0;
	float lo = 1.0f, hi = 0.0f;

	for (t = 0; t < 256; t++)
		for (i = 0; i < 1024; i++) {
			float u0, u1;
			sobol_owen_2d(i, texel_seed(t), &u0, &u1);
			if (!(u0 >= 0.0f && u0 < 1.0f && u1 >= 0.0f && u1 < 1.0f))
				bad++;
			lo = fminf(lo, fminf(u0, u1));
			hi = fmaxf(hi, fmaxf(u0, u1));
		}
	CHECK(bad == 0);
	/* and they do reach the edges: 262144 points, the extremes within 1e-4 of 0 and 1 */
	CHECK(lo < 1e-4f);
	CHECK(hi > 1.0f - 1e-4f);
	/* extreme seeds and indices */
	{
		static const uint32_t seeds[] = { 0, 1, 0x7fffffffU, 0xffffffffU };
		static const uint32_t idx[] = { 0, 1, 0xfffffffeU, 0xffffffffU };
		int a, b;
		for (a = 0; a < 4; a++)
			for (b = 0; b < 4; b++) {
				float u0, u1;
				sobol_owen_2d(idx[b], seeds[a], &u0, &u1);
				CHECK(u0 >= 0.0f && u0 < 1.0f && u1 >= 0.0f && u1 < 1.0f);
			}
	}
}

/*
 * The first 2^m points of any seed: every elementary interval of area
 * 2^-m (2^a x 2^(m-a) cells, for every a) holds exactly one point.
 * Returns the number of (seed, shape) pairs that break it.
 */
static int net_violations(uint32_t seed, int m)
{
	int n = 1 << m, a, i, bad = 0;
	float *u0 = malloc(sizeof(float) * (size_t)n), *u1 = malloc(sizeof(float) * (size_t)n);
	int *count = malloc(sizeof(int) * (size_t)n);

	for (i = 0; i < n; i++)
		sobol_owen_2d((uint32_t)i, seed, &u0[i], &u1[i]);
	for (a = 0; a <= m; a++) {
		int nx = 1 << a, ny = 1 << (m - a), ok = 1;
		memset(count, 0, sizeof(int) * (size_t)n);
		for (i = 0; i < n; i++) {
			int cx = (int)(u0[i] * nx), cy = (int)(u1[i] * ny);
			count[cy * nx + cx]++;
		}
		for (i = 0; i < n; i++)
			ok &= count[i] == 1;
		bad += !ok;
	}
	free(u0);
	free(u1);
	free(count);
	return bad;
}

static void prefixes_are_stratified(void)
{
	uint32_t t;
	int bad4 = 0, bad16 = 0, bad64 = 0, bad256 = 0, quadrant_bad = 0;

	for (t = 0; t < 500; t++) {
		uint32_t seed = texel_seed(t);
		int q[4] = { 0 }, i;
		/* the words: each quadrant gets one of the first 4 points */
		for (i = 0; i < 4; i++) {
			float u0, u1;
			sobol_owen_2d((uint32_t)i, seed, &u0, &u1);
			q[(u0 >= 0.5f) + 2 * (u1 >= 0.5f)]++;
		}
		quadrant_bad += !(q[0] == 1 && q[1] == 1 && q[2] == 1 && q[3] == 1);
		bad4 += net_violations(seed, 2);
		bad16 += net_violations(seed, 4);	/* 16 strata of 16 points, in 5 shapes */
		if (t < 100) {
			bad64 += net_violations(seed, 6);
			bad256 += net_violations(seed, 8);
		}
	}
	CHECK(quadrant_bad == 0);
	CHECK(bad4 == 0);
	CHECK(bad16 == 0);
	CHECK(bad64 == 0);
	CHECK(bad256 == 0);
}

static void seeds_differ_and_repeat(void)
{
	uint32_t t;
	int same_set = 0, same_first = 0, i;
	double mean0 = 0.0;

	for (t = 0; t < 2000; t++) {
		float a0[16], a1[16], b0[16], b1[16], c0, c1;
		uint32_t sa = texel_seed(t), sb = texel_seed(t + 1);
		int differ = 0;
		for (i = 0; i < 16; i++) {
			sobol_owen_2d((uint32_t)i, sa, &a0[i], &a1[i]);
			sobol_owen_2d((uint32_t)i, sb, &b0[i], &b1[i]);
		}
		/* as sets: some point of a is not in b */
		for (i = 0; i < 16 && !differ; i++) {
			int j, found = 0;
			for (j = 0; j < 16; j++)
				found |= a0[i] == b0[j] && a1[i] == b1[j];
			differ = !found;
		}
		same_set += !differ;
		same_first += a0[0] == b0[0] || a1[0] == b1[0];
		mean0 += a0[0];
		/* determinism: the same call gives the same bits, in any order */
		sobol_owen_2d(7, sa, &c0, &c1);
		CHECK(memcmp(&c0, &a0[7], sizeof(float)) == 0 && memcmp(&c1, &a1[7], sizeof(float)) == 0);
	}
	CHECK(same_set == 0);
	/* 24-bit outputs: a collision of the first coordinate has odds ~1e-7 per pair */
	CHECK(same_first <= 1);
	/*
	 * Point 0 over seeds is uniform: mean 0.5, sd of the mean
	 * sqrt(1/12 / 2000) = 0.0065; 5 sd = 0.032.
	 */
	CHECK_NEAR(mean0 / 2000, 0.5, 0.032);
	/* the raw seed (not only hashed ones) scrambles too */
	{
		float x0, y0, x1, y1;
		sobol_owen_2d(0, 0, &x0, &y0);
		sobol_owen_2d(0, 1, &x1, &y1);
		CHECK(x0 != x1 || y0 != y1);
	}
}

static void cosine_map_edges(void)
{
	float x, y, z;
	int i, j, bad = 0;

	sample_cosine_hemisphere(0.5f, 0.5f, &x, &y, &z);	/* disk centre: the pole */
	CHECK(x == 0.0f && y == 0.0f && z == 1.0f);
	for (i = 0; i <= 64; i++)
		for (j = 0; j <= 64; j++) {
			float u0 = i == 64 ? 0.99999994f : i / 64.0f, u1 = j == 64 ? 0.99999994f : j / 64.0f;
			double len;
			sample_cosine_hemisphere(u0, u1, &x, &y, &z);
			len = sqrt((double)x * x + (double)y * y + (double)z * z);
			if (!(z >= 0.0f) || fabs(len - 1.0) > 1e-5 || !isfinite(x) || !isfinite(y))
				bad++;
		}
	CHECK(bad == 0);
	/* the square's corners map to the disk's rim: horizon directions */
	sample_cosine_hemisphere(0.0f, 0.0f, &x, &y, &z);
	CHECK(z < 1e-3f);
	sample_cosine_hemisphere(0.99999994f, 0.0f, &x, &y, &z);
	CHECK(z < 1e-3f);
}

/*
 * Moments of cosine-weighted directions.  With p(z) = 2z on [0, 1],
 * E[z^k] = 2 / (k + 2): E[z] = 2/3, E[z^2] = 1/2, E[z^4] = 1/3, so
 * Var z = 1/2 - 4/9 = 1/18 and Var z^2 = 1/3 - 1/4 = 1/12; by symmetry
 * E[x] = E[y] = 0, E[x^2] = E[y^2] = (1 - E[z^2]) / 2 = 1/4 = Var x.
 *
 * Tolerances: for M = TEXELS * PER_TEXEL directions, independent samples
 * give a standard error sqrt(Var / M).  A scrambled (0, m, 2)-net in base
 * 2 has variance at most (b / (b - 1))^(s - 1) = 2 times that of
 * independent samples (Owen 1997, "Scrambled net variance for integrals of
 * smooth functions", Thm 2), and texels are scrambled independently, so
 * sqrt(2 Var / M) bounds the standard error; we allow 4 of those
 * (about 6e-5 false-alarm odds per moment were the bound tight).
 * M = 262144: z 0.00184, z^2 0.00225, x and y 0.00391.
 */
static void cosine_moments(void)
{
	const double m = (double)TEXELS * PER_TEXEL;
	double sz = 0, sz2 = 0, sx = 0, sy = 0, sx2 = 0, sy2 = 0, sxy = 0;
	double texel_err2 = 0.0;
	uint32_t t, i;

	for (t = 0; t < TEXELS; t++) {
		uint32_t seed = texel_seed(t);
		double tz = 0.0;
		for (i = 0; i < PER_TEXEL; i++) {
			float u0, u1, x, y, z;
			sobol_owen_2d(i, seed, &u0, &u1);
			sample_cosine_hemisphere(u0, u1, &x, &y, &z);
			sz += z;
			sz2 += (double)z * z;
			sx += x;
			sy += y;
			sx2 += (double)x * x;
			sy2 += (double)y * y;
			sxy += (double)x * y;
			tz += z;
		}
		tz = tz / PER_TEXEL - 2.0 / 3.0;
		texel_err2 += tz * tz;
	}
	CHECK_NEAR(sz / m, 2.0 / 3.0, 4 * sqrt(2 * (1.0 / 18) / m));
	CHECK_NEAR(sz2 / m, 0.5, 4 * sqrt(2 * (1.0 / 12) / m));
	CHECK_NEAR(sx / m, 0.0, 4 * sqrt(2 * 0.25 / m));
	CHECK_NEAR(sy / m, 0.0, 4 * sqrt(2 * 0.25 / m));
	/*
	 * With s = z^2 uniform and the azimuth independent: E[x^4] =
	 * E[(1 - s)^2] E[cos^4] = 1/3 * 3/8 = 1/8, so Var x^2 = 1/8 - 1/16 =
	 * 1/16; E[x^2 y^2] = 1/3 * 1/8 = 1/24 = Var xy.
	 */
	CHECK_NEAR(sx2 / m, 0.25, 4 * sqrt(2 * (1.0 / 16) / m));
	CHECK_NEAR(sy2 / m, 0.25, 4 * sqrt(2 * (1.0 / 16) / m));
	CHECK_NEAR(sxy / m, 0.0, 4 * sqrt(2 * (1.0 / 24) / m));
	/*
	 * Stratification pays within a texel: independent samples would give
	 * each texel's E[z] an rms error of sqrt(1/18 / 64) = 0.0295; a
	 * stratified set must do far better.  Measured 0.0040 (7.4x better);
	 * asserted at least 4x better.
	 */
	CHECK(sqrt(texel_err2 / TEXELS) < 0.25 * sqrt(1.0 / 18 / PER_TEXEL));
	if (getenv("TEST_VERBOSE") || !(sqrt(texel_err2 / TEXELS) < 0.25 * sqrt(1.0 / 18 / PER_TEXEL)))
		fprintf(stderr, "  per-texel rms error of E[z]: %g\n", sqrt(texel_err2 / TEXELS));
}

/*
 * The bake's own path (ao.c, trace_sample): one Owen-scrambled set per
 * bake, XORed per texel with a digital shift d and hash_u32(d).  A digital
 * shift of a (0, m, 2)-net is again one, and the texels' estimates stay
 * unbiased; their variance is at most Var (a mean of correlated samples
 * never has more variance than one sample), so over TEXELS independent
 * shifts the standard error is at most sqrt(Var / TEXELS); 4 of those:
 * z 0.0147, z^2 0.0180, x and y 0.0313.
 */
static void shifted_set_moments(void)
{
	uint32_t bits[2 * PER_TEXEL];
	double sz = 0, sz2 = 0, sx = 0, sy = 0, texel_err2 = 0.0;
	uint32_t t, i;
	int nets_bad = 0;

	for (i = 0; i < PER_TEXEL; i++)
		sobol_owen_2d_bits(i, hash_u32(0 ^ 0xa0761d65U), &bits[2 * i], &bits[2 * i + 1]);
	for (t = 0; t < TEXELS; t++) {
		uint32_t shift = texel_seed(t);
		double tz = 0.0;
		int count[PER_TEXEL] = { 0 }, a;
		for (i = 0; i < PER_TEXEL; i++) {
			float u0 = fixed_to_unit(bits[2 * i] ^ shift);
			float u1 = fixed_to_unit(bits[2 * i + 1] ^ hash_u32(shift));
			float x, y, z;
			sample_cosine_hemisphere_fast(u0, u1, &x, &y, &z);
			sz += z;
			sz2 += (double)z * z;
			sx += x;
			sy += y;
			tz += z;
		}
		tz = tz / PER_TEXEL - 2.0 / 3.0;
		texel_err2 += tz * tz;
		/* every shifted set is still a (0, 6, 2)-net: check two of its 7 shapes per texel */
		for (a = 0; a <= 6; a += 3) {
			int nx = 1 << a, ny = PER_TEXEL >> a, ok = 1;
			memset(count, 0, sizeof(count));
			for (i = 0; i < PER_TEXEL; i++) {
				int cx = (int)(fixed_to_unit(bits[2 * i] ^ shift) * nx);
				int cy = (int)(fixed_to_unit(bits[2 * i + 1] ^ hash_u32(shift)) * ny);
				count[cy * nx + cx]++;
			}
			for (i = 0; i < PER_TEXEL; i++)
				ok &= count[i] == 1;
			nets_bad += !ok;
		}
	}
	CHECK(nets_bad == 0);
	CHECK_NEAR(sz / ((double)TEXELS * PER_TEXEL), 2.0 / 3.0, 4 * sqrt(1.0 / 18 / TEXELS));
	CHECK_NEAR(sz2 / ((double)TEXELS * PER_TEXEL), 0.5, 4 * sqrt(1.0 / 12 / TEXELS));
	CHECK_NEAR(sx / ((double)TEXELS * PER_TEXEL), 0.0, 4 * sqrt(0.25 / TEXELS));
	CHECK_NEAR(sy / ((double)TEXELS * PER_TEXEL), 0.0, 4 * sqrt(0.25 / TEXELS));
	/* stratified per texel as well: the same 4x bound as the Owen path */
	CHECK(sqrt(texel_err2 / TEXELS) < 0.25 * sqrt(1.0 / 18 / PER_TEXEL));
	if (getenv("TEST_VERBOSE") || !(sqrt(texel_err2 / TEXELS) < 0.25 * sqrt(1.0 / 18 / PER_TEXEL)))
		fprintf(stderr, "  shifted set: per-texel rms error of E[z]: %g\n", sqrt(texel_err2 / TEXELS));
}

/* The bake's libm-free map agrees with the libm one (its comment claims 2e-7 for sin and cos). */
static void fast_cosine_map_matches(void)
{
	double worst = 0.0;
	int i, j;

	for (i = 0; i <= 512; i++)
		for (j = 0; j <= 512; j++) {
			float u0 = i == 512 ? 0.99999994f : i / 512.0f, u1 = j == 512 ? 0.99999994f : j / 512.0f;
			float x, y, z, fx, fy, fz;
			sample_cosine_hemisphere(u0, u1, &x, &y, &z);
			sample_cosine_hemisphere_fast(u0, u1, &fx, &fy, &fz);
			worst = fmax(worst, fabs((double)x - fx));
			worst = fmax(worst, fabs((double)y - fy));
			/* z = sqrt(1 - r^2) amplifies errors near the horizon: compare z^2 */
			worst = fmax(worst, fabs((double)z * z - (double)fz * fz));
		}
	CHECK(worst < 1e-6);
	if (getenv("TEST_VERBOSE") || !(worst < 1e-6))
		fprintf(stderr, "  fast cosine map: worst difference %g\n", worst);
}

/*
 * The distribution, not only its moments: z^2 is uniform on [0, 1] for
 * cosine-weighted directions (P(z^2 <= s) = s), and so is the azimuth
 * over 2 pi.  16 bins each; chi-square with 15 degrees of freedom has
 * its 99.99th percentile at 44.3, and stratification only lowers it.
 */
static void cosine_histograms(void)
{
	double hz[16] = { 0 }, hphi[16] = { 0 }, chi_z = 0, chi_phi = 0, expect;
	uint32_t t, i;
	int k;

	for (t = 0; t < 1024; t++) {
		uint32_t seed = texel_seed(t + 100000);
		for (i = 0; i < 64; i++) {
			float u0, u1, x, y, z;
			double phi;
			sobol_owen_2d(i, seed, &u0, &u1);
			sample_cosine_hemisphere(u0, u1, &x, &y, &z);
			k = (int)((double)z * z * 16);
			hz[k > 15 ? 15 : k]++;
			phi = atan2(y, x) + PI;
			k = (int)(phi / (2 * PI) * 16);
			hphi[k > 15 ? 15 : k]++;
		}
	}
	expect = 1024.0 * 64 / 16;
	for (k = 0; k < 16; k++) {
		chi_z += (hz[k] - expect) * (hz[k] - expect) / expect;
		chi_phi += (hphi[k] - expect) * (hphi[k] - expect) / expect;
	}
	CHECK(chi_z < 44.3);
	CHECK(chi_phi < 44.3);
}

static void hash_is_stable(void)
{
	/* hash_combine must depend on both arguments (a texel's seed on seed and texel) */
	CHECK(hash_combine(1, 2) != hash_combine(2, 1));
	CHECK(hash_combine(0, 0) != hash_combine(0, 1));
	CHECK(hash_combine(0, 0) != hash_combine(1, 0));
	CHECK(hash_u32(0) == hash_u32(0));
}

TEST_MAIN("sampling",
	T(points_in_unit_square),
	T(prefixes_are_stratified),
	T(seeds_differ_and_repeat),
	T(cosine_map_edges),
	T(cosine_moments),
	T(shifted_set_moments),
	T(fast_cosine_map_matches),
	T(cosine_histograms),
	T(hash_is_stable))
