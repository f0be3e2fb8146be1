/*
 * mesh_io.c - mesh_read() (mesh_io.h): opens the file, then OBJ goes to
 * io/obj.c and every other format to OpenMesh (io/mesh_openmesh.cpp).
 * Either way the geometry is built by io/mesh_build.c, so the contract of
 * struct mesh is one code path's.
 */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include "io/mesh_io.h"
#include "io/mesh_openmesh.h"
#include "io/obj.h"

static int is_obj(const char *path)
{
	const char *dot = strrchr(path, '.');
	const char *slash = strrchr(path, '/');

	return dot && (!slash || dot > slash) && !strcasecmp(dot + 1, "obj");
}

int mesh_read(const char *path, struct mesh *m, struct error *err)
{
	struct stat sb;
	FILE *f;
	int rc;

	memset(m, 0, sizeof(*m));
	f = fopen(path, "rb");
	if (!f)
		return error_set(err, ERR_IO, "cannot open '%s': %s", path, strerror(errno));
	if (fstat(fileno(f), &sb) == 0 && S_ISDIR(sb.st_mode)) {
		fclose(f);
		return error_set(err, ERR_IO, "cannot read '%s': Is a directory", path);
	}
	if (is_obj(path))
		rc = obj_read(path, f, m, err);
	else
		rc = mesh_openmesh_read(path, f, m, err);
	fclose(f);
	if (rc)
		mesh_release(m);
	else
		snprintf(m->path, sizeof(m->path), "%s", path);
	return rc;
}
