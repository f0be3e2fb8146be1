/*
 * skin_space.h - the texture space of one skin material: what its
 * texture-space passes stand on, built once per asset (d'Eon & Luebke
 * 2007, GPU Gems 3 ch. 14: the unwrap pass and the stretch map), and the
 * irradiance of one sun over it.
 *
 * Over a W x H grid of the material's UV square (its [texture_space]
 * resolution, else its diffuse map's size, else
 * SKIN_SPACE_DEFAULT_RESOLUTION): the texel G-buffer of the material's
 * own triangles (scene/texel_gbuffer.h), the stretch map in mm from the
 * asset's units_per_mm (skin_stretch.h), and per covered texel what its
 * irradiance needs whatever the sun: the normal-mapped normal, the
 * albedo, the AO and the shadow ray's origin.  The maps are read as the
 * final pass reads them (through the map's UV transform), trilinear at
 * the level whose texel is one texel of this grid.
 *
 * The irradiance of a sun at texel i is the talk's lighting before the
 * albedo (Hable 2010; GPU Gems 3 ch. 14, step 2, lights with the
 * normal-mapped normal), times the pre-scatter factor albedo_i^mix
 * (skin_albedo.h):
 *
 *   E_i = albedo_i^mix (E_sun V_i max(N_i . L, 0) + E_ambient AO_i)
 *
 * V_i is the fraction of sun_samples shadow rays towards the sun's disc
 * (render/sun_disc.h, turned per texel) that escape, cast only where
 * N.L > 0, from the point lifted onto the smooth surface
 * (render_scene_lift) and offset off its triangle (ray_offset_origin), as
 * the camera's samples cast theirs.
 *
 * Invariant: every covered texel gets a finite irradiance >= 0 for finite
 * rig values, the others 0; each texel is computed alone, so results are
 * identical for any thread count.
 */
#ifndef LT_SKIN_SPACE_H
#define LT_SKIN_SPACE_H

#include <stddef.h>
#include <stdint.h>
#include "core/error.h"
#include "render/render_scene.h"
#include "render/skin_stretch.h"
#include "render/sun_disc.h"
#include "scene/texel_gbuffer.h"

/* The grid of a skin material without a diffuse map or a resolution: GPU Gems 3's 1024^2 maps. */
#define SKIN_SPACE_DEFAULT_RESOLUTION 1024

/* What one covered texel's irradiance needs, whatever the sun. */
struct skin_texel {
	struct vec3 n;		/* the normal-mapped normal, unit */
	struct vec3 origin;	/* the shadow rays' origin */
	float pre[3];		/* albedo^mix, the pre-scatter factor */
	float ao;		/* in [0, 1], 1 without an AO map */
	uint32_t tri;		/* the rays skip it */
};

struct skin_space {
	int material;			/* its index in the scene's materials */
	int width, height;
	double mm_per_unit;		/* 1 / the scene's units_per_mm */
	double albedo_mix;		/* the mix pre[] was computed with */
	struct texel_gbuffer gb;
	struct skin_stretch st;
	uint8_t *coverage;		/* w * h */
	size_t ncovered;
	size_t overlap_texels;		/* inside two selected triangles, counted once per pair of mesh materials */
	uint32_t *index;		/* ncovered texel indices, in row-major order */
	struct skin_texel *texels;	/* ncovered */
};

/*
 * Builds the space of material 'material' of s with the parameters p
 * (its model's), at resolution x resolution when resolution > 0.  Fails
 * for a mesh without UVs or a material with no texel (naming it).
 */
int skin_space_build(struct skin_space *sp, const struct render_scene *s, int material,
		     const struct skin_params *p, int resolution, int threads, struct error *err);
void skin_space_release(struct skin_space *sp);	/* NULL-safe, idempotent */

/* One sun's light for skin_space_irradiance(). */
struct skin_sun {
	struct sun sun;			/* sun_make() */
	const struct disc_point *disc;	/* the disc's points, nrays of them */
	int nrays;			/* shadow rays per texel, >= 1 */
	const float (*rotation)[2];	/* sun_disc_rotations() */
	float e_sun[3];			/* E_sun; all 0: the ambient term alone, no rays */
	float e_ambient[3];
};

/*
 * out (3 * w * h) <- the irradiance E_i above at covered texels, 0
 * elsewhere; *rays_cast += the shadow rays cast.
 */
int skin_space_irradiance(const struct skin_space *sp, const struct ray_scene *rays,
			  const struct skin_sun *sun, int threads, float *out, size_t *rays_cast,
			  struct error *err);

#endif
