/*
 * obj.h - Wavefront OBJ meshes, read in C (io/obj.c).
 *
 * Reads v, vt, vn, f (v[/vt[/vn]], negative indices count back), usemtl
 * and mtllib (io/mtl.c); ignores the other statements (o, g, s, l, p, ...).
 * Refuses, naming the file and line: binary data, malformed or non-finite
 * numbers, too few numbers, malformed corners, faces with fewer than three
 * corners or mixing corners with and without vt, indices out of range
 * (against the whole file), material names of MESH_NAME_MAX or more.
 */
#ifndef LT_OBJ_H
#define LT_OBJ_H

#include <stdio.h>
#include "../core/mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Reads the open file f named path into m (zeroed by the caller). */
int obj_read(const char *path, FILE *f, struct mesh *m, struct error *err) LT_NOEXCEPT;

#ifdef __cplusplus
}
#endif
#endif
