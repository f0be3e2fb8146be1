/*
 * image_oiio.cpp - image files through OpenImageIO 2.4 (contract: image_io.h).
 *
 * Invariants: no OpenImageIO type or exception leaves this file; every
 * failure becomes struct error naming the file; pixels reach C as floats,
 * row 0 = top (OpenImageIO's own order), integers normalised to 0..1, alpha
 * as stored (unassociated for PNG/TIFF: we ask OpenImageIO not to
 * premultiply on read nor to divide on write).
 *
 * Size limit: max_pixels is checked on the header that ImageInput::open
 * parsed, before any pixel buffer is allocated.
 *
 * Truncation: read_image() returns true for a truncated TIFF ("TIFFReadRawStrip
 * failed") and a truncated JPEG ("Premature end of JPEG file") of
 * OpenImageIO 2.4.7, with the message only in geterror() (measured on
 * files cut in half, tests/unit/test_image_io.c).  So any message left in
 * geterror() after read_image() is a failure.
 *
 * PNG is validated before OpenImageIO opens it (png_scan): every chunk
 * must lie inside the file up to IEND and carry a correct CRC.  OpenImageIO
 * 2.4's PNG read callback reports a short read with png_error(), which
 * longjmp()s over a live std::string: a file cut short inside a chunk that
 * ImageInput::open() reads (gAMA, cHRM: the mutation corpus of
 * tests/cli/test_mutations.sh found it) leaked that string, and
 * libpng printed its own "libpng error:" line beside ours.  A CRC mismatch
 * is what every bit flip, zeroed run or cut in a PNG produces first, so
 * those files never reach libpng either; libpng itself refuses a critical
 * chunk with a bad CRC (PNG spec, 5.3 "Chunk layout"), so no valid file
 * is lost.
 *
 * Colour space tags (colorspace_tagged).  What OpenImageIO 2.4.7 reports in
 * "oiio:ColorSpace", measured with iinfo -v on files crafted for the purpose:
 *   PNG   "sRGB" with an sRGB chunk AND with no colour chunk at all (the
 *         reader's default), "Gamma2.2"/"linear" with a gAMA chunk (and
 *         "oiio:Gamma"), "sRGB" with an iCCP chunk;
 *   JPEG  "sRGB" always (Map-COL.jpg carries Exif:ColorSpace 65535,
 *         "uncalibrated", and is still reported "sRGB");
 *   EXR   "Linear" always (an oiio:ColorSpace written to EXR is not stored);
 *   TIFF  nothing, unless the file has Exif:ColorSpace 1 (then "sRGB");
 *   TGA   nothing (iinfo -v of a TGA written by oiiotool).
 * So the rule is: PNG is tagged when the file has an sRGB, gAMA, iCCP or
 * cHRM chunk before its first IDAT (we walk the chunk headers ourselves,
 * since OpenImageIO does not tell an sRGB chunk from its default); JPEG is
 * tagged when it has Exif:ColorSpace 1 or an ICC profile; EXR is tagged
 * (the format defines its values as linear); every other format is tagged
 * when OpenImageIO reports a colour space or an ICC profile at all.
 *
 * Writing: the colour space goes out as "oiio:ColorSpace", which the PNG
 * writer turns into an sRGB chunk ("sRGB") or gAMA 1.0 ("linear"), TIFF
 * into Exif:ColorSpace 1 ("sRGB" only), and EXR drops.  Dither is our own
 * 8x8 ordered dither, so output is the same on every run and thread count.
 *
 * Metadata: string attributes.  PNG and EXR store any name; TIFF stores
 * only its own tags, so names TIFF has no tag for are appended to
 * ImageDescription as "name=value" lines, where image_read_meta() finds
 * them again.  TGA stores only Software (read back with OpenImageIO's TGA version
 * number appended, "... 204.7") and ImageDescription, the latter in its 4
 * comment lines of 81 characters (TGA 2.0, extension area), which
 * OpenImageIO 2.4.7 fills 81 characters at a time, keeps 323 of, and reads
 * back joined with '\n' (measured with iinfo -v on descriptions that cross
 * the lines); so TGA gets the same "name=value" lines, as many whole items
 * as fit, and image_read_meta() takes the joining newlines out again.
 *
 * TGA pixels are 8-bit: like 8-bit PNG, values are rounded to the nearest
 * of the 255 steps, after the ordered dither when it is asked for; grey
 * with alpha is refused (OpenImageIO reads it back as two colour channels).
 *
 * Layers: one single-part EXR whose channels are "layer.letter", written
 * in layer order (OpenEXR stores its channel list sorted by name; the
 * OpenImageIO 2.4.7 reader gives them back per layer in R G B A / X Y Z
 * order, as `oiiotool --info -v` lists them), each layer half or float
 * (per-channel formats), interleaved a block of rows at a time so a 2K
 * frame with all AOVs does not need a second full copy.
 *
 * Text: render_text "over"s FreeType coverage into an ImageBuf that wraps
 * the caller's floats, so nothing is copied.  The box under a label is our
 * own blend, 75% towards black (white for dark ink): white ink on it
 * against a white background still has a contrast ratio of 6.3 (WCAG 2.x
 * relative luminance; (1 + 0.05) / (0.25^2.2 + 0.05) with the box at 0.25
 * display value), above WCAG's 4.5 for text.
 */
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/filter.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/oiioversion.h>
#include <OpenImageIO/strutil.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include "image_format.h"
#include "image_io.h"
#include "image_io_plugin.h"
#include "shim.hh"
#include "../core/dither.h"
#include "../core/fsutil.h"

#define LT_STR2(x) #x
#define LT_STR(x) LT_STR2(x)

namespace {

/*
 * First line of OpenImageIO's error text (it repeats one failure per
 * scanline or strip on the following lines); never empty.
 */
std::string oiio_message(const std::string &text, const char *fallback)
{
	std::string s = text.substr(0, text.find('\n'));

	while (!s.empty() && (s.back() == ' ' || s.back() == '\r'))
		s.pop_back();
	if (s.empty())
		s = fallback;
	return s;
}

/* Opening the file ourselves gives the real errno for missing/unreadable files. */
int check_readable(const char *path, struct error *err)
{
	struct stat st;
	int fd = open(path, O_RDONLY);

	if (fd < 0)
		return error_set(err, ERR_IO, "cannot open '%s': %s", path, strerror(errno));
	if (fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
		close(fd);
		return error_set(err, ERR_IO, "cannot open '%s': Is a directory", path);
	}
	close(fd);
	return 0;
}

enum pixel_type pixel_type_of(OIIO::TypeDesc t)
{
	switch (t.basetype) {
	case OIIO::TypeDesc::UINT8:
	case OIIO::TypeDesc::INT8:
		return PIXEL_U8;
	case OIIO::TypeDesc::UINT16:
	case OIIO::TypeDesc::INT16:
		return PIXEL_U16;
	case OIIO::TypeDesc::HALF:
		return PIXEL_HALF;
	default:
		return PIXEL_FLOAT;
	}
}

bool is_float_type(OIIO::TypeDesc t)
{
	return t.basetype == OIIO::TypeDesc::HALF || t.basetype == OIIO::TypeDesc::FLOAT ||
	       t.basetype == OIIO::TypeDesc::DOUBLE;
}

uint32_t be32(const unsigned char *p)
{
	return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

struct png_layout {
	bool colour_chunk = false;	/* sRGB, gAMA, iCCP or cHRM before the first IDAT */
	bool complete = false;		/* every chunk lies inside the file, up to IEND, CRC good */
	std::string problem;	/* why not complete */
};

/* The CRC of a chunk's type and data, read from f at its data. */
bool chunk_crc_ok(FILE *f, const unsigned char type[4], uint32_t len)
{
	unsigned char buf[65536], stored[4];
	/* CRC-32 of the chunk's type and data (PNG spec, 5.5 "CRC algorithm"):
	 * zlib's crc32(), the same polynomial and inversions */
	uLong crc = crc32(crc32(0L, Z_NULL, 0), type, 4);

	while (len > 0) {
		size_t n = len < sizeof(buf) ? len : sizeof(buf);

		if (fread(buf, 1, n, f) != n)
			return false;
		crc = crc32(crc, buf, (uInt)n);
		len -= (uint32_t)n;
	}
	if (fread(stored, 1, 4, f) != 4)
		return false;
	return (uint32_t)crc == be32(stored);
}

/* Walks the chunks of a PNG (no decoding); see the top of this file for why. */
png_layout png_scan(const char *path)
{
	static const unsigned char signature[8] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };
	png_layout out;
	unsigned char head[8];
	struct stat st;
	long long pos = 8;
	bool seen_idat = false;
	FILE *f = fopen(path, "rb");

	if (!f || fstat(fileno(f), &st) != 0) {
		out.problem = "cannot read the file";
		if (f)
			fclose(f);
		return out;
	}
	if (fread(head, 1, 8, f) != 8 || memcmp(head, signature, 8) != 0) {
		out.problem = "not a PNG file";
		fclose(f);
		return out;
	}
	for (;;) {
		if (fseek(f, (long)pos, SEEK_SET) != 0 || fread(head, 1, 8, f) != 8) {
			out.problem = "truncated file (no IEND chunk)";
			break;
		}
		uint32_t len = be32(head);
		char type[5] = { (char)head[4], (char)head[5], (char)head[6], (char)head[7], 0 };
		if (len > 0x7fffffffu || pos + 12 + (long long)len > (long long)st.st_size) {
			out.problem = std::string("truncated file (chunk ") + type +
				      " runs past the end)";
			break;
		}
		if (!chunk_crc_ok(f, head + 4, len)) {
			out.problem = std::string("corrupt file (chunk ") + type + " fails its CRC)";
			break;
		}
		if (!strcmp(type, "IDAT"))
			seen_idat = true;
		if (!seen_idat && (!strcmp(type, "sRGB") || !strcmp(type, "gAMA") ||
				   !strcmp(type, "iCCP") || !strcmp(type, "cHRM")))
			out.colour_chunk = true;
		if (!strcmp(type, "IEND")) {
			out.complete = true;
			break;
		}
		pos += 12 + (long long)len;
	}
	fclose(f);
	return out;
}

/* The 8-byte PNG signature, whatever the file's name. */
bool has_png_signature(const char *path)
{
	static const unsigned char signature[8] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };
	unsigned char head[8];
	FILE *f = fopen(path, "rb");
	bool yes;

	if (!f)
		return false;
	yes = fread(head, 1, 8, f) == 8 && !memcmp(head, signature, 8);
	fclose(f);
	return yes;
}

void copy_string(char *out, size_t outsize, const std::string &s)
{
	snprintf(out, outsize, "%s", s.c_str());
}

void fill_info(const OIIO::ImageInput &in, const OIIO::ImageSpec &spec, const png_layout *png,
	       struct image_info *info)
{
	std::string format = in.format_name();
	std::string cs = spec.get_string_attribute("oiio:ColorSpace");
	bool icc = spec.find_attribute("ICCProfile") != nullptr;
	bool tagged;

	memset(info, 0, sizeof(*info));
	info->width = spec.width;
	info->height = spec.height;
	info->channels = spec.nchannels;
	info->alpha_channel = spec.alpha_channel;
	info->file_type = pixel_type_of(spec.format);
	info->bits_per_sample = spec.get_int_attribute("oiio:BitsPerSample",
						       (int)spec.format.size() * 8);
	copy_string(info->format, sizeof(info->format), format);
	copy_string(info->colorspace, sizeof(info->colorspace), cs);

	if (format == "png")
		tagged = png && png->colour_chunk;
	else if (format == "jpeg")
		tagged = icc || spec.get_int_attribute("Exif:ColorSpace", 0) == 1;
	else if (format == "openexr")
		tagged = true;
	else
		tagged = icc || !cs.empty();
	info->colorspace_tagged = tagged ? 1 : 0;
}

/*
 * Opens for reading (values unassociated, as stored) and applies the size
 * limit (limit <= 0: none).
 */
std::unique_ptr<OIIO::ImageInput> open_input(const char *path, long long limit,
					     struct error *err, png_layout *scanned = nullptr)
{
	OIIO::ImageSpec config;

	if (check_readable(path, err))
		return nullptr;
	if (has_png_signature(path)) {
		png_layout png = png_scan(path);

		if (!png.complete) {
			error_set(err, ERR_FORMAT, "cannot read '%s': %s", path, png.problem.c_str());
			return nullptr;
		}
		if (scanned)
			*scanned = png;	/* the walk is the slow part of opening: done once */
	}
	OIIO::geterror();	/* drop any stale message of this thread */
	config.attribute("oiio:UnassociatedAlpha", 1);
	auto in = OIIO::ImageInput::open(path, &config);
	if (!in) {
		std::string msg = oiio_message(OIIO::geterror(), "unknown or unsupported image format");
		error_set(err, ERR_FORMAT, "cannot read '%s': %s", path, msg.c_str());
		return nullptr;
	}
	const OIIO::ImageSpec &spec = in->spec();
	if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || spec.depth > 1) {
		error_set(err, ERR_FORMAT, "cannot read '%s': unsupported layout %dx%dx%d (depth %d)",
			  path, spec.width, spec.height, spec.nchannels, spec.depth);
		return nullptr;
	}
	if (limit > 0 && (long long)spec.width * (long long)spec.height > limit) {
		error_set(err, ERR_LIMIT,
			  "'%s' is %dx%d pixels, above the limit of %lld pixels (--max-pixels)",
			  path, spec.width, spec.height, limit);
		return nullptr;
	}
	return in;
}

long long read_limit(const struct image_read_options *opt)
{
	return opt && opt->max_pixels > 0 ? opt->max_pixels : IMAGE_DEFAULT_MAX_PIXELS;
}

int read_info_body(const char *path, const struct image_read_options *opt,
		   struct image_info *info, struct error *err)
{
	png_layout png;
	/* image_io.h: the header alone is checked against a limit only when asked */
	auto in = open_input(path, opt ? read_limit(opt) : 0, err, &png);

	if (!in)
		return -1;
	fill_info(*in, in->spec(), &png, info);
	in->close();
	return 0;
}

/*
 * The whole first subimage: into img8 as stored when img8 is given and
 * the file holds 8-bit unsigned samples (OpenImageIO's UINT8, no
 * conversion at all), else into img as floats.
 */
int read_body(const char *path, const struct image_read_options *opt,
	      struct image *img, struct image_u8 *img8, struct image_info *info, struct error *err)
{
	struct image_info local;
	struct image out = { 0, 0, 0, nullptr };
	png_layout png;
	auto in = open_input(path, read_limit(opt), err, &png);
	int nch;
	bool ok, as_u8;
	std::string msg;
	void *dst;

	img->width = img->height = img->channels = 0;
	img->data = nullptr;
	if (img8)
		memset(img8, 0, sizeof(*img8));
	if (!in)
		return -1;
	const OIIO::ImageSpec spec = in->spec();
	fill_info(*in, spec, &png, &local);
	nch = spec.nchannels;
	if (opt && opt->first_channels > 0 && opt->first_channels < nch)
		nch = opt->first_channels;
	as_u8 = img8 && spec.format == OIIO::TypeDesc::UINT8;
	if (as_u8) {
		size_t bytes = (size_t)spec.width * (size_t)spec.height * (size_t)nch;

		img8->data = (unsigned char *)image_buffer_alloc(bytes, 0);
		if (!img8->data)
			return error_set(err, ERR_NOMEM, "out of memory for a %dx%d image", spec.width,
					 spec.height);
		img8->width = spec.width;
		img8->height = spec.height;
		img8->channels = nch;
		dst = img8->data;
	} else {
		if (image_alloc(&out, spec.width, spec.height, nch, err))
			return -1;
		dst = out.data;
	}

	ok = in->read_image(0, 0, 0, nch, as_u8 ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT, dst);
	msg = in->geterror();
	if (!ok || !msg.empty()) {
		image_release(&out);
		if (img8) {
			free(img8->data);
			memset(img8, 0, sizeof(*img8));
		}
		msg = oiio_message(msg, "read failed");
		return error_set(err, ERR_FORMAT, "cannot read '%s': %s", path, msg.c_str());
	}
	in->close();

	if (is_float_type(spec.format)) {
		size_t n = (size_t)out.width * (size_t)out.height * (size_t)nch;
		for (size_t i = 0; i < n; i++) {
			if (!std::isfinite(out.data[i])) {
				local.has_nonfinite = 1;
				break;
			}
		}
	}
	*img = out;
	if (info)
		*info = local;
	return 0;
}

/* Lower-case extension of path, without the dot; "" if none (io/image_format.h). */
std::string extension_of(const char *path)
{
	char ext[32];

	image_format_extension(path, ext, sizeof(ext));
	return ext;
}

/* The file type for an extension and requested pixel type (io/image_format.c's table); -1 when not allowed. */
int output_type(const char *path, const std::string &ext, enum pixel_type want,
		OIIO::TypeDesc *type, struct error *err)
{
	enum pixel_type t;

	if (image_format_type(path, ext.c_str(), want, 0, &t, err))
		return -1;
	switch (t) {
	case PIXEL_U8: *type = OIIO::TypeDesc::UINT8; break;
	case PIXEL_U16: *type = OIIO::TypeDesc::UINT16; break;
	case PIXEL_HALF: *type = OIIO::TypeDesc::HALF; break;
	default: *type = OIIO::TypeDesc::FLOAT; break;
	}
	return 0;
}

/*
 * The comment space of a TGA 2.0 extension area: 4 lines of 81 characters,
 * the last one ending in a NUL (what OpenImageIO 2.4.7 keeps of a longer
 * description, measured).
 */
const size_t TGA_COMMENT_LINE = 81;
const size_t TGA_COMMENT_MAX = 4 * TGA_COMMENT_LINE - 1;

/* The TGA fields OpenImageIO maps string attributes onto. */
bool tga_stores(const char *name)
{
	return !strcmp(name, "Software") || !strcmp(name, "ImageDescription");
}

/* TIFF tags OpenImageIO maps string attributes onto. */
bool tiff_stores(const char *name)
{
	static const char *const tags[] = {
		"ImageDescription", "Artist", "Copyright", "DocumentName",
		"Software", "DateTime", "HostComputer", "Make", "Model",
	};
	for (const char *t : tags)
		if (!strcmp(name, t))
			return true;
	return false;
}

/* core/dither.h's ordered dither, added before OpenImageIO rounds to the nearest code. */
void ordered_dither_u8(float *data, int width, int height, int channels)
{
	int colour = channels == 2 || channels == 4 ? channels - 1 : channels;

	for (int y = 0; y < height; y++) {
		for (int x = 0; x < width; x++) {
			float d = dither_bayer8(x, y);
			float *p = data + ((size_t)y * (size_t)width + (size_t)x) * (size_t)channels;
			for (int c = 0; c < colour; c++)
				p[c] += d / 255.0f;
		}
	}
}

/*
 * What one image_write() or image_encode_png() hands OpenImageIO: the spec
 * (type, channel names, alpha, compression, colour space, metadata) and the
 * pixels: the caller's floats (or a dithered copy), or for an 8-bit file
 * the bytes they round to (to_u8).
 */
struct output_plan {
	OIIO::ImageSpec spec;
	std::vector<float> dithered;
	std::vector<unsigned char> bytes;
	const float *pixels = nullptr;
	OIIO::TypeDesc format = OIIO::TypeDesc::FLOAT;
	const void *data() const { return format == OIIO::TypeDesc::UINT8 ? (const void *)bytes.data() : pixels; }
};

/*
 * Floats to the 8-bit codes OpenImageIO's own conversion gives (clamp to
 * [0, 1], NaN to 0, times 255, rounded half away from zero: the same bytes
 * for 22 million floats tried, every tie and NaN among them), in one
 * simple pass: writing a float image to an 8-bit PNG spent more time in
 * OpenImageIO's conversion (its thread pool and per-scanline buffers) than
 * in zlib.  s - trunc(s) is exact for 0 <= s <= 255, so the rounding is too.
 */
void to_u8(const float *src, size_t n, unsigned char *dst)
{
	for (size_t i = 0; i < n; i++) {
		float s = src[i] * 255.0f;
		s = s > 0.0f ? (s < 255.0f ? s : 255.0f) : 0.0f;
		int k = (int)s;
		dst[i] = (unsigned char)(k + (s - (float)k >= 0.5f));
	}
}

/* 'name' is what messages call the output: the path, or opt->name. */
int plan_output(const char *name, const std::string &ext, const struct image *img,
		const struct image_write_options *o, output_plan *plan, struct error *err)
{
	OIIO::TypeDesc type;
	bool tiff = ext == "tif" || ext == "tiff", tga = ext == "tga";
	std::vector<std::string> items;

	if (!img || !img->data || img->width <= 0 || img->height <= 0 || img->channels <= 0)
		return error_set(err, ERR_INVALID, "cannot write '%s': empty image", name);
	enum pixel_type t;
	if (image_format_type(name, ext.c_str(), o->type, img->channels, &t, err) ||
	    output_type(name, ext, t, &type, err))
		return -1;

	OIIO::ImageSpec spec(img->width, img->height, img->channels, type);
	/* grey is "Y" (EXR would otherwise call two channels R, G and lose the alpha) */
	if (img->channels == 1) {
		spec.channelnames = { "Y" };
	} else if (img->channels == 2) {
		spec.channelnames = { "Y", "A" };
		spec.alpha_channel = 1;
	} else if (img->channels == 4) {
		spec.alpha_channel = 3;
	}
	spec.attribute("oiio:UnassociatedAlpha", 1);
	if (ext != "png" && !tga)
		spec.attribute("compression", "zip");	/* lossless, and the EXR default of oiiotool */
	if (o->colorspace && *o->colorspace)
		spec.attribute("oiio:ColorSpace", o->colorspace);
	for (int i = 0; i < o->nmeta; i++) {
		const char *key = o->meta[i].name, *value = o->meta[i].value;
		if (!key || !*key || !value)
			continue;
		if ((tiff && !tiff_stores(key)) || (tga && !tga_stores(key)))
			items.push_back(std::string(key) + "=" + value);
		else
			spec.attribute(key, value);
	}
	if (!items.empty()) {
		std::string description = spec.get_string_attribute("ImageDescription");
		for (const std::string &item : items) {
			size_t len = description.size() + (description.empty() ? 0 : 1) + item.size();
			if (tga && len > TGA_COMMENT_MAX)
				continue;	/* whole items only: a cut value would read back wrong */
			description += description.empty() ? "" : "\n";
			description += item;
		}
		spec.attribute("ImageDescription", description);
	}

	plan->pixels = img->data;
	if (o->dither && type == OIIO::TypeDesc::UINT8) {
		plan->dithered.assign(img->data, img->data + (size_t)img->width *
						 (size_t)img->height * (size_t)img->channels);
		ordered_dither_u8(plan->dithered.data(), img->width, img->height, img->channels);
		plan->pixels = plan->dithered.data();
	}
	if (type == OIIO::TypeDesc::UINT8) {
		size_t n = (size_t)img->width * (size_t)img->height * (size_t)img->channels;

		plan->bytes.resize(n);
		to_u8(plan->pixels, n, plan->bytes.data());
		plan->format = OIIO::TypeDesc::UINT8;
	}
	plan->spec = spec;
	return 0;
}

/*
 * Where a writer puts its bytes: into the caller's temporary ('into', a
 * file it claimed beside path and renames itself), or into a temporary
 * sibling of path made here and renamed over path by finish_output().
 */
struct target {
	char tmp[4096];
	bool own;
};

int open_target(const char *into, const char *path, target *t, struct error *err)
{
	t->own = !into;
	if (into) {
		if (snprintf(t->tmp, sizeof(t->tmp), "%s", into) >= (int)sizeof(t->tmp))
			return error_set(err, ERR_INVALID, "cannot write '%s': temporary path too long",
					 path);
		return 0;
	}
	return fs_temp_sibling(path, t->tmp, sizeof(t->tmp), err);
}

/*
 * OpenImageIO names the file it was writing, our temporary; the user only
 * knows path, so the message says path where the library said the temporary.
 */
std::string about_path(std::string msg, const target &t, const char *path)
{
	const std::string tmp = t.tmp;

	for (size_t at = msg.find(tmp); !tmp.empty() && at != std::string::npos;
	     at = msg.find(tmp, at + strlen(path)))
		msg.replace(at, tmp.size(), path);
	return msg;
}

/* A writer for path's format (its extension), to be opened on t.tmp. */
std::unique_ptr<OIIO::ImageOutput> create_output(const target &t, const char *path,
						 struct error *err)
{
	auto out = OIIO::ImageOutput::create(path);

	if (!out) {
		if (t.own)
			unlink(t.tmp);
		std::string msg = oiio_message(OIIO::geterror(), "no writer for this format");
		error_set(err, ERR_INTERNAL, "cannot write '%s': %s", path, msg.c_str());
	}
	return out;
}

/*
 * Closes the writer.  On failure (ok false or the close failing) removes
 * our own temporary and reports the writer's message; on success renames
 * our own temporary over path (the caller's it leaves to the caller).
 */
int finish_output(std::unique_ptr<OIIO::ImageOutput> out, bool ok, const target &t,
		  const char *path, struct error *err)
{
	ok = out->close() && ok;
	std::string msg = out->geterror();
	out.reset();
	if (!ok) {
		if (t.own)
			unlink(t.tmp);
		msg = about_path(oiio_message(msg, "write failed"), t, path);
		return error_set(err, ERR_IO, "cannot write '%s': %s", path, msg.c_str());
	}
	return t.own ? fs_commit(t.tmp, path, err) : 0;
}

int write_body(const char *into, const char *path, const struct image *img,
	       const struct image_write_options *opt, struct error *err)
{
	static const struct image_write_options defaults = {};
	const struct image_write_options *o = opt ? opt : &defaults;
	output_plan plan;
	target t;

	if (plan_output(path, extension_of(path), img, o, &plan, err) ||
	    open_target(into, path, &t, err))
		return -1;
	auto out = create_output(t, path, err);
	if (!out)
		return -1;
	bool ok = out->open(t.tmp, plan.spec) &&
		  out->write_image(plan.format, plan.data());
	return finish_output(std::move(out), ok, t, path, err);
}

/*
 * The PNG writer of OpenImageIO 2.4 takes an IOProxy (supports("ioproxy")),
 * so the bytes go into a vector and never touch the disk; "memory.png" only
 * picks the plugin by its extension.
 */
int encode_png_body(const struct image *img, const struct image_write_options *opt,
		    const char *name, unsigned char **buf, size_t *len, struct error *err)
{
	struct image_write_options o = {};
	output_plan plan;
	std::string msg;

	*buf = nullptr;
	*len = 0;
	if (opt)
		o = *opt;
	if (o.type == PIXEL_DEFAULT)
		o.type = PIXEL_U8;
	if (!name || !*name)
		name = "PNG image";
	if (plan_output(name, "png", img, &o, &plan, err))
		return -1;
	OIIO::Filesystem::IOVecOutput vec;
	auto out = OIIO::ImageOutput::create("memory.png", &vec);
	if (!out || !out->supports("ioproxy")) {
		msg = oiio_message(OIIO::geterror(), "the PNG writer cannot write to memory");
		return error_set(err, ERR_INTERNAL, "cannot encode '%s': %s", name, msg.c_str());
	}
	bool ok = out->open("memory.png", plan.spec) &&
		  out->write_image(plan.format, plan.data());
	ok = out->close() && ok;
	msg = out->geterror();
	out.reset();
	if (!ok || vec.buffer().empty()) {
		msg = oiio_message(msg, "write failed");
		return error_set(err, ERR_INTERNAL, "cannot encode '%s': %s", name, msg.c_str());
	}
	/* memory handed to C is C's (DESIGN.md 5) */
	unsigned char *copy = (unsigned char *)malloc(vec.buffer().size());
	if (!copy)
		return error_set(err, ERR_NOMEM, "cannot encode '%s': out of memory", name);
	memcpy(copy, vec.buffer().data(), vec.buffer().size());
	*buf = copy;
	*len = vec.buffer().size();
	return 0;
}

/* Layer and channel names that oiiotool, Nuke and Blender split at the '.'. */
bool layer_name_ok(const char *s)
{
	if (!s || !*s)
		return false;
	for (; *s; s++)
		if (!isalnum((unsigned char)*s) && *s != '_' && *s != '-')
			return false;
	return true;
}

const char *default_channels(int n)
{
	switch (n) {
	case 1: return "Y";
	case 2: return "YA";
	case 3: return "RGB";
	case 4: return "RGBA";
	default: return nullptr;
	}
}

/* Rows per write_scanlines() call: bounds the interleave buffer (64 rows of 2048 px x 18 ch = 9 MB). */
const int layer_rows = 64;

int write_layers_body(const char *into, const char *path, const struct image_layer *layers,
		      int nlayers, const struct image_write_options *opt, struct error *err)
{
	static const struct image_write_options defaults = {};
	const struct image_write_options *o = opt ? opt : &defaults;
	std::vector<std::string> names;
	std::vector<OIIO::TypeDesc> formats;
	std::vector<int> first;		/* first file channel of each layer */
	OIIO::TypeDesc file_type;
	int width, height, nch = 0;
	target t;

	if (extension_of(path) != "exr")
		return error_set(err, ERR_INVALID, "cannot write '%s': layers need an .exr file", path);
	if (output_type(path, "exr", o->type, &file_type, err))
		return -1;
	if (nlayers <= 0 || !layers)
		return error_set(err, ERR_INVALID, "cannot write '%s': no layers", path);
	width = layers[0].img ? layers[0].img->width : 0;
	height = layers[0].img ? layers[0].img->height : 0;
	for (int i = 0; i < nlayers; i++) {
		const struct image_layer *l = &layers[i];
		const struct image *img = l->img;
		const char *letters;
		OIIO::TypeDesc t = file_type;

		if (!layer_name_ok(l->name))
			return error_set(err, ERR_INVALID,
					 "cannot write '%s': layer name '%s' (letters, digits, '_' and '-')",
					 path, l->name ? l->name : "");
		if (!img || !img->data || img->width <= 0 || img->height <= 0)
			return error_set(err, ERR_INVALID, "cannot write '%s': layer '%s' is empty",
					 path, l->name);
		if (img->width != width || img->height != height)
			return error_set(err, ERR_INVALID,
					 "cannot write '%s': layer '%s' is %dx%d, layer '%s' %dx%d",
					 path, l->name, img->width, img->height, layers[0].name, width,
					 height);
		letters = l->channels ? l->channels : default_channels(img->channels);
		if (!letters || (int)strlen(letters) != img->channels)
			return error_set(err, ERR_INVALID,
					 "cannot write '%s': layer '%s' has %d channels, named '%s'",
					 path, l->name, img->channels, letters ? letters : "");
		if (l->type != PIXEL_DEFAULT && output_type(path, "exr", l->type, &t, err))
			return -1;
		first.push_back(nch);
		for (const char *c = letters; *c; c++) {
			std::string full = std::string(l->name) + "." + *c;
			if (!isalnum((unsigned char)*c))
				return error_set(err, ERR_INVALID,
						 "cannot write '%s': channel '%s' of layer '%s'",
						 path, full.c_str(), l->name);
			for (const std::string &seen : names)
				if (seen == full)
					return error_set(err, ERR_INVALID,
							 "cannot write '%s': two channels named '%s'",
							 path, full.c_str());
			names.push_back(full);
			formats.push_back(t);
			nch++;
		}
	}

	OIIO::ImageSpec spec(width, height, nch, file_type);
	spec.channelnames = names;
	spec.channelformats = formats;
	spec.attribute("compression", "zip");
	for (int i = 0; i < o->nmeta; i++)
		if (o->meta[i].name && *o->meta[i].name && o->meta[i].value)
			spec.attribute(o->meta[i].name, o->meta[i].value);

	if (open_target(into, path, &t, err))
		return -1;
	auto out = create_output(t, path, err);
	if (!out)
		return -1;
	bool ok = out->open(t.tmp, spec);
	std::vector<float> rows;
	for (int y0 = 0; ok && y0 < height; y0 += layer_rows) {
		int y1 = y0 + layer_rows < height ? y0 + layer_rows : height;
		rows.resize((size_t)(y1 - y0) * (size_t)width * (size_t)nch);
		for (int i = 0; i < nlayers; i++) {
			const struct image *img = layers[i].img;
			int c0 = first[(size_t)i], k = img->channels;
			for (int y = y0; y < y1; y++) {
				const float *src = image_at(img, 0, y);
				float *dst = rows.data() + (size_t)(y - y0) * (size_t)width * (size_t)nch;
				for (int x = 0; x < width; x++)
					for (int c = 0; c < k; c++)
						dst[(size_t)x * (size_t)nch + (size_t)(c0 + c)] =
							src[(size_t)x * (size_t)k + (size_t)c];
			}
		}
		ok = out->write_scanlines(y0, y1, 0, OIIO::TypeDesc::FLOAT, rows.data());
	}
	return finish_output(std::move(out), ok, t, path, err);
}

int read_layer_body(const char *path, const char *layer, struct image *img, char *letters,
		    size_t letters_size, struct error *err)
{
	struct image out = { 0, 0, 0, nullptr };
	std::vector<int> chans;
	std::string found, suffixes, prefix = std::string(layer ? layer : "") + ".";
	std::string msg;

	img->width = img->height = img->channels = 0;
	img->data = nullptr;
	auto in = open_input(path, IMAGE_DEFAULT_MAX_PIXELS, err);
	if (!in)
		return -1;
	const OIIO::ImageSpec spec = in->spec();
	for (int c = 0; c < spec.nchannels; c++) {
		const std::string &n = spec.channelnames[(size_t)c];
		size_t dot = n.rfind('.');
		std::string l = dot == std::string::npos ? "" : n.substr(0, dot);
		if (n.compare(0, prefix.size(), prefix) == 0 && n.size() > prefix.size() &&
		    n.find('.', prefix.size()) == std::string::npos) {
			chans.push_back(c);
			suffixes += n.substr(prefix.size());
		}
		if (!l.empty() && (" " + found + ",").find(" " + l + ",") == std::string::npos)
			found += (found.empty() ? "" : ", ") + l;
	}
	if (chans.empty())
		return error_set(err, ERR_NOTFOUND, "'%s' has no layer '%s' (layers: %s)", path,
				 layer ? layer : "", found.empty() ? "none" : found.c_str());
	if (letters && suffixes.size() >= letters_size)
		return error_set(err, ERR_INVALID, "'%s': layer '%s' has %zu channels", path, layer,
				 chans.size());
	if (image_alloc(&out, spec.width, spec.height, (int)chans.size(), err))
		return -1;
	const OIIO::stride_t xstride = (OIIO::stride_t)(sizeof(float) * chans.size());
	for (size_t k = 0; k < chans.size(); k++) {
		bool ok = in->read_image(0, 0, chans[k], chans[k] + 1, OIIO::TypeDesc::FLOAT,
					 out.data + k, xstride);
		msg = in->geterror();
		if (!ok || !msg.empty()) {
			image_release(&out);
			msg = oiio_message(msg, "read failed");
			return error_set(err, ERR_FORMAT, "cannot read '%s': %s", path, msg.c_str());
		}
	}
	in->close();
	if (letters)
		copy_string(letters, letters_size, suffixes);
	*img = out;
	return 0;
}

/* -- text ----------------------------------------------------------------- */

int check_font(struct error *err)
{
	struct stat st;

	if (stat(IMAGE_FONT_PATH, &st) != 0 || !S_ISREG(st.st_mode))
		return error_set(err, ERR_NOTFOUND,
				 "font '%s' is missing (install the Debian package %s)",
				 IMAGE_FONT_PATH, IMAGE_FONT_PACKAGE);
	return 0;
}

/*
 * OpenImageIO 2.4.7's Strutil::utf8_to_unicode(), which render_text uses,
 * keeps only the low 6 bits of a multi-byte character ("\xc2\xb0", the
 * degree sign, comes out as U+0030, and draws as "0"; measured here, and
 * OpenImageIO issue #3933).  When the library decodes the probe wrongly,
 * non-ASCII characters are spelled in ASCII before drawing, so a label
 * never shows a wrong glyph; a fixed library gets the UTF-8 untouched.
 */
bool utf8_decodes_right()
{
	static const bool ok = [] {
		std::vector<uint32_t> u;
		OIIO::Strutil::utf8_to_unicode("\xc2\xb0\xe2\x80\x93", u);
		return u.size() == 2 && u[0] == 0xB0 && u[1] == 0x2013;
	}();
	return ok;
}

/* One UTF-8 character at s (n bytes), as a code point; U+FFFD when malformed. */
uint32_t utf8_next(const unsigned char *s, int *n)
{
	int len = s[0] >= 0xF0 ? 4 : s[0] >= 0xE0 ? 3 : s[0] >= 0xC0 ? 2 : 1;
	uint32_t cp = len == 1 ? s[0] : s[0] & (0x7F >> len);

	for (int i = 1; i < len; i++) {
		if ((s[i] & 0xC0) != 0x80) {
			*n = i;
			return 0xFFFD;
		}
		cp = cp << 6 | (s[i] & 0x3F);
	}
	*n = len;
	return len == 1 && s[0] >= 0x80 ? 0xFFFD : cp;
}

std::string drawable_text(const char *text)
{
	static const struct {
		uint32_t cp;
		const char *ascii;
	} spelled[] = {
		{ 0x00B0, " deg" }, { 0x00B7, "|" }, { 0x00D7, "x" }, { 0x00B1, "+/-" },
		{ 0x00B5, "u" }, { 0x03BC, "u" }, { 0x2013, "-" }, { 0x2014, "-" },
		{ 0x2212, "-" }, { 0x2192, "->" }, { 0x2026, "..." },
	};
	const unsigned char *s = (const unsigned char *)text;
	std::string out;

	if (utf8_decodes_right())
		return text;
	while (*s) {
		int n;
		uint32_t cp = utf8_next(s, &n);
		const char *ascii = "?";

		if (cp < 0x80) {
			out += (char)cp;
		} else {
			for (const auto &e : spelled)
				if (e.cp == cp)
					ascii = e.ascii;
			out += ascii;
		}
		s += n;
	}
	return out;
}

/*
 * The label's box around the pen origin: x from 0 to the text's right
 * edge, y from the top of "Hg" (or the text, if taller) to the bottom of
 * either; OpenImageIO's ROI has y running down from the baseline.
 */
struct label_box {
	int width, height;	/* with the padding */
	int pad;
	int ascent;		/* baseline below the box's top edge, minus pad */
};

int measure_label(const std::string &text, int size_px, label_box *box, struct error *err)
{
	if (check_font(err))
		return -1;
	if (size_px < 4 || size_px > 1024)
		return error_set(err, ERR_INVALID, "cannot draw '%s': font size %d px (4 to 1024)",
				 text.c_str(), size_px);
	OIIO::ROI ref = OIIO::ImageBufAlgo::text_size("Hg", size_px, IMAGE_FONT_PATH);
	OIIO::ROI r = text.empty() ? ref : OIIO::ImageBufAlgo::text_size(text, size_px, IMAGE_FONT_PATH);
	if (!ref.defined() || !r.defined())
		return error_set(err, ERR_INTERNAL, "cannot measure '%s' in font '%s': %s",
				 text.c_str(), IMAGE_FONT_PATH,
				 oiio_message(OIIO::geterror(), "no text rendering").c_str());
	int top = std::min(ref.ybegin, r.ybegin), bottom = std::max(ref.yend, r.yend);
	/* a quarter em of padding: the box reads as a box, not a smudge */
	box->pad = std::max(2, size_px / 4);
	box->ascent = -top;
	box->width = (text.empty() ? 0 : std::max(r.xend, 0)) + 2 * box->pad;
	box->height = bottom - top + 2 * box->pad;
	return 0;
}

int text_size_body(const char *text, int size_px, int *width, int *height, struct error *err)
{
	label_box box;

	if (measure_label(drawable_text(text ? text : ""), size_px, &box, err))
		return -1;
	*width = box.width;
	*height = box.height;
	return 0;
}

int draw_text_body(struct image *img, int x, int y, const char *text, int size_px,
		   const float rgb[3], struct error *err)
{
	label_box box;
	int nch = img ? img->channels : 0;
	int colour = nch == 2 || nch == 4 ? nch - 1 : nch;
	/* Rec. 709 luma weights (ITU-R BT.709-6 item 3.2), for grey images and the box choice */
	float luma = 0.2126f * rgb[0] + 0.7152f * rgb[1] + 0.0722f * rgb[2];
	float box_value = luma >= 0.5f ? 0.0f : 1.0f;
	const float box_opacity = 0.75f;
	float ink[4];

	if (!img || !img->data || img->width <= 0 || img->height <= 0 || nch < 1 || nch > 4)
		return error_set(err, ERR_INVALID, "cannot draw '%s': not a 1 to 4 channel image",
				 text ? text : "");
	const std::string drawn = drawable_text(text ? text : "");
	if (measure_label(drawn, size_px, &box, err))
		return -1;

	int x0 = std::max(x, 0), y0 = std::max(y, 0);
	int x1 = std::min(x + box.width, img->width), y1 = std::min(y + box.height, img->height);
	for (int j = y0; j < y1; j++) {
		for (int i = x0; i < x1; i++) {
			float *p = image_at(img, i, j);
			for (int c = 0; c < colour; c++)
				p[c] += (box_value - p[c]) * box_opacity;
			if (colour < nch)
				p[colour] = 1.0f;
		}
	}
	if (drawn.empty())
		return 0;

	for (int c = 0; c < colour; c++)
		ink[c] = colour >= 3 ? rgb[c] : luma;
	if (colour < nch)
		ink[colour] = 1.0f;
	OIIO::ImageSpec spec(img->width, img->height, nch, OIIO::TypeDesc::FLOAT);
	OIIO::ImageBuf buf(spec, img->data);	/* wraps the C pixels: the text lands in place */
	/* one thread: a label is small, and the result must not depend on scheduling */
	if (!OIIO::ImageBufAlgo::render_text(buf, x + box.pad, y + box.pad + box.ascent, drawn,
					     size_px, IMAGE_FONT_PATH, OIIO::cspan<float>(ink, nch),
					     OIIO::ImageBufAlgo::TextAlignX::Left,
					     OIIO::ImageBufAlgo::TextAlignY::Baseline, 0, {}, 1))
		return error_set(err, ERR_INTERNAL, "cannot draw '%s' in font '%s': %s", drawn.c_str(),
				 IMAGE_FONT_PATH,
				 oiio_message(buf.geterror(), "render_text failed").c_str());
	return 0;
}

int read_meta_body(const char *path, const char *name, char *out, size_t outsize,
		   struct error *err)
{
	auto in = open_input(path, 0, err);

	if (!in)
		return -1;
	const OIIO::ImageSpec &spec = in->spec();
	const OIIO::ParamValue *p = spec.find_attribute(name, OIIO::TypeDesc::STRING);
	if (p) {
		copy_string(out, outsize, p->get_string());
		return 0;
	}
	/* names TIFF and TGA have no tag for were written as "name=value" description lines */
	std::string desc = spec.get_string_attribute("ImageDescription");
	if (!strcmp(in->format_name(), "targa")) {
		/* the newlines OpenImageIO joined the comment lines with are not ours */
		std::string joined;
		for (size_t i = 0; i < desc.size(); i++)
			if (!(desc[i] == '\n' && i % (TGA_COMMENT_LINE + 1) == TGA_COMMENT_LINE))
				joined += desc[i];
		desc = joined;
	}
	std::string key = std::string(name) + "=";
	size_t pos = 0;
	while (pos < desc.size()) {
		size_t end = desc.find('\n', pos);
		if (end == std::string::npos)
			end = desc.size();
		if (desc.compare(pos, key.size(), key) == 0) {
			copy_string(out, outsize, desc.substr(pos + key.size(), end - pos - key.size()));
			return 0;
		}
		pos = end + 1;
	}
	return error_set(err, ERR_NOTFOUND, "'%s' has no metadata '%s'", path, name);
}

int resize_body(const struct image *src, int width, int height, const char *filter,
		struct image *dst, struct error *err)
{
	std::memset(dst, 0, sizeof(*dst));
	if (!src || !src->data || src->width <= 0 || src->height <= 0 || width <= 0 || height <= 0)
		return error_set(err, ERR_INVALID, "cannot resize a %dx%d image to %dx%d",
				 src ? src->width : 0, src ? src->height : 0, width, height);
	bool nearest = !std::strcmp(filter, "nearest");
	if (!nearest) {
		OIIO::FilterDesc fd;
		bool known = false;
		for (int i = 0, n = OIIO::Filter2D::num_filters(); i < n && !known; i++) {
			OIIO::Filter2D::get_filterdesc(i, &fd);
			known = !std::strcmp(fd.name, filter);
		}
		if (!known)
			return error_set(err, ERR_INVALID, "unknown resize filter '%s'", filter);
	}
	OIIO::ImageSpec in_spec(src->width, src->height, src->channels, OIIO::TypeDesc::FLOAT);
	OIIO::ImageBuf in(in_spec, src->data);
	OIIO::ROI roi(0, width, 0, height, 0, 1, 0, src->channels);
	OIIO::ImageBuf out = nearest ? OIIO::ImageBufAlgo::resample(in, false, roi)
				     : OIIO::ImageBufAlgo::resize(in, filter, 0.0f, roi);
	if (out.has_error())
		return error_set(err, ERR_INTERNAL, "cannot resize %dx%d to %dx%d: %s", src->width,
				 src->height, width, height,
				 oiio_message(out.geterror(), "resize failed").c_str());
	if (image_alloc(dst, width, height, src->channels, err))
		return -1;
	if (!out.get_pixels(roi, OIIO::TypeDesc::FLOAT, dst->data)) {
		image_release(dst);
		return error_set(err, ERR_INTERNAL, "cannot resize %dx%d to %dx%d: %s", src->width,
				 src->height, width, height,
				 oiio_message(out.geterror(), "no pixels").c_str());
	}
	return 0;
}

} // namespace

extern "C" {

int image_read_info(const char *path, const struct image_read_options *opt,
		    struct image_info *info, struct error *err) noexcept
{
	return shim_guard(err, path, [&] { return read_info_body(path, opt, info, err); });
}

int image_read(const char *path, const struct image_read_options *opt,
	       struct image *img, struct image_info *info, struct error *err) noexcept
{
	return shim_guard(err, path, [&] { return read_body(path, opt, img, nullptr, info, err); });
}

int image_read_8bit(const char *path, const struct image_read_options *opt, struct image_u8 *img8,
		    struct image *img, struct image_info *info, struct error *err) noexcept
{
	return shim_guard(err, path, [&] { return read_body(path, opt, img, img8, info, err); });
}



int image_write(const char *path, const struct image *img,
		const struct image_write_options *opt, struct error *err) noexcept
{
	return shim_guard(err, path, [&] { return write_body(nullptr, path, img, opt, err); });
}

int image_write_into(const char *tmp, const char *path, const struct image *img,
		     const struct image_write_options *opt, struct error *err) noexcept
{
	return shim_guard(err, path, [&] { return write_body(tmp, path, img, opt, err); });
}

int image_write_layers(const char *path, const struct image_layer *layers, int nlayers,
		       const struct image_write_options *opt, struct error *err) noexcept
{
	return shim_guard(err, path, [&] {
		return write_layers_body(nullptr, path, layers, nlayers, opt, err);
	});
}

int image_write_layers_into(const char *tmp, const char *path, const struct image_layer *layers,
			    int nlayers, const struct image_write_options *opt,
			    struct error *err) noexcept
{
	return shim_guard(err, path, [&] {
		return write_layers_body(tmp, path, layers, nlayers, opt, err);
	});
}

int image_read_layer(const char *path, const char *layer, struct image *img, char *letters,
		     size_t letters_size, struct error *err) noexcept
{
	return shim_guard(err, path, [&] {
		return read_layer_body(path, layer, img, letters, letters_size, err);
	});
}

int image_encode_png(const struct image *img, const struct image_write_options *opt,
		     const char *name, unsigned char **buf, size_t *len, struct error *err) noexcept
{
	return shim_guard(err, name ? name : "PNG image", [&] {
		return encode_png_body(img, opt, name, buf, len, err);
	});
}

int image_text_size(const char *text, int size_px, int *width, int *height,
		    struct error *err) noexcept
{
	return shim_guard(err, "text", [&] { return text_size_body(text, size_px, width, height, err); });
}

int image_draw_text(struct image *img, int x, int y, const char *text, int size_px,
		    const float rgb[3], struct error *err) noexcept
{
	return shim_guard(err, "text", [&] {
		return draw_text_body(img, x, y, text, size_px, rgb, err);
	});
}

int image_read_meta(const char *path, const char *name, char *out, size_t outsize,
		    struct error *err) noexcept
{
	return shim_guard(err, path, [&] { return read_meta_body(path, name, out, outsize, err); });
}

int image_resize(const struct image *src, int width, int height, const char *filter,
		 struct image *dst, struct error *err) noexcept
{
	return shim_guard(err, "resize", [&] { return resize_body(src, width, height, filter, dst, err); });
}

const char *image_io_version(void) noexcept
{
	return "OpenImageIO " LT_STR(OIIO_VERSION_MAJOR) "." LT_STR(OIIO_VERSION_MINOR) "."
	       LT_STR(OIIO_VERSION_PATCH);
}

} // extern "C"

/* The module's one entry (image_io_plugin.h): every function above, by address. */
extern "C" __attribute__((visibility("default"))) const struct image_io_table *lightable_image_io_table(void)
{
	static const struct image_io_table table = {
		sizeof(struct image_io_table),
		image_read_info, image_read, image_read_8bit, image_write, image_write_into,
		image_write_layers, image_write_layers_into, image_read_layer, image_encode_png,
		image_text_size, image_draw_text, image_read_meta, image_resize, image_io_version,
	};
	return &table;
}
