/*
 * rounding_noise.c - the variance rounding to 8-bit codes adds to a
 * colour map's luminance, and the shares of white noise per octave band.
 */
#include "check/rounding_noise.h"
#include <math.h>

/* Step^2 / 12 of code k through table t (rounding_noise.h). */
static double code_variance(const float *t, int k)
{
	int lo = k > 0 ? k - 1 : 0, hi = k < 255 ? k + 1 : 255;
	double q = ((double)t[hi] - (double)t[lo]) / (double)(hi - lo);

	return q * q / 12.0;
}

double rounding_noise_rgb8(const unsigned char *p, size_t n, int c, int alpha,
			   const float tables[][256])
{
	static const double w2[3] = { 0.2126 * 0.2126, 0.7152 * 0.7152, 0.0722 * 0.0722 };
	double v[3][256], sum = 0.0;
	size_t i, counted = 0;
	int ch, k;

	for (ch = 0; ch < (c >= 3 ? 3 : 1); ch++)
		for (k = 0; k < 256; k++)
			v[ch][k] = (c >= 3 ? w2[ch] : 1.0) * code_variance(tables[ch], k);
	for (i = 0; i < n; i++, p += c) {
		if (alpha >= 0 && p[alpha] < 128)
			continue;
		sum += c >= 3 ? v[0][p[0]] + v[1][p[1]] + v[2][p[2]] : v[0][p[0]];
		counted++;
	}
	return counted ? sum / (double)counted : 0.0;
}

/*
 * White noise of variance s^2 through ideal half-band filters: level b
 * holds 4^-b s^2 (each 2-D low-pass and decimation keeps a quarter of a
 * flat spectrum), its top octave along one axis half of that
 * (2^-(2b + 1)), in 2-D three quarters.  band_energy's 25-tap half-band
 * filter leaves part of its transition band in the low-pass, and its
 * deblocking smooths level 0's steps at 8-texel block edges, so the
 * octaves hold less: calibrated on uniform white noise (512 x 512 texels,
 * tests/unit/test_rounding_noise.c, white_noise_shares; their sampling
 * error sqrt(2 / N_b) is at most 2% for b <= 3), 0.91 of the ideal at
 * level 0 and 0.82 below, whose shares shrink by the ideal 1/4 a level.
 */
static const double axis_share[4] = { 0.455, 0.103, 0.0256, 0.0063 };
static const double share_2d[4] = { 0.702, 0.1615, 0.0400, 0.0099 };

double rounding_noise_axis_share(int b)
{
	return b < 4 ? axis_share[b] : axis_share[3] * ldexp(1.0, -2 * (b - 3));
}

double rounding_noise_share(int b)
{
	return b < 4 ? share_2d[b] : share_2d[3] * ldexp(1.0, -2 * (b - 3));
}
