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

#endif
