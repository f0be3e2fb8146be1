/*
 * mesh_topology.c - edge facts from a hash table of edges (mesh_topology.h).
 *
 * Every edge (unordered pair of welded vertices) of every triangle with
 * three distinct vertices is counted with all its faces: one face is a
 * boundary edge; three or more, or two running it the same way, a
 * non-manifold edge; two whose UVs at either end differ, a UV seam.
 * Triangles with a repeated vertex have no proper edges and are left out.
 *
 * unlinked_faces replays, triangle by triangle in file order, the two
 * refusals of a half-edge mesh's add_face (OpenMesh 9.0,
 * PolyConnectivity::add_face, the rules the loader used before it was C):
 * a corner vertex whose fan is already closed (no outgoing half-edge
 * without a face: "complex vertex"), or a directed edge an earlier linked
 * triangle already runs ("complex edge").  Only linked triangles create
 * half-edges.  OpenMesh's third refusal ("patch re-linking failed", a
 * boundary vertex whose fans cannot be reordered) is not replayed: it
 * needs the half-edge order around a vertex, which this table does not
 * keep; test_mesh_obj checks the count against the old loader on the real
 * meshes.
 */
#include <stdlib.h>
#include <string.h>
#include "core/mesh_topology.h"

struct edge {
	uint64_t key;		/* lo << 32 | hi, lo < hi; 0 = empty slot (lo == hi never occurs) */
	uint32_t tri[2];	/* the first two faces, in order */
	uint32_t from[2];	/* the vertex each of them runs the edge from */
	uint32_t nfaces;
	uint8_t linked;		/* bit 0: a linked face runs lo -> hi; bit 1: hi -> lo; bit 2: exists */
};

struct edge_table {
	struct edge *slot;
	size_t mask;
};

static uint64_t edge_key(uint32_t a, uint32_t b)
{
	return a < b ? (uint64_t)a << 32 | b : (uint64_t)b << 32 | a;
}

/* The slot of key, empty (key 0) when absent; the table always has empty slots. */
static struct edge *edge_find(const struct edge_table *t, uint64_t key)
{
	/* Fibonacci hashing (Knuth, TAOCP vol. 3, 6.4): key * 2^64 / phi, bits from 20 up */
	size_t i = (size_t)((key * 11400714819323198485ull) >> 20) & t->mask;

	while (t->slot[i].key && t->slot[i].key != key)
		i = (i + 1) & t->mask;
	return &t->slot[i];
}

/* The bit of a linked face running a -> b. */
static uint8_t direction_bit(uint32_t a, uint32_t b)
{
	return a < b ? 1 : 2;
}

/*
 * Whether a half-edge mesh would link triangle v: each corner vertex must
 * have an outgoing half-edge without a face (or none at all), and no
 * directed edge may already carry a linked face.
 */
static int can_link(const struct edge_table *t, const uint32_t *v, const uint32_t *edges,
		    const uint32_t *out_used)
{
	for (int c = 0; c < 3; c++) {
		const struct edge *e = edge_find(t, edge_key(v[c], v[(c + 1) % 3]));

		if (edges[v[c]] && out_used[v[c]] >= edges[v[c]])
			return 0;
		if (e->key && (e->linked & direction_bit(v[c], v[(c + 1) % 3])))
			return 0;
	}
	return 1;
}

static float corner_uv(const struct mesh *m, uint32_t tri, uint32_t v, int k)
{
	for (int c = 0; c < 3; c++)
		if (m->tri_verts[3 * tri + c] == v)
			return m->corner_uvs[6 * tri + 2 * c + k];
	return 0.0f;
}

static void classify(struct mesh *m, const struct edge *e)
{
	uint32_t a = (uint32_t)(e->key >> 32), b = (uint32_t)e->key;

	if (e->nfaces == 1) {
		m->topo.boundary_edges++;
	} else if (e->nfaces >= 3 || e->from[0] == e->from[1]) {
		m->topo.nonmanifold_edges++;
	} else if (m->corner_uvs) {
		for (int k = 0; k < 2; k++)
			if (corner_uv(m, e->tri[0], a, k) != corner_uv(m, e->tri[1], a, k) ||
			    corner_uv(m, e->tri[0], b, k) != corner_uv(m, e->tri[1], b, k)) {
				m->topo.uv_seam_edges++;
				break;
			}
	}
}

int mesh_topology(struct mesh *m, struct error *err)
{
	struct edge_table t;
	size_t cap = 16;
	uint32_t *edges, *out_used;	/* per vertex: linked edges, and linked half-edges out of it */

	/* at most 3 edges per triangle: the table is at most three quarters full */
	while (cap < 4 * m->ntris)
		cap *= 2;
	t.mask = cap - 1;
	t.slot = calloc(cap, sizeof(*t.slot));
	edges = calloc(m->nverts ? m->nverts : 1, sizeof(*edges));
	out_used = calloc(m->nverts ? m->nverts : 1, sizeof(*out_used));
	if (!t.slot || !edges || !out_used) {
		free(t.slot);
		free(edges);
		free(out_used);
		return error_set(err, ERR_NOMEM, "'%s': out of memory for the edges of %zu triangles",
				 mesh_name(m), m->ntris);
	}
	m->topo.boundary_edges = m->topo.nonmanifold_edges = m->topo.uv_seam_edges = 0;
	m->topo.unlinked_faces = 0;
	for (uint32_t f = 0; f < m->ntris; f++) {
		const uint32_t *v = m->tri_verts + 3 * (size_t)f;
		int link;

		if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2])
			continue;
		link = can_link(&t, v, edges, out_used);
		m->topo.unlinked_faces += (size_t)!link;
		for (int c = 0; c < 3; c++) {
			uint32_t a = v[c], b = v[(c + 1) % 3];
			uint64_t key = edge_key(a, b);
			struct edge *e = edge_find(&t, key);

			if (!e->key)
				e->key = key;
			if (e->nfaces < 2) {
				e->tri[e->nfaces] = f;
				e->from[e->nfaces] = a;
			}
			e->nfaces++;
			if (!link)
				continue;
			if (!(e->linked & 4)) {
				e->linked |= 4;
				edges[a]++;
				edges[b]++;
			}
			e->linked |= direction_bit(a, b);
			out_used[a]++;
		}
	}
	for (size_t i = 0; i < cap; i++)
		if (t.slot[i].key)
			classify(m, &t.slot[i]);
	free(t.slot);
	free(edges);
	free(out_used);
	return 0;
}
