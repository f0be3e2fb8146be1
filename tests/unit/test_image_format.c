/*
 * test_image_format.c - io/image_format.c, the output formats' table that
 * bake checks before its work and the OpenImageIO adapter writes by: every
 * extension x pixel type, the defaults, the channel limits, and the
 * messages naming the user's path.
 */
#include <string.h>

#include "io/image_format.h"
#include "test.h"

static void test_extension(void)
{
	char ext[8];

	image_format_extension("dir.v2/Out.EXR", ext, sizeof(ext));
	CHECK(strcmp(ext, "exr") == 0);
	image_format_extension("dir.v2/out", ext, sizeof(ext));	/* the dot of a folder is not an extension */
	CHECK(strcmp(ext, "") == 0);
	image_format_extension(".hidden", ext, sizeof(ext));
	CHECK(strcmp(ext, "") == 0);
	image_format_extension("a.verylongext", ext, 4);	/* cut to the buffer, terminated */
	CHECK(strcmp(ext, "ver") == 0);
}

/* The table of image_format.h, cell by cell: 1 = written (in the type given), 0 = refused. */
static void test_types(void)
{
	static const struct {
		const char *ext;
		int ok[5];			/* DEFAULT, U8, U16, HALF, FLOAT */
		enum pixel_type by_default;
	} rows[] = {
		{ "png", { 1, 1, 1, 0, 0 }, PIXEL_U16 },
		{ "tif", { 1, 0, 1, 0, 1 }, PIXEL_U16 },
		{ "tiff", { 1, 0, 1, 0, 1 }, PIXEL_U16 },
		{ "exr", { 1, 0, 0, 1, 1 }, PIXEL_HALF },
		{ "tga", { 1, 1, 0, 0, 0 }, PIXEL_U8 },
	};
	static const enum pixel_type types[] = { PIXEL_DEFAULT, PIXEL_U8, PIXEL_U16, PIXEL_HALF, PIXEL_FLOAT };
	size_t r, k;

	for (r = 0; r < sizeof(rows) / sizeof(rows[0]); r++)
		for (k = 0; k < 5; k++) {
			struct error err = ERROR_INIT;
			enum pixel_type t = PIXEL_DEFAULT;
			int rc = image_format_type("maps/out", rows[r].ext, types[k], 1, &t, &err);

			CHECK((rc == 0) == rows[r].ok[k]);
			if (rc == 0)
				CHECK(t == (k ? types[k] : rows[r].by_default));
			else
				CHECK(err.code == ERR_INVALID && strstr(err.msg, "'maps/out'") &&
				      strstr(err.msg, "cannot hold"));
		}
}

static void test_refusals(void)
{
	struct error err = ERROR_INIT;
	enum pixel_type t;

	CHECK(image_format_type("new.xyz", "xyz", PIXEL_DEFAULT, 1, &t, &err) == -1);
	CHECK(strstr(err.msg, "'new.xyz'") && strstr(err.msg, "unsupported output format '.xyz'"));
	error_clear(&err);
	CHECK(image_format_type("out", "", PIXEL_DEFAULT, 1, &t, &err) == -1);
	CHECK(strstr(err.msg, "no file extension"));
	error_clear(&err);
	CHECK(image_format_type("a.png", "png", PIXEL_U8, 5, &t, &err) == -1);
	CHECK(strstr(err.msg, "PNG holds 1 to 4 channels, not 5"));
	error_clear(&err);
	CHECK(image_format_type("a.tga", "tga", PIXEL_U8, 2, &t, &err) == -1);
	CHECK(strstr(err.msg, "TGA holds 1, 3 or 4 channels, not 2"));
	error_clear(&err);
	CHECK_OK(image_format_type("a.tga", "tga", PIXEL_DEFAULT, 3, &t, &err), &err);
	CHECK_OK(image_format_type("a.exr", "exr", PIXEL_FLOAT, 7, &t, &err), &err);	/* EXR: any count */
	CHECK_OK(image_format_type("a.png", "png", PIXEL_U8, 0, &t, &err), &err);	/* 0: not checked */
}

TEST_MAIN("image_format", T(test_extension), T(test_types), T(test_refusals))
