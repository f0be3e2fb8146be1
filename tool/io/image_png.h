/*
 * image_png.h - PNG files read and written with libpng directly, without
 * OpenImageIO (writes: io/image_native.h routes them here).
 *
 * A pre-commit of PNG maps spent more time loading OpenImageIO's module
 * and its 259 libraries (0.45 s) than checking the one map that changed
 * (docs/benchmarks.md, "check"), so io/image_io_load.c sends every read
 * of a file that starts with the PNG signature here, and OpenImageIO is
 * loaded only for other formats and for writing.  The results are those
 * of io/image_oiio.cpp on the same file, byte for byte (same pixels, same
 * struct image_info, same error messages for a truncated or corrupt file;
 * tests/unit/test_image_png.c compares both readers).
 */
#ifndef LT_IMAGE_PNG_H
#define LT_IMAGE_PNG_H

#include "io/image_io.h"

/* 1 when path starts with the 8-byte PNG signature, 0 when not or unreadable. */
int image_png_is(const char *path);

/* image_read_info(), image_read() and image_read_8bit() of image_io.h for a PNG file. */
int image_png_read_info(const char *path, const struct image_read_options *opt,
			struct image_info *info, struct error *err);
int image_png_read(const char *path, const struct image_read_options *opt, struct image *img,
		   struct image_info *info, struct error *err);
int image_png_read_8bit(const char *path, const struct image_read_options *opt,
			struct image_u8 *img8, struct image *img, struct image_info *info,
			struct error *err);

/*
 * Writes img as PNG into the file tmp (created or truncated; the caller
 * renames or removes it), every message naming path: type U8 (dithered
 * when opt->dither) or U16, 1 to 4 channels, as io/image_oiio.cpp writes
 * it through OpenImageIO (the chunks: image_png.c).
 */
int image_png_write(const char *tmp, const char *path, const struct image *img, enum pixel_type type,
		    const struct image_write_options *opt, struct error *err);

/* "libpng 1.6.39" for --version: the library in use (png_get_libpng_ver). */
const char *image_png_version(void);

#endif
