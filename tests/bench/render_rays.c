/*
 * render_rays.c - raw Embree throughput on the rays 'lightable render'
 * casts, the yardstick for its rays/s (docs/benchmarks.md, render).
 *
 *   render_rays MESH [--size WxH] [--aa N] [--fov DEG] [--threads N] [--repeat N]
 *
 * The camera is lightable's own (camera_frame from the front, the fov
 * given), the sun the shipped rig's.  Camera rays: every pixel's N x N
 * strata centres, in render.c's order (16 x 16 tiles, one stream per tile
 * and sample position, coherent).  Shadow rays: one towards the sun's
 * centre from every hit whose interpolated normal faces it, from
 * ray_offset_origin(), in the same streams.  All rays are made before the
 * clock starts, so only Embree's queries are timed, on two scenes: the
 * render's (ray_scene_init, with the filter callback) and the same scene
 * without the callback (bare).  Each figure is the best wall-clock run of
 * --repeat (closest to an idle machine) and the median process CPU time.
 * The first line gives the camera, for the Blender peer script.
 */
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "core/clock.h"
#include "core/fsutil.h"
#include "io/mesh_io.h"
#include "io/rig.h"
#include "render/camera.h"
#include "scene/normals.h"
#include "scene/rays.h"

#define TILE 16

struct options {
	const char *mesh;
	int width, height, aa, threads, repeat;
	double fov;
};

/* Rays in streams: stream s is rays[first[s] .. first[s + 1]). */
struct streams {
	struct RTCRayHit *hits;		/* camera rays */
	struct RTCRay *shadow;
	size_t *first, *shadow_first;
	size_t nstreams, nrays, nshadow;
};

static int make_camera_rays(const struct camera *cam, int aa, struct streams *st)
{
	int ntx = (cam->width + TILE - 1) / TILE, nty = (cam->height + TILE - 1) / TILE, tile, s;
	size_t k = 0, n = 0;

	st->nrays = (size_t)cam->width * cam->height * (size_t)(aa * aa);
	st->nstreams = (size_t)ntx * nty * (size_t)(aa * aa);
	st->hits = malloc(st->nrays * sizeof(*st->hits));
	st->first = malloc((st->nstreams + 1) * sizeof(size_t));
	if (!st->hits || !st->first)
		return -1;
	for (tile = 0; tile < ntx * nty; tile++)
		for (s = 0; s < aa * aa; s++) {
			int x0 = (tile % ntx) * TILE, y0 = (tile / ntx) * TILE, x, y;
			float ox = ((float)(s % aa) + 0.5f) / (float)aa, oy = ((float)(s / aa) + 0.5f) / (float)aa;

			st->first[k++] = n;
			for (y = y0; y < y0 + TILE && y < cam->height; y++)
				for (x = x0; x < x0 + TILE && x < cam->width; x++) {
					ray_set(&st->hits[n].ray, cam->origin,
						camera_ray_dir(cam, (float)x + ox, (float)y + oy), INFINITY,
						RAY_NO_ORIGIN);
					n++;
				}
		}
	st->first[k] = n;
	return 0;
}

static void reset_camera_rays(struct streams *st)
{
	size_t i;

	for (i = 0; i < st->nrays; i++) {
		st->hits[i].ray.tfar = INFINITY;
		st->hits[i].hit.geomID = RTC_INVALID_GEOMETRY_ID;
		st->hits[i].hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
	}
}

/* Shadow rays from the hits of a traced camera pass, stream by stream. */
static int make_shadow_rays(const struct ray_scene *rs, const float *corner_normals, struct vec3 sun,
			    struct streams *st)
{
	const struct mesh *m = rs->mesh;
	size_t s, i, n = 0;

	st->shadow = malloc((st->nrays ? st->nrays : 1) * sizeof(*st->shadow));
	st->shadow_first = malloc((st->nstreams + 1) * sizeof(size_t));
	if (!st->shadow || !st->shadow_first)
		return -1;
	for (s = 0; s < st->nstreams; s++) {
		st->shadow_first[s] = n;
		for (i = st->first[s]; i < st->first[s + 1]; i++) {
			const struct RTCRayHit *h = &st->hits[i];
			uint32_t t = h->hit.primID;
			const uint32_t *tv = m->tri_verts + 3 * (size_t)t;
			const float *cn = corner_normals + 9 * (size_t)t;
			float b1 = h->hit.u, b2 = h->hit.v, b0 = 1.0f - b1 - b2, mag = 0.0f;
			struct vec3 ng = v3_load(rs->tri_normals + 3 * (size_t)t), d = v3(h->ray.dir_x, h->ray.dir_y, h->ray.dir_z);
			struct vec3 ni = v3(b0 * cn[0] + b1 * cn[3] + b2 * cn[6], b0 * cn[1] + b1 * cn[4] + b2 * cn[7],
					    b0 * cn[2] + b1 * cn[5] + b2 * cn[8]);
			double p[3] = { 0, 0, 0 };
			int k, c;

			if (h->hit.geomID == RTC_INVALID_GEOMETRY_ID)
				continue;
			if (v3_dot(ng, d) > 0.0f) {
				ng = v3_scale(ng, -1.0f);
				ni = v3_scale(ni, -1.0f);
			}
			if (!(v3_dot(ni, sun) > 0.0f))
				continue;
			for (k = 0; k < 3; k++) {
				const float *v = m->positions + 3 * (size_t)tv[k];
				double w = k == 0 ? b0 : k == 1 ? b1 : b2;

				for (c = 0; c < 3; c++) {
					p[c] += w * v[c];
					mag = fmaxf(mag, fabsf(v[c]));
				}
			}
			ray_set(&st->shadow[n++], ray_offset_origin(p, ng, mag), sun, INFINITY, t);
		}
	}
	st->shadow_first[st->nstreams] = n;
	st->nshadow = n;
	return 0;
}

/* One pass over every stream in parallel; returns wall seconds, sets CPU seconds. */
static double trace(const struct ray_scene *rs, struct streams *st, int shadow, int threads, double *cpu)
{
	double t0, c0;
	long s;

	if (!shadow)
		reset_camera_rays(st);
	else
		for (s = 0; s < (long)st->nshadow; s++)
			st->shadow[s].tfar = INFINITY;
	c0 = clock_process_seconds();
	t0 = omp_get_wtime();
	#pragma omp parallel num_threads(threads)
	{
		ray_thread_init();
		#pragma omp for schedule(dynamic, 1)
		for (s = 0; s < (long)st->nstreams; s++) {
			if (shadow) {
				size_t a = st->shadow_first[s], b = st->shadow_first[s + 1];

				if (b > a)
					ray_occluded_coherent(rs, st->shadow + a, (unsigned)(b - a));
			} else {
				ray_intersect_camera(rs, st->hits + st->first[s],
						     (unsigned)(st->first[s + 1] - st->first[s]));
			}
		}
	}
	*cpu = clock_process_seconds() - c0;
	return omp_get_wtime() - t0;
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

static void measure(const char *name, const struct ray_scene *rs, struct streams *st, int shadow,
		    const struct options *o)
{
	double wall[64], cpu[64], n = shadow ? (double)st->nshadow : (double)st->nrays;
	size_t i, count = 0;
	int k;

	for (k = 0; k < o->repeat; k++)
		wall[k] = trace(rs, st, shadow, o->threads, &cpu[k]);
	qsort(wall, (size_t)o->repeat, sizeof(double), cmp_double);
	qsort(cpu, (size_t)o->repeat, sizeof(double), cmp_double);
	if (shadow)
		for (i = 0; i < st->nshadow; i++)
			count += st->shadow[i].tfar < 0.0f;
	else
		for (i = 0; i < st->nrays; i++)
			count += st->hits[i].hit.geomID != RTC_INVALID_GEOMETRY_ID;
	printf("%s rays %.0f %s %zu best_seconds %.5f best_mrays_per_s %.3f cpu_seconds %.5f "
	       "mrays_per_cpu_s %.3f\n", name, n, shadow ? "occluded" : "hits", count, wall[0],
	       n / wall[0] * 1e-6, cpu[o->repeat / 2], n / cpu[o->repeat / 2] * 1e-6);
}

static int parse_args(int argc, char **argv, struct options *o)
{
	int i;

	memset(o, 0, sizeof(*o));
	o->width = o->height = 1024;
	o->aa = 2;
	o->threads = 2;
	o->repeat = 5;
	o->fov = 30.0;
	for (i = 1; i < argc; i++) {
		const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;

		if (a[0] != '-') {
			o->mesh = a;
			continue;
		}
		if (!v)
			return -1;
		i++;
		if (!strcmp(a, "--size")) {
			if (sscanf(v, "%dx%d", &o->width, &o->height) != 2)
				return -1;
		} else if (!strcmp(a, "--aa")) {
			o->aa = atoi(v);
		} else if (!strcmp(a, "--fov")) {
			o->fov = atof(v);
		} else if (!strcmp(a, "--threads")) {
			o->threads = atoi(v);
		} else if (!strcmp(a, "--repeat")) {
			o->repeat = atoi(v);
		} else {
			return -1;
		}
	}
	return o->mesh && o->width > 0 && o->height > 0 && o->aa > 0 && o->threads > 0 &&
	       o->repeat > 0 && o->repeat <= 64 ? 0 : -1;
}

int main(int argc, char **argv)
{
	struct options o;
	struct mesh m;
	struct rig rig;
	struct camera cam;
	struct camera_view view;
	struct ray_scene filtered, bare;
	struct ray_scene_options ro = { 0 };
	struct streams st;
	struct error err = ERROR_INIT;
	char rig_path[4096];
	float lo[3], hi[3], *own = NULL;
	const float *cn;
	struct vec3 sun;

	if (parse_args(argc, argv, &o)) {
		fprintf(stderr, "usage: render_rays MESH [--size WxH] [--aa N] [--fov DEG] [--threads N] [--repeat N]\n");
		return 2;
	}
	memset(&m, 0, sizeof(m));
	memset(&st, 0, sizeof(st));
	if (mesh_read(o.mesh, &m, &err) || paths_data_file("rigs/sun_shadow.rig", rig_path, sizeof(rig_path), &err) ||
	    rig_load(rig_path, &rig, &err)) {
		fprintf(stderr, "render_rays: %s\n", err.msg);
		return 3;
	}
	mesh_bounds(&m, lo, hi);
	memset(&view, 0, sizeof(view));
	view.fov_deg = o.fov;
	view.width = o.width;
	view.height = o.height;
	ro.threads = o.threads;
	if (camera_frame(&cam, &view, lo, hi, &err) || ray_scene_init(&filtered, &m, &ro, &err)) {
		fprintf(stderr, "render_rays: %s\n", err.msg);
		return 3;
	}
	ro.no_filter = 1;
	if (ray_scene_init(&bare, &m, &ro, &err)) {
		fprintf(stderr, "render_rays: %s\n", err.msg);
		return 3;
	}
	cn = m.corner_normals;
	if (!cn)
		cn = own = mesh_crease_normals(&m, filtered.tri_normals);
	sun = v3((float)rig.sun_direction[0], (float)rig.sun_direction[1], (float)rig.sun_direction[2]);
	if (!cn || make_camera_rays(&cam, o.aa, &st)) {
		fprintf(stderr, "render_rays: out of memory\n");
		return 5;
	}
	printf("camera origin %.9g %.9g %.9g forward %.9g %.9g %.9g up %.9g %.9g %.9g fov_y %.9g "
	       "width %d height %d\n", cam.origin.x, cam.origin.y, cam.origin.z, cam.forward.x,
	       cam.forward.y, cam.forward.z, cam.up.x, cam.up.y, cam.up.z, o.fov, o.width, o.height);
	printf("sun %.9g %.9g %.9g\n", sun.x, sun.y, sun.z);
	measure("primary_bare", &bare, &st, 0, &o);
	measure("primary_filter", &filtered, &st, 0, &o);
	if (make_shadow_rays(&filtered, cn, sun, &st)) {
		fprintf(stderr, "render_rays: out of memory\n");
		return 5;
	}
	measure("shadow_bare", &bare, &st, 1, &o);
	measure("shadow_filter", &filtered, &st, 1, &o);
	free(st.hits);
	free(st.first);
	free(st.shadow);
	free(st.shadow_first);
	free(own);
	ray_scene_release(&bare);
	ray_scene_release(&filtered);
	mesh_release(&m);
	return 0;
}
