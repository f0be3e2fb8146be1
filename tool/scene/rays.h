/*
 * rays.h - the Embree scene every ray-casting stage shares (bake now,
 * render next), and robust ray origins.
 *
 * Embree 3 is used from C directly, in the order of its tutorials: device
 * with an error callback, scene, geometry, commit; release in reverse.
 * One triangle geometry holds the whole mesh (primID = mesh triangle).
 * A filter, given with each query (a context filter), skips the ray's own
 * triangle (the ray's 'id' carries it; RAY_NO_ORIGIN for none) and, with backfaces ignored,
 * passes through hits on back faces (judged by the mesh's own winding).
 * With an alpha test set, hits on the triangles it flags pass through
 * where it says the surface is cut out (hair cards), for intersection
 * and occlusion rays alike, so a cut-out neither shows nor casts shadow.
 */
#ifndef LT_RAYS_H
#define LT_RAYS_H

#include <embree3/rtcore.h>
#include <stdint.h>
#include "core/error.h"
#include "core/mesh.h"
#include "core/vec.h"

#define RAY_NO_ORIGIN UINT32_MAX
#define RAY_STREAM 64	/* rays per rtcOccluded1M call: Embree's stream sweet spot here */

/*
 * 1 where triangle tri is solid at barycentrics (b1, b2) of its corners 1
 * and 2, 0 where it is cut out.  Called from Embree's traversal, on any
 * thread, so it must only read.
 */
typedef int (*ray_alpha_fn)(const void *ctx, unsigned tri, float b1, float b2);

struct ray_scene_options {
	int threads;		/* Embree build threads; 0 = all cores */
	int ignore_backfaces;	/* hits on back faces pass through */
	int no_filter;		/* no filter callback at all (benchmarks: raw Embree on the same scene) */
};

struct ray_scene {
	RTCDevice device;
	RTCScene scene;
	const struct mesh *mesh;
	float *tri_normals;	/* 3 * ntris unit geometric normals (mesh winding) */
	int ignore_backfaces;
	int no_filter;			/* the options' no_filter */
	const uint8_t *alpha_tris;	/* ntris flags: 1 = alpha-tested; NULL = none */
	ray_alpha_fn alpha_test;
	const void *alpha_ctx;
	char device_error[256];
};

int ray_scene_init(struct ray_scene *rs, const struct mesh *m,
		   const struct ray_scene_options *opt, struct error *err);
void ray_scene_release(struct ray_scene *rs);

/*
 * Starts Embree's worker threads (and its allocator) now, by building and
 * dropping a small scene, for a command about to load OpenImageIO's module
 * on another thread (cli/warm_up.c): a thread started while that loading
 * holds the dynamic loader's lock waits for all of it, so a scene built
 * then stalled for the module's whole load (0.17 to 0.30 s on Sergei).
 * The workers stay for the process.  threads as ray_options.threads.
 */
void ray_warm_up(int threads);
/* Sets the alpha test (before tracing); tris and ctx must outlive the scene's use. */
void ray_scene_set_alpha_test(struct ray_scene *rs, const uint8_t *tris, ray_alpha_fn fn,
			      const void *ctx);

/* Fills an Embree ray from o along d (unit) up to tfar, skipping triangle origin_tri. */
static inline void ray_set(struct RTCRay *r, struct vec3 o, struct vec3 d, float tfar,
			   unsigned origin_tri)
{
	r->org_x = o.x;
	r->org_y = o.y;
	r->org_z = o.z;
	r->tnear = 0.0f;
	r->dir_x = d.x;
	r->dir_y = d.y;
	r->dir_z = d.z;
	r->time = 0.0f;
	r->tfar = tfar;
	r->mask = 0xFFFFFFFFU;
	r->id = origin_tri;
	r->flags = 0;
}

/*
 * Rays in streams of up to RAY_STREAM: occluded rays come back with
 * tfar = -inf (Embree's convention); intersect fills hit.geomID/primID/t.
 * Call ray_thread_init() once in every thread that traces.
 */
void ray_thread_init(void);
void ray_occluded_stream(const struct ray_scene *rs, struct RTCRay *rays, unsigned n);
void ray_intersect_stream(const struct ray_scene *rs, struct RTCRayHit *rays, unsigned n);
/*
 * The same for coherent rays (camera rays of one tile, shadow rays
 * towards one sun from neighbouring points): Embree then traces them in
 * packets (RTC_INTERSECT_CONTEXT_FLAG_COHERENT, Embree 3 manual, "Ray
 * Queries").  Results are the same; only the speed differs.
 */
void ray_occluded_coherent(const struct ray_scene *rs, struct RTCRay *rays, unsigned n);
void ray_intersect_coherent(const struct ray_scene *rs, struct RTCRayHit *rays, unsigned n);
/*
 * Coherent rays from outside the surface, which have no triangle of their
 * own to skip (camera rays, id RAY_NO_ORIGIN): the filter runs only when
 * an alpha test is set or back faces are ignored, so a scene without
 * cut-outs traces them at bare Embree speed.
 */
void ray_intersect_camera(const struct ray_scene *rs, struct RTCRayHit *rays, unsigned n);

/*
 * A ray origin off the surface at p on the side of n (unit), robust at any
 * scale: the rounded origin stands at least 2 ulps of the triangle's largest
 * coordinate magnitude ('magnitude') off the plane through p with normal n.
 * Scale-aware in the manner of Wachter & Binder, "A Fast and Robust Method
 * for Avoiding Self-Intersection", Ray Tracing Gems ch. 6, but tighter: p
 * is computed in double, so 2-4 ulps suffice where they need 256.
 */
struct vec3 ray_offset_origin(const double p[3], struct vec3 n, float magnitude);

#endif
