/*
 * test_texture.c - the texture loader's 8-bit path (io/texture.h): a map
 * read as bytes gives exactly the floats OpenImageIO's own conversion to
 * float gives (every one of the 256 values, grey, RGB, RGBA, one channel
 * picked); decoded through the 256-entry tables it gives exactly what
 * converting every texel through OpenColorIO gives; and the tables of
 * texture_decode_tables() are the floats texture_decode() writes.
 * Exact comparisons: the claim is bit-identity, not closeness.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "io/color.h"
#include "io/image_io.h"
#include "io/texture.h"
#include "scratch.h"
#include "test.h"

static struct color_config *cfg;

/* A 256 x 4 map of every byte value, shifted per channel and row so channels differ. */
static const char *ramp(const char *name, int channels)
{
	static char path[512];
	struct image img;
	struct image_write_options wo;
	struct error err = ERROR_INIT;
	int x, y, c;

	if (image_alloc(&img, 256, 4, channels, &err))
		return NULL;
	for (y = 0; y < 4; y++)
		for (x = 0; x < 256; x++)
			for (c = 0; c < channels; c++)
				image_at(&img, x, y)[c] = (float)((x + 85 * c + 31 * y) & 255) / 255.0f;
	memset(&wo, 0, sizeof(wo));
	wo.type = PIXEL_U8;
	snprintf(path, sizeof(path), "%s/%s", scratch, name);
	if (image_write(path, &img, &wo, &err)) {
		fprintf(stderr, "%s\n", err.msg);
		path[0] = '\0';
	}
	image_release(&img);
	return path;
}

static int same_floats(const struct image *a, const struct image *b)
{
	return a->width == b->width && a->height == b->height && a->channels == b->channels &&
	       !memcmp(a->data, b->data, (size_t)a->width * (size_t)a->height * (size_t)a->channels * sizeof(float));
}

static void bytes_read_as_openimageio_reads_floats(void)
{
	static const int counts[] = { 1, 3, 4 };
	int k;

	scratch_open("lt-texture");
	for (k = 0; k < 3; k++) {
		char name[32];
		const char *path;
		struct image oiio = { 0 };
		struct texture tex;
		struct texture_request req;
		struct error err = ERROR_INIT;

		snprintf(name, sizeof(name), "ramp%d.png", counts[k]);
		path = ramp(name, counts[k]);
		CHECK(path && path[0]);
		CHECK_OK(image_read(path, NULL, &oiio, NULL, &err), &err);	/* OpenImageIO's UINT8 -> FLOAT */
		memset(&req, 0, sizeof(req));
		req.path = path;
		req.role = MAP_AO;	/* data: values as stored */
		req.channel = -1;
		CHECK_OK(texture_read_stored(&req, &tex, &err), &err);
		CHECK(tex.raw.data != NULL && !tex.img.data);	/* still bytes */
		texture_release(&tex);
		CHECK_OK(texture_read(&req, &tex, &err), &err);
		CHECK(!tex.raw.data && same_floats(&tex.img, &oiio));
		texture_release(&tex);
		if (counts[k] >= 3) {	/* one channel picked from the bytes is that channel of the floats */
			size_t i;
			int same = 1;

			req.channel = 2;
			CHECK_OK(texture_read(&req, &tex, &err), &err);
			for (i = 0; i < 256 * 4; i++)
				same &= tex.img.data[i] == oiio.data[i * (size_t)counts[k] + 2];
			CHECK(tex.img.channels == 1 && same);
			texture_release(&tex);
		}
		image_release(&oiio);
	}
	scratch_close();
}

static void tables_decode_as_every_texel_converted(void)
{
	static const int counts[] = { 1, 3, 4 };
	int k;

	scratch_open("lt-texture");
	for (k = 0; k < 3; k++) {
		char name[32];
		const char *path;
		struct image oiio = { 0 };
		struct texture tex, kept;
		struct texture_request req;
		struct error err = ERROR_INIT;
		float tables[4][256];
		size_t i, n = 256 * 4;
		int same = 1, ch, c = counts[k];

		snprintf(name, sizeof(name), "col%d.png", c);
		path = ramp(name, c);
		CHECK_OK(image_read(path, NULL, &oiio, NULL, &err), &err);
		/* every texel through OpenColorIO, sRGB to linear (color_convert keeps alpha) */
		CHECK_OK(color_convert(cfg, "sRGB", color_linear_space(cfg), oiio.data, n, c, &err), &err);
		memset(&req, 0, sizeof(req));
		req.path = path;
		req.role = MAP_DIFFUSE;
		req.channel = -1;
		req.colorspace = "sRGB";
		CHECK_OK(texture_load(cfg, &req, &tex, &err), &err);
		CHECK(same_floats(&tex.img, &oiio));
		CHECK_OK(texture_read_stored(&req, &kept, &err), &err);
		CHECK(texture_decode_tables(cfg, &req, &kept, tables, &err) == 1);
		for (i = 0; i < n; i++)
			for (ch = 0; ch < c; ch++)
				same &= tables[ch][kept.raw.data[i * (size_t)c + (size_t)ch]] ==
					tex.img.data[i * (size_t)c + (size_t)ch];
		CHECK(same);
		CHECK(!strcmp(kept.space, tex.space) && kept.is_color == tex.is_color);
		texture_release(&kept);
		texture_release(&tex);
		image_release(&oiio);
	}
	scratch_close();
}

int main(int argc, char **argv)
{
	static const struct test_case cases[] = {
		T(bytes_read_as_openimageio_reads_floats),
		T(tables_decode_as_every_texel_converted),
	};
	const char *root = getenv("LIGHTABLE_ROOT");
	struct error err = ERROR_INIT;
	int rc;

	if (root && !getenv("LIGHTABLE_DATA"))
		setenv("LIGHTABLE_DATA", root, 1);
	unsetenv("OCIO");
	cfg = color_config_load(NULL, &err);
	if (!cfg) {
		fprintf(stderr, "colour config: %s\n", err.msg);
		return 1;
	}
	rc = test_main("texture", cases, (int)(sizeof(cases) / sizeof(cases[0])), argc, argv);
	color_config_free(cfg);
	return rc;
}
