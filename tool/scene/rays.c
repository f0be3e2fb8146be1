/* rays.c - Embree device/scene lifetime, filters, streams, robust origins. */
#include <float.h>
#include <math.h>
#include <pmmintrin.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <xmmintrin.h>
#include "scene/rays.h"
#include "scene/normals.h"

static void device_error_cb(void *user, enum RTCError code, const char *str)
{
	struct ray_scene *rs = user;

	if (!rs->device_error[0])
		snprintf(rs->device_error, sizeof(rs->device_error), "embree error %d: %s",
			 (int)code, str ? str : "");
}

/*
 * Embree's RTCRayN/RTCHitN accessors are C++ only; these read the same
 * SOA layout rtcore_ray.h documents (ray: org xyz, tnear, dir xyz, time,
 * tfar, mask, id, flags; hit: Ng xyz, u, v, primID, geomID, instID).
 */
static float ray_n_float(const struct RTCRayN *ray, unsigned n, unsigned i, unsigned field)
{
	return ((const float *)ray)[field * n + i];
}

static unsigned ray_n_id(const struct RTCRayN *ray, unsigned n, unsigned i)
{
	return ((const unsigned *)ray)[10 * n + i];
}

static unsigned hit_n_prim(const struct RTCHitN *hit, unsigned n, unsigned i)
{
	return ((const unsigned *)hit)[5 * n + i];
}

static float hit_n_float(const struct RTCHitN *hit, unsigned n, unsigned i, unsigned field)
{
	return ((const float *)hit)[field * n + i];
}

/*
 * The filter is the query's, not the geometry's (a context filter: Embree
 * calls it with the context the query was given), so a query that needs
 * none, camera rays of a scene without cut-outs, pays nothing for it.
 */
struct ray_context {
	struct RTCIntersectContext ctx;		/* first: Embree hands the callback &ctx */
	const struct ray_scene *rs;
};

/*
 * Rejects hits on the ray's own triangle, back-face hits when asked, and
 * hits where the alpha test cuts the surface out.  Called by Embree for
 * each candidate hit; 'valid' lanes set to 0 are ignored and traversal
 * goes on.
 */
static void filter_hits(const struct RTCFilterFunctionNArguments *args)
{
	const struct ray_scene *rs = ((const struct ray_context *)args->context)->rs;
	unsigned i;

	for (i = 0; i < args->N; i++) {
		unsigned prim;
		if (args->valid[i] != -1)
			continue;
		prim = hit_n_prim(args->hit, args->N, i);
		if (ray_n_id(args->ray, args->N, i) == prim) {
			args->valid[i] = 0;
			continue;
		}
		if (rs->ignore_backfaces) {
			const float *n = rs->tri_normals + 3 * (size_t)prim;
			float d = ray_n_float(args->ray, args->N, i, 4) * n[0] +
				  ray_n_float(args->ray, args->N, i, 5) * n[1] +
				  ray_n_float(args->ray, args->N, i, 6) * n[2];
			if (d > 0.0f) {
				args->valid[i] = 0;
				continue;
			}
		}
		if (rs->alpha_test && rs->alpha_tris[prim] &&
		    !rs->alpha_test(rs->alpha_ctx, prim, hit_n_float(args->hit, args->N, i, 3),
				    hit_n_float(args->hit, args->N, i, 4)))
			args->valid[i] = 0;
	}
}

int ray_scene_init(struct ray_scene *rs, const struct mesh *m,
		   const struct ray_scene_options *opt, struct error *err)
{
	const char *name = mesh_name(m);
	char config[64];
	RTCGeometry geom = NULL;
	float *vb;
	unsigned *ib;

	memset(rs, 0, sizeof(*rs));
	rs->mesh = m;
	rs->ignore_backfaces = opt ? opt->ignore_backfaces : 0;
	if (m->ntris > UINT32_MAX - 1 || m->nverts > UINT32_MAX)
		return error_set(err, ERR_LIMIT, "'%s' has too many triangles for the ray tracer (%zu)", name,
				 m->ntris);
	rs->tri_normals = malloc(3 * m->ntris * sizeof(float));
	if (!rs->tri_normals && m->ntris)
		return error_set(err, ERR_NOMEM, "cannot trace '%s': out of memory for %zu triangle normals",
				 name, m->ntris);
	mesh_triangle_normals(m, rs->tri_normals);
	snprintf(config, sizeof(config), "threads=%d", opt && opt->threads > 0 ? opt->threads : 0);
	rs->device = rtcNewDevice(config);
	if (!rs->device) {
		error_set(err, ERR_INTERNAL, "cannot trace '%s': cannot create the Embree device (error %d)",
			  name, (int)rtcGetDeviceError(NULL));
		goto fail;
	}
	rtcSetDeviceErrorFunction(rs->device, device_error_cb, rs);
	rs->scene = rtcNewScene(rs->device);
	rtcSetSceneBuildQuality(rs->scene, RTC_BUILD_QUALITY_MEDIUM);	/* HIGH built 5x slower, traced no faster (AO-BAKING.md) */
	geom = rtcNewGeometry(rs->device, RTC_GEOMETRY_TYPE_TRIANGLE);
	vb = geom ? rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
					    3 * sizeof(float), m->nverts) : NULL;
	ib = geom ? rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
					    3 * sizeof(unsigned), m->ntris) : NULL;
	if (!vb || !ib) {
		error_set(err, ERR_NOMEM, "cannot trace '%s': cannot allocate Embree buffers: %s",
			  name, rs->device_error[0] ? rs->device_error : "out of memory");
		goto fail;
	}
	memcpy(vb, m->positions, 3 * m->nverts * sizeof(float));
	memcpy(ib, m->tri_verts, 3 * m->ntris * sizeof(unsigned));
	rtcSetGeometryUserData(geom, rs);
	rs->no_filter = opt && opt->no_filter;
	if (!rs->no_filter)
		rtcSetSceneFlags(rs->scene, RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
	rtcCommitGeometry(geom);
	rtcAttachGeometry(rs->scene, geom);
	rtcReleaseGeometry(geom);
	rtcCommitScene(rs->scene);
	if (rs->device_error[0]) {
		error_set(err, ERR_INTERNAL, "cannot build the ray-tracing scene of '%s': %s", name,
			  rs->device_error);
		goto fail;
	}
	return 0;
fail:
	ray_scene_release(rs);
	return -1;
}

void ray_scene_release(struct ray_scene *rs)
{
	if (!rs)
		return;
	if (rs->scene)
		rtcReleaseScene(rs->scene);
	if (rs->device)
		rtcReleaseDevice(rs->device);
	free(rs->tri_normals);
	rs->scene = NULL;
	rs->device = NULL;
	rs->tri_normals = NULL;
}

void ray_scene_set_alpha_test(struct ray_scene *rs, const uint8_t *tris, ray_alpha_fn fn,
			      const void *ctx)
{
	rs->alpha_tris = tris;
	rs->alpha_test = tris ? fn : NULL;
	rs->alpha_ctx = ctx;
}

void ray_thread_init(void)
{
	/* Embree's recommendation for every thread that traces. */
	_MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
	_MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

/* One query over n rays with Embree's coherence hint (rays.h), filtered or not. */
static void trace_stream(const struct ray_scene *rs, void *rays, unsigned n, int occlusion,
			 enum RTCIntersectContextFlags flags, int filtered)
{
	struct ray_context rc;

	rtcInitIntersectContext(&rc.ctx);
	rc.ctx.flags = flags;
	rc.ctx.filter = filtered && !rs->no_filter ? filter_hits : NULL;
	rc.rs = rs;
	if (occlusion)
		rtcOccluded1M(rs->scene, &rc.ctx, rays, n, sizeof(struct RTCRay));
	else
		rtcIntersect1M(rs->scene, &rc.ctx, rays, n, sizeof(struct RTCRayHit));
}

void ray_occluded_stream(const struct ray_scene *rs, struct RTCRay *rays, unsigned n)
{
	trace_stream(rs, rays, n, 1, RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT, 1);
}

void ray_intersect_stream(const struct ray_scene *rs, struct RTCRayHit *rays, unsigned n)
{
	trace_stream(rs, rays, n, 0, RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT, 1);
}

void ray_occluded_coherent(const struct ray_scene *rs, struct RTCRay *rays, unsigned n)
{
	trace_stream(rs, rays, n, 1, RTC_INTERSECT_CONTEXT_FLAG_COHERENT, 1);
}

void ray_intersect_coherent(const struct ray_scene *rs, struct RTCRayHit *rays, unsigned n)
{
	trace_stream(rs, rays, n, 0, RTC_INTERSECT_CONTEXT_FLAG_COHERENT, 1);
}

void ray_intersect_camera(const struct ray_scene *rs, struct RTCRayHit *rays, unsigned n)
{
	/* no origin triangle to skip: the filter only for an alpha test (or back faces) */
	trace_stream(rs, rays, n, 0, RTC_INTERSECT_CONTEXT_FLAG_COHERENT,
		     rs->alpha_test != NULL || rs->ignore_backfaces);
}

struct vec3 ray_offset_origin(const double p[3], struct vec3 n, float magnitude)
{
	/*
	 * Embree evaluates a hit relative to the origin in float, so its error
	 * is a few ulps of the largest coordinate it sees ('magnitude': the
	 * triangle's).  Wachter & Binder offset by a fixed 256 ulps because
	 * their p comes from the ray equation; ours is computed in double from
	 * the vertices, exactly on the plane, so we step just far enough that
	 * the rounded origin stands at least MARGIN_ULPS off the plane.
	 */
	const double margin_ulps = 2.0;
	float m = magnitude > FLT_MIN ? magnitude : FLT_MIN;
	uint32_t bits;
	float scale;
	double ulp;
	struct vec3 o = v3(0, 0, 0);
	int k;

	/*
	 * The spacing of floats at m, nextafterf(m, inf) - m for a normal m,
	 * from its exponent bits alone (2^(e - 23)), without the libm call:
	 * every shadow ray of the renderer comes through here.
	 */
	memcpy(&bits, &m, sizeof(bits));
	bits &= 0x7f800000u;
	memcpy(&scale, &bits, sizeof(scale));
	ulp = (double)scale * (1.0 / 8388608.0);

	for (k = 2; k <= 16; k *= 2) {
		double off = k * ulp, d;
		o.x = (float)(p[0] + off * n.x);
		o.y = (float)(p[1] + off * n.y);
		o.z = (float)(p[2] + off * n.z);
		d = ((double)o.x - p[0]) * n.x + ((double)o.y - p[1]) * n.y + ((double)o.z - p[2]) * n.z;
		if (d >= margin_ulps * ulp)
			break;
	}
	return o;
}

void ray_warm_up(int threads)
{
	/* enough triangles that Embree builds in parallel: it starts its workers for that */
	enum { N = 8192 };
	char config[64];
	RTCDevice d;
	RTCScene s;
	RTCGeometry g;
	float *vb;
	unsigned *ib, i;

	snprintf(config, sizeof(config), "threads=%d", threads > 0 ? threads : 0);
	d = rtcNewDevice(config);
	if (!d)
		return;	/* the bake's own device creation will say why */
	s = rtcNewScene(d);
	g = rtcNewGeometry(d, RTC_GEOMETRY_TYPE_TRIANGLE);
	vb = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * N);
	ib = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), N);
	if (vb && ib) {
		for (i = 0; i < N; i++) {	/* a row of unit right triangles along x */
			float *v = vb + 9 * i;

			v[0] = (float)i, v[1] = 0.0f, v[2] = 0.0f;
			v[3] = (float)i + 1.0f, v[4] = 0.0f, v[5] = 0.0f;
			v[6] = (float)i, v[7] = 1.0f, v[8] = 0.0f;
			ib[3 * i] = 3 * i, ib[3 * i + 1] = 3 * i + 1, ib[3 * i + 2] = 3 * i + 2;
		}
		rtcCommitGeometry(g);
		rtcAttachGeometry(s, g);
		rtcCommitScene(s);
	}
	rtcReleaseGeometry(g);
	rtcReleaseScene(s);
	rtcReleaseDevice(d);
}
