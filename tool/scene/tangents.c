/*
 * tangents.c - per-triangle tangent frames from the UV gradients, and
 * MikkTSpace tangents per corner (see tangents.h).
 *
 * MikkTSpace, as M. Mikkelsen, "Simulation of Wrinkled Surfaces
 * Revisited", MSc thesis, University of Copenhagen, 2008, describes it and
 * his reference implementation (mikktspace.c; Blender 3.4 ships it as
 * intern/mikktspace/mikktspace.hh) computes it, in these steps:
 *
 *  1. Weld: corners with bit-identical position, normal and UV (compared
 *     with ==, so -0 welds with +0) are one vertex; its representative is
 *     its first corner.
 *  2. A triangle with two corners at the same position is degenerate and
 *     takes no part until step 7.  The others get the UV gradient dP/du
 *     (thesis eq. 18, signed so it points along +u) and an orientation,
 *     the sign of their UV area.  A triangle whose UV area, dP/du or dP/dv
 *     is zero (|x| <= FLT_MIN, the reference's test) has no usable
 *     gradient: it "groups with any" and adds nothing.
 *  3. Neighbours: two triangles sharing a welded edge, running it in
 *     opposite directions.  Edges are taken in order of (edge, triangle),
 *     each paired with the first free opposite use, which is what the
 *     reference's sort does on non-manifold edges as well.
 *  4. Groups: per welded vertex, the triangles around it reachable
 *     through neighbours across edges that hold the vertex and that have
 *     the same orientation.  Groups start, in triangle order, only from
 *     triangles with a gradient; a group-with-any triangle takes the
 *     orientation of the first group that reaches it.  So a vertex on a
 *     UV seam or a mirror line gets one tangent per side.
 *  5. A group's tangent is the sum, over its triangles with a gradient,
 *     of dP/du projected onto the plane of the vertex's normal and
 *     normalised, weighted by the corner angle between the two edges, also
 *     projected onto that plane (thesis section 3.1: angle weights make
 *     the result independent of how a surface is triangulated); then
 *     normalised.  Its sign is +1 for a positive UV area.  mikktspace.c
 *     would split a group whose contributions point in opposite
 *     directions, but only below its angular threshold, which its default
 *     entry point (genTangSpaceDefault, 180 degrees) makes never happen;
 *     the C++ port Blender 3.4 runs has no split at all.
 *  6. A corner outside every group keeps the reference's initial tangent
 *     space: +x, sign -1.
 *  7. A corner of a degenerate triangle copies the tangent of the first
 *     corner, in triangle order, of a non-degenerate triangle with the
 *     same welded vertex, else keeps the default.
 *
 * Then each tangent is Gram-Schmidt'ed against its corner normal, which
 * changes a group's tangent only by rounding (every contribution already
 * lies in that plane) and makes the default usable; a tangent that is
 * still zero (a group whose contributions cancel) becomes v3_basis(n).
 * The triangle quantities are computed in float as the reference does,
 * so the thresholds of step 2 classify the same triangles; the reference
 * approximates acos to 4.5e-5 rad, here acosf is exact to float rounding.
 * Sorting (welds, edges) makes it O(n log n); nothing recurses, so a
 * vertex shared by any number of triangles cannot exhaust the stack.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "scene/tangents.h"

void mesh_triangle_frames(const struct mesh *m, const float *tri_normals,
			    struct tri_frame *frames)
{
	size_t t;
	int k;

	for (t = 0; t < m->ntris; t++) {
		const uint32_t *tv = m->tri_verts + 3 * t;
		const float *uv = m->corner_uvs + 6 * t;
		struct vec3 p0 = v3_load(m->positions + 3 * (size_t)tv[0]);
		struct vec3 e1 = v3_sub(v3_load(m->positions + 3 * (size_t)tv[1]), p0);
		struct vec3 e2 = v3_sub(v3_load(m->positions + 3 * (size_t)tv[2]), p0);
		float du1 = uv[2] - uv[0], dv1 = uv[3] - uv[1];
		float du2 = uv[4] - uv[0], dv2 = uv[5] - uv[1];
		float det = du1 * dv2 - du2 * dv1;
		struct vec3 n = v3_load(tri_normals + 3 * t), tdef, bdef;
		float mag = 0.0f;

		v3_basis(n, &tdef, &bdef);
		if (det != 0.0f && isfinite(det)) {
			float r = 1.0f / det;
			frames[t].tangent = v3_normalize_or(v3_scale(v3_sub(v3_scale(e1, dv2), v3_scale(e2, dv1)), r), tdef);
			frames[t].bitangent = v3_normalize_or(v3_scale(v3_sub(v3_scale(e2, du1), v3_scale(e1, du2)), r), bdef);
		} else {
			frames[t].tangent = tdef;
			frames[t].bitangent = bdef;
		}
		for (k = 0; k < 3; k++) {
			const float *p = m->positions + 3 * (size_t)tv[k];
			mag = fmaxf(mag, fmaxf(fabsf(p[0]), fmaxf(fabsf(p[1]), fabsf(p[2]))));
		}
		frames[t].magnitude = mag;
	}
}

/* ---- MikkTSpace --------------------------------------------------------- */

#define NONE UINT32_MAX

/* A corner's weld key: the bits of its position, normal and UV. */
struct weld_key {
	uint32_t bits[8];
};

/* A triangle's use of a welded edge, lo < hi the representatives. */
struct edge_use {
	uint32_t lo, hi, tri, side;	/* side c: from corner c to corner c + 1 */
};

struct mikk_tri {
	uint32_t neighbor[3];	/* triangle across side c, or NONE */
	uint32_t group[3];	/* group of corner c, or NONE */
	struct vec3 tangent;	/* unit dP/du, or 0 */
	uint8_t degenerate;	/* two corners at one position */
	uint8_t any;		/* no usable gradient: groups with any */
	uint8_t orient;		/* UV area > 0 */
};

struct mikk_group {
	uint32_t rep;		/* welded vertex */
	uint8_t orient;
	struct vec3 sum;
};

struct mikk {
	const struct mesh *m;
	const float *normals;
	size_t ntris;
	uint32_t *rep;		/* 3 * ntris: welded representative per corner */
	struct mikk_tri *tris;
	struct mikk_group *groups;
	size_t ngroups;
	uint32_t *stack;	/* 2 * ntris + 2 */
};

/* The reference's zero test. */
static int not_zero(float x)
{
	return fabsf(x) > FLT_MIN;
}

static uint32_t key_bits(float f)
{
	uint32_t u;

	if (f == 0.0f)
		f = 0.0f;	/* == welds -0 with +0 */
	memcpy(&u, &f, sizeof(u));
	return u;
}

/*
 * Sorts edge uses by (lo, hi), keeping the order of equal ones: they are
 * made in (tri, side) order, so this is the order of (lo, hi, tri, side)
 * that the reference's sort gives.  An LSD radix sort, 8 bits a pass, hi's
 * digits first, up to the highest digit max_vertex has.  tmp holds n uses.
 */
static void sort_edges(struct edge_use *e, struct edge_use *tmp, size_t n, uint32_t max_vertex)
{
	size_t count[257], i;
	int digits = 1, pass;

	while (digits < 4 && max_vertex >> (8 * digits))
		digits++;
	for (pass = 0; pass < 2 * digits; pass++) {
		int sh = 8 * (pass % digits), lo = pass >= digits;

		memset(count, 0, sizeof(count));
		for (i = 0; i < n; i++)
			count[((lo ? e[i].lo : e[i].hi) >> sh & 0xff) + 1]++;
		for (i = 1; i <= 256; i++)
			count[i] += count[i - 1];
		for (i = 0; i < n; i++)
			tmp[count[(lo ? e[i].lo : e[i].hi) >> sh & 0xff]++] = e[i];
		memcpy(e, tmp, n * sizeof(*e));
	}
}

static struct vec3 corner_position(const struct mikk *k, size_t corner)
{
	return v3_load(k->m->positions + 3 * (size_t)k->m->tri_verts[corner]);
}

static struct vec3 corner_normal(const struct mikk *k, size_t corner)
{
	return v3_load(k->normals + 3 * corner);
}

static int v3_equal(struct vec3 a, struct vec3 b)
{
	return a.x == b.x && a.y == b.y && a.z == b.z;
}

/* v without its component along unit n, normalised; 0 stays 0 (the reference's project()). */
static struct vec3 project(struct vec3 n, struct vec3 v)
{
	struct vec3 p = v3_sub(v, v3_scale(n, v3_dot(n, v)));
	float len = v3_length(p);

	return len != 0.0f ? v3_scale(p, 1.0f / len) : p;
}

/* FNV-1a over a key's eight words (the weld table's hash; any good hash would do). */
static uint64_t weld_hash(const uint32_t bits[8])
{
	uint64_t h = 1469598103934665603ull;
	int j;

	for (j = 0; j < 8; j++)
		h = (h ^ bits[j]) * 1099511628211ull;
	return h;
}

/*
 * Step 1: rep[c] = the first corner bit-identical to c in position, normal
 * and UV.  Corners are taken in order into an open-addressing table of
 * representatives (at most half full), so the first corner of each key is
 * its representative, as a sort by (key, corner) finds it, in linear time
 * (glibc's qsort moved the 36-byte keys n log n times: most of the
 * tangents' cost on a 115k-triangle mesh).  table: 2 * cap entries, cap a
 * power of two >= 3 * ntris.
 */
static void weld(struct mikk *k, struct weld_key *keys, uint32_t *table, size_t cap)
{
	const struct mesh *m = k->m;
	size_t nc = 3 * k->ntris, c, mask = 2 * cap - 1;
	int j;

	for (c = 0; c < nc; c++) {
		const float *p = m->positions + 3 * (size_t)m->tri_verts[c];
		for (j = 0; j < 3; j++) {
			keys[c].bits[j] = key_bits(p[j]);
			keys[c].bits[3 + j] = key_bits(k->normals[3 * c + j]);
		}
		keys[c].bits[6] = key_bits(m->corner_uvs[2 * c]);
		keys[c].bits[7] = key_bits(m->corner_uvs[2 * c + 1]);
	}
	memset(table, 0xff, 2 * cap * sizeof(*table));
	for (c = 0; c < nc; c++) {
		size_t slot = (size_t)weld_hash(keys[c].bits) & mask;

		while (table[slot] != UINT32_MAX &&
		       memcmp(keys[table[slot]].bits, keys[c].bits, sizeof(keys[c].bits)))
			slot = (slot + 1) & mask;
		if (table[slot] == UINT32_MAX)
			table[slot] = (uint32_t)c;
		k->rep[c] = table[slot];
	}
}

/* Step 2, in float as the reference computes it. */
static void classify(struct mikk *k)
{
	size_t t;
	int c;

	for (t = 0; t < k->ntris; t++) {
		struct mikk_tri *tr = &k->tris[t];
		const float *uv = k->m->corner_uvs + 6 * t;
		struct vec3 p0 = corner_position(k, 3 * t), p1 = corner_position(k, 3 * t + 1);
		struct vec3 p2 = corner_position(k, 3 * t + 2);

		for (c = 0; c < 3; c++)
			tr->neighbor[c] = tr->group[c] = NONE;
		tr->tangent = v3(0, 0, 0);
		tr->any = 1;
		tr->orient = 0;
		tr->degenerate = v3_equal(p0, p1) || v3_equal(p0, p2) || v3_equal(p1, p2);
		if (tr->degenerate)
			continue;
		{
			float t21x = uv[2] - uv[0], t21y = uv[3] - uv[1];
			float t31x = uv[4] - uv[0], t31y = uv[5] - uv[1];
			struct vec3 d1 = v3_sub(p1, p0), d2 = v3_sub(p2, p0);
			float area = t21x * t31y - t21y * t31x;	/* twice the signed UV area */
			struct vec3 os = v3_sub(v3_scale(d1, t31y), v3_scale(d2, t21y));	/* eq. 18, times area */
			struct vec3 ot = v3_add(v3_scale(d1, -t31x), v3_scale(d2, t21x));	/* eq. 19, times area */

			tr->orient = area > 0.0f;
			if (not_zero(area)) {
				float los2 = v3_dot(os, os), lot2 = v3_dot(ot, ot);
				float s = tr->orient ? 1.0f : -1.0f;

				if (not_zero(los2))
					tr->tangent = v3_scale(os, s / sqrtf(los2));
				if (not_zero(los2) && not_zero(lot2))
					tr->any = 0;
			}
		}
	}
}

/* Step 3: neighbours across welded edges run in opposite directions. */
static void link_neighbors(struct mikk *k, struct edge_use *edges)
{
	size_t t, n = 0, i, j;
	uint32_t c;

	for (t = 0; t < k->ntris; t++) {
		if (k->tris[t].degenerate)
			continue;
		for (c = 0; c < 3; c++) {
			uint32_t a = k->rep[3 * t + c], b = k->rep[3 * t + (c + 1) % 3];
			edges[n].lo = a < b ? a : b;
			edges[n].hi = a < b ? b : a;
			edges[n].tri = (uint32_t)t;
			edges[n].side = c;
			n++;
		}
	}
	sort_edges(edges, edges + 3 * k->ntris, n, (uint32_t)(3 * k->ntris - 1));
	for (i = 0; i < n; i++) {
		const struct edge_use *a = &edges[i];
		struct mikk_tri *ta = &k->tris[a->tri];
		uint32_t a0, a1;

		if (ta->neighbor[a->side] != NONE)
			continue;
		a0 = k->rep[3 * (size_t)a->tri + a->side];
		a1 = k->rep[3 * (size_t)a->tri + (a->side + 1) % 3];
		for (j = i + 1; j < n && edges[j].lo == a->lo && edges[j].hi == a->hi; j++) {
			const struct edge_use *b = &edges[j];
			struct mikk_tri *tb = &k->tris[b->tri];

			if (tb->neighbor[b->side] != NONE)
				continue;
			if (k->rep[3 * (size_t)b->tri + b->side] == a1 &&
			    k->rep[3 * (size_t)b->tri + (b->side + 1) % 3] == a0) {
				ta->neighbor[a->side] = b->tri;
				tb->neighbor[b->side] = a->tri;
				break;
			}
		}
	}
}

/*
 * Step 4 for one new group, from corner c of triangle t: a walk over the
 * neighbours across the two sides that hold the vertex.  Each triangle
 * holds the vertex at one corner only (its corners are at distinct
 * positions), so which triangles join does not depend on the walk's order.
 */
static void grow_group(struct mikk *k, uint32_t g, size_t t, uint32_t c)
{
	const struct mikk_group *grp = &k->groups[g];
	size_t sp = 0;

	k->stack[sp++] = k->tris[t].neighbor[(c + 2) % 3];
	k->stack[sp++] = k->tris[t].neighbor[c];
	while (sp) {
		uint32_t u = k->stack[--sp], i;
		struct mikk_tri *tr;

		if (u == NONE)
			continue;
		tr = &k->tris[u];
		for (i = 0; i < 3 && k->rep[3 * (size_t)u + i] != grp->rep; i++)
			;
		if (i == 3 || tr->group[i] != NONE)
			continue;
		if (tr->any && tr->group[0] == NONE && tr->group[1] == NONE && tr->group[2] == NONE)
			tr->orient = grp->orient;	/* the first group to reach it decides */
		if (tr->orient != grp->orient)
			continue;
		tr->group[i] = g;
		k->stack[sp++] = tr->neighbor[(i + 2) % 3];
		k->stack[sp++] = tr->neighbor[i];
	}
}

static void build_groups(struct mikk *k)
{
	size_t t;
	uint32_t c;

	k->ngroups = 0;
	for (t = 0; t < k->ntris; t++) {
		struct mikk_tri *tr = &k->tris[t];

		if (tr->degenerate || tr->any)
			continue;
		for (c = 0; c < 3; c++) {
			struct mikk_group *grp;

			if (tr->group[c] != NONE)
				continue;
			grp = &k->groups[k->ngroups];
			grp->rep = k->rep[3 * t + c];
			grp->orient = tr->orient;
			grp->sum = v3(0, 0, 0);
			tr->group[c] = (uint32_t)k->ngroups;
			grow_group(k, (uint32_t)k->ngroups++, t, c);
		}
	}
}

/* Step 5: angle-weighted sums of the projected gradients. */
static void accumulate(struct mikk *k)
{
	size_t t, g;
	int c;

	for (t = 0; t < k->ntris; t++) {
		const struct mikk_tri *tr = &k->tris[t];
		struct vec3 p[3];

		if (tr->degenerate || tr->any)
			continue;
		for (c = 0; c < 3; c++)
			p[c] = corner_position(k, 3 * t + c);
		for (c = 0; c < 3; c++) {
			struct vec3 n = corner_normal(k, 3 * t + c);
			float cosa;

			if (tr->group[c] == NONE)
				continue;
			cosa = v3_dot(project(n, v3_sub(p[(c + 1) % 3], p[c])),
				      project(n, v3_sub(p[(c + 2) % 3], p[c])));
			cosa = cosa > 1.0f ? 1.0f : cosa < -1.0f ? -1.0f : cosa;
			k->groups[tr->group[c]].sum = v3_add(k->groups[tr->group[c]].sum,
							     v3_scale(project(n, tr->tangent), acosf(cosa)));
		}
	}
	for (g = 0; g < k->ngroups; g++) {
		float len = v3_length(k->groups[g].sum);
		if (len != 0.0f)
			k->groups[g].sum = v3_scale(k->groups[g].sum, 1.0f / len);
	}
}

static void put(float *out, size_t corner, struct vec3 t, int orient)
{
	out[4 * corner] = t.x;
	out[4 * corner + 1] = t.y;
	out[4 * corner + 2] = t.z;
	out[4 * corner + 3] = orient ? 1.0f : -1.0f;
}

/* Steps 6 and 7, then Gram-Schmidt against each corner's normal. */
static void write_tangents(struct mikk *k, uint32_t *first_good, float *out)
{
	size_t nc = 3 * k->ntris, t, c;

	for (c = 0; c < nc; c++)
		first_good[c] = NONE;
	for (t = 0; t < k->ntris; t++) {
		const struct mikk_tri *tr = &k->tris[t];
		for (c = 0; c < 3; c++) {
			size_t corner = 3 * t + c;
			if (tr->degenerate)
				continue;
			if (first_good[k->rep[corner]] == NONE)
				first_good[k->rep[corner]] = (uint32_t)corner;
			if (tr->group[c] != NONE)
				put(out, corner, k->groups[tr->group[c]].sum, k->groups[tr->group[c]].orient);
			else
				put(out, corner, v3(1, 0, 0), 0);
		}
	}
	for (t = 0; t < k->ntris; t++) {
		if (!k->tris[t].degenerate)
			continue;
		for (c = 0; c < 3; c++) {
			size_t corner = 3 * t + c;
			uint32_t src = first_good[k->rep[corner]];
			if (src != NONE)
				memcpy(out + 4 * corner, out + 4 * (size_t)src, 4 * sizeof(float));
			else
				put(out, corner, v3(1, 0, 0), 0);
		}
	}
	for (c = 0; c < nc; c++) {
		struct vec3 n = corner_normal(k, c), tv = v3_load(out + 4 * c), tb, bb;

		v3_basis(n, &tb, &bb);
		tv = v3_normalize_or(v3_sub(tv, v3_scale(n, v3_dot(n, tv))), tb);
		out[4 * c] = tv.x;
		out[4 * c + 1] = tv.y;
		out[4 * c + 2] = tv.z;
	}
}

int mesh_corner_tangents(const struct mesh *m, const float *corner_normals, float *out,
			 struct error *err)
{
	struct mikk k;
	struct weld_key *keys = NULL;
	uint32_t *table = NULL;
	size_t cap = 16;
	struct edge_use *edges = NULL;
	uint32_t *first_good = NULL;
	size_t nc = 3 * m->ntris;
	int ret = -1;

	if (!m->corner_uvs)
		return error_set(err, ERR_FORMAT, "mesh has no UVs");
	if (!corner_normals)
		return error_set(err, ERR_INVALID, "tangents need corner normals");
	if (m->ntris > (UINT32_MAX - 2) / 3)
		return error_set(err, ERR_LIMIT, "mesh too large for the tangents (%zu triangles)", m->ntris);
	if (!m->ntris)
		return 0;
	memset(&k, 0, sizeof(k));
	k.m = m;
	k.normals = corner_normals;
	k.ntris = m->ntris;
	k.rep = malloc(nc * sizeof(*k.rep));
	k.tris = malloc(m->ntris * sizeof(*k.tris));
	k.groups = malloc(nc * sizeof(*k.groups));
	k.stack = malloc((2 * m->ntris + 2) * sizeof(*k.stack));
	keys = malloc(nc * sizeof(*keys));
	while (cap < nc)
		cap *= 2;
	table = malloc(2 * cap * sizeof(*table));
	edges = malloc(2 * nc * sizeof(*edges));	/* and the sort's scratch */
	first_good = malloc(nc * sizeof(*first_good));
	if (!k.rep || !k.tris || !k.groups || !k.stack || !keys || !table || !edges || !first_good) {
		error_set(err, ERR_NOMEM, "out of memory for the tangents of %zu triangles", m->ntris);
		goto cleanup;
	}
	weld(&k, keys, table, cap);
	classify(&k);
	link_neighbors(&k, edges);
	build_groups(&k);
	accumulate(&k);
	write_tangents(&k, first_good, out);
	ret = 0;
cleanup:
	free(k.rep);
	free(k.tris);
	free(k.groups);
	free(k.stack);
	free(keys);
	free(table);
	free(edges);
	free(first_good);
	return ret;
}
