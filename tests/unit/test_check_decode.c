/*
 * test_check_decode.c - the check's decode of 8-bit colour maps through
 * 256-entry tables (checks.c, decode_8bit) gives exactly what converting
 * every texel through OpenColorIO gives: for the sRGB and gamma 2.2
 * curves, for grey maps, with alpha left alone, and for a conversion that
 * mixes channels (a matrix), where tables would be wrong and every texel
 * must go through OpenColorIO instead.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "check/checks.h"
#include "check/measure.h"
#include "io/color.h"
#include "io/image_io.h"
#include "io/rules.h"
#include "scratch.h"
#include "check_fixture.h"
#include "test.h"

static struct color_config *cfg;

static const char rules_head[] =
	"[role diffuse]\nmatch = *_col.*\n"
	"[rule d]\nrole = diffuse\nhistogram.severity = warning\n";

/* An sRGB curve followed by a matrix that mixes the channels. */
static const char mixed_space[] =
	"\n  - !<ColorSpace>\n"
	"    name: mixed\n"
	"    family: Texture\n"
	"    bitdepth: 32f\n"
	"    isdata: false\n"
	"    allocation: uniform\n"
	"    to_scene_reference: !<GroupTransform>\n"
	"      children:\n"
	"        - !<ExponentWithLinearTransform> {gamma: 2.4, offset: 0.055}\n"
	"        - !<MatrixTransform> {matrix: [0.9, 0.4, 0, 0, 0, 0.5, 0.2, 0, 0.3, 0, 0.4, 0, 0, 0, 0, 1]}\n";

static const char *write_u8(const char *name, const struct image *img)
{
	static char path[512];
	struct image_write_options opt;
	struct error err = ERROR_INIT;

	memset(&opt, 0, sizeof(opt));
	opt.type = PIXEL_U8;
	snprintf(path, sizeof(path), "%s/%s", scratch, name);
	CHECK_OK(image_write(path, img, &opt, &err), &err);
	return path;
}

static int run_check(const struct color_config *c, const char *path, const char *space,
		     struct check_file *out, struct error *err)
{
	char text[1024];

	snprintf(text, sizeof(text), "%scolorspace = %s\n", rules_head, space);
	return check_with_rules(c, path, text, out, err);
}

/*
 * The mean linear luminance over the opaque texels (all texels without an
 * alpha channel), every texel converted by OpenColorIO; with tables != 0,
 * instead through per-channel tables made from a grey ramp (what the check
 * must not do when the conversion mixes channels).
 */
static double reference_mean(const struct color_config *c, const char *path, const char *space,
			     int tables)
{
	struct image img;
	struct error err = ERROR_INIT;
	double sum = 0;
	size_t i, n, count = 0;
	float ramp[256 * 3];
	int k;

	if (image_read(path, NULL, &img, NULL, &err)) {
		CHECK_OK(-1, &err);
		return NAN;
	}
	n = (size_t)img.width * (size_t)img.height;
	if (tables) {
		for (k = 0; k < 256; k++)
			ramp[3 * k] = ramp[3 * k + 1] = ramp[3 * k + 2] = (float)k * (1.0f / 255.0f);
		CHECK_OK(color_convert(c, space, "linear", ramp, 256, 3, &err), &err);
		for (i = 0; i < n * (size_t)img.channels; i++) {
			int ch = (int)(i % (size_t)img.channels);

			if (ch < 3)
				img.data[i] = ramp[3 * (int)(img.data[i] * 255.0f + 0.5f) + ch];
		}
	} else {
		CHECK_OK(color_convert(c, space, "linear", img.data, n, img.channels, &err), &err);
	}
	for (i = 0; i < n; i++) {
		const float *p = img.data + i * (size_t)img.channels;

		if (img.channels == 4 && p[3] <= 0.5f)
			continue;
		sum += img.channels >= 3 ? luminance709(p[0], p[1], p[2]) : p[0];
		count++;
	}
	image_release(&img);
	return sum / (double)count;
}

/* Every 8-bit value in every channel, shifted against each other; half the map transparent. */
static void fill_rgba(struct image *img)
{
	int x, y;

	for (y = 0; y < img->height; y++)
		for (x = 0; x < img->width; x++) {
			float *p = image_at(img, x, y);

			p[0] = (float)x / 255.0f;
			p[1] = (float)((x + 3 * y) & 255) / 255.0f;
			p[2] = (float)((255 - y + x / 7) & 255) / 255.0f;
			if (img->channels == 4)
				p[3] = x < img->width / 2 ? 1.0f : 0.0f;
		}
}

static void test_curves_exact(void)
{
	static const char *spaces[] = { "sRGB", "Gamma 2.2" };
	struct image img;
	struct check_file f;
	struct error err = ERROR_INIT;
	const char *path;
	size_t s;

	CHECK_OK(image_alloc(&img, 256, 256, 4, &err), &err);
	fill_rgba(&img);
	path = write_u8("ramp_col.png", &img);
	for (s = 0; s < sizeof(spaces) / sizeof(spaces[0]); s++) {
		double want = reference_mean(cfg, path, spaces[s], 0);

		CHECK_OK(run_check(cfg, path, spaces[s], &f, &err), &err);
		CHECK(!strcmp(f.colorspace, spaces[s]));
		/* the same floats, summed the same way: equal to rounding of the sum */
		CHECK_NEAR(f.m.mean_luminance, want, 1e-12);
		/* alpha untouched: only the opaque half counts */
		CHECK_NEAR(f.m.coverage, 0.5, 1e-12);
		release_file(&f);
	}
	image_release(&img);
}

static void test_grey_exact(void)
{
	struct image img;
	struct check_file f;
	struct error err = ERROR_INIT;
	const char *path;
	int x, y;

	CHECK_OK(image_alloc(&img, 256, 64, 1, &err), &err);
	for (y = 0; y < 64; y++)
		for (x = 0; x < 256; x++)
			*image_at(&img, x, y) = (float)((x + y) & 255) / 255.0f;
	path = write_u8("grey_col.png", &img);
	CHECK_OK(run_check(cfg, path, "sRGB", &f, &err), &err);
	CHECK_NEAR(f.m.mean_luminance, reference_mean(cfg, path, "sRGB", 0), 1e-12);
	release_file(&f);
	image_release(&img);
}

static void test_matrix_not_tabled(void)
{
	struct color_config *mixed;
	struct image img;
	struct check_file f;
	struct error err = ERROR_INIT;
	char base[512], *text;
	const char *path, *cfg_path;
	double want, tabled;
	long size;
	int x, y;
	FILE *in;

	/* the bundled config plus the 'mixed' space */
	snprintf(base, sizeof(base), "%s", color_config_source(cfg));
	in = fopen(base, "rb");
	CHECK(in != NULL);
	if (!in)
		return;
	fseek(in, 0, SEEK_END);
	size = ftell(in);
	rewind(in);
	text = calloc((size_t)size + sizeof(mixed_space) + 1, 1);
	CHECK(text && fread(text, 1, (size_t)size, in) == (size_t)size);
	fclose(in);
	if (!text)
		return;
	strcat(text, mixed_space);
	cfg_path = scratch_file("mixed.ocio", text);
	free(text);
	mixed = color_config_load(cfg_path, &err);
	CHECK_OK(mixed ? 0 : -1, &err);
	if (!mixed)
		return;

	/* channels of different brightness, so that mixing them shows in the mean */
	CHECK_OK(image_alloc(&img, 256, 64, 3, &err), &err);
	for (y = 0; y < img.height; y++)
		for (x = 0; x < img.width; x++) {
			float *p = image_at(&img, x, y);

			p[0] = (float)(128 + x / 2) / 255.0f;
			p[1] = (float)((x + y) & 255) / 255.0f;
			p[2] = (float)(x / 4) / 255.0f;
		}
	path = write_u8("mixed_col.png", &img);
	want = reference_mean(mixed, path, "mixed", 0);
	tabled = reference_mean(mixed, path, "mixed", 1);
	/* tables from a grey ramp would be wrong here, so the test can tell */
	CHECK(fabs(tabled - want) > 1e-3);
	CHECK_OK(run_check(mixed, path, "mixed", &f, &err), &err);
	CHECK_NEAR(f.m.mean_luminance, want, 1e-12);
	release_file(&f);
	image_release(&img);
	color_config_free(mixed);
}

int main(int argc, char **argv)
{
	static const struct test_case cases[] = {
		T(test_curves_exact), T(test_grey_exact), T(test_matrix_not_tabled),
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
	scratch_open("test_check_decode");
	rc = test_main("check_decode", cases, (int)(sizeof(cases) / sizeof(cases[0])), argc, argv);
	scratch_close();
	color_config_free(cfg);
	return rc;
}
