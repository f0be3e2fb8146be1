/*
 * resample.h - separable resampling of one float plane to another size.
 *
 * Texel centres sit at (i + 0.5) / size on both grids, so a map and its
 * resampled copy cover the same UV square.  When shrinking, the filter is
 * widened by the scale factor (it integrates the source, as OpenImageIO's
 * resize does); when enlarging it interpolates.  Borders clamp to the edge
 * texel.
 */
#ifndef LT_RESAMPLE_H
#define LT_RESAMPLE_H

#include "error.h"

enum resample_filter {
	RESAMPLE_BILINEAR = 0,	/* triangle, radius 1: no overshoot (AO, masks) */
	RESAMPLE_LANCZOS3	/* windowed sinc, radius 3: sharp, may overshoot */
};

/* The filter's weight at x texels from the sample (unnormalised). */
double resample_filter_eval(enum resample_filter f, double x);

/* src is sw x sh, dst dw x dh, both row-major single-channel. */
int resample_plane(const float *src, int sw, int sh, float *dst, int dw, int dh,
		   enum resample_filter filter, struct error *err);

#endif
