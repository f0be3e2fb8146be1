/* vec.h - the few 3-vector operations the stages share (float, by value). */
#ifndef LT_VEC_H
#define LT_VEC_H

#include <math.h>

struct vec3 { float x, y, z; };

static inline struct vec3 v3(float x, float y, float z) { struct vec3 r = { x, y, z }; return r; }
static inline struct vec3 v3_load(const float *p) { return v3(p[0], p[1], p[2]); }
static inline struct vec3 v3_add(struct vec3 a, struct vec3 b) { return v3(a.x + b.x, a.y + b.y, a.z + b.z); }
static inline struct vec3 v3_sub(struct vec3 a, struct vec3 b) { return v3(a.x - b.x, a.y - b.y, a.z - b.z); }
static inline struct vec3 v3_scale(struct vec3 a, float s) { return v3(a.x * s, a.y * s, a.z * s); }
static inline float v3_dot(struct vec3 a, struct vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static inline struct vec3 v3_cross(struct vec3 a, struct vec3 b)
{
	return v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
static inline float v3_length(struct vec3 a) { return sqrtf(v3_dot(a, a)); }
/* Unit vector, or 'fallback' when a is zero or not finite. */
static inline struct vec3 v3_normalize_or(struct vec3 a, struct vec3 fallback)
{
	float len = v3_length(a);
	return (len > 0.0f && isfinite(len)) ? v3_scale(a, 1.0f / len) : fallback;
}

/*
 * An orthonormal basis (t, b) around unit n without branches on n's
 * direction's magnitude: Duff et al. 2017, "Building an Orthonormal Basis,
 * Revisited", JCGT 6(1).
 */
static inline void v3_basis(struct vec3 n, struct vec3 *t, struct vec3 *b)
{
	float sign = copysignf(1.0f, n.z);
	float a = -1.0f / (sign + n.z);
	float c = n.x * n.y * a;
	*t = v3(1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x);
	*b = v3(c, sign + n.y * n.y * a, -n.y);
}

#endif
