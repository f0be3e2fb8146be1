/*
 * test_render.c - the renderer on scenes whose pictures are known in
 * closed form, and its hard cases.
 *
 *   white Lambert sphere, no AO map: beauty = E_sun max(N.L, 0) + E_ambient
 *     per pixel, N from the N AOV, itself the sphere's normal at P; the
 *     silhouette is the projected disc
 *   sphere over a plane, hard sun: a plane point is shadowed iff its ray
 *     towards the sun passes within r of the centre
 *   a card cut out by its diffuse alpha: the plane behind shows through
 *     the cut-out half and is lit through it, shadowed behind the rest
 *   a normal map: a tilted normal turns N by its angle along the
 *     MikkTSpace tangent; zero, NaN and below-horizon texels fall back to
 *     the interpolated normal and are counted
 *   determinism (threads), supersampling (--aa) and the sweep (frame k
 *     equals a one-sun render of sun k)
 *   hard cases: degenerate triangles in view, a camera inside the mesh,
 *     the sun at the horizon and below, NaN and Inf texels
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "io/color.h"
#include "io/image_io.h"
#include "color_fixture.h"
#include "render_fixture.h"
#include "scratch.h"
#include "test.h"

static struct color_config *cfg;
static const float e_amb[3] = { 1.1f, 0.99f, 0.77f };

static char sphere_path[512], ground_path[512];
#define BALL_Y 1.2	/* the ground scene's sphere: centre height and radius */
#define BALL_R 0.8

/* The white sphere (r = 1 at the origin) and a sphere (BALL_R at BALL_Y) on a 6 x 6 ground. */
static void write_scenes(void)
{
	struct obj_writer w;
	double c0[3] = { 0, 0, 0 }, c1[3] = { 0, BALL_Y, 0 };
	double o[3] = { -3, 0, -3 }, a[3] = { 0, 0, 6 }, b[3] = { 6, 0, 0 };

	scratch_file("white.mtl", "newmtl white\nKd 1 1 1\n");
	snprintf(sphere_path, sizeof(sphere_path), "%s/sphere.obj", scratch);
	if (obj_open(&w, sphere_path, "white.mtl"))
		return;
	obj_material(&w, "white");
	obj_sphere(&w, c0, 1.0, 64, 32);
	obj_close(&w);
	snprintf(ground_path, sizeof(ground_path), "%s/ground.obj", scratch);
	if (obj_open(&w, ground_path, "white.mtl"))
		return;
	obj_material(&w, "white");
	obj_sphere(&w, c1, BALL_R, 64, 32);
	obj_quad_grid(&w, o, a, b, 4);
	obj_close(&w);
}

static struct vec3 unit(float x, float y, float z)
{
	return v3_normalize_or(v3(x, y, z), v3(0, 1, 0));
}

/* 1 where every pixel of the 3 x 3 block around (x, y) is fully covered. */
static int interior(const struct image *cov, int x, int y)
{
	int dx, dy;

	if (x < 1 || y < 1 || x >= cov->width - 1 || y >= cov->height - 1)
		return 0;
	for (dy = -1; dy <= 1; dy++)
		for (dx = -1; dx <= 1; dx++)
			if (*image_at(cov, x + dx, y + dy) < 1.0f)
				return 0;
	return 1;
}

/*
 * name.obj: one w x w ground quad (-1..1 in x and z, facing +y, u along
 * +z) of material 'm' with the MTL statements 'maps' (a map line, "" for
 * none); the path, or NULL.
 */
static const char *write_ground(const char *name, const char *maps, int n)
{
	static char path[512];
	char mtl[700], mtl_name[128];
	struct obj_writer w;
	double o[3] = { -1, 0, -1 }, a[3] = { 0, 0, 2 }, b[3] = { 2, 0, 0 };

	snprintf(mtl, sizeof(mtl), "newmtl m\nKd 0.5 0.5 0.5\n%s\n", maps);
	snprintf(mtl_name, sizeof(mtl_name), "%s.mtl", name);
	scratch_file(mtl_name, mtl);
	snprintf(path, sizeof(path), "%s/%s.obj", scratch, name);
	if (obj_open(&w, path, mtl_name))
		return NULL;
	obj_material(&w, "m");
	obj_quad_grid(&w, o, a, b, n);
	obj_close(&w);
	return path;
}

/* Renders s once under sun (E_sun 4, the test's ambient); 0, or -1 with the failure checked. */
static int render_under(const struct render_scene *s, const struct camera *cam, struct vec3 sun,
			int aa, struct render_result *res)
{
	struct render_options opt;
	struct error err = ERROR_INIT;

	fix_options(&opt, &sun, 4.0f, e_amb);
	opt.aa = aa;
	CHECK_OK(render_frames(s, cam, &opt, res, &err), &err);
	return err.code ? -1 : 0;
}

/* Loads path framed from (yaw, pitch) at w x h; 0, or -1 with the failure checked. */
static int load_scene(struct render_scene *s, struct camera *cam, const char *path, double yaw,
		      double pitch, int w, int h)
{
	struct error err = ERROR_INIT;

	CHECK(path != NULL);
	if (!path)
		return -1;
	CHECK_OK(fix_load(s, cam, cfg, path, yaw, pitch, w, h, &err), &err);
	return err.code ? -1 : 0;
}

/*
 * The sphere's normals are exactly radial at the vertices, and normals and
 * positions are interpolated with the same barycentrics, so the N AOV is
 * normalize(P) to float rounding (1e-5).  With no occluder but the sphere
 * itself, and shadow rays leaving from the smooth surface the vertex
 * normals describe (render.c's terminator lift), nothing but rounding
 * separates the beauty from the equation (measured: relative RMSE 7e-8,
 * largest error 1e-6), so the 1% can only fail on a real fault,
 * and every pixel must agree to 1e-4.  Without the lift the terminator
 * band, where a facet faces away from the sun while its interpolated
 * normal does not, shadows in a staircase (measured: RMSE 0.2%, largest
 * error 0.2, which only the per-pixel bound catches).  The
 * silhouette is the disc of angular radius asin(r / D), area
 * pi tan^2 in image-plane units over the frame's 4 sx sy; the polygonal
 * silhouette is smaller by at most 1 - cos^2(pi / 64) = 0.24% and the
 * pixel grid adds about one pixel per pixel of perimeter in error:
 * 2 pi R / (pi R^2) = 2 / R for a disc of R pixels.
 */
static void test_lambert_sphere(void)
{
	struct render_scene s;
	struct camera cam;
	struct render_result res;
	struct vec3 sun = unit(0.4f, 0.8f, 0.45f);
	double se = 0.0, s2 = 0.0, max_angle = 0.0, cov_sum = 0.0, dist, alpha, disc, radius_px, max_err = 0.0;
	int x, y, interior_n = 0;

	if (load_scene(&s, &cam, sphere_path, 0.0, 0.0, 96, 96))
		return;
	if (render_under(&s, &cam, sun, 1, &res)) {
		render_scene_release(&s);
		return;
	}
	for (y = 0; y < 96; y++)
		for (x = 0; x < 96; x++) {
			const float *b = image_at(&res.sun[0], x, y), *n = image_at(&res.aov[AOV_N], x, y);
			const float *p = image_at(&res.aov[AOV_P], x, y);
			struct vec3 nv = v3_load(n), pn = v3_normalize_or(v3_load(p), v3(0, 0, 0));
			float nl = fmaxf(v3_dot(nv, sun), 0.0f);
			int c;

			cov_sum += *image_at(&res.aov[AOV_COVERAGE], x, y);
			if (!interior(&res.aov[AOV_COVERAGE], x, y))
				continue;
			interior_n++;
			max_angle = fmax(max_angle, acos(fmin(1.0, v3_dot(nv, pn))));
			for (c = 0; c < 3; c++) {
				double e = 4.0 * nl + e_amb[c];

				se += (b[c] - e) * (b[c] - e);
				s2 += e * e;
				max_err = fmax(max_err, fabs(b[c] - e));
			}
		}
	CHECK(interior_n > 3000);
	CHECK(max_angle < 1e-3);	/* radians; float rounding of normalize() is 1e-7, acos amplifies near 1 */
	CHECK(sqrt(se / s2) <= 0.01);
	CHECK(max_err <= 1e-4);		/* float rounding of values up to 5.1: 5e-7 */
	/* the silhouette */
	dist = v3_length(cam.origin);
	alpha = asin(1.0 / dist);
	disc = FIX_PI * tan(alpha) * tan(alpha) / (4.0 * cam.scale_x * cam.scale_y) * 96 * 96;
	radius_px = sqrt(disc / FIX_PI);
	CHECK(fabs(cov_sum - disc) <= disc * (0.0024 + 2.0 / radius_px));
	CHECK(res.stats.fallback_normals == 0);
	CHECK(res.stats.primary_rays == 96 * 96);
	render_result_release(&res);
	render_scene_release(&s);
}

/*
 * Hard sun over the ground: the analytic shadow uses the true sphere, the
 * render its 64 x 32 polygon, which lies inside the sphere by at most
 * r (1 - cos(pi / 32)) = 0.0024 r along a meridian; the pixels whose
 * shadow ray passes that close to the silhouette are the only ones that
 * may disagree, a band of 0.5% of the shadow's width on each side, well
 * under the 1%.
 */
static void test_shadow_on_ground(void)
{
	struct render_scene s;
	struct camera cam;
	struct render_result res;
	struct vec3 sun = unit(1.0f, 0.7f, 0.4f), c = v3(0, (float)BALL_Y, 0);
	int x, y, plane = 0, agree = 0, shadowed = 0;

	if (load_scene(&s, &cam, ground_path, 20.0, 60.0, 128, 128))
		return;
	if (render_under(&s, &cam, sun, 1, &res)) {
		render_scene_release(&s);
		return;
	}
	for (y = 0; y < 128; y++)
		for (x = 0; x < 128; x++) {
			struct vec3 p = v3_load(image_at(&res.aov[AOV_P], x, y)), q;
			float vis = *image_at(&res.aov[AOV_VISIBILITY], x, y), t;
			int expect_lit;

			if (*image_at(&res.aov[AOV_COVERAGE], x, y) < 1.0f || fabsf(p.y) > 1e-4f)
				continue;
			plane++;
			t = v3_dot(v3_sub(c, p), sun);
			q = v3_sub(v3_sub(c, p), v3_scale(sun, t));
			expect_lit = !(t > 0.0f && v3_length(q) < (float)BALL_R);
			shadowed += !expect_lit;
			agree += (vis > 0.5f) == expect_lit;
		}
	CHECK(plane > 5000);
	CHECK(shadowed > 300);		/* the shadow is in view */
	CHECK(agree >= 0.99 * plane);
	render_result_release(&res);
	render_scene_release(&s);
}

/* Area of the intersection of two discs of radii a, b with centres d apart (planar). */
static double disc_overlap(double a, double b, double d)
{
	if (d >= a + b)
		return 0.0;
	if (d <= fabs(a - b))
		return FIX_PI * fmin(a, b) * fmin(a, b);
	return a * a * acos((d * d + a * a - b * b) / (2 * d * a)) +
	       b * b * acos((d * d + b * b - a * a) / (2 * d * b)) -
	       0.5 * sqrt((-d + a + b) * (d + a - b) * (d - a + b) * (d + a + b));
}

/*
 * A sun 10 degrees across over the ground scene: a plane point sees the
 * fraction of the sun's disc the sphere does not cover, 1 - overlap /
 * (pi alpha^2), with the sun of angular radius alpha, the sphere of
 * beta = asin(r / D) and gamma the angle between their centres (discs on
 * the sky: the planar overlap is off by O(alpha^2 / 12) = 0.06%).  One
 * camera sample at each pixel's centre, 64 disc points: a binary
 * estimate of n = 64 points has a standard error below 1 / (2 sqrt(n)) =
 * 0.0625 (stratified Sobol points do better); the tessellated sphere
 * lies inside the true one by up to 0.24% of r, which shifts the
 * penumbra by under 2% of its width.  So over the penumbra the RMS error
 * must stay under 0.0625 + 0.02 and the mean under 0.02 (measured: 0.015
 * and 0.002; a cone twice as wide gives 0.16 and 0.04).
 */
static void test_soft_shadow(void)
{
	struct render_scene s;
	struct camera cam;
	struct render_options opt;
	struct render_result res;
	struct error err = ERROR_INIT;
	struct vec3 sun = unit(1.0f, 0.7f, 0.4f), c = v3(0, (float)BALL_Y, 0);
	double alpha = 5.0 * FIX_PI / 180.0, se = 0.0, sum = 0.0;
	int x, y, penumbra = 0;

	if (load_scene(&s, &cam, ground_path, 20.0, 60.0, 128, 128))
		return;
	fix_options(&opt, &sun, 4.0f, e_amb);
	opt.sun_samples = 64;
	opt.sun_angular_diameter_deg = 10.0;
	CHECK_OK(render_frames(&s, &cam, &opt, &res, &err), &err);
	if (err.code) {
		render_scene_release(&s);
		return;
	}
	for (y = 0; y < 128; y++)
		for (x = 0; x < 128; x++) {
			struct vec3 p = v3_load(image_at(&res.aov[AOV_P], x, y)), to_c;
			float vis = *image_at(&res.aov[AOV_VISIBILITY], x, y);
			double dist, beta, gamma, expect;

			if (*image_at(&res.aov[AOV_COVERAGE], x, y) < 1.0f || fabsf(p.y) > 1e-4f)
				continue;
			to_c = v3_sub(c, p);
			dist = v3_length(to_c);
			beta = asin(BALL_R / dist);
			gamma = acos(fmin(1.0, v3_dot(to_c, sun) / dist));
			expect = 1.0 - disc_overlap(alpha, beta, gamma) / (FIX_PI * alpha * alpha);
			if (expect <= 0.0 || expect >= 1.0)
				continue;
			penumbra++;
			se += (vis - expect) * (vis - expect);
			sum += vis - expect;
		}
	CHECK(penumbra > 200);
	CHECK(sqrt(se / penumbra) < 0.0625 + 0.02);
	CHECK(fabs(sum / penumbra) < 0.02);
	render_result_release(&res);
	render_scene_release(&s);
}

static int same_image(const struct image *a, const struct image *b)
{
	return a->width == b->width && a->height == b->height && a->channels == b->channels &&
	       !memcmp(a->data, b->data, (size_t)a->width * a->height * a->channels * sizeof(float));
}

/*
 * Soft sun, 2 x 2 samples: bit-identical frames and AOVs for 1 and 2
 * threads.  The sun is wide (20 degrees) so the penumbra, where the disc
 * samples decide the value, covers many pixels.
 */
static void test_threads(void)
{
	struct render_scene s;
	struct camera cam;
	struct render_options opt;
	struct render_result r1, r2;
	struct error err = ERROR_INIT;
	struct vec3 sun = unit(0.5f, 1.0f, 0.3f);
	int k, same = 1;

	if (fix_load(&s, &cam, cfg, ground_path, 20.0, 60.0, 96, 64, &err)) {
		CHECK_OK(-1, &err);
		return;
	}
	fix_options(&opt, &sun, 4.0f, e_amb);
	opt.aa = 2;
	opt.sun_samples = 4;
	opt.sun_angular_diameter_deg = 20.0;
	opt.threads = 1;
	CHECK_OK(render_frames(&s, &cam, &opt, &r1, &err), &err);
	opt.threads = 2;
	CHECK_OK(render_frames(&s, &cam, &opt, &r2, &err), &err);
	if (!err.code) {
		size_t i, n = (size_t)r1.width * r1.height, penumbra = 0;

		for (i = 0; i < n; i++) {
			float v = r1.aov[AOV_VISIBILITY].data[i];

			penumbra += v > 0.0f && v < 1.0f;
		}
		CHECK(penumbra > 50);
		same = same_image(&r1.sun[0], &r2.sun[0]) && same_image(&r1.shadow, &r2.shadow);
		for (k = 0; k < AOV_COUNT; k++)
			same = same && same_image(&r1.aov[k], &r2.aov[k]);
		CHECK(same);
		CHECK(r1.stats.shadow_rays == r2.stats.shadow_rays);
		CHECK(r2.stats.threads == 2);
	}
	render_result_release(&r1);
	render_result_release(&r2);
	render_scene_release(&s);
}

/*
 * --aa changes only the supersampling: on the sphere's interior the 3 x 3
 * mean of a smooth picture differs from its centre value by about
 * h^2/24 |f''| per axis (h one pixel), far below 0.5% here; the covered
 * area stays the disc within the pixel-grid error of the coarser render.
 */
static void test_supersampling(void)
{
	struct render_scene s;
	struct camera cam;
	struct render_options opt;
	struct render_result r1, r3;
	struct error err = ERROR_INIT;
	struct vec3 sun = unit(0.4f, 0.8f, 0.45f);
	double diff = 0.0, sum = 0.0, c1 = 0.0, c3 = 0.0;
	int x, y;

	if (fix_load(&s, &cam, cfg, sphere_path, 0.0, 0.0, 64, 64, &err)) {
		CHECK_OK(-1, &err);
		return;
	}
	fix_options(&opt, &sun, 4.0f, e_amb);
	CHECK_OK(render_frames(&s, &cam, &opt, &r1, &err), &err);
	opt.aa = 3;
	CHECK_OK(render_frames(&s, &cam, &opt, &r3, &err), &err);
	if (!err.code) {
		for (y = 0; y < 64; y++)
			for (x = 0; x < 64; x++) {
				c1 += image_at(&r1.sun[0], x, y)[3];
				c3 += image_at(&r3.sun[0], x, y)[3];
				if (!interior(&r1.aov[AOV_COVERAGE], x, y))
					continue;
				diff += fabs(image_at(&r1.sun[0], x, y)[1] - image_at(&r3.sun[0], x, y)[1]);
				sum += image_at(&r1.sun[0], x, y)[1];
			}
		CHECK(diff / sum < 0.005);
		CHECK(fabs(c1 - c3) < 2.0 * sqrt(c3));
		CHECK(r3.stats.primary_rays == 9 * 64 * 64);
	}
	render_result_release(&r1);
	render_result_release(&r3);
	render_scene_release(&s);
}

/* A sweep's frame k is the one-sun render of sun k, bit for bit. */
static void test_sweep(void)
{
	struct render_scene s;
	struct camera cam;
	struct render_options opt;
	struct render_result sweep, one;
	struct error err = ERROR_INIT;
	struct vec3 rig = unit(0.5f, 1.0f, 0.3f), suns[4];
	int k;

	for (k = 0; k < 4; k++)
		suns[k] = render_sweep_sun(rig, k, 4);
	CHECK_NEAR(suns[1].y, rig.y, 1e-7);
	CHECK_NEAR(render_sun_azimuth_deg(suns[1]) - render_sun_azimuth_deg(suns[0]), 90.0, 1e-4);
	if (fix_load(&s, &cam, cfg, ground_path, 20.0, 35.0, 48, 40, &err)) {
		CHECK_OK(-1, &err);
		return;
	}
	fix_options(&opt, &suns[0], 4.0f, e_amb);
	opt.nsuns = 4;
	CHECK_OK(render_frames(&s, &cam, &opt, &sweep, &err), &err);
	for (k = 0; k < 4 && !err.code; k++) {
		fix_options(&opt, &suns[k], 4.0f, e_amb);
		CHECK_OK(render_frames(&s, &cam, &opt, &one, &err), &err);
		if (!err.code) {
			CHECK(same_image(&sweep.sun[k], &one.sun[0]));
			CHECK(same_image(&sweep.shadow, &one.shadow));
		}
		render_result_release(&one);
	}
	render_result_release(&sweep);
	render_scene_release(&s);
}

/* Writes a w x h float EXR filled by fn(x, y, px). */
static const char *write_exr(const char *name, int w, int h, int channels,
			     void (*fn)(int x, int y, int w, float *px))
{
	static char path[512];
	struct image img = { 0 };
	struct image_write_options wo = { PIXEL_FLOAT, NULL, NULL, 0, 0 };
	struct error err = ERROR_INIT;
	int x, y;

	snprintf(path, sizeof(path), "%s/%s", scratch, name);
	if (image_alloc(&img, w, h, channels, &err))
		return NULL;
	for (y = 0; y < h; y++)
		for (x = 0; x < w; x++)
			fn(x, y, w, image_at(&img, x, y));
	if (image_write(path, &img, &wo, &err))
		path[0] = '\0';
	image_release(&img);
	return path[0] ? path : NULL;
}

/* Left half opaque white, right half cut out (alpha 0). */
static void half_alpha(int x, int y, int w, float *px)
{
	px[0] = px[1] = px[2] = 1.0f;
	px[3] = x < w / 2 ? 1.0f : 0.0f;
	(void)y;
}

/*
 * A card at z = 0.5 in front of a back plane at z = -0.5, both facing +z,
 * the card's right half cut out by its diffuse alpha.  From the front,
 * the cut-out half shows the back plane; the sun from the front lights
 * the back plane through the cut-out and the opaque half shadows it.
 */
static void test_alpha_cutout(void)
{
	struct render_scene s;
	struct camera cam;
	struct render_result res;
	struct obj_writer w;
	struct vec3 sun = v3(0, 0, 1);
	char path[512], mtl[600];
	const char *tex = write_exr("card.exr", 32, 32, 4, half_alpha);
	double card_o[3] = { -1, -1, 0.5 }, card_a[3] = { 2, 0, 0 }, card_b[3] = { 0, 2, 0 };
	double back_o[3] = { -2, -2, -0.5 }, back_a[3] = { 4, 0, 0 }, back_b[3] = { 0, 4, 0 };
	int x, y, card = 0, through = 0, lit_through = 0, behind = 0, shadowed_behind = 0;

	CHECK(tex != NULL);
	if (!tex)
		return;
	snprintf(mtl, sizeof(mtl), "newmtl card\nKd 1 1 1\nmap_Kd %s\nnewmtl back\nKd 1 1 1\n", tex);
	scratch_file("card.mtl", mtl);
	snprintf(path, sizeof(path), "%s/card.obj", scratch);
	if (obj_open(&w, path, "card.mtl"))
		return;
	obj_material(&w, "card");
	obj_quad_grid(&w, card_o, card_a, card_b, 1);
	obj_material(&w, "back");
	obj_quad_grid(&w, back_o, back_a, back_b, 1);
	obj_close(&w);
	if (load_scene(&s, &cam, path, 0.0, 0.0, 64, 64))
		return;
	CHECK(s.alpha_tris != NULL);
	if (render_under(&s, &cam, sun, 1, &res)) {
		render_scene_release(&s);
		return;
	}
	for (y = 0; y < 64; y++)
		for (x = 0; x < 64; x++) {
			struct vec3 p = v3_load(image_at(&res.aov[AOV_P], x, y));
			float vis = *image_at(&res.aov[AOV_VISIBILITY], x, y);
			int in_card_xy = fabsf(p.x) < 0.95f && fabsf(p.y) < 0.95f;

			if (*image_at(&res.aov[AOV_COVERAGE], x, y) < 1.0f)
				continue;
			if (p.z > 0.4f) {
				card++;
				CHECK(p.x < 0.05f);	/* only the opaque half shows */
			} else if (in_card_xy && p.x > 0.05f) {
				through++;	/* behind the cut-out half */
				lit_through += vis > 0.5f;
			} else if (in_card_xy && p.x < -0.05f) {
				behind++;
				shadowed_behind += vis < 0.5f;
			}
		}
	CHECK(card > 200);
	CHECK(through > 200 && lit_through == through);
	CHECK(behind == 0 || shadowed_behind == behind);	/* hidden by the card from this camera */
	render_result_release(&res);
	render_scene_release(&s);
}

/*
 * Normal map over a ground plane seen from above: the left third holds a
 * normal tilted 30 degrees along +u (2c - 1 = (sin 30, 0, cos 30)), the
 * middle third zero vectors (c = 0.5), the right third NaN (read as 0, so
 * 2c - 1 = (-1, -1, -1), below the horizon).  The tilted side's N is
 * cos 30 n + sin 30 t with the plane's MikkTSpace tangent t = dP/du = +z;
 * the others keep n = +y and are counted, except within a texel of the
 * thirds' borders, where filtering mixes the values.
 */
static void normal_thirds(int x, int y, int w, float *px)
{
	(void)y;
	if (x < w / 3) {
		px[0] = 0.5f + 0.5f * 0.5f;
		px[1] = 0.5f;
		px[2] = 0.5f + 0.5f * 0.8660254f;
	} else if (x < 2 * w / 3) {
		px[0] = px[1] = px[2] = 0.5f;
	} else {
		px[0] = px[1] = px[2] = NAN;
	}
}

static void test_normal_map(void)
{
	struct render_scene s;
	struct camera cam;
	struct render_result res;
	struct vec3 tilted = v3(0.0f, 0.8660254f, 0.5f);
	char maps[600];
	const char *tex = write_exr("normals.exr", 48, 48, 3, normal_thirds);
	size_t fallback_lo = 0, fallback_hi = 0;
	int x, y, left = 0, left_ok = 0, other_ok = 1;

	CHECK(tex != NULL);
	if (!tex)
		return;
	snprintf(maps, sizeof(maps), "norm %s", tex);
	/* pitch 89: nearly straight down, so the whole frame is the plane */
	if (load_scene(&s, &cam, write_ground("nmap", maps, 1), 0.0, 89.0, 64, 64))
		return;
	if (render_under(&s, &cam, unit(0.2f, 1.0f, 0.1f), 1, &res)) {
		render_scene_release(&s);
		return;
	}
	for (y = 0; y < 64; y++)
		for (x = 0; x < 64; x++) {
			struct vec3 p = v3_load(image_at(&res.aov[AOV_P], x, y));
			struct vec3 n = v3_load(image_at(&res.aov[AOV_N], x, y));
			float u = (p.z + 1.0f) / 2.0f, texel = 1.0f / 48.0f;

			if (*image_at(&res.aov[AOV_COVERAGE], x, y) < 1.0f)
				continue;
			if (u < 1.0f / 3.0f - 2 * texel) {
				left++;
				left_ok += v3_dot(n, tilted) > 0.9999f;
			} else if (u > 1.0f / 3.0f + 2 * texel) {
				fallback_lo++;
				other_ok = other_ok && n.y > 0.9999f;
			}
			if (u > 1.0f / 3.0f - 2 * texel)
				fallback_hi++;
		}
	CHECK(left > 500 && left_ok == left);
	CHECK(other_ok);
	CHECK(res.stats.fallback_normals >= fallback_lo && res.stats.fallback_normals <= fallback_hi);
	CHECK(fix_all_finite(&res.sun[0]));
	CHECK(s.materials.nwarnings >= 1);	/* the NaN texels are said */
	render_result_release(&res);
	render_scene_release(&s);
}

/* NaN and infinite albedo texels: finite frames, the count warned about. */
static void nan_inf(int x, int y, int w, float *px)
{
	(void)w;
	px[0] = (x + y) % 3 == 0 ? NAN : 0.5f;
	px[1] = (x + y) % 3 == 1 ? INFINITY : 0.5f;
	px[2] = (x + y) % 3 == 2 ? -INFINITY : 0.5f;
}

static void test_nonfinite_texels(void)
{
	struct render_scene s;
	struct camera cam;
	struct render_result res;
	char maps[600];
	const char *tex = write_exr("nan.exr", 16, 16, 3, nan_inf);
	int k;

	CHECK(tex != NULL);
	if (!tex)
		return;
	snprintf(maps, sizeof(maps), "map_Kd %s", tex);
	if (load_scene(&s, &cam, write_ground("nan", maps, 2), 0.0, 60.0, 40, 40))
		return;
	CHECK(s.materials.nwarnings == 1 && strstr(s.materials.warnings[0], "256 NaN or infinite"));
	if (!render_under(&s, &cam, unit(0.3f, 1.0f, 0.2f), 2, &res)) {
		CHECK(fix_all_finite(&res.sun[0]) && fix_all_finite(&res.shadow));
		for (k = 0; k < AOV_COUNT; k++)
			CHECK(fix_all_finite(&res.aov[k]));
	}
	render_result_release(&res);
	render_scene_release(&s);
}

/*
 * The sun exactly at the ground's horizon (N.L = 0) and below it: no
 * direct light at all (exactly ambient), no shadow rays, visibility 0.
 */
static void test_sun_horizon(void)
{
	static const struct vec3 suns[2] = { { 1.0f, 0.0f, 0.0f }, { 0.6f, -0.8f, 0.0f } };
	struct render_scene s;
	struct camera cam;
	struct render_result res;
	int k, x, y, exact = 1;

	if (load_scene(&s, &cam, write_ground("flat", "", 2), 0.0, 60.0, 32, 32))
		return;
	for (k = 0; k < 2; k++) {
		if (render_under(&s, &cam, suns[k], 1, &res))
			break;
		CHECK(res.stats.shadow_rays == 0);
		for (y = 0; y < 32; y++)
			for (x = 0; x < 32; x++) {
				const float *be = image_at(&res.sun[0], x, y), *sh = image_at(&res.shadow, x, y);

				exact = exact && be[0] == sh[0] && be[1] == sh[1] && be[2] == sh[2] &&
					*image_at(&res.aov[AOV_VISIBILITY], x, y) == 0.0f;
			}
		CHECK(exact);
		render_result_release(&res);
	}
	render_scene_release(&s);
}

/*
 * Degenerate triangles in view (zero area: a repeated corner, and three
 * collinear corners, on a fan over the frame), and a camera inside the
 * closed sphere: every pixel covered, by back faces, lit from inside by
 * the ambient term, finite.
 */
static void test_degenerate_and_inside(void)
{
	struct render_scene s;
	struct camera cam;
	struct render_options opt;
	struct render_result res;
	struct error err = ERROR_INIT;
	struct obj_writer w;
	struct vec3 sun = unit(0.3f, 1.0f, 0.2f);
	char path[512];
	double o[3] = { -1, 0, -1 }, a[3] = { 0, 0, 2 }, b[3] = { 2, 0, 0 }, n[3] = { 0, 1, 0 };
	double uv[2] = { 0.5, 0.5 };
	double p0[3] = { 0, 0.01, 0 }, p1[3] = { 0.5, 0.01, 0 }, p2[3] = { 1.0, 0.01, 0 };
	size_t i, npx;
	int k, inside_ok = 1;

	snprintf(path, sizeof(path), "%s/degenerate.obj", scratch);
	if (obj_open(&w, path, "white.mtl"))
		return;
	obj_material(&w, "white");
	obj_quad_grid(&w, o, a, b, 3);
	obj_vertex(&w, p0, uv, n);
	obj_vertex(&w, p1, uv, n);
	obj_vertex(&w, p2, uv, n);
	obj_tri(&w, w.nv - 2, w.nv - 1, w.nv);		/* collinear */
	obj_tri(&w, w.nv - 2, w.nv - 2, w.nv);		/* a repeated corner */
	obj_close(&w);
	if (fix_load(&s, &cam, cfg, path, 0.0, 60.0, 40, 40, &err)) {
		CHECK_OK(-1, &err);
	} else {
		fix_options(&opt, &sun, 4.0f, e_amb);
		CHECK_OK(render_frames(&s, &cam, &opt, &res, &err), &err);
		if (!err.code) {
			CHECK(fix_all_finite(&res.sun[0]));
			for (k = 0; k < AOV_COUNT; k++)
				CHECK(fix_all_finite(&res.aov[k]));
		}
		render_result_release(&res);
		render_scene_release(&s);
	}

	error_clear(&err);
	if (fix_load(&s, &cam, cfg, sphere_path, 0.0, 0.0, 32, 32, &err)) {
		CHECK_OK(-1, &err);
		return;
	}
	cam.origin = v3(0.1f, 0.2f, 0.05f);
	fix_options(&opt, &sun, 4.0f, e_amb);
	CHECK_OK(render_frames(&s, &cam, &opt, &res, &err), &err);
	if (!err.code) {
		npx = (size_t)32 * 32;
		for (i = 0; i < npx; i++) {
			const float *px = res.sun[0].data + 4 * i;

			inside_ok = inside_ok && px[3] == 1.0f && isfinite(px[0]) && px[1] >= 0.99f * e_amb[1];
		}
		CHECK(inside_ok);
	}
	render_result_release(&res);
	render_scene_release(&s);
}

int main(int argc, char **argv)
{
	static const struct test_case cases[] = {
		T(test_lambert_sphere), T(test_shadow_on_ground), T(test_soft_shadow), T(test_threads), T(test_supersampling),
		T(test_sweep), T(test_alpha_cutout), T(test_normal_map), T(test_nonfinite_texels),
		T(test_sun_horizon), T(test_degenerate_and_inside),
	};
	int rc;

	cfg = fixture_color_config();
	if (!cfg)
		return 1;
	scratch_open("test_render");
	write_scenes();
	rc = test_main("render", cases, (int)(sizeof(cases) / sizeof(cases[0])), argc, argv);
	scratch_close();
	color_config_free(cfg);
	return rc;
}
