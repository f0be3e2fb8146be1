/* material.c - render materials from an asset's materials (material.h). */
#include <errno.h>
#include <math.h>
#include <omp.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "io/texture.h"
#include "render/material.h"

static void add_warning(struct material_set *ms, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));

static void add_warning(struct material_set *ms, const char *fmt, ...)
{
	int cap = (int)(sizeof(ms->warnings) / sizeof(ms->warnings[0]));
	va_list ap;

	if (ms->nwarnings == cap)
		return;
	va_start(ap, fmt);
	vsnprintf(ms->warnings[ms->nwarnings++], sizeof(ms->warnings[0]), fmt, ap);
	va_end(ap);
}

/* The lowest value of one channel, level 0. */
static float channel_min(const struct mipmap *mm, int channel)
{
	size_t i, n = (size_t)mm->width[0] * (size_t)mm->height[0];
	float lo = 1.0f;

	for (i = 0; i < n; i++)
		lo = fminf(lo, mm->level[0][i * (size_t)mm->channels + (size_t)channel]);
	return lo;
}

/*
 * The texture of a map, shared by (role, path, channel, colour space) as
 * the expansion shares maps: its index, added (not yet loaded) if new.
 */
static int texture_slot(struct material_set *ms, const struct asset_map *map, enum map_role role)
{
	struct material_texture *mt;
	int i;

	for (i = 0; i < ms->ntextures; i++) {
		const struct asset_map *m = ms->textures[i].map;

		if (ms->textures[i].role == role && m->channel == map->channel &&
		    !strcmp(m->path, map->path) && !strcmp(m->colorspace, map->colorspace))
			return i;
	}
	mt = &ms->textures[ms->ntextures];
	memset(mt, 0, sizeof(*mt));
	mt->map = map;
	mt->role = role;
	return ms->ntextures++;
}

#define NOTE_SIZE 700

/*
 * Loads one texture: decoded by the one texture loader, then its pyramid.
 * note[0..1] receive what the command should say about it ("" = nothing).
 */
static int texture_load_one(struct material_texture *mt, const struct asset *a,
			    const struct material_options *opt, char note[2][NOTE_SIZE],
			    struct error *err)
{
	const char *named_in = opt->maps_named_in ? opt->maps_named_in : a->path;
	const struct asset_map *map = mt->map;
	struct texture_request req;
	struct texture tex;
	char from[4200];
	int rc = -1;

	note[0][0] = note[1][0] = '\0';
	/* the line that named the map says which map is missing, before the loader says why */
	if (access(map->path, R_OK))
		return error_set(err, ERR_IO, "%s:%d: cannot read the %s map '%s': %s", named_in, map->line,
				 map_role_name(mt->role), map->path, strerror(errno));
	memset(&req, 0, sizeof(req));
	req.path = map->path;
	req.role = mt->role;
	req.channel = map->channel;
	if (map->colorspace[0]) {
		snprintf(from, sizeof(from), "%s:%d", a->path, map->colorspace_line);
		req.colorspace = map->colorspace;
		req.colorspace_from = from;
	}
	req.min_channels = mt->role == MAP_NORMAL ? 3 : 0;
	if (texture_load(opt->colors, &req, &tex, err))
		return -1;
	if (tex.img.channels > 4) {
		error_set(err, ERR_FORMAT, "'%s' has %d channels; a %s map has at most 4", map->path,
			  tex.img.channels, map_role_name(mt->role));
		goto cleanup;
	}
	if (mipmap_build(&mt->mip, &tex.img, err))
		goto cleanup;
	mt->alpha_channel = tex.info.alpha_channel >= 0 && tex.info.alpha_channel < tex.img.channels
			    ? tex.info.alpha_channel : -1;
	mt->alpha_min = mt->alpha_channel >= 0 ? channel_min(&mt->mip, mt->alpha_channel) : 1.0f;
	snprintf(mt->space, sizeof(mt->space), "%s", tex.space);
	if (tex.note[0])
		snprintf(note[0], NOTE_SIZE, "'%.400s': %s", map->path, tex.note);
	if (mt->mip.nonfinite)
		snprintf(note[1], NOTE_SIZE, "'%.400s': %zu NaN or infinite texel values read as 0",
			 map->path, mt->mip.nonfinite);
	rc = 0;
cleanup:
	texture_release(&tex);
	return rc;
}

/*
 * Every texture the materials need, in parallel (decoding is most of the
 * load); the first failure in the order the materials name their maps is
 * the one reported, whatever the threads did.
 */
static int load_textures(struct material_set *ms, const struct asset *a,
			 const struct material_options *opt, struct error *err)
{
	struct error *errs = calloc((size_t)ms->ntextures + 1, sizeof(*errs));
	char (*notes)[2][NOTE_SIZE] = calloc((size_t)ms->ntextures + 1, sizeof(*notes));
	int i, k, rc = 0;

	if (!errs || !notes) {
		free(errs);
		free(notes);
		return error_set(err, ERR_NOMEM, "'%s': out of memory for textures", a->path);
	}
	#pragma omp parallel for schedule(dynamic, 1) num_threads(opt->threads > 0 ? opt->threads : omp_get_max_threads())
	for (i = 0; i < ms->ntextures; i++)
		texture_load_one(&ms->textures[i], a, opt, notes[i], &errs[i]);
	for (i = 0; i < ms->ntextures && !rc; i++) {
		if (errs[i].code) {
			*err = errs[i];
			rc = -1;
		}
		for (k = 0; k < 2 && !rc; k++)
			if (notes[i][k][0])
				add_warning(ms, "%s", notes[i][k]);
	}
	free(errs);
	free(notes);
	return rc;
}

int material_is_skin(const struct asset_material *am)
{
	enum shading_model m;

	return am->role == MATERIAL_SKIN || am->role == MATERIAL_FACE ||
	       (am->model[0] && !shading_model_parse(am->model, &m) && shading_is_skin(m));
}

/*
 * 1 when --model's override reaches material i (material.h,
 * model_override); i = a->nmaterials is the default material.
 */
static int overridden(const struct asset *a, int i, const struct material_options *opt)
{
	int k;

	if (!opt->model_override)
		return 0;
	if (!opt->override_skin_only || (i < a->nmaterials && material_is_skin(&a->materials[i])))
		return 1;
	for (k = 0; k < a->nmaterials; k++)
		if (material_is_skin(&a->materials[k]))
			return 0;
	return 1;	/* no skin material: the override reaches every one */
}

/*
 * Whether a material's model.* keys apply to model m: they are for its
 * own model (its 'model' key, else lambert), so under an override only
 * when the override is that model, or when both are skin models (which
 * share skin.ini's parameters).
 */
static int own_params(const struct asset_material *am, enum shading_model m)
{
	enum shading_model own = MODEL_LAMBERT;

	if (am->model[0] && shading_model_parse(am->model, &own))
		return 0;
	return own == m || (shading_is_skin(own) && shading_is_skin(m));
}

/* The model of one material: --model, else its 'model' key, else lambert. */
static int material_model(const struct asset *a, int i, const struct material_options *opt,
			  enum shading_model *m, int *own, struct error *err)
{
	const struct asset_material *am = &a->materials[i];

	*own = 1;
	if (!am->model[0]) {
		*m = MODEL_LAMBERT;
	} else if (shading_model_parse(am->model, m)) {
		return error_set(err, ERR_FORMAT, "%s:%d: unknown model '%s' for material '%s' (%s)", a->path,
				 am->model_line, am->model, am->name, SHADING_MODEL_NAMES);
	}
	if (overridden(a, i, opt)) {
		*own = own_params(am, opt->model);
		*m = opt->model;
	}
	return 0;
}

int material_set_model(struct material_set *ms, const struct asset *a, enum shading_model m,
		       const char *shading_preset, struct error *err)
{
	int i;

	for (i = 0; i <= ms->nmaterials; i++) {
		struct render_material *rm = &ms->materials[i];
		const struct asset_material *am = i < ms->nmaterials ? &a->materials[i] : NULL;
		const unsigned maps = SHADING_NEEDS_SPECULAR | SHADING_NEEDS_MASK;
		int own = am && own_params(am, m);

		if (!rm->overridden)
			continue;
		if (shading_init(&rm->shading, m, shading_preset, own ? am->params : NULL,
				 own ? am->nparams : 0, a->path, err))
			return -1;
		/* the default material has no maps, so it reads none it lacks */
		if (am && (shading_needs(&rm->shading) & maps & ~rm->needs))
			return error_set(err, ERR_INVALID, "material '%s': model '%s' reads a map that was not loaded",
					 rm->name, shading_model_name(m));
		rm->needs = shading_needs(&rm->shading);
		rm->horizon = shading_horizon(&rm->shading);
	}
	return 0;
}

static int material_setup(struct material_set *ms, const struct asset *a, int i,
			  const struct material_options *opt, int *tex_slot, struct error *err)
{
	const struct asset_material *am = &a->materials[i];
	struct render_material *rm = &ms->materials[i];
	enum shading_model model;
	const char *why;
	int own, k;

	rm->am = am;
	snprintf(rm->name, sizeof(rm->name), "%s", am->name);
	rm->role = am->role;
	rm->overridden = overridden(a, i, opt);
	if (material_model(a, i, opt, &model, &own, err))
		return -1;
	/* a material's model.* keys are for its own model; --model NAME sets another aside */
	if (shading_init(&rm->shading, model, opt->shading_preset, own ? am->params : NULL,
			 own ? am->nparams : 0, a->path, err))
		return -1;
	rm->needs = shading_needs(&rm->shading);
	rm->horizon = shading_horizon(&rm->shading);
	why = shading_role_warning(model, am->role);
	if (why)
		add_warning(ms, "material '%s' (%s role) uses '%s': %s", am->name,
			    material_role_name(am->role), shading_model_name(model), why);
	for (k = 0; k < 3; k++)
		rm->albedo[k] = am->has_kd ? am->kd[k] : MATERIAL_DEFAULT_ALBEDO;
	for (k = 0; k < MAP_ROLE_COUNT; k++) {
		tex_slot[k] = -1;
		const struct asset_map *map = &am->maps[k];

		if (!map->path[0])
			continue;
		if (k == MAP_SPECULAR && !(rm->needs & SHADING_NEEDS_SPECULAR))
			continue;
		if (k == MAP_MASK && !(rm->needs & SHADING_NEEDS_MASK))
			continue;
		tex_slot[k] = texture_slot(ms, map, (enum map_role)k);
	}
	return 0;
}

/* The loaded textures into the material, and what its cut-out reads. */
static void material_bind(struct material_set *ms, struct render_material *rm, const int *tex_slot)
{
	int k;

	for (k = 0; k < MAP_ROLE_COUNT; k++)
		rm->tex[k] = tex_slot[k] >= 0 ? &ms->textures[tex_slot[k]] : NULL;
	if (rm->tex[MAP_DIFFUSE] && rm->tex[MAP_NORMAL]) {
		const struct material_texture *d = rm->tex[MAP_DIFFUSE], *n = rm->tex[MAP_NORMAL];

		rm->diffuse_normal_paired = mipmap_same_shape(&d->mip, &n->mip) &&
					    !memcmp(d->map->scale, n->map->scale, sizeof(d->map->scale)) &&
					    !memcmp(d->map->offset, n->map->offset, sizeof(d->map->offset));
	}
	if (rm->tex[MAP_OPACITY]) {
		const struct material_texture *t = rm->tex[MAP_OPACITY];

		rm->alpha = t;
		rm->alpha_channel = t->alpha_channel >= 0 ? t->alpha_channel : 0;
	} else if (rm->tex[MAP_DIFFUSE] && rm->tex[MAP_DIFFUSE]->alpha_channel >= 0 &&
		   rm->tex[MAP_DIFFUSE]->alpha_min < MATERIAL_ALPHA_CUTOFF) {
		rm->alpha = rm->tex[MAP_DIFFUSE];
		rm->alpha_channel = rm->tex[MAP_DIFFUSE]->alpha_channel;
	}
}

int material_set_load(struct material_set *ms, const struct asset *a,
		      const struct material_options *opt, struct error *err)
{
	struct render_material *def;
	int i, (*slots)[MAP_ROLE_COUNT];

	memset(ms, 0, sizeof(*ms));
	ms->materials = calloc((size_t)a->nmaterials + 1, sizeof(*ms->materials));
	ms->textures = calloc((size_t)a->nmaterials * MAP_ROLE_COUNT + 1, sizeof(*ms->textures));
	slots = calloc((size_t)a->nmaterials + 1, sizeof(*slots));
	if (!ms->materials || !ms->textures || !slots) {
		free(slots);
		material_set_release(ms);
		return error_set(err, ERR_NOMEM, "'%s': out of memory for materials", a->path);
	}
	ms->nmaterials = a->nmaterials;
	for (i = 0; i < a->nmaterials; i++)
		if (material_setup(ms, a, i, opt, slots[i], err))
			break;
	if (i < a->nmaterials || load_textures(ms, a, opt, err)) {
		free(slots);
		material_set_release(ms);
		return -1;
	}
	for (i = 0; i < a->nmaterials; i++)
		material_bind(ms, &ms->materials[i], slots[i]);
	free(slots);
	def = &ms->materials[a->nmaterials];
	snprintf(def->name, sizeof(def->name), "(no material)");
	def->overridden = overridden(a, a->nmaterials, opt);
	if (shading_init(&def->shading, def->overridden ? opt->model : MODEL_LAMBERT,
			 opt->shading_preset, NULL, 0, a->path, err)) {
		material_set_release(ms);
		return -1;
	}
	def->needs = shading_needs(&def->shading);
	def->horizon = shading_horizon(&def->shading);
	for (i = 0; i < 3; i++)
		def->albedo[i] = MATERIAL_DEFAULT_ALBEDO;
	return 0;
}

void material_set_release(struct material_set *ms)
{
	int i;

	if (!ms)
		return;
	for (i = 0; ms->textures && i < ms->ntextures; i++)
		mipmap_release(&ms->textures[i].mip);
	free(ms->textures);
	free(ms->materials);
	memset(ms, 0, sizeof(*ms));
}
