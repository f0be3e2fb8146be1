/*
 * test_render_real.c - the renderer on the real assets of
 * $LIGHTABLE_TEST_DATA (skipped without them), at small sizes, one sample
 * per pixel at its centre, under the shipped rig:
 *
 *   every frame and AOV finite;
 *   the silhouette: coverage per pixel equals an independent rasterization
 *     of the mesh through the same camera (pixel centres against the
 *     projected triangles), but for pixels whose centre lies within
 *     float rounding of an edge (at most 0.3% of them; measured: none)
 *     and, for cut-out materials, where the alpha test removes a card;
 *   the sun / shadow ratio equals the one the AOVs give through the talk's
 *     equation for lambert, 1 + sum lum(E_sun albedo) max(N.L, 0) vis /
 *     sum lum(E_ambient albedo AO) over the covered pixels, to float
 *     summation error (1e-4), and lies in its bounds: above 1 (the sun is
 *     in view), at most 1 + max_c E_sun,c / E_ambient,c (N.L vis <= 1 and
 *     AO = 1 without a map);
 *   sergei's hair cards are cut out: where a ray that ignores alpha meets
 *     a card first, the render shows what is behind exactly where the
 *     card's alpha (read from the file, nearest texel) is below 0.5, but
 *     for pixels within a texel of an alpha edge (bilinear there); and it
 *     does so on many pixels.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "core/fsutil.h"
#include "io/color.h"
#include "io/image_io.h"
#include "io/rig.h"
#include "color_fixture.h"
#include "render_fixture.h"
#include "test.h"
#include "test_data.h"

static struct color_config *cfg;

static float lum(const float *c)
{
	return 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2];
}

/* Image-plane pixel coordinates of world point p. */
static void project(const struct camera *cam, const float *p, double *px, double *py)
{
	double q[3] = { p[0] - cam->origin.x, p[1] - cam->origin.y, p[2] - cam->origin.z };
	double z = q[0] * cam->forward.x + q[1] * cam->forward.y + q[2] * cam->forward.z;
	double x = (q[0] * cam->right.x + q[1] * cam->right.y + q[2] * cam->right.z) / (z * cam->scale_x);
	double y = (q[0] * cam->up.x + q[1] * cam->up.y + q[2] * cam->up.z) / (z * cam->scale_y);

	*px = 0.5 * (x + 1.0) * cam->width;
	*py = 0.5 * (1.0 - y) * cam->height;
}

/* 1 per pixel whose centre a projected triangle covers (either winding). */
static unsigned char *rasterize(const struct mesh *m, const struct camera *cam)
{
	unsigned char *cov = calloc((size_t)cam->width * cam->height, 1);
	size_t t;

	for (t = 0; cov && t < m->ntris; t++) {
		double x[3], y[3], area;
		int k, i, j, x0, x1, y0, y1;

		for (k = 0; k < 3; k++)
			project(cam, m->positions + 3 * (size_t)m->tri_verts[3 * t + k], &x[k], &y[k]);
		area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
		if (area == 0.0)
			continue;
		x0 = (int)floor(fmin(x[0], fmin(x[1], x[2])));
		x1 = (int)ceil(fmax(x[0], fmax(x[1], x[2])));
		y0 = (int)floor(fmin(y[0], fmin(y[1], y[2])));
		y1 = (int)ceil(fmax(y[0], fmax(y[1], y[2])));
		for (j = y0 < 0 ? 0 : y0; j <= y1 && j < cam->height; j++)
			for (i = x0 < 0 ? 0 : x0; i <= x1 && i < cam->width; i++) {
				double cx = i + 0.5, cy = j + 0.5, e[3];

				for (k = 0; k < 3; k++) {
					int a = k, b = (k + 1) % 3;

					e[k] = ((x[b] - x[a]) * (cy - y[a]) - (cx - x[a]) * (y[b] - y[a])) * area;
				}
				if (e[0] >= 0 && e[1] >= 0 && e[2] >= 0)
					cov[(size_t)j * cam->width + i] = 1;
			}
	}
	return cov;
}

struct real_render {
	struct render_scene s;
	struct camera cam;
	struct render_result res;
	struct rig rig;
	struct vec3 sun;
	int ok;
};

static void render_real(struct real_render *r, const char *path, double yaw, int w, int h)
{
	struct render_options opt;
	struct error err = ERROR_INIT;
	char rig_path[4096];
	float e_amb[3];
	double e[3];
	int k;

	memset(r, 0, sizeof(*r));
	if (paths_data_file("rigs/sun_shadow.rig", rig_path, sizeof(rig_path), &err) ||
	    rig_load(rig_path, &r->rig, &err) ||
	    fix_load(&r->s, &r->cam, cfg, path, yaw, 0.0, w, h, &err)) {
		CHECK_OK(-1, &err);
		return;
	}
	r->sun = v3((float)r->rig.sun_direction[0], (float)r->rig.sun_direction[1],
		    (float)r->rig.sun_direction[2]);
	rig_ambient_irradiance(&r->rig, e);
	for (k = 0; k < 3; k++)
		e_amb[k] = (float)e[k];
	rig_sun_irradiance(&r->rig, e);
	fix_options(&opt, &r->sun, (float)e[0], e_amb);
	CHECK(e[0] == e[1] && e[1] == e[2]);	/* fix_options takes a grey sun: the shipped rig's is white */
	opt.sun_angular_diameter_deg = r->rig.sun_angular_diameter_deg;
	CHECK_OK(render_frames(&r->s, &r->cam, &opt, &r->res, &err), &err);
	r->ok = !err.code;
	if (!r->ok)
		render_scene_release(&r->s);
}

static void release_real(struct real_render *r)
{
	render_result_release(&r->res);
	if (r->ok)
		render_scene_release(&r->s);
}

/* Finite, the silhouette, and the sun / shadow ratio; 'cut' = pixels the alpha test may remove. */
static void check_render(struct real_render *r, const unsigned char *cut)
{
	struct render_result *res = &r->res;
	unsigned char *raster = rasterize(&r->s.mesh, &r->cam);
	size_t i, n = (size_t)res->width * res->height, differ = 0, covered = 0;
	double e_sun[3], e_amb[3], num = 0.0, den = 0.0, sun_l, shadow_l, bound = 0.0;
	int k, c;

	CHECK(raster != NULL);
	if (!raster)
		return;
	CHECK(fix_all_finite(&res->sun[0]) && fix_all_finite(&res->shadow));
	for (k = 0; k < AOV_COUNT; k++)
		CHECK(fix_all_finite(&res->aov[k]));
	rig_sun_irradiance(&r->rig, e_sun);
	rig_ambient_irradiance(&r->rig, e_amb);
	for (c = 0; c < 3; c++)
		bound = fmax(bound, e_sun[c] / e_amb[c]);
	for (i = 0; i < n; i++) {
		float cov = res->aov[AOV_COVERAGE].data[i];
		const float *alb = res->aov[AOV_ALBEDO].data + 3 * i, *nn = res->aov[AOV_N].data + 3 * i;
		float nl = fmaxf(0.0f, nn[0] * r->sun.x + nn[1] * r->sun.y + nn[2] * r->sun.z);
		float vis = res->aov[AOV_VISIBILITY].data[i], ao = res->aov[AOV_AO].data[i];
		float ls[3], la[3];

		if ((cov > 0.5f) != (raster[i] != 0) && !(cut && cut[i]))
			differ++;
		if (cov < 1.0f)
			continue;
		covered++;
		for (c = 0; c < 3; c++) {
			ls[c] = (float)e_sun[c] * alb[c];
			la[c] = (float)e_amb[c] * alb[c];
		}
		num += lum(ls) * nl * vis;
		den += lum(la) * ao;
	}
	sun_l = render_mean_luminance(&res->sun[0]);
	shadow_l = render_mean_luminance(&res->shadow);
	CHECK(covered > n / 20);
	CHECK(differ <= (size_t)(0.003 * n));
	CHECK(shadow_l > 0.0 && den > 0.0);
	if (shadow_l > 0.0 && den > 0.0) {
		CHECK_NEAR(sun_l / shadow_l, 1.0 + num / den, 1e-4 * (1.0 + num / den));
		CHECK(sun_l / shadow_l > 1.0 && sun_l / shadow_l <= 1.0 + bound);
	}
	free(raster);
}

static void test_head(void)
{
	char path[4096];
	struct real_render r;

	TEST_NEED_DATA("lee-perry-smith-head/obj/LeePerrySmith.obj", path);
	render_real(&r, path, 0.0, 96, 112);
	if (r.ok) {
		CHECK(r.s.materials.materials[0].tex[MAP_DIFFUSE] && r.s.materials.materials[0].tex[MAP_NORMAL]);
		CHECK(r.s.corner_tangents != NULL);
		check_render(&r, NULL);
	}
	release_real(&r);
}

/* SheenCloth's MTL tiles every map 30 x 30 (-s 30 30 1): the renderer applies it. */
static void test_sheen_cloth(void)
{
	char path[4096];
	struct real_render r;

	TEST_NEED_DATA("sheen-cloth/obj/SheenCloth.obj", path);
	render_real(&r, path, 45.0, 112, 96);
	if (r.ok) {
		const struct material_texture *d = r.s.materials.materials[0].tex[MAP_DIFFUSE];

		CHECK(d && d->map->scale[0] == 30.0f && d->map->scale[1] == 30.0f);
		check_render(&r, NULL);
	}
	release_real(&r);
}

/*
 * sergei: the rays that ignore alpha find where hair cards come first;
 * 'cut' marks those pixels for the silhouette (a removed card may leave
 * background), and the render must show what is behind exactly where the
 * card's alpha is below the cutoff.
 */
static void test_sergei_cutout(void)
{
	char path[4096], hairs[4096];
	struct real_render r;
	struct image alpha = { 0 };
	struct error err = ERROR_INIT;
	unsigned char *cut = NULL;
	size_t cards = 0, through = 0, expected = 0, agree = 0, clear = 0;
	int x, y, hair_material = -1, i;

	TEST_NEED_DATA("openarena-sergei/obj/sergei.obj", path);
	TEST_NEED_DATA("openarena-sergei/original/hairs.tga", hairs);
	CHECK_OK(image_read(hairs, NULL, &alpha, NULL, &err), &err);
	render_real(&r, path, 0.0, 192, 320);
	if (!r.ok || err.code || alpha.channels != 4) {
		image_release(&alpha);
		release_real(&r);
		return;
	}
	for (i = 0; i < r.s.materials.nmaterials; i++)
		if (!strcmp(r.s.materials.materials[i].name, "hairs"))
			hair_material = i;
	CHECK(hair_material >= 0 && r.s.materials.materials[hair_material].alpha != NULL);
	cut = calloc((size_t)192 * 320, 1);
	ray_scene_set_alpha_test(&r.s.rays, NULL, NULL, NULL);	/* now the cards are solid */
	ray_thread_init();
	for (y = 0; y < 320 && cut; y++)
		for (x = 0; x < 192; x++) {
			struct RTCRayHit h;
			struct vec3 d = camera_ray_dir(&r.cam, (float)x + 0.5f, (float)y + 0.5f);
			const float *uv, *p;
			float b1, b2, u, v, dist_card, dist_render, a, frac_x, frac_y;
			int tx, ty, edge;

			ray_set(&h.ray, r.cam.origin, d, INFINITY, RAY_NO_ORIGIN);
			h.hit.geomID = RTC_INVALID_GEOMETRY_ID;
			h.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
			ray_intersect_stream(&r.s.rays, &h, 1);
			if (h.hit.geomID == RTC_INVALID_GEOMETRY_ID ||
			    r.s.tri_material[h.hit.primID] != hair_material)
				continue;
			cards++;
			cut[(size_t)y * 192 + x] = 1;
			uv = r.s.mesh.corner_uvs + 6 * (size_t)h.hit.primID;
			b1 = h.hit.u;
			b2 = h.hit.v;
			u = (1 - b1 - b2) * uv[0] + b1 * uv[2] + b2 * uv[4];
			v = (1 - b1 - b2) * uv[1] + b1 * uv[3] + b2 * uv[5];
			u -= floorf(u);
			v -= floorf(v);
			frac_x = u * alpha.width;
			frac_y = (1.0f - v) * alpha.height;
			tx = (int)frac_x % alpha.width;
			ty = (int)frac_y % alpha.height;
			a = image_at(&alpha, tx, ty)[3];
			/* bilinear reads the neighbour within half a texel of the texel's edge */
			edge = 0;
			{
				int dx, dy;

				for (dy = -1; dy <= 1; dy++)
					for (dx = -1; dx <= 1; dx++) {
						float b = image_at(&alpha, (tx + dx + alpha.width) % alpha.width,
								   (ty + dy + alpha.height) % alpha.height)[3];
						edge |= (b < MATERIAL_ALPHA_CUTOFF) != (a < MATERIAL_ALPHA_CUTOFF);
					}
			}
			p = image_at(&r.res.aov[AOV_P], x, y);
			dist_card = h.ray.tfar;
			dist_render = *image_at(&r.res.aov[AOV_COVERAGE], x, y) > 0.5f
				      ? v3_length(v3_sub(v3_load(p), r.cam.origin)) : INFINITY;
			if (dist_render > dist_card * (1.0f + 1e-4f))
				through++;
			if (edge)
				continue;
			clear++;
			expected += a < MATERIAL_ALPHA_CUTOFF;
			agree += (a < MATERIAL_ALPHA_CUTOFF) == (dist_render > dist_card * (1.0f + 1e-4f));
		}
	CHECK(cards > 400);
	CHECK(through > cards / 10);		/* the cut-out shows */
	/* away from alpha edges the nearest texel decides as the bilinear lookup does */
	CHECK(expected > 0 && agree == clear);
	check_render(&r, cut);
	free(cut);
	image_release(&alpha);
	release_real(&r);
}

int main(int argc, char **argv)
{
	static const struct test_case cases[] = {
		T(test_head), T(test_sheen_cloth), T(test_sergei_cutout),
	};
	int rc;

	cfg = fixture_color_config();
	if (!cfg)
		return 1;
	rc = test_main("render_real", cases, (int)(sizeof(cases) / sizeof(cases[0])), argc, argv);
	color_config_free(cfg);
	return rc;
}
