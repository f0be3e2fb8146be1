/*
 * image_native.h - the outputs written in C, without OpenImageIO's module:
 * PNG (libpng, io/image_png.c), OpenEXR (OpenEXRCore, io/image_exr.c)
 * and TGA (io/image_tga.c).
 *
 * io/image_io_load.c sends image_write(), image_write_into() and
 * image_write_layers*() here for those extensions, so a bake of an .exr,
 * .png or .tga map never loads the module's 259 libraries (issue 10);
 * .tif still goes to OpenImageIO.  Same atomicity (a temporary beside the
 * target, then rename(2)), same format table (io/image_format.h), same
 * messages naming the user's path.
 */
#ifndef LT_IMAGE_NATIVE_H
#define LT_IMAGE_NATIVE_H

#include "io/image_io.h"

/* 1 when path's extension is one of the formats written here. */
int image_native_format(const char *path);

/* image_write() (into NULL) and image_write_into() (into: the caller's temporary) for those formats. */
int image_native_write(const char *into, const char *path, const struct image *img,
		       const struct image_write_options *opt, struct error *err);
/* image_write_layers() and image_write_layers_into(). */
int image_native_write_layers(const char *into, const char *path, const struct image_layer *layers,
			      int nlayers, const struct image_write_options *opt, struct error *err);

/*
 * The 8-bit codes of img for a writer, malloc()ed (free() it), NULL on
 * failure: with dither, the 8x8 ordered dither first (colour channels
 * only), then OpenImageIO's conversion (clamp to [0, 1], NaN to 0, times
 * 255, round half up), so the bytes are those of the OpenImageIO path.
 */
unsigned char *image_native_u8(const char *path, const struct image *img, int dither, struct error *err);
/* The same to 16-bit codes (65535 steps; no dither), in the machine's byte order. */
unsigned short *image_native_u16(const char *path, const struct image *img, struct error *err);

/* DateTime "YYYY:MM:DD HH:MM:SS" (TIFF's form, as OpenImageIO takes it) into six numbers; -1 when not. */
int image_native_datetime(const char *text, int out[6]);

#endif
