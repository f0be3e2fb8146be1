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

#include <stddef.h>
#include "core/error.h"
#include "core/map_role.h"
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
	int model_override;			/* 1: every material uses 'model' */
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

/* The map's own texture coordinates: offset + scale * uv (an MTL's -s, -o). */
static inline void material_uv(const struct material_texture *t, float u, float v, float *tu,
			       float *tv)
{
	*tu = t->map->offset[0] + t->map->scale[0] * u;
	*tv = t->map->offset[1] + t->map->scale[1] * v;
}

#endif
