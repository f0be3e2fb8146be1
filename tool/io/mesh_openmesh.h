/*
 * mesh_openmesh.h - PLY, OFF, STL and OM meshes through OpenMesh 9
 * (io/mesh_openmesh.cpp), for mesh_read() (io/mesh_io.c).
 */
#ifndef LT_MESH_OPENMESH_H
#define LT_MESH_OPENMESH_H

#include <stdio.h>
#include "../core/mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/*
 * Reads the open file f named path (its extension picks the format) into
 * m (zeroed by the caller; released by the caller on failure).
 */
int mesh_openmesh_read(const char *path, FILE *f, struct mesh *m, struct error *err) LT_NOEXCEPT;

#ifdef __cplusplus
}
#endif
#endif
