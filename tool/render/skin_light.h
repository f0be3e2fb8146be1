/*
 * skin_light.h - the texture-space light of a render's skin materials:
 * for every material in use whose model diffuses light in texture space
 * (shading_texture_space()), its texture space (skin_space.h, once per
 * asset), its lightmaps (once per rig and sun position: one per sun, and
 * one of the ambient light alone for the shadow view) and the planes its
 * model's pass makes of them, which the final pass reads per sample:
 *
 *   skin.sog               skin_sog() of the lightmap
 *   skin.12tap_separate    skin_12tap_separate() of the lightmap
 *   skin.reference         skin_reference() of the lightmap
 *   skin.12tap_combined    no plane: the final pass gathers the 12 taps
 *                          from the lightmap itself (skin_12tap_at())
 *
 * A plane (and the combined model's lightmap) holds the diffused light
 * before the post-scatter albedo, padded into the gutters as the lightmap
 * is (skin_blur.h), so the final pass's bilinear read at a point on an
 * island's edge reads the island's own light.  Lightmaps and planes are
 * kept apart, so --compare lights once and runs every approach's pass
 * on the same lightmaps (skin_light_pass() after a model switch).
 *
 * The render (render.h) adds, per sample of such a material and sun k,
 *   albedo^(1 - mix) * skin_light_read(sl, material, k, u, v)
 * to the model's specular (for skin.12tap_combined, one read per pixel
 * and triangle at the mean UV of its samples there, render.c); its shadow view reads the ambient light the
 * same way (light index nsuns), or, when the lightmaps were made without
 * it, takes the talk's unblurred ambient E_ambient AO albedo.
 *
 * Invariant: a read is a convex combination of the plane's valid texels
 * (finite, >= 0), so for any (u, v) it is finite; everything is computed
 * per texel, so any thread count gives identical planes.
 */
#ifndef LT_SKIN_LIGHT_H
#define LT_SKIN_LIGHT_H

#include <stddef.h>
#include "core/error.h"
#include "core/vec.h"
#include "render/render_scene.h"
#include "render/skin_blur.h"
#include "render/skin_space.h"

/* The lightmaps and planes of one render stay under this: 26 bytes a texel a light. */
#define SKIN_LIGHT_MAX_BYTES (4LL << 30)

struct skin_light_options {
	int resolution;		/* every material's grid, N x N; 0 = each material's own */
	int all_skin;		/* also the skin materials whose model is not a texture-space one
				   (--compare lights them once for every approach) */
	int sun_samples;	/* shadow rays per texel towards the sun's disc, >= 1 */
	double sun_angular_diameter_deg;
	int threads;		/* 0 = every processor */
};

struct skin_light_material {
	struct skin_space space;
	struct skin_lightmap *lm;	/* nlights: the suns', then the ambient's */
	float **plane;			/* nlights: the model's pass (NULL for skin.12tap_combined) */
	enum shading_model model;	/* what the planes hold; MODEL_COUNT = no pass yet */
	double scale_mm, size_floor_mm;	/* skin.12tap_combined's kernel */
};

struct skin_light {
	int nscene;			/* the scene's materials, the default one included */
	int *slot;			/* nscene: index into mats, or -1 */
	struct skin_light_material *mats;
	int nmats;
	int nsuns, nlights;		/* nlights = nsuns, + 1 with the ambient lightmap */
	int has_ambient;
	size_t rays;			/* shadow rays cast for the lightmaps */
	double setup_ms;		/* wall clock of skin_light_init(): spaces, stretch maps */
	double irradiance_ms;		/* of the last skin_light_irradiance() */
	double pass_ms;			/* of the last skin_light_pass() */
	char warnings[8][600];		/* for the command to print */
	int nwarnings;
};

/*
 * The spaces of every material of s in use (on some triangle) whose
 * model diffuses in texture space (or, with all_skin, is any skin
 * model); none at all is fine (nmats = 0).  Warns about UVs that overlap
 * or leave [0, 1] in such a material (they mix two surfaces' light).
 */
int skin_light_init(struct skin_light *sl, const struct render_scene *s,
		    const struct skin_light_options *o, struct error *err);

/*
 * The lightmaps for suns (unit, towards each) under E_sun and E_ambient,
 * each padded (skin_lightmap_prepare), plus the ambient one when
 * with_ambient; the previous lightmaps and planes are released.
 */
int skin_light_irradiance(struct skin_light *sl, const struct render_scene *s, const struct vec3 *suns,
			  int nsuns, const float e_sun[3], const float e_ambient[3], int with_ambient,
			  const struct skin_light_options *o, struct error *err);

/* Every material's planes for its current model (s's materials), from its lightmaps. */
int skin_light_pass(struct skin_light *sl, const struct render_scene *s, int threads,
		    struct error *err);

/* 1 when material (a scene index) has texture-space light. */
static inline int skin_light_has(const struct skin_light *sl, int material)
{
	return sl && material >= 0 && material < sl->nscene && sl->slot[material] >= 0;
}

/*
 * The diffused light (before the post-scatter albedo) of light 'light'
 * (sun k, or nsuns: the ambient) at the mesh's (u, v) on material, for
 * its model: a bilinear read of valid texels of the plane, or the 12 taps
 * for skin.12tap_combined; 0 where no valid texel is near.
 */
void skin_light_read(const struct skin_light *sl, int material, int light, float u, float v,
		     float rgb[3]);

void skin_light_release(struct skin_light *sl);	/* NULL-safe, idempotent */

#endif
