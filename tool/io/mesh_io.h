/*
 * mesh_io.h - meshes through OpenMesh (io/mesh_openmesh.cpp).
 *
 * Reads OBJ (per-corner UVs and normals, MTL materials by usemtl name), PLY,
 * OFF, STL and OM; triangulates polygons (fan, as OpenMesh does); fills
 * struct mesh and its topology facts from OpenMesh's half-edges.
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
