/* skin_specular.c - Kelemen/Szirmay-Kalos with a Beckmann (or Blinn-Phong) lobe (see skin_specular.h). */
#include <math.h>
#include "render/skin_specular.h"

static double roughness(double m)
{
	return m >= SKIN_SPEC_MIN_ROUGHNESS ? m : SKIN_SPEC_MIN_ROUGHNESS;	/* also NaN */
}

double skin_beckmann(double ndoth, double m)
{
	double c2 = ndoth * ndoth, m2;

	if (!(ndoth > 0.0) || !(c2 >= 1e-8))
		return 0.0;
	if (c2 > 1.0)
		c2 = 1.0;
	m = roughness(m);
	m2 = m * m;
	return exp((c2 - 1.0) / (m2 * c2)) / (m2 * c2 * c2);
}

double skin_blinn_phong_lobe(double ndoth, double m)
{
	double e;

	if (!(ndoth > 0.0))
		return 0.0;
	m = roughness(m);
	e = 2.0 / (m * m) - 2.0;
	if (e < 0.0)	/* m > 1: wider than Blinn-Phong can be; the flat lobe */
		e = 0.0;
	return (e + 2.0) / 2.0 * pow(ndoth < 1.0 ? ndoth : 1.0, e);
}

double skin_fresnel_schlick(double vdoth, double f0)
{
	double b = 1.0 - (vdoth > 0.0 ? (vdoth < 1.0 ? vdoth : 1.0) : 0.0), b5 = b * b * b * b * b;

	return b5 + f0 * (1.0 - b5);
}

float skin_specular_ks(struct vec3 n, struct vec3 l, struct vec3 v, const struct skin_specular_params *sp)
{
	double ndl = v3_dot(n, l), hh, d, f, s;
	struct vec3 h = v3_add(l, v), hn;

	if (!(ndl > 0.0) || !(v3_dot(n, v) > 0.0f))
		return 0.0f;
	hh = v3_dot(h, h);
	if (!isfinite(hh))
		return 0.0f;
	hn = v3_normalize_or(h, n);
	d = sp->lobe == SKIN_LOBE_BLINN_PHONG ? skin_blinn_phong_lobe(v3_dot(n, hn), sp->roughness)
					      : skin_beckmann(v3_dot(n, hn), sp->roughness);
	f = skin_fresnel_schlick(v3_dot(v, hn), sp->f0);
	s = ndl * sp->brightness * d * f / (hh > SKIN_SPEC_MIN_HH ? hh : SKIN_SPEC_MIN_HH);
	return s > 0.0 && isfinite(s) ? (float)s : 0.0f;
}

double skin_specular_bound(const struct skin_specular_params *sp)
{
	double m = roughness(sp->roughness), m2 = m * m, peak;

	if (sp->lobe == SKIN_LOBE_BLINN_PHONG)
		peak = m <= 1.0 ? 1.0 / m2 : 1.0;	/* (e + 2) / 2 with e = max(2 / m^2 - 2, 0) */
	else
		peak = m2 <= 0.5 ? 1.0 / m2 : 4.0 * m2 * exp(1.0 / m2 - 2.0);
	return 10.0 * sp->brightness * peak;
}
