/* sampling.c - Owen-scrambled Sobol (2D) and the cosine hemisphere map. */
#include <math.h>
#include "sampling.h"

static uint32_t reverse_bits(uint32_t x)
{
	x = ((x >> 1) & 0x55555555U) | ((x & 0x55555555U) << 1);
	x = ((x >> 2) & 0x33333333U) | ((x & 0x33333333U) << 2);
	x = ((x >> 4) & 0x0f0f0f0fU) | ((x & 0x0f0f0f0fU) << 4);
	x = ((x >> 8) & 0x00ff00ffU) | ((x & 0x00ff00ffU) << 8);
	return (x >> 16) | (x << 16);
}

/* Laine-Karras style permutation with Burley 2020's constants (listing 3). */
static uint32_t laine_karras(uint32_t x, uint32_t seed)
{
	x += seed;
	x ^= x * 0x6c50b47cU;
	x ^= x * 0xb82f1e52U;
	x ^= x * 0xc7afe638U;
	x ^= x * 0x8d22f6e6U;
	return x;
}

static uint32_t nested_uniform_scramble(uint32_t x, uint32_t seed)
{
	return reverse_bits(laine_karras(reverse_bits(x), seed));
}

/* Sobol dimension 1: primitive polynomial x + 1, direction numbers v_k = v_{k-1} ^ (v_{k-1} >> 1). */
static uint32_t sobol_dim1(uint32_t i)
{
	uint32_t r = 0, v = 1U << 31;

	for (; i; i >>= 1, v ^= v >> 1)
		if (i & 1)
			r ^= v;
	return r;
}

void sobol_owen_2d_bits(uint32_t i, uint32_t seed, uint32_t *x, uint32_t *y)
{
	uint32_t idx = nested_uniform_scramble(i, hash_combine(seed, 0x5bd1e995U));

	/* Sobol dimension 0 is van der Corput: the bit-reversed index. */
	*x = nested_uniform_scramble(reverse_bits(idx), hash_combine(seed, 1));
	*y = nested_uniform_scramble(sobol_dim1(idx), hash_combine(seed, 2));
}

void sobol_owen_2d(uint32_t i, uint32_t seed, float *u0, float *u1)
{
	uint32_t x, y;

	sobol_owen_2d_bits(i, seed, &x, &y);
	*u0 = fixed_to_unit(x);
	*u1 = fixed_to_unit(y);
}

void sample_cosine_hemisphere(float u0, float u1, float *x, float *y, float *z)
{
	const float quarter_pi = 0.78539816339744830962f;
	float a = 2.0f * u0 - 1.0f, b = 2.0f * u1 - 1.0f;
	float r, phi, d2;

	if (a == 0.0f && b == 0.0f) {
		*x = *y = 0.0f;
		*z = 1.0f;
		return;
	}
	if (fabsf(a) > fabsf(b)) {
		r = a;
		phi = quarter_pi * (b / a);
	} else {
		r = b;
		phi = 2.0f * quarter_pi - quarter_pi * (a / b);
	}
	*x = r * cosf(phi);
	*y = r * sinf(phi);
	d2 = 1.0f - (*x * *x + *y * *y);
	*z = d2 > 0.0f ? sqrtf(d2) : 0.0f;
}
