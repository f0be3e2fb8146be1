/*
 * image_io.h - image files through OpenImageIO (io/image_oiio.cpp), PNG
 * read through libpng (io/image_png.c), PNG, EXR and TGA written in C
 * (io/image_native.h).
 *
 * Reads any format OpenImageIO reads into struct image (values as stored,
 * integers normalised to 0..1, row 0 = top) and tells the file's colour
 * space; writes PNG (8/16-bit), TIFF (16-bit/float), TGA (8-bit) and EXR (half/float),
 * chosen by extension, with metadata, multi-layer EXR (image_write_layers)
 * and PNG into memory (image_encode_png); draws text labels into an image
 * (image_draw_text).  Writes are atomic: a temporary file beside the
 * target, then rename(2); a failed write leaves the target as it was.
 * Every entry point turns every OpenImageIO error and C++ exception into
 * struct error naming the file.
 */
#ifndef LT_IMAGE_IO_H
#define LT_IMAGE_IO_H

#include "../core/image.h"

#ifdef __cplusplus
extern "C" {
#endif

struct image_info {
	int width, height, channels;
	int alpha_channel;		/* channel index of alpha, or -1 */
	enum pixel_type file_type;	/* storage type in the file (U8, U16, HALF, FLOAT) */
	int bits_per_sample;		/* 8, 16, 32 ... as the file says */
	char format[32];		/* OpenImageIO format name: "png", "openexr", ... */
	char colorspace[64];		/* colour space the file declares or OIIO infers; "" if unknown */
	int colorspace_tagged;		/* 1 when the file carries an explicit tag (sRGB chunk, EXR chromaticities/colorspace attr, ...) */
	int has_nonfinite;		/* set by image_read for float files holding NaN or Inf */
};

struct image_read_options {
	long long max_pixels;		/* refuse width*height above this before allocating; 0 = IMAGE_DEFAULT_MAX_PIXELS */
	int first_channels;		/* read at most this many channels; 0 = all */
};
#define IMAGE_DEFAULT_MAX_PIXELS (16384LL * 16384LL)

/* Header only: no pixels are read.  Applies max_pixels when opt is given. */
int image_read_info(const char *path, const struct image_read_options *opt,
		    struct image_info *info, struct error *err) LT_NOEXCEPT;
/*
 * Reads the whole first subimage into img (overwritten, not freed: pass a
 * fresh or released image; zeroed on failure).  opt and info may be NULL.
 */
int image_read(const char *path, const struct image_read_options *opt,
	       struct image *img, struct image_info *info, struct error *err) LT_NOEXCEPT;

/* An 8-bit file's samples as stored: interleaved bytes, row 0 on top. */
struct image_u8 {
	int width, height, channels;
	unsigned char *data;
};

/*
 * The same read, without OpenImageIO's conversion to float for a file
 * of 8-bit unsigned samples: those land in img8 as stored (img stays
 * empty); any other file is read into img as image_read() reads it.  Both
 * are overwritten (pass fresh or released ones) and empty on failure.
 */
int image_read_8bit(const char *path, const struct image_read_options *opt, struct image_u8 *img8,
		    struct image *img, struct image_info *info, struct error *err) LT_NOEXCEPT;
void image_u8_release(struct image_u8 *img) LT_NOEXCEPT;	/* NULL-safe, idempotent */
/*
 * The reads above take a PNG file through libpng directly (io/image_png.h),
 * every other file through OpenImageIO.  These two always take
 * OpenImageIO, whatever the file: for the benchmark's decode baseline and
 * the test that compares both readers.
 */
int image_read_8bit_oiio(const char *path, const struct image_read_options *opt, struct image_u8 *img8,
			 struct image *img, struct image_info *info, struct error *err) LT_NOEXCEPT;
int image_read_info_oiio(const char *path, const struct image_read_options *opt, struct image_info *info,
			 struct error *err) LT_NOEXCEPT;

struct image_meta {
	const char *name;	/* e.g. "lightable:samples" or "ImageDescription" */
	const char *value;
};

struct image_write_options {
	enum pixel_type type;		/* PIXEL_DEFAULT: .png U16, .tif U16, .exr HALF, .tga U8 */
	const char *colorspace;		/* written as oiio:ColorSpace; NULL = none */
	const struct image_meta *meta;
	int nmeta;
	int dither;			/* for U8: ordered dither before rounding to the nearest code */
};

/* Writes atomically; refuses unknown extensions and types the format can't hold. */
int image_write(const char *path, const struct image *img,
		const struct image_write_options *opt, struct error *err) LT_NOEXCEPT;
/*
 * For a command with several outputs that claims them all first
 * (fs_temp_sibling) and renames them together at the end: writes into
 * tmp, the caller's temporary for path, in path's format (its extension),
 * and leaves the rename (fs_commit) and, on failure, the removal of tmp to
 * the caller.  Every error names path, never tmp.
 */
int image_write_into(const char *tmp, const char *path, const struct image *img,
		     const struct image_write_options *opt, struct error *err) LT_NOEXCEPT;

/*
 * One layer of a multi-layer EXR: its channels are stored as
 * "<name>.<letter>" ("N.X", "albedo.R", "ao.Y"), the naming OpenEXR's
 * multi-view/layer convention, oiiotool, Nuke and Blender read as layers.
 */
struct image_layer {
	const char *name;		/* "N", "albedo", "ao": letters, digits, '_' and '-' */
	const char *channels;		/* one letter per channel of img ("XYZ", "RGB", "Y");
					   NULL = by count: Y, YA, RGB, RGBA */
	const struct image *img;	/* every layer the same width and height */
	enum pixel_type type;		/* HALF or FLOAT; PIXEL_DEFAULT = opt->type (default HALF) */
};

/*
 * Writes nlayers layers as one single-part OpenEXR (zip compressed,
 * channels in layer order), atomically.  path must end in .exr; opt may be
 * NULL (half) and its meta items are written as string attributes.  A
 * layer name or channel list that would make two channels share a name is
 * refused.  P (positions far from the origin) wants PIXEL_FLOAT: half keeps
 * 11 significant bits.
 */
int image_write_layers(const char *path, const struct image_layer *layers, int nlayers,
		       const struct image_write_options *opt, struct error *err) LT_NOEXCEPT;
/* The same into the caller's temporary tmp for path (as image_write_into). */
int image_write_layers_into(const char *tmp, const char *path, const struct image_layer *layers,
			    int nlayers, const struct image_write_options *opt,
			    struct error *err) LT_NOEXCEPT;

/*
 * The writes above take .png, .exr and .tga to io/image_native.h (libpng,
 * OpenEXRCore, our TGA writer: no OpenImageIO module), .tif to
 * OpenImageIO; image_write_native() says which (1: native).  These two
 * always take OpenImageIO, whatever the format: for the test that
 * compares both writers.
 */
int image_write_native(const char *path) LT_NOEXCEPT;
int image_write_oiio(const char *path, const struct image *img, const struct image_write_options *opt,
		     struct error *err) LT_NOEXCEPT;
int image_write_layers_oiio(const char *path, const struct image_layer *layers, int nlayers,
			    const struct image_write_options *opt, struct error *err) LT_NOEXCEPT;

/*
 * Reads the channels "<layer>.*" of a file's first subimage into img, in
 * the order OpenImageIO lists them (per layer R G B A, then X Y Z, then
 * the rest; so not always the order they were written in) and, when
 * letters is given, their suffixes ("XYZ", NUL-terminated).  ERR_NOTFOUND,
 * listing the file's layers, when there is no such layer.
 */
int image_read_layer(const char *path, const char *layer, struct image *img, char *letters,
		     size_t letters_size, struct error *err) LT_NOEXCEPT;

/*
 * Encodes img as a PNG in memory (OpenImageIO's PNG writer through an
 * IOVecOutput proxy: no temporary file).  opt may be NULL: 8-bit, no
 * colour chunk; opt->type U8 or U16, dither and colorspace as for
 * image_write.  name is what an error message calls the image (the
 * caller's output, e.g. "frame 3 of 'sweep.html'"; NULL: "PNG image").
 * On success *buf is malloc()ed (free() it) and *len its size; on failure
 * *buf is NULL.
 */
int image_encode_png(const struct image *img, const struct image_write_options *opt,
		     const char *name, unsigned char **buf, size_t *len,
		     struct error *err) LT_NOEXCEPT;

/*
 * Text labels, drawn with OpenImageIO's render_text (FreeType) in DejaVu
 * Sans from the Debian package fonts-dejavu-core (IMAGE_FONT_PATH).  A
 * label is its text on a box 75% of the way to black (or to white, for
 * dark text), so it reads on any background; (x, y) is the box's top-left
 * corner, size_px the font's nominal height (its em) in pixels.  The box
 * is as high as "Hg" at that size whatever the text, so labels of one
 * size line up.  OpenImageIO 2.4.7 decodes multi-byte UTF-8 wrongly for
 * render_text (issue #3933): with such a library non-ASCII characters are
 * spelled in ASCII ("30\u00b0" draws as "30 deg", "\u00b7" as "|", others
 * as "?") rather than drawn as wrong glyphs.
 */
#define IMAGE_FONT_PATH "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"
#define IMAGE_FONT_PACKAGE "fonts-dejavu-core"

/* Size in pixels of the box image_draw_text() would draw (text in UTF-8). */
int image_text_size(const char *text, int size_px, int *width, int *height,
		    struct error *err) LT_NOEXCEPT;
/*
 * Draws the label into img (1 to 4 channels; rgb is display-referred, a
 * 2nd/4th channel, alpha, becomes opaque under the box); clipped at the
 * image's edges.  Fails when the font is missing (naming the package).
 */
int image_draw_text(struct image *img, int x, int y, const char *text, int size_px,
		    const float rgb[3], struct error *err) LT_NOEXCEPT;

/*
 * Reads one string metadata item (as written by image_write's meta) into
 * out.  ERR_NOTFOUND when the file has no such item.
 */
int image_read_meta(const char *path, const char *name, char *out, size_t outsize,
		    struct error *err) LT_NOEXCEPT;

/*
 * Resizes src to width x height with OpenImageIO's ImageBufAlgo::resize and
 * the named filter at its default width ("triangle", "catmull-rom",
 * "mitchell", "lanczos3", "blackman-harris", ... as oiiotool --resize
 * names them), or "nearest": pixel replication (ImageBufAlgo::resample
 * without interpolation).  Values as they are: no colour conversion.  dst
 * is overwritten (pass a fresh or released image); ERR_INVALID for an
 * unknown filter or an empty size.
 */
int image_resize(const struct image *src, int width, int height, const char *filter,
		 struct image *dst, struct error *err) LT_NOEXCEPT;

/* "OpenImageIO 2.4.7" for --version: the version built against. */
const char *image_io_version(void) LT_NOEXCEPT;

/*
 * The OpenImageIO module (image_io_plugin.h) is loaded by the first call
 * that reads or writes an image.  image_io_load() loads it now (0, or -1
 * with why); image_io_preload() starts loading it on another thread, so
 * that a command which will read images can do other work meanwhile.
 */
int image_io_load(struct error *err) LT_NOEXCEPT;
void image_io_preload(void) LT_NOEXCEPT;
/* 1 while a preload is still loading: the process should then leave with _exit(). */
int image_io_loading(void) LT_NOEXCEPT;

#ifdef __cplusplus
}
#endif
#endif
