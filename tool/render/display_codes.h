/*
 * display_codes.h - the 8-bit code the display pipeline (display.h) gives
 * a fully covered channel value, from tables instead of per pixel.
 *
 * Steps 1-4 and 6 of display.h take an un-premultiplied channel value u
 * to code(u) = rint(255 clamp(view(curve(2^EV u)))), one of 256 codes.
 * Where the view is separable (each output channel a function of its own
 * input channel, as the sRGB curve is) and rises with its input (the
 * curve rises, a display encode rises), code is a staircase with at most
 * 255 steps.  Table c holds, for each code k, first[c][k]: the float from
 * which on code(u) >= k, found by bisection over the float bit patterns
 * through display_transform() itself.  Float rounding in the curve and
 * the view makes a step ragged: within an ulp or two of it code(u) may
 * flip between k - 1 and k (65 of the 255 steps of the bundled sRGB view
 * at 0 EV do).  So the build scans every float within
 * DISPLAY_CODES_STEP_ULPS of each step through the per-pixel path, and
 * unsure[c][k] marks where the ragged part starts: a value in
 * [unsure, first) of a step is not answered (display_codes_of() returns
 * -1) and goes through the per-pixel path.  Every answer is the per-pixel
 * path's, bit for bit, not an approximation of it.  A lookup reads a bin
 * of the float's high bits (the code at the bin's start) and steps over
 * the few thresholds inside the bin.
 *
 * display_codes_build() leaves exact = 0, so that every pixel goes
 * through the per-pixel path, when a ramp with its channels shifted
 * against each other reads differently from grey ramps (the view mixes
 * channels: a matrix, a 3D LUT), when code falls from 0 to +inf, when a
 * step's ragged part reaches the edge of its scan, or when a table lookup
 * disagrees with the per-pixel path anywhere along a dense ramp.
 */
#ifndef LT_DISPLAY_CODES_H
#define LT_DISPLAY_CODES_H

#include <stdint.h>
#include <string.h>
#include "core/error.h"

#define DISPLAY_CODES_MAX_BINS 4096
#define DISPLAY_CODES_STEP_ULPS 32

struct display;

struct display_codes {
	int exact;			/* 1: the tables hold; 0: every pixel per pixel */
	unsigned char low[3], high[3];	/* code(0) (also NaN and negatives: the curve's 0), code(+inf) */
	float first[3][257];		/* first[c][k] for low < k <= high; -inf below, +inf above */
	float unsure[3][257];		/* start of step k's ragged part (first[c][k] when clean) */
	int shift[3];			/* a bin is the float's bit pattern >> shift */
	uint32_t key0[3];		/* the bin of first[c][low + 1] */
	int nbins[3];
	unsigned char bin_code[3][DISPLAY_CODES_MAX_BINS];	/* code at each bin's first float */
};

/* Builds dc for d (display_init() calls it); fails only on an OpenColorIO error or no memory. */
int display_codes_build(struct display_codes *dc, const struct display *d, struct error *err);

/* code(u) of channel c, when dc->exact; -1 where a step is ragged (ask the per-pixel path). */
static inline int display_codes_of(const struct display_codes *dc, int c, float u)
{
	const float *first = dc->first[c];
	uint32_t bits;
	int code;

	if (!(u >= dc->unsure[c][dc->low[c] + 1]))	/* NaN, negatives and the values below the first step */
		return dc->low[c];
	if (u >= first[dc->high[c]])
		return dc->high[c];
	memcpy(&bits, &u, sizeof(bits));
	code = dc->bin_code[c][(bits >> dc->shift[c]) - dc->key0[c]];
	while (u >= first[code + 1])
		code++;
	return u >= dc->unsure[c][code + 1] ? -1 : code;
}

#endif
