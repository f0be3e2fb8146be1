/* image.c - allocation of the float image buffer. */
#include <stdint.h>
#include <stdlib.h>
#include "image.h"

int image_alloc(struct image *img, int width, int height, int channels,
		struct error *err)
{
	size_t n;

	img->data = NULL;
	img->width = img->height = img->channels = 0;
	if (width <= 0 || height <= 0 || channels <= 0 || channels > 64)
		return error_set(err, ERR_INVALID, "invalid image size %dx%dx%d",
				 width, height, channels);
	n = (size_t)width * (size_t)height;
	if (n > SIZE_MAX / sizeof(float) / (size_t)channels)
		return error_set(err, ERR_LIMIT, "image %dx%d is too large", width, height);
	img->data = calloc(n * (size_t)channels, sizeof(float));
	if (!img->data)
		return error_set(err, ERR_NOMEM, "out of memory for a %dx%d image",
				 width, height);
	img->width = width;
	img->height = height;
	img->channels = channels;
	return 0;
}

void image_release(struct image *img)
{
	if (!img)
		return;
	free(img->data);
	img->data = NULL;
	img->width = img->height = img->channels = 0;
}

const char *pixel_type_name(enum pixel_type t)
{
	switch (t) {
	case PIXEL_U8: return "uint8";
	case PIXEL_U16: return "uint16";
	case PIXEL_HALF: return "half";
	case PIXEL_FLOAT: return "float";
	case PIXEL_DEFAULT: break;
	}
	return "default";
}
