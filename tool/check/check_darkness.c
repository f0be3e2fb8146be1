/*
 * check_darkness.c - unlightable texels: the fraction of the texels that
 * matter whose linear luminance is below the rule's level.  The talk's
 * example: (35/255)^2.2 = 0.0126 gets 25x less ambient light than
 * (151/255)^2.2 = 0.315, so a shadow side painted that dark stays black.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "check/checks.h"

/*
 * The float t with v < t exactly when v < level, for every float v: the
 * loops then compare floats, not each texel converted to double.  With
 * f = (float)level, the nearest float: when f < level no float lies
 * between them, so v < level <=> v <= f <=> v < nextafterf(f, inf); when
 * f >= level, v < level <=> v < f (a float below f is at most the float
 * before f, which is below level, f being the nearest).
 */
static float float_below(double level)
{
	float f = (float)level;

	return (double)f < level ? nextafterf(f, INFINITY) : f;
}

/* Counted (in the albedo mask, finite) and below, as 0/1 without a branch. */
static inline unsigned dark_at(const float *lum, const uint8_t *mask, size_t i, float below)
{
	float v = lum[i];

	return (unsigned)(mask[i] != 0) & (unsigned)isfinite(v) & (unsigned)(v < below);
}

/*
 * One pass over the texels: the counts, each texel's darkness (kept for
 * the regions) and the dark texels per row and thumbnail pixel (runs), so
 * that a map that breaks the limit is not read a second time.  The heat
 * is check_heat(s, x, y, 1) per dark texel, added as runs[] replayed in
 * the pass's order, a thumbnail pixel's run of a row at a time: its count
 * added once is the same float as one 1.0 per texel (whole numbers far
 * below 2^24 add exactly).
 */
int check_darkness(struct map_state *s, struct error *err)
{
	struct check_measurements *m = &s->out->m;
	double level = rule_get(s->in->rules, P_DARKNESS_LEVEL);
	double limit = rule_get(s->in->rules, P_DARKNESS_MAX_FRACTION);
	size_t i, n = (size_t)s->w * (size_t)s->h, dark = 0, counted = 0;
	int x, y, w = s->w, tw = s->tw, rc = 0;
	float below;
	/* locals: the byte stores below may alias any field of s, which would then be reloaded per texel */
	const float *lum = s->lum;
	const uint8_t *am = s->albedo_mask;
	const int *thumb_x = s->thumb_x;
	uint8_t *dark_texels = NULL, *flagged = s->flagged;
	int *runs = NULL;
	struct finding *f;

	if (!s->tex.is_color || !s->lum || isnan(level))
		return 0;
	below = float_below(level);
	dark_texels = malloc(n);
	runs = calloc((size_t)s->h * (size_t)tw, sizeof(*runs));
	if (!dark_texels || !runs) {
		rc = error_set(err, ERR_NOMEM, "'%s': out of memory", s->in->display);
		goto done;
	}
	for (y = 0, i = 0; y < s->h; y++) {
		int *row = runs + (size_t)y * (size_t)tw;

		for (x = 0; x < w;) {
			int tx = thumb_x[x], run = 0;

			for (; x < w && thumb_x[x] == tx; x++, i++) {
				unsigned d = dark_at(lum, am, i, below);

				counted += (size_t)((am[i] != 0) & (isfinite(lum[i]) != 0));
				dark_texels[i] = (uint8_t)d;
				run += (int)d;
			}
			row[tx] = run;
			dark += (size_t)run;
		}
	}
	if (!counted)
		goto done;
	m->has_dark = 1;
	m->dark_level = level;
	m->dark_fraction = (double)dark / (double)counted;
	if (isnan(limit) || m->dark_fraction <= limit)
		goto done;
	f = check_report(s, "darkness", P_DARKNESS_MAX_FRACTION, m->dark_fraction, limit, err,
			 "%.1f%% of texels are below linear %.4g (limit %.1f%%): they get %.0fx less ambient light than mid-grey 0.315",
			 100.0 * m->dark_fraction, level, 100.0 * limit, 0.315 / level);
	if (!f) {
		rc = err->code ? -1 : 0;
		goto done;
	}
	for (i = 0; i + 8 <= n; i += 8) {	/* 8 bytes at a time: an OR is bytewise */
		uint64_t a, b;

		memcpy(&a, flagged + i, 8);
		memcpy(&b, dark_texels + i, 8);
		a |= b;
		memcpy(flagged + i, &a, 8);
	}
	for (; i < n; i++)
		flagged[i] |= dark_texels[i];
	for (y = 0; y < s->h; y++) {
		float *heat = s->heat + (size_t)s->thumb_y[y] * (size_t)tw;
		const int *row = runs + (size_t)y * (size_t)tw;

		/* thumb_x (x * tw / w, tw <= w) takes every value 0..tw-1 in order: one run each */
		for (x = 0; x < tw; x++)
			heat[x] += (float)row[x];
	}
	check_regions_marked(s, f, dark_texels, err);
	rc = err->code ? -1 : 0;
done:
	free(dark_texels);
	free(runs);
	return rc;
}
