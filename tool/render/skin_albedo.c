/* skin_albedo.c - the albedo's pre- and post-scatter factors (see skin_albedo.h). */
#include <math.h>
#include "render/skin_albedo.h"

float skin_albedo_factor(float albedo, double exponent)
{
	/* comparisons, not fminf/fmaxf (libm calls without -ffast-math): the final pass calls this per sample */
	float a = albedo > 0.0f ? (albedo < 1.0f ? albedo : 1.0f) : 0.0f;	/* NaN -> 0 */
	double e = exponent > 0.0 ? (exponent < 1.0 ? exponent : 1.0) : 0.0;

	/* the default mix: the final pass calls this per sample, and sqrt is exact where pow need not be */
	if (e == 0.5)
		return sqrtf(a);
	return (float)pow((double)a, e);
}

void skin_albedo_pre_scatter(float *irradiance, const float *albedo, size_t n, double mix)
{
	size_t i;

	for (i = 0; i < 3 * n; i++)
		irradiance[i] *= skin_albedo_factor(albedo[i], mix);
}

void skin_albedo_post_scatter(float diffuse[3], const float albedo[3], double mix)
{
	int c;

	for (c = 0; c < 3; c++)
		diffuse[c] *= skin_albedo_factor(albedo[c], 1.0 - mix);
}
