/*
 * sun_disc.h - directions towards points of the sun's disc, for every
 * shadow ray the render casts (camera samples in render.c, lightmap
 * texels in skin_light.c), so both see the same soft sun.
 *
 * The points are one Owen-scrambled Sobol set per render, uniform over
 * the cone of the disc's angular radius; each pixel or texel turns the
 * set by one of SUN_DISC_ROTATIONS angles a hash of its index picks,
 * which keeps the set's strata (a rotation keeps areas) and costs four
 * multiplications a ray.  Everything is a function of the set's size, the
 * diameter and the index, so results do not depend on threads.
 */
#ifndef LT_SUN_DISC_H
#define LT_SUN_DISC_H

#include <stdint.h>
#include "core/sampling.h"
#include "core/vec.h"

#define SUN_DISC_ROTATIONS 256

/* A sun, with what its disc samples need. */
struct sun {
	struct vec3 l, t, b;	/* towards its centre; a basis around it */
	float one_minus_cos;	/* 1 - cos of the disc's angular radius (2 sin^2(r / 2): exact for small suns) */
};

/*
 * A point of the disc, ready for any sun of the render's diameter: the
 * in-plane offset (x, y) s and the along-axis part 1 - m of a unit
 * direction (sun_disc_points()).
 */
struct disc_point {
	float x, y, axial;
};

/* The sun towards l (normalised; +Y if l is not a direction) of that angular diameter. */
struct sun sun_make(struct vec3 l, double angular_diameter_deg);
/* 1 - cos of the angular radius of a disc of that diameter. */
float sun_disc_one_minus_cos(double angular_diameter_deg);
/* The set of n points of the disc (one_minus_cos from sun_disc_one_minus_cos()). */
void sun_disc_points(struct disc_point *points, int n, float one_minus_cos);
/* cos, sin of turn k of SUN_DISC_ROTATIONS. */
void sun_disc_rotations(float rotation[SUN_DISC_ROTATIONS][2]);
/* The turn pixel or texel 'index' uses. */
static inline const float *sun_disc_turn(const float rotation[SUN_DISC_ROTATIONS][2], uint32_t index)
{
	return rotation[hash_u32(index) % SUN_DISC_ROTATIONS];
}
/* Point p of the set turned by rot, for this sun: a unit direction. */
static inline struct vec3 sun_disc_dir(const struct sun *sun, const struct disc_point *p, const float *rot)
{
	float x = rot[0] * p->x - rot[1] * p->y, y = rot[1] * p->x + rot[0] * p->y;

	return v3_add(v3_scale(sun->l, p->axial), v3_add(v3_scale(sun->t, x), v3_scale(sun->b, y)));
}

#endif
