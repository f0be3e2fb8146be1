/*
 * make_samples.c - writes the sample meshes that `make demo` bakes.
 *
 *   make_samples OUTDIR
 *
 * sphere_on_plane.obj  a 4 x 4 ground plane and a sphere of radius 0.5 whose
 *                      centre is 0.75 above it (AO on the plane right below
 *                      the centre is 1 - (0.5 / 0.75)^2 = 0.556); materials
 *                      "ground" and "sphere", one UV island each
 * bust.obj             a closed bust (shoulders, neck, head with brow, eye
 *                      sockets, nose, lips, chin, ears) as one surface of
 *                      revolution, cylindrically unwrapped with its seam at
 *                      the back of the head; material "skin"
 * helmet.obj           a closed helmet shell with a crest; material "shell"
 *                      (outside and rim) and "lining" (inside) overlap in UV
 *                      space, as real assets with one texture per material
 *                      do: bake them one at a time with --material
 *
 * Every mesh is built from parametric surfaces: a grid of (s, t) around and
 * along the surface, where s wraps (positions shared, UVs duplicated: a
 * seam) and a row may collapse to a pole.  The closed meshes are watertight
 * because every row of the grid meets the next one and both ends are poles.
 * Triangles are wound counter-clockwise seen from outside and their UVs are
 * counter-clockwise too (no mirrored islands).
 *
 * Invariant: the output depends only on the constants in this file (no
 * clock, no random state), so two runs write identical bytes.
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "core/error.h"
#include "core/grow.h"
#include "core/fsutil.h"

#define PI 3.14159265358979323846
#define MAX_REGIONS 4	/* UV regions per surface */

/* -- mesh builder -------------------------------------------------------- */

struct corner {
	uint32_t pos, uv, normal;
};

struct builder {
	double *pos;		/* 3 per vertex */
	size_t npos, pos_cap;
	double *uv;		/* 2 per UV */
	size_t nuv, uv_cap;
	double *normal;		/* 3 per normal, area-weighted sums until written */
	size_t nnormal, normal_cap;
	struct corner *corners;	/* 3 per triangle */
	size_t corner_cap;
	int *tri_material;
	size_t ntris, tri_cap;
	int out_of_memory;	/* sticky: checked once before writing */
};

/* Appends one dim-vector (zeros when v is NULL) to a builder array; its index. */
static uint32_t builder_push(struct builder *b, double **arr, size_t *n, size_t *cap, int dim,
			     const double *v)
{
	if (array_grow((void **)arr, cap, (size_t)dim * (*n + 1), sizeof(double))) {
		b->out_of_memory = 1;
		return 0;
	}
	if (v)
		memcpy(*arr + (size_t)dim * *n, v, (size_t)dim * sizeof(double));
	else
		memset(*arr + (size_t)dim * *n, 0, (size_t)dim * sizeof(double));
	return (uint32_t)(*n)++;
}

static uint32_t builder_add_pos(struct builder *b, const double p[3])
{
	return builder_push(b, &b->pos, &b->npos, &b->pos_cap, 3, p);
}

static uint32_t builder_add_uv(struct builder *b, const double uv[2])
{
	return builder_push(b, &b->uv, &b->nuv, &b->uv_cap, 2, uv);
}

static uint32_t builder_add_normal(struct builder *b)
{
	return builder_push(b, &b->normal, &b->nnormal, &b->normal_cap, 3, NULL);
}

/* Adds a triangle and its area-weighted normal to its corners' normals. */
static void builder_add_tri(struct builder *b, int material, const struct corner c[3])
{
	const double *p0 = b->pos + 3 * c[0].pos;
	const double *p1 = b->pos + 3 * c[1].pos;
	const double *p2 = b->pos + 3 * c[2].pos;
	double e1[3], e2[3], n[3];
	int k, i;

	if (b->out_of_memory)
		return;
	if (array_grow((void **)&b->corners, &b->corner_cap, 3 * (b->ntris + 1), sizeof(*b->corners)) ||
	    array_grow((void **)&b->tri_material, &b->tri_cap, b->ntris + 1, sizeof(int))) {
		b->out_of_memory = 1;
		return;
	}
	memcpy(b->corners + 3 * b->ntris, c, 3 * sizeof(*c));
	b->tri_material[b->ntris++] = material;
	for (k = 0; k < 3; k++) {
		e1[k] = p1[k] - p0[k];
		e2[k] = p2[k] - p0[k];
	}
	n[0] = e1[1] * e2[2] - e1[2] * e2[1];
	n[1] = e1[2] * e2[0] - e1[0] * e2[2];
	n[2] = e1[0] * e2[1] - e1[1] * e2[0];
	for (i = 0; i < 3; i++)
		for (k = 0; k < 3; k++)
			b->normal[3 * c[i].normal + k] += n[k];
}

static void builder_release(struct builder *b)
{
	free(b->pos);
	free(b->uv);
	free(b->normal);
	free(b->corners);
	free(b->tri_material);
	memset(b, 0, sizeof(*b));
}

/* -- parametric surfaces ------------------------------------------------- */

/*
 * A grid of ns x nt quads.  Column i is at s = i / ns, row j is the
 * surface's own row j (the callbacks map it to a place on the surface).
 * Each quad row belongs to one region: its UV island and normal set, so
 * where two regions meet (the helmet's rim) corners get separate UVs and a
 * sharp normal.
 */
struct surface {
	int ns, nt;
	int wrap_s;		/* column ns is column 0 (a closed ring) */
	int uv_wraps;		/* ... and so are its UVs (no seam) */
	int pole_first, pole_last;	/* row 0 / row nt is a single point */
	void (*position)(const void *ctx, double s, int row, double p[3]);
	int (*region)(const void *ctx, int quad_row);
	void (*uv)(const void *ctx, int region, double s, int row, double uv[2]);
	const int *region_material;	/* material index of each region */
	const void *ctx;
};

/* Position index of grid point (i, j) given the first index of each row. */
static uint32_t grid_pos(const struct surface *sf, const uint32_t *row_start, int i, int j)
{
	if ((j == 0 && sf->pole_first) || (j == sf->nt && sf->pole_last))
		return row_start[j];
	if (sf->wrap_s && i == sf->ns)
		i = 0;
	return row_start[j] + (uint32_t)i;
}

/*
 * UVs of row j for a region: ns + 1 entries (ns at a pole, one per quad,
 * taken at the quad's middle so the pole's fan does not shear).
 */
static void grid_uv_row(struct builder *b, const struct surface *sf, int region, int j,
			uint32_t *out)
{
	int pole = (j == 0 && sf->pole_first) || (j == sf->nt && sf->pole_last);
	double uv[2];
	int i;

	for (i = 0; i <= sf->ns; i++) {
		if (pole && i == sf->ns)
			break;
		if (!pole && i == sf->ns && sf->uv_wraps) {
			out[i] = out[0];
			break;
		}
		sf->uv(sf->ctx, region, pole ? (i + 0.5) / sf->ns : (double)i / sf->ns, j, uv);
		out[i] = builder_add_uv(b, uv);
	}
}

/* Normal of position p in region r, one per (position, region). */
static uint32_t grid_normal(struct builder *b, uint32_t *slots, uint32_t base, uint32_t p, int r)
{
	uint32_t *slot = &slots[(size_t)(p - base) * MAX_REGIONS + (size_t)r];

	if (*slot == UINT32_MAX)
		*slot = builder_add_normal(b);
	return *slot;
}

static int surface_build(struct builder *b, const struct surface *sf, struct error *err)
{
	uint32_t *row_start = NULL, *uv_lo = NULL, *uv_hi = NULL, *slots = NULL, *swap;
	uint32_t base = (uint32_t)b->npos;
	int lo_region = -1, i, j, ret = -1;
	double p[3];

	row_start = malloc((size_t)(sf->nt + 1) * sizeof(*row_start));
	uv_lo = malloc((size_t)(sf->ns + 1) * sizeof(*uv_lo));
	uv_hi = malloc((size_t)(sf->ns + 1) * sizeof(*uv_hi));
	if (!row_start || !uv_lo || !uv_hi)
		goto cleanup;
	for (j = 0; j <= sf->nt; j++) {
		int pole = (j == 0 && sf->pole_first) || (j == sf->nt && sf->pole_last);
		int n = pole ? 1 : sf->wrap_s ? sf->ns : sf->ns + 1;

		row_start[j] = (uint32_t)b->npos;
		for (i = 0; i < n; i++) {
			sf->position(sf->ctx, (double)i / sf->ns, j, p);
			builder_add_pos(b, p);
		}
	}
	slots = malloc((b->npos - base) * MAX_REGIONS * sizeof(*slots));
	if (!slots || b->out_of_memory)
		goto cleanup;
	memset(slots, 0xff, (b->npos - base) * MAX_REGIONS * sizeof(*slots));

	for (j = 0; j < sf->nt; j++) {
		int r = sf->region(sf->ctx, j);
		int mat = sf->region_material[r];

		/* the row between two quad rows of one region shares its UVs */
		if (r != lo_region)
			grid_uv_row(b, sf, r, j, uv_lo);
		grid_uv_row(b, sf, r, j + 1, uv_hi);
		for (i = 0; i < sf->ns; i++) {
			struct corner a, bb, c, d, tri[3];

			a.pos = grid_pos(sf, row_start, i, j);
			bb.pos = grid_pos(sf, row_start, i + 1, j);
			c.pos = grid_pos(sf, row_start, i + 1, j + 1);
			d.pos = grid_pos(sf, row_start, i, j + 1);
			a.uv = uv_lo[i];
			bb.uv = uv_lo[(j == 0 && sf->pole_first) ? i : i + 1];
			c.uv = uv_hi[(j + 1 == sf->nt && sf->pole_last) ? i : i + 1];
			d.uv = uv_hi[i];
			a.normal = grid_normal(b, slots, base, a.pos, r);
			bb.normal = grid_normal(b, slots, base, bb.pos, r);
			c.normal = grid_normal(b, slots, base, c.pos, r);
			d.normal = grid_normal(b, slots, base, d.pos, r);
			if (!(j == 0 && sf->pole_first)) {
				tri[0] = a, tri[1] = bb, tri[2] = c;
				builder_add_tri(b, mat, tri);
			}
			if (!(j + 1 == sf->nt && sf->pole_last)) {
				tri[0] = a, tri[1] = c, tri[2] = d;
				builder_add_tri(b, mat, tri);
			}
		}
		swap = uv_lo, uv_lo = uv_hi, uv_hi = swap;
		lo_region = r;
	}
	if (!b->out_of_memory)
		ret = 0;
cleanup:
	if (ret)
		error_set(err, ERR_NOMEM, "out of memory building a sample mesh");
	free(row_start);
	free(uv_lo);
	free(uv_hi);
	free(slots);
	return ret;
}

/* -- OBJ and MTL output -------------------------------------------------- */

struct material {
	const char *name;
	double kd[3];
};

static int write_mtl(const char *path, const struct material *mats, int nmats,
		     struct error *err)
{
	char tmp[4096];
	FILE *f = fs_open_atomic(path, tmp, sizeof(tmp), err);
	int i;

	if (!f)
		return -1;
	fprintf(f, "# written by lightable's samples/make_samples\n");
	for (i = 0; i < nmats; i++)
		fprintf(f, "\nnewmtl %s\nKd %.3f %.3f %.3f\nKs 0 0 0\nillum 1\n",
			mats[i].name, mats[i].kd[0], mats[i].kd[1], mats[i].kd[2]);
	return fs_commit_file(f, tmp, path, err);
}

static int write_obj(const char *path, const char *mtl_name, const char *comment,
		     const struct builder *b, const struct material *mats, int nmats,
		     struct error *err)
{
	char tmp[4096];
	FILE *f = fs_open_atomic(path, tmp, sizeof(tmp), err);
	size_t i;
	int m;

	if (!f)
		return -1;
	fprintf(f, "# %s\n# written by lightable's samples/make_samples: %zu vertices, %zu triangles\n",
		comment, b->npos, b->ntris);
	fprintf(f, "mtllib %s\n", mtl_name);
	for (i = 0; i < b->npos; i++)
		fprintf(f, "v %.6f %.6f %.6f\n", b->pos[3 * i], b->pos[3 * i + 1], b->pos[3 * i + 2]);
	for (i = 0; i < b->nuv; i++)
		fprintf(f, "vt %.6f %.6f\n", b->uv[2 * i], b->uv[2 * i + 1]);
	for (i = 0; i < b->nnormal; i++) {
		const double *n = b->normal + 3 * i;
		double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);

		if (len > 0)
			fprintf(f, "vn %.5f %.5f %.5f\n", n[0] / len, n[1] / len, n[2] / len);
		else
			fprintf(f, "vn 0 1 0\n");
	}
	for (m = 0; m < nmats; m++) {
		fprintf(f, "usemtl %s\n", mats[m].name);
		for (i = 0; i < b->ntris; i++) {
			const struct corner *c = b->corners + 3 * i;

			if (b->tri_material[i] != m)
				continue;
			/* OBJ indices count from 1 */
			fprintf(f, "f %u/%u/%u %u/%u/%u %u/%u/%u\n",
				c[0].pos + 1, c[0].uv + 1, c[0].normal + 1,
				c[1].pos + 1, c[1].uv + 1, c[1].normal + 1,
				c[2].pos + 1, c[2].uv + 1, c[2].normal + 1);
		}
	}
	return fs_commit_file(f, tmp, path, err);
}

/* Writes DIR/NAME.obj and DIR/NAME.mtl and says so on stdout. */
static int write_sample(const char *dir, const char *name, const char *comment,
			const struct builder *b, const struct material *mats, int nmats,
			struct error *err)
{
	char obj[4096], mtl[4096], mtl_name[256];

	snprintf(mtl_name, sizeof(mtl_name), "%s.mtl", name);
	if (snprintf(obj, sizeof(obj), "%s/%s.obj", dir, name) >= (int)sizeof(obj) ||
	    snprintf(mtl, sizeof(mtl), "%s/%s", dir, mtl_name) >= (int)sizeof(mtl))
		return error_set(err, ERR_INVALID, "output directory '%s' is too long", dir);
	if (write_mtl(mtl, mats, nmats, err) ||
	    write_obj(obj, mtl_name, comment, b, mats, nmats, err))
		return -1;
	printf("wrote '%s': %zu triangles, %d material%s\n", obj, b->ntris, nmats,
	       nmats == 1 ? "" : "s");
	return 0;
}

/* -- small maths ----------------------------------------------------------- */

static double smoothstep(double e0, double e1, double x)
{
	double t = (x - e0) / (e1 - e0);

	t = t < 0 ? 0 : t > 1 ? 1 : t;
	return t * t * (3 - 2 * t);
}

static double lerp(double a, double b, double t)
{
	return a + (b - a) * t;
}

/* Wraps an angle difference into [-pi, pi]. */
static double angle_diff(double a, double b)
{
	double d = fmod(a - b, 2 * PI);

	if (d > PI)
		d -= 2 * PI;
	if (d < -PI)
		d += 2 * PI;
	return d;
}

static int one_region(const void *ctx, int quad_row)
{
	(void)ctx;
	(void)quad_row;
	return 0;
}

/* -- sphere on plane ------------------------------------------------------- */

#define GROUND_HALF 2.0		/* the plane spans [-2, 2] in x and z */
#define SPHERE_RADIUS 0.5
#define SPHERE_HEIGHT 0.75	/* centre above the plane */

struct grid_ctx {
	int nt;
	double u0, v0, u1, v1;	/* the island's rectangle in UV space */
};

static void ground_position(const void *ctx, double s, int row, double p[3])
{
	const struct grid_ctx *g = ctx;
	double t = (double)row / g->nt;

	/* z falls as t rises, so the grid winds counter-clockwise seen from +y */
	p[0] = lerp(-GROUND_HALF, GROUND_HALF, s);
	p[1] = 0;
	p[2] = lerp(GROUND_HALF, -GROUND_HALF, t);
}

static void rect_uv(const void *ctx, int region, double s, int row, double uv[2])
{
	const struct grid_ctx *g = ctx;

	(void)region;
	uv[0] = lerp(g->u0, g->u1, s);
	uv[1] = lerp(g->v0, g->v1, (double)row / g->nt);
}

static void sphere_position(const void *ctx, double s, int row, double p[3])
{
	const struct grid_ctx *g = ctx;
	double phi = PI * (1.0 - (double)row / g->nt);	/* polar angle from +y */
	double theta = 2 * PI * s;

	/* z = -sin: counter-clockwise seen from outside with t going up */
	p[0] = SPHERE_RADIUS * sin(phi) * cos(theta);
	p[1] = SPHERE_HEIGHT + SPHERE_RADIUS * cos(phi);
	p[2] = -SPHERE_RADIUS * sin(phi) * sin(theta);
}

static int make_sphere_on_plane(const char *dir, struct error *err)
{
	static const struct material mats[] = {
		{ "ground", { 0.5, 0.5, 0.5 } },
		{ "sphere", { 0.7, 0.3, 0.2 } },
	};
	static const int ground_material[] = { 0 }, sphere_material[] = { 1 };
	/* ground below, the sphere's equirectangular island (2:1) above */
	struct grid_ctx ground = { 48, 0.27, 0.02, 0.73, 0.48 };
	struct grid_ctx sphere = { 32, 0.02, 0.52, 0.98, 0.98 };
	struct surface sf_ground = { 48, 48, 0, 0, 0, 0, ground_position, one_region, rect_uv,
				     ground_material, &ground };
	struct surface sf_sphere = { 64, 32, 1, 0, 1, 1, sphere_position, one_region, rect_uv,
				     sphere_material, &sphere };
	struct builder b = { 0 };
	int ret;

	ret = surface_build(&b, &sf_ground, err) || surface_build(&b, &sf_sphere, err) ||
	      write_sample(dir, "sphere_on_plane",
			   "a sphere of radius 0.5 centred 0.75 above a 4 x 4 plane; "
			   "AO right below it is 1 - (0.5/0.75)^2 = 0.556",
			   &b, mats, 2, err) ? -1 : 0;
	builder_release(&b);
	return ret;
}

/* -- bust ------------------------------------------------------------------ */

/*
 * The bust's meridian, bottom centre to crown, as (radius, height); Chaikin
 * corner cutting rounds it.  The jaw juts out over the neck and the
 * shoulders slope into it: the concavities where AO shows.
 */
static const double bust_meridian[][2] = {
	{ 0.00, 0.00 }, { 0.45, 0.00 }, { 0.88, 0.00 }, { 0.92, 0.08 }, { 0.95, 0.30 },
	{ 0.92, 0.55 }, { 0.78, 0.68 }, { 0.45, 0.76 }, { 0.22, 0.82 }, { 0.19, 0.95 },
	{ 0.20, 1.04 }, { 0.30, 1.08 }, { 0.35, 1.16 }, { 0.38, 1.32 }, { 0.40, 1.50 },
	{ 0.36, 1.66 }, { 0.26, 1.78 }, { 0.12, 1.83 }, { 0.00, 1.84 },
};
#define BUST_NCTRL (int)(sizeof(bust_meridian) / sizeof(bust_meridian[0]))
#define CHAIKIN_STEPS 5
#define PROFILE_MAX 1024	/* >= 2 + 2^CHAIKIN_STEPS * (BUST_NCTRL - 1) */

/* Face features: Gaussian bumps on the radius, relative to the front. */
struct bump {
	double dtheta, y;		/* radians from the front, height */
	double sigma_theta, sigma_y;
	double height;			/* scene units, < 0 for a hollow */
};

static const struct bump bust_bumps[] = {
	{ 0.00, 1.49, 0.42, 0.030, 0.030 },	/* brow ridge */
	{ -0.36, 1.43, 0.15, 0.045, -0.075 },	/* eye sockets */
	{ 0.36, 1.43, 0.15, 0.045, -0.075 },
	{ -0.36, 1.43, 0.08, 0.025, 0.025 },	/* eyeballs */
	{ 0.36, 1.43, 0.08, 0.025, 0.025 },
	{ 0.00, 1.38, 0.09, 0.070, 0.045 },	/* nose bridge */
	{ 0.00, 1.30, 0.10, 0.040, 0.090 },	/* nose tip */
	{ -0.13, 1.28, 0.07, 0.025, 0.030 },	/* nostril wings */
	{ 0.13, 1.28, 0.07, 0.025, 0.030 },
	{ -0.55, 1.31, 0.25, 0.070, 0.020 },	/* cheekbones */
	{ 0.55, 1.31, 0.25, 0.070, 0.020 },
	{ 0.00, 1.21, 0.24, 0.020, 0.022 },	/* lips */
	{ 0.00, 1.185, 0.26, 0.008, -0.012 },	/* mouth line */
	{ 0.00, 1.10, 0.24, 0.040, 0.030 },	/* chin */
	{ -PI / 2, 1.38, 0.09, 0.075, 0.060 },	/* ears */
	{ PI / 2, 1.38, 0.09, 0.075, 0.060 },
};

struct bust_ctx {
	int nprof;
	double prof[PROFILE_MAX][2];	/* smoothed meridian (r, y) */
	double arc[PROFILE_MAX];	/* arc length up to each point */
	int nt;
	double *row_arc;		/* nt + 1: arc length of each row */
};

static void bust_profile(struct bust_ctx *c)
{
	static double tmp[PROFILE_MAX][2];
	int n = BUST_NCTRL, step, i, k;

	memcpy(c->prof, bust_meridian, sizeof(bust_meridian));
	for (step = 0; step < CHAIKIN_STEPS; step++) {
		int m = 0;

		/* Chaikin 1974 with the ends kept: the poles stay on the axis */
		tmp[m][0] = c->prof[0][0], tmp[m][1] = c->prof[0][1], m++;
		for (i = 0; i + 1 < n; i++)
			for (k = 0; k < 2; k++) {
				double w = k ? 0.75 : 0.25;

				tmp[m][0] = lerp(c->prof[i][0], c->prof[i + 1][0], w);
				tmp[m][1] = lerp(c->prof[i][1], c->prof[i + 1][1], w);
				m++;
			}
		tmp[m][0] = c->prof[n - 1][0], tmp[m][1] = c->prof[n - 1][1], m++;
		memcpy(c->prof, tmp, (size_t)m * sizeof(tmp[0]));
		n = m;
	}
	c->nprof = n;
	c->arc[0] = 0;
	for (i = 1; i < n; i++)
		c->arc[i] = c->arc[i - 1] + hypot(c->prof[i][0] - c->prof[i - 1][0],
						  c->prof[i][1] - c->prof[i - 1][1]);
}

/* The meridian at arc length a: radius and height. */
static void bust_meridian_at(const struct bust_ctx *c, double a, double *r, double *y)
{
	int lo = 0, hi = c->nprof - 1;
	double t;

	while (hi - lo > 1) {
		int mid = (lo + hi) / 2;

		if (c->arc[mid] <= a)
			lo = mid;
		else
			hi = mid;
	}
	t = (a - c->arc[lo]) / (c->arc[hi] - c->arc[lo]);
	t = t < 0 ? 0 : t > 1 ? 1 : t;
	*r = lerp(c->prof[lo][0], c->prof[hi][0], t);
	*y = lerp(c->prof[lo][1], c->prof[hi][1], t);
}

/* Rows sit closer on the face (3x) so its features get enough triangles. */
static double bust_row_density(double y)
{
	return 1 + 2 * smoothstep(0.95, 1.10, y) * (1 - smoothstep(1.60, 1.70, y));
}

static int bust_rows(struct bust_ctx *c, struct error *err)
{
	enum { FINE = 4096 };
	double total = c->arc[c->nprof - 1], cum[FINE + 1], r, y;
	int i, j;

	c->row_arc = malloc((size_t)(c->nt + 1) * sizeof(double));
	if (!c->row_arc)
		return error_set(err, ERR_NOMEM, "out of memory building a sample mesh");
	/* integrate the density along the meridian, then invert it */
	cum[0] = 0;
	for (i = 1; i <= FINE; i++) {
		bust_meridian_at(c, total * (i - 0.5) / FINE, &r, &y);
		cum[i] = cum[i - 1] + bust_row_density(y);
	}
	for (j = 0, i = 0; j <= c->nt; j++) {
		double target = cum[FINE] * j / c->nt;

		while (i < FINE && cum[i + 1] < target)
			i++;
		if (i >= FINE)
			c->row_arc[j] = total;
		else
			c->row_arc[j] = total * (i + (target - cum[i]) / (cum[i + 1] - cum[i])) / FINE;
	}
	c->row_arc[0] = 0;
	c->row_arc[c->nt] = total;
	return 0;
}

static double bust_displacement(double theta, double y)
{
	double front = 1.5 * PI, d = 0;
	size_t i;

	for (i = 0; i < sizeof(bust_bumps) / sizeof(bust_bumps[0]); i++) {
		const struct bump *bp = &bust_bumps[i];
		double dt = angle_diff(theta, front + bp->dtheta) / bp->sigma_theta;
		double dy = (y - bp->y) / bp->sigma_y;

		d += bp->height * exp(-0.5 * (dt * dt + dy * dy));
	}
	return d;
}

static void bust_position(const void *ctx, double s, int row, double p[3])
{
	const struct bust_ctx *c = ctx;
	/* theta = pi/2 is the back (-z): the seam at s = 0 hides there */
	double theta = PI / 2 + 2 * PI * s, r, y, sx, depth, head;

	bust_meridian_at(c, c->row_arc[row], &r, &y);
	/* features only away from the axis, so the poles stay single points */
	r += bust_displacement(theta, y) * smoothstep(0.02, 0.10, r);
	/*
	 * Cross-section: the torso's depth saturates smoothly at 0.5 (a soft
	 * minimum of r and 0.5, monotone in r, so the chest has no crease)
	 * while its width follows r; the head is deeper than wide.
	 */
	head = smoothstep(0.98, 1.12, y);
	sx = lerp(1.0, 0.90, head);
	depth = lerp(r / sqrt(sqrt(1 + pow(r / 0.5, 4))), 1.08 * r, head);
	p[0] = sx * r * cos(theta);
	p[1] = y;
	p[2] = -depth * sin(theta);
}

static void bust_uv(const void *ctx, int region, double s, int row, double uv[2])
{
	const struct bust_ctx *c = ctx;

	(void)region;
	/*
	 * Cylindrical unwrap: u around, v by row, so the face gets the rows'
	 * 3x density in texels too (faces need the detail: the talk's Secret #3).
	 */
	uv[0] = lerp(0.01, 0.99, s);
	uv[1] = lerp(0.01, 0.99, (double)row / c->nt);
}

static int make_bust(const char *dir, struct error *err)
{
	static const struct material mats[] = { { "skin", { 0.80, 0.62, 0.52 } } };
	static const int skin_material[] = { 0 };
	static struct bust_ctx ctx;
	struct surface sf = { 144, 144, 1, 0, 1, 1, bust_position, one_region, bust_uv,
			      skin_material, &ctx };
	struct builder b = { 0 };
	int ret;

	bust_profile(&ctx);
	ctx.nt = sf.nt;
	ret = bust_rows(&ctx, err) || surface_build(&b, &sf, err) ||
	      write_sample(dir, "bust", "a closed bust: shoulders, neck and a head with a face; "
			   "cylindrical UVs, seam at the back", &b, mats, 1, err) ? -1 : 0;
	free(ctx.row_arc);
	ctx.row_arc = NULL;
	builder_release(&b);
	return ret;
}

/* -- helmet ---------------------------------------------------------------- */

/*
 * One meridian from the crown outside, down to the rim, across it and back
 * up inside to the inner crown: rows [0, OUT) outside, [OUT, OUT + RIM) the
 * rim, the rest inside.  The shell reaches 100 degrees down from the crown.
 */
#define HELMET_OUT 40
#define HELMET_RIM 3
#define HELMET_IN 36
#define HELMET_ROWS (HELMET_OUT + HELMET_RIM + HELMET_IN)
#define HELMET_PHI_MAX (100.0 * PI / 180.0)
#define HELMET_R_OUT 1.0
#define HELMET_R_IN 0.9

enum { HELMET_OUTSIDE, HELMET_RIM_REGION, HELMET_INSIDE };

static void helmet_point(double radius, double phi, double theta, double crest, double p[3])
{
	double x = sin(phi) * cos(theta), z = sin(phi) * sin(theta);

	/* a crest from front to back over the crown, fading out above the rim */
	radius += crest * exp(-0.5 * (x / 0.12) * (x / 0.12)) *
		  (1 - smoothstep(60.0 * PI / 180.0, 90.0 * PI / 180.0, phi));
	p[0] = radius * x;
	p[1] = radius * cos(phi);
	p[2] = radius * z;
}

static void helmet_position(const void *ctx, double s, int row, double p[3])
{
	double theta = 2 * PI * s, out[3], in[3], t;

	(void)ctx;
	if (row <= HELMET_OUT) {
		helmet_point(HELMET_R_OUT, HELMET_PHI_MAX * row / HELMET_OUT, theta, 0.06, p);
	} else if (row < HELMET_OUT + HELMET_RIM) {
		t = (double)(row - HELMET_OUT) / HELMET_RIM;
		helmet_point(HELMET_R_OUT, HELMET_PHI_MAX, theta, 0.06, out);
		helmet_point(HELMET_R_IN, HELMET_PHI_MAX, theta, 0, in);
		p[0] = lerp(out[0], in[0], t);
		p[1] = lerp(out[1], in[1], t);
		p[2] = lerp(out[2], in[2], t);
	} else {
		t = (double)(HELMET_ROWS - row) / HELMET_IN;
		helmet_point(HELMET_R_IN, HELMET_PHI_MAX * t, theta, 0, p);
	}
}

static int helmet_region(const void *ctx, int quad_row)
{
	(void)ctx;
	if (quad_row < HELMET_OUT)
		return HELMET_OUTSIDE;
	if (quad_row < HELMET_OUT + HELMET_RIM)
		return HELMET_RIM_REGION;
	return HELMET_INSIDE;
}

/*
 * Azimuthal projections centred on (0.5, 0.5): the outside as a disk of
 * radius 0.42 seen from above, the rim as the ring 0.44..0.48 and the
 * lining as a disk of radius 0.47 seen from below, over the outside's.
 */
static void helmet_uv(const void *ctx, int region, double s, int row, double uv[2])
{
	double theta = 2 * PI * s, rho, flip;

	(void)ctx;
	switch (region) {
	case HELMET_OUTSIDE:
		rho = 0.42 * row / HELMET_OUT;
		flip = -1;
		break;
	case HELMET_RIM_REGION:
		rho = lerp(0.48, 0.44, (double)(row - HELMET_OUT) / HELMET_RIM);
		flip = 1;
		break;
	default:
		rho = 0.47 * (HELMET_ROWS - row) / HELMET_IN;
		flip = 1;
		break;
	}
	uv[0] = 0.5 + rho * cos(theta);
	uv[1] = 0.5 + flip * rho * sin(theta);
}

static int make_helmet(const char *dir, struct error *err)
{
	static const struct material mats[] = {
		{ "shell", { 0.30, 0.34, 0.40 } },
		{ "lining", { 0.45, 0.36, 0.28 } },
	};
	static const int region_material[] = { 0, 0, 1 };
	struct surface sf = { 160, HELMET_ROWS, 1, 1, 1, 1, helmet_position, helmet_region,
			      helmet_uv, region_material, NULL };
	struct builder b = { 0 };
	int ret;

	ret = surface_build(&b, &sf, err) ||
	      write_sample(dir, "helmet", "a closed helmet shell with a crest; materials 'shell' "
			   "and 'lining' overlap in UV space", &b, mats, 2, err) ? -1 : 0;
	builder_release(&b);
	return ret;
}

/* -------------------------------------------------------------------------- */

int main(int argc, char **argv)
{
	struct error err = ERROR_INIT;
	const char *dir;

	if (argc != 2 || argv[1][0] == '-') {
		fprintf(stderr, "usage: make_samples OUTDIR\n");
		return 2;
	}
	dir = argv[1];
	if (mkdir(dir, 0755) != 0 && errno != EEXIST) {
		fprintf(stderr, "make_samples: error: cannot create '%s': %s\n", dir, strerror(errno));
		return 4;
	}
	if (make_sphere_on_plane(dir, &err) || make_bust(dir, &err) || make_helmet(dir, &err)) {
		fprintf(stderr, "make_samples: error: %s\n", err.msg);
		return err.code == ERR_NOMEM ? 5 : 4;
	}
	return 0;
}
