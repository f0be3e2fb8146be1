/*
 * image_exr.c - OpenEXR output through OpenEXRCore 3.1 (contract: image_exr.h).
 *
 * Invariant: the file holds what io/image_oiio.cpp's OpenImageIO 2.4.7
 * path writes for the same call, measured on its files with
 * exr_print_context_info(): one scanline part, zip compression (16 rows a
 * chunk), data and display windows (0, 0) - (w - 1, h - 1), pixel aspect 1,
 * screen window (0, 0) and 1, increasing lines, channels "perceptually
 * logarithmic" (OpenEXR's Channel default, pLinear false), each meta item
 * a string attribute, and capDate, the time of writing, when no DateTime
 * is given.  OpenImageIO renames three items to OpenEXR's standard
 * attributes (ImageDescription -> comments, DateTime -> capDate,
 * Copyright -> owner), skips names prefixed by another format ("png:"),
 * and does not store oiio:ColorSpace (EXR is linear by definition); so do
 * we.  OpenEXR keeps its channel list sorted by name whatever order the
 * channels are added in (exr_add_channel), so the file is the same.
 *
 * Pixels go to the encoder straight from the caller's interleaved floats
 * (per-channel pointers with pixel and line strides); OpenEXRCore converts
 * float to half itself (round to nearest even, Inf and NaN kept; the same
 * halves as OpenImageIO's Imath, test_image_write_native).  Chunks are
 * compressed in parallel and written in order (write_file): the same
 * bytes for any thread count.
 * OpenEXRCore's messages go to our handler, never to stderr.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include <OpenEXR/openexr.h>
#include "io/image_exr.h"

/* The library's last message for this write: what error_set() reports. */
struct exr_sink {
	char message[300];
};

static void on_exr_error(exr_const_context_t ctxt, exr_result_t code, const char *msg)
{
	struct exr_sink *s = NULL;

	if (exr_get_user_data(ctxt, (void **)&s) != EXR_ERR_SUCCESS || !s)
		return;
	#pragma omp critical(lt_exr_message)	/* chunks are compressed in parallel (write_file) */
	snprintf(s->message, sizeof(s->message), "%s", msg ? msg : exr_get_default_error_message(code));
}

static const char *default_channels(int n)
{
	switch (n) {
	case 1: return "Y";
	case 2: return "YA";
	case 3: return "RGB";
	case 4: return "RGBA";
	default: return NULL;
	}
}

/* Layer names oiiotool, Nuke and Blender split at the '.' (as image_oiio.cpp's layer_name_ok). */
static int layer_name_ok(const char *s)
{
	if (!s || !*s)
		return 0;
	for (; *s; s++)
		if (!(*s >= 'a' && *s <= 'z') && !(*s >= 'A' && *s <= 'Z') && !(*s >= '0' && *s <= '9') &&
		    *s != '_' && *s != '-')
			return 0;
	return 1;
}

static int is_alnum(char c)
{
	return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
}

/* One file channel: its name and where its floats are. */
struct exr_channel {
	char name[80];
	const struct image *img;
	int c;			/* channel of img */
	exr_pixel_type_t type;
};

static exr_pixel_type_t exr_type(enum pixel_type t)
{
	return t == PIXEL_FLOAT ? EXR_PIXEL_FLOAT : EXR_PIXEL_HALF;
}

/*
 * The file's channels in the caller's order, with image_oiio.cpp's
 * checks and messages for layers.  Returns the count, or -1.
 */
static int plan_channels(const char *path, const struct image_layer *layers, int nlayers,
			 enum pixel_type file_type, struct exr_channel **out, struct error *err)
{
	struct exr_channel *ch = NULL;
	int i, n = 0, total = 0, width, height;

	if (nlayers <= 0 || !layers)
		return error_set(err, ERR_INVALID, "cannot write '%s': no layers", path);
	width = layers[0].img ? layers[0].img->width : 0;
	height = layers[0].img ? layers[0].img->height : 0;
	for (i = 0; i < nlayers; i++)
		total += layers[i].img && layers[i].img->channels > 0 ? layers[i].img->channels : 0;
	ch = calloc(total > 0 ? (size_t)total : 1, sizeof(*ch));
	if (!ch)
		return error_set(err, ERR_NOMEM, "cannot write '%s': out of memory", path);
	for (i = 0; i < nlayers; i++) {
		const struct image_layer *l = &layers[i];
		const struct image *img = l->img;
		const char *letters;
		enum pixel_type t = file_type;
		int k, j;

		if (!l->name) {	/* the one image of image_write() */
			if (!img || !img->data || img->width <= 0 || img->height <= 0 || img->channels <= 0) {
				free(ch);
				return error_set(err, ERR_INVALID, "cannot write '%s': empty image", path);
			}
			for (k = 0; k < img->channels; k++) {
				if (img->channels <= 4)
					snprintf(ch[n].name, sizeof(ch[n].name), "%c",
						 default_channels(img->channels)[k]);
				else if (k < 4)
					snprintf(ch[n].name, sizeof(ch[n].name), "%c", "RGBA"[k]);
				else	/* OpenImageIO's ImageSpec::default_channel_names() */
					snprintf(ch[n].name, sizeof(ch[n].name), "channel%d", k);
				ch[n].img = img;
				ch[n].c = k;
				ch[n].type = exr_type(t);
				n++;
			}
			continue;
		}
		if (!layer_name_ok(l->name) || strlen(l->name) > 60) {
			free(ch);
			return error_set(err, ERR_INVALID,
					 "cannot write '%s': layer name '%s' (letters, digits, '_' and '-')",
					 path, l->name);
		}
		if (!img || !img->data || img->width <= 0 || img->height <= 0) {
			free(ch);
			return error_set(err, ERR_INVALID, "cannot write '%s': layer '%s' is empty", path, l->name);
		}
		if (img->width != width || img->height != height) {
			free(ch);
			return error_set(err, ERR_INVALID, "cannot write '%s': layer '%s' is %dx%d, layer '%s' %dx%d",
					 path, l->name, img->width, img->height, layers[0].name, width, height);
		}
		letters = l->channels ? l->channels : default_channels(img->channels);
		if (!letters || (int)strlen(letters) != img->channels) {
			free(ch);
			return error_set(err, ERR_INVALID, "cannot write '%s': layer '%s' has %d channels, named '%s'",
					 path, l->name, img->channels, letters ? letters : "");
		}
		if (l->type != PIXEL_DEFAULT) {
			if (l->type != PIXEL_HALF && l->type != PIXEL_FLOAT) {
				free(ch);
				return error_set(err, ERR_INVALID, "cannot write '%s': .exr cannot hold %s pixels",
						 path, pixel_type_name(l->type));
			}
			t = l->type;
		}
		for (k = 0; letters[k]; k++) {
			snprintf(ch[n].name, sizeof(ch[n].name), "%s.%c", l->name, letters[k]);
			if (!is_alnum(letters[k])) {
				error_set(err, ERR_INVALID, "cannot write '%s': channel '%s' of layer '%s'", path,
					  ch[n].name, l->name);
				free(ch);
				return -1;
			}
			for (j = 0; j < n; j++) {
				if (!strcmp(ch[j].name, ch[n].name)) {
					error_set(err, ERR_INVALID, "cannot write '%s': two channels named '%s'",
						  path, ch[n].name);
					free(ch);
					return -1;
				}
			}
			ch[n].img = img;
			ch[n].c = k;
			ch[n].type = exr_type(t);
			n++;
		}
	}
	*out = ch;
	return n;
}

/* OpenImageIO's names for OpenEXR's standard attributes (its exroutput.cpp's table, measured). */
static const char *exr_attribute_name(const char *name)
{
	if (!strcmp(name, "ImageDescription"))
		return "comments";
	if (!strcmp(name, "DateTime"))
		return "capDate";
	if (!strcmp(name, "Copyright"))
		return "owner";
	return name;
}

/* Names OpenImageIO leaves out of an EXR: its own colour space, and other formats' hints. */
static int exr_skips(const char *name)
{
	static const char *const prefixes[] = { "png:", "tiff:", "jpeg:", "targa:", "oiio:" };
	size_t i;

	for (i = 0; i < sizeof(prefixes) / sizeof(prefixes[0]); i++)
		if (!strncmp(name, prefixes[i], strlen(prefixes[i])))
			return 1;
	return 0;
}

static int set_attributes(exr_context_t ctx, const struct image_write_options *o)
{
	int i, dated = 0;
	exr_result_t rc = EXR_ERR_SUCCESS;

	for (i = 0; o && i < o->nmeta && rc == EXR_ERR_SUCCESS; i++) {
		const char *key = o->meta[i].name, *value = o->meta[i].value;

		if (!key || !*key || !value || exr_skips(key))
			continue;
		dated |= !strcmp(key, "DateTime");
		rc = exr_attr_set_string(ctx, 0, exr_attribute_name(key), value);
	}
	if (rc == EXR_ERR_SUCCESS && !dated) {
		/* OpenImageIO stamps the time of writing, in TIFF's DateTime format */
		char now[32];
		time_t t = time(NULL);
		struct tm tm;

		if (localtime_r(&t, &tm) && strftime(now, sizeof(now), "%Y:%m:%d %H:%M:%S", &tm))
			rc = exr_attr_set_string(ctx, 0, "capDate", now);
	}
	return rc == EXR_ERR_SUCCESS ? 0 : -1;
}

/*
 * Packs and compresses one chunk in its own pipeline enc (initialised on
 * first use, *started), without writing it: the caller writes the chunks
 * in order.  The pipeline lists the file's channels (sorted by name): each
 * is found in ch by its name.
 */
static exr_result_t encode_chunk(exr_const_context_t ctx, int part, const exr_chunk_info_t *cinfo,
				 const struct exr_channel *ch, int nch, int width, exr_encode_pipeline_t *enc,
				 int *started)
{
	exr_result_t rc = *started ? exr_encoding_update(ctx, part, cinfo, enc)
				   : exr_encoding_initialize(ctx, part, cinfo, enc);
	int k, j;

	if (rc != EXR_ERR_SUCCESS)
		return rc;
	for (k = 0; k < enc->channel_count; k++) {
		exr_coding_channel_info_t *c = &enc->channels[k];
		const struct exr_channel *src = NULL;

		for (j = 0; j < nch && !src; j++)
			if (!strcmp(ch[j].name, c->channel_name))
				src = &ch[j];
		if (!src)
			return EXR_ERR_INVALID_ARGUMENT;
		c->user_bytes_per_element = 4;
		c->user_data_type = EXR_PIXEL_FLOAT;
		c->user_pixel_stride = 4 * src->img->channels;
		c->user_line_stride = 4 * src->img->channels * width;
		c->encode_from_ptr = (const uint8_t *)(src->img->data + (size_t)cinfo->start_y * (size_t)width *
						       (size_t)src->img->channels + (size_t)src->c);
	}
	if (!*started) {
		rc = exr_encoding_choose_default_routines(ctx, part, enc);
		/* no ordering wait and no write inside the run: image_exr_write writes in order */
		enc->yield_until_ready_fn = NULL;
		enc->write_fn = NULL;
		*started = 1;
	}
	return rc == EXR_ERR_SUCCESS ? exr_encoding_run(ctx, part, enc) : rc;
}

/*
 * Chunks compressed at once, in parallel, then written in order: zlib is
 * most of an EXR write (a 512^2 float map: 0.04 s on one core), and each
 * chunk is compressed alone, so the file is the same for any thread count.
 * 64 chunks of 16 rows bound the buffers to 1024 rows' worth.
 */
enum { EXR_BATCH = 64 };

/* Header, then every chunk of rows. */
static exr_result_t write_file(exr_context_t ctx, const struct exr_channel *ch, int nch, int width,
			       int height, const struct image_write_options *o)
{
	exr_encode_pipeline_t *enc = calloc(EXR_BATCH, sizeof(*enc));
	exr_chunk_info_t cinfo[EXR_BATCH];
	exr_result_t rc, rcs[EXR_BATCH];
	int started[EXR_BATCH] = { 0 };
	int part = 0, lines = 0, nchunks, b0, i, k;

	if (!enc)
		return EXR_ERR_OUT_OF_MEMORY;
	rc = exr_add_part(ctx, NULL, EXR_STORAGE_SCANLINE, &part);
	if (rc == EXR_ERR_SUCCESS)
		rc = exr_initialize_required_attr_simple(ctx, part, width, height, EXR_COMPRESSION_ZIP);
	for (k = 0; k < nch && rc == EXR_ERR_SUCCESS; k++)
		rc = exr_add_channel(ctx, part, ch[k].name, ch[k].type, EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1);
	if (rc == EXR_ERR_SUCCESS && set_attributes(ctx, o))
		rc = EXR_ERR_INVALID_ATTR;
	if (rc == EXR_ERR_SUCCESS)
		rc = exr_write_header(ctx);
	if (rc == EXR_ERR_SUCCESS)
		rc = exr_get_scanlines_per_chunk(ctx, part, &lines);
	nchunks = rc == EXR_ERR_SUCCESS && lines > 0 ? (height + lines - 1) / lines : 0;
	for (b0 = 0; rc == EXR_ERR_SUCCESS && b0 < nchunks; b0 += EXR_BATCH) {
		int nb = nchunks - b0 < EXR_BATCH ? nchunks - b0 : EXR_BATCH;

		for (i = 0; i < nb && rc == EXR_ERR_SUCCESS; i++)
			rc = exr_write_scanline_chunk_info(ctx, part, (b0 + i) * lines, &cinfo[i]);
		if (rc != EXR_ERR_SUCCESS)
			break;
		#pragma omp parallel for schedule(dynamic) if (nb > 1)
		for (i = 0; i < nb; i++)
			rcs[i] = encode_chunk(ctx, part, &cinfo[i], ch, nch, width, &enc[i], &started[i]);
		for (i = 0; i < nb && rc == EXR_ERR_SUCCESS; i++) {
			rc = rcs[i];
			if (rc == EXR_ERR_SUCCESS)
				rc = exr_write_scanline_chunk(ctx, part, cinfo[i].start_y, enc[i].compressed_buffer,
							      enc[i].compressed_bytes);
		}
	}
	for (i = 0; i < EXR_BATCH; i++)
		if (started[i])
			exr_encoding_destroy(ctx, &enc[i]);
	free(enc);
	return rc;
}

int image_exr_write(const char *tmp, const char *path, const struct image_layer *layers, int nlayers,
		    const struct image_write_options *opt, struct error *err)
{
	exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
	struct exr_sink sink;
	struct exr_channel *ch = NULL;
	exr_context_t ctx = NULL;
	enum pixel_type file_type = opt && opt->type != PIXEL_DEFAULT ? opt->type : PIXEL_HALF;
	exr_result_t rc, done;
	int nch;

	if (file_type != PIXEL_HALF && file_type != PIXEL_FLOAT)
		return error_set(err, ERR_INVALID, "cannot write '%s': .exr cannot hold %s pixels", path,
				 pixel_type_name(file_type));
	nch = plan_channels(path, layers, nlayers, file_type, &ch, err);
	if (nch < 0)
		return -1;
	sink.message[0] = '\0';
	init.error_handler_fn = on_exr_error;
	init.user_data = &sink;
	/* the caller's temporary is the file: written in place, renamed by the caller */
	rc = exr_start_write(&ctx, tmp, EXR_WRITE_FILE_DIRECTLY, &init);
	if (rc == EXR_ERR_SUCCESS)
		rc = write_file(ctx, ch, nch, layers[0].img->width, layers[0].img->height, opt);
	done = ctx ? exr_finish(&ctx) : rc;
	free(ch);
	if (rc == EXR_ERR_SUCCESS)
		rc = done;
	if (rc != EXR_ERR_SUCCESS) {
		/* the library names the file it was writing, our temporary: the user knows path */
		const char *at = *tmp ? strstr(sink.message, tmp) : NULL;

		if (at)
			return error_set(err, rc == EXR_ERR_OUT_OF_MEMORY ? ERR_NOMEM : ERR_IO,
					 "cannot write '%s': %.*s%s%s", path, (int)(at - sink.message), sink.message,
					 path, at + strlen(tmp));
		return error_set(err, rc == EXR_ERR_OUT_OF_MEMORY ? ERR_NOMEM : ERR_IO, "cannot write '%s': %s",
				 path, sink.message[0] ? sink.message : exr_get_default_error_message(rc));
	}
	return 0;
}

const char *image_exr_version(void)
{
	static char text[64];
	int major = 0, minor = 0, patch = 0;
	const char *extra = NULL;

	exr_get_library_version(&major, &minor, &patch, &extra);
	snprintf(text, sizeof(text), "OpenEXR %d.%d.%d%s", major, minor, patch, extra ? extra : "");
	return text;
}
