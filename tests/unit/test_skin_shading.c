/*
 * test_skin_shading.c - the per-point skin functions: bent and blended
 * normals (Hable 2010), the Kelemen/Szirmay-Kalos specular with its
 * Beckmann and Blinn-Phong lobes, and the albedo's pre/post-scatter
 * factors, against their formulas and on the hard cases.
 *
 * Test vectors: Beckmann(0.9, 0.3) = 1.24992 and the KS value 0.012691
 * for N = z, L = norm(.3,.2,1), V = norm(-.2,0,1), m = 0.3, rho_s = 0.18
 * (SHADING-REFERENCE 1.7 and shading-scripts/vectors.py), to half a unit
 * in their last digit.  The acos/tan form of Beckmann is the same
 * function (tan^2 = (1 - c^2) / c^2), so the two agree to rounding.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "core/sampling.h"
#include "render/skin_albedo.h"
#include "render/skin_normals.h"
#include "render/skin_specular.h"
#include "test.h"

static struct vec3 unit(float x, float y, float z)
{
	return v3_normalize_or(v3(x, y, z), v3(0, 0, 1));
}

static int in_unit(const float o[3])
{
	return o[0] >= 0.0f && o[0] <= 1.0f && o[1] >= 0.0f && o[1] <= 1.0f && o[2] >= 0.0f && o[2] <= 1.0f;
}

static void test_bent_normals(void)
{
	static const double f[3] = { 0.8, 0.3, 0.2 }, zero[3] = { 0, 0, 0 }, one[3] = { 1, 1, 1 };
	struct vec3 g = v3(0, 0, 1), n = unit(0.5f, 0, 1), l = unit(-0.6f, 0, 0.4f);
	float o[3];
	int c;

	/* factors 0: the normal map's N.L in every channel; 1: the geometry's */
	skin_bent_normals(n, g, l, zero, o);
	for (c = 0; c < 3; c++)
		CHECK_NEAR(o[c], fmaxf(v3_dot(n, l), 0.0f), 1e-6);
	skin_bent_normals(n, g, l, one, o);
	for (c = 0; c < 3; c++)
		CHECK_NEAR(o[c], v3_dot(g, l), 1e-6);
	/* per channel: normalize(lerp(N, G, f)).L, red nearest the geometry */
	skin_bent_normals(n, g, l, f, o);
	for (c = 0; c < 3; c++) {
		struct vec3 nc = v3_normalize_or(v3_add(v3_scale(n, 1.0f - (float)f[c]), v3_scale(g, (float)f[c])), g);
		CHECK_NEAR(o[c], fmaxf(v3_dot(nc, l), 0.0f), 1e-6);
	}
	/* the light on G's side: G.L > N.L here, so red > green > blue */
	CHECK(v3_dot(g, l) > v3_dot(n, l) && o[0] > o[1] && o[1] > o[2]);
	/* opposite normals lerp through zero at f = 0.5: falls back to G, stays in [0, 1] */
	{
		static const double half[3] = { 0.5, 0.5, 0.5 };
		skin_bent_normals(v3(0, 0, -1), g, v3(0, 0, 1), half, o);
		CHECK_NEAR(o[0], 1.0, 1e-6);
	}
}

static void test_blended_normals(void)
{
	static const double f[3] = { 0.8, 0.3, 0.2 };
	struct vec3 g = v3(0, 0, 1), n = unit(0.8f, 0, 0.3f), l = unit(-1, 0, 0.25f);
	float o[3], dn, dg;
	int c;

	dn = fmaxf(v3_dot(n, l), 0.0f);
	dg = fmaxf(v3_dot(g, l), 0.0f);
	skin_blended_normals(n, g, l, f, o);
	for (c = 0; c < 3; c++)
		CHECK_NEAR(o[c], dn + (float)f[c] * (dg - dn), 1e-6);
	/* the talk: red can be lit where N.L is 0 (here N faces away from L) ... */
	CHECK(dn == 0.0f && o[0] > 0.0f);
	/* ... but if N.L > 0, red gets at least (1 - f_R) N.L */
	n = unit(-0.3f, 0, 1);
	skin_blended_normals(n, g, l, f, o);
	dn = v3_dot(n, l);
	CHECK(dn > 0.0f && o[0] >= (1.0f - 0.8f) * dn - 1e-6f);
}

/* Zero, NaN, Inf and opposite vectors, and wild factors: always in [0, 1]. */
static void test_normals_hazards(void)
{
	const struct vec3 bad[] = { { 0, 0, 0 }, { NAN, 0, 1 }, { INFINITY, 0, 0 }, { 0, 0, -1 }, { 0, 0, 1 },
				    { 1e-30f, 0, 0 }, { 3e38f, 3e38f, 0 } };
	const double factors[][3] = { { 0.8, 0.3, 0.2 }, { NAN, -1, 7 }, { 0.5, 0.5, 0.5 } };
	int a, b, c, k, bad_count = 0, n = (int)(sizeof(bad) / sizeof(bad[0]));
	float o[3];

	for (a = 0; a < n; a++)
		for (b = 0; b < n; b++)
			for (c = 0; c < n; c++)
				for (k = 0; k < 3; k++) {
					skin_bent_normals(bad[a], bad[b], bad[c], factors[k], o);
					bad_count += !in_unit(o);
					skin_blended_normals(bad[a], bad[b], bad[c], factors[k], o);
					bad_count += !in_unit(o);
				}
	CHECK(bad_count == 0);
	/* factors outside [0, 1] are clamped (NaN to 0): 7, -1, NaN act as 1, 0, 0 */
	{
		static const double wild[3] = { 7, -1, NAN }, tame[3] = { 1, 0, 0 };
		struct vec3 nn = unit(0.8f, 0, 0.3f), g = v3(0, 0, 1), l = unit(-1, 0, 0.25f);
		float o2[3];
		skin_blended_normals(nn, g, l, wild, o);
		skin_blended_normals(nn, g, l, tame, o2);
		CHECK(!memcmp(o, o2, sizeof(o)));
		skin_bent_normals(nn, g, l, wild, o);
		skin_bent_normals(nn, g, l, tame, o2);
		CHECK(!memcmp(o, o2, sizeof(o)));
	}
}

static void test_beckmann(void)
{
	double c;

	CHECK_NEAR(skin_beckmann(0.9, 0.3), 1.24992, 5e-6);
	CHECK_NEAR(skin_beckmann(1.0, 0.3), 1.0 / 0.09, 1e-9);	/* peak 1 / m^2 */
	for (c = 0.05; c < 1.0; c += 0.05) {
		double a = acos(c), ref = exp(-tan(a) * tan(a) / 0.09) / (0.09 * pow(c, 4));
		CHECK_NEAR(skin_beckmann(c, 0.3), ref, 1e-9 * ref + 1e-300);
	}
	CHECK(skin_beckmann(0.0, 0.3) == 0.0 && skin_beckmann(-0.5, 0.3) == 0.0 && skin_beckmann(NAN, 0.3) == 0.0);
	CHECK(skin_beckmann(1e-5, 0.3) == 0.0);	/* below the c^2 guard: exp long underflowed */
	CHECK(isfinite(skin_beckmann(1.0, 0.0)) && skin_beckmann(1.0, 0.0) == 1e6);	/* m floored at 1e-3 */
	/* the Blinn-Phong lobe of the same width: same peak, same shape near it (both exp(-theta^2 / m^2)) */
	CHECK_NEAR(skin_blinn_phong_lobe(1.0, 0.3), 1.0 / 0.09, 1e-9);
	c = cos(0.1 * 0.3);
	CHECK_NEAR(skin_blinn_phong_lobe(c, 0.3) / skin_beckmann(c, 0.3), 1.0, 0.01);
	CHECK(skin_blinn_phong_lobe(0.5, 1.5) == 1.0);	/* m > 1: the flat lobe (e + 2) / 2 = 1 */
}

static void test_fresnel(void)
{
	CHECK_NEAR(skin_fresnel_schlick(1.0, 0.028), 0.028, 1e-12);
	CHECK_NEAR(skin_fresnel_schlick(0.0, 0.028), 1.0, 1e-12);
	CHECK_NEAR(skin_fresnel_schlick(0.5, 0.028), 0.03125 + 0.028 * (1 - 0.03125), 1e-12);
	CHECK_NEAR(skin_fresnel_schlick(1.0 + 1e-7, 0.028), 0.028, 1e-12);	/* clamped, not negative */
	CHECK_NEAR(skin_fresnel_schlick(-0.2, 0.028), 1.0, 1e-12);
}

static void test_ks_specular(void)
{
	struct skin_specular_params sp = { 0.3, 0.18, 0.028, SKIN_LOBE_BECKMANN };
	struct vec3 n = v3(0, 0, 1);
	const double bound = 10.0 * 0.18 / (0.3 * 0.3);	/* skin_specular_bound(): m^2 < 1/2 */
	uint32_t h = 12345;
	int i, bad = 0;
	float worst = 0.0f;

	CHECK_NEAR(skin_specular_ks(n, unit(0.3f, 0.2f, 1), unit(-0.2f, 0, 1), &sp), 0.012691, 5e-7);
	CHECK(skin_specular_ks(n, unit(0.3f, 0, -1), unit(0, 0, 1), &sp) == 0.0f);	/* N.L < 0 */
	CHECK(skin_specular_ks(n, v3(1, 0, 0), unit(0, 0, 1), &sp) == 0.0f);		/* N.L = 0 */
	/* L = -V at grazing: h -> 0 */
	CHECK(skin_specular_ks(n, unit(1, 0, 1e-4f), unit(-1, 0, 1e-4f), &sp) <= bound);
	CHECK(skin_specular_ks(v3(NAN, 0, 1), unit(0, 0, 1), unit(0, 0, 1), &sp) == 0.0f);
	/* the viewer below the (mapped) normal's surface, L = -V: h = 0 with N.L = 0.8 */
	CHECK(skin_specular_ks(n, unit(0.6f, 0, 0.8f), unit(-0.6f, 0, -0.8f), &sp) == 0.0f);
	CHECK_NEAR(skin_specular_bound(&sp), bound, 1e-12);
	{
		/* rough lobes peak below N.H = 1: the bound follows (4 m^2 exp(1/m^2 - 2) at m = 2) */
		struct skin_specular_params rough = { 2.0, 1.0, 0.028, SKIN_LOBE_BECKMANN };
		double c, peak = 0.0;
		for (c = 0.01; c <= 1.0; c += 1e-4)
			peak = fmax(peak, skin_beckmann(c, 2.0));
		CHECK_NEAR(peak, 16.0 * exp(0.25 - 2.0), 1e-6);
		CHECK_NEAR(skin_specular_bound(&rough), 10.0 * 16.0 * exp(0.25 - 2.0), 1e-9);
		rough.lobe = SKIN_LOBE_BLINN_PHONG;
		CHECK(skin_specular_bound(&rough) == 10.0);
	}
	/* random unit directions, both lobes: finite, >= 0, within 10 rho_s / m^2 */
	for (i = 0; i < 20000; i++) {
		float u[6], s;
		int k;
		for (k = 0; k < 6; k++) {
			h = hash_u32(h + 0x9e3779b9U);
			u[k] = (float)(h >> 8) / 8388608.0f - 1.0f;
		}
		sp.lobe = i & 1 ? SKIN_LOBE_BLINN_PHONG : SKIN_LOBE_BECKMANN;
		s = skin_specular_ks(n, unit(u[0], u[1], u[2]), unit(u[3], u[4], u[5]), &sp);
		if (!(s >= 0.0f && s <= bound))
			bad++;
		worst = fmaxf(worst, s);
	}
	CHECK(bad == 0 && worst > 0.0f);
}

static void test_albedo_mix(void)
{
	static const float a[4] = { 0.0f, 0.25f, 0.6f, 1.0f };
	float irr[12], d[3];
	int i, k;

	for (k = 0; k < 3; k++) {
		double mix = 0.5 * k;	/* 0, 0.5, 1 */
		for (i = 0; i < 4; i++)
			CHECK_NEAR(skin_albedo_factor(a[i], mix) * skin_albedo_factor(a[i], 1.0 - mix), a[i], 1e-6);
	}
	CHECK(skin_albedo_factor(0.0f, 0.0) == 1.0f);	/* pow(0, 0) = 1: mix 0 leaves black texels' light */
	CHECK_NEAR(skin_albedo_factor(0.25f, 0.5), 0.5, 1e-7);
	CHECK(skin_albedo_factor(NAN, 0.5) == 0.0f && skin_albedo_factor(-1.0f, 0.5) == 0.0f);
	CHECK(skin_albedo_factor(4.0f, 0.5) == 1.0f);
	for (i = 0; i < 12; i++)
		irr[i] = 2.0f;
	{
		const float alb[12] = { 0.25f, 0.25f, 0.25f, 1, 1, 1, 0, 0, 0, NAN, 0.5f, 0.5f };
		skin_albedo_pre_scatter(irr, alb, 4, 0.5);
		CHECK_NEAR(irr[0], 1.0, 1e-6);
		CHECK_NEAR(irr[3], 2.0, 1e-6);
		CHECK(irr[6] == 0.0f && irr[9] == 0.0f && isfinite(irr[10]));
	}
	d[0] = d[1] = d[2] = 1.0f;
	{
		const float alb[3] = { 0.25f, 1.0f, 0.0f };
		skin_albedo_post_scatter(d, alb, 0.0);	/* all after the blur */
		CHECK_NEAR(d[0], 0.25, 1e-7);
		CHECK_NEAR(d[1], 1.0, 1e-7);
		CHECK(d[2] == 0.0f);
	}
}

TEST_MAIN("skin_shading",
	  T(test_bent_normals), T(test_blended_normals), T(test_normals_hazards), T(test_beckmann),
	  T(test_fresnel), T(test_ks_specular), T(test_albedo_mix))
