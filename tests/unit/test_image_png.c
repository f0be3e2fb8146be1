/*
 * test_image_png.c - the direct PNG reader (io/image_png.c) against
 * OpenImageIO's (image_read_8bit_oiio): every PNG variant libpng can
 * write (grey 1/2/4/8/16 bits, grey+alpha, RGB, RGBA, palette 1..8 bits,
 * tRNS on grey, RGB and palette, Adam7 interlacing) with each colour
 * chunk (sRGB, gAMA of several exponents, cHRM, a broken iCCP), and every
 * PNG under $LIGHTABLE_TEST_DATA, must give the same bytes or floats and
 * the same struct image_info through both.  Equality is exact (memcmp):
 * both readers run the same libpng transforms, so any difference is a
 * bug, not rounding.  Then the errors: truncated, a flipped bit (bad
 * CRC), not a PNG, missing, the size limit.
 */
#include <dirent.h>
#include <png.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include "io/image_io.h"
#include "io/image_png.h"
#include "scratch.h"
#include "test.h"
#include "test_data.h"

enum chunk { NONE, SRGB, GAMA22, GAMA10, GAMA18, GAMA_ODD, CHRM, ICCP };

struct variant {
	int ctype, depth, trns, interlace;
	enum chunk chunk;
};

/* A w x h PNG of variant v at path, pixel values a hash of position so every sample differs. */
static int write_png(const char *path, const struct variant *v, int w, int h)
{
	FILE *f = fopen(path, "wb");
	png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
	png_infop pi = png ? png_create_info_struct(png) : NULL;
	int ch = v->ctype == PNG_COLOR_TYPE_GRAY || v->ctype == PNG_COLOR_TYPE_PALETTE ? 1 :
		 v->ctype == PNG_COLOR_TYPE_GA ? 2 : v->ctype == PNG_COLOR_TYPE_RGB ? 3 : 4;
	size_t rowbytes = ((size_t)w * (size_t)ch * (size_t)v->depth + 7) / 8;
	unsigned char *row = malloc(rowbytes);
	int y, pass, npass;
	size_t i;

	if (!f || !pi || !row)
		return -1;
	if (setjmp(png_jmpbuf(png))) {
		fclose(f);
		free(row);
		png_destroy_write_struct(&png, &pi);
		return -1;
	}
	png_init_io(png, f);
	png_set_IHDR(png, pi, (png_uint_32)w, (png_uint_32)h, v->depth, v->ctype,
		     v->interlace ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
		     PNG_FILTER_TYPE_DEFAULT);
	if (v->ctype == PNG_COLOR_TYPE_PALETTE) {
		png_color pal[256];
		png_byte alpha[256];
		int k, n = 1 << v->depth;

		for (k = 0; k < n; k++) {
			pal[k].red = (png_byte)(k * 37 + 11);
			pal[k].green = (png_byte)(k * 91 + 5);
			pal[k].blue = (png_byte)(255 - k);
			alpha[k] = (png_byte)(k * 53);
		}
		png_set_PLTE(png, pi, pal, n);
		if (v->trns)
			png_set_tRNS(png, pi, alpha, n / 2 ? n / 2 : 1, NULL);
	} else if (v->trns) {
		png_color_16 t = { 0, 3, 5, 7, (png_uint_16)(v->depth == 1 ? 1 : 3) };	/* grey within its depth */

		png_set_tRNS(png, pi, NULL, 0, &t);
	}
	switch (v->chunk) {
	case SRGB: png_set_sRGB(png, pi, PNG_sRGB_INTENT_PERCEPTUAL); break;
	case GAMA22: png_set_gAMA_fixed(png, pi, 45455); break;
	case GAMA10: png_set_gAMA_fixed(png, pi, 100000); break;
	case GAMA18: png_set_gAMA_fixed(png, pi, 55556); break;
	case GAMA_ODD: png_set_gAMA_fixed(png, pi, 30303); break;	/* exponent 3.3 */
	case CHRM: png_set_cHRM_fixed(png, pi, 31270, 32900, 64000, 33000, 30000, 60000, 15000, 6000); break;
	default: break;
	}
	png_write_info(png, pi);
	if (v->chunk == ICCP) {	/* raw: libpng refuses to write a profile it cannot parse, readers drop it */
		static const png_byte body[] = { 'x', 0, 0, 0x78, 0x9c, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01 };

		png_write_chunk(png, (png_const_bytep)"iCCP", body, sizeof(body));
	}
	if (v->depth == 16)
		png_set_swap(png);	/* rows below are little-endian uint16 */
	npass = v->interlace ? png_set_interlace_handling(png) : 1;
	for (pass = 0; pass < npass; pass++) {
		for (y = 0; y < h; y++) {
			for (i = 0; i < rowbytes; i++)
				row[i] = (unsigned char)((i * 131 + (size_t)y * 71 + (i * (size_t)y) % 7) & 255);
			png_write_row(png, row);
		}
	}
	png_write_end(png, pi);
	png_destroy_write_struct(&png, &pi);
	free(row);
	return fclose(f) ? -1 : 0;
}

static int same_info(const struct image_info *a, const struct image_info *b)
{
	return a->width == b->width && a->height == b->height && a->channels == b->channels &&
	       a->alpha_channel == b->alpha_channel && a->file_type == b->file_type &&
	       a->bits_per_sample == b->bits_per_sample && !strcmp(a->format, b->format) &&
	       !strcmp(a->colorspace, b->colorspace) && a->colorspace_tagged == b->colorspace_tagged &&
	       a->has_nonfinite == b->has_nonfinite;
}

/* Both readers on path, 8-bit and float reads, with first_channels fc; 0 when equal. */
static int compare(const char *path, int fc)
{
	struct image_read_options opt = { 0 };
	struct image_u8 a8 = { 0 }, b8 = { 0 };
	struct image af = { 0 }, bf = { 0 }, cf = { 0 }, df = { 0 };
	struct image_info ai, bi, ci, di, hi, hj;
	struct error e1 = ERROR_INIT, e2 = ERROR_INIT;
	int bad = 0;

	opt.first_channels = fc;
	memset(&ai, 0, sizeof(ai));
	memset(&bi, 0, sizeof(bi));
	if (image_png_read_8bit(path, &opt, &a8, &af, &ai, &e1) ||
	    image_read_8bit_oiio(path, &opt, &b8, &bf, &bi, &e2)) {
		fprintf(stderr, "%s: %s | %s\n", path, e1.msg, e2.msg);
		return 1;
	}
	if (!same_info(&ai, &bi)) {
		fprintf(stderr, "%s: info differs: %s/%s %d/%d ch %d/%d bits %d/%d alpha %d/%d\n", path,
			ai.colorspace, bi.colorspace, ai.colorspace_tagged, bi.colorspace_tagged, ai.channels,
			bi.channels, ai.bits_per_sample, bi.bits_per_sample, ai.alpha_channel, bi.alpha_channel);
		bad = 1;
	}
	if ((a8.data != NULL) != (b8.data != NULL) || a8.width != b8.width || a8.height != b8.height ||
	    a8.channels != b8.channels ||
	    (a8.data && memcmp(a8.data, b8.data, (size_t)a8.width * (size_t)a8.height * (size_t)a8.channels)) ||
	    af.width != bf.width || af.height != bf.height || af.channels != bf.channels ||
	    (af.data && memcmp(af.data, bf.data,
			       (size_t)af.width * (size_t)af.height * (size_t)af.channels * sizeof(float)))) {
		fprintf(stderr, "%s: pixels differ (first_channels %d)\n", path, fc);
		bad = 1;
	}
	/* the float read of every file: image_read_8bit without img8 is OpenImageIO's image_read */
	if (image_png_read(path, &opt, &cf, &ci, &e1) || image_read_8bit_oiio(path, &opt, NULL, &df, &di, &e2)) {
		fprintf(stderr, "%s: %s | %s\n", path, e1.msg, e2.msg);
		bad = 1;
	} else if (cf.width != df.width || cf.channels != df.channels || !same_info(&ci, &di) ||
		   memcmp(cf.data, df.data, (size_t)cf.width * (size_t)cf.height * (size_t)cf.channels * sizeof(float))) {
		fprintf(stderr, "%s: float read differs\n", path);
		bad = 1;
	}
	if (image_png_read_info(path, NULL, &hi, &e1) || image_read_info_oiio(path, NULL, &hj, &e2) ||
	    !same_info(&hi, &hj)) {
		fprintf(stderr, "%s: header read differs\n", path);
		bad = 1;
	}
	image_u8_release(&a8);
	image_u8_release(&b8);
	image_release(&af);
	image_release(&bf);
	image_release(&cf);
	image_release(&df);
	return bad;
}

static void generated_variants_match_openimageio(void)
{
	static const struct { int ctype, depth; } kinds[] = {
		{ PNG_COLOR_TYPE_GRAY, 1 }, { PNG_COLOR_TYPE_GRAY, 2 }, { PNG_COLOR_TYPE_GRAY, 4 },
		{ PNG_COLOR_TYPE_GRAY, 8 }, { PNG_COLOR_TYPE_GRAY, 16 }, { PNG_COLOR_TYPE_GA, 8 },
		{ PNG_COLOR_TYPE_GA, 16 }, { PNG_COLOR_TYPE_RGB, 8 }, { PNG_COLOR_TYPE_RGB, 16 },
		{ PNG_COLOR_TYPE_RGBA, 8 }, { PNG_COLOR_TYPE_RGBA, 16 }, { PNG_COLOR_TYPE_PALETTE, 1 },
		{ PNG_COLOR_TYPE_PALETTE, 2 }, { PNG_COLOR_TYPE_PALETTE, 4 }, { PNG_COLOR_TYPE_PALETTE, 8 },
	};
	char path[600];
	int k, trns, il, c, n = 0, bad = 0;

	scratch_open("lt_png");
	for (k = 0; k < (int)(sizeof(kinds) / sizeof(kinds[0])); k++) {
		int alpha = kinds[k].ctype & PNG_COLOR_MASK_ALPHA;

		for (trns = 0; trns <= !alpha; trns++) {
			for (il = 0; il <= 1; il++) {
				for (c = NONE; c <= ICCP; c++) {
					struct variant v = { kinds[k].ctype, kinds[k].depth, trns, il, (enum chunk)c };

					/* one colour chunk per kind is enough beyond the plain file: they touch only the header */
					if (c != NONE && (trns || il) && c != SRGB)
						continue;
					snprintf(path, sizeof(path), "%s/v%d_%d_%d_%d_%d.png", scratch, v.ctype, v.depth,
						 trns, il, c);
					CHECK(write_png(path, &v, 13, 11) == 0);	/* odd sizes: partial bytes, every Adam7 pass */
					bad += compare(path, 0);
					bad += compare(path, 1);
					n++;
				}
			}
		}
	}
	CHECK(n > 100);
	CHECK(bad == 0);
	scratch_close();
}

/* The colour tags themselves, so that both readers being wrong the same way still fails. */
static void colour_tags(void)
{
	static const struct { enum chunk chunk; const char *space; int tagged; } want[] = {
		{ NONE, "sRGB", 0 }, { SRGB, "sRGB", 1 }, { GAMA22, "Gamma2.2", 1 }, { GAMA10, "linear", 1 },
		{ GAMA18, "Gamma1.8", 1 }, { GAMA_ODD, "Gamma3.3", 1 }, { CHRM, "sRGB", 1 }, { ICCP, "sRGB", 1 },
	};
	struct error err = ERROR_INIT;
	struct image_info info;
	char path[600];
	int k;

	scratch_open("lt_png");
	for (k = 0; k < (int)(sizeof(want) / sizeof(want[0])); k++) {
		struct variant v = { PNG_COLOR_TYPE_RGB, 8, 0, 0, want[k].chunk };

		snprintf(path, sizeof(path), "%s/tag%d.png", scratch, k);
		CHECK(write_png(path, &v, 4, 4) == 0);
		CHECK_OK(image_png_read_info(path, NULL, &info, &err), &err);
		CHECK(!strcmp(info.colorspace, want[k].space));
		CHECK(info.colorspace_tagged == want[k].tagged);
	}
	scratch_close();
}

static int walk(const char *dir, int *n)
{
	DIR *d = opendir(dir);
	struct dirent *e;
	char path[4096];
	int bad = 0;

	if (!d)
		return 0;
	while ((e = readdir(d))) {
		struct stat st;
		size_t len = strlen(e->d_name);

		if (e->d_name[0] == '.')
			continue;
		snprintf(path, sizeof(path), "%s/%s", dir, e->d_name);
		if (stat(path, &st))
			continue;
		if (S_ISDIR(st.st_mode)) {
			bad += walk(path, n);
		} else if (len > 4 && !strcasecmp(e->d_name + len - 4, ".png") && image_png_is(path)) {
			bad += compare(path, 0);
			(*n)++;
		}
	}
	closedir(d);
	return bad;
}

static void real_pngs_match_openimageio(void)
{
	struct stat st;
	int n = 0, bad;

	if (stat(test_data_dir(), &st))
		TEST_SKIP("no test data (set LIGHTABLE_TEST_DATA; expected in %s)", test_data_dir());
	bad = walk(test_data_dir(), &n);
	CHECK(n > 0);
	CHECK(bad == 0);
}

static void errors_name_the_file(void)
{
	struct variant v = { PNG_COLOR_TYPE_RGB, 8, 0, 0, GAMA22 };
	struct image_u8 img8;
	struct image img;
	struct image_read_options opt = { 0 };
	unsigned char buf[8192];
	char path[600], msg[1100];
	const char *p;
	size_t n;
	FILE *f;

	scratch_open("lt_png");
	snprintf(path, sizeof(path), "%s/good.png", scratch);
	CHECK(write_png(path, &v, 32, 32) == 0);
	f = fopen(path, "rb");
	n = f ? fread(buf, 1, sizeof(buf), f) : 0;
	if (f)
		fclose(f);
	CHECK(n > 100 && n < sizeof(buf));

	/* each case through image_read_8bit, as the check calls it; message and code both */
	{
		struct error err = ERROR_INIT;

		p = scratch_bytes("cut.png", buf, n / 2);
		CHECK(image_read_8bit(p, NULL, &img8, &img, NULL, &err) == -1);
		snprintf(msg, sizeof(msg), "cannot read '%s': truncated file (chunk IDAT runs past the end)", p);
		CHECK(err.code == ERR_FORMAT && !strcmp(err.msg, msg));
		CHECK(!img8.data && !img.data);
	}
	{
		struct error err = ERROR_INIT;

		buf[n - 20] ^= 0x10;	/* inside the IDAT data (IEND is the last 12 bytes) */
		p = scratch_bytes("flip.png", buf, n);
		CHECK(image_read_8bit(p, NULL, &img8, &img, NULL, &err) == -1);
		snprintf(msg, sizeof(msg), "cannot read '%s': corrupt file (chunk IDAT fails its CRC)", p);
		CHECK(err.code == ERR_FORMAT && !strcmp(err.msg, msg));
		buf[n - 20] ^= 0x10;
	}
	{
		struct error err = ERROR_INIT;

		p = scratch_bytes("short.png", buf, 8);	/* the signature and nothing else */
		CHECK(image_read_8bit(p, NULL, &img8, &img, NULL, &err) == -1);
		snprintf(msg, sizeof(msg), "cannot read '%s': truncated file (no IEND chunk)", p);
		CHECK(err.code == ERR_FORMAT && !strcmp(err.msg, msg));
	}
	{
		struct error err = ERROR_INIT;

		p = scratch_bytes("text.png", (const unsigned char *)"not a picture\n", 14);
		CHECK(image_png_read_8bit(p, NULL, &img8, &img, NULL, &err) == -1);
		snprintf(msg, sizeof(msg), "cannot read '%s': not a PNG file", p);
		CHECK(err.code == ERR_FORMAT && !strcmp(err.msg, msg));
	}
	{
		struct error err = ERROR_INIT;

		snprintf(path, sizeof(path), "%s/absent.png", scratch);
		CHECK(image_png_read_8bit(path, NULL, &img8, &img, NULL, &err) == -1);
		snprintf(msg, sizeof(msg), "cannot open '%s': No such file or directory", path);
		CHECK(err.code == ERR_IO && !strcmp(err.msg, msg));
	}
	{
		struct error err = ERROR_INIT;

		p = scratch_bytes("big.png", buf, n);
		opt.max_pixels = 32 * 32 - 1;
		CHECK(image_read_8bit(p, &opt, &img8, &img, NULL, &err) == -1);
		snprintf(msg, sizeof(msg), "'%s' is 32x32 pixels, above the limit of 1023 pixels (--max-pixels)", p);
		CHECK(err.code == ERR_LIMIT && !strcmp(err.msg, msg));
		CHECK(!img8.data && !img.data);
	}
	scratch_close();
}

TEST_MAIN("image_png", T(generated_variants_match_openimageio), T(colour_tags), T(real_pngs_match_openimageio),
	  T(errors_name_the_file))
