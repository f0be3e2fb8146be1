/*
 * mesh_topology.h - the connectivity facts of struct mesh_topology from the
 * welded triangles: boundary, non-manifold and UV-seam edges, and the
 * triangles a half-edge mesh could not link.
 */
#ifndef LT_MESH_TOPOLOGY_H
#define LT_MESH_TOPOLOGY_H

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/*
 * Sets m->topo's boundary_edges, nonmanifold_edges, uv_seam_edges and
 * unlinked_faces from m's tri_verts (and corner_uvs); the other counts are
 * the reader's.  -1 only when out of memory.
 */
int mesh_topology(struct mesh *m, struct error *err) LT_NOEXCEPT;

#ifdef __cplusplus
}
#endif
#endif
