/*
 * test_image_write_native.c - the writers in C (io/image_native.h: PNG
 * through libpng, EXR through OpenEXRCore, TGA) against OpenImageIO's
 * (image_write_oiio, image_write_layers_oiio): every type and channel
 * count each format holds, at 1x1, 3x5 and 67x45 (three of EXR's 16-row
 * zip chunks, the last one short), with values below 0, above 1, NaN,
 * +-Inf, -0, half's overflow and underflow in float images, dither on
 * and off, metadata, colour spaces, and multi-layer EXR.  Both files are
 * read back through OpenImageIO (image_read_8bit_oiio, image_read_layer,
 * image_read_meta) and must give memcmp-identical samples (bytes for
 * 8-bit files, floats otherwise: both writers round the same floats the
 * same way, so any difference is a bug, not a tolerance), the same
 * header (struct image_info) and the same metadata.  Then the failures:
 * same messages, the target left as it was, no temporary left behind.
 */
#include <dirent.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "io/image_io.h"
#include "scratch.h"
#include "test.h"

/* A hash of (x, y, c) in [-0.25, 1.25): every sample differs, some out of range on both sides. */
static float sample(int x, int y, int c, int seed)
{
	uint32_t h = (uint32_t)x * 73856093u ^ (uint32_t)y * 19349663u ^ (uint32_t)c * 83492791u ^
		     (uint32_t)seed * 2654435761u;

	h ^= h >> 13;
	h *= 0x5bd1e995u;
	h ^= h >> 15;
	return (float)(h & 0xffffff) / 16777216.0f * 1.5f - 0.25f;
}

/* Float specials where the image is big enough: what EXR must keep and 8/16-bit must clamp. */
static void put_specials(struct image *img)
{
	static const float specials[] = {
		NAN, INFINITY, -INFINITY, -0.0f, 65504.0f, 70000.0f, 1e-6f, 1e-8f, -3.5f, 0.5f / 255.0f,
		1.5f / 255.0f, 0.5f / 65535.0f,
	};
	size_t i, n = (size_t)img->width * (size_t)img->height * (size_t)img->channels;

	for (i = 0; i < sizeof(specials) / sizeof(specials[0]) && i < n; i++)
		img->data[(i * 7) % n] = specials[i];
}

static void make_image(struct image *img, int w, int h, int ch, int seed)
{
	struct error err = ERROR_INIT;
	int x, y, c;

	CHECK_OK(image_alloc(img, w, h, ch, &err), &err);
	for (y = 0; y < h; y++)
		for (x = 0; x < w; x++)
			for (c = 0; c < ch; c++)
				image_at(img, x, y)[c] = sample(x, y, c, seed);
	put_specials(img);
}

static const struct image_meta meta[] = {
	{ "Software", "lightable-test 1.2" },
	{ "ImageDescription", "a test map" },
	{ "lightable:samples", "16" },
	{ "lightable:mesh", "../shared/data/openarena-sergei/obj/sergei.obj" },
	{ "lightable:distance", "6.3333541" },
};

/* Both files read back through OpenImageIO: same header, same samples, same metadata. */
static void compare_files(const char *native, const char *oiio, const char *ext)
{
	struct error err = ERROR_INIT;
	struct image_u8 a8, b8;
	struct image a, b;
	struct image_info ai, bi;
	char av[400], bv[400];
	size_t i;

	CHECK_OK(image_read_8bit_oiio(native, NULL, &a8, &a, &ai, &err), &err);
	CHECK_OK(image_read_8bit_oiio(oiio, NULL, &b8, &b, &bi, &err), &err);
	CHECK(ai.width == bi.width && ai.height == bi.height && ai.channels == bi.channels);
	CHECK(ai.alpha_channel == bi.alpha_channel && ai.file_type == bi.file_type);
	CHECK(ai.bits_per_sample == bi.bits_per_sample && ai.colorspace_tagged == bi.colorspace_tagged);
	CHECK(!strcmp(ai.format, bi.format) && !strcmp(ai.colorspace, bi.colorspace));
	CHECK(ai.has_nonfinite == bi.has_nonfinite);
	if (a8.data || b8.data) {
		CHECK(a8.data && b8.data && a8.width == b8.width && a8.height == b8.height &&
		      a8.channels == b8.channels);
		if (a8.data && b8.data && a8.width == b8.width && a8.height == b8.height)
			CHECK(!memcmp(a8.data, b8.data, (size_t)a8.width * (size_t)a8.height * (size_t)a8.channels));
	} else {
		size_t n = (size_t)a.width * (size_t)a.height * (size_t)a.channels;

		CHECK(a.data && b.data && a.width == b.width && a.height == b.height && a.channels == b.channels);
		if (a.data && b.data && a.width == b.width && a.height == b.height && a.channels == b.channels) {
			int same = !memcmp(a.data, b.data, n * sizeof(float));

			CHECK(same);
			for (i = 0; !same && i < n; i++)
				if (memcmp(&a.data[i], &b.data[i], sizeof(float))) {
					fprintf(stderr, "  %s: sample %zu: %.9g against %.9g\n", native, i,
						(double)a.data[i], (double)b.data[i]);
					break;
				}
		}
	}
	for (i = 0; i < sizeof(meta) / sizeof(meta[0]); i++) {
		int ra = image_read_meta(native, meta[i].name, av, sizeof(av), &err);
		int rb = image_read_meta(oiio, meta[i].name, bv, sizeof(bv), &err);

		CHECK(ra == rb);
		if (ra || rb)
			continue;
		if (!strcmp(ext, "tga") && !strcmp(meta[i].name, "Software")) {
			/* OpenImageIO appends the software version field: its own (204.7) or ours (image_tga.c) */
			size_t k = strlen(meta[i].value);
			CHECK(!strncmp(av, meta[i].value, k) && av[k] == ' ' && !strncmp(bv, meta[i].value, k));
			CHECK(strcmp(av + k, " 204.7") != 0);
		} else {
			if (strcmp(av, bv))
				fprintf(stderr, "  %s: %s '%s' against '%s'\n", native, meta[i].name, av, bv);
			CHECK(!strcmp(av, bv));
		}
	}
	image_u8_release(&a8);
	image_u8_release(&b8);
	image_release(&a);
	image_release(&b);
}

struct format_case {
	const char *ext;
	enum pixel_type type;
	int channels;
	int dither;
	const char *colorspace;
};

static void test_formats_match_oiio(void)
{
	static const struct format_case cases[] = {
		{ "exr", PIXEL_HALF, 1, 0, "linear" }, { "exr", PIXEL_HALF, 2, 0, NULL },
		{ "exr", PIXEL_HALF, 3, 0, "raw" }, { "exr", PIXEL_HALF, 4, 0, NULL },
		{ "exr", PIXEL_FLOAT, 1, 0, "linear" }, { "exr", PIXEL_FLOAT, 3, 0, NULL },
		{ "exr", PIXEL_FLOAT, 4, 0, NULL }, { "exr", PIXEL_HALF, 6, 0, NULL },
		{ "png", PIXEL_U8, 1, 0, "linear" }, { "png", PIXEL_U8, 2, 1, "sRGB" },
		{ "png", PIXEL_U8, 3, 1, "raw" }, { "png", PIXEL_U8, 4, 0, "sRGB" },
		{ "png", PIXEL_U16, 1, 0, "linear" }, { "png", PIXEL_U16, 2, 0, NULL },
		{ "png", PIXEL_U16, 3, 0, "raw" }, { "png", PIXEL_U16, 4, 0, "sRGB" },
		{ "tga", PIXEL_U8, 1, 1, "linear" }, { "tga", PIXEL_U8, 3, 0, NULL },
		{ "tga", PIXEL_U8, 4, 1, "sRGB" }, { "tga", PIXEL_U8, 3, 1, "raw" },
	};
	static const int sizes[][2] = { { 1, 1 }, { 3, 5 }, { 67, 45 } };
	struct error err = ERROR_INIT;
	char native[600], oiio[600];
	size_t i, s;

	scratch_open("lt_write_native");
	for (i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
		const struct format_case *fc = &cases[i];

		for (s = 0; s < sizeof(sizes) / sizeof(sizes[0]); s++) {
			struct image img = { 0, 0, 0, NULL };
			struct image_write_options o = { fc->type, fc->colorspace, meta,
							 (int)(sizeof(meta) / sizeof(meta[0])), fc->dither };

			make_image(&img, sizes[s][0], sizes[s][1], fc->channels, (int)(i * 3 + s));
			snprintf(native, sizeof(native), "%s/n%zu_%zu.%s", scratch, i, s, fc->ext);
			snprintf(oiio, sizeof(oiio), "%s/o%zu_%zu.%s", scratch, i, s, fc->ext);
			CHECK(image_write_native(native) == 1);
			CHECK_OK(image_write(native, &img, &o, &err), &err);
			CHECK_OK(image_write_oiio(oiio, &img, &o, &err), &err);
			compare_files(native, oiio, fc->ext);
			image_release(&img);
		}
	}
	scratch_close();
}

/* The render's AOV file: half and float layers, named channels, read per layer and as a whole. */
static void test_layers_match_oiio(void)
{
	static const char *const names[] = { "N", "P", "albedo", "ao", "coverage" };
	static const char *const letters[] = { "XYZ", "XYZ", "RGB", "Y", NULL };
	static const int counts[] = { 3, 3, 3, 1, 1 };
	static const enum pixel_type types[] = { PIXEL_HALF, PIXEL_FLOAT, PIXEL_DEFAULT, PIXEL_HALF, PIXEL_FLOAT };
	struct error err = ERROR_INIT;
	struct image imgs[5];
	struct image_layer layers[5];
	struct image_write_options o = { PIXEL_HALF, NULL, meta, (int)(sizeof(meta) / sizeof(meta[0])), 0 };
	char native[600], oiio[600], la[16], lb[16];
	int k;

	scratch_open("lt_write_layers");
	for (k = 0; k < 5; k++) {
		make_image(&imgs[k], 67, 45, counts[k], 100 + k);
		layers[k].name = names[k];
		layers[k].channels = letters[k];
		layers[k].img = &imgs[k];
		layers[k].type = types[k];
	}
	snprintf(native, sizeof(native), "%s/n.exr", scratch);
	snprintf(oiio, sizeof(oiio), "%s/o.exr", scratch);
	CHECK_OK(image_write_layers(native, layers, 5, &o, &err), &err);
	CHECK_OK(image_write_layers_oiio(oiio, layers, 5, &o, &err), &err);
	compare_files(native, oiio, "exr");
	for (k = 0; k < 5; k++) {
		struct image a = { 0, 0, 0, NULL }, b = { 0, 0, 0, NULL };

		CHECK_OK(image_read_layer(native, names[k], &a, la, sizeof(la), &err), &err);
		CHECK_OK(image_read_layer(oiio, names[k], &b, lb, sizeof(lb), &err), &err);
		CHECK(!strcmp(la, lb) && a.channels == counts[k] && b.channels == counts[k]);
		if (a.data && b.data)
			CHECK(!memcmp(a.data, b.data, (size_t)67 * 45 * (size_t)counts[k] * sizeof(float)));
		image_release(&a);
		image_release(&b);
	}
	for (k = 0; k < 5; k++)
		image_release(&imgs[k]);
	scratch_close();
}

/* Files in the scratch folder: a failed write leaves no temporary behind. */
static int count_files(void)
{
	DIR *d = opendir(scratch);
	struct dirent *e;
	int n = 0;

	while (d && (e = readdir(d)))
		n += e->d_name[0] != '.';
	if (d)
		closedir(d);
	return n;
}

/* The errors of the call just made through both writers; fresh for the next pair. */
static void same_failure(int ra, int rb, struct error *ea, struct error *eb)
{
	CHECK(ra == -1 && rb == -1);
	CHECK(ea->code == eb->code);
	if (strcmp(ea->msg, eb->msg))
		fprintf(stderr, "  '%s' against '%s'\n", ea->msg, eb->msg);
	CHECK(!strcmp(ea->msg, eb->msg));
}

#define FRESH(ea, eb) (error_clear(&(ea)), error_clear(&(eb)))

static void test_failures_match_oiio(void)
{
	struct error ea = ERROR_INIT, eb = ERROR_INIT;
	struct image img = { 0, 0, 0, NULL }, empty = { 0, 0, 0, NULL };
	struct image_write_options o = { PIXEL_DEFAULT, NULL, NULL, 0, 0 };
	struct image_layer two[2];
	char path[600];
	struct stat before, after;

	scratch_open("lt_write_fail");
	make_image(&img, 3, 5, 3, 7);
	snprintf(path, sizeof(path), "%s/keep.exr", scratch);
	CHECK_OK(image_write(path, &img, &o, &ea), &ea);
	CHECK(stat(path, &before) == 0);

	/* an empty image, a type the format cannot hold, a missing folder */
	FRESH(ea, eb);
	same_failure(image_write(path, &empty, &o, &ea), image_write_oiio(path, &empty, &o, &eb), &ea, &eb);
	o.type = PIXEL_U8;
	FRESH(ea, eb);
	same_failure(image_write(path, &img, &o, &ea), image_write_oiio(path, &img, &o, &eb), &ea, &eb);
	o.type = PIXEL_FLOAT;
	snprintf(path, sizeof(path), "%s/keep.png", scratch);
	FRESH(ea, eb);
	same_failure(image_write(path, &img, &o, &ea), image_write_oiio(path, &img, &o, &eb), &ea, &eb);
	o.type = PIXEL_DEFAULT;
	FRESH(ea, eb);
	same_failure(image_write("/nonexistent-lightable/x.tga", &img, &o, &ea),
		     image_write_oiio("/nonexistent-lightable/x.tga", &img, &o, &eb), &ea, &eb);
	CHECK(strstr(ea.msg, "'/nonexistent-lightable/x.tga'") != NULL);

	/* layers: two channels of one name, layers of two sizes */
	snprintf(path, sizeof(path), "%s/keep.exr", scratch);
	two[0] = (struct image_layer){ "ao", "RGB", &img, PIXEL_DEFAULT };
	two[1] = (struct image_layer){ "ao", "BXY", &img, PIXEL_DEFAULT };
	FRESH(ea, eb);
	same_failure(image_write_layers(path, two, 2, NULL, &ea), image_write_layers_oiio(path, two, 2, NULL, &eb),
		     &ea, &eb);
	CHECK(strstr(ea.msg, "two channels named 'ao.B'") != NULL);
	make_image(&empty, 4, 5, 3, 8);
	two[1] = (struct image_layer){ "N", "XYZ", &empty, PIXEL_DEFAULT };
	FRESH(ea, eb);
	same_failure(image_write_layers(path, two, 2, NULL, &ea), image_write_layers_oiio(path, two, 2, NULL, &eb),
		     &ea, &eb);

	/*
	 * A TGA header holds 16-bit sizes: 65536 wide is refused before any
	 * file is made (the C writer's own check; OpenImageIO's is not
	 * compared: the native path never reaches it).
	 */
	{
		struct image wide = { 0, 0, 0, NULL };
		char tga[600];

		make_image(&wide, 65536, 1, 1, 9);
		snprintf(tga, sizeof(tga), "%s/wide.tga", scratch);
		FRESH(ea, eb);
		CHECK(image_write(tga, &wide, &o, &ea) == -1);
		CHECK(ea.code == ERR_INVALID && strstr(ea.msg, "at most 65535 x 65535 pixels, not 65536x1") != NULL);
		CHECK(strstr(ea.msg, "'") && strstr(ea.msg, "wide.tga'") != NULL);
		CHECK(access(tga, F_OK) != 0);
		image_release(&wide);
	}

	/* the target as it was, and nothing else in the folder */
	CHECK(stat(path, &after) == 0 && after.st_size == before.st_size && after.st_mtime == before.st_mtime);
	CHECK(count_files() == 1);
	image_release(&img);
	image_release(&empty);
	scratch_close();
}

TEST_MAIN("image_write_native", T(test_formats_match_oiio), T(test_layers_match_oiio),
	  T(test_failures_match_oiio))
