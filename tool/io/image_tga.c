/*
 * image_tga.c - TGA output (contract: image_tga.h).
 *
 * Invariant: the bytes are those OpenImageIO 2.4.7's TGA writer stores for
 * io/image_oiio.cpp's call, measured field by field on its files
 * (Truevision TGA 2.0 specification, "Image File Format"):
 *   - header: no image ID, no colour map, type 3 (grey) or 2 (true
 *     colour), uncompressed; origin (0, 0), bottom-left (descriptor bits 5
 *     and 4 clear), 8, 24 or 32 bits a pixel, descriptor's alpha bits 8
 *     for RGBA;
 *   - pixels: rows bottom to top, samples B G R (A);
 *   - extension area (495 bytes): Software in its software field; the
 *     comment's 4 x 81 characters filled as one string of at most 323
 *     (image_oiio.cpp: ImageDescription, then "name=value" lines of the
 *     other items, whole items only); attributes type 3 ("useful alpha")
 *     for RGBA, 0 otherwise; every other field zero;
 *   - the footer: extension offset, no developer area, signature.
 * One field differs on purpose: OpenImageIO stores its own version
 * (20407) as the software version of the program named in Software, and
 * its reader appends that field to Software, whatever it holds
 * ("lightable 0.1.0 204.7"); we store lightable's own major and minor
 * version (TGA 2.0: version times 100, "0.1" as 1), which reads back as
 * "lightable 0.1.0 0.1".
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "io/image_native.h"
#include "io/image_tga.h"

enum {
	TGA_COMMENT_LINE = 81,				/* TGA 2.0: 4 lines of 80 characters and a NUL */
	TGA_COMMENT_MAX = 4 * TGA_COMMENT_LINE - 1,	/* what OpenImageIO 2.4.7 keeps (image_oiio.cpp) */
	TGA_EXTENSION = 495,
};

static void le16(unsigned char *p, unsigned v)
{
	p[0] = (unsigned char)(v & 0xff);
	p[1] = (unsigned char)(v >> 8 & 0xff);
}

static void le32(unsigned char *p, unsigned long v)
{
	le16(p, (unsigned)(v & 0xffff));
	le16(p + 2, (unsigned)(v >> 16 & 0xffff));
}

/* LIGHTABLE_VERSION "major.minor.patch" as TGA's software version: major * 100 + minor. */
static unsigned software_version(void)
{
	unsigned major = 0, minor = 0;

	if (sscanf(LIGHTABLE_VERSION, "%u.%u", &major, &minor) != 2 || major > 654)
		return 0;
	return major * 100 + (minor < 100 ? minor : 99);
}

/* image_oiio.cpp's plan_output for TGA: the description, then the items it has no field for. */
static void tga_comment(const struct image_write_options *o, char *out)
{
	size_t len = 0;
	int i;

	out[0] = '\0';
	for (i = 0; i < o->nmeta; i++)
		if (o->meta[i].name && !strcmp(o->meta[i].name, "ImageDescription") && o->meta[i].value)
			snprintf(out, TGA_COMMENT_MAX + 1, "%s", o->meta[i].value);
	len = strlen(out);
	for (i = 0; i < o->nmeta; i++) {
		const char *key = o->meta[i].name, *value = o->meta[i].value;
		size_t need;

		if (!key || !*key || !value || !strcmp(key, "Software") || !strcmp(key, "ImageDescription"))
			continue;
		need = len + (len ? 1 : 0) + strlen(key) + 1 + strlen(value);
		if (need > TGA_COMMENT_MAX)
			continue;	/* whole items only: a cut value would read back wrong */
		len += (size_t)snprintf(out + len, TGA_COMMENT_MAX + 1 - len, "%s%s=%s", len ? "\n" : "", key,
					value);
	}
}

int image_tga_write(const char *tmp, const char *path, const struct image *img,
		    const struct image_write_options *opt, struct error *err)
{
	static const char signature[18] = "TRUEVISION-XFILE.";	/* with its NUL */
	unsigned char head[18] = { 0 }, ext[TGA_EXTENSION] = { 0 }, foot[26] = { 0 };
	char comment[TGA_COMMENT_MAX + 1];
	int nch = img->channels, x, y, c, ok;
	size_t row = (size_t)img->width * (size_t)nch;
	unsigned char *bytes, *line;
	FILE *f;
	int i;

	if (img->width > 65535 || img->height > 65535)	/* the header's 16-bit sizes */
		return error_set(err, ERR_INVALID, "cannot write '%s': TGA holds at most 65535 x 65535 pixels, not %dx%d",
				 path, img->width, img->height);
	bytes = image_native_u8(path, img, opt->dither, err);
	if (!bytes)
		return -1;
	line = malloc(row);
	if (!line) {
		free(bytes);
		return error_set(err, ERR_NOMEM, "cannot write '%s': out of memory", path);
	}
	f = fopen(tmp, "wb");
	if (!f) {
		int e = errno;

		free(bytes);
		free(line);
		return error_set(err, ERR_IO, "cannot write '%s': %s", path, strerror(e));
	}
	head[2] = nch == 1 ? 3 : 2;
	le16(head + 12, (unsigned)img->width);
	le16(head + 14, (unsigned)img->height);
	head[16] = (unsigned char)(8 * nch);
	head[17] = nch == 4 ? 8 : 0;
	ok = fwrite(head, 1, sizeof(head), f) == sizeof(head);
	for (y = img->height - 1; ok && y >= 0; y--) {
		const unsigned char *src = bytes + (size_t)y * row;

		for (x = 0; x < img->width; x++) {
			const unsigned char *p = src + (size_t)x * (size_t)nch;
			unsigned char *q = line + (size_t)x * (size_t)nch;

			if (nch == 1) {
				q[0] = p[0];
				continue;
			}
			q[0] = p[2];
			q[1] = p[1];
			q[2] = p[0];
			for (c = 3; c < nch; c++)
				q[c] = p[c];
		}
		ok = fwrite(line, 1, row, f) == row;
	}

	le16(ext, TGA_EXTENSION);
	tga_comment(opt, comment);
	memcpy(ext + 43, comment, strlen(comment));
	for (i = 0; i < opt->nmeta; i++)
		if (opt->meta[i].name && !strcmp(opt->meta[i].name, "Software") && opt->meta[i].value)
			snprintf((char *)ext + 426, 41, "%s", opt->meta[i].value);
	le16(ext + 467, software_version());
	ext[469] = ' ';	/* no version letter (TGA 2.0: a space) */
	ext[494] = nch == 4 ? 3 : 0;
	le32(foot, 18 + (unsigned long)row * (unsigned long)img->height);
	memcpy(foot + 8, signature, sizeof(signature));
	ok = ok && fwrite(ext, 1, sizeof(ext), f) == sizeof(ext) && fwrite(foot, 1, sizeof(foot), f) == sizeof(foot);
	if (fclose(f) != 0)
		ok = 0;
	free(bytes);
	free(line);
	if (!ok)
		return error_set(err, ERR_IO, "cannot write '%s': %s", path, strerror(errno ? errno : EIO));
	return 0;
}
