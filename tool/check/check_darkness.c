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

static int is_dark(const struct map_state *s, size_t i, const void *level)
{
	return s->albedo_mask[i] && isfinite(s->lum[i]) && s->lum[i] < *(const double *)level;
}

int check_darkness(struct map_state *s, struct error *err)
{
	struct check_measurements *m = &s->out->m;
	double level = rule_get(s->in->rules, P_DARKNESS_LEVEL);
	double limit = rule_get(s->in->rules, P_DARKNESS_MAX_FRACTION);
	size_t i, n = (size_t)s->w * (size_t)s->h, dark = 0, counted = 0;
	int x, y;
	uint8_t *dark_texels;
	struct finding *f;

	if (!s->tex.is_color || !s->lum || isnan(level))
		return 0;
	for (i = 0; i < n; i++) {
		if (!s->albedo_mask[i] || !isfinite(s->lum[i]))
			continue;
		counted++;
		dark += s->lum[i] < level;	/* is_dark() */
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

		for (x = 0; x < s->w;) {
			int tx = s->thumb_x[x], run = 0;

			for (; x < s->w && s->thumb_x[x] == tx; x++, i++) {
				dark_texels[i] = (uint8_t)is_dark(s, i, &level);
				if (dark_texels[i]) {
					s->flagged[i] = 1;
					run++;
				}
			}
			heat[tx] += (float)run;
		}
	}
	check_regions_marked(s, f, dark_texels, err);
	free(dark_texels);
	return err->code ? -1 : 0;
}
