/*
 * shade_models.h - what shading.c dispatches to: one entry point per model
 * and the building blocks the tests check against SHADING-REFERENCE.md.
 *
 * Every function here takes a shade_point, which shading.c has already
 * made safe: unit, finite vectors, N.L and N.V in [-1, 1], texels in
 * [0, 1]; what the model does not name in shading_needs() holds a fixed
 * stand-in (V = N, N's own frame, white texels).  So the models only guard
 * their own hazards (a degenerate half vector, sqrt of a rounding-negative,
 * pow at 0), each where it arises.
 */
#ifndef LT_SHADE_MODELS_H
#define LT_SHADE_MODELS_H

#include "render/shading.h"

struct shade_point {
	struct vec3 n, t, b, v, l;	/* unit and finite */
	struct vec3 g;			/* the normal before normal mapping (SHADING_NEEDS_NG), else n */
	float nl, nv;			/* dot(n, l), dot(n, v), in [-1, 1] */
	float albedo[3], specular[3], mask;	/* in [0, 1] */
	float u, v_coord;		/* finite */
	int mask_given;
};

/*
 * Clamps written as comparisons, which compile to minss / maxss: glibc's
 * fminf / fmaxf are function calls at -O2 (they must order NaN), and these
 * run several times per shading point.  NaN fails every comparison, so it
 * maps to lo, as fmaxf(NaN, lo) would.
 */
static inline float shade_clamp(float x, float lo, float hi)
{
	return x > lo ? (x < hi ? x : hi) : lo;
}

static inline float shade_max(float x, float lo)
{
	return x > lo ? x : lo;
}

static inline float shade_unit(float x)
{
	return shade_clamp(x, 0.0f, 1.0f);
}

static inline float shade_cos(float x)
{
	return shade_clamp(x, -1.0f, 1.0f);
}

/* shade_standard.c */
void shade_lambert(const struct shade_point *p, struct shade_output *out);
void shade_wrap(const struct shading_wrap *w, const struct shade_point *p, struct shade_output *out);
void shade_blinn_phong(const struct shading_blinn_phong *bp, const struct shade_point *p,
		       struct shade_output *out);
/* (e + 8) / 8 * (N.H)^e, the normalised lobe in the talk's units; 0 when L = -V. */
float shade_blinn_phong_lobe(float exponent, struct vec3 n, struct vec3 v, struct vec3 l);
float shade_blinn_phong_bound(const struct shading_blinn_phong *bp);

/* shade_hair.c */
void shade_hair(const struct shading_hair *h, const struct shade_point *p, struct shade_output *out);
/* Scheuermann's StrandSpecular(T, V, L, e): smoothstep(-1, 0, T.H) * sin(T, H)^e. */
float shade_hair_strand_specular(struct vec3 t, struct vec3 v, struct vec3 l, float exponent);
/* Scheuermann's ShiftTangent: normalize(T + shift * N), or T if that is degenerate. */
struct vec3 shade_hair_shift_tangent(struct vec3 t, struct vec3 n, float shift);
/* The secondary lobe's sparkle mask in [0, 1]: value noise over texture space. */
float shade_hair_noise(const struct shading_hair *h, float u, float v);
float shade_hair_bound(const struct shading_hair *h);
float shade_hair_horizon(const struct shading_hair *h);

/* shade_cloth.c */
void shade_cloth(const struct shading_cloth *c, const struct shade_point *p, struct shade_output *out);
/* Hable's ClothMultiplier for a V.N (saturated first, as OurCloth() does). */
float shade_cloth_multiplier(const struct shading_cloth *c, float vdotn);
float shade_cloth_bound(const struct shading_cloth *c);
void shade_sheen(const struct shading_sheen *s, const struct shade_point *p, struct shade_output *out);
float shade_sheen_alpha(float roughness);
float shade_sheen_d_charlie(float alpha, float nh);
float shade_sheen_lambda(float alpha, float cos_theta);
float shade_sheen_v_charlie(float alpha, float nv, float nl);
float shade_sheen_v_neubelt(float nv, float nl);
float shade_sheen_bound(const struct shading_sheen *s);

/* shade_skin.c: every skin.* model (the texture-space ones: their specular alone) */
void shade_skin(const struct skin_params *sp, enum shading_model m, const struct shade_point *p,
		struct shade_output *out);
void shade_skin_bound(const struct skin_params *sp, enum shading_model m, float *direct_max,
		      float *ambient_scale_max);

#endif
