/* compare.c - the skin approaches side by side, timed and measured (see compare.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "render/compare.h"

const enum shading_model compare_models[COMPARE_APPROACHES] = {
	MODEL_SKIN_LAMBERT, MODEL_SKIN_SOG, MODEL_SKIN_12TAP_SEPARATE, MODEL_SKIN_12TAP_COMBINED,
	MODEL_SKIN_BENT_NORMALS, MODEL_SKIN_BLENDED_NORMALS, MODEL_SKIN_REFERENCE
};

/*
 * Black, through red and orange to yellow and white: the order of a
 * black body's colours as it heats, so brighter always reads as more
 * (display RGB; the ends are black and white, so the ramp's luminance
 * rises monotonically).
 */
const float compare_ramp[COMPARE_RAMP_STOPS][3] = {
	{ 0.0f, 0.0f, 0.0f }, { 0.55f, 0.0f, 0.05f }, { 0.95f, 0.35f, 0.0f }, { 1.0f, 0.85f, 0.25f },
	{ 1.0f, 1.0f, 1.0f }
};

/* Sum of squared differences and count over covered pixels, per the frames' alpha. */
double compare_rmse(const struct image *a, const struct image *b)
{
	size_t i, n = (size_t)a->width * (size_t)a->height, count = 0;
	double sq = 0.0;
	int c;

	for (i = 0; i < n; i++) {
		const float *p = a->data + 4 * i, *q = b->data + 4 * i;

		if (!(p[3] > 0.0f || q[3] > 0.0f))
			continue;
		count++;
		for (c = 0; c < 3; c++)
			sq += ((double)p[c] - q[c]) * ((double)p[c] - q[c]);
	}
	return count ? sqrt(sq / (3.0 * (double)count)) : 0.0;
}

double compare_max_abs(const struct image *a, const struct image *b)
{
	size_t i, n = (size_t)a->width * (size_t)a->height;
	double most = 0.0;
	int c;

	for (i = 0; i < n; i++) {
		const float *p = a->data + 4 * i, *q = b->data + 4 * i;

		if (!(p[3] > 0.0f || q[3] > 0.0f))
			continue;
		for (c = 0; c < 3; c++)
			most = fmax(most, fabs((double)p[c] - q[c]));
	}
	return most;
}

double compare_terminator(const struct image *frame, const struct image *normals, struct vec3 sun)
{
	size_t i, n = (size_t)frame->width * (size_t)frame->height, count = 0;
	double sum = 0.0;

	for (i = 0; i < n; i++) {
		const float *p = frame->data + 4 * i, *nn = normals->data + 3 * i;
		double nl = (double)nn[0] * sun.x + (double)nn[1] * sun.y + (double)nn[2] * sun.z;
		double rgb = (double)p[0] + p[1] + p[2];

		/* (R - B) / (R + G + B) does not change with the coverage the colour is premultiplied by */
		if (!(p[3] > 0.0f) || !(nl > 0.0 && nl < COMPARE_TERMINATOR_NL) || !(rgb > 0.0))
			continue;
		sum += ((double)p[0] - p[2]) / rgb;
		count++;
	}
	return count ? sum / (double)count : 0.0;
}

/* The ramp at t in [0, 1] (NaN -> 0), linearly between its stops. */
static void ramp_at(double t, float rgb[3])
{
	double x = (t > 0.0 ? (t < 1.0 ? t : 1.0) : 0.0) * (COMPARE_RAMP_STOPS - 1);
	int k = (int)x, c;
	float f;

	if (k >= COMPARE_RAMP_STOPS - 1)
		k = COMPARE_RAMP_STOPS - 2;
	f = (float)(x - k);
	for (c = 0; c < 3; c++)
		rgb[c] = compare_ramp[k][c] + f * (compare_ramp[k + 1][c] - compare_ramp[k][c]);
}

int compare_heat_map(const struct image *a, const struct image *ref, double high, const float background[3],
		     struct image *out, struct error *err)
{
	size_t i, n = (size_t)a->width * (size_t)a->height;
	int c;

	if (image_alloc(out, a->width, a->height, 3, err))
		return -1;
	for (i = 0; i < n; i++) {
		const float *p = a->data + 4 * i, *q = ref->data + 4 * i;
		float *o = out->data + 3 * i;
		double d = 0.0;

		if (!(p[3] > 0.0f || q[3] > 0.0f)) {
			memcpy(o, background, 3 * sizeof(float));
			continue;
		}
		for (c = 0; c < 3; c++)
			d = fmax(d, fabs((double)p[c] - q[c]));
		ramp_at(high > 0.0 ? d / high : 0.0, o);
	}
	return 0;
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return x < y ? -1 : x > y;
}

double compare_heat_scale(const struct compare_result *res)
{
	const struct image *ref = &res->approach[COMPARE_REFERENCE].res.sun[0];
	size_t n = (size_t)ref->width * (size_t)ref->height, count = 0, i;
	double *d = malloc((n ? n : 1) * (COMPARE_APPROACHES - 1) * sizeof(double)), top, step;
	int k, c;

	if (!d)
		return 1.0;	/* no memory to sort: a scale of 1 still draws */
	for (k = 0; k < COMPARE_REFERENCE; k++) {
		const struct image *a = &res->approach[k].res.sun[0];

		for (i = 0; i < n; i++) {
			const float *p = a->data + 4 * i, *q = ref->data + 4 * i;
			double m = 0.0;

			if (!(p[3] > 0.0f || q[3] > 0.0f))
				continue;
			for (c = 0; c < 3; c++)
				m = fmax(m, fabs((double)p[c] - q[c]));
			d[count++] = m;
		}
	}
	qsort(d, count, sizeof(double), cmp_double);
	top = count ? d[(size_t)(0.99 * (double)(count - 1))] : 0.0;
	free(d);
	if (!(top > 0.0))
		return 1e-6;
	/* 1, 2 or 5 times the power of ten at or below top, the first not below it */
	step = pow(10.0, floor(log10(top)));
	if (top <= step)
		return step;
	if (top <= 2.0 * step)
		return 2.0 * step;
	if (top <= 5.0 * step)
		return 5.0 * step;
	return 10.0 * step;
}

/* Renders approach k over the lightmaps already in sl (its own pass first when it has one). */
static int run_one(struct render_scene *s, const struct camera *cam, const struct compare_options *o,
		   struct skin_light *sl, struct compare_result *res, int k, struct error *err)
{
	struct compare_approach *ap = &res->approach[k];
	struct render_options ro = o->render;

	ap->model = compare_models[k];
	if (material_set_model(&s->materials, &s->asset, ap->model, o->shading_preset, err) ||
	    skin_light_pass(sl, s, o->render.threads, err))
		return -1;
	ro.skin = sl->nmats ? sl : NULL;
	ro.want_aovs = k == COMPARE_REFERENCE;	/* one set of normals serves every approach */
	if (render_frames(s, cam, &ro, &ap->res, err))
		return -1;
	ap->final_ms = ap->res.stats.wall_ms;
	ap->texture_ms = shading_texture_space(ap->model) && sl->nmats ? res->irradiance_ms + sl->pass_ms : 0.0;
	ap->total_ms = ap->texture_ms + ap->final_ms;
	res->threads = ap->res.stats.threads;
	if (k == COMPARE_REFERENCE) {
		int l;

		/* keep the normals for the terminator; the other AOVs are not needed */
		res->normals = ap->res.aov[AOV_N];
		memset(&ap->res.aov[AOV_N], 0, sizeof(ap->res.aov[AOV_N]));
		for (l = 0; l < AOV_COUNT; l++)
			image_release(&ap->res.aov[l]);
	}
	return 0;
}

int compare_run(struct render_scene *s, const struct camera *cam, const struct compare_options *o,
		struct compare_result *res, struct error *err)
{
	struct skin_light sl;
	struct skin_light_options so = o->skin;
	int k, i;

	memset(res, 0, sizeof(*res));
	so.all_skin = 1;
	so.sun_samples = o->render.sun_samples;
	so.sun_angular_diameter_deg = o->render.sun_angular_diameter_deg;
	so.threads = o->render.threads;
	if (skin_light_init(&sl, s, &so, err))
		return -1;
	res->setup_ms = sl.setup_ms;
	for (i = 0; i < sl.nwarnings; i++)
		snprintf(res->warnings[res->nwarnings++], sizeof(res->warnings[0]), "%s", sl.warnings[i]);
	if (sl.nmats) {
		res->texture_width = sl.mats[0].space.width;
		res->texture_height = sl.mats[0].space.height;
	}
	if (skin_light_irradiance(&sl, s, o->render.suns, o->render.nsuns, o->render.sun_irradiance,
				  o->render.ambient_irradiance, 0, &so, err))
		goto fail;
	res->irradiance_ms = sl.irradiance_ms;
	/* the reference first and skin.sog next: every other approach is measured against them */
	if (run_one(s, cam, o, &sl, res, COMPARE_REFERENCE, err) || run_one(s, cam, o, &sl, res, COMPARE_SOG, err))
		goto fail;
	for (k = 0; k < COMPARE_REFERENCE; k++)
		if (k != COMPARE_SOG && run_one(s, cam, o, &sl, res, k, err))
			goto fail;
	for (k = 0; k < COMPARE_APPROACHES; k++) {
		struct compare_approach *ap = &res->approach[k];

		ap->rmse_vs_reference = compare_rmse(&ap->res.sun[0], &res->approach[COMPARE_REFERENCE].res.sun[0]);
		ap->max_vs_reference = compare_max_abs(&ap->res.sun[0], &res->approach[COMPARE_REFERENCE].res.sun[0]);
		ap->rmse_vs_sog = compare_rmse(&ap->res.sun[0], &res->approach[COMPARE_SOG].res.sun[0]);
		ap->terminator_red_minus_blue = compare_terminator(&ap->res.sun[0], &res->normals,
								   v3_normalize_or(o->render.suns[0], v3(0, 1, 0)));
	}
	skin_light_release(&sl);
	return 0;
fail:
	skin_light_release(&sl);
	compare_result_release(res);
	return -1;
}

void compare_result_release(struct compare_result *res)
{
	int k;

	if (!res)
		return;
	for (k = 0; k < COMPARE_APPROACHES; k++)
		render_result_release(&res->approach[k].res);
	image_release(&res->normals);
	memset(res, 0, sizeof(*res));
}
