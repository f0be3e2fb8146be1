/*
 * embree_raw.c - raw Embree occlusion throughput on a mesh, the yardstick
 * for the bake's rays/s (docs/benchmarks.md).
 *
 *   embree_raw MESH [--distance D|D%] [--points N] [--rays N] [--threads N] [--repeat N]
 *
 * Area-weighted random surface points (a fixed-seed hash, so every run
 * traces the same rays), N cosine-weighted rays each around the geometric
 * normal, origins offset with the bake's ray_offset_origin().  All rays are
 * generated before the clock starts, so only Embree's queries are timed.
 * Each query runs on two scenes: the bake's own (ray_scene_init: filter
 * callback skipping the origin triangle) and a bare one built the same way
 * without the filter, so the filter's cost shows.  Each figure is the
 * median of --repeat runs, in wall-clock and in process CPU time (robust
 * on a shared machine), plus the best wall-clock run (closest to an idle
 * machine).  Output: one 'key value...' line per query.
 */
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "scene/rays.h"
#include "core/sampling.h"
#include "io/mesh_io.h"

struct raw_options {
	const char *mesh_path;
	double distance;
	int distance_percent;
	long points, rays_per_point;
	int threads, repeat;
};

static double hash_unit(uint32_t h)
{
	return (double)(h >> 8) * (1.0 / 16777216.0);
}

/* Triangle index for u in [0, 1) from the cumulative area table. */
static size_t pick_triangle(const double *cdf, size_t n, double u)
{
	size_t lo = 0, hi = n - 1;

	u *= cdf[n - 1];
	while (lo < hi) {
		size_t mid = lo + (hi - lo) / 2;
		if (cdf[mid] > u)
			hi = mid;
		else
			lo = mid + 1;
	}
	return lo;
}

/*
 * Fills points * rays_per_point rays; point i's rays are contiguous, so a
 * stream of 64 is one point's rays, as the bake traces them.
 */
static int make_rays(const struct ray_scene *rs, const struct raw_options *o, float max_t,
		     struct RTCRay *rays)
{
	const struct mesh *m = rs->mesh;
	double *cdf = malloc(m->ntris * sizeof(double)), acc = 0.0;
	size_t t;
	long i;

	if (!cdf)
		return -1;
	for (t = 0; t < m->ntris; t++) {
		const uint32_t *tv = m->tri_verts + 3 * t;
		struct vec3 p0 = v3_load(m->positions + 3 * (size_t)tv[0]);
		struct vec3 e1 = v3_sub(v3_load(m->positions + 3 * (size_t)tv[1]), p0);
		struct vec3 e2 = v3_sub(v3_load(m->positions + 3 * (size_t)tv[2]), p0);
		acc += 0.5 * v3_length(v3_cross(e1, e2));
		cdf[t] = acc;
	}
	#pragma omp parallel for schedule(static) num_threads(o->threads)
	for (i = 0; i < o->points; i++) {
		uint32_t h = hash_combine(0x5eedU, (uint32_t)i);
		size_t tri = pick_triangle(cdf, m->ntris, hash_unit(h));
		const uint32_t *tv = m->tri_verts + 3 * tri;
		/* Uniform point in the triangle: Shirley's sqrt warp. */
		double r1 = sqrt(hash_unit(hash_combine(h, 1))), r2 = hash_unit(hash_combine(h, 2));
		double w[3] = { 1.0 - r1, r1 * (1.0 - r2), r1 * r2 }, p[3] = { 0, 0, 0 };
		struct vec3 n = v3_load(rs->tri_normals + 3 * tri), tb, bb;
		float magnitude = 0.0f;
		uint32_t seed = hash_combine(h, 3);
		long j;
		int k;

		for (k = 0; k < 3; k++) {
			const float *v = m->positions + 3 * (size_t)tv[k];
			p[0] += w[k] * v[0];
			p[1] += w[k] * v[1];
			p[2] += w[k] * v[2];
			magnitude = fmaxf(magnitude, fmaxf(fabsf(v[0]), fmaxf(fabsf(v[1]), fabsf(v[2]))));
		}
		v3_basis(n, &tb, &bb);
		for (j = 0; j < o->rays_per_point; j++) {
			struct RTCRay *r = rays + i * o->rays_per_point + j;
			float u0, u1, x, y, z;
			struct vec3 d, org;

			sobol_owen_2d((uint32_t)j, seed, &u0, &u1);
			sample_cosine_hemisphere(u0, u1, &x, &y, &z);
			d = v3_add(v3_add(v3_scale(tb, x), v3_scale(bb, y)), v3_scale(n, z));
			org = ray_offset_origin(p, n, magnitude);
			ray_set(r, org, d, max_t, (unsigned)tri);
		}
	}
	free(cdf);
	return 0;
}

/* The bake's scene minus the filter callback: same device, quality, buffers. */
static int bare_scene_init(const struct mesh *m, int threads, RTCDevice *dev, RTCScene *scene)
{
	char config[64];
	RTCGeometry geom;
	void *vb, *ib;

	snprintf(config, sizeof(config), "threads=%d", threads);
	*dev = rtcNewDevice(config);
	if (!*dev)
		return -1;
	*scene = rtcNewScene(*dev);
	rtcSetSceneBuildQuality(*scene, RTC_BUILD_QUALITY_MEDIUM);
	geom = rtcNewGeometry(*dev, RTC_GEOMETRY_TYPE_TRIANGLE);
	vb = rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
				     3 * sizeof(float), m->nverts);
	ib = rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
				     3 * sizeof(unsigned), m->ntris);
	if (!vb || !ib) {
		rtcReleaseGeometry(geom);
		return -1;
	}
	memcpy(vb, m->positions, 3 * m->nverts * sizeof(float));
	memcpy(ib, m->tri_verts, 3 * m->ntris * sizeof(unsigned));
	rtcCommitGeometry(geom);
	rtcAttachGeometry(*scene, geom);
	rtcReleaseGeometry(geom);
	rtcCommitScene(*scene);
	return rtcGetDeviceError(*dev) == RTC_ERROR_NONE ? 0 : -1;
}

enum query { QUERY_STREAM, QUERY_SINGLE };

static double cpu_seconds(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/*
 * One timed pass over all rays; returns wall seconds, sets the process CPU
 * seconds it took (robust to other processes on a shared machine) and the
 * occluded fraction.
 */
static double trace_all(RTCScene scene, enum query q, const struct raw_options *o,
			struct RTCRay *rays, float max_t, double *cpu, double *occluded_fraction)
{
	long n = o->points * o->rays_per_point, i, occluded = 0;
	double t0, c0;

	for (i = 0; i < n; i++)
		rays[i].tfar = max_t;
	c0 = cpu_seconds();
	t0 = omp_get_wtime();
	#pragma omp parallel num_threads(o->threads)
	{
		long p;
		ray_thread_init();
		#pragma omp for schedule(dynamic, 64)
		for (p = 0; p < o->points; p++) {
			struct RTCRay *r = rays + p * o->rays_per_point;
			struct RTCIntersectContext ctx;
			long j;

			rtcInitIntersectContext(&ctx);
			if (q == QUERY_STREAM) {
				ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
				for (j = 0; j < o->rays_per_point; j += RAY_STREAM) {
					long cnt = o->rays_per_point - j < RAY_STREAM ? o->rays_per_point - j : RAY_STREAM;
					rtcOccluded1M(scene, &ctx, r + j, (unsigned)cnt, sizeof(struct RTCRay));
				}
			} else {
				for (j = 0; j < o->rays_per_point; j++)
					rtcOccluded1(scene, &ctx, r + j);
			}
		}
	}
	t0 = omp_get_wtime() - t0;
	*cpu = cpu_seconds() - c0;
	for (i = 0; i < n; i++)
		occluded += rays[i].tfar < 0.0f;
	*occluded_fraction = (double)occluded / (double)n;
	return t0;
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

static void measure(const char *name, RTCScene scene, enum query q, const struct raw_options *o,
		    struct RTCRay *rays, float max_t)
{
	double secs[32], cpus[32], occ = 0.0, median, cpu_median;
	double nrays = (double)o->points * (double)o->rays_per_point;
	int k;

	for (k = 0; k < o->repeat; k++)
		secs[k] = trace_all(scene, q, o, rays, max_t, &cpus[k], &occ);
	qsort(secs, (size_t)o->repeat, sizeof(double), cmp_double);
	qsort(cpus, (size_t)o->repeat, sizeof(double), cmp_double);
	median = secs[o->repeat / 2];
	cpu_median = cpus[o->repeat / 2];
	printf("%s mrays_per_s %.3f seconds %.4f occluded %.6f mrays_per_cpu_s %.3f cpu_seconds %.4f "
	       "best_mrays_per_s %.3f\n", name, nrays / median * 1e-6, median, occ,
	       nrays / cpu_median * 1e-6, cpu_median, nrays / secs[0] * 1e-6);
	fflush(stdout);
}

static int parse_args(int argc, char **argv, struct raw_options *o)
{
	int i;

	memset(o, 0, sizeof(*o));
	o->points = 100000;
	o->rays_per_point = 64;
	o->threads = 2;
	o->repeat = 5;
	for (i = 1; i < argc; i++) {
		const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
		char *end = NULL;
		if (a[0] != '-') {
			o->mesh_path = a;
			continue;
		}
		if (!v)
			return -1;
		i++;
		if (!strcmp(a, "--distance")) {
			o->distance = strtod(v, &end);
			o->distance_percent = *end == '%';
			end += o->distance_percent;
		} else if (!strcmp(a, "--points")) {
			o->points = strtol(v, &end, 10);
		} else if (!strcmp(a, "--rays")) {
			o->rays_per_point = strtol(v, &end, 10);
		} else if (!strcmp(a, "--threads")) {
			o->threads = (int)strtol(v, &end, 10);
		} else if (!strcmp(a, "--repeat")) {
			o->repeat = (int)strtol(v, &end, 10);
		} else {
			return -1;
		}
		if (*end)
			return -1;
	}
	if (!o->mesh_path || o->points < 1 || o->rays_per_point < 1 || o->threads < 1 ||
	    o->repeat < 1 || o->repeat > 32 || !(o->distance >= 0.0))
		return -1;
	return 0;
}

int main(int argc, char **argv)
{
	struct raw_options o;
	struct error err = ERROR_INIT;
	struct mesh m;
	struct ray_scene rs;
	struct ray_scene_options ropt = { 0 };
	struct RTCRay *rays = NULL;
	RTCDevice bare_dev = NULL;
	RTCScene bare = NULL;
	double distance;
	float max_t;
	int status = 1;

	if (parse_args(argc, argv, &o)) {
		fputs("usage: embree_raw MESH [--distance D|D%] [--points N] [--rays N] "
		      "[--threads N] [--repeat N]\n", stderr);
		return 2;
	}
	memset(&m, 0, sizeof(m));
	memset(&rs, 0, sizeof(rs));
	if (mesh_read(o.mesh_path, &m, &err)) {
		fprintf(stderr, "embree_raw: %s\n", err.msg);
		return 3;
	}
	distance = o.distance_percent ? o.distance * 0.01 * mesh_diagonal(&m) : o.distance;
	max_t = distance > 0.0 ? (float)distance : INFINITY;
	ropt.threads = o.threads;
	if (ray_scene_init(&rs, &m, &ropt, &err)) {
		fprintf(stderr, "embree_raw: %s\n", err.msg);
		goto cleanup;
	}
	if (bare_scene_init(&m, o.threads, &bare_dev, &bare)) {
		fprintf(stderr, "embree_raw: cannot build the bare Embree scene\n");
		goto cleanup;
	}
	rays = malloc((size_t)o.points * (size_t)o.rays_per_point * sizeof(*rays));	/* glibc: 16-byte aligned, as RTCRay needs */
	if (!rays || make_rays(&rs, &o, max_t, rays)) {
		fprintf(stderr, "embree_raw: out of memory for %ld rays\n", o.points * o.rays_per_point);
		goto cleanup;
	}
	printf("mesh '%s' triangles %zu points %ld rays_per_point %ld threads %d distance %.9g repeat %d\n",
	       o.mesh_path, m.ntris, o.points, o.rays_per_point, o.threads, distance, o.repeat);
	measure("occluded1M_filter", rs.scene, QUERY_STREAM, &o, rays, max_t);
	measure("occluded1M_bare", bare, QUERY_STREAM, &o, rays, max_t);
	measure("occluded1_filter", rs.scene, QUERY_SINGLE, &o, rays, max_t);
	measure("occluded1_bare", bare, QUERY_SINGLE, &o, rays, max_t);
	status = 0;
cleanup:
	free(rays);
	if (bare)
		rtcReleaseScene(bare);
	if (bare_dev)
		rtcReleaseDevice(bare_dev);
	ray_scene_release(&rs);
	mesh_release(&m);
	return status;
}
