/*
 * ao.h - ambient occlusion baked in UV space with Embree.
 *
 * Per texel sample: cosine-weighted directions around the shading normal
 * from an Owen-scrambled Sobol sequence, scrambled per texel by a hash of
 * (seed, texel, sample point), so the result does not depend on thread count
 * or scheduling.  Rays start at a scale-aware offset origin and skip the
 * origin triangle.  AO = mean of (1 - occlusion weight), 1 = open.
 *
 * Adaptive sampling (target_error > 0): a texel traces its rays in blocks
 * that double (16, 32, 64, ... rays, each a power-of-two prefix of the
 * set, so every block boundary is a stratified net) and stops once its
 * estimated standard error is at most target_error, or at the budget.
 */
#ifndef LT_AO_H
#define LT_AO_H

#include <stddef.h>
#include <stdint.h>
#include "core/error.h"
#include "core/image.h"
#include "core/mesh.h"
#include "scene/uv_overlap.h"
#include "scene/uv_raster.h"

enum ao_falloff { AO_FALLOFF_NONE = 0, AO_FALLOFF_LINEAR, AO_FALLOFF_SMOOTH };
enum ao_backfaces { AO_BACKFACES_COUNT = 0, AO_BACKFACES_IGNORE };

/*
 * The default reach: 5% of the bounding-box diagonal with linear falloff.
 * Of unlimited, 5, 10, 20 and 50% with each falloff, the closest to the
 * professional bake we have (WaterBottle's ORM) with back faces counted,
 * and within 0.01 of the best r with them ignored; as Substance's bakers
 * default to (docs/bake.md).  `bake ao` uses it unless told otherwise, and
 * check's layout check bakes with it so that a map baked with the defaults
 * is compared with its like.
 */
#define AO_DEFAULT_DISTANCE_PERCENT 5.0
#define AO_DEFAULT_FALLOFF AO_FALLOFF_LINEAR

/* The fewest rays a texel traces before it may stop (adaptive sampling). */
#define AO_MIN_RAYS 16

struct ao_options {
	int width, height;		/* map size */
	int samples;			/* the budget: rays per texel (split over supersample positions) */
	double target_error;		/* stop a texel at this standard error; 0 = trace the whole budget */
	double distance;		/* max ray length in scene units; 0 = unlimited */
	enum ao_falloff falloff;
	enum ao_backfaces backfaces;
	int supersample;		/* 1, 2, 4 */
	int margin;			/* gutter texels; -1 = until islands meet */
	uint64_t seed;
	int threads;			/* 0 = all cores */
	const uint8_t *tri_selected;	/* bake only these triangles (all occlude); NULL = all */
	int want_bent_normals;
	int want_overlap;		/* also find where UV islands overlap (res->overlap), on the bake's raster */
	const char *name;		/* the mesh as the user named it, for messages */
	/* Called from the main thread now and then; done/total in tiles. */
	void (*progress)(void *ctx, size_t done, size_t total);
	void *progress_ctx;
};

struct ao_stats {
	size_t covered_texels;
	size_t rays;			/* traced, over all texels */
	double rays_per_texel;		/* mean over covered texels */
	size_t texels_at_budget;	/* adaptive: texels that used the whole budget above the target */
	double error_rms;		/* RMS over covered texels of the per-texel standard error estimate */
	double seconds_raster;		/* UV raster and texel G-buffer */
	double seconds_overlap;		/* the overlap search, when asked for */
	int overlap_skipped;		/* asked for, but the map has more than 2^32 sample points */
	double seconds_scene;		/* Embree scene build */
	double seconds;			/* tracing */
	double seconds_fill;		/* coverage, statistics and gutter fill */
	struct uv_raster_stats raster;	/* UVs outside [0,1], degenerate triangles */
};

struct ao_result {
	struct image ao;		/* 1 channel, linear, 1 = unoccluded; gutters filled */
	struct image bent;		/* 3 channels tangent space encoded 0..1, or empty */
	struct image coverage;		/* 1 channel, 1 where a triangle covers the texel */
	struct image error;		/* 1 channel, each covered texel's standard error estimate, else 0 */
	struct uv_overlap overlap;	/* with want_overlap: every overlapping pair of materials */
	struct ao_stats stats;
};

int ao_bake(const struct mesh *m, const struct ao_options *opt, struct ao_result *res,
	    struct error *err);
void ao_result_release(struct ao_result *res);

#endif
