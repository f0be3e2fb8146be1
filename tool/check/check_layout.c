/*
 * check_layout.c - does the map belong to these UVs?  A map whose layout
 * does not match the mesh's UVs (flipped in v, from another UV set, from
 * an older unwrap) is the most common reason a "correct" texture renders
 * wrong.
 *
 * For a map checked with a mesh, the map is reduced to four square grids
 * over the UV square, G, 3G/4, G/2 and 3G/8 texels across with G =
 * layout.grid (256) or the map's size if smaller: the islands, borders and
 * seams the comparison reads are coarse, so the check costs a fraction of
 * the map's decode, and the scales between them catch gutters and painted
 * margins of different widths.  On each grid measure_layout_grid() reads
 * the map as given and flipped in u, in v and in both against the UV
 * raster, the seams and, for AO maps, a quick bake;
 * measure_layout_fit() combines them.  Two findings:
 *   layout.flip  a flipped reading fits better than the map as given by at
 *                least layout.flip_margin, and fits (at least layout.min_fit);
 *   layout.fit   no reading fits (the best is below layout.min_fit).
 * A material that repeats its map (an MTL's -s other than 1, a tiling
 * cloth) does not follow its islands: it is not measured, and says so.
 * A material that reads its maps mirrored (an asset's uv_flip, an MTL's
 * -s -1) has that reading as its "as given" one, and flips are named
 * relative to it.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "check/checks.h"
#include "check/measure.h"
#include "core/resample.h"
#include "scene/uv_seams.h"

#define LAYOUT_GRIDS 4
static const int grid_eighths[LAYOUT_GRIDS] = { 8, 6, 4, 3 };

/* What the artist turns the map by to read it as reading f. */
static const char *const reading_fix[LAYOUT_NREADINGS] = {
	"", "flip the map left to right", "flip the map upside down", "turn the map by 180 degrees"
};

/*
 * The map on the square g x g grid, into grid (channels interleaved): a
 * colour map's thumbnail (display-referred RGB, box-filtered: colours as
 * the eye compares them), a normal map's tilt sqrt(x^2 + y^2) (unchanged
 * by the tangent frame's turn or mirror across a UV seam), a data map's
 * values.  Returns the channel count, -1 on error.  The thumbnail is at
 * most 256 across (checks.c), so layout.grid above 256 adds nothing for
 * colour maps.
 */
static int grid_map(const struct map_state *s, int g, float *grid, struct error *err)
{
	const struct image *t = &s->out->thumbnail;
	size_t i, n;
	float *src = NULL, *dst;
	int c, w, h, nc, rc = -1;

	if (s->tex.is_color && t->data && t->channels == 3) {
		w = t->width;
		h = t->height;
		nc = 3;
	} else {
		w = s->w;
		h = s->h;
		nc = 1;
	}
	n = (size_t)w * (size_t)h;
	dst = malloc((size_t)g * (size_t)g * sizeof(float));
	/* a data map's plane is read where it lies (NaN there makes the measure say so) */
	if (nc == 3 || s->normals)
		src = malloc(n * sizeof(float));
	if (!dst || ((nc == 3 || s->normals) && !src)) {
		error_set(err, ERR_NOMEM, "'%s': out of memory", s->in->display);
		goto cleanup;
	}
	for (c = 0; c < nc; c++) {
		for (i = 0; src && i < n; i++) {
			if (nc == 3) {
				src[i] = t->data[3 * i + (size_t)c];
			} else {
				const float *q = s->normals + 3 * i;
				src[i] = sqrtf(q[0] * q[0] + q[1] * q[1]);
			}
		}
		if (resample_plane(src ? src : s->lum, w, h, dst, g, g, RESAMPLE_BILINEAR, err))
			goto cleanup;
		for (i = 0; i < (size_t)g * (size_t)g; i++)
			grid[i * (size_t)nc + (size_t)c] = dst[i];
	}
	rc = nc;
cleanup:
	free(src);
	free(dst);
	return rc;
}

static size_t selected_triangles(const struct check_input *in)
{
	size_t t, n = 0;

	if (!in->tri_selected)
		return in->mesh->ntris;
	for (t = 0; t < in->mesh->ntris; t++)
		n += in->tri_selected[t] != 0;
	return n;
}

static int not_measured(struct map_state *s, const char *why, struct error *err)
{
	return check_file_add_not_measured(s->out, s->in->display, "layout", NAN, err, "not measured: %s",
					   why);
}

/*
 * Coverage on a g x g grid from a w x h one: a grid texel is covered when
 * any source texel whose centre falls in it is.  From the map's own UV
 * raster (conservative at the map's size) to the top grid, then from the
 * top grid to the smaller ones: what conservative rasterization at g would
 * say, without rasterizing the mesh again.
 */
static int reduce_coverage(const uint8_t *src, int w, int h, int g, uint8_t *cov, const char *display,
			   struct error *err)
{
	int *col = malloc((size_t)w * sizeof(int)), x, y;

	if (!col)
		return error_set(err, ERR_NOMEM, "'%s': out of memory", display);
	for (x = 0; x < w; x++)
		col[x] = (int)((long long)x * g / w);
	memset(cov, 0, (size_t)g * (size_t)g);
	for (y = 0; y < h; y++) {
		const uint8_t *row = src + (size_t)y * (size_t)w;
		uint8_t *out = cov + (size_t)((long long)y * g / h) * (size_t)g;

		for (x = 0; x < w; x++)
			out[col[x]] |= row[x] != 0;
	}
	free(col);
	return 0;
}

/* Selected triangles with a UV outside [0, 1]: the map repeats over them. */
static size_t triangles_outside(const struct check_input *in)
{
	const float *uv = in->mesh->corner_uvs;
	size_t t, n = 0;
	int k;

	for (t = 0; t < in->mesh->ntris; t++) {
		int out = 0;

		if (in->tri_selected && !in->tri_selected[t])
			continue;
		for (k = 0; k < 6; k++)
			out |= uv[6 * t + (size_t)k] < 0.0f || uv[6 * t + (size_t)k] > 1.0f;
		n += (size_t)out;
	}
	return n;
}

/* Plane-by-plane resample of a c-channel interleaved grid from sg to g texels across. */
static int resample_grid(const float *src, int sg, float *dst, int g, int c, const char *display,
			 struct error *err)
{
	float *a = malloc((size_t)sg * (size_t)sg * sizeof(float)), *b = malloc((size_t)g * (size_t)g * sizeof(float));
	size_t i;
	int k, rc = 0;

	if (!a || !b) {
		free(a);
		free(b);
		return error_set(err, ERR_NOMEM, "'%s': out of memory", display);
	}
	for (k = 0; k < c && !rc; k++) {
		for (i = 0; i < (size_t)sg * (size_t)sg; i++)
			a[i] = src[i * (size_t)c + (size_t)k];
		rc = resample_plane(a, sg, sg, b, g, g, RESAMPLE_BILINEAR, err);
		for (i = 0; !rc && i < (size_t)g * (size_t)g; i++)
			dst[i * (size_t)c + (size_t)k] = b[i];
	}
	free(a);
	free(b);
	return rc;
}

/*
 * One grid g across, measured: the map reduced from the top grid, the bake
 * resampled, the coverage reduced from the top grid's and the seams
 * sampled at g.
 */
static int measure_grid(struct map_state *s, const float *top_map, int top, const float *top_bake,
			int bake_size, const uint8_t *top_cov, int channels, int g, const struct uv_seam *seams,
			size_t nseams, struct layout_grid_result *res, uint8_t *cov, struct error *err)
{
	struct layout_input li;
	float *map = (float *)top_map, *bake = NULL, *xy = NULL;
	size_t npairs = 0;
	int rc = -1;

	if (g != top && !(map = malloc((size_t)g * (size_t)g * (size_t)channels * sizeof(float)))) {
		error_set(err, ERR_NOMEM, "'%s': out of memory", s->in->display);
		goto cleanup;
	}
	if (top_bake && !(bake = malloc((size_t)g * (size_t)g * sizeof(float)))) {
		error_set(err, ERR_NOMEM, "'%s': out of memory", s->in->display);
		goto cleanup;
	}
	if ((g != top && resample_grid(top_map, top, map, g, channels, s->in->display, err)) ||
	    (top_bake && resample_grid(top_bake, bake_size, bake, g, 1, s->in->display, err)))
		goto cleanup;
	if (reduce_coverage(top_cov, top, top, g, cov, s->in->display, err) ||
	    uv_seam_samples(seams, nseams, g, g, 1.0f, &xy, &npairs, err))
		goto cleanup;
	memset(&li, 0, sizeof(li));
	li.map = map;
	li.w = li.h = g;
	li.channels = channels;
	li.coverage = cov;
	/* a seam sample one texel inside its triangle reads the island, not the gutter the reduction mixes in */
	li.seam_xy = xy;
	li.nseam_pairs = npairs;
	li.bake = bake;
	rc = measure_layout_grid(&li, res, err);
cleanup:
	if (map != top_map)
		free(map);
	free(bake);
	free(xy);
	return rc;
}

static int report(struct map_state *s, const struct layout_result *r, struct error *err)
{
	double min_fit = rule_get(s->in->rules, P_LAYOUT_MIN_FIT);
	double margin = rule_get(s->in->rules, P_LAYOUT_FLIP_MARGIN);
	/* "as given" is as the material reads the map: mirrored where its uv_flip says */
	int flip = s->in->uv_flip & 3, rel = r->best ^ flip;
	double given = r->fit[flip], best = r->fit[r->best];
	char also[128] = "";
	struct finding *f = NULL;
	int mirror;

	if (isnan(best))
		return not_measured(s, "the layout shows no background, borders or seams to compare with", err);
	/* the flips the layout cannot tell apart from the best reading */
	for (mirror = 1; mirror < LAYOUT_NREADINGS; mirror++)
		if (r->symmetric & (1u << mirror)) {
			snprintf(also, sizeof(also), "; %s reads the same: the layout is mirror-symmetric",
				 layout_reading_name(rel ^ mirror));
			break;
		}
	if (rel != LAYOUT_AS_GIVEN && !isnan(margin) && best - given >= margin &&
	    (isnan(min_fit) || best >= min_fit)) {
		f = check_report(s, "layout.flip", P_LAYOUT_FLIP_MARGIN, best - given, margin, err,
				 "the map fits these UVs %s%s (fit %.2f vs %.2f as given, margin %.2f%s): %s, or fix the mesh's UVs",
				 layout_reading_name(rel), flip ? " (after the material's uv_flip)" : "", best, given,
				 margin, also, reading_fix[rel]);
	} else if (!isnan(min_fit) && best < min_fit) {
		f = check_report(s, "layout.fit", P_LAYOUT_MIN_FIT, best, min_fit, err,
				 "no reading of the map fits these UVs (best %.2f, %s; limit %.2f): is it made for another UV set, an older unwrap or another mesh?",
				 best, layout_reading_name(rel), min_fit);
	}
	return !f && err->code ? -1 : 0;
}

int check_layout(struct map_state *s, struct error *err)
{
	const struct check_input *in = s->in;
	struct check_measurements *m = &s->out->m;
	struct layout_grid_result grids[LAYOUT_GRIDS];
	struct layout_result r;
	struct uv_seam *seams = NULL;
	struct error why = ERROR_INIT;
	float *bake = NULL, *map = NULL;
	uint8_t *cov = NULL, *top_cov = NULL;
	size_t nseams = 0, outside;
	int size = (int)rule_get(in->rules, P_LAYOUT_GRID), top, bake_size, channels, ngrids = 0, i, f, t;
	int rc = -1;
	unsigned symmetric = 0;
	char msg[256];

	if (!check_enabled(in->rules, "layout") || !in->mesh || !in->mesh->corner_uvs || !s->coverage ||
	    (!s->lum && !s->normals))
		return 0;
	if ((in->uv_scale[0] != 0.0f && in->uv_scale[0] != 1.0f) ||
	    (in->uv_scale[1] != 0.0f && in->uv_scale[1] != 1.0f)) {
		snprintf(msg, sizeof(msg),
			 "the material repeats the map %g x %g times over its UVs (-s in the MTL): a tiling map does not follow the UV islands",
			 in->uv_scale[0], in->uv_scale[1]);
		return not_measured(s, msg, err);
	}
	/*
	 * a map that tiles over UVs outside [0, 1] follows no islands; a stray
	 * triangle or two just past the square's edge is common and harmless,
	 * a tiling or UDIM layout has most of its triangles outside: more than
	 * 1% outside is not measured
	 */
	if ((outside = triangles_outside(in)) * 100 > selected_triangles(in)) {
		snprintf(msg, sizeof(msg),
			 "%zu of the material's %zu triangles have UVs outside [0, 1]: the map repeats over them, so it does not follow UV islands",
			 outside, selected_triangles(in));
		return not_measured(s, msg, err);
	}
	/* square grids over the UV square, so the map can also be read turned by 90 degrees (chance) */
	top = s->w > s->h ? s->w : s->h;
	top = top < size ? top : size;
	cov = malloc((size_t)top * (size_t)top);
	top_cov = malloc((size_t)top * (size_t)top);
	map = malloc((size_t)top * (size_t)top * 3 * sizeof(float));
	if (!cov || !top_cov || !map) {
		error_set(err, ERR_NOMEM, "'%s': out of memory", in->display);
		goto cleanup;
	}
	if (reduce_coverage(s->coverage, s->w, s->h, top, top_cov, in->display, err))
		goto cleanup;
	if ((channels = grid_map(s, top, map, err)) < 0)
		goto cleanup;
	if (uv_seams_find(in->mesh, in->tri_selected, &seams, &nseams, err))
		goto cleanup;
	/* AO is smooth: a bake at half the top grid, resampled to each grid, costs a quarter */
	bake_size = top / 2 > 16 ? top / 2 : top;
	if (in->role == MAP_AO && rule_get(in->rules, P_LAYOUT_BAKE) > 0 &&
	    check_quick_bake_at(s, bake_size, bake_size, 1, &bake, err))
		goto cleanup;
	for (i = 0; i < LAYOUT_GRIDS; i++) {
		int g = top * grid_eighths[i] / 8;

		if (g < 16)
			break;
		if (measure_grid(s, map, top, bake, bake_size, top_cov, channels, g, seams, nseams, &grids[ngrids],
				 cov, &why)) {
			/* out of memory fails the file (cmd_check names it); a map the measure cannot read is not measured */
			if (why.code == ERR_NOMEM || why.code == ERR_INTERNAL) {
				error_set(err, why.code, "%s", why.msg);
				goto cleanup;
			}
			rc = not_measured(s, why.msg, err);
			goto cleanup;
		}
		if (i == 0) {
			if (grids[0].uniform) {
				rc = not_measured(s, "the map holds one value over 90% of its texels: it shows no layout", err);
				goto cleanup;
			}
			symmetric = layout_symmetry(cov, g, g);
		}
		ngrids++;
	}
	if (!ngrids) {
		rc = not_measured(s, "the map is too small to compare with a layout (under 16 texels)", err);
		goto cleanup;
	}
	measure_layout_fit(grids, ngrids, symmetric, &r);
	m->has_layout = 1;
	m->layout_best = (int)r.best;
	m->layout_symmetric = (int)r.symmetric;
	for (f = 0; f < LAYOUT_NREADINGS; f++) {
		m->layout_fit[f] = r.fit[f];
		for (t = 0; t < LAYOUT_NTERMS; t++)
			m->layout_term[f][t] = r.excess[f][t];
	}
	rc = report(s, &r, err);
cleanup:
	free(cov);
	free(top_cov);
	free(map);
	free(bake);
	free(seams);
	return rc;
}
