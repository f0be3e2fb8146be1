/* image_format.c - the output formats' table (see image_format.h). */
#include <ctype.h>
#include <stdio.h>
#include <string.h>
#include "io/image_format.h"

void image_format_extension(const char *path, char *ext, size_t size)
{
	const char *slash = strrchr(path, '/');
	const char *base = slash ? slash + 1 : path;
	const char *dot = strrchr(base, '.');
	size_t i = 0;

	if (size == 0)
		return;
	if (dot && dot != base)
		for (dot++; dot[i] && i + 1 < size; i++)
			ext[i] = (char)tolower((unsigned char)dot[i]);
	ext[i] = '\0';
}

int image_format_type(const char *name, const char *ext, enum pixel_type want, int channels,
		      enum pixel_type *type, struct error *err)
{
	enum pixel_type t = want;

	if (!strcmp(ext, "png")) {
		if (t == PIXEL_DEFAULT)
			t = PIXEL_U16;
		if (t != PIXEL_U8 && t != PIXEL_U16)
			goto refuse;
		if (channels > 4)
			return error_set(err, ERR_INVALID, "cannot write '%s': PNG holds 1 to 4 channels, not %d",
					 name, channels);
	} else if (!strcmp(ext, "tif") || !strcmp(ext, "tiff")) {
		if (t == PIXEL_DEFAULT)
			t = PIXEL_U16;
		if (t != PIXEL_U16 && t != PIXEL_FLOAT)
			goto refuse;
	} else if (!strcmp(ext, "exr")) {
		if (t == PIXEL_DEFAULT)
			t = PIXEL_HALF;
		if (t != PIXEL_HALF && t != PIXEL_FLOAT)
			goto refuse;
	} else if (!strcmp(ext, "tga")) {
		if (t == PIXEL_DEFAULT)
			t = PIXEL_U8;
		if (t != PIXEL_U8)
			goto refuse;
		if (channels == 2 || channels > 4)
			return error_set(err, ERR_INVALID, "cannot write '%s': TGA holds 1, 3 or 4 channels, not %d",
					 name, channels);
	} else if (!*ext) {
		return error_set(err, ERR_INVALID,
				 "cannot write '%s': no file extension to choose the format by (use .png, .tif, .tga or .exr)",
				 name);
	} else {
		return error_set(err, ERR_INVALID,
				 "cannot write '%s': unsupported output format '.%s' (use .png, .tif, .tga or .exr)",
				 name, ext);
	}
	*type = t;
	return 0;
refuse:
	return error_set(err, ERR_INVALID, "cannot write '%s': .%s cannot hold %s pixels", name, ext,
			 pixel_type_name(t));
}
