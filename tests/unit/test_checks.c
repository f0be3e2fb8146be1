/*
 * test_checks.c - the check stage on maps whose answers are known: files
 * written with the tool's own image writer, then check_map() with rules
 * given as text.  Percentiles of a known ramp, the talk's 35/255 through
 * gamma 2.2, alpha deciding which texels count, normal-map decoding, NaN,
 * the thumbnail and heat map the HTML report draws, the dense regions of
 * a finding, and a map nothing gives a role reported, never passed.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "check/checks.h"
#include "io/color.h"
#include "io/image_io.h"
#include "io/rules.h"
#include "scratch.h"
#include "check_fixture.h"
#include "test.h"

static struct color_config *cfg;

/* Writes img to scratch/name with the given type; returns the path. */
static const char *write_image(const char *name, const struct image *img, enum pixel_type type)
{
	static char path[512];
	struct image_write_options opt;
	struct error err = ERROR_INIT;

	memset(&opt, 0, sizeof(opt));
	opt.type = type;
	snprintf(path, sizeof(path), "%s/%s", scratch, name);
	if (image_write(path, img, &opt, &err)) {
		fprintf(stderr, "image_write: %s\n", err.msg);
		test_failures_in_case++;
	}
	return path;
}

/* Runs check_map on path with the rules in text; the roles come from the rules. */
static int run_check(const char *path, const char *rules_text, struct check_file *out,
		     struct error *err)
{
	return check_with_rules(cfg, path, rules_text, out, err);
}

static const struct finding *find(const struct check_file *f, const char *check)
{
	int i;

	for (i = 0; i < f->nfindings; i++)
		if (!strcmp(f->findings[i].check, check))
			return &f->findings[i];
	return NULL;
}

static const char diffuse_rules[] =
	"[role diffuse]\nmatch = *_col.*\n"
	"[rule d]\nrole = diffuse\n"
	"darkness.level = 0.1\ndarkness.max_fraction = 0.05\ndarkness.severity = error\n"
	"histogram.p1_min = 0.02\nhistogram.severity = warning\n";

/* A linear float ramp: texel i of n holds (i + 0.5) / n, so percentile q is q. */
static void test_ramp_percentiles(void)
{
	struct image img;
	struct check_file f;
	struct error err = ERROR_INIT;
	const struct finding *fd;
	int x, y, n = 256 * 256;

	CHECK_OK(image_alloc(&img, 256, 256, 3, &err), &err);
	for (y = 0; y < 256; y++)
		for (x = 0; x < 256; x++) {
			float v = (float)((y * 256 + x) + 0.5) / (float)n;
			float *p = image_at(&img, x, y);
			p[0] = p[1] = p[2] = v;
		}
	CHECK_OK(run_check(write_image("ramp_col.exr", &img, PIXEL_FLOAT), diffuse_rules, &f, &err), &err);
	CHECK(f.m.has_percentiles);
	CHECK_NEAR(f.m.p1, 0.01, 0.01 * 0.005);	/* bins are at most 0.4% wide */
	CHECK_NEAR(f.m.p5, 0.05, 0.05 * 0.005);
	CHECK_NEAR(f.m.p50, 0.50, 0.50 * 0.005);
	CHECK_NEAR(f.m.p99, 0.99, 0.99 * 0.005);
	CHECK_NEAR(f.m.mean_luminance, 0.5, 1e-4);
	CHECK_NEAR(f.m.dark_fraction, 0.1, 2.0 / n);
	CHECK_NEAR(f.m.dynamic_range, 99.0, 1.0);
	/* 10% dark against a 5% limit: an error, boxed on the top rows where the darks are */
	fd = find(&f, "darkness");
	CHECK(fd && fd->severity == SEV_ERROR);
	if (fd) {
		CHECK_NEAR(fd->value, 0.1, 2.0 / n);
		CHECK_NEAR(fd->threshold, 0.05, 1e-12);
		CHECK(fd->has_region && fd->y0 == 0 && fd->y1 == 25 && fd->x0 == 0 && fd->x1 == 255);
		CHECK(strstr(fd->rule, "rule d, t.rules:") != NULL);
	}
	/* p1 = 0.01 is below the 0.02 limit */
	fd = find(&f, "histogram.p1");
	CHECK(fd && fd->severity == SEV_WARNING);
	/* the heat map marks the top tenth, nothing below it */
	CHECK(f.heatmap.width == 256 && f.heatmap.height == 256);
	CHECK_NEAR(f.heatmap.data[0], 1.0, 1e-6);
	CHECK_NEAR(f.heatmap.data[200 * 256], 0.0, 1e-6);
	/* the thumbnail is display-referred: linear 0.5 shows as sRGB 0.735 */
	CHECK(f.thumbnail.width == 256 && f.thumbnail.channels == 3);
	CHECK_NEAR(image_at(&f.thumbnail, 128, 128)[0], 0.7354, 0.01);
	release_file(&f);
	image_release(&img);
}

/* The talk's 8-bit 35 through gamma 2.2 is 0.0126; through sRGB 0.0168. */
static void test_talk_values(void)
{
	struct image img;
	struct check_file f;
	struct error err = ERROR_INIT;
	const char *path;
	char rules[512];
	size_t i;

	CHECK_OK(image_alloc(&img, 64, 64, 3, &err), &err);
	for (i = 0; i < 64 * 64 * 3; i++)
		img.data[i] = 35.0f / 255.0f;
	path = write_image("talk_col.png", &img, PIXEL_U8);
	snprintf(rules, sizeof(rules), "%scolorspace = Gamma 2.2\n", diffuse_rules);
	CHECK_OK(run_check(path, rules, &f, &err), &err);
	CHECK_NEAR(f.m.p50, pow(35.0 / 255.0, 2.2), 0.0126 * 0.005);
	CHECK(!strcmp(f.colorspace, "Gamma 2.2"));
	release_file(&f);
	CHECK_OK(run_check(path, diffuse_rules, &f, &err), &err);	/* the file's own sRGB */
	CHECK_NEAR(f.m.p50, 0.0168, 0.0168 * 0.01);
	release_file(&f);
	/* a colour space the config does not know is an error naming the file and rule */
	snprintf(rules, sizeof(rules), "%scolorspace = NoSuchSpace\n", diffuse_rules);
	error_clear(&err);
	CHECK(run_check(path, rules, &f, &err) == -1);
	CHECK(err.code == ERR_NOTFOUND && strstr(err.msg, "talk_col.png") && strstr(err.msg, "NoSuchSpace") &&
	      strstr(err.msg, "t.rules:"));
	release_file(&f);
	image_release(&img);
}

/* Only opaque texels count: a black, transparent half is not unlightable. */
static void test_alpha_mask(void)
{
	struct image img;
	struct check_file f;
	struct error err = ERROR_INIT;
	int x, y;

	CHECK_OK(image_alloc(&img, 64, 64, 4, &err), &err);
	for (y = 0; y < 64; y++)
		for (x = 0; x < 64; x++) {
			float *p = image_at(&img, x, y);
			int opaque = x < 32;
			p[0] = p[1] = p[2] = opaque ? 0.8f : 0.0f;
			p[3] = opaque ? 1.0f : 0.0f;
		}
	CHECK_OK(run_check(write_image("alpha_col.png", &img, PIXEL_U8), diffuse_rules, &f, &err), &err);
	CHECK_NEAR(f.m.coverage, 0.5, 1e-9);
	CHECK_NEAR(f.m.dark_fraction, 0.0, 1e-9);
	CHECK(find(&f, "darkness") == NULL);
	release_file(&f);
	image_release(&img);
}

static const char normal_rules[] =
	"[role normal]\nmatch = *_nrm.*\n"
	"[rule n]\nrole = normal\nnormal_map.severity = error\n"
	"normal_map.max_off_length_fraction = 0.05\nnormal_map.max_negative_blue_fraction = 0.01\n";

static void test_normal_map(void)
{
	struct image img;
	struct check_file f;
	struct error err = ERROR_INIT;
	const struct finding *fd;
	int x, y;

	/* a bumpy unit normal field, with a quarter of its rows flipped into the surface */
	CHECK_OK(image_alloc(&img, 64, 64, 3, &err), &err);
	for (y = 0; y < 64; y++)
		for (x = 0; x < 64; x++) {
			float nx = 0.3f * sinf(0.4f * (float)x), ny = 0.3f * cosf(0.3f * (float)y);
			float nz = sqrtf(1.0f - nx * nx - ny * ny) * (y < 16 ? -1.0f : 1.0f);
			float *p = image_at(&img, x, y);
			p[0] = 0.5f * nx + 0.5f;
			p[1] = 0.5f * ny + 0.5f;
			p[2] = 0.5f * nz + 0.5f;
		}
	CHECK_OK(run_check(write_image("bumps_nrm.png", &img, PIXEL_U16), normal_rules, &f, &err), &err);
	CHECK(f.m.has_normal_map);
	CHECK_NEAR(f.m.normal_mean_length, 1.0, 1e-3);
	CHECK_NEAR(f.m.normal_off_length_fraction, 0.0, 1e-9);
	CHECK_NEAR(f.m.normal_negative_blue_fraction, 0.25, 1e-9);
	fd = find(&f, "normal_map.blue");
	CHECK(fd && fd->severity == SEV_ERROR && fd->has_region && fd->y0 == 0 && fd->y1 == 15);
	CHECK(find(&f, "normal_map.length") == NULL);
	CHECK(!strcmp(f.colorspace, "raw"));	/* data: not decoded */
	release_file(&f);
	image_release(&img);

	/* one channel is not a normal map: an error for the file, not a finding */
	CHECK_OK(image_alloc(&img, 16, 16, 1, &err), &err);
	error_clear(&err);
	CHECK(run_check(write_image("grey_nrm.png", &img, PIXEL_U8), normal_rules, &f, &err) == -1);
	CHECK(err.code == ERR_FORMAT && strstr(err.msg, "grey_nrm.png") && strstr(err.msg, "3 channels"));
	release_file(&f);
	image_release(&img);
}

static void test_nonfinite(void)
{
	struct image img;
	struct check_file f;
	struct error err = ERROR_INIT;
	const struct finding *fd;
	size_t i;

	CHECK_OK(image_alloc(&img, 32, 32, 3, &err), &err);
	for (i = 0; i < 32 * 32 * 3; i++)
		img.data[i] = 0.5f;
	image_at(&img, 5, 7)[1] = NAN;
	image_at(&img, 20, 9)[0] = INFINITY;
	CHECK_OK(run_check(write_image("nan_col.exr", &img, PIXEL_FLOAT),
			   "[rule any]\nmatch = *.exr\nhygiene.severity = error\n", &f, &err), &err);
	fd = find(&f, "hygiene.nonfinite");
	CHECK(fd && fd->value == 2 && fd->has_region && fd->x0 == 5 && fd->x1 == 20 && fd->y0 == 7 &&
	      fd->y1 == 9);
	CHECK(!f.m.has_percentiles || isfinite(f.m.p50));
	release_file(&f);
	image_release(&img);
}

/*
 * An 8 x 8 dark block on one 8-texel cell, and two dark texels far apart:
 * the overall box spans them all and says how little of it is dark; the
 * one dense region is the block, all of it dark, holding 64 of the 66.
 */
static void test_dense_regions(void)
{
	struct image img;
	struct check_file f;
	struct error err = ERROR_INIT;
	const struct finding *fd;
	size_t i;
	int x, y;

	CHECK_OK(image_alloc(&img, 64, 64, 3, &err), &err);
	for (i = 0; i < 64 * 64 * 3; i++)
		img.data[i] = 0.5f;
	for (y = 8; y < 16; y++)
		for (x = 40; x < 48; x++)
			image_at(&img, x, y)[0] = image_at(&img, x, y)[1] = image_at(&img, x, y)[2] = 0.01f;
	for (i = 0; i < 3; i++)
		image_at(&img, 2, 60)[i] = image_at(&img, 60, 2)[i] = 0.01f;
	CHECK_OK(run_check(write_image("spots_col.exr", &img, PIXEL_FLOAT),
			   "[role diffuse]\nwords = col\n[rule d]\nrole = diffuse\ndarkness.level = 0.1\n"
			   "darkness.max_fraction = 0.005\ndarkness.severity = error\n", &f, &err), &err);
	fd = find(&f, "darkness");
	CHECK(fd && fd->has_region && fd->x0 == 2 && fd->x1 == 60 && fd->y0 == 2 && fd->y1 == 60);
	CHECK(fd && fd->region_texels == 66);
	CHECK_NEAR(fd ? fd->region_fraction : 0, 66.0 / (59.0 * 59.0), 1e-12);
	CHECK(fd && fd->nregions == 1 && fd->regions[0].x0 == 40 && fd->regions[0].x1 == 47 &&
	      fd->regions[0].y0 == 8 && fd->regions[0].y1 == 15 && fd->regions[0].texels == 64);
	CHECK_NEAR(fd ? fd->regions[0].fraction : 0, 1.0, 1e-12);
	CHECK_NEAR(fd ? fd->regions_share : 0, 64.0 / 66.0, 1e-12);
	CHECK_NEAR(f.m.flagged_fraction, 66.0 / 4096.0, 1e-12);
	release_file(&f);
	image_release(&img);
}

/*
 * No map role: an "unchecked" warning with the name's words, hygiene only
 * (the file is read; no histogram); no rule at all: the same finding,
 * without reading the file; unchecked.severity = error makes it an error.
 */
static void test_unchecked(void)
{
	struct image img;
	struct check_file f;
	struct error err = ERROR_INIT;
	const struct finding *fd;
	const char *path;
	size_t i;

	CHECK_OK(image_alloc(&img, 16, 16, 3, &err), &err);
	for (i = 0; i < 16 * 16 * 3; i++)
		img.data[i] = 0.001f;	/* far too dark: would fail darkness if it were checked */
	path = write_image("Body_tex_003.exr", &img, PIXEL_FLOAT);
	CHECK_OK(run_check(path, diffuse_rules, &f, &err), &err);
	CHECK(f.unchecked == 1);
	fd = find(&f, "unchecked");
	CHECK(f.nfindings == 1 && fd && fd->severity == SEV_WARNING);
	CHECK(fd && strstr(fd->message, "words of its name: body tex 003"));
	CHECK(!f.m.has_percentiles && !f.m.has_dark);
	release_file(&f);
	CHECK_OK(run_check(path, "[rule maps]\nmatch = *.exr\nunchecked.severity = error\nhygiene.severity = warning\n"
			   "hygiene.power_of_two = yes\n", &f, &err), &err);
	fd = find(&f, "unchecked");
	CHECK(f.unchecked && fd && fd->severity == SEV_ERROR && strstr(fd->rule, "t.rules:3"));
	CHECK(f.width == 16);	/* read: hygiene ran */
	release_file(&f);
	/* a role but no rule: not even read */
	CHECK_OK(run_check(write_image("hero_col.exr", &img, PIXEL_FLOAT), "[role diffuse]\nwords = col\n"
			   "[rule other]\nmatch = *.png\nhygiene.severity = warning\n", &f, &err), &err);
	fd = find(&f, "unchecked");
	CHECK(f.unchecked && fd && strstr(fd->message, "no rule selects this diffuse map") && f.width == 0);
	release_file(&f);
	image_release(&img);
}

/*
 * check_count_nonzero and check_count_nonzero_both against plain loops, for every length 0..40 (the
 * 8-byte words and the tail) and every start 0..7, on bytes that try its
 * carries: 0, 1, 0x7f, 0x80, 0x81, 0xfe, 0xff and a run of all of them.
 */
static void test_count_nonzero(void)
{
	static const uint8_t values[] = { 0, 1, 0x7f, 0x80, 0x81, 0xfe, 0xff, 0, 0, 0x40, 0x01, 0 };
	uint8_t buf[64];
	size_t i, n, start, want;
	int bad = 0;

	for (i = 0; i < sizeof(buf); i++)
		buf[i] = values[(i * 5 + i / 12) % sizeof(values)];	/* 5 and 12 coprime: every value, in changing orders */
	for (start = 0; start < 8; start++) {
		for (n = 0; n <= 40; n++) {
			for (i = 0, want = 0; i < n; i++)
				want += buf[start + i] != 0;
			bad += check_count_nonzero(buf + start, n) != want;
			for (i = 0, want = 0; i < n; i++)	/* against the same bytes 3 further on */
				want += buf[start + i] && buf[start + 3 + i];
			bad += check_count_nonzero_both(buf + start, buf + start + 3, n) != want;
		}
	}
	memset(buf, 0xff, sizeof(buf));
	CHECK(check_count_nonzero(buf, sizeof(buf)) == sizeof(buf));
	CHECK(bad == 0);
}

int main(int argc, char **argv)
{
	static const struct test_case cases[] = {
		T(test_ramp_percentiles), T(test_talk_values), T(test_alpha_mask), T(test_normal_map),
		T(test_nonfinite), T(test_dense_regions), T(test_unchecked), T(test_count_nonzero),
	};
	struct error err = ERROR_INIT;
	const char *root = getenv("LIGHTABLE_ROOT");
	int rc;

	if (root && !getenv("LIGHTABLE_DATA"))
		setenv("LIGHTABLE_DATA", root, 1);
	unsetenv("OCIO");
	cfg = color_config_load(NULL, &err);
	if (!cfg) {
		fprintf(stderr, "colour config: %s\n", err.msg);
		return 1;
	}
	scratch_open("test_checks");
	rc = test_main("checks", cases, (int)(sizeof(cases) / sizeof(cases[0])), argc, argv);
	scratch_close();
	color_config_free(cfg);
	return rc;
}
