/*
 * uv_raster.c - conservative UV rasterization (see uv_raster.h).
 *
 * Each triangle visits the texels of its UV bounding box; a texel is
 * touched when the triangle and the texel square intersect (separating
 * axis test: the square's two axes and the triangle's three edge normals).
 * Every sample position of a touched texel is ranked against the
 * triangle: inside by the top-left fill rule first, then by distance to
 * the triangle's nearest point, ties to the lower triangle index.  The
 * best triangle wins the sample, so shared edges leave no gaps and no
 * sample belongs to two triangles.  Distances are computed in double in
 * texel units, so the ranking does not depend on the map's size.
 *
 * Bands of rows are rasterized in parallel, each with its triangles in
 * index order (uv_triangle.h), so the result is that of one pass over the
 * triangles, for any thread count.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "scene/uv_raster.h"
#include "scene/uv_triangle.h"

/* Closest point on segment ab to p, squared distance returned, parameter in *s. */
static double seg_closest(double ax, double ay, double bx, double by, double px, double py,
			  double *s)
{
	double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy, t = 0.0;

	if (len2 > 0.0) {
		t = ((px - ax) * dx + (py - ay) * dy) / len2;
		t = t < 0.0 ? 0.0 : t > 1.0 ? 1.0 : t;
	}
	*s = t;
	dx = ax + t * dx - px;
	dy = ay + t * dy - py;
	return dx * dx + dy * dy;
}

/*
 * Barycentrics (of corners 1 and 2, in the triangle's own corner order) of
 * the point of t nearest to p, and the squared distance.
 */
static double nearest_point(const struct uv_triangle *t, double px, double py, double area2,
			    double *b1, double *b2)
{
	double e0 = uv_triangle_edge(t->x[1], t->y[1], t->x[2], t->y[2], px, py);
	double e1 = uv_triangle_edge(t->x[2], t->y[2], t->x[0], t->y[0], px, py);
	double e2 = uv_triangle_edge(t->x[0], t->y[0], t->x[1], t->y[1], px, py);
	double best = DBL_MAX, s, d;
	double w[3] = { 0 };
	int k;

	if (e0 >= 0.0 && e1 >= 0.0 && e2 >= 0.0) {
		w[1] = e1 / area2;
		w[2] = e2 / area2;
		best = 0.0;
	} else {
		for (k = 0; k < 3; k++) {
			int n = (k + 1) % 3;
			d = seg_closest(t->x[k], t->y[k], t->x[n], t->y[n], px, py, &s);
			if (d < best) {
				best = d;
				w[0] = w[1] = w[2] = 0.0;
				w[k] = 1.0 - s;
				w[n] = s;
			}
		}
	}
	if (t->flipped) {	/* report in the mesh's corner order */
		*b1 = w[2];
		*b2 = w[1];
	} else {
		*b1 = w[1];
		*b2 = w[2];
	}
	return best;
}

/* A triangle's UV bounds in texels, found once (touches_square runs per texel). */
struct uv_bounds {
	double minx, maxx, miny, maxy;
};

static double min3(double a, double b, double c)
{
	double m = a < b ? a : b;

	return m < c ? m : c;
}

static double max3(double a, double b, double c)
{
	double m = a > b ? a : b;

	return m > c ? m : c;
}

/* Does the triangle (bounds bb) intersect the square [x0, x0+1] x [y0, y0+1]? */
static int touches_square(const struct uv_triangle *t, const struct uv_bounds *bb, double x0, double y0)
{
	int k;

	if (bb->maxx < x0 || bb->minx > x0 + 1.0 || bb->maxy < y0 || bb->miny > y0 + 1.0)
		return 0;
	for (k = 0; k < 3; k++) {
		int n = (k + 1) % 3;
		/* The square is outside this edge when all four corners are. */
		if (uv_triangle_edge(t->x[k], t->y[k], t->x[n], t->y[n], x0, y0) < 0.0 &&
		    uv_triangle_edge(t->x[k], t->y[k], t->x[n], t->y[n], x0 + 1.0, y0) < 0.0 &&
		    uv_triangle_edge(t->x[k], t->y[k], t->x[n], t->y[n], x0, y0 + 1.0) < 0.0 &&
		    uv_triangle_edge(t->x[k], t->y[k], t->x[n], t->y[n], x0 + 1.0, y0 + 1.0) < 0.0)
			return 0;
	}
	return 1;
}

/* A band's interiors (uv_raster_build_recorded), in the order they were found. */
struct interiors {
	struct uv_interior *v;
	size_t n, cap;
};

static int record_interior(struct interiors *in, size_t sample, int32_t mat)
{
	if (in->n == in->cap) {
		size_t cap = in->cap ? 2 * in->cap : 4096;
		struct uv_interior *grown = realloc(in->v, cap * sizeof(*grown));

		if (!grown)
			return -1;
		in->v = grown;
		in->cap = cap;
	}
	in->v[in->n].sample = (uint32_t)sample;
	in->v[in->n++].material = mat;
	return 0;
}

/*
 * Rows [y0, y1) (y up) of the raster: every triangle of the band, in index
 * order, ranked against the samples of the texels it touches.  rank: the
 * band's samples, squared distance in texels of their owner (-1 = inside).
 * With 'in', every (sample, material) whose triangle's interior holds the
 * sample is recorded there; -1 when that runs out of memory.
 */
static int raster_band(const struct mesh *m, const struct uv_triangle_bands *bands, int band,
		       struct uv_raster *r, float *rank, struct interiors *in)
{
	int w = r->width, h = r->height, ss = r->supersample, ss2 = ss * ss;
	int y0 = band * bands->rows, y1 = y0 + bands->rows < h ? y0 + bands->rows : h, x, y;
	size_t k, i, n = (size_t)(y1 - y0) * w * ss2;

	for (i = 0; i < n; i++)
		rank[i] = FLT_MAX;
	for (y = y0; y < y1; y++) {
		struct uv_sample *row = r->samples + (size_t)(h - 1 - y) * w * ss2;
		for (i = 0; i < (size_t)w * ss2; i++) {
			row[i].tri = UV_NO_TRI;
			row[i].b1 = row[i].b2 = 0.0f;
		}
	}
	for (k = bands->start[band]; k < bands->start[band + 1]; k++) {
		size_t t = bands->tris[k];
		int32_t mat = m->tri_material ? m->tri_material[t] : MESH_NO_MATERIAL;
		struct uv_triangle tr;
		struct uv_bounds bb;
		int tx0, tx1, ty0, ty1;

		uv_triangle_setup(m, t, w, h, &tr);
		uv_triangle_texel_box(&tr, w, h, &tx0, &tx1, &ty0, &ty1);
		bb.minx = min3(tr.x[0], tr.x[1], tr.x[2]);
		bb.maxx = max3(tr.x[0], tr.x[1], tr.x[2]);
		bb.miny = min3(tr.y[0], tr.y[1], tr.y[2]);
		bb.maxy = max3(tr.y[0], tr.y[1], tr.y[2]);
		ty0 = ty0 > y0 ? ty0 : y0;
		ty1 = ty1 < y1 - 1 ? ty1 : y1 - 1;
		for (y = ty0; y <= ty1; y++) {
			double xa, xb, ca, cb;
			int xs, xe;

			/* the row's extent, a texel wider each side: touches_square decides */
			uv_triangle_strip_extent(&tr, y, y + 1.0, &xa, &xb);
			if (xa > xb)
				continue;
			xs = xa - 1.0 > tx0 ? (int)floor(xa) - 1 : tx0;
			xe = xb + 1.0 < tx1 ? (int)floor(xb) + 1 : tx1;
			/*
			 * A texel whose centre lies inside the triangle's extent on
			 * the centre line (by more than the rounding of that
			 * extent, 1e-6 texel) touches it: its centre is inside, so
			 * the box test passes and every edge has a corner at or
			 * above 0 by half the edge function's gradient.  Its
			 * touches_square would say 1; it is skipped there.
			 */
			uv_triangle_strip_extent(&tr, y + 0.5, y + 0.5, &ca, &cb);
			ca += 1e-6;
			cb -= 1e-6;
			for (x = xs; x <= xe; x++) {
				int row = h - 1 - y;	/* image row: row 0 on top */
				int sx, sy;

				if (!(x + 0.5 > ca && x + 0.5 < cb) && !touches_square(&tr, &bb, x, y))
					continue;
				for (sy = 0; sy < ss; sy++) {
					for (sx = 0; sx < ss; sx++) {
						/* sub-sample rows also run top to bottom */
						double px = x + (sx + 0.5) / ss;
						double py = y + 1.0 - (sy + 0.5) / ss;
						size_t idx = (((size_t)row * w + x) * ss + sy) * ss + sx;
						size_t at = (((size_t)(y1 - 1 - y) * w + x) * ss + sy) * ss + sx;
						double b1, b2, d2;
						float key = uv_triangle_contains(&tr, px, py) ? -1.0f : 0.0f;

						if (in && key == -1.0f && record_interior(in, idx, mat))
							return -1;

						/* worse than the owner, or both interiors: the earlier one keeps it */
						if (key > rank[at] || (key == -1.0f && rank[at] == -1.0f))
							continue;
						d2 = nearest_point(&tr, px, py, tr.area2, &b1, &b2);
						if (key == 0.0f) {
							key = (float)d2;
							if (!(key < rank[at]))
								continue;	/* ties keep the lower index */
						}
						rank[at] = key;
						r->samples[idx].tri = (uint32_t)t;
						r->samples[idx].b1 = (float)b1;
						r->samples[idx].b2 = (float)b2;
					}
				}
			}
		}
	}
	return 0;
}

static int build(const struct mesh *m, const struct uv_raster_options *opt, int record,
		 struct uv_raster *r, struct error *err)
{
	int w = opt->width, h = opt->height, ss = opt->supersample ? opt->supersample : 1;
	const char *name = mesh_name(m);
	int failed = 0, k;
	struct uv_triangle_bands bands;
	struct interiors *found = NULL;
	size_t nsamples, i;
	int ret = -1;

	memset(r, 0, sizeof(*r));
	memset(&bands, 0, sizeof(bands));
	if (!m->corner_uvs)
		return error_set(err, ERR_FORMAT, "'%s' has no UVs", name);
	if (w <= 0 || h <= 0 || (ss != 1 && ss != 2 && ss != 4))
		return error_set(err, ERR_INVALID, "invalid raster size %dx%d supersample %d", w, h, ss);
	nsamples = (size_t)w * (size_t)h * (size_t)(ss * ss);
	if (record && nsamples > UINT32_MAX)
		return error_set(err, ERR_LIMIT, "'%s': a %dx%d UV raster is too large to record", name, w, h);
	r->samples = malloc(nsamples * sizeof(*r->samples));
	if (!r->samples) {
		error_set(err, ERR_NOMEM, "cannot rasterize '%s' at %dx%d: out of memory", name, w, h);
		goto cleanup;
	}
	r->width = w;
	r->height = h;
	r->supersample = ss;
	if (uv_triangle_bands_build(m, opt->tri_selected, w, h, uv_raster_band_rows(w, h, ss), name,
				    &bands, err))
		goto cleanup;
	r->stats.outside_tris = bands.outside;
	r->stats.degenerate_uv_tris = bands.degenerate_uv;
	r->stats.degenerate_world_tris = bands.degenerate_world;
	if (record && !(found = calloc((size_t)bands.count, sizeof(*found)))) {
		error_set(err, ERR_NOMEM, "cannot rasterize '%s' at %dx%d: out of memory", name, w, h);
		goto cleanup;
	}

	/* OpenMP's default team (all cores, or OMP_NUM_THREADS): the result is the same for any */
	#pragma omp parallel reduction(|:failed)
	{
		float *rank = malloc((size_t)bands.rows * w * (size_t)(ss * ss) * sizeof(*rank));

		failed = !rank;
		#pragma omp for schedule(dynamic, 1)
		for (k = 0; k < bands.count; k++)
			if (rank && !failed)
				failed |= raster_band(m, &bands, k, r, rank, found ? &found[k] : NULL) != 0;
		free(rank);
	}
	/* the bands' interiors in band order: the same list for any thread count */
	for (k = 0; found && !failed && k < bands.count; k++)
		r->ninteriors += found[k].n;
	if (found && !failed && r->ninteriors && !(r->interiors = malloc(r->ninteriors * sizeof(*r->interiors))))
		failed = 1;
	for (k = 0, i = 0; found && !failed && k < bands.count; k++) {
		if (found[k].n)
			memcpy(r->interiors + i, found[k].v, found[k].n * sizeof(*r->interiors));
		i += found[k].n;
	}
	if (failed) {
		error_set(err, ERR_NOMEM, "cannot rasterize '%s' at %dx%d: out of memory", name, w, h);
		goto cleanup;
	}
	for (i = 0; i < (size_t)w * h; i++) {
		int s;
		for (s = 0; s < ss * ss; s++) {
			if (r->samples[i * ss * ss + s].tri != UV_NO_TRI) {
				r->stats.covered_texels++;
				break;
			}
		}
	}
	ret = 0;
cleanup:
	for (k = 0; found && k < bands.count; k++)
		free(found[k].v);
	free(found);
	uv_triangle_bands_release(&bands);
	if (ret)
		uv_raster_release(r);
	return ret;
}

int uv_raster_build(const struct mesh *m, const struct uv_raster_options *opt,
		    struct uv_raster *r, struct error *err)
{
	return build(m, opt, 0, r, err);
}

int uv_raster_build_recorded(const struct mesh *m, const struct uv_raster_options *opt,
			     struct uv_raster *r, struct error *err)
{
	return build(m, opt, 1, r, err);
}

int uv_raster_band_rows(int w, int h, int supersample)
{
	/* 2^18 sample points (1 MB of ranks) per band, and 16 bands at least to share out */
	long rows = (1L << 18) / ((long)w * supersample * supersample);

	if (rows > (h + 15) / 16)
		rows = (h + 15) / 16;
	return rows < 1 ? 1 : (int)rows;
}

void uv_raster_release(struct uv_raster *r)
{
	if (!r)
		return;
	free(r->samples);
	free(r->interiors);
	memset(r, 0, sizeof(*r));
}

int uv_raster_coverage(const struct uv_raster *r, uint8_t *mask)
{
	size_t i, n = (size_t)r->width * r->height;
	int s, ss2 = r->supersample * r->supersample;

	for (i = 0; i < n; i++) {
		mask[i] = 0;
		for (s = 0; s < ss2; s++)
			if (r->samples[i * ss2 + s].tri != UV_NO_TRI)
				mask[i] = 1;
	}
	return 0;
}
