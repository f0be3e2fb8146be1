/*
 * test_tonemap.c - Hable's filmic curve against SHADING-REFERENCE 6.1's
 * table, the clamps (NaN, negative, Inf), exposure, and the preset loader.
 *
 * Tolerance: the table is y = f(2x) / f(11.2) in double to 6 digits; the
 * float curve is a rational of about ten operations, each within 6e-8
 * relative, then the subtraction of E/F = 0.0667 (absolute error ~1e-8),
 * over f(W) = 0.725: well inside 1e-6 once the table's own rounding
 * (5e-7) is added.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "render/tonemap.h"
#include "expect_at.h"
#include "presets.h"
#include "scratch.h"
#include "test.h"

static const char blog_preset[] =
	"[filmic]\n"
	"shoulder_strength = 0.15\n"
	"linear_strength = 0.50\n"
	"linear_angle = 0.10\n"
	"toe_strength = 0.20\n"
	"toe_numerator = 0.02\n"
	"toe_denominator = 0.30\n"
	"linear_white = 11.2\n"
	"exposure_bias = 2.0\n";

static struct tonemap shipped(void)
{
	struct tonemap tm;
	struct error err = ERROR_INIT;

	CHECK_OK(tonemap_load(NULL, &tm, &err), &err);
	return tm;
}

/* SHADING-REFERENCE 6.1, blog set with bias 2. */
static void reference_table(void)
{
	static const double x[8] = { 0.05, 0.18, 0.5, 1, 2, 4, 5.6, 11.2 };
	static const double y[8] = { 0.037929, 0.128338, 0.304301, 0.492919, 0.713238, 0.918030,
				     1.0, 1.125574 };
	struct tonemap tm = shipped();
	int i;

	CHECK_NEAR(1.0 / tm.white_scale, 0.725129, 1e-6);	/* f(W), SHADING-REFERENCE 6.1 */
	for (i = 0; i < 8; i++)
		CHECK_NEAR(tonemap_curve(&tm, (float)x[i]), y[i], 1e-6);
}

/* tonemap_apply clamps to [0, 1]: 5.6 and above are white, the poles are never reached. */
static void apply_clamps(void)
{
	struct tonemap tm = shipped();
	float px[] = { 0.18f, 5.6f, 11.2f, 1e30f, INFINITY, NAN, -0.1247f, -1.0f, -INFINITY, 0.0f, 1e-30f, 2.0f };
	size_t i, n = sizeof(px) / sizeof(px[0]);

	tonemap_apply(&tm, px, n / 3, 0.0f);
	CHECK_NEAR(px[0], 0.128338, 1e-6);
	CHECK_NEAR(px[1], 1.0, 1e-6);
	CHECK(px[2] == 1.0f && px[3] == 1.0f && px[4] == 1.0f);
	CHECK(px[5] == 0.0f);					/* NaN */
	CHECK(px[6] == 0.0f && px[7] == 0.0f && px[8] == 0.0f);	/* at the blog set's pole, and below */
	CHECK(px[9] == 0.0f);
	CHECK(px[10] >= 0.0f && px[10] < 1e-6f);
	CHECK_NEAR(px[11], 0.713238, 1e-6);
	for (i = 0; i < n; i++)
		CHECK(px[i] >= 0.0f && px[i] <= 1.0f);
}

/* +1 EV doubles the input; the curve rises everywhere on [0, W]. */
static void exposure_and_monotone(void)
{
	struct tonemap tm = shipped();
	float a[3] = { 0.25f, 1.0f, 2.0f }, b[3] = { 0.25f, 1.0f, 2.0f }, prev = 0.0f;
	int i;

	tonemap_apply(&tm, a, 1, 1.0f);
	CHECK_NEAR(a[0], tonemap_curve(&tm, 0.5f), 1e-6);
	CHECK_NEAR(a[1], tonemap_curve(&tm, 2.0f), 1e-6);
	CHECK_NEAR(a[2], tonemap_curve(&tm, 4.0f), 1e-6);
	tonemap_apply(&tm, b, 1, -2.0f);
	CHECK_NEAR(b[2], tonemap_curve(&tm, 0.5f), 1e-6);
	for (i = 1; i <= 5600; i++) {
		float y = tonemap_curve(&tm, (float)i / 1000.0f);

		CHECK(y >= prev);
		prev = y;
	}
}

/*
 * The metering's inverse: the stops that bring a scene value to a display
 * value.  Checked against the closed form: f(y) = r with r = t f(W) + E/F
 * in the uncancelled curve is the quadratic (1 - r) A y^2 + (C - r) B y +
 * D (E - r F) = 0 in y = bias 2^EV x, solved in double.  The bisection
 * runs to 2^-64 of [0, W / bias] and the curve in float (a relative 1e-6,
 * SHADING-REFERENCE's table tolerance above), whose slope near grey is
 * ~0.3 per unit of y: 1e-5 in stops is ample and 1e-3 would already miss
 * a wrong bias.
 */
static void exposure_for_inverts_the_curve(void)
{
	struct tonemap tm = shipped();
	double targets[3] = { 0.05, 0.18, 0.9 }, scenes[3] = { 0.18 * 4.997502, 1.0, 0.01 };
	int i, j;

	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++) {
			double t = targets[i], x = scenes[j], r = t / tm.white_scale + tm.e / tm.f;
			double qa = (1.0 - r) * tm.a, qb = (tm.c - r) * tm.b, qc = tm.d * (tm.e - r * tm.f);
			double y = (-qb + sqrt(qb * qb - 4.0 * qa * qc)) / (2.0 * qa);
			double ev = tonemap_exposure_for(&tm, x, t);
			float v[3] = { (float)x, (float)x, (float)x };

			CHECK_NEAR(ev, log2(y / (tm.exposure_bias * x)), 1e-5);
			tonemap_apply(&tm, v, 1, (float)ev);
			CHECK_NEAR(v[0], t, 1e-5);
		}
	/* the standard rig's grey card: -1.77 stops (docs/render.md) */
	CHECK_NEAR(tonemap_exposure_for(&tm, 0.18 * 4.997502, 0.18), -1.772, 0.0005);
	CHECK(tonemap_exposure_for(&tm, 0.0, 0.18) == 0.0);
	CHECK(tonemap_exposure_for(&tm, 1.0, 1.0) == 0.0);
	CHECK(tonemap_exposure_for(&tm, NAN, 0.18) == 0.0);
}

/* The GDC slide set loads too: f(W) = 0.867301 (SHADING-REFERENCE 6.1). */
static void gdc_set(void)
{
	const char *path = scratch_file("gdc.ini",
		"[filmic]\nshoulder_strength = 0.22\nlinear_strength = 0.30\nlinear_angle = 0.10\n"
		"toe_strength = 0.20\ntoe_numerator = 0.01\ntoe_denominator = 0.30\n"
		"linear_white = 11.2\nexposure_bias = 2\n");
	struct tonemap tm;
	struct error err = ERROR_INIT;

	CHECK_OK(tonemap_load(path, &tm, &err), &err);
	CHECK_NEAR(1.0 / tm.white_scale, 0.867301, 1e-6);
}

/* A scratch preset fails with "PATH:LINE: ..." mentioning word. */
static void expect_error(const char *text, int line, const char *word)
{
	const char *path = scratch_file("bad.ini", text);
	struct tonemap tm;
	struct error err = ERROR_INIT;

	CHECK(tonemap_load(path, &tm, &err) == -1);
	expect_at(&err, path, line, word);
}

static void load_errors(void)
{
	char text[1024];

	expect_error("[filmic]\nshoulder_strength = 0.15\n", 0, "missing linear_strength");
	expect_error("[filmc]\n", 1, "unknown section '[filmc]'");
	expect_error("shoulder_strength = 0.15\n", 1, "outside [filmic]");
	snprintf(text, sizeof(text), "%slinear_whte = 3\n", blog_preset);
	expect_error(text, 10, "unknown key 'linear_whte'");
	snprintf(text, sizeof(text), "%slinear_white = big\n", blog_preset);
	expect_error(text, 10, "linear_white 'big' is not a number");
	/* E > C F: the curve dips below 0 from x = 0 (its derivative starts negative) */
	snprintf(text, sizeof(text), "%stoe_numerator = 0.05\n", blog_preset);
	expect_error(text, 0, "the curve must rise");
	snprintf(text, sizeof(text), "%sexposure_bias = 0\n", blog_preset);
	expect_error(text, 0, "exposure_bias must be positive");
}

int main(int argc, char **argv)
{
	static const struct test_case cases[] = {
		T(reference_table), T(apply_clamps), T(exposure_and_monotone), T(gdc_set), T(exposure_for_inverts_the_curve),
		T(load_errors),
	};
	int rc;

	presets_find("tonemap/filmic.ini");
	scratch_open("test_tonemap");
	rc = test_main("tonemap", cases, (int)(sizeof(cases) / sizeof(cases[0])), argc, argv);
	scratch_close();
	return rc;
}
