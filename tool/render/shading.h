/*
 * shading.h - the render's shading models: pure functions of one shading
 * point, and the parameters each material gives them.
 *
 * A closed set of models (pbrt-style: an enum and a switch in shading.c),
 * one file per family: shade_standard.c (lambert, wrap, blinn_phong),
 * shade_hair.c (hair), shade_cloth.c (cloth, sheen), shade_skin.c (the
 * skin.* models after MODEL_BUILTIN_COUNT, docs/skin.md).  The skin
 * models share one parameter set (presets/shading/skin.ini,
 * render/skin_params.h) and the Kelemen/Szirmay-Kalos specular; those
 * that diffuse light in texture space (shading_texture_space()) give only
 * that specular here, with ambient_scale 0, and the renderer adds the
 * diffused light from their texture-space passes (render/skin_light.h).
 *
 * Units are the talk's (Hable 2010): no 1/pi, so a white Lambert surface
 * facing the sun reflects E_sun.  The renderer computes, per channel,
 *   direct  = E_sun * visibility * out.direct
 *   ambient = E_ambient * AO * albedo * out.ambient_scale
 * so lambert gives direct = albedo * max(N.L, 0) and ambient_scale = 1.
 *
 * Invariants: shade_eval() never returns NaN or Inf, whatever it is handed
 * (NaN or zero vectors, NaN or Inf texels); every output lies in [0, bound]
 * with the bound of shading_output_bound(); direct is exactly 0 where
 * N.L <= shading_horizon(sh).  No Embree, no I/O except shading_init()
 * reading the parameter preset.
 */
#ifndef LT_SHADING_H
#define LT_SHADING_H

#include "core/error.h"
#include "core/vec.h"
#include "io/asset.h"
#include "render/skin_params.h"

enum shading_model {
	MODEL_LAMBERT = 0,	/* the talk's standard diffuse */
	MODEL_WRAP,		/* (N.L + w) / (1 + w) */
	MODEL_BLINN_PHONG,	/* Lambert + Blinn-Phong specular scaled by the specular map */
	MODEL_HAIR,		/* Scheuermann / Kajiya-Kay, as the talk uses it */
	MODEL_CLOTH,		/* Hable's OurCloth() multiplier */
	MODEL_SHEEN,		/* Charlie sheen (Estevez & Kulla 2017), for comparison */
	MODEL_BUILTIN_COUNT,	/* the skin.* models follow, in the talk's order */
	MODEL_SKIN_LAMBERT = MODEL_BUILTIN_COUNT,	/* 1: standard diffuse, with the skin specular */
	MODEL_SKIN_SOG,			/* 2: d'Eon & Luebke's sum of Gaussians in texture space */
	MODEL_SKIN_12TAP_SEPARATE,	/* 3: the ShaderX7 12 taps as a texture-space pass */
	MODEL_SKIN_12TAP_COMBINED,	/* 3a: the 12 taps in the final pass */
	MODEL_SKIN_BENT_NORMALS,	/* 4: a normal per channel */
	MODEL_SKIN_BLENDED_NORMALS,	/* 5: N.L per channel lerped between two normals */
	MODEL_SKIN_REFERENCE,		/* the yardstick: each Gaussian in full 2D */
	MODEL_COUNT
};

/* Every model name, for messages: "lambert, wrap, ..., skin.reference". */
#define SHADING_MODEL_NAMES "lambert, wrap, blinn_phong, hair, cloth, sheen, skin.lambert, " \
	"skin.sog, skin.12tap_separate, skin.12tap_combined, skin.bent_normals, " \
	"skin.blended_normals, skin.reference"

/* "lambert", ..., "skin.reference"; NULL if unknown. */
const char *shading_model_name(enum shading_model m);
int shading_model_parse(const char *name, enum shading_model *out);	/* 0, or -1 */
/* The preset a model's defaults live in, for paths_data_file(): "shading/hair.ini". */
const char *shading_preset_file(enum shading_model m);
/* 1 for the skin.* models. */
int shading_is_skin(enum shading_model m);
/*
 * 1 for the skin models whose diffuse light comes from a texture-space
 * pass over the material's lightmap (skin.sog, skin.12tap_separate,
 * skin.12tap_combined, skin.reference).
 */
int shading_texture_space(enum shading_model m);

/* What a shading point gives the model: world space, unit vectors, linear values. */
struct shade_input {
	struct vec3 n;		/* shading normal (after normal mapping), towards the viewer's side */
	struct vec3 ng;		/* interpolated vertex normal (before normal mapping) */
	struct vec3 t, b;	/* tangent frame at the point (unit, t along +u, b along +v) */
	struct vec3 v;		/* towards the eye */
	struct vec3 l;		/* towards the sun */
	float albedo[3];	/* linear diffuse colour */
	float specular[3];	/* linear specular map value (1 1 1 without a map) */
	float mask;		/* optional mask map sample (1 without a map) */
	float u, v_coord;	/* texture coordinates (for procedural noise) */
	int mask_given;		/* 1: 'mask' comes from a map (hair then uses it instead of its noise) */
};

struct shade_output { float direct[3]; float ambient_scale[3]; };

/* Parameters, one struct per model; shading.c's tables name and bound them. */
struct shading_wrap {
	float wrap;			/* w in (N.L + w) / (1 + w), in [0, 1] */
};

struct shading_blinn_phong {
	float exponent;			/* e of (N.H)^e */
	float specular_scale;		/* multiplies the specular map */
};

enum hair_strand { HAIR_STRAND_U = 0, HAIR_STRAND_V };

struct shading_hair {
	int strand;			/* enum hair_strand: which tangent runs along the hair */
	float diffuse_wrap;		/* diffuse at N.L = 0: saturate(w + (1 - w) N.L) */
	float primary_shift;		/* tangent shift along N of the primary lobe */
	float primary_exponent;
	float primary_color[3];
	float secondary_shift;
	float secondary_exponent;
	float secondary_color[3];	/* times the albedo's hue */
	float mask_desaturation;	/* 0: the diffuse map as specular mask; 1: its luminance */
	float noise_frequency;		/* noise cells per unit of texture space, across strands */
	float noise_stretch;		/* cells this many times longer along strands */
};

struct shading_cloth {			/* Hable 2010, OurCloth() */
	float rim_scale, rim_exponent;
	float inner_scale, inner_exponent;
	float lambert_scale;
};

enum sheen_visibility { SHEEN_VISIBILITY_CHARLIE = 0, SHEEN_VISIBILITY_NEUBELT };

struct shading_sheen {
	float color[3];			/* sheen colour (linear) */
	float roughness;		/* perceptual; alpha = roughness^2 (glTF KHR_materials_sheen) */
	int visibility;			/* enum sheen_visibility */
};

/* A model with its parameters, built once per material by shading_init(). */
struct shading {
	enum shading_model model;
	union {
		struct shading_wrap wrap;
		struct shading_blinn_phong blinn_phong;
		struct shading_hair hair;
		struct shading_cloth cloth;
		struct shading_sheen sheen;
		struct skin_params skin;	/* every skin.* model */
	};
};

/*
 * The model's parameters: every one from the preset (preset_path, or NULL
 * for the shipped shading_preset_file(m) found with paths_data_file()),
 * then the material's model.* overrides from the asset at asset_path.
 * A preset must give every parameter of every model it has a section for;
 * the skin models' preset (skin.ini) may leave out any, which then keep
 * their compiled-in defaults (skin_params.h).
 * Errors name the file and line: "drake.asset:12: unknown parameter
 * 'rim_exp' for model 'cloth' (known: rim_scale, ...)".  Nothing to
 * release: struct shading owns no memory.
 */
int shading_init(struct shading *sh, enum shading_model m, const char *preset_path,
		 const struct asset_param *params, int nparams, const char *asset_path,
		 struct error *err);

void shade_eval(const struct shading *sh, const struct shade_input *in, struct shade_output *out);

/* What the renderer must fill in shade_input beyond n, l and albedo (bit flags). */
enum shading_need {
	SHADING_NEEDS_VIEW = 1 << 0,		/* v */
	SHADING_NEEDS_TANGENTS = 1 << 1,	/* t, b */
	SHADING_NEEDS_UV = 1 << 2,		/* u, v_coord */
	SHADING_NEEDS_SPECULAR = 1 << 3,	/* specular (the material's specular map) */
	SHADING_NEEDS_MASK = 1 << 4,		/* mask, mask_given (the material's mask map) */
	SHADING_NEEDS_NG = 1 << 5		/* ng, besides n (bent and blended normals) */
};
unsigned shading_needs(const struct shading *sh);

/*
 * The cosine N.L at and below which direct is exactly 0: 0 for lambert,
 * blinn_phong, cloth and sheen, -w for wrap, below 0 for hair's wrapped
 * diffuse.  The renderer casts sun shadow rays only where N.L > horizon.
 */
float shading_horizon(const struct shading *sh);

/*
 * An upper bound of every channel of out.direct and out.ambient_scale for
 * any input (texels are clamped to [0, 1]), derived per model in its file.
 */
void shading_output_bound(const struct shading *sh, float *direct_max, float *ambient_scale_max);

/*
 * Why the model does not suit a material of this role, or NULL: wrap on a
 * skin, face or cloth material (the talk's Secret #2: wraparound looks soft
 * in stills but wrong for a key light; only hair, ambient and VFX).  The
 * renderer prints it as a warning with the material's name.
 */
const char *shading_role_warning(enum shading_model m, enum material_role role);

#endif
