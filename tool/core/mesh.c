/* mesh.c - mesh lifetime and simple queries; loading lives in io/. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "mesh.h"

void mesh_release(struct mesh *m)
{
	if (!m)
		return;
	free(m->positions);
	free(m->tri_verts);
	free(m->corner_uvs);
	free(m->corner_normals);
	free(m->tri_material);
	free(m->materials);
	memset(m, 0, sizeof(*m));
}

void mesh_bounds(const struct mesh *m, float lo[3], float hi[3])
{
	size_t i;
	int k;

	for (k = 0; k < 3; k++)
		lo[k] = hi[k] = 0.0f;
	if (!m->nverts)
		return;
	for (k = 0; k < 3; k++)
		lo[k] = hi[k] = m->positions[k];
	for (i = 1; i < m->nverts; i++) {
		for (k = 0; k < 3; k++) {
			float p = m->positions[3 * i + k];
			if (p < lo[k])
				lo[k] = p;
			if (p > hi[k])
				hi[k] = p;
		}
	}
}

double mesh_diagonal(const struct mesh *m)
{
	float lo[3], hi[3];
	double d2 = 0.0;
	int k;

	mesh_bounds(m, lo, hi);
	for (k = 0; k < 3; k++)
		d2 += ((double)hi[k] - lo[k]) * ((double)hi[k] - lo[k]);
	return sqrt(d2);
}

int mesh_find_material(const struct mesh *m, const char *name)
{
	int i;

	for (i = 0; i < m->nmaterials; i++)
		if (!strcmp(m->materials[i].name, name))
			return i;
	return -1;
}
