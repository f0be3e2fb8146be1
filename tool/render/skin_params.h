/*
 * skin_params.h - the parameters of the skin.* shading models, their
 * defaults and their loader (presets/shading/skin.ini, then an asset's
 * per-material "model.KEY = VALUE" overrides).
 *
 * skin_params_default() holds the compiled-in defaults and the shipped
 * skin.ini states the same values with their sources (a unit test keeps
 * the two equal).  Every key is optional in a file: a file overrides the
 * defaults it names.  Keys are unique across sections, so an override
 * names the key alone ("model.scale_mm = 0.35").  skin_params_validate()
 * checks what one key cannot (variances increasing) and runs after the
 * file and after the overrides.
 */
#ifndef LT_SKIN_PARAMS_H
#define LT_SKIN_PARAMS_H

#include "core/error.h"
#include "render/skin_profile.h"

#define SKIN_PAD_ALL (-1)	/* pad every gutter texel (same value as DILATE_ALL) */
#define SKIN_RESOLUTION_MIN 4
#define SKIN_RESOLUTION_MAX 16384	/* 2^28 texels: 3 GiB per float RGB plane */

/* How a 7-tap pass spaces its taps (skin_blur.h). */
enum skin_tap_spacing {
	SKIN_SPACING_EXACT = 0,	/* the step whose kernel, with its linear interpolation, has the variance */
	SKIN_SPACING_LISTING	/* GPU Gems 3's step of one sigma (7.9 % more variance, plus interpolation) */
};

enum skin_specular_lobe {
	SKIN_LOBE_BECKMANN = 0,
	SKIN_LOBE_BLINN_PHONG
};

struct skin_specular_params {
	double roughness;		/* Beckmann m (the Blinn-Phong exponent is derived from it) */
	double brightness;		/* rho_s */
	double f0;			/* Fresnel reflectance at normal incidence */
	enum skin_specular_lobe lobe;
};

struct skin_params {
	/* [profile]: gaussianN = variance_mm2 w_r w_g w_b */
	double variance_mm2[SKIN_NGAUSS];
	double weight[SKIN_NGAUSS][3];
	/* [texture_space] */
	int resolution;			/* N: the passes run over N x N texels; 0 = the diffuse map's size */
	double albedo_mix;		/* 0 = all albedo after the blur, 1 = all before */
	int pad_texels;			/* gutter texels padded before blurring; SKIN_PAD_ALL */
	int multiscale_stretch;		/* blur the stretch map level by level (d'Eon) */
	double sigma_max_texels;	/* a Gaussian is never wider than this in texels */
	/* [sog] */
	enum skin_tap_spacing spacing;
	/* [reference] */
	double truncation_sigmas;	/* the 2D gather reaches this many sigmas */
	/* [12tap] */
	double scale_mm;		/* mm per unit of the 12-tap offsets */
	/* [bent_normals] and [blended_normals]: per channel, 1 = the geometric normal */
	double bent[3];
	double blend[3];
	/* [specular] */
	struct skin_specular_params specular;
};

void skin_params_default(struct skin_params *p);
/* Starts from the defaults; errors say "FILE:LINE: ...". */
int skin_params_load(const char *path, struct skin_params *p, struct error *err);
/* One key from anywhere (file is named in errors, with line when > 0). */
int skin_params_set(struct skin_params *p, const char *key, const char *value,
		    const char *file, int line, struct error *err);
int skin_params_validate(const struct skin_params *p, const char *file, struct error *err);

/* The keys, in file order, NULL-terminated (for "known: ..." and tests). */
extern const char *const skin_params_keys[];

#endif
