/* skin_light.c - the skin materials' lightmaps, passes and reads (see skin_light.h). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "core/clock.h"
#include "render/skin_12tap.h"
#include "render/skin_light.h"
#include "render/skin_reference.h"
#include "render/skin_sog.h"

static void add_warning(struct skin_light *sl, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

static void add_warning(struct skin_light *sl, const char *fmt, ...)
{
	va_list ap;

	if (sl->nwarnings == (int)(sizeof(sl->warnings) / sizeof(sl->warnings[0])))
		return;
	va_start(ap, fmt);
	vsnprintf(sl->warnings[sl->nwarnings++], sizeof(sl->warnings[0]), fmt, ap);
	va_end(ap);
}

/* The lightmaps and planes of one material. */
static void release_lights(struct skin_light_material *m, int nlights)
{
	int k;

	for (k = 0; m->lm && k < nlights; k++)
		skin_lightmap_release(&m->lm[k]);
	for (k = 0; m->plane && k < nlights; k++)
		free(m->plane[k]);
	free(m->lm);
	free(m->plane);
	m->lm = NULL;
	m->plane = NULL;
	m->model = MODEL_COUNT;
}

/* The parameters of scene material i (a skin model's: the union's skin member). */
static const struct skin_params *params_of(const struct render_scene *s, int i)
{
	return &s->materials.materials[i].shading.skin;
}

/* Warnings about a layout that texture-space diffusion cannot read as one surface. */
static void warn_layout(struct skin_light *sl, const struct render_scene *s, const struct skin_space *sp)
{
	const struct uv_raster_stats *st = &sp->gb.raster.stats;
	const char *name = s->materials.materials[sp->material].name;

	if (sp->overlap_texels)
		add_warning(sl, "material '%.128s': its UVs overlap on %zu texels of its %dx%d texture space, "
			    "where the skin passes mix the light of the overlapping surfaces", name,
			    sp->overlap_texels, sp->width, sp->height);
	if (st->outside_tris)
		add_warning(sl, "material '%.128s': %zu triangles have UVs outside [0, 1], outside its "
			    "texture space: their skin light is read at its edge", name, st->outside_tris);
	if (sp->st.degenerate_texels)
		add_warning(sl, "material '%.128s': %zu covered texels lie on triangles of no world size; "
			    "their stretch is filled from their neighbours", name, sp->st.degenerate_texels);
}

int skin_light_init(struct skin_light *sl, const struct render_scene *s,
		    const struct skin_light_options *o, struct error *err)
{
	const struct material_set *ms = &s->materials;
	double t0 = clock_wall_seconds();
	uint8_t *used;
	size_t t;
	int i;

	memset(sl, 0, sizeof(*sl));
	sl->nscene = ms->nmaterials + 1;
	sl->slot = malloc((size_t)sl->nscene * sizeof(int));
	sl->mats = calloc((size_t)sl->nscene, sizeof(*sl->mats));
	used = calloc((size_t)sl->nscene, 1);
	if (!sl->slot || !sl->mats || !used) {
		free(used);
		skin_light_release(sl);
		return error_set(err, ERR_NOMEM, "out of memory for the skin materials");
	}
	for (t = 0; t < s->mesh.ntris; t++)
		used[s->tri_material[t]] = 1;
	for (i = 0; i < sl->nscene; i++) {
		enum shading_model m = ms->materials[i].shading.model;
		struct skin_light_material *lm = &sl->mats[sl->nmats];

		sl->slot[i] = -1;
		if (!used[i] || !(shading_texture_space(m) || (o->all_skin && shading_is_skin(m))))
			continue;
		if (skin_space_build(&lm->space, s, i, params_of(s, i), o->resolution, o->threads, err)) {
			free(used);
			skin_light_release(sl);
			return -1;
		}
		lm->model = MODEL_COUNT;
		warn_layout(sl, s, &lm->space);
		sl->slot[i] = sl->nmats++;
	}
	free(used);
	sl->setup_ms = 1e3 * (clock_wall_seconds() - t0);
	return 0;
}

/* Refuses lightmaps and planes beyond SKIN_LIGHT_MAX_BYTES, before allocating any. */
static int check_budget(const struct skin_light *sl, int nlights, struct error *err)
{
	long long bytes = 0;
	int i;

	for (i = 0; i < sl->nmats; i++)
		bytes += 26LL * sl->mats[i].space.width * sl->mats[i].space.height * nlights;
	if (bytes > SKIN_LIGHT_MAX_BYTES)
		return error_set(err, ERR_LIMIT,
				 "the skin materials' lightmaps for %d lights need %.1f GiB (at most %.0f): "
				 "fewer --sweep positions or a smaller --texture-size", nlights,
				 (double)bytes / (1 << 30), (double)SKIN_LIGHT_MAX_BYTES / (1 << 30));
	return 0;
}

int skin_light_irradiance(struct skin_light *sl, const struct render_scene *s, const struct vec3 *suns,
			  int nsuns, const float e_sun[3], const float e_ambient[3], int with_ambient,
			  const struct skin_light_options *o, struct error *err)
{
	double t0 = clock_wall_seconds();
	int nlights = nsuns + (with_ambient != 0), i, k, nrays = o->sun_samples > 0 ? o->sun_samples : 1;
	float rotation[SUN_DISC_ROTATIONS][2];
	struct disc_point *disc;
	float *tmp = NULL;
	size_t most = 0;

	for (i = 0; i < sl->nmats; i++)
		release_lights(&sl->mats[i], sl->nlights);
	sl->nsuns = sl->nlights = 0;
	sl->has_ambient = 0;
	sl->rays = 0;
	if (check_budget(sl, nlights, err))
		return -1;
	for (i = 0; i < sl->nmats; i++) {
		size_t n = (size_t)sl->mats[i].space.width * (size_t)sl->mats[i].space.height;
		most = n > most ? n : most;
	}
	disc = malloc((size_t)nrays * sizeof(*disc));
	tmp = malloc(3 * (most ? most : 1) * sizeof(float));
	if (!disc || !tmp) {
		free(disc);
		free(tmp);
		return error_set(err, ERR_NOMEM, "out of memory for the skin lightmaps");
	}
	sun_disc_points(disc, nrays, sun_disc_one_minus_cos(o->sun_angular_diameter_deg));
	sun_disc_rotations(rotation);
	for (i = 0; i < sl->nmats; i++) {
		struct skin_light_material *m = &sl->mats[i];
		const struct skin_params *p = params_of(s, m->space.material);

		m->lm = calloc((size_t)nlights, sizeof(*m->lm));
		m->plane = calloc((size_t)nlights, sizeof(*m->plane));
		if (!m->lm || !m->plane) {
			error_set(err, ERR_NOMEM, "out of memory for the skin lightmaps");
			goto fail;
		}
		if (p->albedo_mix != m->space.albedo_mix) {
			error_set(err, ERR_INVALID, "material '%s': albedo_mix changed after its texture space was built",
				  s->materials.materials[m->space.material].name);
			goto fail;
		}
		for (k = 0; k < nlights; k++) {
			struct skin_sun sun;

			memset(&sun, 0, sizeof(sun));
			sun.sun = sun_make(k < nsuns ? suns[k] : v3(0, 1, 0), o->sun_angular_diameter_deg);
			sun.disc = disc;
			sun.nrays = nrays;
			sun.rotation = (const float (*)[2])rotation;
			memcpy(sun.e_ambient, e_ambient, sizeof(sun.e_ambient));
			if (k < nsuns)
				memcpy(sun.e_sun, e_sun, sizeof(sun.e_sun));
			if (skin_space_irradiance(&m->space, &s->rays, &sun, o->threads, tmp, &sl->rays, err) ||
			    skin_lightmap_prepare(&m->lm[k], m->space.width, m->space.height, tmp, m->space.coverage,
						  p->pad_texels, err))
				goto fail;
		}
	}
	free(disc);
	free(tmp);
	sl->nsuns = nsuns;
	sl->nlights = nlights;
	sl->has_ambient = with_ambient != 0;
	sl->irradiance_ms = 1e3 * (clock_wall_seconds() - t0);
	return 0;
fail:
	free(disc);
	free(tmp);
	for (i = 0; i < sl->nmats; i++)
		release_lights(&sl->mats[i], nlights);
	return -1;
}

/* One plane of material m's model from lightmap k. */
static int pass_one(struct skin_light_material *m, const struct skin_params *p, int k, int threads,
		    struct error *err)
{
	const struct skin_lightmap *lm = &m->lm[k];
	float *out = malloc(3 * (size_t)lm->width * (size_t)lm->height * sizeof(float));
	int rc;

	if (!out)
		return error_set(err, ERR_NOMEM, "out of memory for a %dx%d skin pass", lm->width, lm->height);
	switch (m->model) {
	case MODEL_SKIN_SOG:
		rc = skin_sog(lm, &m->space.st, p, threads, out, err);
		break;
	case MODEL_SKIN_12TAP_SEPARATE:
		rc = skin_12tap_separate(lm, &m->space.st, p->scale_mm, skin_size_floor_mm(p), threads, out, err);
		break;
	default:
		rc = skin_reference(lm, &m->space.st, p, threads, out, err);
		break;
	}
	if (rc) {
		free(out);
		return -1;
	}
	m->plane[k] = out;
	return 0;
}

int skin_light_pass(struct skin_light *sl, const struct render_scene *s, int threads,
		    struct error *err)
{
	double t0 = clock_wall_seconds();
	int i, k;

	for (i = 0; i < sl->nmats; i++) {
		struct skin_light_material *m = &sl->mats[i];
		const struct skin_params *p = params_of(s, m->space.material);
		enum shading_model model = s->materials.materials[m->space.material].shading.model;

		for (k = 0; k < sl->nlights; k++) {
			free(m->plane[k]);
			m->plane[k] = NULL;
		}
		m->model = model;
		m->scale_mm = p->scale_mm;
		m->size_floor_mm = skin_size_floor_mm(p);
		/* the 12 taps read a packed lightmap 4 wide (skin_lightmap_pack) */
		for (k = 0; k < sl->nlights; k++)
			if ((model == MODEL_SKIN_12TAP_COMBINED || model == MODEL_SKIN_12TAP_SEPARATE) &&
			    !m->lm[k].rgba && skin_lightmap_pack(&m->lm[k], threads, err))
				return -1;
		if (model != MODEL_SKIN_SOG && model != MODEL_SKIN_12TAP_SEPARATE && model != MODEL_SKIN_REFERENCE)
			continue;	/* combined reads the lightmap; the others have no texture-space light */
		for (k = 0; k < sl->nlights; k++)
			if (pass_one(m, p, k, threads, err))
				return -1;
	}
	sl->pass_ms = 1e3 * (clock_wall_seconds() - t0);
	return 0;
}

void skin_light_read(const struct skin_light *sl, int material, int light, float u, float v,
		     float rgb[3])
{
	const struct skin_light_material *m = &sl->mats[sl->slot[material]];
	const struct skin_lightmap *lm = &m->lm[light];
	double x, y;
	float acc[3] = { 0.0f, 0.0f, 0.0f }, used;
	int c;

	rgb[0] = rgb[1] = rgb[2] = 0.0f;
	if (m->model == MODEL_SKIN_12TAP_COMBINED) {
		skin_12tap_at(lm, &m->space.st, m->scale_mm, m->size_floor_mm, u, v, rgb);
		return;
	}
	if (!m->plane[light])
		return;
	/* texel coordinates (skin_blur.h), kept on the map: UVs past [0, 1] read its edge */
	x = (double)u * lm->width - 0.5;
	y = (1.0 - (double)v) * lm->height - 0.5;
	x = x > 0.0 ? (x < lm->width - 1 ? x : lm->width - 1) : 0.0;	/* NaN -> 0 */
	y = y > 0.0 ? (y < lm->height - 1 ? y : lm->height - 1) : 0.0;
	used = skin_tap_bilinear(m->plane[light], 3, lm->valid, lm->width, lm->height, x, y, acc);
	if (used > 0.0f)
		for (c = 0; c < 3; c++)
			rgb[c] = acc[c] / used;
}

void skin_light_release(struct skin_light *sl)
{
	int i;

	if (!sl)
		return;
	for (i = 0; sl->mats && i < sl->nmats; i++) {
		release_lights(&sl->mats[i], sl->nlights);
		skin_space_release(&sl->mats[i].space);
	}
	free(sl->mats);
	free(sl->slot);
	memset(sl, 0, sizeof(*sl));
}
