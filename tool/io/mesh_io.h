/*
 * mesh_io.h - meshes from files (io/mesh_io.c).
 *
 * Reads OBJ in C (io/obj.c: per-corner UVs and normals, MTL materials by
 * usemtl name), and PLY, OFF, STL and OM through OpenMesh
 * (io/mesh_openmesh.cpp); triangulates polygons (fan, as OpenMesh does) and
 * fills struct mesh and its topology facts (io/mesh_build.c,
 * core/mesh_topology.c).
 * Refuses, with the file named: unreadable files, files with no faces,
 * non-finite positions or UVs, face indices out of range.  A mesh without
 * UVs loads (corner_uvs == NULL); callers that need UVs say so.
 */
#ifndef LT_MESH_IO_H
#define LT_MESH_IO_H

#include "../core/mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

int mesh_read(const char *path, struct mesh *m, struct error *err) LT_NOEXCEPT;
const char *mesh_io_version(void) LT_NOEXCEPT;	/* "OpenMesh 9.0" */

#ifdef __cplusplus
}
#endif
#endif
