/*
 * render_fixture.h - small scenes for the render's tests, written as OBJ
 * (+ MTL) text by the tests themselves: a UV sphere with its exact normals,
 * a ground quad, a hair card and a cloth patch; plus the renderer set-up
 * every test repeats (load, frame, render).
 *
 * OBJ conventions as the loader reads them: 1-based indices, 'vt' with v
 * up, corners counter-clockwise seen from the side the normal points to.
 */
#ifndef LT_RENDER_FIXTURE_H
#define LT_RENDER_FIXTURE_H

#include <math.h>
#include <stdio.h>
#include <string.h>
#include "render/render.h"

#define FIX_PI 3.14159265358979323846

struct obj_writer {
	FILE *f;
	int nv, nvt, nvn;	/* written so far (indices are 1-based) */
};

static inline int obj_open(struct obj_writer *w, const char *path, const char *mtl_file)
{
	memset(w, 0, sizeof(*w));
	w->f = fopen(path, "w");
	if (!w->f)
		return -1;
	if (mtl_file)
		fprintf(w->f, "mtllib %s\n", mtl_file);
	return 0;
}

static inline void obj_close(struct obj_writer *w)
{
	if (w->f)
		fclose(w->f);
	w->f = NULL;
}

static inline void obj_material(struct obj_writer *w, const char *name)
{
	fprintf(w->f, "usemtl %s\n", name);
}

/* One corner: position, uv, normal written fresh (the loader welds positions by index only). */
static inline void obj_vertex(struct obj_writer *w, const double p[3], const double uv[2],
			      const double n[3])
{
	fprintf(w->f, "v %.9g %.9g %.9g\nvt %.9g %.9g\nvn %.9g %.9g %.9g\n", p[0], p[1], p[2], uv[0],
		uv[1], n[0], n[1], n[2]);
	w->nv++;
	w->nvt++;
	w->nvn++;
}

static inline void obj_tri(struct obj_writer *w, int a, int b, int c)
{
	fprintf(w->f, "f %d/%d/%d %d/%d/%d %d/%d/%d\n", a, a, a, b, b, b, c, c, c);
}

/*
 * UV sphere of radius r at c: (rings + 1) x (segments + 1) vertices on a
 * latitude-longitude grid (the seam column repeated for its UVs), normals
 * exactly radial, u = longitude / 2 pi, v = latitude from the south pole;
 * the polar caps are fans, so no triangle is degenerate.
 */
static inline void obj_sphere(struct obj_writer *w, const double c[3], double r, int segments,
			      int rings)
{
	int base = w->nv + 1, i, j;

	for (i = 0; i <= rings; i++)
		for (j = 0; j <= segments; j++) {
			double th = FIX_PI * (double)i / rings, ph = 2.0 * FIX_PI * (double)j / segments;
			double n[3] = { sin(th) * sin(ph), -cos(th), sin(th) * cos(ph) };
			double p[3] = { c[0] + r * n[0], c[1] + r * n[1], c[2] + r * n[2] };
			double uv[2] = { (double)j / segments, (double)i / rings };

			obj_vertex(w, p, uv, n);
		}
	for (i = 0; i < rings; i++)
		for (j = 0; j < segments; j++) {
			int a = base + i * (segments + 1) + j, b = a + 1;
			int d = a + segments + 1, e = d + 1;

			if (i > 0)
				obj_tri(w, a, b, e);
			if (i < rings - 1)
				obj_tri(w, a, e, d);
		}
}

/*
 * A rectangle spanned by corner o and edges a, b (normal a x b), split in
 * n x n quads, UVs 0..1 along a and b.
 */
static inline void obj_quad_grid(struct obj_writer *w, const double o[3], const double a[3],
				 const double b[3], int n)
{
	double nrm[3] = { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
	double len = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
	int base = w->nv + 1, i, j, k;

	for (k = 0; k < 3; k++)
		nrm[k] /= len;
	for (i = 0; i <= n; i++)
		for (j = 0; j <= n; j++) {
			double s = (double)j / n, t = (double)i / n, p[3], uv[2] = { s, t };

			for (k = 0; k < 3; k++)
				p[k] = o[k] + s * a[k] + t * b[k];
			obj_vertex(w, p, uv, nrm);
		}
	for (i = 0; i < n; i++)
		for (j = 0; j < n; j++) {
			int q = base + i * (n + 1) + j;

			obj_tri(w, q, q + 1, q + n + 2);
			obj_tri(w, q, q + n + 2, q + n + 1);
		}
}

/* 1 when every value of img is finite. */
static inline int fix_all_finite(const struct image *img)
{
	size_t i, n = (size_t)img->width * img->height * img->channels;

	for (i = 0; i < n; i++)
		if (!isfinite(img->data[i]))
			return 0;
	return 1;
}

/* Writes text to path; 0 or -1. */
static inline int fix_write_text(const char *path, const char *text)
{
	FILE *f = fopen(path, "w");

	if (!f)
		return -1;
	fputs(text, f);
	return fclose(f);
}

/* Render options for one sun with the given irradiances (the rest default). */
static inline void fix_options(struct render_options *o, const struct vec3 *sun, float e_sun,
			       const float e_amb[3])
{
	memset(o, 0, sizeof(*o));
	o->aa = 1;
	o->sun_samples = 1;
	o->threads = 0;
	o->nsuns = 1;
	o->suns = sun;
	o->sun_irradiance[0] = o->sun_irradiance[1] = o->sun_irradiance[2] = e_sun;
	memcpy(o->ambient_irradiance, e_amb, 3 * sizeof(float));
	o->want_aovs = 1;
}

/* Loads path and frames it from (yaw, pitch) at w x h, fov 30. */
static inline int fix_load(struct render_scene *s, struct camera *cam, const struct color_config *cfg,
			   const char *path, double yaw, double pitch, int w, int h, struct error *err)
{
	struct render_scene_options so;
	struct camera_view view = { yaw, pitch, 30.0, w, h };

	memset(&so, 0, sizeof(so));
	so.materials.colors = cfg;
	if (render_scene_load(s, path, &so, err))
		return -1;
	if (camera_frame(cam, &view, s->lo, s->hi, err)) {
		render_scene_release(s);
		return -1;
	}
	return 0;
}

#endif
