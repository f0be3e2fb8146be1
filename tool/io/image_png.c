/*
 * image_png.c - PNG files through libpng 1.6 (contract: image_png.h).
 *
 * Invariant: every read gives what io/image_oiio.cpp gives for the same
 * file with OpenImageIO 2.4.7, whose PNG reader is libpng too:
 *   - the same transforms: png_set_expand (palette to RGB, tRNS to an
 *     alpha channel, grey of 1, 2 or 4 bits to 8) and 16-bit samples in
 *     the machine's byte order; interlaced files deinterlaced; alpha as
 *     stored (image_oiio.cpp asks for unassociated alpha);
 *   - the same header: channels after expansion, alpha the last channel of
 *     2 or 4, file_type U8 or U16 and bits_per_sample 8 or 16 (OpenImageIO
 *     reports no oiio:BitsPerSample for PNG, so image_oiio.cpp falls back
 *     to the sample size: a 1-bit grey file reads as 8);
 *   - the same colour space, measured with `iinfo -v` of 2.4.7 on files
 *     made for it: "sRGB" with an sRGB chunk; with a gAMA chunk of
 *     exponent g = 1 / (file gamma), rounded to hundredths, "linear" when
 *     g is 1 and "Gamma%.2g" otherwise ("Gamma2.2", "Gamma1.8"); "sRGB"
 *     (the reader's default) with no colour chunk, cHRM or iCCP only;
 *     colorspace_tagged as image_oiio.cpp decides it, from the chunks
 *     before the first IDAT;
 *   - integers to float as OpenImageIO converts them: k * (1 / 255) and
 *     k * (1 / 65535) in float;
 *   - the same validation first (image_oiio.cpp, png_scan): every chunk
 *     inside the file up to IEND with a correct CRC, else "truncated
 *     file (...)" or "corrupt file (...)", ERR_FORMAT; a failure libpng
 *     reports after that (bad zlib data under a good CRC) is ERR_FORMAT
 *     with libpng's message.
 * tests/unit/test_image_png.c checks all of it against the OpenImageIO
 * module.
 *
 * The file is read into memory once: the chunk walk and libpng both read
 * it from there, and libpng skips its own CRC checks, which the walk has
 * already done (png_set_crc_action).  libpng's warnings are dropped, as
 * OpenImageIO drops them: nothing but tool/cli prints.
 */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <png.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>
#include "io/image_native.h"
#include "io/image_png.h"

static const unsigned char png_signature[8] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };

int image_png_is(const char *path)
{
	unsigned char head[8];
	int fd = open(path, O_RDONLY), yes;

	if (fd < 0)
		return 0;
	yes = read(fd, head, 8) == 8 && !memcmp(head, png_signature, 8);
	close(fd);
	return yes;
}

struct png_file {
	const char *path;
	unsigned char *data;
	size_t size, pos;	/* pos: libpng's read position */
	int colour_chunk;	/* sRGB, gAMA, iCCP or cHRM before the first IDAT */
	char message[200];	/* libpng's error */
};

static uint32_t be32(const unsigned char *p)
{
	return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

/* The whole file, with the errno messages of image_oiio.cpp's check_readable(). */
static int slurp(struct png_file *f, struct error *err)
{
	struct stat st;
	int fd = open(f->path, O_RDONLY);
	size_t got = 0;

	if (fd < 0)
		return error_set(err, ERR_IO, "cannot open '%s': %s", f->path, strerror(errno));
	if (fstat(fd, &st) != 0 || S_ISDIR(st.st_mode)) {
		close(fd);
		return error_set(err, ERR_IO, "cannot open '%s': %s", f->path,
				 S_ISDIR(st.st_mode) ? "Is a directory" : strerror(errno));
	}
	f->size = (size_t)st.st_size;
	f->data = malloc(f->size ? f->size : 1);
	if (!f->data) {
		close(fd);
		return error_set(err, ERR_NOMEM, "out of memory reading '%s'", f->path);
	}
	while (got < f->size) {
		ssize_t n = read(fd, f->data + got, f->size - got);

		if (n < 0 && errno == EINTR)
			continue;
		if (n <= 0) {
			int e = n < 0 ? errno : EIO;

			close(fd);
			return error_set(err, ERR_IO, "cannot read '%s': %s", f->path, strerror(e));
		}
		got += (size_t)n;
	}
	close(fd);
	return 0;
}

/* The chunk walk of image_oiio.cpp's png_scan(), on the bytes in memory, with its messages. */
static int scan(struct png_file *f, struct error *err)
{
	size_t pos = 8;
	int seen_idat = 0;

	if (f->size < 8 || memcmp(f->data, png_signature, 8))
		return error_set(err, ERR_FORMAT, "cannot read '%s': not a PNG file", f->path);
	for (;;) {
		const unsigned char *h = f->data + pos;
		char type[5];
		uint32_t len;
		uLong crc;

		if (pos + 8 > f->size)
			return error_set(err, ERR_FORMAT, "cannot read '%s': truncated file (no IEND chunk)",
					 f->path);
		len = be32(h);
		memcpy(type, h + 4, 4);
		type[4] = '\0';
		if (len > 0x7fffffffu || (unsigned long long)pos + 12 + len > f->size)
			return error_set(err, ERR_FORMAT, "cannot read '%s': truncated file (chunk %s runs past the end)",
					 f->path, type);
		/* CRC-32 of type and data (PNG spec, 5.5 "CRC algorithm"): zlib's crc32(), the same polynomial */
		crc = crc32(crc32(0L, Z_NULL, 0), h + 4, 4 + len);
		if ((uint32_t)crc != be32(h + 8 + len))
			return error_set(err, ERR_FORMAT, "cannot read '%s': corrupt file (chunk %s fails its CRC)",
					 f->path, type);
		if (!strcmp(type, "IDAT"))
			seen_idat = 1;
		if (!seen_idat && (!strcmp(type, "sRGB") || !strcmp(type, "gAMA") ||
				   !strcmp(type, "iCCP") || !strcmp(type, "cHRM")))
			f->colour_chunk = 1;
		if (!strcmp(type, "IEND"))
			return 0;
		pos += 12 + (size_t)len;
	}
}

static void on_error(png_structp png, png_const_charp msg)
{
	struct png_file *f = png_get_error_ptr(png);

	snprintf(f->message, sizeof(f->message), "%s", msg);
	png_longjmp(png, 1);
}

static void on_warning(png_structp png, png_const_charp msg)
{
	(void)png;
	(void)msg;
}

static void on_read(png_structp png, png_bytep out, size_t n)
{
	struct png_file *f = png_get_io_ptr(png);

	if (n > f->size - f->pos)
		png_error(png, "read past the end of the file");
	memcpy(out, f->data + f->pos, n);
	f->pos += n;
}

/* OpenImageIO 2.4.7's oiio:ColorSpace for the file's sRGB / gAMA chunks (top of this file). */
static void colour_space_of(png_structp png, png_infop pi, char *out, size_t size)
{
	double gamma;
	int intent;

	if (png_get_sRGB(png, pi, &intent)) {
		snprintf(out, size, "sRGB");
	} else if (png_get_gAMA(png, pi, &gamma) && gamma > 0) {
		float g = roundf(100.0f * (float)(1.0 / gamma)) / 100.0f;

		if (g == 1.0f)
			snprintf(out, size, "linear");
		else
			snprintf(out, size, "Gamma%.2g", (double)g);
	} else {
		snprintf(out, size, "sRGB");
	}
}

/*
 * Decodes f: header into info, and unless header_only the pixels: 8-bit
 * samples into img8 when it is given, else (and for 16-bit) floats into
 * img, the first nch channels.  limit <= 0: no size limit.
 */
static int decode(struct png_file *f, long long limit, int first_channels, int header_only,
		  struct image_u8 *img8, struct image *img, struct image_info *info, struct error *err)
{
	png_structp png;
	png_infop pi = NULL;
	unsigned char *volatile pixels = NULL;
	png_bytep *volatile rows = NULL;
	struct image floats = { 0 };
	png_uint_32 w, h;
	int depth, ctype, nc, nch;
	volatile int rc = -1;
	size_t y, n, i, rowbytes;

	png = png_create_read_struct(PNG_LIBPNG_VER_STRING, f, on_error, on_warning);
	if (png)
		pi = png_create_info_struct(png);
	if (!pi) {
		png_destroy_read_struct(&png, NULL, NULL);
		return error_set(err, ERR_NOMEM, "out of memory reading '%s'", f->path);
	}
	if (setjmp(png_jmpbuf(png))) {
		error_set(err, ERR_FORMAT, "cannot read '%s': %s", f->path, f->message);
		goto done;
	}
	png_set_read_fn(png, f, on_read);
	/* the chunk walk (scan) checked every CRC already */
	png_set_crc_action(png, PNG_CRC_QUIET_USE, PNG_CRC_QUIET_USE);
	png_read_info(png, pi);
	png_set_expand(png);
	{
		const int one = 1;

		if (*(const char *)&one == 1 && png_get_bit_depth(png, pi) == 16)
			png_set_swap(png);	/* PNG is big-endian (PNG spec, 7.1) */
	}
	png_set_interlace_handling(png);
	png_read_update_info(png, pi);
	png_get_IHDR(png, pi, &w, &h, &depth, &ctype, NULL, NULL, NULL);
	nc = png_get_channels(png, pi);

	memset(info, 0, sizeof(*info));
	info->width = (int)w;
	info->height = (int)h;
	info->channels = nc;
	info->alpha_channel = nc == 2 || nc == 4 ? nc - 1 : -1;
	info->file_type = depth == 16 ? PIXEL_U16 : PIXEL_U8;
	info->bits_per_sample = depth == 16 ? 16 : 8;
	snprintf(info->format, sizeof(info->format), "png");
	colour_space_of(png, pi, info->colorspace, sizeof(info->colorspace));
	info->colorspace_tagged = f->colour_chunk;
	if (limit > 0 && (long long)w * (long long)h > limit) {
		error_set(err, ERR_LIMIT, "'%s' is %ux%u pixels, above the limit of %lld pixels (--max-pixels)",
			  f->path, (unsigned)w, (unsigned)h, limit);
		goto done;
	}
	if (header_only) {
		rc = 0;
		goto done;
	}
	nch = first_channels > 0 && first_channels < nc ? first_channels : nc;
	n = (size_t)w * (size_t)h;
	rowbytes = png_get_rowbytes(png, pi);
	rows = malloc((size_t)h * sizeof(*rows));
	/* 8-bit into img8: decoded in place, the channels not asked for dropped after */
	pixels = image_buffer_alloc(rowbytes * (size_t)h, 0);
	if (!rows || !pixels) {
		error_set(err, ERR_NOMEM, "out of memory for a %ux%u image", (unsigned)w, (unsigned)h);
		goto done;
	}
	for (y = 0; y < h; y++)
		rows[y] = pixels + y * rowbytes;
	png_read_image(png, rows);
	png_read_end(png, NULL);

	if (depth == 8 && img8) {
		unsigned char *b = pixels;

		if (nch < nc)	/* forward copy in place: texel i never lands past what is still to be read */
			for (i = 0; i < n; i++)
				memmove(b + i * (size_t)nch, b + i * (size_t)nc, (size_t)nch);
		img8->width = (int)w;
		img8->height = (int)h;
		img8->channels = nch;
		img8->data = b;
		pixels = NULL;
	} else {
		if (image_alloc(&floats, (int)w, (int)h, nch, err))
			goto done;
		if (depth == 16) {
			const uint16_t *p = (const uint16_t *)pixels;

			for (i = 0; i < n; i++)
				for (int c = 0; c < nch; c++)
					floats.data[i * (size_t)nch + (size_t)c] =
						(float)p[i * (size_t)nc + (size_t)c] * (1.0f / 65535.0f);
		} else {
			for (i = 0; i < n; i++)
				for (int c = 0; c < nch; c++)
					floats.data[i * (size_t)nch + (size_t)c] =
						(float)pixels[i * (size_t)nc + (size_t)c] * (1.0f / 255.0f);
		}
		*img = floats;
	}
	rc = 0;
done:
	png_destroy_read_struct(&png, &pi, NULL);
	free(pixels);
	free(rows);
	return rc;
}

static int run(const char *path, long long limit, int first_channels, int header_only,
	       struct image_u8 *img8, struct image *img, struct image_info *info, struct error *err)
{
	struct png_file f;
	struct image_info local;
	int rc;

	memset(&f, 0, sizeof(f));
	f.path = path;
	if (img)
		memset(img, 0, sizeof(*img));
	if (img8)
		memset(img8, 0, sizeof(*img8));
	rc = slurp(&f, err) || scan(&f, err) ||
	     decode(&f, limit, first_channels, header_only, img8, img, &local, err) ? -1 : 0;
	free(f.data);
	if (!rc && info)
		*info = local;
	return rc;
}

static long long read_limit(const struct image_read_options *opt)
{
	return opt && opt->max_pixels > 0 ? opt->max_pixels : IMAGE_DEFAULT_MAX_PIXELS;
}

int image_png_read_info(const char *path, const struct image_read_options *opt,
			struct image_info *info, struct error *err)
{
	/* image_io.h: the header alone is checked against a limit only when asked */
	return run(path, opt ? read_limit(opt) : 0, 0, 1, NULL, NULL, info, err);
}

int image_png_read(const char *path, const struct image_read_options *opt, struct image *img,
		   struct image_info *info, struct error *err)
{
	return run(path, read_limit(opt), opt ? opt->first_channels : 0, 0, NULL, img, info, err);
}

int image_png_read_8bit(const char *path, const struct image_read_options *opt,
			struct image_u8 *img8, struct image *img, struct image_info *info,
			struct error *err)
{
	return run(path, read_limit(opt), opt ? opt->first_channels : 0, 0, img8, img, info, err);
}

const char *image_png_version(void)
{
	static char text[48];

	if (!text[0])
		snprintf(text, sizeof(text), "libpng %s", png_get_libpng_ver(NULL));
	return text;
}

/*
 * Writing.  What OpenImageIO 2.4.7's PNG writer emits for the same call,
 * measured on its files chunk by chunk: IHDR (8 or 16 bits, grey, grey +
 * alpha, RGB, RGBA, not interlaced); for oiio:ColorSpace "sRGB" the sRGB
 * chunk (intent 3) with its gAMA and cHRM (png_set_sRGB_gAMA_and_cHRM),
 * for "linear" gAMA 1.0 and nothing else, for any other name no colour
 * chunk; oFFs (0, 0) in pixels; tIME from a DateTime item; then a tEXt
 * chunk "oiio:ColorSpace" with the name, and one per meta item in order,
 * ImageDescription as "Description" and Artist as "Author" (PNG's
 * keywords, PNG spec 11.3.4.2); "png:" items are writer options, not text:
 * png:compressionLevel (zlib level, default 6) and png:filter (libpng's
 * filter mask, default libpng's own choice), as OpenImageIO takes them.
 */
struct png_out {
	FILE *fp;
	char message[200];
};

static void on_write_error(png_structp png, png_const_charp msg)
{
	struct png_out *o = png_get_error_ptr(png);

	snprintf(o->message, sizeof(o->message), "%s", msg);
	png_longjmp(png, 1);
}

static const char *png_keyword(const char *name)
{
	if (!strcmp(name, "ImageDescription"))
		return "Description";
	if (!strcmp(name, "Artist"))
		return "Author";
	return name;
}

/* Everything libpng is told before the rows: longjmp()s to the caller's setjmp on failure. */
static void png_header(png_structp png, png_infop pi, const struct image *img, int bits,
		       const struct image_write_options *o, png_textp text, int *ntext)
{
	static const int colour[5] = { 0, PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA,
				       PNG_COLOR_TYPE_RGB, PNG_COLOR_TYPE_RGB_ALPHA };
	int i, n = 0, level = 6, when[6];

	png_set_IHDR(png, pi, (png_uint_32)img->width, (png_uint_32)img->height, bits, colour[img->channels],
		     PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
	if (o->colorspace && !strcmp(o->colorspace, "sRGB"))
		png_set_sRGB_gAMA_and_cHRM(png, pi, PNG_sRGB_INTENT_ABSOLUTE);
	else if (o->colorspace && !strcmp(o->colorspace, "linear"))
		png_set_gAMA_fixed(png, pi, PNG_FP_1);
	png_set_oFFs(png, pi, 0, 0, PNG_OFFSET_PIXEL);
	if (o->colorspace && *o->colorspace) {
		text[n].compression = PNG_TEXT_COMPRESSION_NONE;
		text[n].key = (png_charp)"oiio:ColorSpace";
		text[n].text = (png_charp)o->colorspace;
		n++;
	}
	for (i = 0; i < o->nmeta; i++) {
		const char *key = o->meta[i].name, *value = o->meta[i].value;

		if (!key || !*key || !value)
			continue;
		if (!strcmp(key, "png:compressionLevel")) {
			level = atoi(value);
		} else if (!strcmp(key, "png:filter")) {
			png_set_filter(png, PNG_FILTER_TYPE_BASE, atoi(value));
		} else if (!strcmp(key, "DateTime") && !image_native_datetime(value, when)) {
			png_time t = { (png_uint_16)when[0], (png_byte)when[1], (png_byte)when[2],
				       (png_byte)when[3], (png_byte)when[4], (png_byte)when[5] };

			png_set_tIME(png, pi, &t);
		} else if (strncmp(key, "png:", 4) && strcmp(key, "DateTime")) {
			text[n].compression = PNG_TEXT_COMPRESSION_NONE;
			text[n].key = (png_charp)png_keyword(key);
			text[n].text = (png_charp)value;
			n++;
		}
	}
	png_set_compression_level(png, level < 0 ? 0 : level > 9 ? 9 : level);
	if (n)
		png_set_text(png, pi, text, n);
	*ntext = n;
}

/* libpng's part of a write, apart so that no local of the caller lives across its longjmp(). */
static int png_encode(struct png_out *out, const struct image *img, int bits,
		      const struct image_write_options *opt, png_textp text, png_bytep *rows)
{
	png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, out, on_write_error, on_warning);
	png_infop pi = png ? png_create_info_struct(png) : NULL;
	int ntext = 0, ok = 0;

	if (!png || !pi) {
		png_destroy_write_struct(&png, pi ? &pi : NULL);
		return 0;
	}
	if (!setjmp(png_jmpbuf(png))) {
		png_init_io(png, out->fp);
		png_header(png, pi, img, bits, opt, text, &ntext);
		png_write_info(png, pi);
#if __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
		if (bits == 16)
			png_set_swap(png);	/* PNG's samples are big-endian (PNG spec 7.1) */
#endif
		png_write_image(png, rows);
		png_write_end(png, pi);
		ok = 1;
	}
	png_destroy_write_struct(&png, &pi);
	return ok;
}

int image_png_write(const char *tmp, const char *path, const struct image *img, enum pixel_type type,
		    const struct image_write_options *opt, struct error *err)
{
	struct png_out out;
	png_textp text;
	unsigned char *bytes = NULL;
	unsigned short *words = NULL;
	png_bytep *rows;
	int y, bits = type == PIXEL_U8 ? 8 : 16, ok;
	size_t stride = (size_t)img->width * (size_t)img->channels * (size_t)(bits / 8);

	if (type == PIXEL_U8)
		bytes = image_native_u8(path, img, opt->dither, err);
	else
		words = image_native_u16(path, img, err);
	if (!bytes && !words)
		return -1;
	text = calloc((size_t)opt->nmeta + 1, sizeof(*text));
	rows = malloc((size_t)img->height * sizeof(*rows));
	memset(&out, 0, sizeof(out));
	out.fp = text && rows ? fopen(tmp, "wb") : NULL;
	if (!out.fp) {
		int e = errno;

		free(bytes);
		free(words);
		free(text);
		free(rows);
		return text && rows ? error_set(err, ERR_IO, "cannot write '%s': %s", path, strerror(e))
				    : error_set(err, ERR_NOMEM, "cannot write '%s': out of memory", path);
	}
	for (y = 0; y < img->height; y++)
		rows[y] = (png_bytep)(bytes ? (void *)bytes : (void *)words) + (size_t)y * stride;
	ok = png_encode(&out, img, bits, opt, text, rows);
	if (fclose(out.fp) != 0 && ok) {
		ok = 0;
		snprintf(out.message, sizeof(out.message), "%s", strerror(errno));
	}
	free(bytes);
	free(words);
	free(text);
	free(rows);
	if (!ok)
		return error_set(err, out.message[0] ? ERR_IO : ERR_NOMEM, "cannot write '%s': %s", path,
				 out.message[0] ? out.message : "out of memory");
	return 0;
}
