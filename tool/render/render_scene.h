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
	double units_per_mm;		/* the asset's [asset] units_per_mm, else RENDER_UNITS_PER_MM */
	int units_given;		/* 1: the asset gave it */
	int rays_ready;
};

/*
 * The skin models' scattering distances are in mm, so they need the
 * mesh's unit.  It is the asset's [asset] units_per_mm: a property of the
 * mesh (a head modelled in centimetres is in centimetres under any light),
 * not of the rig.  An asset without it, and a bare mesh, are taken to be
 * in metres, the unit of glTF 2.0 (its specification, "Coordinate System
 * and Units") and of Blender's OBJ export; the command warns when a skin
 * model renders such a mesh, naming the key.
 */
#define RENDER_UNITS_PER_MM 0.001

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

/*
 * The point p of triangle tri at barycentrics (b1, b2) of its corners 1
 * and 2, lifted onto the smooth surface the vertex normals describe
 * (Hanika 2021, "Hacking the Shadow Terminator", Ray Tracing Gems II
 * ch. 4): each corner's tangent plane is where the surface would be near
 * that corner; P' = P - sum_i b_i min(0, (P - p_i) . n_i) n_i moves P out
 * onto them, never in.  A faceted sphere's shadow ray near the terminator
 * then clears the neighbouring facets instead of shadowing in a
 * staircase along them; flat and creased surfaces (n_i = the facet's
 * normal) do not move.  back: the point is seen from behind, its normals
 * negated.  Inline: the render calls it per shadow-ray origin.
 */
static inline void render_scene_lift(const struct render_scene *s, uint32_t tri, float b1, float b2,
				     int back, const double p[3], double out[3])
{
	const float *cn = s->corner_normals + 9 * (size_t)tri, *h = s->tris[tri].corner_height;
	float b[3] = { 1.0f - b1 - b2, b1, b2 }, flip = back ? -1.0f : 1.0f;
	/* (P - p_i) . n_i = sum_j b_j (p_j - p_i) . n_i, from the triangle's table */
	float d[3] = { b[1] * h[0] + b[2] * h[1], b[0] * h[2] + b[2] * h[3], b[0] * h[4] + b[1] * h[5] };
	float lift[3] = { 0.0f, 0.0f, 0.0f };
	int i, k;

	for (i = 0; i < 3; i++) {
		float di = flip * d[i];

		if (di < 0.0f)
			for (k = 0; k < 3; k++)
				lift[k] -= b[i] * di * flip * cn[3 * i + k];
	}
	for (k = 0; k < 3; k++)
		out[k] = p[k] + lift[k];
}

#endif
