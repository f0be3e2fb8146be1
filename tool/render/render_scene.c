/* render_scene.c - loading an asset for rendering (render_scene.h). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "io/mesh_io.h"
#include "render/render_scene.h"
#include "scene/normals.h"
#include "scene/tangents.h"

int render_scene_is_asset(const char *path)
{
	size_t n = strlen(path);

	return n > 6 && !strcmp(path + n - 6, ".asset");
}

/* The cut-out test of rays.h: the material's alpha at the hit, level 0, bilinear. */
static int alpha_solid(const void *ctx, unsigned tri, float b1, float b2)
{
	const struct render_scene *s = ctx;
	const struct render_material *rm = &s->materials.materials[s->tri_material[tri]];
	const float *uv = s->mesh.corner_uvs + 6 * (size_t)tri;
	float b0 = 1.0f - b1 - b2, tu, tv;

	material_uv(rm->alpha, b0 * uv[0] + b1 * uv[2] + b2 * uv[4], b0 * uv[1] + b1 * uv[3] + b2 * uv[5],
		    &tu, &tv);
	return mipmap_sample_level0(&rm->alpha->mip, rm->alpha_channel, tu, tv) >= MATERIAL_ALPHA_CUTOFF;
}

/*
 * The gradients of u and v along each triangle's plane, from the dual
 * basis of its edges e1, e2: f1 = (c e1 - b e2) / det, f2 = (a e2 - b e1)
 * / det with a = e1.e1, b = e1.e2, c = e2.e2, det = a c - b^2, so that
 * f_i . e_j = [i = j] and grad_u = du1 f1 + du2 f2 (in double: slivers).
 */
static void triangle_gradients(const struct mesh *m, const float *corner_normals, size_t t,
			       struct render_triangle *rt)
{
	const uint32_t *tv = m->tri_verts + 3 * t;
	const float *p[3];
	double e1[3], e2[3], a = 0, b = 0, c = 0, det;
	float mag = 0.0f;
	int k, i;

	for (k = 0; k < 3; k++)
		p[k] = m->positions + 3 * (size_t)tv[k];
	for (k = 0; k < 3; k++) {
		e1[k] = (double)p[1][k] - p[0][k];
		e2[k] = (double)p[2][k] - p[0][k];
		a += e1[k] * e1[k];
		b += e1[k] * e2[k];
		c += e2[k] * e2[k];
		for (i = 0; i < 3; i++)
			mag = fmaxf(mag, fabsf(p[i][k]));
	}
	det = a * c - b * b;
	rt->grad_u = rt->grad_v = v3(0, 0, 0);
	rt->magnitude = mag;
	for (i = 0; i < 3; i++) {
		const float *n = corner_normals + 9 * t + 3 * (size_t)i;
		int j, slot = 2 * i;

		for (j = 0; j < 3; j++) {
			if (j == i)
				continue;
			rt->corner_height[slot++] = (float)(((double)p[j][0] - p[i][0]) * n[0] +
							    ((double)p[j][1] - p[i][1]) * n[1] +
							    ((double)p[j][2] - p[i][2]) * n[2]);
		}
	}
	if (m->corner_uvs && det > 1e-30 * a * c && det > 0.0) {
		const float *uv = m->corner_uvs + 6 * t;
		double du1 = (double)uv[2] - uv[0], dv1 = (double)uv[3] - uv[1];
		double du2 = (double)uv[4] - uv[0], dv2 = (double)uv[5] - uv[1];
		double gu[3], gv[3];

		for (k = 0; k < 3; k++) {
			double f1 = (c * e1[k] - b * e2[k]) / det, f2 = (a * e2[k] - b * e1[k]) / det;

			gu[k] = du1 * f1 + du2 * f2;
			gv[k] = dv1 * f1 + dv2 * f2;
		}
		rt->grad_u = v3((float)gu[0], (float)gu[1], (float)gu[2]);
		rt->grad_v = v3((float)gv[0], (float)gv[1], (float)gv[2]);
	}
}

static int load_geometry(struct render_scene *s, const char *path, struct error *err)
{
	if (render_scene_is_asset(path)) {
		if (asset_load(path, &s->asset, err))
			return -1;
		if (!s->asset.mesh[0])
			return error_set(err, ERR_FORMAT, "%s: no mesh to render (add 'mesh = FILE' to [asset])",
					 path);
		/* the asset's line says which mesh is missing, before the loader says why */
		if (access(s->asset.mesh, R_OK))
			return error_set(err, ERR_IO, "%s:%d: cannot read the mesh '%s': %s", path,
					 s->asset.mesh_line, s->asset.mesh, strerror(errno));
		return mesh_read(s->asset.mesh, &s->mesh, err);
	}
	if (mesh_read(path, &s->mesh, err))
		return -1;
	return asset_from_mesh(path, &s->mesh, &s->asset, err);
}

/* Which triangles use which render material; materials the mesh lacks are warned about. */
static int assign_materials(struct render_scene *s, struct error *err)
{
	struct material_set *ms = &s->materials;
	size_t t;
	int i;

	if (asset_expand(&s->asset, &s->mesh, &s->expansion, err))
		return -1;
	for (i = 0; i < s->expansion.nmaterials; i++)
		if (!s->expansion.materials[i].in_mesh &&
		    ms->nwarnings < (int)(sizeof(ms->warnings) / sizeof(ms->warnings[0])))
			snprintf(ms->warnings[ms->nwarnings++], sizeof(ms->warnings[0]),
				 "%.300s:%d: material '%.128s' is not in mesh '%.300s'", s->asset.path,
				 s->expansion.materials[i].am->line, s->expansion.materials[i].am->name,
				 s->asset.mesh);
	s->tri_material = malloc((s->mesh.ntris ? s->mesh.ntris : 1) * sizeof(int32_t));
	if (!s->tri_material)
		return error_set(err, ERR_NOMEM, "'%s': out of memory", s->asset.path);
	for (t = 0; t < s->mesh.ntris; t++) {
		int32_t k = s->expansion.tri_material[t];

		s->tri_material[t] = k >= 0 ? k : ms->nmaterials;
	}
	return 0;
}

/* What the materials that triangles use read: 1 if any samples a texture, 2 if any needs tangents. */
static int materials_in_use(const struct render_scene *s, uint8_t *used)
{
	const struct material_set *ms = &s->materials;
	int i, k, need = 0;
	size_t t;

	memset(used, 0, (size_t)ms->nmaterials + 1);
	for (t = 0; t < s->mesh.ntris; t++)
		used[s->tri_material[t]] = 1;
	for (i = 0; i <= ms->nmaterials; i++) {
		const struct render_material *rm = &ms->materials[i];

		if (!used[i])
			continue;
		for (k = 0; k < MAP_ROLE_COUNT; k++)
			if (rm->tex[k])
				need |= 1;
		if (rm->tex[MAP_NORMAL] || (rm->needs & SHADING_NEEDS_TANGENTS))
			need |= 2;
	}
	return need;
}

static int prepare_shading(struct render_scene *s, struct error *err)
{
	const struct mesh *m = &s->mesh;
	uint8_t *used = malloc((size_t)s->materials.nmaterials + 1);
	int need, any_alpha = 0;
	size_t t;

	if (!used)
		return error_set(err, ERR_NOMEM, "'%s': out of memory", s->asset.path);
	need = materials_in_use(s, used);
	free(used);
	if ((need & 1) && !m->corner_uvs)
		return error_set(err, ERR_FORMAT, "'%s' has no UVs, so its materials' maps cannot be applied",
				 s->asset.mesh);
	s->corner_normals = m->corner_normals;
	if (!s->corner_normals) {
		s->own_normals = mesh_crease_normals(m, s->rays.tri_normals);
		if (!s->own_normals)
			return error_set(err, ERR_NOMEM, "'%s': out of memory for normals", s->asset.mesh);
		s->corner_normals = s->own_normals;
	}
	if ((need & 2) && m->corner_uvs) {
		s->corner_tangents = malloc(12 * (m->ntris ? m->ntris : 1) * sizeof(float));
		if (!s->corner_tangents)
			return error_set(err, ERR_NOMEM, "'%s': out of memory for tangents", s->asset.mesh);
		if (mesh_corner_tangents(m, s->corner_normals, s->corner_tangents, err))
			return -1;
	}
	s->tris = malloc((m->ntris ? m->ntris : 1) * sizeof(*s->tris));
	s->alpha_tris = malloc(m->ntris ? m->ntris : 1);
	if (!s->tris || !s->alpha_tris)
		return error_set(err, ERR_NOMEM, "'%s': out of memory", s->asset.mesh);
	for (t = 0; t < m->ntris; t++) {
		triangle_gradients(m, s->corner_normals, t, &s->tris[t]);
		s->alpha_tris[t] = s->materials.materials[s->tri_material[t]].alpha != NULL;
		any_alpha |= s->alpha_tris[t];
	}
	if (!any_alpha) {
		free(s->alpha_tris);
		s->alpha_tris = NULL;
	}
	ray_scene_set_alpha_test(&s->rays, s->alpha_tris, alpha_solid, s);
	return 0;
}

int render_scene_load(struct render_scene *s, const char *path,
		      const struct render_scene_options *opt, struct error *err)
{
	struct ray_scene_options ro = { 0 };
	struct material_options mo = opt->materials;

	mo.threads = opt->threads;
	memset(s, 0, sizeof(*s));
	if (load_geometry(s, path, err))
		goto fail;
	if (!render_scene_is_asset(path) && s->mesh.mtl_path[0])
		mo.maps_named_in = s->mesh.mtl_path;	/* a bare mesh's map lines are its MTL's */
	if (material_set_load(&s->materials, &s->asset, &mo, err) || assign_materials(s, err))
		goto fail;
	if (s->mesh.mtl_missing &&
	    s->materials.nwarnings < (int)(sizeof(s->materials.warnings) / sizeof(s->materials.warnings[0])))
		snprintf(s->materials.warnings[s->materials.nwarnings++], sizeof(s->materials.warnings[0]),
			 "'%.300s': its MTL file cannot be read; default materials", s->asset.mesh);
	mesh_bounds(&s->mesh, s->lo, s->hi);
	s->units_given = s->asset.units_per_mm > 0.0;
	s->units_per_mm = s->units_given ? s->asset.units_per_mm : RENDER_UNITS_PER_MM;
	ro.threads = opt->threads;
	if (ray_scene_init(&s->rays, &s->mesh, &ro, err))
		goto fail;
	s->rays_ready = 1;
	if (prepare_shading(s, err))
		goto fail;
	return 0;
fail:
	render_scene_release(s);
	return -1;
}

void render_scene_release(struct render_scene *s)
{
	if (!s)
		return;
	if (s->rays_ready)
		ray_scene_release(&s->rays);
	material_set_release(&s->materials);
	asset_expansion_release(&s->expansion);
	asset_release(&s->asset);
	mesh_release(&s->mesh);
	free(s->tri_material);
	free(s->own_normals);
	free(s->corner_tangents);
	free(s->tris);
	free(s->alpha_tris);
	memset(s, 0, sizeof(*s));
}
