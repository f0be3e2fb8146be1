/*
 * skin_specular.h - the skin specular: Kelemen & Szirmay-Kalos ("A
 * Microfacet Based Coupled Specular-Matte BRDF Model with Importance
 * Sampling", Eurographics 2001) with a Beckmann lobe, as d'Eon & Luebke
 * 2007 (GPU Gems 3 ch. 14) and three.js's KS_Skin_Specular use it
 * (SHADING-REFERENCE 1.7), never blurred:
 *
 *   h = L + V, H = h / |h|
 *   F = Schlick, F0 = 0.028 (IOR 1.4): F = b^5 + F0 (1 - b^5), b = 1 - V.H
 *   spec = N.L rho_s max(D(N.H, m) F / h.h, 0)        for N.L > 0, else 0
 *
 * D is Beckmann without the 1/pi (rho_s absorbs it), in the form without
 * acos and tan (SHADING-REFERENCE 1.7 [I]): with c = N.H,
 *   D = exp((c^2 - 1) / (m^2 c^2)) / (m^2 c^4),
 * or, by option, the Blinn-Phong lobe of the same width: exponent
 * e = 2 / m^2 - 2 (Walter, Marschner, Li & Torrance, "Microfacet Models
 * for Refraction through Rough Surfaces", EGSR 2007, sec. 5.2) and
 * D = (e + 2) / 2 c^e, which has Beckmann's peak 1 / m^2 at c = 1.
 *
 * Guards (SHADING-REFERENCE 8.2): m >= 1e-3; D = 0 for c^2 < 1e-8, where
 * exp underflows long before c^4 would (at m = 2, exp(-2.5e7)); V.H
 * clamped to [0, 1]; h.h floored at 0.01 (the 1/h.h of Kelemen's
 * geometry term grows without bound as L -> -V at grazing angles); no
 * specular unless both N.L > 0 and N.V > 0 (a mapped normal can face
 * away from the viewer at a silhouette, where L = -V would leave h = 0
 * with N.L near 1).  With both positive, N.L <= N.h <= |h|, so spec <=
 * rho_s D F / |h| while h.h >= 0.01 and spec <= rho_s D F |h| / 0.01
 * below it: spec <= 10 rho_s max D (skin_specular_bound()), finite and
 * never NaN for any input.  Beckmann's D peaks at 1 / m^2 (c = 1) for
 * m^2 <= 1/2, and beyond at c^2 = 1 / (2 m^2) with 4 m^2 exp(1/m^2 - 2)
 * (d/dx of x^2 exp((1 - x) / m^2) / m^2, x = 1 / c^2, vanishes at
 * x = 2 m^2); the Blinn-Phong lobe peaks at (e + 2) / 2.
 */
#ifndef LT_SKIN_SPECULAR_H
#define LT_SKIN_SPECULAR_H

#include "core/vec.h"
#include "render/skin_params.h"

#define SKIN_SPEC_MIN_ROUGHNESS 1e-3
#define SKIN_SPEC_MIN_HH 0.01

/* Beckmann D(c, m) without 1/pi (0 for c <= 0 or non-finite). */
double skin_beckmann(double ndoth, double m);
/* The Blinn-Phong lobe equivalent to Beckmann m, without 1/pi. */
double skin_blinn_phong_lobe(double ndoth, double m);
/* Schlick's Fresnel with V.H clamped to [0, 1]. */
double skin_fresnel_schlick(double vdoth, double f0);
/* An upper bound of skin_specular_ks() for any input: 10 rho_s times the lobe's peak. */
double skin_specular_bound(const struct skin_specular_params *sp);
/* The specular reflected fraction of E_sun (white; unit vectors n, l, v). */
float skin_specular_ks(struct vec3 n, struct vec3 l, struct vec3 v, const struct skin_specular_params *sp);

#endif
