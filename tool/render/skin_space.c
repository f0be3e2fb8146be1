/* skin_space.c - a skin material's texture space and a sun's irradiance over it (see skin_space.h). */
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>
#include "render/skin_albedo.h"
#include "render/skin_blur.h"
#include "render/skin_space.h"
#include "scene/uv_overlap.h"

/* Texels per irradiance chunk: one coherent stream of shadow rays each (a few rows of a 1024^2 space). */
#define CHUNK 256

static float clamp01(float x)
{
	return x > 0.0f ? (x < 1.0f ? x : 1.0f) : 0.0f;	/* NaN -> 0 */
}

/* The grid: the caller's, the material's, its diffuse map's, or the default. */
static void grid_size(const struct render_material *rm, const struct skin_params *p, int resolution,
		      int *w, int *h)
{
	const struct material_texture *d = rm->tex[MAP_DIFFUSE];

	if (resolution <= 0)
		resolution = p->resolution;
	if (resolution > 0) {
		*w = *h = resolution;
	} else if (d) {
		*w = d->mip.width[0];
		*h = d->mip.height[0];
	} else {
		*w = *h = SKIN_SPACE_DEFAULT_RESOLUTION;
	}
}

/* The level of detail of t for one texel of a w x h grid (render.c's texture_lod for a footprint of 1/w, 1/h). */
static float texel_lod(const struct material_texture *t, int w, int h)
{
	return mipmap_lod(&t->mip, t->map->scale[0] / (float)w, 0.0f, 0.0f, t->map->scale[1] / (float)h);
}

/* Everything about covered texel k that does not depend on the sun. */
static void texel_setup(struct skin_space *sp, const struct render_scene *s, const struct render_material *rm,
			double mix, size_t k)
{
	const struct uv_sample *smp = &sp->gb.raster.samples[sp->index[k]];
	const float *uv = s->mesh.corner_uvs + 6 * (size_t)smp->tri;
	float b0 = 1.0f - smp->b1 - smp->b2, u = b0 * uv[0] + smp->b1 * uv[2] + smp->b2 * uv[4];
	float v = b0 * uv[1] + smp->b1 * uv[3] + smp->b2 * uv[5], albedo[3];
	struct skin_texel *tx = &sp->texels[k];
	struct texel_point tp;
	double lifted[3];
	int c;

	texel_gbuffer_point(&sp->gb, smp, &tp);
	tx->n = tp.ns;
	if (rm->tex[MAP_NORMAL]) {
		const struct material_texture *t = rm->tex[MAP_NORMAL];
		float rgb[3];

		material_sample_rgb(t, u, v, texel_lod(t, sp->width, sp->height), rgb);
		material_map_normal(rgb, tp.t, tp.b, &tx->n);
	}
	if (rm->tex[MAP_DIFFUSE]) {
		const struct material_texture *t = rm->tex[MAP_DIFFUSE];

		material_sample_rgb(t, u, v, texel_lod(t, sp->width, sp->height), albedo);
	} else {
		memcpy(albedo, rm->albedo, sizeof(albedo));
	}
	for (c = 0; c < 3; c++)
		tx->pre[c] = skin_albedo_factor(clamp01(albedo[c]), mix);
	tx->ao = 1.0f;
	if (rm->tex[MAP_AO]) {
		const struct material_texture *t = rm->tex[MAP_AO];

		tx->ao = clamp01(material_sample_first(t, u, v, texel_lod(t, sp->width, sp->height)));
	}
	render_scene_lift(s, smp->tri, smp->b1, smp->b2, 0, tp.p, lifted);
	tx->origin = ray_offset_origin(lifted, tp.ng, tp.magnitude);
	tx->tri = smp->tri;
}

int skin_space_build(struct skin_space *sp, const struct render_scene *s, int material,
		     const struct skin_params *p, int resolution, int threads, struct error *err)
{
	const struct render_material *rm = &s->materials.materials[material];
	const struct mesh *m = &s->mesh;
	struct uv_raster_options ro;
	struct uv_overlap ov;
	uint8_t *selected = NULL;
	size_t n, i, k, t;
	ptrdiff_t j;

	memset(sp, 0, sizeof(*sp));
	sp->material = material;
	sp->mm_per_unit = 1.0 / s->units_per_mm;
	sp->albedo_mix = p->albedo_mix;
	if (!m->corner_uvs)
		return error_set(err, ERR_FORMAT, "'%s' has no UVs: material '%s''s skin model diffuses light in "
				 "texture space", s->asset.mesh, rm->name);
	grid_size(rm, p, resolution, &sp->width, &sp->height);
	n = (size_t)sp->width * (size_t)sp->height;
	selected = malloc(m->ntris ? m->ntris : 1);
	sp->coverage = malloc(n);
	if (!selected || !sp->coverage) {
		free(selected);
		skin_space_release(sp);
		return error_set(err, ERR_NOMEM, "out of memory for the %dx%d texture space of material '%s'",
				 sp->width, sp->height, rm->name);
	}
	for (t = 0; t < m->ntris; t++)
		selected[t] = s->tri_material[t] == material;
	memset(&ro, 0, sizeof(ro));
	ro.width = sp->width;
	ro.height = sp->height;
	ro.supersample = 1;
	ro.tri_selected = selected;
	/* overlaps from the raster's recorded interiors (scene/uv_overlap.h), the search bake ao and info use */
	if (texel_gbuffer_build_recorded(&sp->gb, m, &ro, err) ||
	    uv_overlap_from_raster(&sp->gb.raster, m, &ov, err)) {
		free(selected);
		skin_space_release(sp);
		return -1;
	}
	for (i = 0; i < ov.npairs; i++)
		sp->overlap_texels += ov.pairs[i].texels;
	uv_overlap_release(&ov);
	free(sp->gb.raster.interiors);	/* found: the passes need only the samples */
	sp->gb.raster.interiors = NULL;
	sp->gb.raster.ninteriors = 0;
	if (skin_stretch_build(&sp->st, &sp->gb, sp->mm_per_unit, p, threads, err)) {
		free(selected);
		skin_space_release(sp);
		return -1;
	}
	free(selected);
	uv_raster_coverage(&sp->gb.raster, sp->coverage);
	for (i = 0; i < n; i++)
		sp->ncovered += sp->coverage[i] != 0;
	sp->index = malloc((sp->ncovered ? sp->ncovered : 1) * sizeof(*sp->index));
	sp->texels = malloc((sp->ncovered ? sp->ncovered : 1) * sizeof(*sp->texels));
	if (!sp->index || !sp->texels) {
		skin_space_release(sp);
		return error_set(err, ERR_NOMEM, "out of memory for the %dx%d texture space of material '%s'",
				 sp->width, sp->height, rm->name);
	}
	for (i = 0, k = 0; i < n; i++)
		if (sp->coverage[i])
			sp->index[k++] = (uint32_t)i;
	#pragma omp parallel for schedule(static, CHUNK) num_threads(skin_threads(threads))
	for (j = 0; j < (ptrdiff_t)sp->ncovered; j++)
		texel_setup(sp, s, rm, p->albedo_mix, (size_t)j);
	return 0;
}

void skin_space_release(struct skin_space *sp)
{
	if (!sp)
		return;
	texel_gbuffer_release(&sp->gb);
	skin_stretch_release(&sp->st);
	free(sp->coverage);
	free(sp->index);
	free(sp->texels);
	memset(sp, 0, sizeof(*sp));
}

/* Covered texels [k0, k1) of one chunk; rays holds CHUNK * nrays rays. */
static void irradiance_chunk(const struct skin_space *sp, const struct ray_scene *rs,
			     const struct skin_sun *sun, size_t k0, size_t k1, struct RTCRay *rays,
			     float *out, size_t *cast)
{
	const int lit = sun->e_sun[0] > 0.0f || sun->e_sun[1] > 0.0f || sun->e_sun[2] > 0.0f;
	int first[CHUNK], nray = 0, q, c;
	size_t k;

	for (k = k0; k < k1; k++) {
		const struct skin_texel *tx = &sp->texels[k];
		float nl = v3_dot(tx->n, sun->sun.l);

		first[k - k0] = -1;
		if (!lit || !(nl > 0.0f))
			continue;
		first[k - k0] = nray;
		for (q = 0; q < sun->nrays; q++) {
			struct vec3 d = sun->sun.l;

			if (sun->sun.one_minus_cos > 0.0f)
				d = sun_disc_dir(&sun->sun, &sun->disc[q], sun_disc_turn(sun->rotation, sp->index[k]));
			ray_set(&rays[nray++], tx->origin, d, INFINITY, tx->tri);
		}
	}
	if (nray)
		ray_occluded_coherent(rs, rays, (unsigned)nray);
	*cast += (size_t)nray;
	for (k = k0; k < k1; k++) {
		const struct skin_texel *tx = &sp->texels[k];
		float *e = out + 3 * (size_t)sp->index[k], direct = 0.0f;

		if (first[k - k0] >= 0) {
			int open = 0;

			for (q = 0; q < sun->nrays; q++)
				open += rays[first[k - k0] + q].tfar >= 0.0f;	/* occluded: -inf */
			direct = v3_dot(tx->n, sun->sun.l) * (float)open / (float)sun->nrays;
		}
		for (c = 0; c < 3; c++)
			e[c] = tx->pre[c] * (sun->e_sun[c] * direct + sun->e_ambient[c] * tx->ao);
	}
}

int skin_space_irradiance(const struct skin_space *sp, const struct ray_scene *rays,
			  const struct skin_sun *sun, int threads, float *out, size_t *rays_cast,
			  struct error *err)
{
	size_t nchunks = (sp->ncovered + CHUNK - 1) / CHUNK, cast = 0;
	int team = skin_threads(threads);
	/* one stream buffer per thread, allocated before the loop so a failure is reported, not skipped */
	struct RTCRay *buf = malloc((size_t)team * CHUNK * (size_t)sun->nrays * sizeof(*buf));
	ptrdiff_t ch;

	if (!buf)
		return error_set(err, ERR_NOMEM, "out of memory for the lightmap's shadow rays");
	memset(out, 0, 3 * (size_t)sp->width * (size_t)sp->height * sizeof(float));
	#pragma omp parallel num_threads(team) reduction(+:cast)
	{
		struct RTCRay *mine = buf + (size_t)omp_get_thread_num() * CHUNK * (size_t)sun->nrays;

		ray_thread_init();
		#pragma omp for schedule(dynamic, 4)
		for (ch = 0; ch < (ptrdiff_t)nchunks; ch++) {
			size_t k0 = (size_t)ch * CHUNK, k1 = k0 + CHUNK < sp->ncovered ? k0 + CHUNK : sp->ncovered;

			irradiance_chunk(sp, rays, sun, k0, k1, mine, out, &cast);
		}
	}
	free(buf);
	*rays_cast += cast;
	return 0;
}
