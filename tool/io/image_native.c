/*
 * image_native.c - routing of the writes done in C, and the integer codes
 * they share (see image_native.h).
 *
 * Invariant: every byte a native writer stores is the byte io/image_oiio.cpp
 * hands OpenImageIO (or OpenImageIO's conversion makes) for the same call:
 * the same dither (core/dither.h, added to the floats before
 * rounding), the same rounding (its to_u8), the same checks before any
 * file is made (io/image_format.c's table, then the writer).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "core/dither.h"
#include "core/fsutil.h"
#include "io/image_exr.h"
#include "io/image_format.h"
#include "io/image_native.h"
#include "io/image_png.h"
#include "io/image_tga.h"

int image_native_format(const char *path)
{
	char ext[16];

	image_format_extension(path, ext, sizeof(ext));
	return !strcmp(ext, "png") || !strcmp(ext, "exr") || !strcmp(ext, "tga");
}

/*
 * image_oiio.cpp's to_u8 on one float: clamp, NaN to 0, times 255, half up;
 * s - trunc(s) is exact for 0 <= s <= 255, so the rounding is too.
 */
static unsigned char code_u8(float v)
{
	float s = v * 255.0f;
	int k;

	s = s > 0.0f ? (s < 255.0f ? s : 255.0f) : 0.0f;
	k = (int)s;
	return (unsigned char)(k + (s - (float)k >= 0.5f));
}

unsigned char *image_native_u8(const char *path, const struct image *img, int dither, struct error *err)
{
	size_t n = (size_t)img->width * (size_t)img->height * (size_t)img->channels;
	int colour = img->channels == 2 || img->channels == 4 ? img->channels - 1 : img->channels;
	unsigned char *out = malloc(n ? n : 1);
	int x, y, c;

	if (!out) {
		error_set(err, ERR_NOMEM, "cannot write '%s': out of memory", path);
		return NULL;
	}
	for (y = 0; y < img->height; y++) {
		for (x = 0; x < img->width; x++) {
			size_t at = ((size_t)y * (size_t)img->width + (size_t)x) * (size_t)img->channels;
			float d = dither_bayer8(x, y);

			for (c = 0; c < img->channels; c++) {
				float v = img->data[at + (size_t)c];

				if (dither && c < colour)
					v += d / 255.0f;
				out[at + (size_t)c] = code_u8(v);
			}
		}
	}
	return out;
}

unsigned short *image_native_u16(const char *path, const struct image *img, struct error *err)
{
	size_t i, n = (size_t)img->width * (size_t)img->height * (size_t)img->channels;
	unsigned short *out = malloc(n ? 2 * n : 2);

	if (!out) {
		error_set(err, ERR_NOMEM, "cannot write '%s': out of memory", path);
		return NULL;
	}
	for (i = 0; i < n; i++) {
		/* as code_u8 with 65535 steps: every float in [0, 65535] has a fraction exact to 2^-8 */
		float s = img->data[i] * 65535.0f;
		int k;

		s = s > 0.0f ? (s < 65535.0f ? s : 65535.0f) : 0.0f;
		k = (int)s;
		out[i] = (unsigned short)(k + (s - (float)k >= 0.5f));
	}
	return out;
}

int image_native_datetime(const char *text, int out[6])
{
	char tail;

	if (sscanf(text, "%d:%d:%d %d:%d:%d%c", &out[0], &out[1], &out[2], &out[3], &out[4], &out[5],
		   &tail) != 6)
		return -1;
	if (out[0] < 0 || out[0] > 65535 || out[1] < 1 || out[1] > 12 || out[2] < 1 || out[2] > 31 ||
	    out[3] < 0 || out[3] > 23 || out[4] < 0 || out[4] > 59 || out[5] < 0 || out[5] > 60)
		return -1;
	return 0;
}

/* The write into tmp; our own temporary is removed on failure and renamed over path on success. */
static int finish(const char *into, const char *tmp, const char *path, int rc, struct error *err)
{
	if (into)
		return rc;
	if (rc) {
		unlink(tmp);
		return -1;
	}
	return fs_commit(tmp, path, err);
}

int image_native_write(const char *into, const char *path, const struct image *img,
		       const struct image_write_options *opt, struct error *err)
{
	static const struct image_write_options defaults;
	const struct image_write_options *o = opt ? opt : &defaults;
	char ext[16], tmp[4200];
	enum pixel_type t;
	int rc;

	image_format_extension(path, ext, sizeof(ext));
	if (!img || !img->data || img->width <= 0 || img->height <= 0 || img->channels <= 0)
		return error_set(err, ERR_INVALID, "cannot write '%s': empty image", path);
	if (image_format_type(path, ext, o->type, img->channels, &t, err))
		return -1;
	if (into) {
		if (snprintf(tmp, sizeof(tmp), "%s", into) >= (int)sizeof(tmp))
			return error_set(err, ERR_INVALID, "cannot write '%s': temporary path too long", path);
	} else if (fs_temp_sibling(path, tmp, sizeof(tmp), err)) {
		return -1;
	}
	if (!strcmp(ext, "exr")) {
		struct image_layer one = { NULL, NULL, img, t };

		rc = image_exr_write(tmp, path, &one, 1, o, err);
	} else if (!strcmp(ext, "png")) {
		rc = image_png_write(tmp, path, img, t, o, err);
	} else {
		rc = image_tga_write(tmp, path, img, o, err);
	}
	return finish(into, tmp, path, rc, err);
}

int image_native_write_layers(const char *into, const char *path, const struct image_layer *layers,
			      int nlayers, const struct image_write_options *opt, struct error *err)
{
	char ext[16], tmp[4200];
	enum pixel_type t;

	image_format_extension(path, ext, sizeof(ext));
	if (strcmp(ext, "exr"))
		return error_set(err, ERR_INVALID, "cannot write '%s': layers need an .exr file", path);
	if (image_format_type(path, ext, opt ? opt->type : PIXEL_DEFAULT, 0, &t, err))
		return -1;
	if (nlayers <= 0 || !layers)
		return error_set(err, ERR_INVALID, "cannot write '%s': no layers", path);
	if (into) {
		if (snprintf(tmp, sizeof(tmp), "%s", into) >= (int)sizeof(tmp))
			return error_set(err, ERR_INVALID, "cannot write '%s': temporary path too long", path);
	} else if (fs_temp_sibling(path, tmp, sizeof(tmp), err)) {
		return -1;
	}
	return finish(into, tmp, path, image_exr_write(tmp, path, layers, nlayers, opt, err), err);
}
