/*
 * test_shading.c - the render's shading models against the formulas and
 * test vectors of SHADING-REFERENCE.md (sec. 4 hair, 5 cloth, 8 hazards),
 * their presets and per-material overrides, and the hard cases:
 * every output finite and within the bound each model derives, direct
 * exactly 0 at and below the horizon, lambert and wrap never above albedo.
 *
 * Tolerances.  The references are double-precision evaluations of the
 * same formulas (SHADING-REFERENCE's [I] vectors, or the python lines
 * quoted beside a vector).  A float evaluation of a chain of k operations
 * is within about k * 6e-8 relative; pow(x, e) multiplies x's relative
 * error by e.  So a vector with a lobe of exponent e gets a relative
 * tolerance of (e + 20) * 1e-7, and plain products 1e-6.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "core/sampling.h"
#include "render/shade_models.h"
#include "render/shading.h"
#include "render/skin_normals.h"
#include "render/skin_specular.h"
#include "expect_at.h"
#include "presets.h"
#include "scratch.h"
#include "test.h"

#define REL(x, tol) ((tol) * fabs(x) + 1e-9)

static struct vec3 unit(float x, float y, float z)
{
	return v3_normalize_or(v3(x, y, z), v3(0, 0, 1));
}

/* A plain shading point: N = z, frame x / y, white texels, no mask map. */
static struct shade_input input(struct vec3 l, struct vec3 v)
{
	struct shade_input in;

	memset(&in, 0, sizeof(in));
	in.n = in.ng = v3(0, 0, 1);
	in.t = v3(1, 0, 0);
	in.b = v3(0, 1, 0);
	in.l = l;
	in.v = v;
	in.albedo[0] = in.albedo[1] = in.albedo[2] = 1.0f;
	in.specular[0] = in.specular[1] = in.specular[2] = 1.0f;
	in.mask = 1.0f;
	in.u = 0.25f;
	in.v_coord = 0.75f;
	return in;
}

static void set3(float *d, float a, float b, float c)
{
	d[0] = a, d[1] = b, d[2] = c;
}

static struct shading shipped(enum shading_model m)
{
	struct shading sh;
	struct error err = ERROR_INIT;

	CHECK_OK(shading_init(&sh, m, NULL, NULL, 0, NULL, &err), &err);
	return sh;
}

/* -- names, presets, overrides ------------------------------------------ */

static void names_round_trip(void)
{
	enum shading_model m, back;

	char all[512] = "";

	for (m = MODEL_LAMBERT; m < MODEL_COUNT; m++) {
		CHECK(shading_model_name(m) != NULL);
		CHECK(shading_model_parse(shading_model_name(m), &back) == 0 && back == m);
		CHECK(shading_preset_file(m) != NULL);
		CHECK(shading_is_skin(m) == (m >= MODEL_BUILTIN_COUNT));
		snprintf(all + strlen(all), sizeof(all) - strlen(all), "%s%s", m ? ", " : "", shading_model_name(m));
	}
	CHECK(!strcmp(all, SHADING_MODEL_NAMES));	/* the messages' list is the table's */
	CHECK(!strcmp(shading_model_name(MODEL_BLINN_PHONG), "blinn_phong"));
	CHECK(!strcmp(shading_preset_file(MODEL_SHEEN), "shading/sheen.ini"));
	CHECK(!strcmp(shading_preset_file(MODEL_SKIN_12TAP_COMBINED), "shading/skin.ini"));
	CHECK(shading_model_parse("Lambert", &back) == -1);
	CHECK(shading_model_parse("skin.sog", &back) == 0 && back == MODEL_SKIN_SOG);
	CHECK(shading_model_parse("skin", &back) == -1 && shading_model_parse("skin.", &back) == -1);
	CHECK(shading_model_name(MODEL_COUNT) == NULL);
	/* the four that diffuse in texture space, and no other */
	for (m = MODEL_LAMBERT; m < MODEL_COUNT; m++)
		CHECK(shading_texture_space(m) == (m == MODEL_SKIN_SOG || m == MODEL_SKIN_12TAP_SEPARATE ||
						   m == MODEL_SKIN_12TAP_COMBINED || m == MODEL_SKIN_REFERENCE));
}

/* The shipped presets load and hold the defaults their comments derive. */
static void shipped_presets(void)
{
	struct shading sh;

	sh = shipped(MODEL_LAMBERT);
	CHECK(sh.model == MODEL_LAMBERT);
	sh = shipped(MODEL_WRAP);
	CHECK(sh.wrap.wrap == 1.0f);
	sh = shipped(MODEL_BLINN_PHONG);
	CHECK(sh.blinn_phong.exponent == 32.0f && sh.blinn_phong.specular_scale == 0.04f);
	sh = shipped(MODEL_HAIR);
	CHECK(sh.hair.strand == HAIR_STRAND_V && sh.hair.diffuse_wrap == 0.25f);
	CHECK(sh.hair.primary_shift == 0.13f && sh.hair.secondary_shift == -0.2f);
	CHECK(sh.hair.primary_exponent == 58.0f && sh.hair.secondary_exponent == 15.0f);
	CHECK(sh.hair.primary_color[2] == 1.0f && sh.hair.secondary_color[0] == 0.5f);
	CHECK(sh.hair.mask_desaturation == 0.5f && sh.hair.noise_frequency == 128.0f &&
	      sh.hair.noise_stretch == 8.0f);
	sh = shipped(MODEL_CLOTH);
	CHECK(sh.cloth.rim_scale == 0.5f && sh.cloth.rim_exponent == 2.0f &&
	      sh.cloth.inner_scale == 0.6f && sh.cloth.inner_exponent == 4.0f &&
	      sh.cloth.lambert_scale == 0.6f);
	sh = shipped(MODEL_SHEEN);
	CHECK(sh.sheen.color[1] == 1.0f && sh.sheen.roughness == 0.44f &&
	      sh.sheen.visibility == SHEEN_VISIBILITY_CHARLIE);
}

static void overrides(void)
{
	struct asset_param p[3] = {
		{ "rim_scale", "0.25", 12 }, { "inner_exponent", " 8 ", 13 }, { "lambert_scale", "0", 14 }
	};
	struct asset_param h[2] = { { "strand", "u", 4 }, { "primary_color", "0.5 0.25 1", 5 } };
	struct asset_param s[1] = { { "visibility", "neubelt", 9 } };
	struct shading sh;
	struct error err = ERROR_INIT;

	CHECK_OK(shading_init(&sh, MODEL_CLOTH, NULL, p, 3, "drake.asset", &err), &err);
	CHECK(sh.cloth.rim_scale == 0.25f && sh.cloth.inner_exponent == 8.0f &&
	      sh.cloth.lambert_scale == 0.0f);
	CHECK(sh.cloth.rim_exponent == 2.0f);	/* untouched: from the preset */
	CHECK_OK(shading_init(&sh, MODEL_HAIR, NULL, h, 2, "drake.asset", &err), &err);
	CHECK(sh.hair.strand == HAIR_STRAND_U && sh.hair.primary_color[1] == 0.25f);
	CHECK_OK(shading_init(&sh, MODEL_SHEEN, NULL, s, 1, "drake.asset", &err), &err);
	CHECK(sh.sheen.visibility == SHEEN_VISIBILITY_NEUBELT);
	{
		/* the skin models: skin.ini's defaults, then the material's keys */
		struct asset_param k[2] = { { "scale_mm", "0.35", 7 }, { "blend", "0.9 0.4 0.1", 8 } };
		struct skin_params def;

		skin_params_default(&def);
		CHECK_OK(shading_init(&sh, MODEL_SKIN_BLENDED_NORMALS, NULL, k, 2, "head.asset", &err), &err);
		CHECK(sh.model == MODEL_SKIN_BLENDED_NORMALS && sh.skin.scale_mm == 0.35 && sh.skin.blend[0] == 0.9);
		CHECK(sh.skin.albedo_mix == def.albedo_mix && sh.skin.bent[0] == def.bent[0]);
		CHECK_OK(shading_init(&sh, MODEL_SKIN_SOG, NULL, NULL, 0, "head.asset", &err), &err);
		CHECK(sh.skin.scale_mm == def.scale_mm && sh.skin.variance_mm2[5] == def.variance_mm2[5]);
	}
}

/* shading_init with one override fails with exactly this message. */
static void expect_override_error(enum shading_model m, const char *key, const char *value,
				  const char *want)
{
	struct asset_param p;
	struct shading sh;
	struct error err = ERROR_INIT;

	snprintf(p.key, sizeof(p.key), "%s", key);
	snprintf(p.value, sizeof(p.value), "%s", value);
	p.line = 12;
	CHECK(shading_init(&sh, m, NULL, &p, 1, "drake.asset", &err) == -1);
	if (strcmp(err.msg, want)) {
		fprintf(stderr, "expected '%s'\n     got '%s'\n", want, err.msg);
		test_failures_in_case++;
	}
}

static void override_errors(void)
{
	expect_override_error(MODEL_CLOTH, "rim_exp", "2",
		"drake.asset:12: unknown parameter 'rim_exp' for model 'cloth' (known: rim_scale, "
		"rim_exponent, inner_scale, inner_exponent, lambert_scale)");
	expect_override_error(MODEL_LAMBERT, "wrap", "0.5",
		"drake.asset:12: unknown parameter 'wrap' for model 'lambert' (known: none)");
	expect_override_error(MODEL_WRAP, "wrap", "-1",
		"drake.asset:12: parameter 'wrap' for model 'wrap' must be a number in [0, 1], not '-1'");
	expect_override_error(MODEL_WRAP, "wrap", "0.5x",
		"drake.asset:12: parameter 'wrap' for model 'wrap' must be a number in [0, 1], not '0.5x'");
	expect_override_error(MODEL_CLOTH, "rim_exponent", "nan",
		"drake.asset:12: parameter 'rim_exponent' for model 'cloth' must be a number in [0, 10000], not 'nan'");
	expect_override_error(MODEL_HAIR, "strand", "w",
		"drake.asset:12: parameter 'strand' for model 'hair' must be one of u, v, not 'w'");
	expect_override_error(MODEL_HAIR, "diffuse_wrap", "0.75",
		"drake.asset:12: parameter 'diffuse_wrap' for model 'hair' must be a number in [0, 0.5], not '0.75'");
	expect_override_error(MODEL_SHEEN, "color", "1 1",
		"drake.asset:12: parameter 'color' for model 'sheen' must be three numbers in [0, 1000] (linear RGB), not '1 1'");
	expect_override_error(MODEL_BLINN_PHONG, "exponent", "0",
		"drake.asset:12: parameter 'exponent' for model 'blinn_phong' must be a number in [1, 10000], not '0'");
	expect_override_error(MODEL_SKIN_SOG, "scale_mm", "0",
		"drake.asset:12: scale_mm '0' is not a number in [0.001, 100]");
	expect_override_error(MODEL_SKIN_SOG, "gaussian3", "0.01 0.1 0.1 0.1",
		"drake.asset: gaussian3's variance 0.01 mm^2 is not above gaussian2's 0.0484 (the blurs are incremental)");
	expect_override_error(MODEL_SKIN_12TAP_COMBINED, "wrap", "1",
		"drake.asset:12: unknown parameter 'wrap' for the skin models (known: gaussian1, gaussian2, "
		"gaussian3, gaussian4, gaussian5, gaussian6, resolution, albedo_mix, pad_texels, "
		"multiscale_stretch, sigma_max_texels, tap_spacing, truncation_sigmas, scale_mm, bent, blend, "
		"lobe, roughness, brightness, f0)");
}

/* A scratch preset for model m fails with "PATH:LINE: ..." mentioning word. */
static void expect_preset_error(enum shading_model m, const char *text, int line, const char *word)
{
	const char *path = scratch_file("preset.ini", text);
	struct shading sh;
	struct error err = ERROR_INIT;

	CHECK(shading_init(&sh, m, path, NULL, 0, NULL, &err) == -1);
	expect_at(&err, path, line, word);
}

static void preset_errors(void)
{
	const char *path;
	struct shading sh;
	struct error err = ERROR_INIT;

	expect_preset_error(MODEL_CLOTH, "[cloth]\nrim_scale = 1\nrim_exp = 2\n", 3,
			    "unknown parameter 'rim_exp' for model 'cloth' (known: rim_scale,");
	expect_preset_error(MODEL_WRAP, "; comment\n[wrapp]\nwrap = 1\n", 2,
			    "unknown section '[wrapp]'");
	expect_preset_error(MODEL_WRAP, "wrap = 1\n", 1, "parameter 'wrap' outside a [model] section");
	expect_preset_error(MODEL_WRAP, "[blinn_phong]\nexponent = 8\nspecular_scale = 1\n", 0,
			    "no [wrap] section");
	expect_preset_error(MODEL_CLOTH, "\n[cloth]\nrim_scale = 1\n", 2, "[cloth] lacks parameter 'rim_exponent'");
	/* a broken section of another model fails too: a typo cannot hide */
	expect_preset_error(MODEL_WRAP, "[wrap]\nwrap = 1\n[blinn_phong]\nexponent = 8\n", 3,
			    "[blinn_phong] lacks parameter 'specular_scale'");
	expect_preset_error(MODEL_WRAP, "[wrap]\nwrap = 2\n", 2, "must be a number in [0, 1], not '2'");
	path = scratch_file("good.ini", "[wrap]\nwrap = 0.5   ; inline comment\n[lambert]\n");
	CHECK_OK(shading_init(&sh, MODEL_WRAP, path, NULL, 0, NULL, &err), &err);
	CHECK(sh.wrap.wrap == 0.5f);
	CHECK_OK(shading_init(&sh, MODEL_LAMBERT, path, NULL, 0, NULL, &err), &err);
	CHECK(shading_init(&sh, MODEL_WRAP, "/nonexistent/standard.ini", NULL, 0, NULL, &err) == -1);
	CHECK(strstr(err.msg, "'/nonexistent/standard.ini'") != NULL);
}

/* -- standard family ---------------------------------------------------- */

static void lambert_values(void)
{
	struct shading sh = shipped(MODEL_LAMBERT);
	struct shade_input in = input(unit(0.3f, 0.2f, 1.0f), v3(0, 0, 1));
	struct shade_output out;
	float nl = 1.0f / sqrtf(1.13f);

	set3(in.albedo, 0.5f, 0.3f, 0.1f);
	shade_eval(&sh, &in, &out);
	CHECK_NEAR(out.direct[0], 0.5 * nl, 1e-6);
	CHECK_NEAR(out.direct[2], 0.1 * nl, 1e-6);
	CHECK(out.ambient_scale[0] == 1.0f && out.ambient_scale[2] == 1.0f);
	in.l = v3(0, 0, 1);			/* N.L = 1 exactly: direct = albedo */
	shade_eval(&sh, &in, &out);
	CHECK(out.direct[0] == 0.5f && out.direct[1] == 0.3f);
	in.l = v3(1, 0, 0);			/* N.L = 0 exactly: the sun at the horizon */
	shade_eval(&sh, &in, &out);
	CHECK(out.direct[0] == 0.0f && out.direct[1] == 0.0f && out.direct[2] == 0.0f);
	in.l = v3(0, 0, -1);			/* N.L = -1: below */
	shade_eval(&sh, &in, &out);
	CHECK(out.direct[0] == 0.0f && out.ambient_scale[0] == 1.0f);
	CHECK(shading_horizon(&sh) == 0.0f && shading_needs(&sh) == 0);
}

/*
 * A zero or NaN shading normal falls back to the interpolated normal, and
 * that to facing the viewer; a sun direction that is no direction lights
 * nothing.
 */
static void normal_fallbacks(void)
{
	struct shading sh = shipped(MODEL_LAMBERT);
	struct shade_input in = input(unit(0.3f, 0.2f, 1.0f), unit(0.0f, 0.6f, 0.8f));
	struct shade_output out;

	in.n = v3(0, 0, 0);
	in.ng = unit(0.0f, 0.6f, 0.8f);
	shade_eval(&sh, &in, &out);
	CHECK_NEAR(out.direct[0], v3_dot(in.ng, in.l), 1e-6);
	in.n = v3(NAN, 0, 1);
	shade_eval(&sh, &in, &out);
	CHECK_NEAR(out.direct[0], v3_dot(in.ng, in.l), 1e-6);
	in.ng = v3(0, 0, 0);			/* both gone: the normal faces the viewer */
	shade_eval(&sh, &in, &out);
	CHECK_NEAR(out.direct[0], v3_dot(in.v, in.l), 1e-6);
	in = input(v3(0, 0, 0), v3(0, 0, 1));
	shade_eval(&sh, &in, &out);
	CHECK(out.direct[0] == 0.0f && out.ambient_scale[0] == 1.0f);
}

static void wrap_values(void)
{
	struct shading sh;
	struct shade_input in = input(v3(0, 0, 1), v3(0, 0, 1));
	struct shade_output out;
	int i;

	sh.model = MODEL_WRAP;
	sh.wrap.wrap = 1.0f;			/* the talk's .5 + .5 N.L */
	for (i = -10; i <= 10; i++) {
		float c = (float)i / 10.0f, s = sqrtf(fmaxf(0.0f, 1.0f - c * c));

		in.l = v3(s, 0, c);
		shade_eval(&sh, &in, &out);
		if (i == -10)
			CHECK(out.direct[0] == 0.0f);	/* N.L = -1 = -w: exactly 0 */
		else
			CHECK_NEAR(out.direct[0], 0.5 + 0.5 * c, 1e-6);
	}
	sh.wrap.wrap = 0.5f;
	CHECK(shading_horizon(&sh) == -0.5f);
	in.l = v3(sqrtf(0.75f), 0, -0.5f);	/* N.L = -w */
	shade_eval(&sh, &in, &out);
	CHECK(out.direct[0] == 0.0f);
	in.l = unit(1, 0, -0.4f);		/* above -w: (N.L + .5) / 1.5 */
	shade_eval(&sh, &in, &out);
	CHECK_NEAR(out.direct[0], (-0.4 / sqrt(1.16) + 0.5) / 1.5, 1e-6);
	sh.wrap.wrap = 0.0f;			/* w = 0 is lambert */
	in.l = unit(0.3f, 0.2f, 1.0f);
	shade_eval(&sh, &in, &out);
	CHECK_NEAR(out.direct[1], 1.0 / sqrt(1.13), 1e-6);
}

/*
 * python: N = z, L = norm(.3, .2, 1), V = norm(-.2, 0, 1): N.L = 0.9407209,
 * N.H = 0.9942511; (e+8)/8 N.H^e = 4.157624 (e = 32), 1.909848 (e = 8);
 * albedo (.5 .3 .1), specular map (1 .5 .25):
 * e 32, scale .04: direct (0.626807, 0.3604395, 0.1331837);
 * e 8, scale 1: (2.266994, 1.180533, 0.5432305).
 */
static void blinn_phong_values(void)
{
	struct shading sh;
	struct shade_input in = input(unit(0.3f, 0.2f, 1.0f), unit(-0.2f, 0.0f, 1.0f));
	struct shade_output out;
	float lo, amb;

	set3(in.albedo, 0.5f, 0.3f, 0.1f);
	set3(in.specular, 1.0f, 0.5f, 0.25f);
	sh.model = MODEL_BLINN_PHONG;
	sh.blinn_phong.exponent = 32.0f;
	sh.blinn_phong.specular_scale = 0.04f;
	CHECK_NEAR(shade_blinn_phong_lobe(32.0f, in.n, in.v, in.l), 4.157624, REL(4.157624, 52e-7));
	shade_eval(&sh, &in, &out);
	CHECK_NEAR(out.direct[0], 0.626807, REL(0.626807, 52e-7));
	CHECK_NEAR(out.direct[1], 0.3604395, REL(0.3604395, 52e-7));
	CHECK_NEAR(out.direct[2], 0.1331837, REL(0.1331837, 52e-7));
	sh.blinn_phong.exponent = 8.0f;
	sh.blinn_phong.specular_scale = 1.0f;
	shade_eval(&sh, &in, &out);
	CHECK_NEAR(out.direct[0], 2.266994, REL(2.266994, 28e-7));
	CHECK_NEAR(out.direct[2], 0.5432305, REL(0.5432305, 28e-7));
	/* the peak of the normalised lobe is (e + 8) / 8 at H = N */
	CHECK_NEAR(shade_blinn_phong_lobe(32.0f, in.n, v3(0, 0, 1), v3(0, 0, 1)), 5.0, 1e-6);
	/* L = -V: no half vector, no specular, nothing NaN */
	CHECK(shade_blinn_phong_lobe(32.0f, in.n, unit(1, 0, 1), unit(-1, 0, -1)) == 0.0f);
	in.l = unit(0.6f, 0.0f, 0.8f);
	in.v = v3(-in.l.x, -in.l.y, -in.l.z);
	shade_eval(&sh, &in, &out);
	CHECK_NEAR(out.direct[0], 0.5 * 0.8, 1e-6);	/* the Lambert part only */
	/* below the horizon the specular goes too */
	in.l = unit(1, 0, -0.01f);
	in.v = unit(1, 0, 0.01f);
	shade_eval(&sh, &in, &out);
	CHECK(out.direct[0] == 0.0f && out.direct[1] == 0.0f);
	shading_output_bound(&sh, &lo, &amb);
	CHECK(lo == 1.0f + 1.0f * 16.0f / 8.0f && amb == 1.0f);
	CHECK(shading_needs(&sh) == (SHADING_NEEDS_VIEW | SHADING_NEEDS_SPECULAR));
}

/* -- hair --------------------------------------------------------------- */

/*
 * SHADING-REFERENCE 4.2's vector: T = x, L = norm(.3, .2, 1), V = norm(-.2, 0, 1):
 * StrandSpecular(e = 80) = 0.923589; T shifted by +0.1 N (N = z): 0.436244;
 * by -0.1 N: 0.879796.
 */
static void hair_strand_vectors(void)
{
	struct vec3 t = v3(1, 0, 0), n = v3(0, 0, 1), l = unit(0.3f, 0.2f, 1.0f), v = unit(-0.2f, 0.0f, 1.0f);
	float tol = 100e-7f;	/* exponent 80: (80 + 20) * 1e-7 relative */

	CHECK_NEAR(shade_hair_strand_specular(t, v, l, 80.0f), 0.923589, REL(0.923589, tol) + 5e-7);
	CHECK_NEAR(shade_hair_strand_specular(shade_hair_shift_tangent(t, n, 0.1f), v, l, 80.0f),
		   0.436244, REL(0.436244, tol) + 5e-7);
	CHECK_NEAR(shade_hair_strand_specular(shade_hair_shift_tangent(t, n, -0.1f), v, l, 80.0f),
		   0.879796, REL(0.879796, tol) + 5e-7);
}

/* The hard cases for Kajiya-Kay: T parallel to H, T.H rounding past 1. */
static void hair_tangent_parallel_to_h(void)
{
	struct vec3 l = unit(0.3f, 0.2f, 1.0f), v = unit(-0.2f, 0.0f, 1.0f);
	struct vec3 h = v3_normalize_or(v3_add(l, v), v3(0, 0, 1));
	struct vec3 longer = v3_scale(h, 1.0000005f);	/* T.H = 1 + 5e-7: 1 - (T.H)^2 < 0 */
	float s;

	s = shade_hair_strand_specular(h, v, l, 58.0f);
	CHECK(isfinite(s) && s >= 0.0f && s < 1e-3f);	/* sin(T, H) ~ 0: no highlight */
	s = shade_hair_strand_specular(longer, v, l, 58.0f);
	CHECK(isfinite(s) && s >= 0.0f && s < 1e-3f);
	s = shade_hair_strand_specular(v3_scale(h, -1.0000005f), v, l, 15.0f);
	CHECK(isfinite(s) && s == 0.0f);		/* T.H = -1: dirAtten is 0 */
	/* L = -V: no half vector */
	s = shade_hair_strand_specular(v3(1, 0, 0), unit(1, 1, 1), unit(-1, -1, -1), 58.0f);
	CHECK(s == 0.0f);
	/* a tangent along -N shifted by +1 N is zero: falls back to the tangent */
	h = shade_hair_shift_tangent(v3(0, 0, -1), v3(0, 0, 1), 1.0f);
	CHECK(h.x == 0.0f && h.y == 0.0f && h.z == -1.0f);
}

static struct shading hair_for_test(void)
{
	struct shading sh = shipped(MODEL_HAIR);

	sh.hair.strand = HAIR_STRAND_U;		/* T = t = x, as the reference vector */
	return sh;
}

/*
 * python, the shipped hair parameters (w .25, shifts .13 / -.2, exponents
 * 58 / 15, colours 1 and .5, desaturation .5), T = x, N = z, V = norm(-.2, 0, 1),
 * albedo (.5 .3 .1), mask map 0.8:
 * L = norm(.3, .2, 1): d = 0.9555407, S1 = 0.417042, S2 = 0.7886646,
 *   direct (0.7675739, 0.4686059, 0.1937532);
 * L = norm(.6, .3, -.15) (behind, in the wrap zone): N.L = -0.2182179,
 *   d = 0.08633658, direct (0.04549684, 0.02696067, 0.008874409).
 */
static void hair_values(void)
{
	struct shading sh = hair_for_test();
	struct shade_input in = input(unit(0.3f, 0.2f, 1.0f), unit(-0.2f, 0.0f, 1.0f));
	struct shade_output out;
	float tol = 78e-7f;	/* exponent 58 */

	set3(in.albedo, 0.5f, 0.3f, 0.1f);
	in.mask = 0.8f;
	in.mask_given = 1;
	shade_eval(&sh, &in, &out);
	CHECK_NEAR(out.direct[0], 0.7675739, REL(0.7675739, tol));
	CHECK_NEAR(out.direct[1], 0.4686059, REL(0.4686059, tol));
	CHECK_NEAR(out.direct[2], 0.1937532, REL(0.1937532, tol));
	CHECK(out.ambient_scale[1] == 1.0f);
	in.l = unit(0.6f, 0.3f, -0.15f);
	shade_eval(&sh, &in, &out);
	CHECK_NEAR(out.direct[0], 0.04549684, REL(0.04549684, tol));
	CHECK_NEAR(out.direct[2], 0.008874409, REL(0.008874409, tol));
	/* at and below the wrapped horizon, N.L = -1/3, nothing: no leaking highlight */
	CHECK_NEAR(shading_horizon(&sh), -1.0 / 3.0, 1e-7);
	in.l = unit(0.6f, 0.3f, -0.5f);
	shade_eval(&sh, &in, &out);
	CHECK(out.direct[0] == 0.0f && out.direct[1] == 0.0f && out.direct[2] == 0.0f);
	in.l = v3(sqrtf(8.0f / 9.0f), 0.0f, -1.0f / 3.0f);
	shade_eval(&sh, &in, &out);
	CHECK(out.direct[0] == 0.0f);
	CHECK(shading_needs(&sh) == (SHADING_NEEDS_VIEW | SHADING_NEEDS_TANGENTS | SHADING_NEEDS_UV |
				     SHADING_NEEDS_MASK));
}

/* strand = v takes the bitangent: the same point with the frame turned gives the same light. */
static void hair_strand_axis(void)
{
	struct shading sh = hair_for_test();
	struct shade_input in = input(unit(0.3f, 0.2f, 1.0f), unit(-0.2f, 0.0f, 1.0f));
	struct shade_output a, b;

	set3(in.albedo, 0.5f, 0.3f, 0.1f);
	in.mask_given = 1;
	shade_eval(&sh, &in, &a);
	sh.hair.strand = HAIR_STRAND_V;
	in.t = v3(0, -1, 0);
	in.b = v3(1, 0, 0);
	shade_eval(&sh, &in, &b);
	CHECK(a.direct[0] == b.direct[0] && a.direct[2] == b.direct[2]);
	in.b = v3(0, 1, 0);			/* strand along y instead: another highlight */
	shade_eval(&sh, &in, &b);
	CHECK(fabsf(a.direct[0] - b.direct[0]) > 1e-3f);
}

/*
 * The secondary lobe's noise: in [0, 1], a function of (u, v) only, not
 * constant, smooth inside a cell and stretched along the strand (so it
 * varies more across strands than along them), finite coordinates for
 * any input.
 */
static void hair_noise(void)
{
	struct shading sh = shipped(MODEL_HAIR);	/* strand = v: across is u */
	double across = 0.0, along = 0.0, lo = 1.0, hi = 0.0;
	float step = 1.0f / 4096.0f, n;
	int i;

	for (i = 0; i < 4096; i++) {
		float u = (float)i / 4096.0f, v = 0.37f;
		float a = shade_hair_noise(&sh.hair, u, v);

		CHECK(a >= 0.0f && a <= 1.0f);
		CHECK(a == shade_hair_noise(&sh.hair, u, v));
		across += fabs(shade_hair_noise(&sh.hair, u + step, v) - a);
		along += fabs(shade_hair_noise(&sh.hair, v, u + step) - shade_hair_noise(&sh.hair, v, u));
		lo = fmin(lo, a);
		hi = fmax(hi, a);
	}
	CHECK(hi - lo > 0.5);			/* 128 cells: the lattice spans most of [0, 1) */
	CHECK(across > 4.0 * along);		/* stretch 8: about 8 times the variation across */
	n = shade_hair_noise(&sh.hair, NAN, INFINITY);
	CHECK(n >= 0.0f && n <= 1.0f);
	n = shade_hair_noise(&sh.hair, -1e30f, 3e38f);
	CHECK(n >= 0.0f && n <= 1.0f);
}

/* Without a mask map the noise masks the secondary lobe; with one the map does. */
static void hair_mask_source(void)
{
	struct shading sh = hair_for_test();
	struct shade_input in = input(unit(0.3f, 0.2f, 1.0f), unit(-0.2f, 0.0f, 1.0f));
	struct shade_output a, b;
	float noise = shade_hair_noise(&sh.hair, in.u, in.v_coord);

	in.mask = 0.3f;
	in.mask_given = 0;
	shade_eval(&sh, &in, &a);
	in.mask = noise;
	in.mask_given = 1;
	shade_eval(&sh, &in, &b);
	CHECK(a.direct[0] == b.direct[0] && a.direct[1] == b.direct[1]);
	in.mask = 0.0f;			/* mask 0: the secondary lobe vanishes, the primary stays */
	shade_eval(&sh, &in, &b);
	CHECK(b.direct[0] < a.direct[0]);
	sh.hair.secondary_color[0] = sh.hair.secondary_color[1] = sh.hair.secondary_color[2] = 0.0f;
	shade_eval(&sh, &in, &a);
	CHECK(a.direct[0] == b.direct[0]);
}

/* -- cloth and sheen ---------------------------------------------------- */

/*
 * SHADING-REFERENCE 5.1: 1.2, 0.821, 0.763, 0.884, 1.1 at V.N = 0, .25, .5,
 * .75, 1; exactly, e.g. 0.5 * 0.75^2 + 0.6 * 0.25^4 + 0.6 = 0.88359375.
 * Float sums of a few exact binary fractions and 0.6: 1e-6.
 */
static void cloth_multiplier_table(void)
{
	static const double want[5] = { 1.2, 0.82109375, 0.7625, 0.88359375, 1.1 };
	struct shading sh = shipped(MODEL_CLOTH);
	int i;

	for (i = 0; i < 5; i++)
		CHECK_NEAR(shade_cloth_multiplier(&sh.cloth, 0.25f * (float)i), want[i], 1e-6);
	/* saturate(dot(V, N)) first: a mapped normal facing away reads as grazing */
	CHECK(shade_cloth_multiplier(&sh.cloth, -0.5f) == shade_cloth_multiplier(&sh.cloth, 0.0f));
	CHECK(shade_cloth_multiplier(&sh.cloth, NAN) == shade_cloth_multiplier(&sh.cloth, 0.0f));
}

/* The multiplier scales the sun's diffuse and the ambient alike. */
static void cloth_values(void)
{
	struct shading sh = shipped(MODEL_CLOTH);
	struct shade_input in = input(unit(0.3f, 0.2f, 1.0f), unit(0.0f, 0.6f, 0.8f));
	struct shade_output out;
	double m = 0.5 * 0.64 + 0.6 * pow(0.2, 4) + 0.6, nl = 1.0 / sqrt(1.13);

	set3(in.albedo, 0.5f, 0.3f, 0.1f);
	shade_eval(&sh, &in, &out);
	CHECK_NEAR(out.direct[0], 0.5 * nl * m, 1e-6);
	CHECK_NEAR(out.direct[2], 0.1 * nl * m, 1e-6);
	CHECK_NEAR(out.ambient_scale[0], m, 1e-6);
	CHECK(out.ambient_scale[0] == out.ambient_scale[2]);
	in.l = v3(0, 0, -1);		/* in shadow of its own horizon: ambient still multiplied */
	shade_eval(&sh, &in, &out);
	CHECK(out.direct[1] == 0.0f);
	CHECK_NEAR(out.ambient_scale[1], m, 1e-6);
	CHECK(shading_needs(&sh) == SHADING_NEEDS_VIEW);
}

/* pow(0, 0) in both terms: exponents 0 at V.N = 0 and 1 give finite constant lobes. */
static void cloth_pow_zero_zero(void)
{
	struct shading sh = shipped(MODEL_CLOTH);
	struct shade_input in = input(v3(0, 0, 1), v3(1, 0, 0));	/* V.N = 0: pow(VdotN, 0) */
	struct shade_output out;

	sh.cloth.rim_exponent = 0.0f;
	sh.cloth.inner_exponent = 0.0f;
	shade_eval(&sh, &in, &out);
	CHECK(isfinite(out.direct[0]) && isfinite(out.ambient_scale[0]));
	CHECK_NEAR(out.ambient_scale[0], 0.5 + 0.6 + 0.6, 1e-6);
	in.v = v3(0, 0, 1);					/* V.N = 1: pow(1 - VdotN, 0) */
	shade_eval(&sh, &in, &out);
	CHECK_NEAR(out.ambient_scale[0], 0.5 + 0.6 + 0.6, 1e-6);
	CHECK_NEAR(out.direct[0], 1.7, 1e-6);
	sh.cloth.rim_exponent = 2.0f;				/* pow(0, 2) = 0 at V.N = 0 */
	in.v = v3(1, 0, 0);
	shade_eval(&sh, &in, &out);
	CHECK_NEAR(out.ambient_scale[0], 0.6 + 0.6, 1e-6);
}

/*
 * SHADING-REFERENCE 5.3: D_Charlie(0.3, N.H = 0.5) = 0.525518,
 * D_Charlie(0.3, 0) = 0.848826, V_Neubelt(0.5, 0.5) = 0.333333.  The
 * Estevez-Kulla visibility from 5.3's formula (python, double):
 * Lambda(0.3, 0.5) = 1.259716, Lambda(1, 0.5) = 0.7100278,
 * Lambda(0.1936, 0.2) = 5.174157; V(0.3; N.V .5, N.L .5) = 0.2841367,
 * V(0.3; .8, .3) = 0.2606201, V(0.09; .6, .9) = 0.1717046,
 * V(1; .5, .5) = 0.4132137.  The fit's exp() turns L's absolute float
 * error (~ 25 * 6e-8 for terms near 25) into that relative error: 1e-5.
 */
static void sheen_vectors(void)
{
	CHECK_NEAR(shade_sheen_d_charlie(0.3f, 0.5f), 0.525518, 1e-6);
	CHECK_NEAR(shade_sheen_d_charlie(0.3f, 0.0f), 0.848826, 1e-6);
	CHECK_NEAR(shade_sheen_v_neubelt(0.5f, 0.5f), 1.0 / 3.0, 1e-7);
	CHECK_NEAR(shade_sheen_lambda(0.3f, 0.5f), 1.259716, REL(1.259716, 1e-5));
	CHECK_NEAR(shade_sheen_lambda(1.0f, 0.5f), 0.7100278, REL(0.7100278, 1e-5));
	CHECK_NEAR(shade_sheen_lambda(0.1936f, 0.2f), 5.174157, REL(5.174157, 1e-5));
	CHECK_NEAR(shade_sheen_v_charlie(0.3f, 0.5f, 0.5f), 0.2841367, REL(0.2841367, 1e-5));
	CHECK_NEAR(shade_sheen_v_charlie(0.3f, 0.8f, 0.3f), 0.2606201, REL(0.2606201, 1e-5));
	CHECK_NEAR(shade_sheen_v_charlie(0.09f, 0.6f, 0.9f), 0.1717046, REL(0.1717046, 1e-5));
	CHECK_NEAR(shade_sheen_v_charlie(1.0f, 0.5f, 0.5f), 0.4132137, REL(0.4132137, 1e-5));
	/* the two branches of Lambda meet at cos = 0.5 */
	CHECK_NEAR(shade_sheen_lambda(0.3f, 0.4999999f), shade_sheen_lambda(0.3f, 0.5f), 1e-5);
	/* grazing: finite, clamped to [0, 1]; Neubelt stays finite */
	CHECK(shade_sheen_v_charlie(0.3f, 0.0f, 0.0f) <= 1.0f && shade_sheen_v_charlie(0.3f, 0.0f, 0.0f) >= 0.0f);
	CHECK(isfinite(shade_sheen_v_neubelt(0.0f, 0.0f)));
	CHECK(shade_sheen_alpha(0.0f) == 0.045f * 0.045f && shade_sheen_alpha(0.5f) == 0.25f);
}

/*
 * python: N = z, L = norm(1, 0, .2), V = norm(1, .3, .1) (both grazing, the
 * sheen's side): N.L = 0.1961161, N.V = 0.09534626, N.H = 0.1474499;
 * roughness .44 (alpha .1936), Charlie: D = 1.077455, V = 0.7451135,
 * pi D V N.L = 0.4946347; Neubelt: V = 0.9165451, lobe 0.6084376;
 * roughness 1, Charlie: D = 0.4722459, V = 1 (clamped), lobe 0.2909587.
 * direct = albedo N.L + lobe (colour 1).  Tolerance: 1e-5 relative (Lambda).
 */
static void sheen_values(void)
{
	struct shading sh = shipped(MODEL_SHEEN);
	struct shade_input in = input(unit(1.0f, 0.0f, 0.2f), unit(1.0f, 0.3f, 0.1f));
	struct shade_output out;
	float nl = 0.1961161f;

	set3(in.albedo, 0.5f, 0.3f, 0.1f);
	shade_eval(&sh, &in, &out);
	CHECK_NEAR(out.direct[0], 0.5 * nl + 0.4946347, REL(0.5926928, 1e-5));
	CHECK_NEAR(out.direct[2], 0.1 * nl + 0.4946347, REL(0.5142463, 1e-5));
	CHECK(out.ambient_scale[0] == 1.0f);
	sh.sheen.visibility = SHEEN_VISIBILITY_NEUBELT;
	shade_eval(&sh, &in, &out);
	CHECK_NEAR(out.direct[1], 0.3 * nl + 0.6084376, REL(0.6672724, 1e-5));
	sh.sheen.visibility = SHEEN_VISIBILITY_CHARLIE;
	sh.sheen.roughness = 1.0f;
	shade_eval(&sh, &in, &out);
	CHECK_NEAR(out.direct[1], 0.3 * nl + 0.2909587, REL(0.3497936, 1e-5));
	set3(sh.sheen.color, 0.0f, 0.0f, 0.0f);			/* no sheen: Lambert */
	shade_eval(&sh, &in, &out);
	CHECK_NEAR(out.direct[0], 0.5 * nl, 1e-6);
}

/* -- the hard cases, for every model ------------------------------------ */

static void check_bounded(const struct shading *sh, const struct shade_input *in, const char *what)
{
	struct shade_output out;
	float dmax, amax;
	int c, bad = 0;

	shading_output_bound(sh, &dmax, &amax);
	shade_eval(sh, in, &out);
	for (c = 0; c < 3; c++)
		if (!(out.direct[c] >= 0.0f && out.direct[c] <= dmax) ||
		    !(out.ambient_scale[c] >= 0.0f && out.ambient_scale[c] <= amax))
			bad = 1;
	if (bad) {
		fprintf(stderr, "%s, %s: direct (%g %g %g) of at most %g, ambient (%g %g %g) of at most %g\n",
			shading_model_name(sh->model), what, out.direct[0], out.direct[1], out.direct[2],
			dmax, out.ambient_scale[0], out.ambient_scale[1], out.ambient_scale[2], amax);
		test_failures_in_case++;
	}
}

/* Each model, shipped and with extreme legal parameters. */
static int all_models(struct shading *out)
{
	int n = 0;
	enum shading_model m;

	for (m = MODEL_LAMBERT; m < MODEL_COUNT; m++)
		out[n++] = shipped(m);
	out[n] = shipped(MODEL_WRAP), out[n++].wrap.wrap = 0.0f;
	out[n] = shipped(MODEL_BLINN_PHONG), out[n].blinn_phong.exponent = 10000.0f;
	out[n++].blinn_phong.specular_scale = 1000.0f;
	out[n] = shipped(MODEL_HAIR), out[n].hair.diffuse_wrap = 0.5f, out[n].hair.primary_shift = 1.0f;
	out[n].hair.secondary_shift = -1.0f, out[n].hair.primary_exponent = 1.0f;
	out[n++].hair.secondary_exponent = 10000.0f;
	out[n] = shipped(MODEL_CLOTH), out[n].cloth.rim_exponent = 0.0f;
	out[n++].cloth.inner_exponent = 0.0f;
	out[n] = shipped(MODEL_SHEEN), out[n++].sheen.roughness = 0.0f;
	out[n] = shipped(MODEL_SHEEN), out[n].sheen.roughness = 0.0f;
	out[n++].sheen.visibility = SHEEN_VISIBILITY_NEUBELT;
	/* skin: the narrowest, brightest lobe the parameters allow, both lobes; factors at their ends */
	out[n] = shipped(MODEL_SKIN_LAMBERT), out[n].skin.specular.roughness = 1e-3;
	out[n++].skin.specular.brightness = 100.0;
	out[n] = shipped(MODEL_SKIN_SOG), out[n].skin.specular.roughness = 1e-3;
	out[n].skin.specular.brightness = 100.0, out[n++].skin.specular.lobe = SKIN_LOBE_BLINN_PHONG;
	out[n] = shipped(MODEL_SKIN_BENT_NORMALS), out[n].skin.bent[0] = 1.0, out[n++].skin.bent[2] = 0.0;
	out[n] = shipped(MODEL_SKIN_BLENDED_NORMALS), out[n].skin.blend[0] = 1.0;
	out[n].skin.specular.roughness = 2.0, out[n++].skin.blend[2] = 0.0;
	return n;
}

static void hard_cases(void)
{
	struct shading models[32];
	int nm = all_models(models), i;
	struct vec3 l = unit(0.3f, 0.2f, 1.0f), v = unit(-0.2f, 0.0f, 1.0f);

	for (i = 0; i < nm; i++) {
		const struct shading *sh = &models[i];
		struct shade_input in = input(l, v);
		struct vec3 h = v3_normalize_or(v3_add(l, v), v3(0, 0, 1));

		check_bounded(sh, &in, "plain");
		in.l = v3(0, 0, 1), check_bounded(sh, &in, "N.L = 1");
		in.l = v3(1, 0, 0), check_bounded(sh, &in, "N.L = 0");
		in.l = v3(0, 0, -1), check_bounded(sh, &in, "N.L = -1");
		in = input(v3(0, 0, 1), v3(1, 0, 0)), check_bounded(sh, &in, "V.N = 0");
		in = input(l, unit(1, 0, 1e-6f)), check_bounded(sh, &in, "grazing V");
		in = input(l, unit(1, 0, -0.3f)), check_bounded(sh, &in, "V below");
		in = input(unit(1, 0, 0.2f), unit(1, 0.3f, 0.1f)), check_bounded(sh, &in, "both grazing");
		in = input(unit(1, 0, 1e-7f), unit(1, 0, 1e-7f)), check_bounded(sh, &in, "L = V grazing");
		in = input(unit(0.6f, 0, 0.8f), unit(-0.6f, 0, -0.8f)), check_bounded(sh, &in, "L = -V");
		in = input(l, v), in.t = in.b = h, check_bounded(sh, &in, "T parallel to H");
		in.t = in.b = v3_scale(h, 1.0000005f), check_bounded(sh, &in, "T.H > 1");
		in = input(l, v), in.t = in.b = v3(0, 0, 1), check_bounded(sh, &in, "T along N");
		in = input(l, v), in.n = v3(0, 0, 0), check_bounded(sh, &in, "zero normal");
		in.ng = v3(0, 0, 0), check_bounded(sh, &in, "zero normals");
		in = input(l, v), in.n = v3(NAN, 0, 1), check_bounded(sh, &in, "NaN normal");
		in.ng = v3(NAN, NAN, NAN), check_bounded(sh, &in, "NaN normals");
		in.v = v3(0, 0, 0), check_bounded(sh, &in, "NaN normals, zero V");
		in = input(l, v), in.n = v3(INFINITY, 0, 0), check_bounded(sh, &in, "Inf normal");
		in = input(l, v), in.n = v3(1e-30f, 0, 1e-30f), check_bounded(sh, &in, "denormal normal");
		in = input(l, v), in.t = v3(NAN, 0, 0), in.b = v3(0, 0, 0), check_bounded(sh, &in, "bad frame");
		in = input(v3(0, 0, 0), v), check_bounded(sh, &in, "zero L");
		in = input(v3(NAN, 1, 0), v), check_bounded(sh, &in, "NaN L");
		in = input(l, v3(NAN, 0, 0)), check_bounded(sh, &in, "NaN V");
		in = input(l, v), set3(in.albedo, NAN, INFINITY, -INFINITY), check_bounded(sh, &in, "bad albedo");
		set3(in.specular, INFINITY, NAN, -1), in.mask = NAN, in.mask_given = 1;
		check_bounded(sh, &in, "bad texels");
		in = input(l, v), in.u = NAN, in.v_coord = INFINITY, check_bounded(sh, &in, "bad UV");
		in.u = 1e30f, in.v_coord = -3e38f, check_bounded(sh, &in, "huge UV");
		in = input(l, v), set3(in.albedo, 0, 0, 0), check_bounded(sh, &in, "black");
	}
}

/*
 * A deterministic sweep (the project's hash, no shared random state) over
 * random directions, including normals mapped away from the viewer, and
 * random texels: bounded everywhere, direct exactly 0 at and below the
 * horizon, and lambert and wrap never above the albedo (energy).
 */
static void sweep(void)
{
	struct shading models[32];
	int nm = all_models(models), i, k;

	for (k = 0; k < 20000; k++) {
		float r[16];
		struct shade_input in;

		for (i = 0; i < 16; i++)
			r[i] = fixed_to_unit(hash_combine((uint32_t)k, (uint32_t)i)) * 2.0f - 1.0f;
		in = input(unit(r[0], r[1], r[2]), unit(r[3], r[4], r[5]));
		in.n = unit(r[6], r[7], r[8] + 1.0f);
		in.t = unit(r[9], r[10], r[11]);
		in.b = v3_normalize_or(v3_cross(in.n, in.t), v3(0, 1, 0));
		set3(in.albedo, 0.5f + 0.5f * r[12], 0.5f + 0.5f * r[13], 0.5f + 0.5f * r[14]);
		in.u = r[15] * 10.0f;
		in.v_coord = r[12] * 3.0f;
		for (i = 0; i < nm; i++) {
			const struct shading *sh = &models[i];
			struct shade_output out;
			float nl = v3_dot(v3_normalize_or(in.n, in.ng), in.l);

			check_bounded(sh, &in, "sweep");
			shade_eval(sh, &in, &out);
			if (nl <= shading_horizon(sh) - 1e-6f && out.direct[0] + out.direct[1] + out.direct[2] != 0.0f) {
				fprintf(stderr, "%s: direct %g at N.L %g below the horizon %g\n",
					shading_model_name(sh->model), out.direct[0], nl, shading_horizon(sh));
				test_failures_in_case++;
			}
			if ((sh->model == MODEL_LAMBERT || sh->model == MODEL_WRAP) &&
			    (out.direct[0] > in.albedo[0] || out.direct[1] > in.albedo[1] ||
			     out.direct[2] > in.albedo[2])) {
				fprintf(stderr, "%s: direct %g above albedo %g\n", shading_model_name(sh->model),
					out.direct[0], in.albedo[0]);
				test_failures_in_case++;
			}
		}
	}
}

/*
 * The skin models' per-point part: every one adds the same KS specular
 * (skin_specular.h, rho_s times the specular map's luminance) to its
 * diffuse: skin.lambert's N.L, bent and blended normals' per channel
 * (skin_normals.h), and nothing for the texture-space models, whose
 * ambient_scale is 0 (their light comes from texture space).  Exact
 * comparisons: the same float functions on the same inputs.
 */
static void skin_values(void)
{
	struct vec3 l = unit(-0.5f, 0.2f, 1.0f), v = unit(0.3f, -0.1f, 1.0f);
	struct shade_input in = input(l, v);
	struct shade_output out;
	struct shading sh;
	float spec, want[3], lum;
	int c;
	enum shading_model m;

	in.ng = unit(0.1f, 0.3f, 1.0f);		/* G differs from N, so the normals models differ */
	set3(in.albedo, 0.8f, 0.5f, 0.3f);
	set3(in.specular, 0.5f, 0.25f, 1.0f);
	lum = 0.2126f * 0.5f + 0.7152f * 0.25f + 0.0722f * 1.0f;
	for (m = MODEL_SKIN_LAMBERT; m < MODEL_COUNT; m++) {
		sh = shipped(m);
		spec = skin_specular_ks(in.n, l, v, &sh.skin.specular) * lum;
		CHECK(spec > 0.0f);
		shade_eval(&sh, &in, &out);
		if (m == MODEL_SKIN_LAMBERT)
			want[0] = want[1] = want[2] = v3_dot(in.n, l);
		else if (m == MODEL_SKIN_BENT_NORMALS)
			skin_bent_normals(in.n, in.ng, l, sh.skin.bent, want);
		else if (m == MODEL_SKIN_BLENDED_NORMALS)
			skin_blended_normals(in.n, in.ng, l, sh.skin.blend, want);
		else
			want[0] = want[1] = want[2] = 0.0f;
		for (c = 0; c < 3; c++) {
			CHECK_NEAR(out.direct[c], in.albedo[c] * want[c] + spec, 1e-7);
			CHECK(out.ambient_scale[c] == (shading_texture_space(m) ? 0.0f : 1.0f));
		}
	}
	/* bent normals: red from nearer G than blue, so the channels differ here */
	sh = shipped(MODEL_SKIN_BENT_NORMALS);
	shade_eval(&sh, &in, &out);
	CHECK(fabsf(out.direct[0] / in.albedo[0] - out.direct[2] / in.albedo[2]) > 1e-3f);
	/* the specular is white and lit only where N.L > 0 */
	in.l = unit(1.0f, 0.0f, -0.2f);
	for (m = MODEL_SKIN_LAMBERT; m < MODEL_COUNT; m++) {
		sh = shipped(m);
		shade_eval(&sh, &in, &out);
		CHECK(out.direct[0] == 0.0f && out.direct[1] == 0.0f && out.direct[2] == 0.0f);
	}
}

static void role_warnings(void)
{
	CHECK(shading_role_warning(MODEL_WRAP, MATERIAL_SKIN) != NULL);
	CHECK(shading_role_warning(MODEL_WRAP, MATERIAL_FACE) != NULL);
	CHECK(shading_role_warning(MODEL_WRAP, MATERIAL_CLOTH) != NULL);
	CHECK(strstr(shading_role_warning(MODEL_WRAP, MATERIAL_SKIN), "Secret #2") != NULL);
	CHECK(shading_role_warning(MODEL_WRAP, MATERIAL_HAIR) == NULL);
	CHECK(shading_role_warning(MODEL_WRAP, MATERIAL_DEFAULT) == NULL);
	CHECK(shading_role_warning(MODEL_LAMBERT, MATERIAL_SKIN) == NULL);
	CHECK(shading_role_warning(MODEL_HAIR, MATERIAL_HAIR) == NULL);
}

int main(int argc, char **argv)
{
	static const struct test_case cases[] = {
		T(names_round_trip), T(shipped_presets), T(overrides), T(override_errors),
		T(preset_errors), T(lambert_values), T(normal_fallbacks), T(wrap_values), T(blinn_phong_values),
		T(hair_strand_vectors), T(hair_tangent_parallel_to_h), T(hair_values),
		T(hair_strand_axis), T(hair_noise), T(hair_mask_source), T(cloth_multiplier_table),
		T(cloth_values), T(cloth_pow_zero_zero), T(sheen_vectors), T(sheen_values),
		T(hard_cases), T(sweep), T(skin_values), T(role_warnings),
	};
	int rc;

	presets_find("shading/standard.ini");
	scratch_open("test_shading");
	rc = test_main("shading", cases, (int)(sizeof(cases) / sizeof(cases[0])), argc, argv);
	scratch_close();
	return rc;
}
