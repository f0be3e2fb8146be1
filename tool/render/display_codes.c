/*
 * display_codes.c - the display pipeline's code tables (display_codes.h).
 *
 * Invariant: with exact set, display_codes_of(dc, c, u), where it answers,
 * equals rint(255 v) for v the per-pixel path's value (display_transform())
 * of u in channel c: by construction within DISPLAY_CODES_STEP_ULPS of
 * every step (every float there went through the per-pixel path), and
 * between the steps because code is flat there: float rounding moves the
 * per-pixel path's value by a few ulps, so it can only flip a code next
 * to a step, never thousands of ulps away from one (the dense ramp checks
 * it; tests/unit/test_display_codes.c sweeps millions of floats).
 */
#include <math.h>
#include <stdlib.h>
#include "render/display.h"

/* Probe values: the ramp's length, and 2^RAMP_LOG2_LOW .. 2^RAMP_LOG2_HIGH it spans. */
#define RAMP 4096
#define RAMP_LOG2_LOW -24
#define RAMP_LOG2_HIGH 24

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

/* rgb (3n floats) through the per-pixel path, in place, then to codes (as floats). */
static int codes_of(const struct display *d, float *rgb, size_t n, struct error *err)
{
	size_t i;

	if (display_transform(d, rgb, n, err))
		return -1;
	for (i = 0; i < 3 * n; i++)
		rgb[i] = rintf(rgb[i] * 255.0f);
	return 0;
}

/*
 * Separable: grey ramps and the same ramp with its channels a third and
 * two thirds of the way along give each channel the same values.
 */
static int separable(const struct display *d, const float *ramp, float *buf, struct error *err,
		     int *yes)
{
	float *grey = buf, *shifted = buf + 3 * RAMP;
	int i, c;

	*yes = 0;
	for (i = 0; i < RAMP; i++)
		for (c = 0; c < 3; c++) {
			grey[3 * i + c] = ramp[i];
			shifted[3 * i + c] = ramp[(i + c * RAMP / 3) % RAMP];
		}
	if (display_transform(d, buf, 2 * RAMP, err))
		return -1;
	for (i = 0; i < RAMP; i++)
		for (c = 0; c < 3; c++)
			if (shifted[3 * i + c] != grey[3 * ((i + c * RAMP / 3) % RAMP) + c])
				return 0;
	*yes = 1;
	return 0;
}

/*
 * first[c][k] for every channel and step at once: a bisection over the
 * bit patterns of the non-negative floats (which order as their values),
 * keeping code(lo) < k <= code(hi), one pixel per k and channel per step.
 */
static int bisect(struct display_codes *dc, const struct display *d, float *buf, struct error *err)
{
	uint32_t lo[3][256], hi[3][256];
	int k, c, step;

	for (c = 0; c < 3; c++)
		for (k = 0; k < 256; k++) {
			lo[c][k] = 0;			/* 0.0f: code low */
			hi[c][k] = 0x7f800000u;		/* +inf: code high */
		}
	for (step = 0; step < 31; step++) {
		for (k = 0; k < 256; k++)
			for (c = 0; c < 3; c++)
				buf[3 * k + c] = from_bits(lo[c][k] + (hi[c][k] - lo[c][k]) / 2);
		if (codes_of(d, buf, 256, err))
			return -1;
		for (k = 0; k < 256; k++)
			for (c = 0; c < 3; c++) {
				uint32_t mid = lo[c][k] + (hi[c][k] - lo[c][k]) / 2;

				if (hi[c][k] - lo[c][k] <= 1)
					continue;
				if (buf[3 * k + c] >= (float)k)
					hi[c][k] = mid;
				else
					lo[c][k] = mid;
			}
	}
	for (c = 0; c < 3; c++)
		for (k = 0; k <= 256; k++)
			dc->first[c][k] = dc->unsure[c][k] = k <= dc->low[c] ? -INFINITY :
							     k > dc->high[c] ? INFINITY : from_bits(hi[c][k]);
	return 0;
}

/*
 * Every float within DISPLAY_CODES_STEP_ULPS of each step the bisection
 * found, through the per-pixel path: first is 1 ulp past the last float
 * below k, unsure the first float at k or above.  0 when a scan does not
 * start below k and end at k or above (a step wider than the scan).
 */
static int scan_steps(struct display_codes *dc, const struct display *d, float *buf, struct error *err,
		      int *clean)
{
	const int w = DISPLAY_CODES_STEP_ULPS;
	size_t n = 0;
	int k, c, j;

	*clean = 0;
	for (k = 1; k < 256; k++)
		for (j = -w; j < w; j++, n++)
			for (c = 0; c < 3; c++) {
				int64_t b = (int64_t)to_bits(dc->first[c][k]) + j;

				buf[3 * n + c] = k > dc->low[c] && k <= dc->high[c] && b >= 0 ? from_bits((uint32_t)b) : 0.0f;
			}
	if (codes_of(d, buf, n, err))
		return -1;
	for (c = 0; c < 3; c++)
		for (k = dc->low[c] + 1; k <= dc->high[c]; k++) {
			const float *s = buf + 3 * (size_t)(k - 1) * (size_t)(2 * w) + c;
			uint32_t t = to_bits(dc->first[c][k]);
			int below = -1, above = -1;

			if (t < (uint32_t)w || !(s[0] < (float)k) || !(s[3 * (2 * w - 1)] >= (float)k))
				return 0;
			for (j = 0; j < 2 * w; j++) {
				if (s[3 * j] < (float)k)
					below = j;
				else if (above < 0)
					above = j;
			}
			dc->first[c][k] = from_bits(t - (uint32_t)w + (uint32_t)below + 1u);
			dc->unsure[c][k] = from_bits(t - (uint32_t)w + (uint32_t)above);
		}
	*clean = 1;
	return 0;
}

/*
 * Bins over unsure[low + 1] .. first[high], at most DISPLAY_CODES_MAX_BINS
 * of them; 0 if the steps are out of order or their ragged parts overlap.
 */
static int make_bins(struct display_codes *dc, int c)
{
	int k, b, low = dc->low[c], high = dc->high[c];
	uint32_t top;

	for (k = low + 1; k <= high; k++)
		if (!(dc->unsure[c][k] <= dc->first[c][k]) ||
		    (k > low + 1 && !(dc->unsure[c][k] >= dc->first[c][k - 1])))
			return 0;
	dc->shift[c] = 0;
	dc->key0[c] = 0;
	dc->nbins[c] = 1;
	dc->bin_code[c][0] = (unsigned char)low;
	if (low == high)
		return 1;
	dc->shift[c] = 12;
	while ((to_bits(dc->first[c][high]) >> dc->shift[c]) - (to_bits(dc->unsure[c][low + 1]) >> dc->shift[c]) + 1 >
	       DISPLAY_CODES_MAX_BINS)
		dc->shift[c]++;
	dc->key0[c] = to_bits(dc->unsure[c][low + 1]) >> dc->shift[c];
	top = to_bits(dc->first[c][high]) >> dc->shift[c];
	dc->nbins[c] = (int)(top - dc->key0[c] + 1);
	for (b = 0, k = low; b < dc->nbins[c]; b++) {
		float start = from_bits((dc->key0[c] + (uint32_t)b) << dc->shift[c]);

		while (k < high && start >= dc->first[c][k + 1])
			k++;
		dc->bin_code[c][b] = (unsigned char)k;
	}
	return 1;
}

/* A dense ramp through the per-pixel path and the tables: 1 when every answer agrees. */
static int check(const struct display_codes *dc, const struct display *d, const float *ramp, float *buf,
		 struct error *err, int *agree)
{
	size_t i;
	int c;

	*agree = 0;
	for (i = 0; i < RAMP; i++)
		for (c = 0; c < 3; c++)
			buf[3 * i + c] = ramp[i];
	if (codes_of(d, buf, RAMP, err))
		return -1;
	for (i = 0; i < RAMP; i++)
		for (c = 0; c < 3; c++) {
			int code = display_codes_of(dc, c, ramp[i]);

			if (code >= 0 && code != (int)buf[3 * i + c])
				return 0;
		}
	*agree = 1;
	return 0;
}

int display_codes_build(struct display_codes *dc, const struct display *d, struct error *err)
{
	const size_t nbuf = 255 * 2 * DISPLAY_CODES_STEP_ULPS + 2 * RAMP;
	float ramp[RAMP], ends[6] = { 0.0f, 0.0f, 0.0f, INFINITY, INFINITY, INFINITY };
	float *buf = malloc(3 * nbuf * sizeof(float));
	int i, c, yes = 0, rc = -1;

	memset(dc, 0, sizeof(*dc));
	if (!buf)
		return error_set(err, ERR_NOMEM, "out of memory for the display tables");
	/* geometric from 2^-24 to 2^24 (past any curve's white at a sane exposure), 0 first */
	ramp[0] = 0.0f;
	for (i = 1; i < RAMP; i++)
		ramp[i] = exp2f(RAMP_LOG2_LOW + (float)(RAMP_LOG2_HIGH - RAMP_LOG2_LOW) * (float)i / (RAMP - 1));
	if (separable(d, ramp, buf, err, &yes))
		goto done;
	if (!yes) {
		rc = 0;
		goto done;
	}
	if (codes_of(d, ends, 2, err))
		goto done;
	for (c = 0; c < 3; c++) {
		if (!(ends[3 + c] >= ends[c])) {	/* falls from 0 to +inf: no staircase */
			rc = 0;
			goto done;
		}
		dc->low[c] = (unsigned char)ends[c];
		dc->high[c] = (unsigned char)ends[3 + c];
	}
	if (bisect(dc, d, buf, err) || scan_steps(dc, d, buf, err, &yes))
		goto done;
	if (!yes) {
		rc = 0;
		goto done;
	}
	for (c = 0; c < 3; c++)
		if (!make_bins(dc, c)) {
			rc = 0;
			goto done;
		}
	if (check(dc, d, ramp, buf, err, &yes))
		goto done;
	dc->exact = yes;
	rc = 0;
done:
	if (rc || !dc->exact)
		dc->exact = 0;
	free(buf);
	return rc;
}
