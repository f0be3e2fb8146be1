/*
 * test_color.c - io/color_ocio.cpp against the bundled config: the exact
 * sRGB curve, gamma 2.2, round trips, channel handling, names, and which
 * config file wins (--colorconfig, then $OCIO, then the bundled one).
 */
#define _GNU_SOURCE
#include <limits.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io/color.h"
#include "test.h"

static char repo_root[PATH_MAX];
static char scratch[PATH_MAX];

/* The repository: $LIGHTABLE_ROOT, else four levels above build/<cfg>/tests/test_color. */
static void find_repo_root(void)
{
	const char *env = getenv("LIGHTABLE_ROOT");
	char exe[PATH_MAX];
	ssize_t n;
	int i;

	if (env && *env) {
		snprintf(repo_root, sizeof(repo_root), "%s", env);
		return;
	}
	n = readlink("/proc/self/exe", exe, sizeof(exe) - 1);
	exe[n > 0 ? n : 0] = '\0';
	for (i = 0; i < 4; i++) {
		char *slash = strrchr(exe, '/');
		if (slash)
			*slash = '\0';
	}
	snprintf(repo_root, sizeof(repo_root), "%s", exe);
}

/* Bundled config lookup goes through $LIGHTABLE_DATA; $OCIO must not interfere. */
static void use_bundled(void)
{
	if (!repo_root[0])
		find_repo_root();
	setenv("LIGHTABLE_DATA", repo_root, 1);
	unsetenv("OCIO");
}

static struct color_config *load_bundled(void)
{
	struct error err = ERROR_INIT;
	struct color_config *cfg;

	use_bundled();
	cfg = color_config_load(NULL, &err);
	if (!cfg)
		fprintf(stderr, "bundled config: %s\n", err.msg);
	return cfg;
}

static void make_scratch(void)
{
	if (!scratch[0]) {
		snprintf(scratch, sizeof(scratch), "/tmp/lt_test_color_XXXXXX");
		if (!mkdtemp(scratch))
			scratch[0] = '\0';
	}
}

static void drop_scratch(void)
{
	if (scratch[0])
		CHECK(rmdir(scratch) == 0);
	scratch[0] = '\0';
}

static int write_text(const char *path, const char *text)
{
	FILE *f = fopen(path, "w");

	if (!f)
		return -1;
	fputs(text, f);
	return fclose(f);
}

/* IEC 61966-2-1 decode, written out here independently of the config. */
static double srgb_decode(double v)
{
	return v <= 0.04045 ? v / 12.92 : pow((v + 0.055) / 1.055, 2.4);
}

static float convert1(struct color_config *cfg, const char *src, const char *dst, float v)
{
	struct error err = ERROR_INIT;
	float px[3] = { v, v, v };

	if (color_convert(cfg, src, dst, px, 1, 3, &err) != 0) {
		fprintf(stderr, "convert %s -> %s: %s\n", src, dst, err.msg);
		return NAN;
	}
	return px[1];
}

static void test_bundled_source(void)
{
	struct color_config *cfg = load_bundled();
	const char *src;

	CHECK(cfg != NULL);
	if (!cfg)
		return;
	src = color_config_source(cfg);
	CHECK(strstr(src, "presets/ocio/config.ocio") != NULL);
	CHECK(strcmp(color_linear_space(cfg), "linear") == 0);
	color_config_free(cfg);
	color_config_free(NULL);
}

/* CHECKS-REFERENCE.md: 35 and 151 through the exact sRGB curve are 0.0168 and 0.309. */
static void test_srgb_curve(void)
{
	struct color_config *cfg = load_bundled();
	int code;

	if (!cfg) {
		CHECK(cfg != NULL);
		return;
	}
	CHECK_NEAR(convert1(cfg, "sRGB", "linear", 35.0f / 255), 0.0168, 5e-5);
	CHECK_NEAR(convert1(cfg, "sRGB", "linear", 151.0f / 255), 0.309, 5e-4);
	/* every 8-bit code, including the linear segment below 0.04045 */
	for (code = 0; code <= 255; code++) {
		double v = code / 255.0;
		float got = convert1(cfg, "sRGB", "linear", (float)v);
		if (fabs(got - srgb_decode(v)) > 2e-6 + 1e-5 * srgb_decode(v)) {
			CHECK_NEAR(got, srgb_decode(v), 2e-6 + 1e-5 * srgb_decode(v));
			break;
		}
	}
	CHECK_NEAR(convert1(cfg, "sRGB", "linear", 10.0f / 255), 10.0 / 255 / 12.92, 1e-6);
	CHECK_NEAR(convert1(cfg, "linear", "sRGB", 0.0168f), 35.0 / 255, 5e-4);
	color_config_free(cfg);
}

/* The talk's numbers, which it truncates: (35/255)^2.2 = 0.01266, (151/255)^2.2 = 0.3158. */
static void test_gamma22(void)
{
	struct color_config *cfg = load_bundled();

	if (!cfg) {
		CHECK(cfg != NULL);
		return;
	}
	CHECK_NEAR(convert1(cfg, "Gamma 2.2", "linear", 35.0f / 255), 0.0126, 1e-4);
	CHECK_NEAR(convert1(cfg, "Gamma 2.2", "linear", 35.0f / 255), pow(35.0 / 255, 2.2), 1e-7);
	CHECK_NEAR(convert1(cfg, "gamma22", "linear", 151.0f / 255), 0.315, 1e-3);
	CHECK_NEAR(convert1(cfg, "gamma22", "linear", 151.0f / 255), pow(151.0 / 255, 2.2), 1e-6);
	CHECK_NEAR(convert1(cfg, "Gamma2.2", "linear", 0.5f), pow(0.5, 2.2), 1e-6);
	color_config_free(cfg);
}

static void test_round_trip(void)
{
	struct color_config *cfg = load_bundled();
	struct error err = ERROR_INIT;
	float px[3 * 1001], orig[3 * 1001];
	double worst = 0;
	int i;

	if (!cfg) {
		CHECK(cfg != NULL);
		return;
	}
	for (i = 0; i < 3 * 1001; i++)
		px[i] = orig[i] = (float)(i / 3) / 1000.0f * (float)(1 + i % 3) / 3.0f;
	CHECK_OK(color_convert(cfg, "linear", "sRGB", px, 1001, 3, &err), &err);
	CHECK(px[3 * 500] > orig[3 * 500] + 0.1f);	/* it did encode */
	CHECK_OK(color_convert(cfg, "sRGB", "linear", px, 1001, 3, &err), &err);
	for (i = 0; i < 3 * 1001; i++)
		if (fabs(px[i] - orig[i]) > worst)
			worst = fabs(px[i] - orig[i]);
	CHECK(worst < 1e-5);
	color_config_free(cfg);
}

/* 1 channel: grey as R=G=B; 2 and 4: alpha untouched; 5: channels 3, 4 untouched. */
static void test_channels(void)
{
	struct color_config *cfg = load_bundled();
	struct error err = ERROR_INIT;
	const float v = 151.0f / 255;
	float grey[2] = { v, 35.0f / 255 };
	float ga[4] = { v, 0.25f, v, 0.75f };
	float rgba[8] = { v, v, v, 0.5f, 0, 1, v, 0.3f };
	float five[10] = { v, v, v, 0.5f, 0.9f, v, v, v, 0.25f, 2.0f };
	double lin = srgb_decode(v);

	if (!cfg) {
		CHECK(cfg != NULL);
		return;
	}
	CHECK_OK(color_convert(cfg, "sRGB", "linear", grey, 2, 1, &err), &err);
	CHECK_NEAR(grey[0], lin, 1e-5);
	CHECK_NEAR(grey[1], srgb_decode(35.0 / 255), 1e-6);

	CHECK_OK(color_convert(cfg, "sRGB", "linear", ga, 2, 2, &err), &err);
	CHECK_NEAR(ga[0], lin, 1e-5);
	CHECK(ga[1] == 0.25f);
	CHECK_NEAR(ga[2], lin, 1e-5);
	CHECK(ga[3] == 0.75f);

	CHECK_OK(color_convert(cfg, "sRGB", "linear", rgba, 2, 4, &err), &err);
	CHECK_NEAR(rgba[0], lin, 1e-5);
	CHECK(rgba[3] == 0.5f);
	CHECK(rgba[4] == 0.0f);
	CHECK_NEAR(rgba[5], 1.0, 1e-6);
	CHECK(rgba[7] == 0.3f);

	CHECK_OK(color_convert(cfg, "sRGB", "linear", five, 2, 5, &err), &err);
	CHECK_NEAR(five[2], lin, 1e-5);
	CHECK(five[3] == 0.5f && five[4] == 0.9f);
	CHECK_NEAR(five[5], lin, 1e-5);
	CHECK(five[8] == 0.25f && five[9] == 2.0f);
	color_config_free(cfg);
}

/* Several full rows of 4096 pixels plus a remainder, with 4 channels (alpha kept). */
static void test_rgba_many(void)
{
	struct color_config *cfg = load_bundled();
	struct error err = ERROR_INIT;
	size_t i, n = 3 * 4096 + 77;
	float *px = malloc(n * 4 * sizeof(float));
	int bad = 0;

	if (!cfg || !px) {
		CHECK(cfg != NULL && px != NULL);
		free(px);
		color_config_free(cfg);
		return;
	}
	for (i = 0; i < n * 4; i++)
		px[i] = (float)(i % 1000) / 999.0f;
	CHECK_OK(color_convert(cfg, "sRGB", "linear", px, n, 4, &err), &err);
	for (i = 0; i < n * 4; i++) {
		double v = (double)(i % 1000) / 999.0;
		double want = i % 4 == 3 ? v : srgb_decode(v);
		if (fabs(px[i] - want) > 1e-5)
			bad++;
	}
	CHECK(bad == 0);
	free(px);
	color_config_free(cfg);
}

/* More grey pixels than one scratch chunk (4096), so the chunk loop is exercised. */
static void test_grey_many(void)
{
	struct color_config *cfg = load_bundled();
	struct error err = ERROR_INIT;
	size_t i, n = 10000;
	float *px = malloc(n * sizeof(float));
	int bad = 0;

	if (!cfg || !px) {
		CHECK(cfg != NULL && px != NULL);
		free(px);
		color_config_free(cfg);
		return;
	}
	for (i = 0; i < n; i++)
		px[i] = (float)i / (float)(n - 1);
	CHECK_OK(color_convert(cfg, "sRGB", "linear", px, n, 1, &err), &err);
	for (i = 0; i < n; i++)
		if (fabs(px[i] - srgb_decode((double)i / (double)(n - 1))) > 1e-5)
			bad++;
	CHECK(bad == 0);
	free(px);
	color_config_free(cfg);
}

static void test_names(void)
{
	struct color_config *cfg = load_bundled();
	struct error err = ERROR_INIT;
	char name[64];
	static const char *const aliases[][2] = {
		{ "srgb", "sRGB" }, { "sRGB - Texture", "sRGB" }, { "srgb_texture", "sRGB" },
		{ "color_picking", "sRGB" }, { "Linear", "linear" }, { "lin_srgb", "linear" },
		{ "Linear Rec.709 (sRGB)", "linear" }, { "scene-linear", "linear" },
		{ "scene_linear", "linear" }, { "gamma22", "Gamma 2.2" },
		{ "Raw", "raw" }, { "data", "raw" }, { "Non-Color", "raw" },
		{ "Utility - Raw", "raw" }, { "default", "raw" },
	};
	size_t i;

	if (!cfg) {
		CHECK(cfg != NULL);
		return;
	}
	for (i = 0; i < sizeof(aliases) / sizeof(aliases[0]); i++) {
		name[0] = '\0';
		CHECK_OK(color_space_canonical(cfg, aliases[i][0], name, sizeof(name), &err), &err);
		if (strcmp(name, aliases[i][1]) != 0) {
			fprintf(stderr, "'%s' resolved to '%s', expected '%s'\n",
				aliases[i][0], name, aliases[i][1]);
			CHECK(strcmp(name, aliases[i][1]) == 0);
		}
	}
	CHECK(color_space_known(cfg, "sRGB"));
	CHECK(color_space_known(cfg, "Non-Color"));
	CHECK(!color_space_known(cfg, "ACEScg"));
	CHECK(!color_space_known(cfg, ""));
	CHECK(!color_space_known(cfg, NULL));

	CHECK(color_space_is_data(cfg, "raw"));
	CHECK(color_space_is_data(cfg, "data"));
	CHECK(color_space_is_data(cfg, "Non-Color"));
	CHECK(!color_space_is_data(cfg, "sRGB"));
	CHECK(!color_space_is_data(cfg, "linear"));
	CHECK(!color_space_is_data(cfg, "nonesuch"));

	CHECK(color_space_canonical(cfg, "nonesuch", name, sizeof(name), &err) == -1);
	CHECK(err.code == ERR_NOTFOUND);
	color_config_free(cfg);
}

static void test_unknown_space(void)
{
	struct color_config *cfg = load_bundled();
	struct error err = ERROR_INIT;
	float px[3] = { 0.5f, 0.5f, 0.5f };
	char expect[PATH_MAX + 64];

	if (!cfg) {
		CHECK(cfg != NULL);
		return;
	}
	CHECK(color_convert(cfg, "foo", "linear", px, 1, 3, &err) == -1);
	CHECK(err.code == ERR_NOTFOUND);
	snprintf(expect, sizeof(expect), "unknown colour space 'foo' in config '%s'",
		 color_config_source(cfg));
	CHECK(strcmp(err.msg, expect) == 0);
	CHECK(px[0] == 0.5f);

	error_clear(&err);
	CHECK(color_convert(cfg, "sRGB", "bar", px, 1, 3, &err) == -1);
	CHECK(strstr(err.msg, "'bar'") != NULL);
	CHECK(px[0] == 0.5f);
	color_config_free(cfg);
}

/* Data spaces are never converted: sRGB -> raw leaves values as they are. */
static void test_raw_is_passthrough(void)
{
	struct color_config *cfg = load_bundled();
	struct error err = ERROR_INIT;
	float px[3] = { 0.5f, 0.25f, 1.0f };

	if (!cfg) {
		CHECK(cfg != NULL);
		return;
	}
	CHECK_OK(color_convert(cfg, "sRGB", "raw", px, 1, 3, &err), &err);
	CHECK(px[0] == 0.5f && px[1] == 0.25f && px[2] == 1.0f);
	CHECK_OK(color_convert(cfg, "raw", "linear", px, 1, 3, &err), &err);
	CHECK(px[0] == 0.5f && px[1] == 0.25f && px[2] == 1.0f);
	color_config_free(cfg);
}

static void test_display(void)
{
	struct color_config *cfg = load_bundled();
	struct error err = ERROR_INIT;
	float px[4] = { (float)srgb_decode(35.0 / 255), (float)srgb_decode(151.0 / 255), 1.0f, 0.5f };
	float raw[3] = { 0.0168f, 0.309f, 2.0f };

	if (!cfg) {
		CHECK(cfg != NULL);
		return;
	}
	CHECK_OK(color_to_display(cfg, "sRGB", "Standard", px, 1, 4, &err), &err);
	CHECK_NEAR(px[0] * 255, 35, 0.01);
	CHECK_NEAR(px[1] * 255, 151, 0.01);
	CHECK_NEAR(px[2], 1.0, 1e-5);
	CHECK(px[3] == 0.5f);

	px[0] = (float)srgb_decode(35.0 / 255);
	CHECK_OK(color_to_display(cfg, NULL, NULL, px, 1, 1, &err), &err);
	CHECK_NEAR(px[0] * 255, 35, 0.01);

	CHECK_OK(color_to_display(cfg, "sRGB", "Raw", raw, 1, 3, &err), &err);
	CHECK(raw[0] == 0.0168f && raw[2] == 2.0f);

	CHECK(color_to_display(cfg, "P3", "Standard", raw, 1, 3, &err) == -1);
	CHECK(err.code == ERR_NOTFOUND && strstr(err.msg, "'P3'") != NULL);
	error_clear(&err);
	CHECK(color_to_display(cfg, "sRGB", "Filmic", raw, 1, 3, &err) == -1);
	CHECK(err.code == ERR_NOTFOUND && strstr(err.msg, "'Filmic'") != NULL);
	color_config_free(cfg);
}

struct thread_job {
	struct color_config *cfg;
	float px[3 * 2000];
	int failed;
};

static void *convert_job(void *arg)
{
	struct thread_job *job = arg;
	struct error err = ERROR_INIT;
	int i;

	for (i = 0; i < 3 * 2000; i++)
		job->px[i] = (float)(i % 256) / 255.0f;
	job->failed = color_convert(job->cfg, "sRGB", "linear", job->px, 2000, 3, &err) ||
		      color_convert(job->cfg, "linear", "Gamma 2.2", job->px, 2000, 3, &err);
	return NULL;
}

/* One config shared by several threads (OpenColorIO's processor cache is locked). */
static void test_threads(void)
{
	struct color_config *cfg = load_bundled();
	static struct thread_job jobs[4];
	pthread_t tid[4];
	int t, i, bad = 0;

	if (!cfg) {
		CHECK(cfg != NULL);
		return;
	}
	for (t = 0; t < 4; t++) {
		jobs[t].cfg = cfg;
		CHECK(pthread_create(&tid[t], NULL, convert_job, &jobs[t]) == 0);
	}
	for (t = 0; t < 4; t++)
		pthread_join(tid[t], NULL);
	for (t = 0; t < 4; t++) {
		CHECK(jobs[t].failed == 0);
		for (i = 0; i < 3 * 2000; i++) {
			double v = (double)(i % 256) / 255.0;
			if (fabs(jobs[t].px[i] - pow(srgb_decode(v), 1 / 2.2)) > 2e-5)
				bad++;
		}
	}
	CHECK(bad == 0);
	color_config_free(cfg);
}

struct display_job {
	struct color_config *cfg;
	pthread_barrier_t *go;
	float out[3];
	int failed;
};

static void *display_job(void *arg)
{
	struct display_job *job = arg;
	struct error err = ERROR_INIT;
	int i;

	pthread_barrier_wait(job->go);
	for (i = 0; i < 20 && !job->failed; i++) {
		float px[3] = { 0.18f, 0.5f, 1.0f };

		job->failed = color_to_display(job->cfg, NULL, NULL, px, 1, 3, &err);
		memcpy(job->out, px, sizeof(px));
	}
	return NULL;
}

/*
 * Display conversions from several threads at once on a fresh config, the
 * default display and view resolved by name each time, as check's parallel
 * thumbnails do: the name queries must not race (color_ocio.cpp's
 * names_lock; without it, a check of 35 maps read freed names or "unknown
 * display ''" in 8 runs of 40 under AddressSanitizer).  The race is in the
 * config's first name queries, so each round takes a new config and the
 * threads start together.
 */
static void test_display_threads(void)
{
	static struct display_job jobs[4];
	pthread_barrier_t go;
	pthread_t tid[4];
	int round, t, bad = 0;

	for (round = 0; round < 200 && !bad; round++) {
		struct color_config *cfg = load_bundled();

		if (!cfg) {
			CHECK(cfg != NULL);
			return;
		}
		pthread_barrier_init(&go, NULL, 4);
		for (t = 0; t < 4; t++) {
			jobs[t].cfg = cfg;
			jobs[t].go = &go;
			jobs[t].failed = 0;
			CHECK(pthread_create(&tid[t], NULL, display_job, &jobs[t]) == 0);
		}
		for (t = 0; t < 4; t++)
			pthread_join(tid[t], NULL);
		pthread_barrier_destroy(&go);
		for (t = 0; t < 4; t++)	/* one processor for all: the same bits */
			bad += jobs[t].failed || memcmp(jobs[t].out, jobs[0].out, sizeof(jobs[0].out)) != 0;
		color_config_free(cfg);
	}
	CHECK(bad == 0);
}

static const char env_config[] =
	"ocio_profile_version: 2\n"
	"roles:\n"
	"  scene_linear: env_linear\n"
	"  default: env_linear\n"
	"displays:\n"
	"  env_display:\n"
	"    - !<View> {name: Standard, colorspace: env_linear}\n"
	"colorspaces:\n"
	"  - !<ColorSpace>\n"
	"    name: env_linear\n"
	"    isdata: false\n";

/* $OCIO replaces the bundled config; --colorconfig replaces $OCIO. */
static void test_config_precedence(void)
{
	struct error err = ERROR_INIT;
	struct color_config *cfg;
	char env_path[PATH_MAX + 32], bundled[PATH_MAX + 32];

	use_bundled();
	make_scratch();
	CHECK(scratch[0] != '\0');
	snprintf(env_path, sizeof(env_path), "%s/env.ocio", scratch);
	snprintf(bundled, sizeof(bundled), "%s/presets/ocio/config.ocio", repo_root);
	CHECK(write_text(env_path, env_config) == 0);

	setenv("OCIO", env_path, 1);
	cfg = color_config_load(NULL, &err);
	CHECK(cfg != NULL);
	if (cfg) {
		CHECK(strcmp(color_config_source(cfg), env_path) == 0);
		CHECK(color_space_known(cfg, "env_linear"));
		CHECK(!color_space_known(cfg, "sRGB"));
		CHECK(strcmp(color_linear_space(cfg), "env_linear") == 0);
		color_config_free(cfg);
	}

	cfg = color_config_load(bundled, &err);
	CHECK(cfg != NULL);
	if (cfg) {
		CHECK(strcmp(color_config_source(cfg), bundled) == 0);
		CHECK(color_space_known(cfg, "sRGB"));
		CHECK(!color_space_known(cfg, "env_linear"));
		color_config_free(cfg);
	}

	/* an empty $OCIO is unset, as OpenColorIO itself treats it */
	setenv("OCIO", "", 1);
	cfg = color_config_load(NULL, &err);
	CHECK(cfg != NULL && color_space_known(cfg, "sRGB"));
	color_config_free(cfg);
	CHECK(err.code == ERR_OK);

	unlink(env_path);
	unsetenv("OCIO");
	drop_scratch();
}

static void test_config_errors(void)
{
	struct error err = ERROR_INIT;
	struct color_config *cfg;
	char bad[PATH_MAX + 32];

	use_bundled();
	cfg = color_config_load("/nonexistent/studio.ocio", &err);
	CHECK(cfg == NULL);
	CHECK(err.code == ERR_IO);
	CHECK(strcmp(err.msg, "cannot load colour config '/nonexistent/studio.ocio': "
		      "No such file or directory") == 0);

	error_clear(&err);
	setenv("OCIO", "/nonexistent/env.ocio", 1);
	cfg = color_config_load(NULL, &err);
	CHECK(cfg == NULL);
	CHECK(strstr(err.msg, "'/nonexistent/env.ocio'") != NULL);
	unsetenv("OCIO");

	make_scratch();
	snprintf(bad, sizeof(bad), "%s/broken.ocio", scratch);
	CHECK(write_text(bad, "ocio_profile_version: 2\ncolorspaces: [ {{{\n") == 0);
	error_clear(&err);
	cfg = color_config_load(bad, &err);
	CHECK(cfg == NULL);
	CHECK(err.code == ERR_FORMAT);
	CHECK(strncmp(err.msg, "cannot load colour config '", 27) == 0);
	CHECK(strstr(err.msg, bad) != NULL);
	unlink(bad);

	/* a directory is not a config */
	error_clear(&err);
	cfg = color_config_load(scratch, &err);
	CHECK(cfg == NULL && err.code == ERR_IO);
	CHECK(strstr(err.msg, scratch) != NULL);

	/* the bundled config missing: names what it looked for */
	setenv("LIGHTABLE_DATA", "/nonexistent", 1);
	error_clear(&err);
	cfg = color_config_load(NULL, &err);
	if (cfg) {
		/* an installed copy next to the binary was found instead */
		color_config_free(cfg);
	} else {
		CHECK(strstr(err.msg, "ocio/config.ocio") != NULL);
	}
	use_bundled();
	drop_scratch();
}

static void test_version(void)
{
	CHECK(strcmp(color_io_version(), "OpenColorIO 2.1.2") == 0);
}

TEST_MAIN("color",
	T(test_bundled_source), T(test_srgb_curve), T(test_gamma22), T(test_round_trip),
	T(test_channels), T(test_grey_many), T(test_rgba_many), T(test_names), T(test_unknown_space),
	T(test_raw_is_passthrough), T(test_display), T(test_threads), T(test_display_threads), T(test_config_precedence),
	T(test_config_errors), T(test_version))
