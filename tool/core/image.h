/*
 * image.h - the in-memory image every stage works on.
 *
 * Invariant: pixels are 32-bit floats, interleaved, row-major, row 0 is the
 * TOP row of the picture as a viewer shows it.  For UV-space maps that means
 * row 0 holds v = 1 (OBJ's v = 0 is the bottom row, as Blender and Maya show
 * it): texel (x, y) has centre u = (x + 0.5) / W, v = 1 - (y + 0.5) / H.
 * Integer files are normalised to 0..1 on read.  Values are whatever the
 * file holds (no colour conversion); color.h converts.
 */
#ifndef LT_IMAGE_H
#define LT_IMAGE_H

#include <stddef.h>
#include "error.h"

#ifdef __cplusplus
extern "C" {
#endif

enum pixel_type {
	PIXEL_DEFAULT = 0,	/* pick from the file extension */
	PIXEL_U8,
	PIXEL_U16,
	PIXEL_HALF,
	PIXEL_FLOAT
};

struct image {
	int width, height, channels;
	float *data;		/* width * height * channels floats */
};

/*
 * A pixel buffer of 'bytes', zeroed when asked; free() releases it.  One
 * of 2 MiB or more is aligned to 2 MiB and asks for transparent huge
 * pages (image.c says why).  NULL when out of memory.
 */
void *image_buffer_alloc(size_t bytes, int zeroed);
/* Allocates a zeroed image (image_buffer_alloc); refuses sizes whose byte count overflows. */
int image_alloc(struct image *img, int width, int height, int channels,
		struct error *err);
void image_release(struct image *img);	/* frees data; NULL-safe, idempotent */

static inline float *image_at(const struct image *img, int x, int y)
{
	return img->data + ((size_t)y * (size_t)img->width + (size_t)x) * (size_t)img->channels;
}

const char *pixel_type_name(enum pixel_type t);

#ifdef __cplusplus
}
#endif
#endif
