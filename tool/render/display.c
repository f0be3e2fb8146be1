/*
 * display.c - exposure, filmic curve, OCIO view, clamp, 8-bit grid (see
 * display.h for the order and why).
 *
 * Invariant: every output value is k / 255 for an integer k in 0..255,
 * whatever the input held (NaN, Inf, negative): tonemap_apply() maps NaN
 * and negatives to 0 and +Inf to 1, the clamp after the view catches what
 * a studio config's view might produce, and the blend with the background
 * is a convex combination of values in [0, 1].
 */
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "render/display.h"

int display_init(struct display *d, const struct color_config *cfg, const struct tonemap *tm,
		 const char *display, const char *view, float exposure_ev, struct error *err)
{
	memset(d, 0, sizeof(*d));
	if (!isfinite(exposure_ev))
		return error_set(err, ERR_INVALID, "exposure %g EV is not a number", exposure_ev);
	if (color_display_resolve(cfg, display, view, d->display, sizeof(d->display), d->view,
				  sizeof(d->view), err))
		return -1;
	if (tm)
		d->tm = *tm;
	else if (tonemap_load(NULL, &d->tm, err))
		return -1;
	d->cfg = cfg;
	d->exposure_ev = exposure_ev;
	d->background[0] = d->background[1] = d->background[2] = DISPLAY_BACKGROUND;
	return display_codes_build(&d->codes, d, err);
}

static float clamp01(float v)
{
	return v > 0 ? (v < 1 ? v : 1) : 0;	/* NaN goes to 0 */
}

/* The nearest of the 256 codes an 8-bit PNG holds (v already in [0, 1]). */
static float to_u8_grid(float v)
{
	return rintf(v * 255.0f) / 255.0f;
}

int display_transform(const struct display *d, float *rgb, size_t n, struct error *err)
{
	size_t i;

	tonemap_apply(&d->tm, rgb, n, d->exposure_ev);
	if (color_to_display(d->cfg, d->display, d->view, rgb, n, 3, err))
		return -1;
	for (i = 0; i < 3 * n; i++)
		rgb[i] = clamp01(rgb[i]);
	return 0;
}

/*
 * Rows r0 .. r1 of the frame: first the pixels the tables answer (fully
 * covered, when exact and off a ragged step) and the uncovered ones (the
 * background: v * 0 + bg * 1 is bg for any v in [0, 1]), then the rest,
 * gathered, in one display_transform() and blended as display.h says.
 */
static int rows(const struct display *d, const struct image *lin, struct image *out, int x0, int y0,
		int r0, int r1, struct error *err)
{
	const struct display_codes *dc = &d->codes;
	size_t w = (size_t)lin->width, nc = (size_t)lin->channels, npend = 0, k;
	float bg[3], bg_shown[3], grid[256], *pend = NULL;
	size_t *where = NULL;
	int x, y, c, rc = -1;

	for (c = 0; c < 3; c++) {
		bg[c] = clamp01(d->background[c]);
		bg_shown[c] = to_u8_grid(bg[c]);
	}
	for (k = 0; k < 256; k++)
		grid[k] = (float)k / 255.0f;
	for (y = r0; y < r1; y++)
		for (x = 0; x < (int)w; x++) {
			const float *p = lin->data + ((size_t)y * w + (size_t)x) * nc;
			float a = nc >= 4 ? clamp01(p[3]) : 1.0f;

			npend += a > 0.0f && !(a == 1.0f && dc->exact && display_codes_of(dc, 0, p[0]) >= 0 &&
					       display_codes_of(dc, 1, p[1]) >= 0 && display_codes_of(dc, 2, p[2]) >= 0);
		}
	if (npend) {
		pend = malloc(npend * 3 * sizeof(float));
		where = malloc(npend * sizeof(size_t));
		if (!pend || !where) {
			error_set(err, ERR_NOMEM, "display: out of memory for %zu pixels", npend);
			goto done;
		}
	}
	npend = 0;
	for (y = r0; y < r1; y++) {
		const float *src = lin->data + (size_t)y * w * nc;
		float *dst = image_at(out, x0, y0 + y);

		for (x = 0; x < (int)w; x++, src += nc, dst += 3) {
			float a = nc >= 4 ? clamp01(src[3]) : 1.0f;
			/* un-premultiply; an uncovered pixel's colour is never shown */
			float inv = nc >= 4 ? (a > 0 ? 1.0f / a : 0.0f) : 1.0f;

			int code[3] = { -1, -1, -1 };

			if (a == 0.0f) {
				for (c = 0; c < 3; c++)
					dst[c] = bg_shown[c];
				continue;
			}
			if (a == 1.0f && dc->exact)
				for (c = 0; c < 3; c++)
					code[c] = display_codes_of(dc, c, src[c]);
			if (code[0] >= 0 && code[1] >= 0 && code[2] >= 0) {
				for (c = 0; c < 3; c++)
					dst[c] = grid[code[c]];
			} else {
				for (c = 0; c < 3; c++)
					pend[3 * npend + (size_t)c] = src[c] * inv;
				where[npend++] = (size_t)y * w + (size_t)x;
			}
		}
	}
	if (npend && display_transform(d, pend, npend, err))
		goto done;
	for (k = 0; k < npend; k++) {
		size_t i = where[k];
		float a = nc >= 4 ? clamp01(lin->data[i * nc + 3]) : 1.0f;
		float *dst = image_at(out, x0 + (int)(i % w), y0 + (int)(i / w));

		for (c = 0; c < 3; c++)
			dst[c] = to_u8_grid(pend[3 * k + (size_t)c] * a + bg[c] * (1.0f - a));
	}
	rc = 0;
done:
	free(pend);
	free(where);
	return rc;
}

static int check_into(const struct image *linear, const struct image *out, int x0, int y0,
		      struct error *err)
{
	if (!linear || !linear->data || linear->channels < 3)
		return error_set(err, ERR_INVALID, "display: a frame needs 3 colour channels, not %d",
				 linear ? linear->channels : 0);
	if (!out || !out->data || out->channels != 3 || x0 < 0 || y0 < 0 ||
	    x0 + linear->width > out->width || y0 + linear->height > out->height)
		return error_set(err, ERR_INVALID, "display: a %dx%d frame does not fit at (%d, %d)",
				 linear->width, linear->height, x0, y0);
	return 0;
}

int display_apply_rows(const struct display *d, const struct image *linear, struct image *out,
		       int x0, int y0, int r0, int r1, struct error *err)
{
	if (check_into(linear, out, x0, y0, err))
		return -1;
	r0 = r0 > 0 ? r0 : 0;
	r1 = r1 < linear->height ? r1 : linear->height;
	return r0 < r1 ? rows(d, linear, out, x0, y0, r0, r1, err) : 0;
}

int display_bands(int height, int threads)
{
	/* a few per thread, so that a band full of edges does not hold the others up */
	int n = 4 * (threads > 0 ? threads : omp_get_max_threads());

	return n < height ? n : height > 0 ? height : 1;
}

int display_apply_into(const struct display *d, const struct image *linear, struct image *out,
		       int x0, int y0, int threads, struct error *err)
{
	struct error *errs;
	int h, b, nbands;

	if (check_into(linear, out, x0, y0, err))
		return -1;
	if (threads <= 0)
		threads = omp_get_max_threads();
	h = linear->height;
	nbands = display_bands(h, threads);
	errs = calloc((size_t)nbands, sizeof(*errs));
	if (!errs)
		return error_set(err, ERR_NOMEM, "display: out of memory");
	#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
	for (b = 0; b < nbands; b++)
		rows(d, linear, out, x0, y0, (int)((long)h * b / nbands), (int)((long)h * (b + 1) / nbands),
		     &errs[b]);
	/* the lowest band's error: the message does not depend on scheduling */
	for (b = 0; b < nbands; b++)
		if (errs[b].code != ERR_OK) {
			error_set(err, errs[b].code, "%s", errs[b].msg);
			free(errs);
			return -1;
		}
	free(errs);
	return 0;
}

int display_apply(const struct display *d, const struct image *linear, struct image *out,
		  struct error *err)
{
	out->width = out->height = out->channels = 0;
	out->data = NULL;
	if (!linear || !linear->data || linear->channels < 3)
		return error_set(err, ERR_INVALID, "display: a frame needs 3 colour channels, not %d",
				 linear ? linear->channels : 0);
	if (image_alloc(out, linear->width, linear->height, 3, err))
		return -1;
	if (display_apply_into(d, linear, out, 0, 0, 0, err)) {
		image_release(out);
		return -1;
	}
	return 0;
}

void display_describe(const struct display *d, char *out, size_t size)
{
	snprintf(out, size, "%s / %s, exposure %+.1f EV, filmic", d->display, d->view,
		 (double)d->exposure_ev);
}
