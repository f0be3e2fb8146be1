/*
 * material.h - what the renderer shades each asset material with: its
 * shading model with parameters, and its maps as filtered textures.
 *
 * Every map goes through the one texture loader (io/texture.h: the role
 * decides the decode, so diffuse and specular arrive linear, normal, AO,
 * mask and opacity as stored), then into a mip pyramid.  A map that
 * several materials share is loaded once.  Only what a material's model
 * reads is loaded ("model only what the scene needs"): diffuse, normal,
 * AO and opacity always; the specular map for a model that reads it
 * (shading_needs), the mask map likewise.
 *
 * A material is alpha-tested (cut out in primary and shadow rays) when it
 * has an opacity map (MTL map_d), or else a diffuse map with an alpha
 * channel that falls below MATERIAL_ALPHA_CUTOFF somewhere; a diffuse
 * alpha that is opaque everywhere costs nothing.
 */
#ifndef LT_MATERIAL_H
#define LT_MATERIAL_H

#include <float.h>
#include <stddef.h>
#include "core/error.h"
#include "core/map_role.h"
#include "core/vec.h"
#include "io/asset.h"
#include "io/color.h"
#include "render/mipmap.h"
#include "render/shading.h"

/* glTF 2.0's default alphaCutoff: texels below it are cut out. */
#define MATERIAL_ALPHA_CUTOFF 0.5f
/* The albedo of a material with neither a diffuse map nor Kd: Blender's default base colour. */
#define MATERIAL_DEFAULT_ALBEDO 0.8f

/* A map ready to sample. */
struct material_texture {
	struct mipmap mip;
	const struct asset_map *map;	/* path, line, uv transform */
	enum map_role role;
	int alpha_channel;		/* channel holding alpha, or -1 */
	float alpha_min;		/* lowest alpha texel (1 without alpha) */
	char space[64];			/* the space it was decoded from ("raw" for data) */
};

struct render_material {
	const struct asset_material *am;	/* NULL for the default material */
	char name[128];
	enum material_role role;
	struct shading shading;
	unsigned needs;				/* shading_needs() */
	float horizon;				/* shading_horizon() */
	const struct material_texture *tex[MAP_ROLE_COUNT];	/* NULL = no such map (or not needed) */
	float albedo[3];			/* without a diffuse map: Kd, else the default */
	const struct material_texture *alpha;	/* the cut-out's map, or NULL: opaque */
	int alpha_channel;
	int diffuse_normal_paired;		/* diffuse and normal maps of one shape and UV transform */
	int overridden;				/* its model is the options' model_override */
};

/* Every texture of an asset, each map once, and the materials using them. */
struct material_set {
	struct render_material *materials;	/* nmaterials + 1: the last is the default */
	int nmaterials;
	struct material_texture *textures;
	int ntextures;
	char warnings[16][1024];			/* for the command to print */
	int nwarnings;
};

struct material_options {
	const struct color_config *colors;
	int model_override;			/* 1: every material uses 'model' ... */
	int override_skin_only;			/* ... or with this, only the skin materials
						   (material_is_skin), all of them when none is */
	enum shading_model model;
	const char *shading_preset;		/* NULL = the shipped presets */
	const char *maps_named_in;		/* the file map lines refer to (an MTL); NULL = the asset */
	int threads;				/* textures decoded at once, 0 = all cores */
};

/*
 * Sets up one render material per asset material (in the asset's order)
 * plus a default (lambert, MATERIAL_DEFAULT_ALBEDO) for triangles no
 * asset material covers.  A material without 'model' is lambert; an
 * unknown model fails with the asset's file and line.  A map that is
 * missing or unreadable fails naming the map and the line that named it.
 */
int material_set_load(struct material_set *ms, const struct asset *a,
		      const struct material_options *opt, struct error *err);
void material_set_release(struct material_set *ms);	/* NULL-safe, idempotent */

/*
 * 1 for a material --compare shades with each skin approach: role skin or
 * face, or a skin.* model.
 */
int material_is_skin(const struct asset_material *am);

/*
 * Gives every overridden material (not the default one) model m, with
 * its model.* keys as material_set_load() would apply them: --compare
 * switches the approaches over one loaded scene.  m must read no map the
 * load did not (a skin model after a skin model reads the same maps).
 */
int material_set_model(struct material_set *ms, const struct asset *a, enum shading_model m,
		       const char *shading_preset, struct error *err);

/* The map's own texture coordinates: offset + scale * uv (an MTL's -s, -o, an asset's uv_flip). */
static inline void material_uv(const struct material_texture *t, float u, float v, float *tu,
			       float *tv)
{
	*tu = t->map->offset[0] + t->map->scale[0] * u;
	*tv = t->map->offset[1] + t->map->scale[1] * v;
}

/*
 * RGB of a texture sample at the mesh's (u, v), trilinear at lod, whatever
 * its channels: grey (and grey + alpha) repeat the first.  Inline: the
 * render's shading calls it per sample.
 */
static inline void material_sample_rgb(const struct material_texture *t, float u, float v, float lod,
				       float rgb[3])
{
	float px[4];
	float tu, tv;

	material_uv(t, u, v, &tu, &tv);
	mipmap_sample(&t->mip, tu, tv, lod, px);
	if (t->mip.channels >= 3) {
		rgb[0] = px[0];
		rgb[1] = px[1];
		rgb[2] = px[2];
	} else {
		rgb[0] = rgb[1] = rgb[2] = px[0];
	}
}

/* The first channel of a texture sample (AO, masks). */
static inline float material_sample_first(const struct material_texture *t, float u, float v, float lod)
{
	float px[4], tu, tv;

	material_uv(t, u, v, &tu, &tv);
	mipmap_sample(&t->mip, tu, tv, lod, px);
	return px[0];
}

/*
 * A tangent-space normal from the map, in the MikkTSpace frame (t, b, n):
 * n_ts = 2 c - 1.  A zero, non-finite or below-horizon (z <= 0) value
 * keeps the interpolated normal *n; returns 1 then, to be counted.
 */
static inline int material_map_normal(const float rgb[3], struct vec3 t, struct vec3 b, struct vec3 *n)
{
	float x = 2.0f * rgb[0] - 1.0f, y = 2.0f * rgb[1] - 1.0f, z = 2.0f * rgb[2] - 1.0f;
	float len2 = x * x + y * y + z * z;
	struct vec3 m;

	if (!(len2 > 1e-12f && len2 < FLT_MAX && z > 0.0f))
		return 1;
	m = v3_add(v3_add(v3_scale(t, x), v3_scale(b, y)), v3_scale(*n, z));
	*n = v3_normalize_or(m, *n);
	return 0;
}

#endif
