/*
 * test_camera.c - the render's camera: the presets look where the rig's
 * convention says (the model faces +Z, Y up), the framing keeps every
 * corner of the box inside the frame and is tight (one corner on the
 * CAMERA_MARGIN line), pixel rays pass through their pixels, and the
 * ray differentials are the derivatives of the directions, against
 * central differences over h = 0.01 pixel: their truncation error is
 * O(h^2), nothing; the float rounding of the directions (6e-8) over 2h is
 * 3e-6, about 1.3e-4 of a derivative of 0.023 per pixel, so 2e-3 relative
 * leaves a margin of 15.
 */
#include <math.h>
#include <string.h>
#include "render/camera.h"
#include "test.h"

static const float lo[3] = { -0.5f, 0.0f, -0.2f }, hi[3] = { 0.5f, 2.0f, 0.3f };

/* Where world point p lands in the image, in pixels. */
static void project(const struct camera *c, struct vec3 p, double *px, double *py)
{
	struct vec3 q = v3_sub(p, c->origin);
	double z = v3_dot(q, c->forward);

	*px = 0.5 * (v3_dot(q, c->right) / (z * c->scale_x) + 1.0) * c->width;
	*py = 0.5 * (1.0 - v3_dot(q, c->up) / (z * c->scale_y)) * c->height;
}

static void test_presets(void)
{
	struct camera_view v = { 0, 0, 30.0, 64, 48 };
	struct camera c;
	struct error err = ERROR_INIT;
	enum camera_preset p;

	CHECK(camera_preset_parse("three-quarter", &p) == 0 && p == CAMERA_THREE_QUARTER);
	CHECK(camera_preset_parse("top", &p) == -1);
	camera_preset_view(CAMERA_FRONT, &v);
	CHECK_OK(camera_frame(&c, &v, lo, hi, &err), &err);
	/* front: on +Z looking down -Z, +X to the right, +Y up */
	CHECK_NEAR(c.forward.z, -1.0, 1e-6);
	CHECK_NEAR(c.right.x, 1.0, 1e-6);
	CHECK_NEAR(c.up.y, 1.0, 1e-6);
	CHECK(c.origin.z > hi[2]);
	camera_preset_view(CAMERA_SIDE, &v);
	CHECK_OK(camera_frame(&c, &v, lo, hi, &err), &err);
	CHECK_NEAR(c.forward.x, -1.0, 1e-6);	/* from +X */
	camera_preset_view(CAMERA_BACK, &v);
	CHECK_OK(camera_frame(&c, &v, lo, hi, &err), &err);
	CHECK_NEAR(c.forward.z, 1.0, 1e-6);
	v.pitch_deg = 30.0;
	CHECK_OK(camera_frame(&c, &v, lo, hi, &err), &err);
	CHECK_NEAR(c.forward.y, -0.5, 1e-6);	/* raised 30 degrees, looking down */
	v.pitch_deg = 90.0;
	CHECK(camera_frame(&c, &v, lo, hi, &err) == -1 && err.code == ERR_INVALID);
}

/* Every corner inside the frame shrunk by the margin, at least one on its edge. */
static void test_framing(void)
{
	static const double yaws[] = { 0, 45, 90, 180, 200 }, pitches[] = { 0, 0, 20, -10, 60 };
	struct error err = ERROR_INIT;
	int k, i;

	for (k = 0; k < 5; k++) {
		struct camera_view v = { yaws[k], pitches[k], 40.0, 80, 50 };
		struct camera c;
		double worst = 0.0;

		CHECK_OK(camera_frame(&c, &v, lo, hi, &err), &err);
		for (i = 0; i < 8; i++) {
			struct vec3 p = v3(i & 1 ? hi[0] : lo[0], i & 2 ? hi[1] : lo[1], i & 4 ? hi[2] : lo[2]);
			double px, py, fx, fy;

			project(&c, p, &px, &py);
			fx = fabs(px / (0.5 * c.width) - 1.0);	/* 0 centre, 1 edge */
			fy = fabs(py / (0.5 * c.height) - 1.0);
			CHECK(fx <= 1.0 - CAMERA_MARGIN + 1e-5 && fy <= 1.0 - CAMERA_MARGIN + 1e-5);
			worst = fmax(worst, fmax(fx, fy));
		}
		CHECK_NEAR(worst, 1.0 - CAMERA_MARGIN, 1e-5);
	}
}

static void test_rays_and_differentials(void)
{
	struct camera_view v = { 30, 10, 50.0, 40, 30 };
	struct camera c;
	struct camera_ray r, rx0, rx1, ry0, ry1;
	struct error err = ERROR_INIT;
	const float h = 0.01f, px = 7.3f, py = 21.6f;
	double x, y;

	CHECK_OK(camera_frame(&c, &v, lo, hi, &err), &err);
	camera_ray_at(&c, px, py, &r);
	CHECK_NEAR(v3_length(r.dir), 1.0, 1e-6);
	CHECK(v3_length(v3_sub(r.dir, camera_ray_dir(&c, px, py))) < 1e-7);
	project(&c, v3_add(r.origin, v3_scale(r.dir, 3.0f)), &x, &y);
	CHECK_NEAR(x, px, 1e-3);
	CHECK_NEAR(y, py, 1e-3);
	camera_ray_at(&c, px - h, py, &rx0);
	camera_ray_at(&c, px + h, py, &rx1);
	camera_ray_at(&c, px, py - h, &ry0);
	camera_ray_at(&c, px, py + h, &ry1);
	{
		struct vec3 dx = v3_scale(v3_sub(rx1.dir, rx0.dir), 1.0f / (2 * h));
		struct vec3 dy = v3_scale(v3_sub(ry1.dir, ry0.dir), 1.0f / (2 * h));

		CHECK(v3_length(v3_sub(dx, r.ddx)) < 2e-3 * v3_length(r.ddx));
		CHECK(v3_length(v3_sub(dy, r.ddy)) < 2e-3 * v3_length(r.ddy));
		CHECK(fabs(v3_dot(r.ddx, r.dir)) < 1e-6);	/* a unit vector's derivative is orthogonal */
	}
}

TEST_MAIN("camera", T(test_presets), T(test_framing), T(test_rays_and_differentials))
