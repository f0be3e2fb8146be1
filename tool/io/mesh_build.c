/*
 * mesh_build.c - polygons into struct mesh (mesh_build.h).
 *
 * Invariant: every polygon of the input becomes start[p + 1] - start[p] - 2
 * triangles, in polygon order, and each triangle's corners keep the UV and
 * normal of the polygon corner they come from; positions are welded only
 * when bit-equal (with -0 equal to +0), so nothing the file kept apart
 * moves.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "io/mesh_build.h"
#include "core/grow.h"
#include "core/mesh_topology.h"

int mesh_polys_positions(struct mesh_polys *pl, const float *p, size_t n)
{
	if (!n)
		return 0;
	if (array_grow((void **)&pl->positions, &pl->cap_positions, pl->npositions + n, 3 * sizeof(float)))
		return -1;
	memcpy(pl->positions + 3 * pl->npositions, p, 3 * n * sizeof(float));
	pl->npositions += n;
	return 0;
}

int mesh_polys_corner(struct mesh_polys *pl, uint32_t v, const float *uv, const float *n)
{
	size_t c = pl->ncorners, cap = pl->cap_corners;

	/* the four arrays share one capacity: grow each to the same count */
	if (c + 1 > cap) {
		size_t cv = cap, cu = cap, cn = cap, ch = cap;

		if (array_grow((void **)&pl->vert, &cv, c + 1, sizeof(uint32_t)) ||
		    array_grow((void **)&pl->uv, &cu, c + 1, 2 * sizeof(float)) ||
		    array_grow((void **)&pl->normal, &cn, c + 1, 3 * sizeof(float)) ||
		    array_grow((void **)&pl->has, &ch, c + 1, 1))
			return -1;
		pl->cap_corners = cv;
	}
	pl->vert[c] = v;
	pl->uv[2 * c] = uv ? uv[0] : 0.0f;
	pl->uv[2 * c + 1] = uv ? uv[1] : 0.0f;
	for (int k = 0; k < 3; k++)
		pl->normal[3 * c + k] = n ? n[k] : 0.0f;
	pl->has[c] = (uint8_t)((uv ? MESH_CORNER_UV : 0) | (n ? MESH_CORNER_NORMAL : 0));
	pl->ncorners++;
	return 0;
}

int mesh_polys_end(struct mesh_polys *pl, int32_t material)
{
	size_t cs = pl->cap_polys, cm = pl->cap_polys;

	if (pl->npolys + 2 > pl->cap_polys) {
		if (array_grow((void **)&pl->start, &cs, pl->npolys + 2, sizeof(size_t)) ||
		    array_grow((void **)&pl->material, &cm, pl->npolys + 2, sizeof(int32_t)))
			return -1;
		pl->cap_polys = cs;
	}
	pl->start[0] = 0;
	pl->material[pl->npolys] = material;
	pl->start[++pl->npolys] = pl->ncorners;
	return 0;
}

void mesh_polys_release(struct mesh_polys *pl)
{
	if (!pl)
		return;
	free(pl->positions);
	free(pl->start);
	free(pl->material);
	free(pl->vert);
	free(pl->uv);
	free(pl->normal);
	free(pl->has);
	memset(pl, 0, sizeof(*pl));
}

static int check_finite(const struct mesh_polys *pl, const char *path, struct error *err)
{
	for (size_t i = 0; i < 3 * pl->npositions; i++)
		if (!isfinite(pl->positions[i]))
			return error_set(err, ERR_FORMAT, "'%s': non-finite position at vertex %zu",
					 path, i / 3 + 1);
	for (size_t p = 0; p < pl->npolys; p++)
		for (size_t c = pl->start[p]; c < pl->start[p + 1]; c++) {
			if (!isfinite(pl->uv[2 * c]) || !isfinite(pl->uv[2 * c + 1]))
				return error_set(err, ERR_FORMAT,
						 "'%s': non-finite texture coordinate in face %zu",
						 path, p + 1);
			for (int k = 0; k < 3; k++)
				if (!isfinite(pl->normal[3 * c + k]))
					return error_set(err, ERR_FORMAT,
							 "'%s': non-finite normal in face %zu",
							 path, p + 1);
		}
	return 0;
}

/* FNV-1a over the three bit patterns (the weld's hash; any good hash would do). */
static uint64_t position_hash(const uint32_t bits[3])
{
	uint64_t h = 1469598103934665603ull;

	for (int k = 0; k < 3; k++)
		h = (h ^ bits[k]) * 1099511628211ull;
	return h;
}

static void position_bits(const float *p, uint32_t bits[3])
{
	for (int k = 0; k < 3; k++) {
		float v = p[k] == 0.0f ? 0.0f : p[k];	/* -0 welds with +0 */

		memcpy(&bits[k], &v, sizeof(v));
	}
}

/*
 * remap[file vertex] = welded index, in order of file index (UINT32_MAX
 * for a vertex no face uses); the welded positions go to m->positions.
 * An open-addressing table of welded indices, at most half full.
 */
static int weld(const struct mesh_polys *pl, uint32_t *remap, struct mesh *m)
{
	size_t cap = 16, mask;
	uint32_t *table;

	while (cap < 2 * pl->npositions)
		cap *= 2;
	mask = cap - 1;
	table = malloc(cap * sizeof(*table));
	m->positions = malloc((pl->npositions ? 3 * pl->npositions : 1) * sizeof(float));
	if (!table || !m->positions) {
		free(table);
		return -1;
	}
	memset(table, 0xff, cap * sizeof(*table));
	for (size_t i = 0; i < pl->npositions; i++)
		remap[i] = UINT32_MAX - 1;	/* unused unless a corner names it */
	for (size_t c = 0; c < pl->ncorners; c++)
		remap[pl->vert[c]] = UINT32_MAX;
	m->nverts = 0;
	for (size_t i = 0; i < pl->npositions; i++) {
		uint32_t bits[3], other[3];
		size_t slot;

		if (remap[i] != UINT32_MAX)
			continue;
		position_bits(pl->positions + 3 * i, bits);
		for (slot = position_hash(bits) & mask; table[slot] != UINT32_MAX;
		     slot = (slot + 1) & mask) {
			position_bits(m->positions + 3 * (size_t)table[slot], other);
			if (!memcmp(bits, other, sizeof(bits)))
				break;
		}
		if (table[slot] == UINT32_MAX) {
			table[slot] = (uint32_t)m->nverts;
			memcpy(m->positions + 3 * m->nverts, pl->positions + 3 * i, 3 * sizeof(float));
			m->nverts++;
		}
		remap[i] = table[slot];
	}
	free(table);
	return 0;
}

/*
 * Zero area at float precision: the sine of the angle at the first corner
 * is below 1e-7 (about one float ulp), or an edge has zero length.
 */
static int triangle_degenerate(const float *a, const float *b, const float *c, double n[3])
{
	double e1[3], e2[3], l1 = 0.0, l2 = 0.0, ln = 0.0;

	for (int k = 0; k < 3; k++) {
		e1[k] = (double)b[k] - a[k];
		e2[k] = (double)c[k] - a[k];
		l1 += e1[k] * e1[k];
		l2 += e2[k] * e2[k];
	}
	n[0] = e1[1] * e2[2] - e1[2] * e2[1];
	n[1] = e1[2] * e2[0] - e1[0] * e2[2];
	n[2] = e1[0] * e2[1] - e1[1] * e2[0];
	for (int k = 0; k < 3; k++)
		ln += n[k] * n[k];
	return l1 == 0.0 || l2 == 0.0 || ln <= 1e-14 * l1 * l2;
}

/* A file normal normalised; else the geometric one; else +Z for a degenerate triangle. */
static void corner_normal(const float *fn, const double gn[3], int degenerate, float *out)
{
	double len = sqrt((double)fn[0] * fn[0] + (double)fn[1] * fn[1] + (double)fn[2] * fn[2]);
	double glen = sqrt(gn[0] * gn[0] + gn[1] * gn[1] + gn[2] * gn[2]);

	for (int k = 0; k < 3; k++) {
		if (len > 0.0)
			out[k] = (float)(fn[k] / len);
		else if (!degenerate)
			out[k] = (float)(gn[k] / glen);
		else
			out[k] = k == 2 ? 1.0f : 0.0f;
	}
}

static void fill_triangles(const struct mesh_polys *pl, const uint32_t *remap, struct mesh *m)
{
	size_t t = 0;

	for (size_t p = 0; p < pl->npolys; p++) {
		size_t b = pl->start[p], n = pl->start[p + 1] - b;

		/* a fan from the first corner, as OpenMesh triangulates */
		for (size_t i = 1; i + 1 < n; i++, t++) {
			const size_t corner[3] = { b, b + i, b + i + 1 };
			uint32_t *v = m->tri_verts + 3 * t;
			double gn[3];
			int degenerate;

			for (int c = 0; c < 3; c++)
				v[c] = remap[pl->vert[corner[c]]];
			m->tri_material[t] = pl->material[p];
			degenerate = triangle_degenerate(m->positions + 3 * (size_t)v[0],
							 m->positions + 3 * (size_t)v[1],
							 m->positions + 3 * (size_t)v[2], gn);
			m->topo.degenerate_faces += (size_t)degenerate;
			for (int c = 0; c < 3 && m->corner_uvs; c++) {
				m->corner_uvs[6 * t + 2 * c] = pl->uv[2 * corner[c]];
				m->corner_uvs[6 * t + 2 * c + 1] = pl->uv[2 * corner[c] + 1];
			}
			for (int c = 0; c < 3 && m->corner_normals; c++)
				corner_normal(pl->normal + 3 * corner[c], gn, degenerate,
					      m->corner_normals + 9 * t + 3 * c);
		}
	}
}

int mesh_build(const struct mesh_polys *pl, const char *path, struct mesh *m, struct error *err)
{
	int any_uv = 0, any_normal = 0;
	size_t ntris = 0;
	uint32_t *remap;

	if (check_finite(pl, path, err))
		return -1;
	if (!pl->npolys) {
		if (pl->skipped_faces)
			return error_set(err, ERR_FORMAT,
					 "'%s' has no faces (%zu with fewer than three distinct vertices)",
					 path, pl->skipped_faces);
		return error_set(err, ERR_FORMAT, "'%s' has no faces", path);
	}
	m->topo.source_faces = pl->source_faces;
	m->topo.skipped_faces = pl->skipped_faces;
	for (size_t p = 0; p < pl->npolys; p++)
		ntris += pl->start[p + 1] - pl->start[p] - 2;
	for (size_t c = 0; c < pl->ncorners; c++) {
		any_uv |= (pl->has[c] & MESH_CORNER_UV) != 0;
		any_normal |= (pl->has[c] & MESH_CORNER_NORMAL) != 0;
	}
	remap = malloc((pl->npositions ? pl->npositions : 1) * sizeof(*remap));
	if (!remap || weld(pl, remap, m)) {
		free(remap);
		return error_set(err, ERR_NOMEM, "'%s': out of memory for %zu vertices", path,
				 pl->npositions);
	}
	m->ntris = ntris;
	m->tri_verts = malloc(3 * ntris * sizeof(uint32_t));
	m->tri_material = malloc(ntris * sizeof(int32_t));
	m->corner_uvs = any_uv ? malloc(6 * ntris * sizeof(float)) : NULL;
	m->corner_normals = any_normal ? malloc(9 * ntris * sizeof(float)) : NULL;
	if (!m->tri_verts || !m->tri_material || (any_uv && !m->corner_uvs) ||
	    (any_normal && !m->corner_normals)) {
		free(remap);
		return error_set(err, ERR_NOMEM, "'%s': out of memory for %zu triangles", path, ntris);
	}
	fill_triangles(pl, remap, m);
	free(remap);
	return mesh_topology(m, err);
}
