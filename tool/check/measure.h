/*
 * measure.h - the numeric measurements behind the checks, as pure functions
 * on float buffers (no files, no rules), so each can be validated alone.
 *
 * Buffers are row-major, row 0 on top, w * h floats (one channel) unless
 * said otherwise.  'mask' (may be NULL) marks the texels that matter: non-zero
 * = counted.
 */
#ifndef LT_CHECK_MEASURE_H
#define LT_CHECK_MEASURE_H

#include <stddef.h>
#include <stdint.h>
#include "core/error.h"

/* Rec. 709 luminance of linear RGB. */
static inline float luminance709(float r, float g, float b)
{
	return 0.2126f * r + 0.7152f * g + 0.0722f * b;
}

/*
 * Baked-in AO: regress log(diffuse luminance) on log(AO) over masked texels
 * where both are above a floor, with a robust estimator; k ~ 1 means AO was
 * multiplied in, k ~ 0 clean.  The fit is within UV islands (each connected
 * part of the mask has its own intercept; no mask: one island), so albedo
 * differences between pieces do not read as AO.  'diffuse_lum' is linear,
 * 'ao' linear and of the diffuse map's size (the caller resamples).  Fails
 * (ERR_FORMAT) when fewer than 256 texels qualify or the AO has no spread
 * to regress on.  Method and validation: docs/measurements.md.
 */
struct baked_ao_result {
	double k;		/* slope */
	double k_low, k_high;	/* 95% interval */
	double r;		/* correlation of the logs */
	size_t texels;		/* texels used */
};
int measure_baked_ao(const float *diffuse_lum, const float *ao, int w, int h,
		     const uint8_t *mask, struct baked_ao_result *out, struct error *err);

/*
 * Effective resolution: the fraction (0.25..1] of the map's nominal
 * resolution that carries real detail.  A map downsampled by k and upsampled
 * back reads about 1/k; a sharp map reads near 1.  Independent of overall
 * contrast (and offset).  Fails (ERR_FORMAT) on maps under 64x64, NaN/Inf,
 * masks too small to measure three octaves, and flat maps ("the map is
 * flat").  Method and validation: docs/measurements.md.
 */
struct sharpness_result {
	double effective_resolution;
	double band_energy[8];	/* energy per octave band, finest first (diagnostic) */
	int nbands;
	double blockiness;	/* JPEG 8x8 block-edge steps vs. others; ~1 = none (diagnostic) */
};
int measure_sharpness(const float *lum, int w, int h, const uint8_t *mask,
		      struct sharpness_result *out, struct error *err);
/* The same for a normal map: bands of its slopes x/z and y/z ('xyz' as below). */
int measure_normal_sharpness(const float *xyz, int w, int h, const uint8_t *mask,
			     struct sharpness_result *out, struct error *err);

/*
 * Normal map detail strength: RMS of the finest octave's slope (x/z, y/z of
 * the decoded normal) over masked texels; a normal map blurred or upscaled
 * loses it.  'xyz' is 3-channel interleaved decoded (-1..1) normals.  Equals
 * sqrt(band_energy[0]) of measure_normal_sharpness(), so a caller that wants
 * both can call that alone.
 */
int measure_normal_detail(const float *xyz, int w, int h, const uint8_t *mask,
			  double *strength, struct error *err);

#endif
