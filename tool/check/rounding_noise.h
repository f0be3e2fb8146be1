/*
 * rounding_noise.h - the noise a map's storage adds: rounding each channel
 * to its nearest code value, what that is worth in the linear luminance
 * the effective resolution reads, and how much of it each octave band of
 * band_energy.h holds.
 *
 * Rounding to a step q leaves an error uniform over one step, of variance
 * q^2 / 12 (Widrow & Kollar, "Quantization Noise", 2008, ch. 4), the same
 * at every texel and independent of its neighbours once the content moves
 * by more than a step between texels: white noise.  A code k decoded
 * through a table t is worth q = (t[k + 1] - t[k - 1]) / 2 there (the
 * central difference; one-sided at 0 and 255), and luminance709 weighs
 * the three channels' independent errors by w_c, so one texel's luminance
 * carries sum_c w_c^2 q_c^2 / 12.
 */
#ifndef LT_CHECK_ROUNDING_NOISE_H
#define LT_CHECK_ROUNDING_NOISE_H

#include <stddef.h>

/*
 * The mean over n texels of 8-bit colour (c channels a texel, the first
 * three RGB, each decoded by its table) of the variance rounding adds to
 * their linear luminance; under three channels the first is the luminance
 * (as check reads a grey map).  alpha: the channel of coverage, or -1;
 * texels under half coverage (a byte under 128, as check's mask leaves
 * them out) are not counted, and with none left the result is 0.
 */
double rounding_noise_rgb8(const unsigned char *p, size_t n, int c, int alpha,
			   const float tables[][256]);

/*
 * The share of a white noise's variance that band_energy's octave b holds:
 * along one axis (energy_u, energy_v) and in 2-D (energy, tile_energy).
 */
double rounding_noise_axis_share(int b);
double rounding_noise_share(int b);

#endif
