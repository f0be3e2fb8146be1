/*
 * ao.c - the AO bake: UV raster -> texel samples -> Embree ray streams ->
 * AO (and bent normals) -> gutter fill.
 *
 * Invariant: a texel's value depends only on the mesh, the options and the
 * texel's index; threads only choose which tiles they take, so any
 * --threads gives identical pixels.
 *
 * Directions: one Owen-scrambled Sobol set of rays_per_sample points is made
 * per bake (from --seed); each sample point XORs it with its own 2 x 32-bit
 * digital shift, hash(seed, texel, sub-sample).  A digital shift of a
 * (0, m, 2)-net is again a (0, m, 2)-net, so every texel keeps the set's
 * stratification while its error pattern is decorrelated from its
 * neighbours', at the cost of two XORs per ray (a full per-texel Owen
 * scramble cost more than the ray casting itself; docs/bake.md).
 *
 * Each ray starts at the sample point pushed a few ulps off the triangle's
 * plane on the side the ray leaves by, and the filter in rays.c skips the
 * origin triangle, so the surface never shadows itself, at any scale.
 * Rays around the shading normal that dip below the geometric plane go
 * through their own triangle (as Cycles does) and see what is there.
 */
#include <float.h>
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "bake/ao.h"
#include "bake/dilate.h"
#include "bake/rays.h"
#include "bake/uv_raster.h"
#include "core/sampling.h"
#include "core/vec.h"

#define TILE 16

/* Per-triangle data the texel loop needs, computed once. */
struct tri_frame {
	struct vec3 tangent, bitangent;	/* dP/du, dP/dv directions (unit), for tangent space */
	float magnitude;		/* largest |coordinate| of its corners */
};

struct bake_ctx {
	const struct mesh *m;
	const struct ao_options *opt;
	const struct ray_scene *rs;
	const struct uv_raster *raster;
	const float *corner_normals;	/* 9 * ntris: the file's, or crease-angle normals */
	const struct tri_frame *frames;
	float max_t;
	int rays_per_sample;
	const uint32_t *set_bits;	/* 2 * rays_per_sample: the bake's Owen-scrambled Sobol set */
	float *ao, *bent, *stderr_map;
};

static double seconds_now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/*
 * Corner normals for meshes whose file has none: per corner, the
 * area-weighted mean of the normals of the triangles around its vertex
 * that lie within CREASE_DEGREES of the corner's own triangle, so curved
 * surfaces shade smoothly and hard edges (a box's 90 degrees) stay hard.
 */
#define CREASE_DEGREES 60.0
static float *crease_corner_normals(const struct mesh *m, const float *tri_normals)
{
	size_t *start = calloc(m->nverts + 1, sizeof(size_t));
	uint32_t *ring = malloc(3 * m->ntris * sizeof(uint32_t));
	float *area = malloc(m->ntris * sizeof(float));
	float *cn = malloc(9 * m->ntris * sizeof(float));
	const float cos_crease = (float)cos(CREASE_DEGREES * 3.14159265358979323846 / 180.0);
	size_t t, v, i;
	int k;

	if (!start || !ring || !area || !cn) {
		free(cn);
		cn = NULL;
		goto cleanup;
	}
	for (t = 0; t < m->ntris; t++) {
		const uint32_t *tv = m->tri_verts + 3 * t;
		struct vec3 p0 = v3_load(m->positions + 3 * (size_t)tv[0]);
		area[t] = v3_length(v3_cross(v3_sub(v3_load(m->positions + 3 * (size_t)tv[1]), p0),
					     v3_sub(v3_load(m->positions + 3 * (size_t)tv[2]), p0)));
		for (k = 0; k < 3; k++)
			start[tv[k] + 1]++;
	}
	for (v = 0; v < m->nverts; v++)
		start[v + 1] += start[v];
	{
		size_t *fill = calloc(m->nverts, sizeof(size_t));
		if (!fill) {
			free(cn);
			cn = NULL;
			goto cleanup;
		}
		for (t = 0; t < m->ntris; t++)
			for (k = 0; k < 3; k++) {
				uint32_t vv = m->tri_verts[3 * t + k];
				ring[start[vv] + fill[vv]++] = (uint32_t)t;
			}
		free(fill);
	}
	for (t = 0; t < m->ntris; t++) {
		struct vec3 own = v3_load(tri_normals + 3 * t);
		for (k = 0; k < 3; k++) {
			uint32_t vv = m->tri_verts[3 * t + k];
			struct vec3 sum = v3(0, 0, 0);
			for (i = start[vv]; i < start[vv + 1]; i++) {
				struct vec3 n = v3_load(tri_normals + 3 * (size_t)ring[i]);
				if (v3_dot(n, own) >= cos_crease)
					sum = v3_add(sum, v3_scale(n, area[ring[i]]));
			}
			sum = v3_normalize_or(sum, own);
			cn[9 * t + 3 * k] = sum.x;
			cn[9 * t + 3 * k + 1] = sum.y;
			cn[9 * t + 3 * k + 2] = sum.z;
		}
	}
cleanup:
	free(start);
	free(ring);
	free(area);
	return cn;
}

static void triangle_frames(const struct mesh *m, const float *tri_normals,
			    struct tri_frame *frames)
{
	size_t t;
	int k;

	for (t = 0; t < m->ntris; t++) {
		const uint32_t *tv = m->tri_verts + 3 * t;
		const float *uv = m->corner_uvs + 6 * t;
		struct vec3 p0 = v3_load(m->positions + 3 * (size_t)tv[0]);
		struct vec3 e1 = v3_sub(v3_load(m->positions + 3 * (size_t)tv[1]), p0);
		struct vec3 e2 = v3_sub(v3_load(m->positions + 3 * (size_t)tv[2]), p0);
		float du1 = uv[2] - uv[0], dv1 = uv[3] - uv[1];
		float du2 = uv[4] - uv[0], dv2 = uv[5] - uv[1];
		float det = du1 * dv2 - du2 * dv1;
		struct vec3 n = v3_load(tri_normals + 3 * t), tdef, bdef;
		float mag = 0.0f;

		v3_basis(n, &tdef, &bdef);
		if (det != 0.0f && isfinite(det)) {
			float r = 1.0f / det;
			frames[t].tangent = v3_normalize_or(v3_scale(v3_sub(v3_scale(e1, dv2), v3_scale(e2, dv1)), r), tdef);
			frames[t].bitangent = v3_normalize_or(v3_scale(v3_sub(v3_scale(e2, du1), v3_scale(e1, du2)), r), bdef);
		} else {
			frames[t].tangent = tdef;
			frames[t].bitangent = bdef;
		}
		for (k = 0; k < 3; k++) {
			const float *p = m->positions + 3 * (size_t)tv[k];
			mag = fmaxf(mag, fmaxf(fabsf(p[0]), fmaxf(fabsf(p[1]), fabsf(p[2]))));
		}
		frames[t].magnitude = mag;
	}
}

/* Occlusion weight of a hit at distance t (1 = fully occluding). */
static float falloff_weight(enum ao_falloff f, float t, float max_t)
{
	float x;

	if (!isfinite(max_t) || f == AO_FALLOFF_NONE)
		return 1.0f;
	x = t / max_t;
	if (x >= 1.0f)
		return 0.0f;
	if (f == AO_FALLOFF_LINEAR)
		return 1.0f - x;
	return 1.0f - x * x * (3.0f - 2.0f * x);	/* smooth: 1 - smoothstep(0, D, t) */
}

struct sample_point {
	double p[3];
	struct vec3 above, below;	/* ray origins off the plane, on each side of ng */
	struct vec3 ns, ng, t, b;
	float magnitude;
	uint32_t tri;
};

static void sample_point_at(const struct bake_ctx *c, const struct uv_sample *s,
			    struct sample_point *sp)
{
	const struct mesh *m = c->m;
	const uint32_t *tv = m->tri_verts + 3 * (size_t)s->tri;
	double w[3] = { 1.0 - (double)s->b1 - (double)s->b2, s->b1, s->b2 };
	struct vec3 ns = v3(0, 0, 0), ng = v3_load(c->rs->tri_normals + 3 * (size_t)s->tri);
	int k;

	sp->p[0] = sp->p[1] = sp->p[2] = 0.0;
	for (k = 0; k < 3; k++) {
		const float *p = m->positions + 3 * (size_t)tv[k];
		const float *n = c->corner_normals + 9 * (size_t)s->tri + 3 * k;
		sp->p[0] += w[k] * p[0];
		sp->p[1] += w[k] * p[1];
		sp->p[2] += w[k] * p[2];
		ns = v3_add(ns, v3_scale(v3_load(n), (float)w[k]));
	}
	ns = v3_normalize_or(ns, ng);
	if (v3_dot(ns, ng) < 0.0f)	/* winding disagrees with the authored normals: trust the normals */
		ng = v3_scale(ng, -1.0f);
	sp->ns = ns;
	sp->ng = ng;
	/* Tangent frame around the shading normal (Gram-Schmidt on the UV tangent). */
	sp->t = v3_normalize_or(v3_sub(c->frames[s->tri].tangent,
				       v3_scale(ns, v3_dot(ns, c->frames[s->tri].tangent))), v3(1, 0, 0));
	sp->b = v3_cross(ns, sp->t);
	if (v3_dot(sp->b, c->frames[s->tri].bitangent) < 0.0f)
		sp->b = v3_scale(sp->b, -1.0f);	/* mirrored UVs */
	sp->magnitude = c->frames[s->tri].magnitude;
	sp->tri = s->tri;
	sp->above = ray_offset_origin(sp->p, ng, sp->magnitude);
	sp->below = ray_offset_origin(sp->p, v3_scale(ng, -1.0f), sp->magnitude);
}

/*
 * Traces 'count' cosine rays around sp; accumulates the unoccluded weight
 * sum, its square sum and the bent direction.
 */
static void trace_sample(const struct bake_ctx *c, const struct sample_point *sp, uint32_t shift,
			 int count, double *sum, double *sum2, struct vec3 *bent)
{
	int want_t = c->opt->falloff != AO_FALLOFF_NONE && isfinite(c->max_t);
	struct RTCRayHit hits[RAY_STREAM];
	struct RTCRay rays[RAY_STREAM];
	struct vec3 dirs[RAY_STREAM];
	int base, i;

	for (base = 0; base < count; base += RAY_STREAM) {
		int n = count - base < RAY_STREAM ? count - base : RAY_STREAM;
		for (i = 0; i < n; i++) {
			const uint32_t *bits = c->set_bits + 2 * (size_t)(base + i);
			float x, y, z;
			struct vec3 d, o;
			struct RTCRay *r = want_t ? &hits[i].ray : &rays[i];

			sample_cosine_hemisphere_fast(fixed_to_unit(bits[0] ^ shift),
						      fixed_to_unit(bits[1] ^ hash_u32(shift)), &x, &y, &z);
			d = v3_add(v3_add(v3_scale(sp->t, x), v3_scale(sp->b, y)), v3_scale(sp->ns, z));
			dirs[i] = d;
			o = v3_dot(d, sp->ng) >= 0.0f ? sp->above : sp->below;
			r->org_x = o.x;
			r->org_y = o.y;
			r->org_z = o.z;
			r->tnear = 0.0f;
			r->dir_x = d.x;
			r->dir_y = d.y;
			r->dir_z = d.z;
			r->time = 0.0f;
			r->tfar = c->max_t;
			r->mask = 0xFFFFFFFFU;
			r->id = sp->tri;
			r->flags = 0;
			if (want_t) {
				hits[i].hit.geomID = RTC_INVALID_GEOMETRY_ID;
				hits[i].hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
			}
		}
		if (want_t)
			ray_intersect_stream(c->rs, hits, (unsigned)n);
		else
			ray_occluded_stream(c->rs, rays, (unsigned)n);
		for (i = 0; i < n; i++) {
			float open;
			if (want_t)
				open = hits[i].hit.geomID == RTC_INVALID_GEOMETRY_ID ? 1.0f
					: 1.0f - falloff_weight(c->opt->falloff, hits[i].ray.tfar, c->max_t);
			else
				open = rays[i].tfar < 0.0f ? 0.0f : 1.0f;	/* occluded: tfar = -inf */
			*sum += open;
			*sum2 += (double)open * open;
			*bent = v3_add(*bent, v3_scale(dirs[i], open));
		}
	}
}

static void bake_tile(const struct bake_ctx *c, int tx, int ty)
{
	const struct uv_raster *r = c->raster;
	int ss2 = r->supersample * r->supersample;
	int x, y, s;

	for (y = ty; y < ty + TILE && y < r->height; y++) {
		for (x = tx; x < tx + TILE && x < r->width; x++) {
			size_t texel = (size_t)y * r->width + x;
			double sum = 0.0, sum2 = 0.0;
			struct vec3 bent = v3(0, 0, 0), nsum = v3(0, 0, 0), tsum = v3(0, 0, 0), bsum = v3(0, 0, 0);
			long rays = 0;

			for (s = 0; s < ss2; s++) {
				const struct uv_sample *us = &r->samples[texel * ss2 + s];
				struct sample_point sp;
				uint32_t shift;
				if (us->tri == UV_NO_TRI)
					continue;
				sample_point_at(c, us, &sp);
				shift = hash_combine(hash_combine((uint32_t)c->opt->seed ^ (uint32_t)(c->opt->seed >> 32),
								  (uint32_t)texel), (uint32_t)s);
				trace_sample(c, &sp, shift, c->rays_per_sample, &sum, &sum2, &bent);
				rays += c->rays_per_sample;
				nsum = v3_add(nsum, sp.ns);
				tsum = v3_add(tsum, sp.t);
				bsum = v3_add(bsum, sp.b);
			}
			if (!rays)
				continue;
			{
				double mean = sum / (double)rays;
				double var = sum2 / (double)rays - mean * mean;
				c->ao[texel] = (float)mean;
				c->stderr_map[texel] = (float)sqrt(var > 0.0 ? var / (double)rays : 0.0);
			}
			if (c->bent) {
				/* Average unoccluded direction, in the texel's tangent frame, encoded 0..1. */
				struct vec3 n = v3_normalize_or(nsum, v3(0, 0, 1));
				struct vec3 t = v3_normalize_or(tsum, v3(1, 0, 0));
				struct vec3 b = v3_normalize_or(bsum, v3(0, 1, 0));
				struct vec3 d = v3_normalize_or(bent, n);
				float *out = c->bent + 3 * texel;
				struct vec3 ts = v3_normalize_or(v3(v3_dot(d, t), v3_dot(d, b), v3_dot(d, n)), v3(0, 0, 1));
				out[0] = 0.5f * ts.x + 0.5f;
				out[1] = 0.5f * ts.y + 0.5f;
				out[2] = 0.5f * ts.z + 0.5f;
			}
		}
	}
}

static int validate(const struct mesh *m, const struct ao_options *opt, struct error *err)
{
	if (opt->width <= 0 || opt->height <= 0 || opt->width > 65536 || opt->height > 65536)
		return error_set(err, ERR_INVALID, "invalid map size %dx%d", opt->width, opt->height);
	if (opt->samples <= 0)
		return error_set(err, ERR_INVALID, "invalid sample count %d", opt->samples);
	if (opt->supersample != 1 && opt->supersample != 2 && opt->supersample != 4)
		return error_set(err, ERR_INVALID, "invalid supersample %d (1, 2 or 4)", opt->supersample);
	if (!(opt->distance >= 0.0) || !isfinite(opt->distance))
		return error_set(err, ERR_INVALID, "invalid distance %g", opt->distance);
	if (!m->ntris)
		return error_set(err, ERR_FORMAT, "mesh has no triangles");
	if (!m->corner_uvs)
		return error_set(err, ERR_FORMAT, "mesh has no UVs");
	return 0;
}

int ao_bake(const struct mesh *m, const struct ao_options *opt, struct ao_result *res,
	    struct error *err)
{
	struct ray_scene rs;
	struct uv_raster raster;
	struct ray_scene_options ropt = { 0, 0 };
	struct uv_raster_options uopt;
	struct tri_frame *frames = NULL;
	float *own_normals = NULL, *stderr_map = NULL;
	uint8_t *filled = NULL;
	uint32_t *set_bits = NULL;
	struct bake_ctx c;
	int ss, ntx, nty, ntiles, threads, ret = -1;
	size_t n, i, done = 0;
	double t0, err_sum = 0.0;

	memset(res, 0, sizeof(*res));
	memset(&rs, 0, sizeof(rs));
	memset(&raster, 0, sizeof(raster));
	if (validate(m, opt, err))
		return -1;
	ss = opt->supersample;
	n = (size_t)opt->width * opt->height;

	uopt.width = opt->width;
	uopt.height = opt->height;
	uopt.supersample = ss;
	uopt.tri_selected = opt->tri_selected;
	if (uv_raster_build(m, &uopt, &raster, err))
		goto cleanup;
	res->stats.covered_texels = raster.stats.covered_texels;
	res->stats.raster.overlap_texels = raster.stats.overlap_texels;
	res->stats.raster.outside_tris = raster.stats.outside_tris;
	res->stats.raster.degenerate_uv_tris = raster.stats.degenerate_uv_tris;
	res->stats.raster.degenerate_world_tris = raster.stats.degenerate_world_tris;
	res->stats.raster.overlap_between_materials = raster.stats.overlap_between_materials;
	if (!raster.stats.covered_texels) {
		error_set(err, ERR_FORMAT, "no triangle covers a texel (all degenerate or outside the UV square)");
		goto cleanup;
	}

	threads = opt->threads > 0 ? opt->threads : omp_get_num_procs();
	ropt.threads = threads;
	ropt.ignore_backfaces = opt->backfaces == AO_BACKFACES_IGNORE;
	if (ray_scene_init(&rs, m, &ropt, err))
		goto cleanup;
	frames = malloc(m->ntris * sizeof(*frames));
	if (!m->corner_normals)
		own_normals = crease_corner_normals(m, rs.tri_normals);
	stderr_map = calloc(n, sizeof(float));
	filled = malloc(n);
	if (!frames || (!m->corner_normals && !own_normals) || !stderr_map || !filled ||
	    image_alloc(&res->ao, opt->width, opt->height, 1, err) ||
	    image_alloc(&res->coverage, opt->width, opt->height, 1, err) ||
	    (opt->want_bent_normals && image_alloc(&res->bent, opt->width, opt->height, 3, err))) {
		error_set(err, ERR_NOMEM, "out of memory for a %dx%d bake", opt->width, opt->height);
		goto cleanup;
	}
	triangle_frames(m, rs.tri_normals, frames);
	c.rays_per_sample = opt->samples / (ss * ss) > 0 ? opt->samples / (ss * ss) : 1;
	set_bits = malloc(2 * (size_t)c.rays_per_sample * sizeof(uint32_t));
	if (!set_bits) {
		error_set(err, ERR_NOMEM, "out of memory for the sample set");
		goto cleanup;
	}
	for (i = 0; i < (size_t)c.rays_per_sample; i++)
		sobol_owen_2d_bits((uint32_t)i, hash_u32((uint32_t)opt->seed ^ 0xa0761d65U),
				   &set_bits[2 * i], &set_bits[2 * i + 1]);

	c.m = m;
	c.opt = opt;
	c.rs = &rs;
	c.raster = &raster;
	c.corner_normals = m->corner_normals ? m->corner_normals : own_normals;
	c.frames = frames;
	c.max_t = opt->distance > 0.0 ? (float)opt->distance : INFINITY;
	c.set_bits = set_bits;
	c.ao = res->ao.data;
	c.bent = opt->want_bent_normals ? res->bent.data : NULL;
	c.stderr_map = stderr_map;

	ntx = (opt->width + TILE - 1) / TILE;
	nty = (opt->height + TILE - 1) / TILE;
	ntiles = ntx * nty;
	t0 = seconds_now();
	#pragma omp parallel num_threads(threads)
	{
		int tile;
		ray_thread_init();
		#pragma omp for schedule(dynamic, 1)
		for (tile = 0; tile < ntiles; tile++) {
			bake_tile(&c, (tile % ntx) * TILE, (tile / ntx) * TILE);
			#pragma omp atomic
			done++;
			if (opt->progress && omp_get_thread_num() == 0)
				opt->progress(opt->progress_ctx, done, (size_t)ntiles);
		}
	}
	res->stats.seconds = seconds_now() - t0;
	if (rs.device_error[0]) {
		error_set(err, ERR_INTERNAL, "ray tracing failed: %s", rs.device_error);
		goto cleanup;
	}
	if (opt->progress)
		opt->progress(opt->progress_ctx, (size_t)ntiles, (size_t)ntiles);

	uv_raster_coverage(&raster, filled);
	for (i = 0; i < n; i++) {
		res->coverage.data[i] = filled[i] ? 1.0f : 0.0f;
		if (filled[i])
			err_sum += stderr_map[i];
	}
	res->stats.mean_stderr = err_sum / (double)raster.stats.covered_texels;
	{
		size_t s, ns = n * (size_t)(ss * ss);
		for (s = 0; s < ns; s++)
			if (raster.samples[s].tri != UV_NO_TRI)
				res->stats.rays += (size_t)c.rays_per_sample;
	}
	if (opt->margin != 0) {
		uint8_t *filled2 = NULL;
		if (c.bent) {
			filled2 = malloc(n);
			if (!filled2) {
				error_set(err, ERR_NOMEM, "out of memory for the gutter fill");
				goto cleanup;
			}
			memcpy(filled2, filled, n);
		}
		if (dilate(res->ao.data, opt->width, opt->height, 1, filled, opt->margin, err) ||
		    (c.bent && dilate(res->bent.data, opt->width, opt->height, 3, filled2, opt->margin, err))) {
			free(filled2);
			goto cleanup;
		}
		free(filled2);
	}
	ret = 0;
cleanup:
	ray_scene_release(&rs);
	uv_raster_release(&raster);
	free(frames);
	free(own_normals);
	free(stderr_map);
	free(filled);
	free(set_bits);
	if (ret)
		ao_result_release(res);
	return ret;
}

void ao_result_release(struct ao_result *res)
{
	if (!res)
		return;
	image_release(&res->ao);
	image_release(&res->bent);
	image_release(&res->coverage);
}
