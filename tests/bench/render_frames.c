/*
 * render_frames.c - the render passes alone, without the command around
 * them (start-up, loading, display, writing): the figure to hold against
 * Blender Cycles' render call and the rays' share against raw Embree
 * (docs/benchmarks.md, render).
 *
 *   render_frames ASSET|MESH [--size WxH] [--aa N] [--fov DEG] [--sweep N] [--threads N] [--repeat N]
 *
 * Loads the scene once as 'lightable render' does (the shipped rig,
 * lightable's front camera), then calls render_frames() --repeat times;
 * prints one line: the best wall clock of the calls, the median process
 * CPU time, the rays, and the median CPU time of each pass summed over the
 * threads (render.h's *_cpu_ms).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "core/clock.h"
#include "core/fsutil.h"
#include "io/color.h"
#include "io/rig.h"
#include "render/render.h"

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

static double median(double *v, int n)
{
	qsort(v, (size_t)n, sizeof(double), cmp_double);
	return v[n / 2];
}

int main(int argc, char **argv)
{
	const char *path = NULL;
	int w = 1024, h = 1024, aa = 2, sweep = 1, threads = 2, repeat = 5, i, k;
	double fov = 30.0, wall[64], cpu[64], pc[64], sc[64], dc[64], e[3];
	struct error err = ERROR_INIT;
	struct color_config *cfg;
	struct render_scene s;
	struct render_scene_options so;
	struct render_options opt;
	struct camera cam;
	struct camera_view view;
	struct rig rig;
	struct vec3 suns[360], rig_sun;
	char rig_path[4096];
	size_t primary = 0, shadow = 0;

	for (i = 1; i < argc; i++) {
		const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : "";

		if (a[0] != '-') {
			path = a;
			continue;
		}
		i++;
		if (!strcmp(a, "--size") && sscanf(v, "%dx%d", &w, &h) == 2)
			continue;
		if (!strcmp(a, "--aa"))
			aa = atoi(v);
		else if (!strcmp(a, "--fov"))
			fov = atof(v);
		else if (!strcmp(a, "--sweep"))
			sweep = atoi(v);
		else if (!strcmp(a, "--threads"))
			threads = atoi(v);
		else if (!strcmp(a, "--repeat"))
			repeat = atoi(v);
		else
			path = NULL, i = argc;
	}
	if (!path || repeat < 1 || repeat > 64 || sweep < 1 || sweep > 360) {
		fprintf(stderr, "usage: render_frames ASSET|MESH [--size WxH] [--aa N] [--fov DEG] "
			"[--sweep N] [--threads N] [--repeat N]\n");
		return 2;
	}
	cfg = color_config_load(NULL, &err);
	memset(&so, 0, sizeof(so));
	so.materials.colors = cfg;
	so.threads = threads;
	memset(&view, 0, sizeof(view));
	view.fov_deg = fov;
	view.width = w;
	view.height = h;
	if (!cfg || paths_data_file("rigs/sun_shadow.rig", rig_path, sizeof(rig_path), &err) ||
	    rig_load(rig_path, &rig, &err) || render_scene_load(&s, path, &so, &err) ||
	    camera_frame(&cam, &view, s.lo, s.hi, &err)) {
		fprintf(stderr, "render_frames: %s\n", err.msg);
		return 3;
	}
	rig_sun = v3((float)rig.sun_direction[0], (float)rig.sun_direction[1], (float)rig.sun_direction[2]);
	for (k = 0; k < sweep; k++)
		suns[k] = render_sweep_sun(rig_sun, k, sweep);
	memset(&opt, 0, sizeof(opt));
	opt.aa = aa;
	opt.sun_samples = 1;
	opt.threads = threads;
	opt.nsuns = sweep;
	opt.suns = suns;
	opt.sun_angular_diameter_deg = rig.sun_angular_diameter_deg;
	rig_sun_irradiance(&rig, e);
	for (k = 0; k < 3; k++)
		opt.sun_irradiance[k] = (float)e[k];
	rig_ambient_irradiance(&rig, e);
	for (k = 0; k < 3; k++)
		opt.ambient_irradiance[k] = (float)e[k];
	for (i = 0; i < repeat; i++) {
		struct render_result res;
		double c0 = clock_process_seconds();

		if (render_frames(&s, &cam, &opt, &res, &err)) {
			fprintf(stderr, "render_frames: %s\n", err.msg);
			return 3;
		}
		cpu[i] = clock_process_seconds() - c0;
		wall[i] = 1e-3 * res.stats.wall_ms;
		pc[i] = 1e-3 * res.stats.primary_cpu_ms;
		dc[i] = 1e-3 * res.stats.shading_cpu_ms;
		sc[i] = 1e-3 * res.stats.shadow_cpu_ms;
		primary = res.stats.primary_rays;
		shadow = res.stats.shadow_rays;
		render_result_release(&res);
	}
	qsort(wall, (size_t)repeat, sizeof(double), cmp_double);
	printf("render best_seconds %.4f cpu_seconds %.4f primary_rays %zu shadow_rays %zu "
	       "primary_cpu %.4f shading_cpu %.4f shadow_cpu %.4f\n", wall[0], median(cpu, repeat),
	       primary, shadow, median(pc, repeat), median(dc, repeat), median(sc, repeat));
	render_scene_release(&s);
	color_config_free(cfg);
	return 0;
}
