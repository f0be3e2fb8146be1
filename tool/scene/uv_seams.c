/*
 * uv_seams.c - UV seams from the welded triangle list (see uv_seams.h).
 *
 * Every selected triangle contributes its three edges keyed by their
 * sorted vertex indices; after one sort, an edge two triangles share is a
 * run of two records.  Its corners' UVs, matched by vertex index, differ on
 * a seam.  The sort is total (ties broken by triangle and corner), so the
 * seams come out in the same order on every run.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "scene/uv_seams.h"

struct edge_rec {
	uint32_t lo, hi;	/* vertex indices, lo < hi */
	uint32_t tri;
	uint8_t c_lo, c_hi, c_apex;	/* corners 0..2 of tri */
};

static int compare_edges(const void *a, const void *b)
{
	const struct edge_rec *x = a, *y = b;

	if (x->lo != y->lo)
		return x->lo < y->lo ? -1 : 1;
	if (x->hi != y->hi)
		return x->hi < y->hi ? -1 : 1;
	if (x->tri != y->tri)
		return x->tri < y->tri ? -1 : 1;
	return (int)x->c_lo - (int)y->c_lo;
}

static double uv_area2(const float *uv)
{
	return (double)(uv[2] - uv[0]) * (uv[5] - uv[1]) - (double)(uv[4] - uv[0]) * (uv[3] - uv[1]);
}

/* UVs closer than this (a millionth of the square) are the same point. */
#define SAME_UV 1e-6f

static int same_uv(const float *a, const float *b)
{
	return fabsf(a[0] - b[0]) <= SAME_UV && fabsf(a[1] - b[1]) <= SAME_UV;
}

int uv_seams_find(const struct mesh *m, const uint8_t *tri_selected, struct uv_seam **seams,
		  size_t *nseams, struct error *err)
{
	struct edge_rec *e;
	struct uv_seam *out = NULL;
	size_t t, n = 0, i, j, k, cap = 0;

	*seams = NULL;
	*nseams = 0;
	if (!m->corner_uvs)
		return error_set(err, ERR_FORMAT, "the mesh has no UVs");
	e = malloc((3 * m->ntris + 1) * sizeof(*e));
	if (!e)
		return error_set(err, ERR_NOMEM, "out of memory finding UV seams");
	for (t = 0; t < m->ntris; t++) {
		const uint32_t *v = m->tri_verts + 3 * t;

		if ((tri_selected && !tri_selected[t]) || uv_area2(m->corner_uvs + 6 * t) == 0.0)
			continue;
		for (k = 0; k < 3; k++) {
			uint8_t a = (uint8_t)k, b = (uint8_t)((k + 1) % 3);

			if (v[a] == v[b])
				continue;
			e[n].lo = v[a] < v[b] ? v[a] : v[b];
			e[n].hi = v[a] < v[b] ? v[b] : v[a];
			e[n].tri = (uint32_t)t;
			e[n].c_lo = v[a] < v[b] ? a : b;
			e[n].c_hi = v[a] < v[b] ? b : a;
			e[n].c_apex = (uint8_t)((k + 2) % 3);
			n++;
		}
	}
	qsort(e, n, sizeof(*e), compare_edges);
	for (i = 0; i < n; i = j) {
		const float *uv0, *uv1;
		struct uv_seam *s;
		int side;

		for (j = i + 1; j < n && e[j].lo == e[i].lo && e[j].hi == e[i].hi; j++)
			;
		if (j - i != 2)
			continue;
		uv0 = m->corner_uvs + 6 * (size_t)e[i].tri;
		uv1 = m->corner_uvs + 6 * (size_t)e[i + 1].tri;
		if (same_uv(uv0 + 2 * e[i].c_lo, uv1 + 2 * e[i + 1].c_lo) &&
		    same_uv(uv0 + 2 * e[i].c_hi, uv1 + 2 * e[i + 1].c_hi))
			continue;	/* the two sides meet in UV space too: no seam */
		if (*nseams == cap) {
			size_t grown = cap ? 2 * cap : 256;
			struct uv_seam *p = realloc(out, grown * sizeof(*p));

			if (!p) {
				free(out);
				free(e);
				return error_set(err, ERR_NOMEM, "out of memory finding UV seams");
			}
			out = p;
			cap = grown;
		}
		s = &out[(*nseams)++];
		for (side = 0; side < 2; side++) {
			const struct edge_rec *r = &e[i + (size_t)side];
			const float *uv = m->corner_uvs + 6 * (size_t)r->tri;

			s->tri[side] = r->tri;
			memcpy(s->uv[side][0], uv + 2 * r->c_lo, 2 * sizeof(float));
			memcpy(s->uv[side][1], uv + 2 * r->c_hi, 2 * sizeof(float));
			memcpy(s->apex[side], uv + 2 * r->c_apex, 2 * sizeof(float));
		}
	}
	free(e);
	*seams = out;
	return 0;
}

/* One side's point at fraction f of the edge, inset towards the apex, in texels. */
static void seam_point(const struct uv_seam *s, int side, double f, int w, int h, double inset,
		       float *out)
{
	double ax = s->uv[side][0][0] * w, ay = (1.0 - s->uv[side][0][1]) * h;
	double bx = s->uv[side][1][0] * w, by = (1.0 - s->uv[side][1][1]) * h;
	double cx = s->apex[side][0] * w, cy = (1.0 - s->apex[side][1]) * h;
	double px = ax + f * (bx - ax), py = ay + f * (by - ay);
	double ex = bx - ax, ey = by - ay, len = sqrt(ex * ex + ey * ey);
	double nx, ny, height, d;

	if (len > 0.0) {
		/* the edge's normal, turned towards the apex */
		nx = -ey / len;
		ny = ex / len;
		height = (cx - ax) * nx + (cy - ay) * ny;
		if (height < 0.0) {
			nx = -nx;
			ny = -ny;
			height = -height;
		}
		d = inset < height / 3.0 ? inset : height / 3.0;
		px += d * nx;
		py += d * ny;
	}
	out[0] = (float)px;
	out[1] = (float)py;
}

int uv_seam_samples(const struct uv_seam *seams, size_t nseams, int w, int h, float inset_texels,
		    float **xy, size_t *npairs, struct error *err)
{
	size_t i, total = 0, n = 0;
	int *count;

	*xy = NULL;
	*npairs = 0;
	count = malloc((nseams + 1) * sizeof(int));
	if (!count)
		return error_set(err, ERR_NOMEM, "out of memory sampling UV seams");
	for (i = 0; i < nseams; i++) {
		double len = 0.0;
		int side;

		for (side = 0; side < 2; side++) {
			double dx = (seams[i].uv[side][1][0] - seams[i].uv[side][0][0]) * w;
			double dy = (seams[i].uv[side][1][1] - seams[i].uv[side][0][1]) * h;
			double l = sqrt(dx * dx + dy * dy);

			len = l > len ? l : len;
		}
		count[i] = len < 1.0 ? 1 : (int)ceil(len);
		total += (size_t)count[i];
	}
	*xy = malloc((4 * total + 1) * sizeof(float));
	if (!*xy) {
		free(count);
		return error_set(err, ERR_NOMEM, "out of memory sampling UV seams");
	}
	for (i = 0; i < nseams; i++) {
		int k;

		for (k = 0; k < count[i]; k++) {
			double f = (k + 0.5) / count[i];

			seam_point(&seams[i], 0, f, w, h, inset_texels, *xy + 4 * n);
			seam_point(&seams[i], 1, f, w, h, inset_texels, *xy + 4 * n + 2);
			n++;
		}
	}
	free(count);
	*npairs = n;
	return 0;
}
