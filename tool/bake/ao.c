/*
 * ao.c - the AO bake: UV raster -> texel samples -> Embree ray streams ->
 * AO (and bent normals) -> gutter fill.
 *
 * Invariant: a texel's value depends only on the mesh, the options and the
 * texel's index; threads only choose which tiles they take, so any
 * --threads gives identical pixels.  Adaptive stopping keeps it: a texel's
 * decision to go on depends only on its own rays.
 *
 * Directions: one Owen-scrambled Sobol set of rays_per_sample points is made
 * per bake (from --seed); each sample point XORs it with its own 2 x 32-bit
 * digital shift, hash(seed, texel, sub-sample).  A digital shift of a
 * (0, m, 2)-net is again a (0, m, 2)-net, so every texel keeps the set's
 * stratification while its error pattern is decorrelated from its
 * neighbours', at the cost of two XORs per ray (a full per-texel Owen
 * scramble cost more than the ray casting itself; docs/bake.md).
 *
 * Adaptive blocks: a texel's sample points trace the set's points [0, n)
 * with n = AO_MIN_RAYS / ss^2, then doubling up to the budget.  The set's
 * index is Owen-scrambled (sobol_owen_2d_bits), which maps the first 2^k
 * indices onto an aligned block of 2^k Sobol indices, and an aligned block
 * of a (0, 2)-sequence in base 2 is a (0, k, 2)-net (Niederreiter 1992,
 * def. 4.2 and thm. 4.10), so a texel that stops after any block has traced
 * a stratified set, not a ragged prefix.
 *
 * Each ray starts at the sample point pushed a few ulps off the triangle's
 * plane on the side the ray leaves by, and the filter in rays.c skips the
 * origin triangle, so the surface never shadows itself, at any scale.
 * Rays around the shading normal that dip below the geometric plane go
 * through their own triangle (as Cycles does) and see what is there.
 *
 * The rays of a tile's active texels go to Embree together, RAY_STREAM at
 * a time, so streams stay full however few rays each texel has left.
 */
#include <float.h>
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>
#include "bake/ao.h"
#include "scene/dilate.h"
#include "scene/rays.h"
#include "scene/texel_gbuffer.h"
#include "core/clock.h"
#include "core/sampling.h"
#include "core/vec.h"

#define TILE 16
/*
 * Open weights a thread keeps while its texels trace, 4 MB: a tile at 256
 * rays per texel, or one texel at the largest budget (--samples 2^20).
 */
#define AO_VALUES_MAX ((size_t)1 << 20)

struct bake_ctx {
	const struct ao_options *opt;
	const struct ray_scene *rs;
	const struct texel_gbuffer *gb;
	float max_t;
	int want_t;			/* a falloff needs the hit distance: closest-hit rays */
	int rays_per_sample;		/* the budget of each sample point */
	int first_block;		/* rays per sample point in the first block */
	const uint32_t *set_bits;	/* 2 * rays_per_sample: the bake's Owen-scrambled Sobol set */
	uint32_t **pairs;		/* pairs[k]: the 2^k-point prefix's 2^(k-1) pairs (k >= 1) */
	int npair_levels;
	size_t values_per_thread;	/* open weights one thread keeps for a group of texels */
	float *ao, *bent, *error;
};

/* A G-buffer point with its two ray origins, one on each side of the surface, and its shifts. */
struct sample_point {
	struct texel_point tp;
	struct vec3 above, below;
	uint32_t shift_x, shift_y;	/* the digital shift of the set's two coordinates */
};

/* A texel of the tile being traced. */
struct texel_acc {
	size_t texel;
	int first_point, npoints;	/* its sample points in tile_work.points */
	size_t values;			/* its rays' open weights in tile_work.values, rays_per_sample per point */
	double sum;			/* of the rays' open weights */
	long rays, per_point;		/* traced, in all and from each point */
	struct vec3 bent, nsum, tsum, bsum;
	int done;
};

/*
 * Rays [first, first + count) of the stream: one sample point's, for texel
 * acc[owner], their weights to values[slot ...] in order.  A texel's rays
 * are queued together, so a stream of RAY_STREAM holds a run or two, and
 * nothing is kept per ray but the ray.
 */
struct ray_run {
	int owner, first, count;
	size_t slot;
};

/* One thread's scratch: a tile's points and texels, and the ray stream being filled. */
struct tile_work {
	struct sample_point *points;	/* TILE * TILE * ss^2 */
	struct texel_acc *acc;		/* TILE * TILE */
	float *values;			/* values_per_thread */
	struct RTCRayHit hits[RAY_STREAM];
	struct RTCRay rays[RAY_STREAM];
	struct vec3 dirs[RAY_STREAM];
	float dir_x[RAY_STREAM], dir_y[RAY_STREAM], dir_z[RAY_STREAM];	/* a run's, in lanes */
	int up[RAY_STREAM];		/* its rays leave above the surface (along ng) */
	struct ray_run runs[RAY_STREAM];	/* the stream's rays, run by run */
	int nruns;
	int n;
	size_t traced;
};

/*
 * How many disagreeing pairs make the pair estimate weigh as much as the
 * Monte Carlo one (texel_error): measured per bin of the estimate on the
 * test meshes (docs/benchmarks.md), 4 keeps every bin's measured error
 * below its estimate; fewer let bins of texels with a few odd rays read
 * up to 1.8 times too low.
 */
#define PAIRS_AS_MUCH_AS_MC 4.0

/*
 * The standard error of a texel's mean from its rays' open weights x,
 * 'n' from each of its sample points, N = npoints * n in all.
 *
 * The pair estimate.  The first m = 2^k rays of a point form a (0, k,
 * 2)-net, so each elementary interval of area 2/m of the square the
 * directions come from holds exactly two of them; pairing the rays that
 * share an interval of the squarest shape (2^-a x 2^-b, a + b = k - 1) is
 * the "collapsed strata" estimate for one point per stratum (Cochran 1977,
 * Sampling Techniques, sec. 5A.12): Var(mean) ~ sum over pairs of
 * (x_i - x_j)^2 / N^2.  Each pair also carries the difference of its two
 * strata's means, so it errs high in expectation; and only pairs that
 * straddle an occluder's edge contribute, so it falls with the net's own
 * rate (about N^-3/4 for an occluder with a smooth outline, Owen 1997)
 * where the Monte Carlo formula s^2 / N falls with N^-1/2.  Rays beyond
 * the largest power of two (a budget that is not one) add (x - mean)^2.
 *
 * Its weakness is small counts: when only D pairs disagree the estimate
 * is itself uncertain by about 1/sqrt(D), and a texel whose few odd rays
 * share their cells (a small occluder) reads 0.  So it is pooled with the
 * Monte Carlo variance as if that were PAIRS_AS_MUCH_AS_MC more
 * disagreeing pairs: (D v_pairs + D0 v_mc) / (D + D0), the pair estimate
 * taking over as its own count grows.  v_mc is computed as if the texel
 * had also traced two half-weight pseudo-rays, one open and one occluded:
 * for a binary visibility that is the posterior variance of the Jeffreys
 * prior Beta(1/2, 1/2) (mean (sum + 1/2) / (N + 1)), so a texel whose rays
 * all agree is not reported exact but about 0.71 / N, the size of an
 * occluder N rays can miss (the "rule of three" bound 3 / N is of that
 * order; Jovanovic & Levy 1997).  Both parts err high, so the pooled
 * estimate does; docs/benchmarks.md measures by how much, per bin.
 */
static double texel_error(const struct bake_ctx *c, const float *values, int npoints, long n)
{
	double count = (double)npoints * (double)n, mean = 0.0, squares = 0.0, pairs2 = 0.0;
	double differ = 0.0, aug = count + 1.0, aug_mean, v_mc, v_pairs;
	const uint32_t *pairs = NULL;
	long m = 1, i;
	int p, k = 0;

	while (2 * m <= n && k + 1 < c->npair_levels) {
		m *= 2;
		k++;
	}
	if (k)
		pairs = c->pairs[k];
	for (p = 0; p < npoints; p++)
		for (i = 0; i < n; i++) {
			double x = values[(size_t)p * c->rays_per_sample + i];
			mean += x;
			squares += x * x;
		}
	aug_mean = (mean + 0.5) / aug;
	mean /= count;
	for (p = 0; p < npoints; p++) {
		const float *x = values + (size_t)p * c->rays_per_sample;
		for (i = 0; pairs && i < m / 2; i++) {
			double d = (double)x[pairs[2 * i]] - x[pairs[2 * i + 1]];
			pairs2 += d * d;
			differ += d != 0.0;
		}
		for (i = pairs ? m : 0; i < n; i++)
			pairs2 += ((double)x[i] - mean) * ((double)x[i] - mean);
	}
	v_pairs = pairs2 / (count * count);
	v_mc = (squares + 0.5) / aug - aug_mean * aug_mean;
	v_mc = v_mc > 0.0 ? v_mc / aug : 0.0;
	return sqrt((differ * v_pairs + PAIRS_AS_MUCH_AS_MC * v_mc) / (differ + PAIRS_AS_MUCH_AS_MC));
}

/*
 * Pairs the first 2^k points of the set, k = 1 .. npair_levels - 1, by the
 * elementary interval of area 2^(1-k) and the squarest shape that holds
 * each (see texel_error).  A digital shift maps intervals onto intervals,
 * so the pairing is the same for every texel.  Fails (returns -1) when an
 * interval does not hold exactly two points: then the set is not a net.
 */
static int pair_points(struct bake_ctx *c, uint32_t **pairs)
{
	int k;

	for (k = 1; k < c->npair_levels; k++) {
		uint32_t m = 1U << k, i, np = 0;
		int a = (k - 1) / 2, b = k - 1 - a;
		int32_t *cell = malloc((m / 2) * sizeof(*cell));
		uint32_t *out = malloc(m * sizeof(*out));

		if (!cell || !out) {
			free(cell);
			free(out);
			return -1;
		}
		pairs[k] = out;
		for (i = 0; i < m / 2; i++)
			cell[i] = -1;
		for (i = 0; i < m; i++) {
			uint32_t x = c->set_bits[2 * i], y = c->set_bits[2 * i + 1];
			uint32_t at = (a ? (x >> (32 - a)) << b : 0) | (b ? y >> (32 - b) : 0);
			if (cell[at] == -2) {	/* a third point */
				free(cell);
				return -1;
			}
			if (cell[at] == -1) {
				cell[at] = (int32_t)i;
				continue;
			}
			out[2 * np] = (uint32_t)cell[at];
			out[2 * np + 1] = i;
			np++;
			cell[at] = -2;
		}
		free(cell);
		if (np != m / 2)
			return -1;
	}
	return 0;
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

/* Traces the rays waiting in w and adds each one's open weight to its texel. */
static void flush_stream(const struct bake_ctx *c, struct tile_work *w)
{
	int i, r;

	if (!w->n)
		return;
	if (c->want_t)
		ray_intersect_stream(c->rs, w->hits, (unsigned)w->n);
	else
		ray_occluded_stream(c->rs, w->rays, (unsigned)w->n);
	/*
	 * Each run is summed in registers and added to its texel once.  The
	 * sums are of 0s and 1s (or of falloff weights, then rounded once
	 * more per run): the same map for any --threads, since a tile's
	 * streams do not depend on them.
	 */
	for (r = 0; r < w->nruns; r++) {
		const struct ray_run *run = &w->runs[r];
		struct texel_acc *a = &w->acc[run->owner];
		float *values = w->values + run->slot;
		double sum = 0.0;
		struct vec3 bent = v3(0, 0, 0);

		for (i = run->first; i < run->first + run->count; i++) {
			float open;
			if (c->want_t)
				open = w->hits[i].hit.geomID == RTC_INVALID_GEOMETRY_ID ? 1.0f
					: 1.0f - falloff_weight(c->opt->falloff, w->hits[i].ray.tfar, c->max_t);
			else
				open = w->rays[i].tfar < 0.0f ? 0.0f : 1.0f;	/* occluded: tfar = -inf */
			*values++ = open;
			sum += open;
			if (c->bent)
				bent = v3_add(bent, v3_scale(w->dirs[i], open));
		}
		a->sum += sum;
		a->rays += run->count;
		if (c->bent)
			a->bent = v3_add(a->bent, bent);
	}
	w->nruns = 0;
	w->traced += (size_t)w->n;
	w->n = 0;
}

/*
 * Queues rays [lo, hi) of the set from sample point sp for texel 'owner',
 * their weights to values[slot + i]; traces whenever the stream is full.
 * The point's frame is read once into locals and the stream filled in
 * runs that fit it, so the loop that makes the rays calls nothing and
 * keeps its values in registers.
 */
static void queue_rays(const struct bake_ctx *c, struct tile_work *w, const struct sample_point *sp,
		       int lo, int hi, int owner, size_t slot)
{
	const struct vec3 t = sp->tp.t, b = sp->tp.b, n = sp->tp.ns, ng = sp->tp.ng;
	const struct vec3 above = sp->above, below = sp->below;
	const uint32_t shift_x = sp->shift_x, shift_y = sp->shift_y;
	const unsigned tri = sp->tp.tri;
	const float max_t = c->max_t;
	const int want_t = c->want_t, keep_dirs = c->bent != NULL;
	const uint32_t *set_bits = c->set_bits;
	int i = lo;

	while (i < hi) {
		int at = w->n, run = hi - i < RAY_STREAM - at ? hi - i : RAY_STREAM - at, k;
		const uint32_t *bits = set_bits + 2 * (size_t)i;
		float *dx = w->dir_x, *dy = w->dir_y, *dz = w->dir_z;
		int *up = w->up;

		/* the directions, branch-free and in lanes; then the rays, one by one */
		#pragma omp simd
		for (k = 0; k < run; k++) {
			float x, y, z;

			sample_cosine_hemisphere_fast(fixed_to_unit(bits[2 * k] ^ shift_x),
						      fixed_to_unit(bits[2 * k + 1] ^ shift_y), &x, &y, &z);
			dx[k] = t.x * x + b.x * y + n.x * z;
			dy[k] = t.y * x + b.y * y + n.y * z;
			dz[k] = t.z * x + b.z * y + n.z * z;
			up[k] = dx[k] * ng.x + dy[k] * ng.y + dz[k] * ng.z >= 0.0f;
		}
		for (k = 0; k < run; k++) {
			struct RTCRay *r = want_t ? &w->hits[at + k].ray : &w->rays[at + k];
			struct vec3 d = v3(dx[k], dy[k], dz[k]);

			ray_set(r, up[k] ? above : below, d, max_t, tri);
			if (want_t) {
				w->hits[at + k].hit.geomID = RTC_INVALID_GEOMETRY_ID;
				w->hits[at + k].hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
			}
			if (keep_dirs)	/* only the bent normals need a ray's direction again */
				w->dirs[at + k] = d;
		}
		w->runs[w->nruns].owner = owner;
		w->runs[w->nruns].first = at;
		w->runs[w->nruns].count = run;
		w->runs[w->nruns].slot = slot + (size_t)i;
		w->nruns++;
		w->n = at + run;
		i += run;
		if (w->n == RAY_STREAM)
			flush_stream(c, w);
	}
}

/* The tile's covered texels and their sample points, into w->acc; returns how many. */
static int gather_tile(const struct bake_ctx *c, struct tile_work *w, int tx, int ty)
{
	const struct uv_raster *r = &c->gb->raster;
	uint32_t seed = (uint32_t)c->opt->seed ^ (uint32_t)(c->opt->seed >> 32);
	int ss2 = r->supersample * r->supersample, nacc = 0, npoints = 0, x, y, s;

	for (y = ty; y < ty + TILE && y < r->height; y++) {
		for (x = tx; x < tx + TILE && x < r->width; x++) {
			size_t texel = (size_t)y * r->width + x;
			struct texel_acc *a = &w->acc[nacc];

			memset(a, 0, sizeof(*a));
			a->texel = texel;
			a->first_point = npoints;
			for (s = 0; s < ss2; s++) {
				const struct uv_sample *us = &r->samples[texel * ss2 + s];
				struct sample_point *sp = &w->points[npoints];
				if (us->tri == UV_NO_TRI)
					continue;
				texel_gbuffer_point(c->gb, us, &sp->tp);
				sp->above = ray_offset_origin(sp->tp.p, sp->tp.ng, sp->tp.magnitude);
				sp->below = ray_offset_origin(sp->tp.p, v3_scale(sp->tp.ng, -1.0f), sp->tp.magnitude);
				sp->shift_x = hash_combine(hash_combine(seed, (uint32_t)texel), (uint32_t)s);
				sp->shift_y = hash_u32(sp->shift_x);
				a->nsum = v3_add(a->nsum, sp->tp.ns);
				a->tsum = v3_add(a->tsum, sp->tp.t);
				a->bsum = v3_add(a->bsum, sp->tp.b);
				npoints++;
			}
			a->npoints = npoints - a->first_point;
			if (a->npoints)
				nacc++;
		}
	}
	return nacc;
}

/* A texel's AO, error and bent normal into the maps. */
static void store_texel(const struct bake_ctx *c, const struct texel_acc *a, double error)
{
	c->ao[a->texel] = (float)(a->sum / (double)a->rays);
	c->error[a->texel] = (float)error;
	if (c->bent) {
		/* Average unoccluded direction, in the texel's tangent frame, encoded 0..1. */
		struct vec3 n = v3_normalize_or(a->nsum, v3(0, 0, 1));
		struct vec3 t = v3_normalize_or(a->tsum, v3(1, 0, 0));
		struct vec3 b = v3_normalize_or(a->bsum, v3(0, 1, 0));
		struct vec3 d = v3_normalize_or(a->bent, n);
		float *out = c->bent + 3 * a->texel;
		struct vec3 ts = v3_normalize_or(v3(v3_dot(d, t), v3_dot(d, b), v3_dot(d, n)), v3(0, 0, 1));
		out[0] = 0.5f * ts.x + 0.5f;
		out[1] = 0.5f * ts.y + 0.5f;
		out[2] = 0.5f * ts.z + 0.5f;
	}
}

/*
 * Texels [g0, g1) of the tile, block by block: every texel still going
 * traces the set's points [lo, hi) from each of its sample points; then
 * each decides, from its own rays only, whether it is done.
 */
static void trace_group(const struct bake_ctx *c, struct tile_work *w, int g0, int g1)
{
	double target = c->opt->target_error;
	int lo = 0, hi = c->first_block, active = g1 - g0, k, p;

	while (active) {
		for (k = g0; k < g1; k++) {
			struct texel_acc *a = &w->acc[k];
			if (a->done)
				continue;
			for (p = 0; p < a->npoints; p++)
				queue_rays(c, w, &w->points[a->first_point + p], lo, hi, k,
					   a->values + (size_t)p * c->rays_per_sample);
			a->per_point = hi;
		}
		flush_stream(c, w);
		for (k = g0; k < g1; k++) {
			struct texel_acc *a = &w->acc[k];
			double e;
			if (a->done)
				continue;
			e = texel_error(c, w->values + a->values, a->npoints, a->per_point);
			if (hi == c->rays_per_sample || (a->rays >= AO_MIN_RAYS && e <= target)) {
				a->done = 1;
				active--;
				store_texel(c, a, e);
			}
		}
		lo = hi;
		hi = 2 * hi < c->rays_per_sample ? 2 * hi : c->rays_per_sample;
	}
}

/* One tile, in groups of texels whose rays' weights fit the thread's buffer. */
static void bake_tile(const struct bake_ctx *c, struct tile_work *w, int tx, int ty)
{
	int nacc = gather_tile(c, w, tx, ty), g0 = 0;

	while (g0 < nacc) {
		size_t used = 0;
		int g1 = g0;
		while (g1 < nacc) {
			size_t need = (size_t)w->acc[g1].npoints * (size_t)c->rays_per_sample;
			if (g1 > g0 && used + need > c->values_per_thread)
				break;
			w->acc[g1++].values = used;
			used += need;
		}
		trace_group(c, w, g0, g1);
		g0 = g1;
	}
}

static int validate(const struct mesh *m, const struct ao_options *opt, const char *name,
		    struct error *err)
{
	if (opt->width <= 0 || opt->height <= 0 || opt->width > 65536 || opt->height > 65536)
		return error_set(err, ERR_INVALID, "invalid map size %dx%d", opt->width, opt->height);
	if (opt->samples <= 0)
		return error_set(err, ERR_INVALID, "invalid sample count %d", opt->samples);
	if (!(opt->target_error >= 0.0) || !isfinite(opt->target_error))
		return error_set(err, ERR_INVALID, "invalid target error %g", opt->target_error);
	if (opt->supersample != 1 && opt->supersample != 2 && opt->supersample != 4)
		return error_set(err, ERR_INVALID, "invalid supersample %d (1, 2 or 4)", opt->supersample);
	if (!(opt->distance >= 0.0) || !isfinite(opt->distance))
		return error_set(err, ERR_INVALID, "invalid distance %g", opt->distance);
	if (!m->ntris)
		return error_set(err, ERR_FORMAT, "'%s' has no triangles", name);
	if (!m->corner_uvs)
		return error_set(err, ERR_FORMAT, "'%s' has no UVs", name);
	return 0;
}

/*
 * Every tile, in parallel; the order tiles are taken in does not matter.
 * Returns -1 when a thread's scratch could not be allocated.
 */
static int trace_all_tiles(const struct bake_ctx *c, int threads, size_t *rays)
{
	const struct ao_options *opt = c->opt;
	int ntx = (opt->width + TILE - 1) / TILE, nty = (opt->height + TILE - 1) / TILE;
	int ntiles = ntx * nty, ss2 = c->gb->raster.supersample * c->gb->raster.supersample, failed = 0;
	size_t done = 0, traced = 0;

	#pragma omp parallel num_threads(threads) reduction(+:traced) reduction(|:failed)
	{
		struct tile_work *w = malloc(sizeof(*w));
		int tile;

		if (w) {
			w->points = malloc((size_t)TILE * TILE * (size_t)ss2 * sizeof(*w->points));
			w->acc = malloc((size_t)TILE * TILE * sizeof(*w->acc));
			w->values = malloc(c->values_per_thread * sizeof(*w->values));
			w->n = w->nruns = 0;
			w->traced = 0;
		}
		failed = !w || !w->points || !w->acc || !w->values;
		ray_thread_init();
		#pragma omp for schedule(dynamic, 1)
		for (tile = 0; tile < ntiles; tile++) {
			if (failed)
				continue;
			bake_tile(c, w, (tile % ntx) * TILE, (tile / ntx) * TILE);
			#pragma omp atomic
			done++;
			if (opt->progress && omp_get_thread_num() == 0)
				opt->progress(opt->progress_ctx, done, (size_t)ntiles);
		}
		if (w) {
			traced = w->traced;
			free(w->points);
			free(w->acc);
			free(w->values);
			free(w);
		}
	}
	if (opt->progress && !failed)
		opt->progress(opt->progress_ctx, (size_t)ntiles, (size_t)ntiles);
	*rays = traced;
	return failed ? -1 : 0;
}

/* Coverage image and error statistics, then the gutters. */
static int finish(const struct bake_ctx *c, const char *name, struct ao_result *res,
		  struct error *err)
{
	const struct uv_raster *r = &c->gb->raster;
	const struct ao_options *opt = c->opt;
	size_t n = (size_t)opt->width * opt->height, i;
	uint8_t *filled = malloc(n), *filled_bent = c->bent ? malloc(n) : NULL;
	double err2 = 0.0;
	int ret = -1;

	if (!filled || (c->bent && !filled_bent)) {
		error_set(err, ERR_NOMEM, "cannot fill the gutters of the %dx%d map of '%s': out of memory",
			  opt->width, opt->height, name);
		goto cleanup;
	}
	uv_raster_coverage(r, filled);
	for (i = 0; i < n; i++) {
		res->coverage.data[i] = filled[i] ? 1.0f : 0.0f;
		if (!filled[i])
			continue;
		err2 += (double)c->error[i] * c->error[i];
		if (opt->target_error > 0.0 && c->error[i] > opt->target_error)
			res->stats.texels_at_budget++;
	}
	res->stats.error_rms = sqrt(err2 / (double)r->stats.covered_texels);
	res->stats.rays_per_texel = (double)res->stats.rays / (double)r->stats.covered_texels;
	if (filled_bent)
		memcpy(filled_bent, filled, n);
	if (dilate(res->ao.data, opt->width, opt->height, 1, filled, opt->margin, err) ||
	    (c->bent && dilate(res->bent.data, opt->width, opt->height, 3, filled_bent, opt->margin, err)))
		goto cleanup;
	ret = 0;
cleanup:
	free(filled);
	free(filled_bent);
	return ret;
}

int ao_bake(const struct mesh *m, const struct ao_options *opt, struct ao_result *res,
	    struct error *err)
{
	const char *name = opt->name ? opt->name : mesh_name(m);
	struct ray_scene rs;
	struct texel_gbuffer gb;
	struct ray_scene_options ropt = { 0 };
	struct uv_raster_options uopt;
	uint32_t *set_bits = NULL, **pairs = NULL;
	struct bake_ctx c;
	int ss, threads, record, ret = -1;
	size_t i;
	double t0;

	memset(res, 0, sizeof(*res));
	memset(&rs, 0, sizeof(rs));
	memset(&gb, 0, sizeof(gb));
	memset(&c, 0, sizeof(c));
	memset(&uopt, 0, sizeof(uopt));
	if (validate(m, opt, name, err))
		return -1;
	ss = opt->supersample;
	uopt.width = opt->width;
	uopt.height = opt->height;
	uopt.supersample = ss;
	uopt.tri_selected = opt->tri_selected;
	/* the recorded raster numbers its samples in 32 bits: past 2^32 the search is skipped, and said so */
	record = opt->want_overlap && (size_t)opt->width * opt->height * (size_t)(ss * ss) <= UINT32_MAX;
	res->stats.overlap_skipped = opt->want_overlap && !record;
	t0 = clock_wall_seconds();
	if ((record ? texel_gbuffer_build_recorded : texel_gbuffer_build)(&gb, m, &uopt, err))
		goto cleanup;
	res->stats.raster = gb.raster.stats;
	res->stats.covered_texels = gb.raster.stats.covered_texels;
	res->stats.seconds_raster = clock_wall_seconds() - t0;
	if (record) {
		t0 = clock_wall_seconds();
		if (uv_overlap_from_raster(&gb.raster, m, &res->overlap, err))
			goto cleanup;
		free(gb.raster.interiors);	/* found: the trace needs only the samples */
		gb.raster.interiors = NULL;
		gb.raster.ninteriors = 0;
		res->stats.seconds_overlap = clock_wall_seconds() - t0;
	}
	if (!gb.raster.stats.covered_texels) {
		error_set(err, ERR_FORMAT, "'%s': no triangle covers a texel (all degenerate or outside the UV square)",
			  name);
		goto cleanup;
	}
	threads = opt->threads > 0 ? opt->threads : omp_get_num_procs();
	ropt.threads = threads;
	ropt.ignore_backfaces = opt->backfaces == AO_BACKFACES_IGNORE;
	t0 = clock_wall_seconds();
	if (ray_scene_init(&rs, m, &ropt, err))
		goto cleanup;
	res->stats.seconds_scene = clock_wall_seconds() - t0;

	c.rays_per_sample = opt->samples / (ss * ss) > 0 ? opt->samples / (ss * ss) : 1;
	c.first_block = opt->target_error > 0.0 && AO_MIN_RAYS / (ss * ss) < c.rays_per_sample ?
			(AO_MIN_RAYS / (ss * ss) > 0 ? AO_MIN_RAYS / (ss * ss) : 1) : c.rays_per_sample;
	set_bits = malloc(2 * (size_t)c.rays_per_sample * sizeof(uint32_t));
	if (!set_bits ||
	    image_alloc(&res->ao, opt->width, opt->height, 1, err) ||
	    image_alloc(&res->coverage, opt->width, opt->height, 1, err) ||
	    image_alloc(&res->error, opt->width, opt->height, 1, err) ||
	    (opt->want_bent_normals && image_alloc(&res->bent, opt->width, opt->height, 3, err))) {
		error_set(err, ERR_NOMEM, "cannot bake '%s': out of memory for %dx%d maps", name,
			  opt->width, opt->height);
		goto cleanup;
	}
	for (i = 0; i < (size_t)c.rays_per_sample; i++)
		sobol_owen_2d_bits((uint32_t)i, hash_u32((uint32_t)opt->seed ^ 0xa0761d65U),
				   &set_bits[2 * i], &set_bits[2 * i + 1]);
	c.set_bits = set_bits;
	for (c.npair_levels = 1; (1L << c.npair_levels) <= (long)c.rays_per_sample; c.npair_levels++)
		;
	pairs = calloc((size_t)c.npair_levels, sizeof(*pairs));
	if (!pairs) {
		error_set(err, ERR_NOMEM, "cannot bake '%s': out of memory for the sampling pattern", name);
		goto cleanup;
	}
	if (pair_points(&c, pairs)) {
		error_set(err, ERR_INTERNAL, "cannot bake '%s': the sampling pattern of seed %llu is not "
			  "stratified (or out of memory)", name, (unsigned long long)opt->seed);
		goto cleanup;
	}
	c.pairs = pairs;
	c.values_per_thread = (size_t)TILE * TILE * (size_t)(ss * ss) * (size_t)c.rays_per_sample;
	if (c.values_per_thread > AO_VALUES_MAX)
		c.values_per_thread = AO_VALUES_MAX;
	c.opt = opt;
	c.rs = &rs;
	c.gb = &gb;
	c.max_t = opt->distance > 0.0 ? (float)opt->distance : INFINITY;
	c.want_t = opt->falloff != AO_FALLOFF_NONE && isfinite(c.max_t);
	c.ao = res->ao.data;
	c.bent = opt->want_bent_normals ? res->bent.data : NULL;
	c.error = res->error.data;

	t0 = clock_wall_seconds();
	if (trace_all_tiles(&c, threads, &res->stats.rays)) {
		error_set(err, ERR_NOMEM, "cannot bake '%s': out of memory for the tracing threads", name);
		goto cleanup;
	}
	res->stats.seconds = clock_wall_seconds() - t0;
	if (rs.device_error[0]) {
		error_set(err, ERR_INTERNAL, "cannot bake '%s': ray tracing failed: %s", name, rs.device_error);
		goto cleanup;
	}
	t0 = clock_wall_seconds();
	if (finish(&c, name, res, err))
		goto cleanup;
	res->stats.seconds_fill = clock_wall_seconds() - t0;
	ret = 0;
cleanup:
	ray_scene_release(&rs);
	texel_gbuffer_release(&gb);
	free(set_bits);
	for (ss = 0; pairs && ss < c.npair_levels; ss++)
		free(pairs[ss]);
	free(pairs);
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
	image_release(&res->error);
	uv_overlap_release(&res->overlap);
}
