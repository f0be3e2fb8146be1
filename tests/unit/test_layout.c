/*
 * test_layout.c - the UV layout check on maps and meshes whose answer is
 * known by construction.
 *
 * The mesh is a cube whose six faces are six UV islands at asymmetric
 * places (every cube edge is a seam); the map made for it paints each
 * texel with a function of the 3D point the texel lies on (smooth colour
 * plus value noise, so it is continuous across every seam) over a flat
 * background.  The map as given must fit best; the same map mirrored in
 * u, in v and in both must name that flip; a map painted the same way for
 * another placement of the islands, and plain noise, must fit nowhere.
 * The limits asserted are the default rules' (layout.min_fit 0.2 and
 * layout.flip_margin 0.1, rules/default.rules): a map the defaults would
 * misjudge fails here.  Also the seams found on small meshes, the fit's
 * median and symmetry rules on hand-made numbers, the bake term against
 * the map itself, a flat map, and check_map() end to end (findings, and a
 * tiling material left unmeasured).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "check/checks.h"
#include "check/measure.h"
#include "core/sampling.h"
#include "io/color.h"
#include "io/image_io.h"
#include "io/rules.h"
#include "scene/uv_raster.h"
#include "scene/uv_seams.h"
#include "presets.h"
#include "scratch.h"
#include "check_fixture.h"
#include "test.h"

/* the default rules' limits (rules/default.rules, [rule maps]) */
#define MIN_FIT 0.2
#define FLIP_MARGIN 0.1
#define G 256

/* ---- a cube with six islands --------------------------------------------- */

struct island { double u, v, size; };

/* Two placements of the six faces: asymmetric in u, in v and under a half turn. */
static const struct island layout_a[6] = {
	{ 0.05, 0.60, 0.30 }, { 0.45, 0.62, 0.25 }, { 0.10, 0.10, 0.35 },
	{ 0.55, 0.15, 0.20 }, { 0.78, 0.40, 0.18 }, { 0.50, 0.40, 0.20 },
};
static const struct island layout_b[6] = {
	{ 0.62, 0.05, 0.30 }, { 0.08, 0.70, 0.22 }, { 0.40, 0.45, 0.30 },
	{ 0.05, 0.35, 0.25 }, { 0.75, 0.70, 0.20 }, { 0.40, 0.10, 0.25 },
};

/* Cube corner i at (+-1, +-1, +-1); faces as corner quads in counter-clockwise order seen from outside. */
static const int cube_faces[6][4] = {
	{ 1, 3, 7, 5 }, { 0, 4, 6, 2 }, { 2, 6, 7, 3 }, { 0, 1, 5, 4 }, { 4, 5, 7, 6 }, { 0, 2, 3, 1 },
};

static struct mesh cube(const struct island *isl)
{
	static const float quad_uv[4][2] = { { 0, 0 }, { 1, 0 }, { 1, 1 }, { 0, 1 } };
	static const int split[2][3] = { { 0, 1, 2 }, { 0, 2, 3 } };
	struct mesh m;
	int f, t, k, i;

	memset(&m, 0, sizeof(m));
	m.nverts = 8;
	m.ntris = 12;
	m.positions = malloc(24 * sizeof(float));
	m.tri_verts = malloc(36 * sizeof(uint32_t));
	m.corner_uvs = malloc(72 * sizeof(float));
	m.tri_material = calloc(12, sizeof(int32_t));
	for (i = 0; i < 8; i++) {
		m.positions[3 * i] = i & 1 ? 1.0f : -1.0f;
		m.positions[3 * i + 1] = i & 2 ? 1.0f : -1.0f;
		m.positions[3 * i + 2] = i & 4 ? 1.0f : -1.0f;
	}
	for (f = 0; f < 6; f++)
		for (t = 0; t < 2; t++)
			for (k = 0; k < 3; k++) {
				int c = split[t][k], tri = 2 * f + t;

				m.tri_verts[3 * tri + k] = (uint32_t)cube_faces[f][c];
				m.corner_uvs[6 * tri + 2 * k] = (float)(isl[f].u + isl[f].size * quad_uv[c][0]);
				m.corner_uvs[6 * tri + 2 * k + 1] = (float)(isl[f].v + isl[f].size * quad_uv[c][1]);
			}
	return m;
}

/* Value noise on the integer lattice, trilinear: continuous, so continuous across seams. */
static double lattice(int x, int y, int z, int k)
{
	uint32_t h = hash_combine(hash_combine(hash_combine((uint32_t)k, (uint32_t)x), (uint32_t)y), (uint32_t)z);

	return (h >> 8) / 16777216.0;
}

static double value_noise(double x, double y, double z, int k)
{
	int x0 = (int)floor(x), y0 = (int)floor(y), z0 = (int)floor(z), i;
	double fx = x - x0, fy = y - y0, fz = z - z0, s = 0.0;

	for (i = 0; i < 8; i++) {
		double w = (i & 1 ? fx : 1 - fx) * (i & 2 ? fy : 1 - fy) * (i & 4 ? fz : 1 - fz);

		s += w * lattice(x0 + (i & 1), y0 + ((i >> 1) & 1), z0 + ((i >> 2) & 1), k);
	}
	return s;
}

/* The colour painted on surface point p: smooth colour and 1/8-unit noise. */
static void paint(const float *p, float *rgb)
{
	int k;

	for (k = 0; k < 3; k++)
		rgb[k] = (float)(0.45 + 0.25 * sin(1.3 * p[k] + 0.9 * p[(k + 1) % 3] + k) +
				 0.25 * (value_noise(8.0 * p[0], 8.0 * p[1], 8.0 * p[2], k) - 0.5));
}

/* A g x g RGB map painted for mesh m's UVs, background (0.1, 0.1, 0.12) elsewhere. */
static float *painted_map(const struct mesh *m, int g)
{
	struct uv_raster_options opt = { g, g, 1, NULL };
	struct uv_raster r;
	struct error err = ERROR_INIT;
	float *map = malloc((size_t)g * g * 3 * sizeof(float));
	size_t i;

	CHECK_OK(uv_raster_build(m, &opt, &r, &err), &err);
	for (i = 0; i < (size_t)g * g; i++) {
		const struct uv_sample *s = &r.samples[i];
		float p[3];
		int k;

		if (s->tri == UV_NO_TRI) {
			map[3 * i] = map[3 * i + 1] = 0.1f;
			map[3 * i + 2] = 0.12f;
			continue;
		}
		for (k = 0; k < 3; k++) {
			const uint32_t *v = m->tri_verts + 3 * (size_t)s->tri;

			p[k] = (1 - s->b1 - s->b2) * m->positions[3 * v[0] + k] + s->b1 * m->positions[3 * v[1] + k] +
			       s->b2 * m->positions[3 * v[2] + k];
		}
		paint(p, map + 3 * i);
	}
	uv_raster_release(&r);
	return map;
}

/* The map mirrored by flip (enum layout_flip), in place. */
static void mirror(float *map, int g, int c, int flip)
{
	float *copy = malloc((size_t)g * g * c * sizeof(float));
	int x, y;

	memcpy(copy, map, (size_t)g * g * c * sizeof(float));
	for (y = 0; y < g; y++)
		for (x = 0; x < g; x++) {
			int xx = flip & LAYOUT_FLIP_U ? g - 1 - x : x, yy = flip & LAYOUT_FLIP_V ? g - 1 - y : y;

			memcpy(map + ((size_t)y * g + x) * c, copy + ((size_t)yy * g + xx) * c, c * sizeof(float));
		}
	free(copy);
}

/* measure_layout_grid + measure_layout_fit of map (c channels) on mesh m's layout at G. */
static void measure(const struct mesh *m, const float *map, int c, const float *bake, struct layout_result *out,
		    struct layout_grid_result *grid)
{
	struct uv_raster_options opt = { G, G, 1, NULL };
	struct uv_raster r;
	struct uv_seam *seams;
	struct layout_input in;
	struct layout_grid_result local;
	struct error err = ERROR_INIT;
	uint8_t *cov = malloc(G * G);
	float *xy;
	size_t nseams, npairs;

	if (!grid)
		grid = &local;
	CHECK_OK(uv_raster_build(m, &opt, &r, &err), &err);
	CHECK_OK(uv_raster_coverage(&r, cov), &err);
	CHECK_OK(uv_seams_find(m, NULL, &seams, &nseams, &err), &err);
	CHECK_OK(uv_seam_samples(seams, nseams, G, G, 1.0f, &xy, &npairs, &err), &err);
	memset(&in, 0, sizeof(in));
	in.map = map;
	in.w = in.h = G;
	in.channels = c;
	in.coverage = cov;
	in.seam_xy = xy;
	in.nseam_pairs = npairs;
	in.bake = bake;
	CHECK_OK(measure_layout_grid(&in, grid, &err), &err);
	measure_layout_fit(grid, 1, layout_symmetry(cov, G, G), out);
	uv_raster_release(&r);
	free(cov);
	free(seams);
	free(xy);
}

static double best_other(const struct layout_result *r, int except)
{
	double b = -INFINITY;
	int f;

	for (f = 0; f < LAYOUT_NREADINGS; f++)
		if (f != except && r->fit[f] > b)
			b = r->fit[f];
	return b;
}

/* ---- seams ------------------------------------------------------------------ */

/* Two triangles sharing vertices 1-2 (3D); their UVs meet or not. */
static struct mesh two_triangles(int seam)
{
	static const float pos[12] = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0 };
	static const uint32_t tv[6] = { 0, 1, 2, 2, 1, 3 };
	struct mesh m;
	float uv[12] = { 0.1f, 0.1f, 0.3f, 0.1f, 0.1f, 0.3f, 0.1f, 0.3f, 0.3f, 0.1f, 0.3f, 0.3f };

	if (seam) {
		/* the second triangle moved to u + 0.5: corners 2 and 1 now differ */
		int i;

		for (i = 6; i < 12; i += 2)
			uv[i] += 0.5f;
	}
	memset(&m, 0, sizeof(m));
	m.nverts = 4;
	m.ntris = 2;
	m.positions = malloc(sizeof(pos));
	m.tri_verts = malloc(sizeof(tv));
	m.corner_uvs = malloc(sizeof(uv));
	memcpy(m.positions, pos, sizeof(pos));
	memcpy(m.tri_verts, tv, sizeof(tv));
	memcpy(m.corner_uvs, uv, sizeof(uv));
	return m;
}

static void test_seams_found(void)
{
	struct mesh m = two_triangles(0), s = two_triangles(1), c = cube(layout_a);
	struct uv_seam *seams;
	struct error err = ERROR_INIT;
	uint8_t only_first[2] = { 1, 0 };
	size_t n;

	CHECK_OK(uv_seams_find(&m, NULL, &seams, &n, &err), &err);
	CHECK(n == 0);
	free(seams);
	CHECK_OK(uv_seams_find(&s, NULL, &seams, &n, &err), &err);
	CHECK(n == 1);
	if (n == 1) {
		/* end 0 is vertex 1 (the lower index) on both sides: (0.3, 0.1) and (0.8, 0.1) */
		CHECK_NEAR(seams[0].uv[0][0][0], 0.3, 1e-6);
		CHECK_NEAR(seams[0].uv[1][0][0], 0.8, 1e-6);
		CHECK_NEAR(seams[0].uv[0][1][1], 0.3, 1e-6);
		CHECK_NEAR(seams[0].uv[1][1][1], 0.3, 1e-6);
		CHECK(seams[0].tri[0] == 0 && seams[0].tri[1] == 1);
	}
	free(seams);
	/* a seam needs both of its triangles selected */
	CHECK_OK(uv_seams_find(&s, only_first, &seams, &n, &err), &err);
	CHECK(n == 0);
	free(seams);
	/* every one of the cube's 12 edges joins two islands */
	CHECK_OK(uv_seams_find(&c, NULL, &seams, &n, &err), &err);
	CHECK(n == 12);
	free(seams);
	mesh_release(&m);
	mesh_release(&s);
	mesh_release(&c);
}

static void test_seam_samples(void)
{
	struct mesh s = two_triangles(1);
	struct uv_seam *seams;
	struct error err = ERROR_INIT;
	float *xy;
	size_t n, np, i;

	CHECK_OK(uv_seams_find(&s, NULL, &seams, &n, &err), &err);
	/* at 100 texels the edge is 0.2 * sqrt(2) * 100 = 28.3 texels long: 29 pairs */
	CHECK_OK(uv_seam_samples(seams, n, 100, 100, 1.0f, &xy, &np, &err), &err);
	CHECK(np == 29);
	for (i = 0; i < np; i++) {
		/*
		 * In texels (row = (1 - v) * 100) side 0's edge runs from (30, 90)
		 * to (10, 70), on the line x - y = -60, its apex (10, 90) at
		 * x - y = -80: one texel inside is x - y = -60 - sqrt(2).  Side 1's
		 * edge is the same 50 texels to the right (x - y = -10), its apex
		 * (80, 70) on the other side: x - y = -10 + sqrt(2).
		 */
		CHECK_NEAR(xy[4 * i] - xy[4 * i + 1], -60.0 - sqrt(2.0), 1e-3);
		CHECK_NEAR(xy[4 * i + 2] - xy[4 * i + 3], -10.0 + sqrt(2.0), 1e-3);
		/* matching fractions of the edge: 50 texels apart, plus both insets */
		CHECK_NEAR(xy[4 * i + 2] - xy[4 * i], 50.0 + sqrt(2.0), 1e-3);
	}
	free(xy);
	/* an inset deeper than a third of the apex's distance (20 / sqrt(2) = 14.1) stops there */
	CHECK_OK(uv_seam_samples(seams, n, 100, 100, 10.0f, &xy, &np, &err), &err);
	CHECK_NEAR(xy[0] - xy[1], -60.0 - 20.0 / 3.0, 1e-3);
	free(xy);
	free(seams);
	mesh_release(&s);
}

/* ---- the measure ------------------------------------------------------------ */

static void test_map_as_given_fits(void)
{
	struct mesh m = cube(layout_a);
	float *map = painted_map(&m, G);
	struct layout_result r;

	measure(&m, map, 3, NULL, &r, NULL);
	printf("  as given: fit %.3f, best other %.3f (islands %.3f borders %.3f seams %.3f)\n", r.fit[0],
	       best_other(&r, 0), r.excess[0][LAYOUT_ISLANDS], r.excess[0][LAYOUT_BORDERS],
	       r.excess[0][LAYOUT_SEAMS]);
	CHECK(r.best == LAYOUT_AS_GIVEN);
	CHECK(r.fit[0] >= MIN_FIT);
	CHECK(r.fit[0] - best_other(&r, 0) >= FLIP_MARGIN);
	CHECK(r.symmetric == 0);
	/* no bake given: that term is not measured; the three others are */
	CHECK(isnan(r.excess[0][LAYOUT_BAKE]));
	/*
	 * each term alone tells it: a flat background, a step at every island
	 * border and seams continuous by construction put every term at least
	 * half of its full scale (1) above chance
	 */
	CHECK(r.excess[0][LAYOUT_ISLANDS] >= 0.5);
	CHECK(r.excess[0][LAYOUT_BORDERS] >= 0.5);
	CHECK(r.excess[0][LAYOUT_SEAMS] >= 0.5);
	free(map);
	mesh_release(&m);
}

static void test_each_flip_named(void)
{
	struct mesh m = cube(layout_a);
	int flip;

	for (flip = LAYOUT_FLIP_U; flip <= LAYOUT_FLIP_UV; flip++) {
		float *map = painted_map(&m, G);
		struct layout_result r;

		mirror(map, G, 3, flip);
		measure(&m, map, 3, NULL, &r, NULL);
		printf("  flipped %d: best %d, fit %.3f vs %.3f as given\n", flip, (int)r.best, r.fit[r.best], r.fit[0]);
		CHECK(r.best == (enum layout_flip)flip);
		CHECK(r.fit[flip] >= MIN_FIT);
		CHECK(r.fit[flip] - r.fit[LAYOUT_AS_GIVEN] >= FLIP_MARGIN);
		free(map);
	}
	mesh_release(&m);
}

static void test_other_maps_fit_nowhere(void)
{
	struct mesh a = cube(layout_a), b = cube(layout_b);
	float *other = painted_map(&b, G), *noise = malloc((size_t)G * G * 3 * sizeof(float));
	struct layout_result r;
	size_t i;

	/* the same cube painted for other islands */
	measure(&a, other, 3, NULL, &r, NULL);
	printf("  another layout's map: best fit %.3f\n", r.fit[r.best]);
	CHECK(r.fit[r.best] < MIN_FIT);
	/* noise at 1/8 of the map (a texture made for nothing) */
	for (i = 0; i < (size_t)G * G; i++) {
		int k;

		for (k = 0; k < 3; k++)
			noise[3 * i + k] = (float)value_noise((i % G) / 8.0, (i / G) / 8.0, 0.5, k);
	}
	measure(&a, noise, 3, NULL, &r, NULL);
	printf("  noise: best fit %.3f\n", r.fit[r.best]);
	CHECK(r.fit[r.best] < MIN_FIT);
	free(other);
	free(noise);
	mesh_release(&a);
	mesh_release(&b);
}

/* The bake term: a "bake" equal to the map's own values correlates 1 as given, far less flipped. */
static void test_bake_term(void)
{
	struct mesh m = cube(layout_a);
	float *map = painted_map(&m, G), *grey = malloc((size_t)G * G * sizeof(float));
	struct layout_result r;
	struct layout_grid_result grid;
	size_t i;

	for (i = 0; i < (size_t)G * G; i++)
		grey[i] = map[3 * i + 1];
	measure(&m, grey, 1, grey, &r, &grid);
	/* identical ranks: Pearson's r is 1 up to float rounding of the sums (65536 texels: 1e-6) */
	CHECK_NEAR(grid.term[LAYOUT_AS_GIVEN][LAYOUT_BAKE], 1.0, 1e-6);
	for (i = 1; i < LAYOUT_NREADINGS; i++)
		CHECK(grid.term[i][LAYOUT_BAKE] < 0.5);
	CHECK(r.best == LAYOUT_AS_GIVEN);
	free(map);
	free(grey);
	mesh_release(&m);
}

static void test_flat_map_not_measured(void)
{
	struct mesh m = cube(layout_a);
	float *map = malloc((size_t)G * G * sizeof(float));
	struct layout_grid_result grid;
	struct layout_result r;
	size_t i;

	/* 95% at one value (within 2/255), a few texels of something else */
	for (i = 0; i < (size_t)G * G; i++)
		map[i] = i % 20 == 0 ? 0.9f : 0.2f + (i % 3) * (1.0f / 255.0f);
	measure(&m, map, 1, NULL, &r, &grid);
	CHECK(grid.uniform == 1);
	CHECK(isnan(r.fit[0]) && isnan(r.fit[3]));
	free(map);
	mesh_release(&m);
}

/* measure_layout_fit on hand-made numbers: averaged over grids, then the median over terms. */
static void test_fit_rules(void)
{
	struct layout_grid_result g[2];
	struct layout_result r;
	int f, t;

	memset(g, 0, sizeof(g));
	for (f = 0; f < LAYOUT_NREADINGS; f++)
		for (t = 0; t < LAYOUT_NTERMS; t++)
			g[0].term[f][t] = g[1].term[f][t] = NAN;
	/* chance: islands 0, borders 0.1, seams 0.2 on both grids (bake unmeasured) */
	for (f = 0; f < 2; f++) {
		g[f].chance[LAYOUT_BORDERS] = 0.1;
		g[f].chance[LAYOUT_SEAMS] = 0.2;
		g[f].chance[LAYOUT_BAKE] = NAN;
	}
	/* reading u: islands 0.9 over chance, borders and seams at chance: the median is 0 */
	for (f = 0; f < 2; f++) {
		g[f].term[LAYOUT_FLIP_U][LAYOUT_ISLANDS] = 0.9;
		g[f].term[LAYOUT_FLIP_U][LAYOUT_BORDERS] = 0.1;
		g[f].term[LAYOUT_FLIP_U][LAYOUT_SEAMS] = 0.2;
	}
	/* reading v: every term 0.3 over chance on grid 0 and 0.5 on grid 1: 0.4 */
	for (f = 0; f < 2; f++) {
		g[f].term[LAYOUT_FLIP_V][LAYOUT_ISLANDS] = 0.3 + 0.2 * f;
		g[f].term[LAYOUT_FLIP_V][LAYOUT_BORDERS] = 0.4 + 0.2 * f;
		g[f].term[LAYOUT_FLIP_V][LAYOUT_SEAMS] = 0.5 + 0.2 * f;
	}
	measure_layout_fit(g, 2, 0, &r);
	CHECK_NEAR(r.excess[1][LAYOUT_ISLANDS], 0.9, 1e-12);
	CHECK_NEAR(r.fit[1], 0.0, 1e-12);
	CHECK_NEAR(r.fit[2], 0.4, 1e-12);
	CHECK(isnan(r.fit[0]) && isnan(r.fit[3]));
	CHECK(r.best == LAYOUT_FLIP_V);
	/* symmetric in u: as given shares u's fit, u-and-v shares v's; v (fewer flips) is named */
	measure_layout_fit(g, 2, 1u << LAYOUT_FLIP_U, &r);
	CHECK_NEAR(r.fit[0], 0.0, 1e-12);
	CHECK_NEAR(r.fit[3], 0.4, 1e-12);
	CHECK(r.best == LAYOUT_FLIP_V);
}

static void test_symmetry(void)
{
	uint8_t m[16 * 16];
	int x, y;

	/* a band across the middle rows, left to right: symmetric in u, in v and under a half turn */
	for (y = 0; y < 16; y++)
		for (x = 0; x < 16; x++)
			m[y * 16 + x] = y >= 4 && y < 12;
	CHECK(layout_symmetry(m, 16, 16) == ((1u << 1) | (1u << 2) | (1u << 3)));
	/* moved up: symmetric in u only */
	for (y = 0; y < 16; y++)
		for (x = 0; x < 16; x++)
			m[y * 16 + x] = y < 6;
	CHECK(layout_symmetry(m, 16, 16) == (1u << 1));
}

/* ---- check_map end to end ---------------------------------------------------- */

static struct color_config *cfg;

static const char layout_rules[] =
	"[rule maps]\nmatch = *.png\n"
	"layout.min_fit = 0.2\nlayout.flip_margin = 0.1\n"
	"layout.severity = warning\nlayout.flip.severity = error\n";

/* Writes map (G x G RGB) as scratch/name, then checks it as a diffuse map of mesh m. */
static void check_file(const struct mesh *m, const float *map, const char *name, float tile,
		       struct check_file *out)
{
	struct image img = { G, G, 3, (float *)map };
	struct image_write_options wopt;
	struct rules rules;
	struct rule_values v;
	struct check_input in;
	struct error err = ERROR_INIT;
	char path[512];

	memset(&wopt, 0, sizeof(wopt));
	wopt.type = PIXEL_U8;
	snprintf(path, sizeof(path), "%s/%s", scratch, name);
	CHECK_OK(image_write(path, &img, &wopt, &err), &err);
	CHECK_OK(rules_load(scratch_file("layout.rules", layout_rules), &rules, &err), &err);
	memset(&in, 0, sizeof(in));
	memset(out, 0, sizeof(*out));
	in.nrules = rules_resolve(&rules, path, MAP_DIFFUSE, MATERIAL_ROLE_NONE, &v);
	in.path = in.display = path;
	in.role = MAP_DIFFUSE;
	in.material_role = MATERIAL_ROLE_NONE;
	in.rules = &v;
	in.color = cfg;
	in.channel = -1;
	in.mesh = m;
	in.threads = 1;
	in.uv_scale[0] = in.uv_scale[1] = tile;
	CHECK_OK(check_map(&in, out, &err), &err);
	rules_release(&rules);
}

static const struct finding *find(const struct check_file *f, const char *check)
{
	int i;

	for (i = 0; i < f->nfindings; i++)
		if (!strcmp(f->findings[i].check, check))
			return &f->findings[i];
	return NULL;
}

static void test_check_findings(void)
{
	struct mesh a = cube(layout_a), b = cube(layout_b);
	float *map = painted_map(&a, G), *other = painted_map(&b, G);
	struct check_file f;
	const struct finding *fd;

	check_file(&a, map, "given_col.png", 0.0f, &f);
	CHECK(f.m.has_layout && f.m.layout_best == LAYOUT_AS_GIVEN);
	CHECK(!find(&f, "layout.flip") && !find(&f, "layout.fit"));
	release_file(&f);

	mirror(map, G, 3, LAYOUT_FLIP_V);
	check_file(&a, map, "upside_down_col.png", 0.0f, &f);
	fd = find(&f, "layout.flip");
	CHECK(fd && fd->severity == SEV_ERROR && strstr(fd->message, "fits these UVs flipped in v") &&
	      strstr(fd->message, "flip the map upside down"));
	CHECK(f.m.layout_best == LAYOUT_FLIP_V);
	release_file(&f);

	check_file(&a, other, "other_col.png", 0.0f, &f);
	fd = find(&f, "layout.fit");
	CHECK(fd && fd->severity == SEV_WARNING && strstr(fd->message, "no reading of the map fits"));
	CHECK(!find(&f, "layout.flip"));
	release_file(&f);

	/* a material that repeats the map 30 times is not compared, and says why */
	check_file(&a, other, "tiled_col.png", 30.0f, &f);
	fd = find(&f, "layout");
	CHECK(fd && fd->severity == SEV_INFO && strstr(fd->message, "not measured: the material repeats the map 30 x 30"));
	CHECK(!f.m.has_layout);
	release_file(&f);
	free(map);
	free(other);
	mesh_release(&a);
	mesh_release(&b);
}

static void setup(void)
{
	struct error err = ERROR_INIT;

	scratch_open("test_layout");
	/* the bundled config, wherever the binary runs from */
	presets_find("ocio/config.ocio");
	unsetenv("OCIO");
	cfg = color_config_load(NULL, &err);
	if (!cfg)
		fprintf(stderr, "color config: %s\n", err.msg);
}

static void test_setup(void) { setup(); CHECK(cfg != NULL); }
static void test_teardown(void) { color_config_free(cfg); scratch_close(); }

TEST_MAIN("layout",
	  T(test_setup),
	  T(test_seams_found),
	  T(test_seam_samples),
	  T(test_fit_rules),
	  T(test_symmetry),
	  T(test_map_as_given_fits),
	  T(test_each_flip_named),
	  T(test_other_maps_fit_nowhere),
	  T(test_bake_term),
	  T(test_flat_map_not_measured),
	  T(test_check_findings),
	  T(test_teardown))
