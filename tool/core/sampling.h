/*
 * sampling.h - deterministic low-discrepancy sampling with no shared state.
 *
 * The first two dimensions of the Sobol sequence, Owen-scrambled with the
 * hash-based nested uniform scramble of Burley 2020 ("Practical Hash-based
 * Owen Scrambling", JCGT 9(4)), seeded per texel by hash_combine(), so every
 * texel gets an independent, well-stratified point set and a result never
 * depends on which thread computed it.
 */
#ifndef LT_SAMPLING_H
#define LT_SAMPLING_H

#include <math.h>
#include <stdint.h>

/* A 32-bit integer hash with good avalanche (lowbias32, C. Wellons 2018). */
static inline uint32_t hash_u32(uint32_t x)
{
	x ^= x >> 16;
	x *= 0x7feb352dU;
	x ^= x >> 15;
	x *= 0x846ca68bU;
	x ^= x >> 16;
	return x;
}

static inline uint32_t hash_combine(uint32_t seed, uint32_t v)
{
	return hash_u32(seed ^ (v + 0x9e3779b9U + (seed << 6) + (seed >> 2)));
}

/*
 * Point i of an Owen-scrambled 2D Sobol set for 'seed', as 32-bit fixed
 * point; sobol_owen_2d() gives the same point in [0, 1).
 */
void sobol_owen_2d_bits(uint32_t i, uint32_t seed, uint32_t *x, uint32_t *y);

/* 32-bit fixed point to [0, 1) in float (24 bits, so never 1.0f). */
static inline float fixed_to_unit(uint32_t x)
{
	return (float)(x >> 8) * (1.0f / 16777216.0f);
}

/*
 * Point i of an Owen-scrambled 2D Sobol set for 'seed'.  The index is
 * shuffled too (Burley 2020, sec. 4), so any prefix of n points is a
 * stratified set.  Outputs in [0, 1).
 */
void sobol_owen_2d(uint32_t i, uint32_t seed, float *u0, float *u1);

/*
 * Cosine-weighted direction on the hemisphere around +z from (u0, u1):
 * Shirley-Chiu concentric disk, then Malley's method (lifted to the
 * hemisphere), which keeps the stratification of the input points.
 */
void sample_cosine_hemisphere(float u0, float u1, float *x, float *y, float *z);

/*
 * The same map without libm: the concentric map's angle always lies in
 * [-pi/4, pi/4] about an axis, where short polynomials give sin and cos to
 * within 2e-7 (Taylor to degree 9 / 8).  This is the hot path of the bake,
 * so it has no branch: selects only, and the centre (a = b = 0, the
 * ratio 0 / 0) divides by 1 instead, giving r = 0, the pole (0, 0, 1).
 * A loop of it vectorises ('#pragma omp simd', bake/ao.c); its values are
 * those of the scalar code, operation for operation.
 */
static inline void sample_cosine_hemisphere_fast(float u0, float u1, float *x, float *y, float *z)
{
	const float quarter_pi = 0.78539816339744830962f;
	float a = 2.0f * u0 - 1.0f, b = 2.0f * u1 - 1.0f;
	int swap = !(a * a > b * b);
	float r = swap ? b : a, num = swap ? a : b, den = r != 0.0f ? r : 1.0f;
	float t = quarter_pi * (num / den);	/* in [-pi/4, pi/4] */
	float t2 = t * t, s, c, d2;

	s = t * (1.0f - t2 * (1.0f / 6.0f - t2 * (1.0f / 120.0f - t2 * (1.0f / 5040.0f - t2 * (1.0f / 362880.0f)))));
	c = 1.0f - t2 * (0.5f - t2 * (1.0f / 24.0f - t2 * (1.0f / 720.0f - t2 * (1.0f / 40320.0f))));
	/* angle = t about +x, or pi/2 - t about +y */
	*x = r * (swap ? s : c);
	*y = r * (swap ? c : s);
	d2 = 1.0f - (*x * *x + *y * *y);
	*z = sqrtf(d2 > 0.0f ? d2 : 0.0f);
}

#endif
