/*
 * mesh.h - a triangle mesh as flat C arrays.
 *
 * Invariant: every face is a triangle.  Positions are shared (indexed by
 * tri_verts) so the ray tracer and topology see welded geometry; UVs and
 * normals are per corner (3 per triangle), so a UV seam or a hard edge is
 * just two corners of one vertex that differ.  Corner c of triangle t is at
 * index 3 * t + c.  All arrays are malloc'd by the loader and freed by
 * mesh_release().
 */
#ifndef LT_MESH_H
#define LT_MESH_H

#include <stddef.h>
#include <stdint.h>
#include "error.h"
#include "map_role.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MESH_NAME_MAX 128
#define MESH_NO_MATERIAL (-1)

/* A map an MTL file names, with the texture options a renderer needs. */
struct mesh_map {
	char path[1024];		/* as written in the MTL, options stripped; "" = none */
	float scale[2], offset[2];	/* -s and -o (u, v): uv' = offset + scale * uv; 1 1 and 0 0 */
	float bump_multiplier;		/* -bm (normal maps), 1 */
	int line;			/* line of the MTL statement, 0 = none */
};

struct mesh_material {
	char name[MESH_NAME_MAX];	/* OBJ usemtl name */
	/* MTL map_Kd, norm / map_Bump / bump, map_Ks, map_d, map_Pm, map_Pr, by role (others stay empty) */
	struct mesh_map maps[MAP_ROLE_COUNT];
	float kd[3];			/* MTL Kd, the diffuse colour where there is no map */
	int has_kd;
	size_t ntris;			/* triangles that use it */
};

/* Facts about the connectivity, computed by the loader (core/mesh_topology.c). */
struct mesh_topology {
	size_t source_faces;		/* faces in the file, before triangulation */
	size_t boundary_edges;		/* edges with one face: open borders */
	size_t nonmanifold_edges;	/* edges with three or more faces, or two running it the same way */
	size_t uv_seam_edges;		/* interior edges whose two sides' UVs differ */
	size_t degenerate_faces;	/* zero-area triangles in world space (kept in tris) */
	size_t skipped_faces;		/* faces the file had that could not be kept (reason in loader) */
	size_t unlinked_faces;		/* triangles kept in tris that a half-edge mesh could not link
				   (a directed edge or a closed vertex fan already taken;
				   core/mesh_topology.c) */
};

struct mesh {
	size_t nverts;
	float *positions;	/* 3 * nverts */
	size_t ntris;
	uint32_t *tri_verts;	/* 3 * ntris, indices into positions */
	float *corner_uvs;	/* 6 * ntris (u, v), or NULL when the mesh has no UVs */
	float *corner_normals;	/* 9 * ntris unit normals, or NULL when the file has none */
	int32_t *tri_material;	/* ntris material index, or MESH_NO_MATERIAL */
	int nmaterials;
	struct mesh_material *materials;
	char path[1024];		/* the file it was read from, as the user named it; "" = built in memory */
	char mtl_path[1024];		/* the first MTL file the OBJ names (resolved), "" = none */
	int mtl_missing;		/* 1 when an mtllib the OBJ names cannot be read */
	struct mesh_topology topo;
};

void mesh_release(struct mesh *m);	/* NULL-safe, idempotent */

/* What messages call the mesh: its path, or "the mesh" when it was built in memory. */
static inline const char *mesh_name(const struct mesh *m)
{
	return m->path[0] ? m->path : "the mesh";
}

/* Axis-aligned bounds of the positions; 0 on an empty mesh. */
void mesh_bounds(const struct mesh *m, float lo[3], float hi[3]);
/* Length of the bounding-box diagonal. */
double mesh_diagonal(const struct mesh *m);
/* Index of the material with that name, or -1. */
int mesh_find_material(const struct mesh *m, const char *name);

#ifdef __cplusplus
}
#endif
#endif
