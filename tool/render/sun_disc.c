/* sun_disc.c - the sun's disc points (see sun_disc.h). */
#include <math.h>
#include "render/sun_disc.h"

#define PI 3.14159265358979323846

float sun_disc_one_minus_cos(double angular_diameter_deg)
{
	double half = 0.5 * angular_diameter_deg * PI / 180.0;

	return (float)(2.0 * sin(0.5 * half) * sin(0.5 * half));
}

struct sun sun_make(struct vec3 l, double angular_diameter_deg)
{
	struct sun s;

	s.l = v3_normalize_or(l, v3(0, 1, 0));
	v3_basis(s.l, &s.t, &s.b);
	s.one_minus_cos = sun_disc_one_minus_cos(angular_diameter_deg);
	return s;
}

/*
 * Uniform over the cone of half-angle theta_max.  The concentric disc
 * point (x, y) of the cosine map (its Malley lift is not used) has
 * r^2 = x^2 + y^2 uniform, and the cone's solid angle grows as
 * 1 - cos(theta), so 1 - cos(theta) = r^2 (1 - cos(theta_max)) is uniform
 * in solid angle (pbrt's UniformSampleCone with the concentric map, which
 * keeps the Sobol points' strata).  With m = r^2 (1 - cos(theta_max)):
 * cos(theta) = 1 - m, sin(theta) / r = sqrt((1 - cos(theta_max)) (2 - m)),
 * no cancellation for small suns.
 */
void sun_disc_points(struct disc_point *points, int n, float one_minus_cos)
{
	int k;

	for (k = 0; k < n; k++) {
		float u0, u1, x, y, z, m, sn;

		sobol_owen_2d((uint32_t)k, 0x5a17u, &u0, &u1);
		sample_cosine_hemisphere_fast(u0, u1, &x, &y, &z);
		m = (x * x + y * y) * one_minus_cos;
		sn = sqrtf(one_minus_cos * (2.0f - m));
		points[k].x = x * sn;
		points[k].y = y * sn;
		points[k].axial = 1.0f - m;
	}
}

void sun_disc_rotations(float rotation[SUN_DISC_ROTATIONS][2])
{
	int k;

	for (k = 0; k < SUN_DISC_ROTATIONS; k++) {
		double a = 2.0 * PI * ((double)k + 0.5) / SUN_DISC_ROTATIONS;

		rotation[k][0] = (float)cos(a);
		rotation[k][1] = (float)sin(a);
	}
}
