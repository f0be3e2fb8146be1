/*
 * make_render_scenes.c - the small scenes tests/cli/test_render.sh renders
 * and compares with its golden images (tests/data/render/), written from
 * fixed formulas and a fixed-seed hash, so every run writes the same
 * files:
 *
 *   make_render_scenes DIR
 *
 *   sphere.obj     a UV sphere (r 1, 48 x 24), material 'ball', Kd 0.8 0.55 0.45
 *   hair.asset     a head sphere (lambert) with three crossed hair cards
 *                  (role hair, model hair) cut out by hair.png's alpha
 *   cloth.asset    a rippled 2 x 2 patch (role cloth, model cloth) with a
 *                  woven diffuse map, weave.png
 * (An asset names its own maps; the MTLs name them too, for the bare meshes.)
 *
 * Exit status 0, or 2 on bad use, 4 when a file cannot be written.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "core/sampling.h"
#include "io/image_io.h"
#include "../unit/render_fixture.h"

static char dir[1024];

static const char *in_dir(const char *name)
{
	static char path[2][1200];
	static int k;

	k ^= 1;
	snprintf(path[k], sizeof(path[k]), "%s/%s", dir, name);
	return path[k];
}

static float unit_hash(uint32_t a, uint32_t b)
{
	return (float)(hash_combine(hash_u32(a), b) >> 8) * (1.0f / 16777216.0f);
}

/*
 * Strands along v: each texel column is a strand of its own brightness;
 * alpha is 1 on strands, 0 in the gaps between clumps (one column in
 * four, and at random a fifth of the rest), and the tips (v > 0.85) thin
 * out so the card's end is ragged.
 */
static void hair_texel(int x, int y, int w, int h, float *px)
{
	float v = 1.0f - ((float)y + 0.5f) / (float)h, shade = 0.6f + 0.4f * unit_hash(7, (uint32_t)x);
	int gap = x % 4 == 3 || unit_hash(11, (uint32_t)x) < 0.2f;
	int tip = v > 0.85f && unit_hash(13, (uint32_t)(x * h + y)) < (v - 0.85f) / 0.15f;

	(void)w;
	px[0] = 0.35f * shade;
	px[1] = 0.22f * shade;
	px[2] = 0.12f * shade;
	px[3] = gap || tip ? 0.0f : 1.0f;
}

/* A plain weave: warp and weft threads of two colours, 8 x 8 threads over the map. */
static void weave_texel(int x, int y, int w, int h, float *px)
{
	int tx = x * 8 / w, ty = y * 8 / h, over = (tx + ty) % 2;
	float edge = (x * 8 % w) < w / 32 || (y * 8 % h) < h / 32 ? 0.6f : 1.0f;

	px[0] = (over ? 0.55f : 0.20f) * edge;
	px[1] = (over ? 0.12f : 0.25f) * edge;
	px[2] = (over ? 0.10f : 0.45f) * edge;
}

static int write_map(const char *name, int w, int h, int channels,
		     void (*fn)(int, int, int, int, float *))
{
	struct image img = { 0 };
	struct image_write_options wo = { PIXEL_U8, "sRGB", NULL, 0, 0 };
	struct error err = ERROR_INIT;
	int x, y, rc;

	if (image_alloc(&img, w, h, channels, &err))
		return -1;
	for (y = 0; y < h; y++)
		for (x = 0; x < w; x++)
			fn(x, y, w, h, image_at(&img, x, y));
	rc = image_write(in_dir(name), &img, &wo, &err);
	if (rc)
		fprintf(stderr, "make_render_scenes: %s\n", err.msg);
	image_release(&img);
	return rc;
}

static int write_sphere(void)
{
	struct obj_writer w;
	double c[3] = { 0, 0, 0 };

	if (fix_write_text(in_dir("sphere.mtl"), "newmtl ball\nKd 0.8 0.55 0.45\n") ||
	    obj_open(&w, in_dir("sphere.obj"), "sphere.mtl"))
		return -1;
	obj_material(&w, "ball");
	obj_sphere(&w, c, 1.0, 48, 24);
	obj_close(&w);
	return 0;
}

/* Three cards hanging from the top of a head, turned 60 degrees apart, leaning out. */
static int write_hair(void)
{
	struct obj_writer w;
	double c[3] = { 0, 0, 0 };
	int k;

	if (write_map("hair.png", 64, 64, 4, hair_texel) ||
	    fix_write_text(in_dir("hair.mtl"), "newmtl head\nKd 0.7 0.5 0.4\nnewmtl hair\nmap_Kd hair.png\n") ||
	    fix_write_text(in_dir("hair.asset"),
			   "[asset]\nname = hair card\nmesh = hair.obj\n"
			   "[material head]\nrole = skin\nmodel = lambert\n"
			   "[material hair]\nrole = hair\nmodel = hair\nmodel.strand = v\ndiffuse = hair.png\n") ||
	    obj_open(&w, in_dir("hair.obj"), "hair.mtl"))
		return -1;
	obj_material(&w, "head");
	obj_sphere(&w, c, 0.8, 32, 16);
	obj_material(&w, "hair");
	for (k = 0; k < 3; k++) {
		double a = (double)k * FIX_PI / 3.0, s = sin(a), co = cos(a);
		double o[3] = { -0.9 * co, -0.7, -0.9 * s + 0.9 }, e1[3] = { 1.8 * co, 0, 1.8 * s };
		double e2[3] = { 0, 1.9, -0.5 };

		obj_quad_grid(&w, o, e1, e2, 1);
	}
	obj_close(&w);
	return 0;
}

/* A 2 x 2 patch rippled as y = 0.12 sin(3 x) cos(2 z), normals from its gradient. */
static int write_cloth(void)
{
	struct obj_writer w;
	const int n = 24;
	int i, j;

	if (write_map("weave.png", 64, 64, 3, weave_texel) ||
	    fix_write_text(in_dir("cloth.mtl"), "newmtl cloth\nmap_Kd -s 2 2 1 weave.png\n") ||
	    fix_write_text(in_dir("cloth.asset"),
			   "[asset]\nname = cloth patch\nmesh = cloth.obj\n"
			   "[material cloth]\nrole = cloth\nmodel = cloth\ndiffuse = weave.png\n") ||
	    obj_open(&w, in_dir("cloth.obj"), "cloth.mtl"))
		return -1;
	obj_material(&w, "cloth");
	for (i = 0; i <= n; i++)
		for (j = 0; j <= n; j++) {
			double x = -1.0 + 2.0 * j / n, z = 1.0 - 2.0 * i / n;
			double p[3] = { x, 0.12 * sin(3 * x) * cos(2 * z), z };
			double gx = 0.36 * cos(3 * x) * cos(2 * z), gz = -0.24 * sin(3 * x) * sin(2 * z);
			double len = sqrt(gx * gx + 1.0 + gz * gz);
			double nrm[3] = { -gx / len, 1.0 / len, -gz / len }, uv[2] = { (double)j / n, (double)i / n };

			obj_vertex(&w, p, uv, nrm);
		}
	for (i = 0; i < n; i++)
		for (j = 0; j < n; j++) {
			int q = 1 + i * (n + 1) + j;

			obj_tri(&w, q, q + 1, q + n + 2);
			obj_tri(&w, q, q + n + 2, q + n + 1);
		}
	obj_close(&w);
	return 0;
}

int main(int argc, char **argv)
{
	if (argc != 2) {
		fprintf(stderr, "usage: make_render_scenes DIR\n");
		return 2;
	}
	snprintf(dir, sizeof(dir), "%s", argv[1]);
	if (write_sphere() || write_hair() || write_cloth()) {
		fprintf(stderr, "make_render_scenes: cannot write the scenes into '%s'\n", dir);
		return 4;
	}
	return 0;
}
