/*
 * mesh_build.h - polygons with per-corner attributes into struct mesh.
 *
 * The readers (io/obj.c, io/mesh_openmesh.cpp) hand over what the file
 * says: positions per file vertex, and polygons whose corners carry a file
 * vertex index and, when the file has them, a UV and a normal.  Repeated
 * vertices and faces with fewer than three distinct ones are the readers'
 * to remove (they know the file's rules).  mesh_build() refuses non-finite
 * values and a mesh with no faces, welds exactly equal positions (file
 * order, first one wins), fans each polygon from its first corner, fills
 * missing and zero normals with the triangle's geometric normal, counts
 * degenerate triangles, and leaves the topology facts to
 * core/mesh_topology.c.
 */
#ifndef LT_MESH_BUILD_H
#define LT_MESH_BUILD_H

#include <stddef.h>
#include <stdint.h>
#include "../core/mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MESH_CORNER_UV 1
#define MESH_CORNER_NORMAL 2

struct mesh_polys {
	float *positions;	/* 3 per file vertex */
	size_t npositions, cap_positions;
	size_t npolys, cap_polys;
	size_t *start;		/* polygon p: corners start[p] .. start[p + 1] (npolys + 1) */
	int32_t *material;	/* per polygon, or MESH_NO_MATERIAL */
	size_t ncorners, cap_corners;
	uint32_t *vert;		/* file vertex per corner */
	float *uv;		/* 2 per corner, 0 0 where it has none */
	float *normal;		/* 3 per corner, 0 0 0 where it has none */
	uint8_t *has;		/* MESH_CORNER_UV | MESH_CORNER_NORMAL per corner */
	size_t source_faces;	/* faces in the file */
	size_t skipped_faces;	/* of them, with fewer than three distinct vertices */
};

/* -1 when out of memory (the caller names its file); n positions at p. */
int mesh_polys_positions(struct mesh_polys *pl, const float *p, size_t n) LT_NOEXCEPT;
int mesh_polys_corner(struct mesh_polys *pl, uint32_t v, const float *uv, const float *n) LT_NOEXCEPT;
int mesh_polys_end(struct mesh_polys *pl, int32_t material) LT_NOEXCEPT;
void mesh_polys_release(struct mesh_polys *pl) LT_NOEXCEPT;	/* NULL-safe, idempotent */

/*
 * Fills m (zeroed by the caller) from pl: positions, triangles, corner UVs
 * and normals, materials per triangle and the topology facts.  m->materials
 * stays the reader's.  Messages name path.
 */
int mesh_build(const struct mesh_polys *pl, const char *path, struct mesh *m,
	       struct error *err) LT_NOEXCEPT;

#ifdef __cplusplus
}
#endif
#endif
