/*
 * test_skin_params.c - presets/shading/skin.ini and skin_params: the
 * shipped file states every key and exactly the compiled-in defaults;
 * a file or an override changes one value; bad values, unknown keys,
 * misplaced keys and decreasing variances fail with FILE:LINE.
 */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "render/skin_params.h"
#include "scratch.h"
#include "test.h"

static char shipped[4096];

static int same_params(const struct skin_params *a, const struct skin_params *b)
{
	return !memcmp(a->variance_mm2, b->variance_mm2, sizeof(a->variance_mm2)) &&
	       !memcmp(a->weight, b->weight, sizeof(a->weight)) && a->albedo_mix == b->albedo_mix &&
	       a->resolution == b->resolution &&
	       a->pad_texels == b->pad_texels && a->multiscale_stretch == b->multiscale_stretch &&
	       a->sigma_max_texels == b->sigma_max_texels && a->spacing == b->spacing &&
	       a->truncation_sigmas == b->truncation_sigmas && a->scale_mm == b->scale_mm &&
	       !memcmp(a->bent, b->bent, sizeof(a->bent)) && !memcmp(a->blend, b->blend, sizeof(a->blend)) &&
	       a->specular.lobe == b->specular.lobe && a->specular.roughness == b->specular.roughness &&
	       a->specular.brightness == b->specular.brightness && a->specular.f0 == b->specular.f0;
}

static void test_shipped_equals_defaults(void)
{
	struct skin_params def, got;
	struct error err = ERROR_INIT;
	char *text, line[512];
	FILE *f;
	size_t len;
	int i;

	skin_params_default(&def);
	memset(&got, 0x5a, sizeof(got));
	CHECK_OK(skin_params_load(shipped, &got, &err), &err);
	CHECK(same_params(&def, &got));
	/* Every key is written out in the file, as "key =" at the start of a line. */
	f = fopen(shipped, "r");
	CHECK(f != NULL);
	if (!f)
		return;
	text = calloc(1, 1 << 16);
	len = fread(text, 1, (1 << 16) - 1, f);
	fclose(f);
	CHECK(len > 0);
	for (i = 0; skin_params_keys[i]; i++) {
		snprintf(line, sizeof(line), "\n%s =", skin_params_keys[i]);
		if (!strstr(text, line))
			fprintf(stderr, "skin.ini does not set '%s'\n", skin_params_keys[i]);
		CHECK(strstr(text, line) != NULL);
	}
	CHECK(i == 20);
	free(text);
}

static void test_overrides(void)
{
	struct skin_params p;
	struct error err = ERROR_INIT;
	const char *path = scratch_file("a.ini",
		"[12tap]\nscale_mm = 0.35\n[texture_space]\npad_texels = 3\nmultiscale_stretch = no\n"
		"[profile]\ngaussian6 = 8 0.1 0 0\n[specular]\nlobe = blinn_phong\n[sog]\ntap_spacing = listing\n");

	CHECK_OK(skin_params_load(path, &p, &err), &err);
	CHECK(p.scale_mm == 0.35 && p.pad_texels == 3 && !p.multiscale_stretch);
	CHECK(p.variance_mm2[5] == 8.0 && p.weight[5][0] == 0.1 && p.weight[4][0] == 0.358);
	CHECK(p.specular.lobe == SKIN_LOBE_BLINN_PHONG && p.spacing == SKIN_SPACING_LISTING);
	CHECK(p.albedo_mix == 0.5);	/* untouched keys keep their defaults */
	CHECK_OK(skin_params_set(&p, "blend", "1 0.5 0", "head.asset", 12, &err), &err);
	CHECK(p.blend[0] == 1.0 && p.blend[1] == 0.5 && p.blend[2] == 0.0);
	CHECK_OK(skin_params_set(&p, "pad_texels", "all", "head.asset", 13, &err), &err);
	CHECK(p.pad_texels == SKIN_PAD_ALL);
}

static void test_errors(void)
{
	struct skin_params p;
	struct error err = ERROR_INIT;
	const char *path;

	skin_params_default(&p);
	CHECK(skin_params_set(&p, "rim_exp", "2", "drake.asset", 12, &err) == -1);
	CHECK(strstr(err.msg, "drake.asset:12: unknown parameter 'rim_exp'") &&
	      strstr(err.msg, "known: gaussian1, ") && strstr(err.msg, "scale_mm"));
	error_clear(&err);
	CHECK(skin_params_set(&p, "albedo_mix", "1.5", "drake.asset", 4, &err) == -1);
	CHECK(strstr(err.msg, "drake.asset:4: albedo_mix '1.5' is not a number in [0, 1]") != NULL);
	error_clear(&err);
	CHECK(skin_params_set(&p, "bent", "0.8 0.3", "drake.asset", 5, &err) == -1);
	CHECK(strstr(err.msg, "drake.asset:5: bent '0.8 0.3'") != NULL);
	error_clear(&err);
	CHECK(skin_params_set(&p, "pad_texels", "2.5", "drake.asset", 6, &err) == -1);
	CHECK(strstr(err.msg, "not 'all' or a whole number") != NULL);
	error_clear(&err);
	CHECK(skin_params_set(&p, "gaussian2", "0 0.1 0.1 0.1", "drake.asset", 7, &err) == -1);
	CHECK(strstr(err.msg, "drake.asset:7: gaussian2") != NULL);
	error_clear(&err);
	CHECK(skin_params_set(&p, "roughness", "nan", "drake.asset", 8, &err) == -1);
	error_clear(&err);

	path = scratch_file("bad.ini", "[sog]\ntap_spacing = exact\nscale_mm = 0.3\n");
	CHECK(skin_params_load(path, &p, &err) == -1);
	CHECK(strstr(err.msg, "bad.ini:3: 'scale_mm' belongs in [12tap], not [sog]") != NULL);
	error_clear(&err);
	path = scratch_file("bad.ini", "[skin]\n");
	CHECK(skin_params_load(path, &p, &err) == -1 && strstr(err.msg, "bad.ini:1: unknown section"));
	error_clear(&err);
	path = scratch_file("bad.ini", "[profile]\ngaussian3 = 0.04 0.1 0.2 0\n");
	CHECK(skin_params_load(path, &p, &err) == -1);
	CHECK(strstr(err.msg, "gaussian3's variance 0.04 mm^2 is not above gaussian2's") != NULL);
}

/* $LIGHTABLE_ROOT's preset, else the nearest one in a folder above the test binary. */
static void find_shipped(void)
{
	const char *root = getenv("LIGHTABLE_ROOT");
	char exe[2048];
	ssize_t n;
	char *slash;

	if (root && *root) {
		snprintf(shipped, sizeof(shipped), "%s/presets/shading/skin.ini", root);
		return;
	}
	n = readlink("/proc/self/exe", exe, sizeof(exe) - 1);
	exe[n > 0 ? n : 0] = '\0';
	while ((slash = strrchr(exe, '/')) != NULL) {
		*slash = '\0';
		snprintf(shipped, sizeof(shipped), "%s/presets/shading/skin.ini", exe);
		if (access(shipped, R_OK) == 0)
			return;
	}
}

int main(int argc, char **argv)
{
	static const struct test_case cases[] = {
		T(test_shipped_equals_defaults), T(test_overrides), T(test_errors),
	};
	int rc;

	find_shipped();
	scratch_open("test_skin_params");
	rc = test_main("skin_params", cases, (int)(sizeof(cases) / sizeof(cases[0])), argc, argv);
	scratch_close();
	return rc;
}
