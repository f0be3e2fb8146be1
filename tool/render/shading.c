/*
 * shading.c - model names, parameters (presets and per-material
 * overrides), and the dispatch that makes every shading point safe first.
 *
 * One table per model names each parameter, where it lives in struct
 * shading and the range it must lie in; presets and asset overrides go
 * through the same table, so a parameter cannot be known to one and not
 * the other.  shade_eval() sanitises the input once (unit finite vectors
 * with fallbacks, texels clamped to [0, 1]) so the models in
 * shade_*.c only guard their own formulas' hazards; then it zeroes direct
 * at and below the model's horizon, which makes that invariant exact.
 */
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "core/fsutil.h"
#include "io/ini_file.h"
#include "render/shade_models.h"

static const char *const model_names[MODEL_COUNT] = {
	"lambert", "wrap", "blinn_phong", "hair", "cloth", "sheen", "skin.lambert", "skin.sog",
	"skin.12tap_separate", "skin.12tap_combined", "skin.bent_normals", "skin.blended_normals",
	"skin.reference"
};

const char *shading_model_name(enum shading_model m)
{
	return (unsigned)m < MODEL_COUNT ? model_names[m] : NULL;
}

int shading_is_skin(enum shading_model m)
{
	return m >= MODEL_SKIN_LAMBERT && m < MODEL_COUNT;
}

int shading_texture_space(enum shading_model m)
{
	return m == MODEL_SKIN_SOG || m == MODEL_SKIN_12TAP_SEPARATE || m == MODEL_SKIN_12TAP_COMBINED ||
	       m == MODEL_SKIN_REFERENCE;
}

int shading_model_parse(const char *name, enum shading_model *out)
{
	int i;

	for (i = 0; i < MODEL_COUNT; i++)
		if (!strcmp(name, model_names[i])) {
			*out = (enum shading_model)i;
			return 0;
		}
	return -1;
}

const char *shading_preset_file(enum shading_model m)
{
	switch (m) {
	case MODEL_LAMBERT:
	case MODEL_WRAP:
	case MODEL_BLINN_PHONG:
		return "shading/standard.ini";
	case MODEL_HAIR:
		return "shading/hair.ini";
	case MODEL_CLOTH:
		return "shading/cloth.ini";
	case MODEL_SHEEN:
		return "shading/sheen.ini";
	default:
		return shading_is_skin(m) ? "shading/skin.ini" : NULL;
	}
}

/* -- parameter tables --------------------------------------------------- */

enum param_kind { PARAM_NUMBER, PARAM_COLOR, PARAM_CHOICE };

struct param_def {
	const char *key;
	enum param_kind kind;
	size_t offset;			/* of the float (or int, for a choice) in struct shading */
	float min, max;			/* inclusive, for each number */
	const char *const *choices;	/* NULL-terminated, for PARAM_CHOICE: stored as the index */
};

/*
 * Scales and colours stop at 1000 so the bounds of shading_output_bound()
 * stay far from float overflow; exponents at 10000, where (N.H)^e is
 * already narrower than any normal map resolves.
 */
#define SCALE_MAX 1000.0f
#define EXPONENT_MAX 10000.0f
#define NUMBER(model, field, lo, hi) \
	{ #field, PARAM_NUMBER, offsetof(struct shading, model.field), lo, hi, NULL }
#define COLOR(model, field) \
	{ #field, PARAM_COLOR, offsetof(struct shading, model.field), 0.0f, SCALE_MAX, NULL }
#define CHOICE(model, field, names) \
	{ #field, PARAM_CHOICE, offsetof(struct shading, model.field), 0.0f, 0.0f, names }

static const char *const strand_names[] = { "u", "v", NULL };
static const char *const visibility_names[] = { "charlie", "neubelt", NULL };

static const struct param_def wrap_params[] = {
	NUMBER(wrap, wrap, 0.0f, 1.0f),		/* w = -1 divides by 0 (SHADING-REFERENCE 8.2) */
};
static const struct param_def blinn_phong_params[] = {
	NUMBER(blinn_phong, exponent, 1.0f, EXPONENT_MAX),
	NUMBER(blinn_phong, specular_scale, 0.0f, SCALE_MAX),
};
static const struct param_def hair_params[] = {
	CHOICE(hair, strand, strand_names),
	NUMBER(hair, diffuse_wrap, 0.0f, 0.5f),	/* 0.5: half-Lambert, 0 at N.L = -1 */
	NUMBER(hair, primary_shift, -1.0f, 1.0f),	/* +-1: the tangent tilted 45 degrees */
	NUMBER(hair, primary_exponent, 1.0f, EXPONENT_MAX),
	COLOR(hair, primary_color),
	NUMBER(hair, secondary_shift, -1.0f, 1.0f),
	NUMBER(hair, secondary_exponent, 1.0f, EXPONENT_MAX),
	COLOR(hair, secondary_color),
	NUMBER(hair, mask_desaturation, 0.0f, 1.0f),
	NUMBER(hair, noise_frequency, 1.0f, 65536.0f),	/* 2^16 cells: far finer than any texel */
	NUMBER(hair, noise_stretch, 1.0f, 65536.0f),
};
static const struct param_def cloth_params[] = {
	NUMBER(cloth, rim_scale, 0.0f, SCALE_MAX),
	NUMBER(cloth, rim_exponent, 0.0f, EXPONENT_MAX),
	NUMBER(cloth, inner_scale, 0.0f, SCALE_MAX),
	NUMBER(cloth, inner_exponent, 0.0f, EXPONENT_MAX),
	NUMBER(cloth, lambert_scale, 0.0f, SCALE_MAX),
};
static const struct param_def sheen_params[] = {
	COLOR(sheen, color),
	NUMBER(sheen, roughness, 0.0f, 1.0f),
	CHOICE(sheen, visibility, visibility_names),
};

struct param_table { const struct param_def *defs; int n; };

static struct param_table params_of(enum shading_model m)
{
	struct param_table t = { NULL, 0 };

	switch (m) {
	case MODEL_WRAP:
		t.defs = wrap_params, t.n = (int)(sizeof(wrap_params) / sizeof(wrap_params[0]));
		break;
	case MODEL_BLINN_PHONG:
		t.defs = blinn_phong_params;
		t.n = (int)(sizeof(blinn_phong_params) / sizeof(blinn_phong_params[0]));
		break;
	case MODEL_HAIR:
		t.defs = hair_params, t.n = (int)(sizeof(hair_params) / sizeof(hair_params[0]));
		break;
	case MODEL_CLOTH:
		t.defs = cloth_params, t.n = (int)(sizeof(cloth_params) / sizeof(cloth_params[0]));
		break;
	case MODEL_SHEEN:
		t.defs = sheen_params, t.n = (int)(sizeof(sheen_params) / sizeof(sheen_params[0]));
		break;
	default:
		break;
	}
	return t;
}

/* "rim_scale, rim_exponent, ..." for messages. */
static void known_keys(struct param_table t, char *buf, size_t size)
{
	size_t len = 0;
	int i;

	buf[0] = '\0';
	if (t.n == 0)
		snprintf(buf, size, "none");
	for (i = 0; i < t.n && len < size; i++)
		len += (size_t)snprintf(buf + len, size - len, "%s%s", i ? ", " : "", t.defs[i].key);
}

/* Reads exactly n finite numbers in [lo, hi], separated by blanks. */
static int parse_numbers(const char *s, float *v, int n, float lo, float hi)
{
	char *end;
	int i;

	for (i = 0; i < n; i++) {
		errno = 0;
		v[i] = strtof(s, &end);
		if (end == s || errno || !isfinite(v[i]) || v[i] < lo || v[i] > hi)
			return -1;
		s = end;
	}
	while (*s == ' ' || *s == '\t')
		s++;
	return *s ? -1 : 0;
}

/* Sets one parameter of sh from its text; 'where' is "FILE:LINE". */
static int param_set(struct shading *sh, const struct param_def *d, const char *value,
		     const char *where, struct error *err)
{
	char *base = (char *)sh + d->offset;
	const char *model = shading_model_name(sh->model);
	float v[3];
	int i;

	switch (d->kind) {
	case PARAM_NUMBER:
		if (parse_numbers(value, v, 1, d->min, d->max))
			return error_set(err, ERR_FORMAT,
					 "%s: parameter '%s' for model '%s' must be a number in [%g, %g], not '%s'",
					 where, d->key, model, d->min, d->max, value);
		memcpy(base, v, sizeof(float));
		return 0;
	case PARAM_COLOR:
		if (parse_numbers(value, v, 3, d->min, d->max))
			return error_set(err, ERR_FORMAT,
					 "%s: parameter '%s' for model '%s' must be three numbers in [%g, %g] (linear RGB), not '%s'",
					 where, d->key, model, d->min, d->max, value);
		memcpy(base, v, sizeof(v));
		return 0;
	case PARAM_CHOICE:
		for (i = 0; d->choices[i]; i++)
			if (!strcmp(value, d->choices[i])) {
				memcpy(base, &i, sizeof(int));
				return 0;
			}
		{
			char names[128] = "";
			size_t len = 0;

			for (i = 0; d->choices[i] && len < sizeof(names); i++)
				len += (size_t)snprintf(names + len, sizeof(names) - len, "%s%s",
							i ? ", " : "", d->choices[i]);
			return error_set(err, ERR_FORMAT,
					 "%s: parameter '%s' for model '%s' must be one of %s, not '%s'",
					 where, d->key, model, names, value);
		}
	}
	return error_set(err, ERR_INTERNAL, "%s: parameter '%s' has no kind", where, d->key);
}

/* The definition of key for sh's model, or an error naming the known ones. */
static const struct param_def *param_find(const struct shading *sh, const char *key,
					  const char *where, struct error *err)
{
	struct param_table t = params_of(sh->model);
	char known[512];
	int i;

	for (i = 0; i < t.n; i++)
		if (!strcmp(t.defs[i].key, key))
			return &t.defs[i];
	known_keys(t, known, sizeof(known));
	error_set(err, ERR_FORMAT, "%s: unknown parameter '%s' for model '%s' (known: %s)", where,
		  key, shading_model_name(sh->model), known);
	return NULL;
}

/* -- presets ------------------------------------------------------------ */

/*
 * A preset has one section per model ([wrap], [hair], ...).  Every
 * section is checked in full, so a typo fails whichever model is asked
 * for; only the asked-for model's values are kept.
 */
struct preset_ctx {
	const char *path;
	enum shading_model want;
	struct shading *out;
	struct shading scratch;			/* values of the other sections */
	int section;				/* current model, -1 before the first header */
	int section_line[MODEL_BUILTIN_COUNT];	/* 0 = no such section */
	unsigned seen[MODEL_BUILTIN_COUNT];	/* bit i: parameter i given */
};

static int preset_section(void *user, const char *name, int line, struct error *err)
{
	struct preset_ctx *c = user;
	enum shading_model m;

	if (shading_model_parse(name, &m) || m >= MODEL_BUILTIN_COUNT)
		return error_set(err, ERR_FORMAT,
				 "%s:%d: unknown section '[%s]' (lambert, wrap, blinn_phong, hair, cloth, sheen; "
				 "the skin.* models read shading/skin.ini)", c->path, line, name);
	c->section = (int)m;
	c->section_line[m] = line;
	return 0;
}

static int preset_key(void *user, const char *section, const char *key, const char *value,
		      int line, struct error *err)
{
	struct preset_ctx *c = user;
	struct shading *sh = c->section == (int)c->want ? c->out : &c->scratch;
	const struct param_def *d;
	char where[4200];

	snprintf(where, sizeof(where), "%s:%d", c->path, line);
	if (c->section < 0)
		return error_set(err, ERR_FORMAT, "%s: parameter '%s' outside a [model] section",
				 where, key);
	sh->model = (enum shading_model)c->section;
	d = param_find(sh, key, where, err);
	if (!d || param_set(sh, d, value, where, err))
		return -1;
	c->seen[c->section] |= 1u << (d - params_of(sh->model).defs);
	return 0;
}

static int preset_load(struct shading *sh, const char *path, struct error *err)
{
	static const struct ini_callbacks cb = { preset_section, preset_key };
	struct preset_ctx c;
	int m, i;

	memset(&c, 0, sizeof(c));
	c.path = path;
	c.want = sh->model;
	c.out = sh;
	c.section = -1;
	if (ini_file_parse(path, &cb, &c, err))
		return -1;
	sh->model = c.want;
	if (params_of(c.want).n > 0 && !c.section_line[c.want])
		return error_set(err, ERR_FORMAT, "%s: no [%s] section", path,
				 shading_model_name(c.want));
	for (m = 0; m < MODEL_BUILTIN_COUNT; m++) {
		struct param_table t = params_of((enum shading_model)m);

		if (!c.section_line[m])
			continue;
		for (i = 0; i < t.n; i++)
			if (!(c.seen[m] & (1u << i)))
				return error_set(err, ERR_FORMAT, "%s:%d: [%s] lacks parameter '%s'",
						 path, c.section_line[m], model_names[m], t.defs[i].key);
	}
	return 0;
}

/*
 * The skin models' parameters: skin.ini (every key optional), then the
 * material's overrides, then the checks across keys once all are in.
 */
static int skin_init(struct shading *sh, const char *preset_path, const struct asset_param *params,
		     int nparams, const char *asset_path, struct error *err)
{
	const char *where = asset_path ? asset_path : "(asset)";
	int i;

	if (skin_params_load(preset_path, &sh->skin, err))
		return -1;
	for (i = 0; i < nparams; i++)
		if (skin_params_set(&sh->skin, params[i].key, params[i].value, where, params[i].line, err))
			return -1;
	return nparams ? skin_params_validate(&sh->skin, where, err) : 0;
}

int shading_init(struct shading *sh, enum shading_model m, const char *preset_path,
		 const struct asset_param *params, int nparams, const char *asset_path,
		 struct error *err)
{
	char found[4096], where[4200];
	int i;

	memset(sh, 0, sizeof(*sh));
	if ((unsigned)m >= MODEL_COUNT)
		return error_set(err, ERR_INVALID, "no shading model number %d", (int)m);
	sh->model = m;
	if (!preset_path) {
		if (paths_data_file(shading_preset_file(m), found, sizeof(found), err))
			return -1;
		preset_path = found;
	}
	if (shading_is_skin(m))
		return skin_init(sh, preset_path, params, nparams, asset_path, err);
	if (preset_load(sh, preset_path, err))
		return -1;
	for (i = 0; i < nparams; i++) {
		const struct param_def *d;

		snprintf(where, sizeof(where), "%s:%d", asset_path ? asset_path : "(asset)",
			 params[i].line);
		d = param_find(sh, params[i].key, where, err);
		if (!d || param_set(sh, d, params[i].value, where, err))
			return -1;
	}
	return 0;
}

/* -- evaluation --------------------------------------------------------- */

/*
 * A unit vector from a, or 0 when a is zero or not finite.  The renderer
 * hands unit vectors, so one within 1e-4 of unit length (its dot products
 * then stay within 1e-4 of [-1, 1], which the clamps below absorb) is
 * taken as it is, without a square root; NaN fails that test too.
 */
static int unit_of(struct vec3 a, struct vec3 *out)
{
	float len2 = v3_dot(a, a);

	if (fabsf(len2 - 1.0f) <= 1e-4f) {
		*out = a;
		return 1;
	}
	if (!(len2 > 0.0f) || !isfinite(len2))
		return 0;
	*out = v3_scale(a, 1.0f / sqrtf(len2));
	return 1;
}

/*
 * The renderer replaces bad normals before it calls (and counts them);
 * this is the last line: a zero or NaN shading normal falls back to the
 * interpolated one, then to facing the viewer, then to +z, so the result
 * stays finite and bounded.  A sun direction that is not a direction
 * lights nothing (returns 0).  Only what shading_needs() names is read;
 * the rest gets fixed stand-ins (V = N, the frame of N, white texels), so
 * a model costs no more than it uses.
 */
static int shade_point_make(const struct shade_input *in, unsigned needs, struct shade_point *p)
{
	int lit, c;

	if (!unit_of(in->n, &p->n) && !unit_of(in->ng, &p->n) && !unit_of(in->v, &p->n))
		p->n = v3(0.0f, 0.0f, 1.0f);
	lit = unit_of(in->l, &p->l);
	if (!lit)
		p->l = p->n;
	p->v = p->n;
	if (needs & SHADING_NEEDS_VIEW)
		unit_of(in->v, &p->v);
	p->g = p->n;
	if (needs & SHADING_NEEDS_NG)
		unit_of(in->ng, &p->g);
	if (needs & SHADING_NEEDS_TANGENTS) {
		struct vec3 t, b;
		int has_t = unit_of(in->t, &p->t), has_b = unit_of(in->b, &p->b);

		if (!has_t || !has_b) {
			v3_basis(p->n, &t, &b);
			if (!has_t)
				p->t = t;
			if (!has_b)
				p->b = b;
		}
	} else {
		v3_basis(p->n, &p->t, &p->b);
	}
	p->nl = shade_cos(v3_dot(p->n, p->l));
	p->nv = shade_cos(v3_dot(p->n, p->v));
	for (c = 0; c < 3; c++) {
		p->albedo[c] = shade_unit(in->albedo[c]);
		p->specular[c] = needs & SHADING_NEEDS_SPECULAR ? shade_unit(in->specular[c]) : 1.0f;
	}
	p->mask = 1.0f;
	p->mask_given = 0;
	if (needs & SHADING_NEEDS_MASK) {
		p->mask = shade_unit(in->mask);
		p->mask_given = in->mask_given != 0;
	}
	p->u = p->v_coord = 0.0f;
	if (needs & SHADING_NEEDS_UV) {
		p->u = isfinite(in->u) ? in->u : 0.0f;
		p->v_coord = isfinite(in->v_coord) ? in->v_coord : 0.0f;
	}
	return lit;
}

void shade_eval(const struct shading *sh, const struct shade_input *in, struct shade_output *out)
{
	struct shade_point p;
	int lit = shade_point_make(in, shading_needs(sh), &p), c;

	switch (sh->model) {
	case MODEL_WRAP:
		shade_wrap(&sh->wrap, &p, out);
		break;
	case MODEL_BLINN_PHONG:
		shade_blinn_phong(&sh->blinn_phong, &p, out);
		break;
	case MODEL_HAIR:
		shade_hair(&sh->hair, &p, out);
		break;
	case MODEL_CLOTH:
		shade_cloth(&sh->cloth, &p, out);
		break;
	case MODEL_SHEEN:
		shade_sheen(&sh->sheen, &p, out);
		break;
	case MODEL_LAMBERT:
		shade_lambert(&p, out);
		break;
	default:
		shade_skin(&sh->skin, sh->model, &p, out);
		break;
	}
	if (!lit || !(p.nl > shading_horizon(sh)))
		for (c = 0; c < 3; c++)
			out->direct[c] = 0.0f;
}

unsigned shading_needs(const struct shading *sh)
{
	switch (sh->model) {
	case MODEL_BLINN_PHONG:
		return SHADING_NEEDS_VIEW | SHADING_NEEDS_SPECULAR;
	case MODEL_HAIR:
		return SHADING_NEEDS_VIEW | SHADING_NEEDS_TANGENTS | SHADING_NEEDS_UV |
		       SHADING_NEEDS_MASK;
	case MODEL_CLOTH:
	case MODEL_SHEEN:
		return SHADING_NEEDS_VIEW;
	case MODEL_SKIN_BENT_NORMALS:
	case MODEL_SKIN_BLENDED_NORMALS:
		return SHADING_NEEDS_VIEW | SHADING_NEEDS_SPECULAR | SHADING_NEEDS_NG;
	default:
		/* the skin specular: V, and the specular map as rho_s's mask */
		return shading_is_skin(sh->model) ? SHADING_NEEDS_VIEW | SHADING_NEEDS_SPECULAR : 0;
	}
}

float shading_horizon(const struct shading *sh)
{
	switch (sh->model) {
	case MODEL_WRAP:
		return -sh->wrap.wrap;
	case MODEL_HAIR:
		return shade_hair_horizon(&sh->hair);
	default:
		return 0.0f;
	}
}

void shading_output_bound(const struct shading *sh, float *direct_max, float *ambient_scale_max)
{
	*ambient_scale_max = 1.0f;
	switch (sh->model) {
	case MODEL_BLINN_PHONG:
		*direct_max = shade_blinn_phong_bound(&sh->blinn_phong);
		break;
	case MODEL_HAIR:
		*direct_max = shade_hair_bound(&sh->hair);
		break;
	case MODEL_CLOTH:
		*direct_max = *ambient_scale_max = shade_cloth_bound(&sh->cloth);
		break;
	case MODEL_SHEEN:
		*direct_max = shade_sheen_bound(&sh->sheen);
		break;
	default:
		if (shading_is_skin(sh->model))
			shade_skin_bound(&sh->skin, sh->model, direct_max, ambient_scale_max);
		else
			*direct_max = 1.0f;	/* lambert and wrap: a diffuse factor <= 1 times albedo <= 1 */
		break;
	}
}

const char *shading_role_warning(enum shading_model m, enum material_role role)
{
	if (m == MODEL_WRAP && (role == MATERIAL_SKIN || role == MATERIAL_FACE ||
				role == MATERIAL_CLOTH))
		return "wraparound lighting softens the key light's falloff; Hable 2010, Secret #2: "
		       "avoid it except for hair, ambient and VFX, and let the shading model "
		       "soften skin (use lambert or a skin model, cloth for cloth)";
	return NULL;
}
