/* skin_params.c - skin.* parameters: defaults, skin.ini and overrides (see skin_params.h). */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "io/ini_file.h"
#include "render/skin_params.h"

enum ptype { P_GAUSS, P_NUMBER, P_TRIPLE, P_PAD, P_BOOL, P_SPACING, P_LOBE, P_RES };

struct pdesc {
	const char *section, *key;
	enum ptype type;
	size_t offset;		/* of the field in struct skin_params */
	double lo, hi;		/* accepted range of each number */
	int index;		/* Gaussian number for P_GAUSS */
};

#define OFF(f) offsetof(struct skin_params, f)

static const struct pdesc params[] = {
	{ "profile", "gaussian1", P_GAUSS, 0, 0, 1e3, 0 },
	{ "profile", "gaussian2", P_GAUSS, 0, 0, 1e3, 1 },
	{ "profile", "gaussian3", P_GAUSS, 0, 0, 1e3, 2 },
	{ "profile", "gaussian4", P_GAUSS, 0, 0, 1e3, 3 },
	{ "profile", "gaussian5", P_GAUSS, 0, 0, 1e3, 4 },
	{ "profile", "gaussian6", P_GAUSS, 0, 0, 1e3, 5 },
	{ "texture_space", "resolution", P_RES, OFF(resolution), SKIN_RESOLUTION_MIN, SKIN_RESOLUTION_MAX, 0 },
	{ "texture_space", "albedo_mix", P_NUMBER, OFF(albedo_mix), 0, 1, 0 },
	{ "texture_space", "pad_texels", P_PAD, OFF(pad_texels), 0, 65536, 0 },
	{ "texture_space", "multiscale_stretch", P_BOOL, OFF(multiscale_stretch), 0, 1, 0 },
	{ "texture_space", "sigma_max_texels", P_NUMBER, OFF(sigma_max_texels), 1, 1024, 0 },
	{ "sog", "tap_spacing", P_SPACING, OFF(spacing), 0, 0, 0 },
	{ "reference", "truncation_sigmas", P_NUMBER, OFF(truncation_sigmas), 2, 8, 0 },
	{ "12tap", "scale_mm", P_NUMBER, OFF(scale_mm), 1e-3, 100, 0 },
	{ "bent_normals", "bent", P_TRIPLE, OFF(bent), 0, 1, 0 },
	{ "blended_normals", "blend", P_TRIPLE, OFF(blend), 0, 1, 0 },
	{ "specular", "lobe", P_LOBE, OFF(specular.lobe), 0, 0, 0 },
	{ "specular", "roughness", P_NUMBER, OFF(specular.roughness), 1e-3, 2, 0 },
	{ "specular", "brightness", P_NUMBER, OFF(specular.brightness), 0, 100, 0 },
	{ "specular", "f0", P_NUMBER, OFF(specular.f0), 0, 1, 0 },
};
#define NPARAMS ((int)(sizeof(params) / sizeof(params[0])))

const char *const skin_params_keys[] = {
	"gaussian1", "gaussian2", "gaussian3", "gaussian4", "gaussian5", "gaussian6",
	"resolution", "albedo_mix", "pad_texels", "multiscale_stretch", "sigma_max_texels", "tap_spacing",
	"truncation_sigmas", "scale_mm", "bent", "blend", "lobe", "roughness", "brightness", "f0",
	NULL
};

void skin_params_default(struct skin_params *p)
{
	/*
	 * Fitted on the Lee Perry-Smith head against skin.reference
	 * (docs/skin.md, "Fitted defaults"): G and B by RMSE (least at 0),
	 * R by the terminator's colour shift (the reference's at 1).
	 */
	static const double tint[3] = { 1.0, 0.0, 0.0 };

	memset(p, 0, sizeof(*p));
	memcpy(p->variance_mm2, skin_table14_variance_mm2, sizeof(p->variance_mm2));
	memcpy(p->weight, skin_table14_weight, sizeof(p->weight));
	p->albedo_mix = 0.5;
	p->pad_texels = SKIN_PAD_ALL;
	p->multiscale_stretch = 1;
	p->sigma_max_texels = 64.0;
	p->spacing = SKIN_SPACING_EXACT;
	p->truncation_sigmas = 4.0;
	p->scale_mm = 0.4;
	memcpy(p->bent, tint, sizeof(tint));
	memcpy(p->blend, tint, sizeof(tint));
	p->specular.lobe = SKIN_LOBE_BECKMANN;
	p->specular.roughness = 0.3;
	p->specular.brightness = 0.18;
	p->specular.f0 = 0.028;
}

static int in_range(const double *v, int n, double lo, double hi)
{
	int i;

	for (i = 0; i < n; i++)
		if (!(v[i] >= lo && v[i] <= hi))
			return 0;
	return 1;
}

/* "FILE:LINE: " or "FILE: " into where. */
static void locate(char *where, size_t size, const char *file, int line)
{
	if (line > 0)
		snprintf(where, size, "%s:%d: ", file, line);
	else
		snprintf(where, size, "%s: ", file);
}

static int unknown_key(const char *where, const char *key, struct error *err)
{
	char known[512] = "";
	int i;

	for (i = 0; skin_params_keys[i]; i++) {
		strncat(known, i ? ", " : "", sizeof(known) - strlen(known) - 1);
		strncat(known, skin_params_keys[i], sizeof(known) - strlen(known) - 1);
	}
	return error_set(err, ERR_FORMAT, "%sunknown parameter '%s' for the skin models (known: %s)",
			 where, key, known);
}

static const struct pdesc *find(const char *key)
{
	int i;

	for (i = 0; i < NPARAMS; i++)
		if (!strcmp(params[i].key, key))
			return &params[i];
	return NULL;
}

static int set_one(struct skin_params *p, const struct pdesc *d, const char *value,
		   const char *where, struct error *err)
{
	char *field = (char *)p + d->offset;
	double v[4];

	switch (d->type) {
	case P_GAUSS:
		if (ini_parse_numbers(value, v, 4) || !(v[0] > 0.0) || !in_range(v, 4, d->lo, d->hi))
			return error_set(err, ERR_FORMAT,
					 "%s%s '%s' is not a variance in mm^2 (> 0) and three weights >= 0",
					 where, d->key, value);
		p->variance_mm2[d->index] = v[0];
		memcpy(p->weight[d->index], v + 1, 3 * sizeof(double));
		return 0;
	case P_NUMBER:
		if (ini_parse_numbers(value, v, 1) || !in_range(v, 1, d->lo, d->hi))
			return error_set(err, ERR_FORMAT, "%s%s '%s' is not a number in [%g, %g]",
					 where, d->key, value, d->lo, d->hi);
		memcpy(field, v, sizeof(double));
		return 0;
	case P_TRIPLE:
		if (ini_parse_numbers(value, v, 3) || !in_range(v, 3, d->lo, d->hi))
			return error_set(err, ERR_FORMAT, "%s%s '%s' is not three numbers in [%g, %g]",
					 where, d->key, value, d->lo, d->hi);
		memcpy(field, v, 3 * sizeof(double));
		return 0;
	case P_PAD: {
		int pad;
		if (!strcmp(value, "all")) {
			pad = SKIN_PAD_ALL;
		} else {
			if (ini_parse_numbers(value, v, 1) || !in_range(v, 1, d->lo, d->hi) || v[0] != floor(v[0]))
				return error_set(err, ERR_FORMAT, "%s%s '%s' is not 'all' or a whole number of texels",
						 where, d->key, value);
			pad = (int)v[0];
		}
		memcpy(field, &pad, sizeof(int));
		return 0;
	}
	case P_RES: {
		int res;
		if (!strcmp(value, "diffuse")) {
			res = 0;
		} else {
			if (ini_parse_numbers(value, v, 1) || !in_range(v, 1, d->lo, d->hi) || v[0] != floor(v[0]))
				return error_set(err, ERR_FORMAT,
						 "%s%s '%s' is not 'diffuse' or a whole number of texels in [%g, %g]",
						 where, d->key, value, d->lo, d->hi);
			res = (int)v[0];
		}
		memcpy(field, &res, sizeof(int));
		return 0;
	}
	case P_BOOL: {
		int b;
		if (!strcmp(value, "yes") || !strcmp(value, "1"))
			b = 1;
		else if (!strcmp(value, "no") || !strcmp(value, "0"))
			b = 0;
		else
			return error_set(err, ERR_FORMAT, "%s%s '%s' is not yes or no", where, d->key, value);
		memcpy(field, &b, sizeof(int));
		return 0;
	}
	case P_SPACING: {
		enum skin_tap_spacing s;
		if (!strcmp(value, "exact"))
			s = SKIN_SPACING_EXACT;
		else if (!strcmp(value, "listing"))
			s = SKIN_SPACING_LISTING;
		else
			return error_set(err, ERR_FORMAT, "%s%s '%s' is not exact or listing", where, d->key, value);
		memcpy(field, &s, sizeof(s));
		return 0;
	}
	case P_LOBE: {
		enum skin_specular_lobe l;
		if (!strcmp(value, "beckmann"))
			l = SKIN_LOBE_BECKMANN;
		else if (!strcmp(value, "blinn_phong"))
			l = SKIN_LOBE_BLINN_PHONG;
		else
			return error_set(err, ERR_FORMAT, "%s%s '%s' is not beckmann or blinn_phong",
					 where, d->key, value);
		memcpy(field, &l, sizeof(l));
		return 0;
	}
	}
	return error_set(err, ERR_INTERNAL, "%sparameter '%s' has no parser", where, d->key);
}

int skin_params_set(struct skin_params *p, const char *key, const char *value,
		    const char *file, int line, struct error *err)
{
	const struct pdesc *d = find(key);
	char where[4200];

	locate(where, sizeof(where), file, line);
	if (!d)
		return unknown_key(where, key, err);
	return set_one(p, d, value, where, err);
}

int skin_params_validate(const struct skin_params *p, const char *file, struct error *err)
{
	int i;

	for (i = 1; i < SKIN_NGAUSS; i++)
		if (!(p->variance_mm2[i] > p->variance_mm2[i - 1]))
			return error_set(err, ERR_FORMAT,
					 "%s: gaussian%d's variance %g mm^2 is not above gaussian%d's %g "
					 "(the blurs are incremental)", file, i + 1, p->variance_mm2[i], i,
					 p->variance_mm2[i - 1]);
	return 0;
}

struct load_ctx {
	struct skin_params *p;
	const char *path;
};

static int on_section(void *user, const char *name, int line, struct error *err)
{
	struct load_ctx *c = user;
	int i;

	for (i = 0; i < NPARAMS; i++)
		if (!strcmp(params[i].section, name))
			return 0;
	return error_set(err, ERR_FORMAT, "%s:%d: unknown section '[%s]' (profile, texture_space, sog, "
			 "reference, 12tap, bent_normals, blended_normals, specular)", c->path, line, name);
}

static int on_key(void *user, const char *section, const char *key, const char *value,
		  int line, struct error *err)
{
	struct load_ctx *c = user;
	const struct pdesc *d = find(key);
	char where[4200];

	locate(where, sizeof(where), c->path, line);
	if (!d)
		return unknown_key(where, key, err);
	if (strcmp(d->section, section))
		return error_set(err, ERR_FORMAT, "%s'%s' belongs in [%s], not [%s]", where, key,
				 d->section, section);
	return set_one(c->p, d, value, where, err);
}

int skin_params_load(const char *path, struct skin_params *p, struct error *err)
{
	static const struct ini_callbacks cb = { on_section, on_key };
	struct load_ctx c = { p, path };

	skin_params_default(p);
	if (ini_file_parse(path, &cb, &c, err))
		return -1;
	return skin_params_validate(p, path, err);
}
