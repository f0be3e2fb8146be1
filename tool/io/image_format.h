/*
 * image_format.h - which output format an extension names, and what it can
 * hold, in C: the one table io/image_oiio.cpp and the writers in C
 * (io/image_native.h) write by, and what a command checks before its work
 * (bake ao, before the bake) without loading OpenImageIO's module.
 *
 *   .png  uint8, uint16 (default)      1 to 4 channels
 *   .tif  uint16 (default), float      any
 *   .exr  half (default), float        any
 *   .tga  uint8 (default)              1, 3 or 4 channels
 */
#ifndef LT_IMAGE_FORMAT_H
#define LT_IMAGE_FORMAT_H

#include <stddef.h>
#include "core/error.h"
#include "core/image.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Lower-case extension of path's file name, without the dot, into ext; "" when none ("name", ".hidden"). */
void image_format_extension(const char *path, char *ext, size_t size) LT_NOEXCEPT;

/*
 * The pixel type an output with extension ext (image_format_extension) and
 * the requested type (PIXEL_DEFAULT: the format's) is written in, into
 * *type; channels > 0 also checks the format holds that many.  Refuses
 * with ERR_INVALID, naming name: no extension, an unknown one, a type or
 * channel count the format cannot hold.
 */
int image_format_type(const char *name, const char *ext, enum pixel_type want, int channels,
		      enum pixel_type *type, struct error *err) LT_NOEXCEPT;

#ifdef __cplusplus
}
#endif
#endif
