/*
 * check_sharpness.c - blurry face maps (Secret #3: "avoid blurry maps on
 * faces, have detail in the diffuse map, crazy detail in the normal map").
 *
 * The effective resolution (measure_sharpness: the fraction of the map's
 * nominal resolution that carries real detail, along u and v; m / n along
 * an axis enlarged from m texels, whatever the filter) of a diffuse map's
 * linear luminance or of a normal map's slopes, measured for the map and
 * per tile of TILE texels; the normal map's detail strength (RMS slope of
 * its finest octave).  When the map is below the limit, the heat map marks
 * the tiles that are (an upscaled base under a crisp decal shows where the
 * base is).  A map the measure cannot read (too small, flat) is "not
 * measured", never guessed; so is an axis whose detail lies under the
 * map's 8-bit rounding noise ("effective resolution not measured along
 * v"), while the other axis is still judged (both: "effective resolution
 * not measured").
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "check/checks.h"
#include "check/measure.h"

/*
 * 64 texels: 16 x 16 tiles on a 1024 map, each followed down five octaves
 * (to 4 x 4 texels), enough for the blur part's three (band_energy.h).
 */
#define TILE 64

static int not_measured(struct map_state *s, const struct error *why, struct error *err)
{
	return check_file_add_not_measured(s->out, s->in->display, "sharpness", NAN, err, "not measured: %s",
					   why->msg);
}

/* "0.52", or "not measured" for an axis under the rounding noise. */
static void axis_text(const struct check_measurements *m, int axis, char *out, size_t size)
{
	if (m->effective_resolution_axis[axis])
		snprintf(out, size, "%.2f", m->effective_resolution_uv[axis]);
	else
		snprintf(out, size, "not measured");
}

/*
 * Marks the counted texels of every tile below the limit; their bounding
 * box into b.  As check_heat per texel, in the same order (a heat cell's
 * float sum takes its additions in the order it always did: a run of
 * texels in one cell adds in a register and stores once, the same float
 * additions), with the rows' pointers taken once; a row's first and last
 * counted texels give the box what all of them would.
 */
static void heat_soft_tiles(struct map_state *s, const struct sharpness_tiles *t, double limit,
			    struct bbox *b)
{
	int tx, ty, x, y;

	bbox_init(b);
	for (ty = 0; ty < t->ny; ty++)
		for (tx = 0; tx < t->nx; tx++) {
			float r = t->resolution[ty * t->nx + tx];
			int x0 = tx * t->tile, x1 = (tx + 1) * t->tile < s->w ? (tx + 1) * t->tile : s->w;
			int y1 = (ty + 1) * t->tile < s->h ? (ty + 1) * t->tile : s->h;

			if (!(r < limit))
				continue;
			for (y = ty * t->tile; y < y1; y++) {
				size_t row = (size_t)y * (size_t)s->w;
				const uint8_t *m = s->mask ? s->mask + row : NULL;
				uint8_t *fl = s->heat && s->flagged ? s->flagged + row : NULL;
				float *heat = s->heat ? s->heat + (size_t)s->thumb_y[y] * (size_t)s->tw : NULL;
				float *cell = NULL, sum = 0.0f;
				int first = -1, last = -1;

				for (x = x0; x < x1; x++) {
					if (m && !m[x])
						continue;
					if (fl)
						fl[x] = 1;
					if (heat && heat + s->thumb_x[x] != cell) {
						if (cell)
							*cell = sum;
						cell = heat + s->thumb_x[x];
						sum = *cell;
					}
					sum += 1.0f;
					first = first < 0 ? x : first;
					last = x;
				}
				if (cell)
					*cell = sum;
				if (first >= 0) {
					bbox_add(b, first, y);
					bbox_add(b, last, y);
				}
			}
		}
}

/* " (enlarged from 512x1024)" when either axis was, else "". */
static void enlarged_note(const struct map_state *s, const struct sharpness_result *r, char *out,
			  size_t size)
{
	const struct sharpness_axis *u = &r->axis[0], *v = &r->axis[1];

	if (!u->resampled && !v->resampled) {
		out[0] = '\0';
		return;
	}
	snprintf(out, size, " (enlarged from %dx%d%s)", u->resampled ? u->source : s->w,
		 v->resampled ? v->source : s->h,
		 (u->resampled && u->nearest) || (v->resampled && v->nearest) ? " by pixel replication" : "");
}

int check_sharpness(struct map_state *s, struct error *err)
{
	struct check_measurements *m = &s->out->m;
	double min_res = rule_get(s->in->rules, P_SHARPNESS_MIN_RESOLUTION);
	double min_detail = rule_get(s->in->rules, P_SHARPNESS_MIN_NORMAL_DETAIL);
	struct sharpness_result r;
	struct sharpness_tiles tiles;
	struct error why = ERROR_INIT;
	int is_normal = s->in->role == MAP_NORMAL, rc = -1, a;

	if (!check_enabled(s->in->rules, "sharpness"))
		return 0;
	if (is_normal && s->normals) {
		if (measure_normal_sharpness_tiles(s->normals, s->w, s->h, s->mask, TILE, &r, &tiles, &why))
			return not_measured(s, &why, err);
		m->has_normal_detail = r.nbands > 0;
		m->normal_detail_strength = r.nbands > 0 ? sqrt(r.band_energy[0]) : 0;
	} else if (s->tex.is_color && s->lum) {
		if (measure_sharpness_rounded(s->lum, s->w, s->h, s->mask, TILE, s->rounding, &r, &tiles, &why))
			return not_measured(s, &why, err);
	} else {
		return 0;
	}
	/*
	 * An axis under the rounding noise (measure_sharpness_rounded: its
	 * reading NAN, effective_resolution the other's) is not measured and
	 * says so; the other axis is still judged, so a map soft along u and
	 * flat along v does not pass unjudged.  Neither axis: the map is
	 * neither a pass nor a soft-map failure.
	 */
	if (r.axis[0].no_detail && r.axis[1].no_detail) {
		sharpness_tiles_release(&tiles);
		return check_file_add_not_measured(s->out, s->in->display, "sharpness", min_res, err,
						   "effective resolution not measured: no detail above the 8-bit rounding noise");
	}
	if ((r.axis[0].no_detail || r.axis[1].no_detail) &&
	    check_file_add_not_measured(s->out, s->in->display, "sharpness", min_res, err,
					"effective resolution not measured along %s: no detail above the 8-bit rounding noise; judged along %s alone",
					r.axis[0].no_detail ? "u" : "v", r.axis[0].no_detail ? "v" : "u"))
		goto cleanup;
	m->has_effective_resolution = 1;
	m->effective_resolution = r.effective_resolution;
	for (a = 0; a < 2; a++) {
		m->effective_resolution_axis[a] = !r.axis[a].no_detail;
		m->effective_resolution_uv[a] = r.effective_resolution_uv[a];
	}
	if (!isnan(min_res) && r.effective_resolution < min_res) {
		struct finding *f;
		struct bbox box;
		char note[96], u[24], v[24], like[48];

		enlarged_note(s, &r, note, sizeof(note));
		axis_text(m, 0, u, sizeof(u));
		axis_text(m, 1, v, sizeof(v));
		if (r.axis[1].no_detail)
			snprintf(like, sizeof(like), "%.0f-texel-wide", s->w * r.effective_resolution_uv[0]);
		else if (r.axis[0].no_detail)
			snprintf(like, sizeof(like), "%.0f-texel-tall", s->h * r.effective_resolution_uv[1]);
		else
			snprintf(like, sizeof(like), "%.0fx%.0f", s->w * r.effective_resolution_uv[0],
				 s->h * r.effective_resolution_uv[1]);
		f = check_report(s, "sharpness", P_SHARPNESS_MIN_RESOLUTION, r.effective_resolution, min_res,
				 err, "effective resolution %.2f of nominal (u %s, v %s): the %s carries the detail of a %s map in a %dx%d file%s (limit %.2f); paint crunchy detail and let the lighting soften it",
				 r.effective_resolution, u, v, is_normal ? "normal map" : "map", like, s->w, s->h,
				 note, min_res);
		if (!f && err->code)
			goto cleanup;
		if (f) {
			heat_soft_tiles(s, &tiles, min_res, &box);
			check_region(f, &box);
		}
	}
	if (is_normal && m->has_normal_detail && !isnan(min_detail) &&
	    m->normal_detail_strength < min_detail &&
	    !check_report(s, "sharpness.normal_detail", P_SHARPNESS_MIN_NORMAL_DETAIL,
			  m->normal_detail_strength, min_detail, err,
			  "normal detail strength %.4f (RMS slope of the finest octave), below %.4f: \"crazy detail in the normal map\" is missing",
			  m->normal_detail_strength, min_detail) && err->code)
		goto cleanup;
	rc = 0;
cleanup:
	sharpness_tiles_release(&tiles);
	return rc;
}
