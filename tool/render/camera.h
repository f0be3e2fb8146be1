/*
 * camera.h - the render's pinhole camera, framed from the asset's bounds.
 *
 * World space is the mesh's own (Y up, the model faces +Z, as the rig
 * says).  The camera orbits the bounding box's centre: yaw turns it about
 * +Y from the front (+Z) towards +X, pitch raises it (positive looks
 * down), and it stands just far enough back that all eight corners of
 * the box fall inside the frame with CAMERA_MARGIN to spare.  fov is the
 * vertical field of view.
 *
 * Pixel (x, y) covers [x, x + 1) x [y, y + 1) of the image, row 0 at the
 * top; camera_ray() takes a point inside it in pixel units.  Ray
 * differentials (Igehy 1999, "Tracing Ray Differentials"): a pinhole's
 * rays share their origin, so only the direction has derivatives, the
 * derivatives of normalize(F + sx R + sy U) per pixel step in x and y.
 */
#ifndef LT_CAMERA_H
#define LT_CAMERA_H

#include "core/error.h"
#include "core/vec.h"

#define CAMERA_MARGIN 0.05	/* of the frame's half-size left free around the box */

enum camera_preset {
	CAMERA_FRONT = 0,	/* yaw 0: facing the model */
	CAMERA_THREE_QUARTER,	/* yaw 45: the portrait view */
	CAMERA_SIDE,		/* yaw 90 */
	CAMERA_BACK,		/* yaw 180 */
	CAMERA_PRESET_COUNT
};

struct camera_view {
	double yaw_deg, pitch_deg;	/* pitch in (-90, 90) */
	double fov_deg;			/* vertical, in (0, 180) */
	int width, height;		/* pixels */
};

struct camera {
	struct vec3 origin;
	struct vec3 forward, right, up;	/* unit; right x up = -forward */
	float scale_x, scale_y;		/* tan(fov_x / 2), tan(fov_y / 2) */
	float step_x, step_y;		/* 2 / width, 2 / height: a pixel in normalised image units */
	int width, height;
};

/* "front", "three-quarter", "side", "back"; NULL if out of range. */
const char *camera_preset_name(enum camera_preset p);
int camera_preset_parse(const char *name, enum camera_preset *out);	/* 0, or -1 */
/* The preset's yaw and pitch into view (fov and size untouched). */
void camera_preset_view(enum camera_preset p, struct camera_view *view);

/*
 * Frames the box lo..hi (an empty or non-finite box fails).  ERR_INVALID
 * for a view out of range.
 */
int camera_frame(struct camera *cam, const struct camera_view *view, const float lo[3],
		 const float hi[3], struct error *err);

/* The ray through image point (px, py) in pixels, with its differentials. */
struct camera_ray {
	struct vec3 origin, dir;	/* dir unit */
	struct vec3 ddx, ddy;		/* d(dir)/d(pixel x), d(dir)/d(pixel y) */
};
void camera_ray_at(const struct camera *cam, float px, float py, struct camera_ray *r);
/* The same ray's unit direction alone (its origin is cam->origin). */
struct vec3 camera_ray_dir(const struct camera *cam, float px, float py);
/*
 * The differentials of the ray of unit direction dir: no square root, as
 * |F + sx R + sy U| = 1 / (dir . F) with F, R, U orthonormal.
 */
void camera_ray_differentials(const struct camera *cam, struct vec3 dir, struct vec3 *ddx,
			      struct vec3 *ddy);

#endif
