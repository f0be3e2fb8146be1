/* camera.c - framing and pixel rays (camera.h). */
#include <math.h>
#include <string.h>
#include "render/camera.h"

#define DEG (3.14159265358979323846 / 180.0)

static const char *const preset_names[CAMERA_PRESET_COUNT] = {
	"front", "three-quarter", "side", "back"
};
static const double preset_yaw[CAMERA_PRESET_COUNT] = { 0.0, 45.0, 90.0, 180.0 };

const char *camera_preset_name(enum camera_preset p)
{
	return (unsigned)p < CAMERA_PRESET_COUNT ? preset_names[p] : NULL;
}

int camera_preset_parse(const char *name, enum camera_preset *out)
{
	int i;

	for (i = 0; i < CAMERA_PRESET_COUNT; i++)
		if (!strcmp(name, preset_names[i])) {
			*out = (enum camera_preset)i;
			return 0;
		}
	return -1;
}

void camera_preset_view(enum camera_preset p, struct camera_view *view)
{
	view->yaw_deg = (unsigned)p < CAMERA_PRESET_COUNT ? preset_yaw[p] : 0.0;
	view->pitch_deg = 0.0;
}

int camera_frame(struct camera *cam, const struct camera_view *view, const float lo[3],
		 const float hi[3], struct error *err)
{
	double yaw = view->yaw_deg * DEG, pitch = view->pitch_deg * DEG;
	double c[3], back[3], f[3], r[3], u[3], len, dist = 0.0, zmax = -INFINITY, diag = 0.0;
	double sx, sy, fit = 1.0 - CAMERA_MARGIN;
	int i, k;

	memset(cam, 0, sizeof(*cam));
	if (view->width <= 0 || view->height <= 0)
		return error_set(err, ERR_INVALID, "image size %dx%d is empty", view->width, view->height);
	if (!(view->fov_deg > 0.0 && view->fov_deg < 180.0))
		return error_set(err, ERR_INVALID, "field of view %g is not in (0, 180) degrees",
				 view->fov_deg);
	if (!(fabs(view->pitch_deg) < 90.0) || !isfinite(view->yaw_deg))
		return error_set(err, ERR_INVALID, "pitch %g is not in (-90, 90) degrees",
				 view->pitch_deg);
	for (k = 0; k < 3; k++) {
		if (!(isfinite(lo[k]) && isfinite(hi[k]) && lo[k] <= hi[k]))
			return error_set(err, ERR_FORMAT, "the mesh has no finite bounding box");
		c[k] = 0.5 * ((double)lo[k] + hi[k]);
		diag += ((double)hi[k] - lo[k]) * ((double)hi[k] - lo[k]);
	}
	diag = sqrt(diag);
	/* towards the camera; forward looks back at the centre */
	back[0] = cos(pitch) * sin(yaw);
	back[1] = sin(pitch);
	back[2] = cos(pitch) * cos(yaw);
	for (k = 0; k < 3; k++)
		f[k] = -back[k];
	r[0] = -f[2];	/* cross(f, +Y) */
	r[1] = 0.0;
	r[2] = f[0];
	len = sqrt(r[0] * r[0] + r[2] * r[2]);
	r[0] /= len;
	r[2] /= len;
	u[0] = r[1] * f[2] - r[2] * f[1];	/* cross(r, f) */
	u[1] = r[2] * f[0] - r[0] * f[2];
	u[2] = r[0] * f[1] - r[1] * f[0];
	sy = tan(0.5 * view->fov_deg * DEG);
	sx = sy * (double)view->width / (double)view->height;
	/*
	 * A corner at (x, y) across and z towards the camera is in frame when
	 * |x| <= (dist - z) sx fit and |y| <= (dist - z) sy fit.
	 */
	for (i = 0; i < 8; i++) {
		double q[3], x = 0.0, y = 0.0, z = 0.0;

		q[0] = (i & 1 ? hi[0] : lo[0]) - c[0];
		q[1] = (i & 2 ? hi[1] : lo[1]) - c[1];
		q[2] = (i & 4 ? hi[2] : lo[2]) - c[2];
		for (k = 0; k < 3; k++) {
			x += q[k] * r[k];
			y += q[k] * u[k];
			z += q[k] * back[k];
		}
		dist = fmax(dist, z + fabs(x) / (sx * fit));
		dist = fmax(dist, z + fabs(y) / (sy * fit));
		zmax = fmax(zmax, z);
	}
	/* a flat or point-like box still needs the camera outside it */
	dist = fmax(dist, zmax + 1e-3 * fmax(diag, 1e-30));
	if (!(dist > 0.0))
		dist = 1.0;
	cam->origin = v3((float)(c[0] + dist * back[0]), (float)(c[1] + dist * back[1]),
			 (float)(c[2] + dist * back[2]));
	cam->forward = v3((float)f[0], (float)f[1], (float)f[2]);
	cam->right = v3((float)r[0], (float)r[1], (float)r[2]);
	cam->up = v3((float)u[0], (float)u[1], (float)u[2]);
	cam->scale_x = (float)sx;
	cam->scale_y = (float)sy;
	cam->step_x = 2.0f / (float)view->width;
	cam->step_y = 2.0f / (float)view->height;
	cam->width = view->width;
	cam->height = view->height;
	return 0;
}

/* F + sx R + sy U for image point (px, py): the unnormalised direction. */
static struct vec3 raw_dir(const struct camera *cam, float px, float py)
{
	float nx = px * cam->step_x - 1.0f;	/* multiplications: this runs for every camera ray */
	float ny = 1.0f - py * cam->step_y;

	return v3_add(cam->forward, v3_add(v3_scale(cam->right, nx * cam->scale_x),
					   v3_scale(cam->up, ny * cam->scale_y)));
}

struct vec3 camera_ray_dir(const struct camera *cam, float px, float py)
{
	struct vec3 d = raw_dir(cam, px, py);

	return v3_scale(d, 1.0f / v3_length(d));
}

/* The change of D / |D| for a change dD of D: (dD - d (d . dD)) / |D| with d = D / |D| (Igehy 1999). */
static struct vec3 unit_derivative(struct vec3 d, float inv_len, struct vec3 dd)
{
	return v3_scale(v3_sub(dd, v3_scale(d, v3_dot(d, dd))), inv_len);
}

void camera_ray_differentials(const struct camera *cam, struct vec3 dir, struct vec3 *ddx,
			      struct vec3 *ddy)
{
	float inv_len = v3_dot(dir, cam->forward);

	*ddx = unit_derivative(dir, inv_len, v3_scale(cam->right, cam->step_x * cam->scale_x));
	*ddy = unit_derivative(dir, inv_len, v3_scale(cam->up, -cam->step_y * cam->scale_y));
}

void camera_ray_at(const struct camera *cam, float px, float py, struct camera_ray *r)
{
	struct vec3 d = raw_dir(cam, px, py);

	r->origin = cam->origin;
	r->dir = v3_scale(d, 1.0f / v3_length(d));
	camera_ray_differentials(cam, r->dir, &r->ddx, &r->ddy);
}
