/*
 * image_exr.h - OpenEXR files written through OpenEXR's C core library
 * (OpenEXRCore 3.1), without OpenImageIO.
 *
 * A bake that writes one EXR spent 0.31 s of CPU loading OpenImageIO's
 * module and its 259 libraries on the second core while the trace wanted
 * both (issue 10); libOpenEXRCore needs only libz.  The file is what
 * io/image_oiio.cpp writes for the same call: the same channel names,
 * pixel types, zip compression, windows and string attributes
 * (tests/unit/test_image_write_native.c reads both back through
 * OpenImageIO and compares them).
 */
#ifndef LT_IMAGE_EXR_H
#define LT_IMAGE_EXR_H

#include "io/image_io.h"

/*
 * Writes the layers into the file tmp (created or truncated; the caller
 * renames or removes it), every message naming path.  A layer with a NULL
 * name is the one image of image_write(): its channels are called Y, Y A,
 * R G B, R G B A (then channel4, channel5, ...), as OpenImageIO names
 * them.  opt's type is the default of a layer's PIXEL_DEFAULT (HALF when
 * that is PIXEL_DEFAULT too); opt may be NULL.
 */
int image_exr_write(const char *tmp, const char *path, const struct image_layer *layers, int nlayers,
		    const struct image_write_options *opt, struct error *err);

/* "OpenEXR 3.1.5" for --version: the library in use (exr_get_library_version). */
const char *image_exr_version(void);

#endif
