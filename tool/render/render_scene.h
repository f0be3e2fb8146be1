/*
 * render_scene.h - an asset made ready to render: the mesh with its
 * normals and MikkTSpace tangents, the materials with their textures, the
 * Embree scene with the alpha test of cut-out materials, and the
 * per-triangle data a shading point needs.
 *
 * Loading does everything that can fail before any pixel is traced, so a
 * bad asset fails in milliseconds with its file (and line) named.  World
 * space is the mesh's own; nothing is transformed.  Tangents are computed
 * only when some material reads them (a normal map, or a model that needs
 * the tangent frame).
 */
#ifndef LT_RENDER_SCENE_H
#define LT_RENDER_SCENE_H

#include <stdint.h>
#include "core/mesh.h"
#include "core/vec.h"
#include "io/asset.h"
#include "io/asset_expand.h"
#include "render/material.h"
#include "scene/rays.h"

/* Per triangle: what a shading point reads besides the mesh. */
struct render_triangle {
	struct vec3 grad_u, grad_v;	/* gradients of u and v along the triangle's plane: footprints in UV */
	float magnitude;		/* largest |coordinate| of its corners (ray offsets) */
	/*
	 * (p_j - p_i) . n_i for corners i != j, n_i its corner normal, in the
	 * order 01 02 10 12 20 21: a point's height above corner i's tangent
	 * plane is linear in the barycentrics, sum_j b_j (p_j - p_i) . n_i
	 * (the terminator lift, render.c).
	 */
	float corner_height[6];
};

struct render_scene {
	struct asset asset;
	struct mesh mesh;
	struct asset_expansion expansion;
	struct material_set materials;	/* materials.materials[expansion index], default last */
	int32_t *tri_material;		/* ntris: index into materials.materials */
	const float *corner_normals;	/* 9 * ntris: the file's or own_normals */
	float *own_normals;
	float *corner_tangents;		/* 12 * ntris MikkTSpace (t, sign), or NULL if unused */
	struct render_triangle *tris;
	uint8_t *alpha_tris;		/* ntris: 1 = its material is alpha-tested; NULL = none */
	struct ray_scene rays;
	float lo[3], hi[3];		/* bounds of the mesh */
	int rays_ready;
};

struct render_scene_options {
	struct material_options materials;
	int threads;			/* Embree build threads, 0 = all */
};

/*
 * path: an .asset, or a mesh (with its MTL).  On failure everything is
 * released; the message names the file (and line) at fault.
 */
int render_scene_load(struct render_scene *s, const char *path,
		      const struct render_scene_options *opt, struct error *err);
void render_scene_release(struct render_scene *s);	/* NULL-safe, idempotent */

/* 1 when path names an asset manifest (*.asset), else a mesh. */
int render_scene_is_asset(const char *path);

#endif
