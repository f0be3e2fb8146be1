/*
 * check_baked_ao.c - AO multiplied into a diffuse map (Secret #4).
 *
 * If an artist multiplied AO in, diffuse = albedo * AO^k per texel, so the
 * slope of log luminance against log AO over covered texels estimates k
 * (measure_baked_ao, a robust fit): k ~ 1 AO was multiplied in, k ~ 0
 * clean.  The AO comes from the asset's AO map or --ao (resampled to the
 * diffuse map's size), else from a quick internal bake of the mesh.  With
 * neither, the check says "not measured" and never guesses.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "bake/ao.h"
#include "check/checks.h"
#include "check/measure.h"
#include "core/resample.h"

int check_read_companion(const struct map_state *s, const struct check_companion *c, float **plane,
			 struct error *err)
{
	struct texture_request req;
	struct texture tex;
	size_t i, n = (size_t)s->w * (size_t)s->h;
	const char *shown = c->display ? c->display : c->path;

	memset(&req, 0, sizeof(req));
	req.path = c->path;
	req.display = shown;
	req.role = c->role;	/* data: decoded only when the asset names a colour space; packed: never */
	req.channel = c->channel >= 0 ? c->channel : 0;
	req.colorspace = c->colorspace && *c->colorspace ? c->colorspace : NULL;
	req.colorspace_from = c->source;
	req.packing = c->packing;
	req.packing_from = c->packing_from;
	req.max_pixels = s->in->max_pixels;
	*plane = NULL;
	if (texture_load(s->in->color, &req, &tex, err) || texture_resample(&tex, s->w, s->h, shown, err)) {
		texture_release(&tex);
		return -1;
	}
	*plane = malloc(n * sizeof(float));
	if (!*plane) {
		texture_release(&tex);
		return error_set(err, ERR_NOMEM, "'%s': out of memory", shown);
	}
	for (i = 0; i < n; i++)
		(*plane)[i] = tex.img.data[i];
	texture_release(&tex);
	return 0;
}

int check_quick_bake_at(struct map_state *s, int width, int height, int like_bake_ao, float **plane,
			struct error *err)
{
	const struct rule_values *v = s->in->rules;
	struct ao_options opt;
	struct ao_result res;
	struct error why = ERROR_INIT;
	size_t n = (size_t)width * (size_t)height;
	int rc = -1;

	memset(&opt, 0, sizeof(opt));
	memset(&res, 0, sizeof(res));
	opt.width = width;
	opt.height = height;
	opt.samples = (int)rule_get(v, P_BAKED_AO_BAKE_SAMPLES);
	opt.supersample = 1;
	opt.margin = 4;
	opt.seed = 1;
	opt.threads = s->in->threads;
	opt.tri_selected = s->in->tri_selected;
	if (like_bake_ao) {
		opt.distance = AO_DEFAULT_DISTANCE_PERCENT * 0.01 * mesh_diagonal(s->in->mesh);
		opt.falloff = AO_DEFAULT_FALLOFF;
	}
	if (ao_bake(s->in->mesh, &opt, &res, &why)) {
		/* the bake does not know the map: say which one it was for */
		error_set(err, why.code ? why.code : ERR_INTERNAL, "'%s': the quick AO bake: %s", s->in->display,
			  why.msg);
		goto cleanup;
	}
	*plane = malloc(n * sizeof(float));
	if (!*plane) {
		error_set(err, ERR_NOMEM, "'%s': out of memory", s->in->display);
		goto cleanup;
	}
	memcpy(*plane, res.ao.data, n * sizeof(float));
	rc = 0;
cleanup:
	ao_result_release(&res);
	return rc;
}

int check_quick_bake(struct map_state *s, float **plane, struct error *err)
{
	int size = (int)rule_get(s->in->rules, P_BAKED_AO_BAKE_SIZE);
	int bw = s->w < size ? s->w : size, bh = (int)((long long)s->h * bw / s->w);
	float *small = NULL;
	int rc = -1;

	if (bh < 1)
		bh = 1;
	if (check_quick_bake_at(s, bw, bh, 0, &small, err))
		return -1;
	*plane = malloc((size_t)s->w * (size_t)s->h * sizeof(float));
	if (!*plane) {
		error_set(err, ERR_NOMEM, "'%s': out of memory", s->in->display);
		goto cleanup;
	}
	if (resample_plane(small, bw, bh, *plane, s->w, s->h, RESAMPLE_BILINEAR, err)) {
		free(*plane);
		*plane = NULL;
		goto cleanup;
	}
	rc = 0;
cleanup:
	free(small);
	return rc;
}

int check_ao_plane(struct map_state *s, struct error *err)
{
	const struct check_input *in = s->in;
	struct error aoerr = ERROR_INIT;

	if (s->ao || s->ao_error[0])
		return 0;
	if (in->ao.path) {
		if (check_read_companion(s, &in->ao, &s->ao, &aoerr)) {
			/* --ao is this run's own input; an asset's AO map is reported as its own file */
			if (in->ao.source && !strcmp(in->ao.source, "--ao"))
				return error_set(err, aoerr.code, "%s (--ao)", aoerr.msg);
			snprintf(s->ao_error, sizeof(s->ao_error), "%s", aoerr.msg);
			return 0;
		}
		snprintf(s->ao_source, sizeof(s->ao_source), "%s", in->ao.source ? in->ao.source : "ao map");
		return 0;
	}
	if (in->mesh && in->mesh->corner_uvs && rule_get(in->rules, P_BAKED_AO_QUICK_BAKE) > 0) {
		if (check_quick_bake(s, &s->ao, err))
			return -1;
		snprintf(s->ao_source, sizeof(s->ao_source), "quick bake");
		return 0;
	}
	if (in->mesh && !in->mesh->corner_uvs)
		snprintf(s->ao_error, sizeof(s->ao_error), "no AO map, and the mesh has no UVs to bake one on");
	else if (in->mesh)
		snprintf(s->ao_error, sizeof(s->ao_error), "no AO map, and baked_ao.quick_bake = no");
	else
		snprintf(s->ao_error, sizeof(s->ao_error),
			 "no AO map and no mesh (give --ao FILE, --mesh FILE or an .asset)");
	return 0;
}

int check_baked_ao(struct map_state *s, struct error *err)
{
	struct check_measurements *m = &s->out->m;
	double max_k = rule_get(s->in->rules, P_BAKED_AO_MAX_K);
	struct baked_ao_result r;
	struct error why = ERROR_INIT;
	struct finding *f;
	size_t i, n = (size_t)s->w * (size_t)s->h;

	if (!check_enabled(s->in->rules, "baked_ao") || !s->tex.is_color || !s->lum)
		return 0;
	if (check_ao_plane(s, err))
		return -1;
	if (!s->ao) {
		snprintf(m->baked_ao_why, sizeof(m->baked_ao_why), "%.250s", s->ao_error);
		return check_file_add_not_measured(s->out, s->in->display, "baked_ao", max_k, err,
						   "not measured: %s", s->ao_error);
	}
	if (measure_baked_ao(s->lum, s->ao, s->w, s->h, s->albedo_mask, &r, &why)) {
		if (why.code == ERR_NOMEM)
			return error_set(err, why.code, "'%s': %s", s->in->display, why.msg);
		snprintf(m->baked_ao_why, sizeof(m->baked_ao_why), "against the %s: %.190s", s->ao_source, why.msg);
		return check_file_add_not_measured(s->out, s->in->display, "baked_ao", max_k, err,
						   "not measured against the %s: %s", s->ao_source, why.msg);
	}
	m->has_baked_ao = 1;
	m->baked_ao_k = r.k;
	m->baked_ao_k_low = r.k_low;
	m->baked_ao_k_high = r.k_high;
	m->baked_ao_r = r.r;
	snprintf(m->baked_ao_source, sizeof(m->baked_ao_source), "%s", s->ao_source);
	/* flagged only when even the low end of the 95% interval is above the limit */
	if (isnan(max_k) || r.k_low <= max_k)
		return 0;
	f = check_report(s, "baked_ao", P_BAKED_AO_MAX_K, r.k, max_k, err,
			 "AO looks multiplied in: diffuse ~ albedo * AO^k with k = %.2f (95%% %.2f to %.2f, r = %.2f, %zu texel%s, against the %s), above %.2f with 95%% confidence; keep AO in its own map (Secret #4)",
			 r.k, r.k_low, r.k_high, r.r, r.texels, r.texels == 1 ? "" : "s", s->ao_source, max_k);
	if (!f)
		return err->code ? -1 : 0;
	/* where AO darkens the map most */
	for (i = 0; i < n; i++)
		if (s->albedo_mask[i] && s->ao[i] < 1.0f)
			check_heat(s, (int)(i % (size_t)s->w), (int)(i / (size_t)s->w), 1.0f - s->ao[i]);
	return 0;
}
