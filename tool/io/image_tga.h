/*
 * image_tga.h - TGA files written in C, without OpenImageIO (the format
 * is a header, the pixels and a footer: Truevision TGA 2.0).
 */
#ifndef LT_IMAGE_TGA_H
#define LT_IMAGE_TGA_H

#include "io/image_io.h"

/*
 * Writes img (1, 3 or 4 channels; 8-bit codes, dithered when opt->dither)
 * as TGA into the file tmp (created or truncated; the caller renames or
 * removes it), every message naming path, as io/image_oiio.cpp writes it
 * through OpenImageIO (the layout: image_tga.c).
 */
int image_tga_write(const char *tmp, const char *path, const struct image *img,
		    const struct image_write_options *opt, struct error *err);

#endif
