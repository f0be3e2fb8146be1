/*
 * check_darkness.c - unlightable texels: the fraction of the texels that
 * matter whose linear luminance is below the rule's level.  The talk's
 * example: (35/255)^2.2 = 0.0126 gets 25x less ambient light than
 * (151/255)^2.2 = 0.315, so a shadow side painted that dark stays black.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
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

int check_darkness(struct map_state *s, struct error *err)
{
	struct check_measurements *m = &s->out->m;
	double level = rule_get(s->in->rules, P_DARKNESS_LEVEL);
	double limit = rule_get(s->in->rules, P_DARKNESS_MAX_FRACTION);
	size_t i, n = (size_t)s->w * (size_t)s->h, dark = 0, counted = 0;
	int x, y, w = s->w;
	float below;
	/* locals: the byte stores below may alias any field of s, which would then be reloaded per texel */
	const float *lum = s->lum;
	const uint8_t *am = s->albedo_mask;
	const int *thumb_x = s->thumb_x;
	uint8_t *dark_texels, *flagged = s->flagged;
	struct finding *f;

	if (!s->tex.is_color || !s->lum || isnan(level))
		return 0;
	below = float_below(level);
	for (i = 0; i < n; i++) {
		counted += (size_t)((am[i] != 0) & (isfinite(lum[i]) != 0));
		dark += dark_at(lum, am, i, below);
	}
	if (!counted)
		return 0;
	m->has_dark = 1;
	m->dark_level = level;
	m->dark_fraction = (double)dark / (double)counted;
	if (isnan(limit) || m->dark_fraction <= limit)
		return 0;
	f = check_report(s, "darkness", P_DARKNESS_MAX_FRACTION, m->dark_fraction, limit, err,
			 "%.1f%% of texels are below linear %.4g (limit %.1f%%): they get %.0fx less ambient light than mid-grey 0.315",
			 100.0 * m->dark_fraction, level, 100.0 * limit, 0.315 / level);
	if (!f)
		return err->code ? -1 : 0;
	dark_texels = malloc(n);
	if (!dark_texels)
		return error_set(err, ERR_NOMEM, "'%s': out of memory", s->in->display);
	/*
	 * check_heat(s, x, y, 1) for each dark texel, a thumbnail pixel's run
	 * of a row at a time: its count added once is the same float as one
	 * 1.0 per texel (whole numbers far below 2^24 add exactly).  The dark
	 * texels are kept for their regions.
	 */
	for (y = 0, i = 0; y < s->h; y++) {
		float *heat = s->heat + (size_t)s->thumb_y[y] * (size_t)s->tw;

		for (x = 0; x < w;) {
			int tx = thumb_x[x], run = 0;

			for (; x < w && thumb_x[x] == tx; x++, i++) {
				unsigned d = dark_at(lum, am, i, below);

				dark_texels[i] = (uint8_t)d;
				flagged[i] |= (uint8_t)d;
				run += (int)d;
			}
			heat[tx] += (float)run;
		}
	}
	check_regions_marked(s, f, dark_texels, err);
	free(dark_texels);
	return err->code ? -1 : 0;
}
