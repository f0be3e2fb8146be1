/* texture.c - the texture loader (texture.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "core/resample.h"
#include "io/texture.h"

static const char *shown(const struct texture_request *req)
{
	return req->display ? req->display : req->path;
}

int texture_width(const struct texture *tex)
{
	return tex->raw.data ? tex->raw.width : tex->img.width;
}

int texture_height(const struct texture *tex)
{
	return tex->raw.data ? tex->raw.height : tex->img.height;
}

int texture_channels(const struct texture *tex)
{
	return tex->raw.data ? tex->raw.channels : tex->img.channels;
}

/* Keeps one channel of a packed map (bytes or floats, whichever it holds). */
static int pick_channel(const struct texture_request *req, struct texture *tex, struct error *err)
{
	size_t i, n = (size_t)texture_width(tex) * (size_t)texture_height(tex);
	int c = req->channel, nc = texture_channels(tex);

	if (c < 0)
		return 0;
	if (c >= nc)
		return error_set(err, ERR_FORMAT, "'%s' has %d channel%s, no '%c' channel to use",
				 shown(req), nc, nc == 1 ? "" : "s", "rgba"[c & 3]);
	if (tex->raw.data) {
		/* forward copy in place: texel i's byte lands at i, never past what is still to be read */
		for (i = 0; i < n; i++)
			tex->raw.data[i] = tex->raw.data[i * (size_t)nc + (size_t)c];
		tex->raw.channels = 1;
	} else {
		struct image one = { 0 };

		if (image_alloc(&one, tex->img.width, tex->img.height, 1, err))
			return -1;
		for (i = 0; i < n; i++)
			one.data[i] = tex->img.data[i * (size_t)nc + (size_t)c];
		image_release(&tex->img);
		tex->img = one;
	}
	tex->info.alpha_channel = -1;
	return 0;
}

/* 1/255 as OpenImageIO scales an 8-bit sample to float: k * (1.0f / 255.0f) (test_texture compares). */
static void unorm8_table(float table[256])
{
	int k;

	for (k = 0; k < 256; k++)
		table[k] = (float)k * (1.0f / 255.0f);
}

/*
 * The bytes to floats in one pass, channel ch < ntab through tables[ch],
 * the others through the plain k / 255 table; frees the bytes.
 */
static int expand_raw(struct texture *tex, const float (*tables)[256], int ntab, const char *display,
		      struct error *err)
{
	struct image_u8 *r = &tex->raw;
	float plain[256];
	const float *t[64];
	size_t i, n = (size_t)r->width * (size_t)r->height;
	int c = r->channels, ch;

	if (image_alloc(&tex->img, r->width, r->height, c, err))
		return error_set(err, ERR_NOMEM, "'%s': out of memory", display);
	unorm8_table(plain);
	for (ch = 0; ch < c && ch < 64; ch++)
		t[ch] = ch < ntab ? tables[ch] : plain;
	if (c == 3) {	/* the common case, unrolled */
		for (i = 0; i < n; i++) {
			const unsigned char *p = r->data + 3 * i;
			float *q = tex->img.data + 3 * i;

			q[0] = t[0][p[0]];
			q[1] = t[1][p[1]];
			q[2] = t[2][p[2]];
		}
	} else {
		for (i = 0; i < n; i++)
			for (ch = 0; ch < c; ch++)
				tex->img.data[i * (size_t)c + (size_t)ch] = t[ch][r->data[i * (size_t)c + (size_t)ch]];
	}
	image_u8_release(r);
	return 0;
}

/* A packed map holds every channel its packing uses. */
static int check_packing(const struct texture_request *req, const struct texture *tex,
			 struct error *err)
{
	struct map_packing def;
	const struct map_packing *p = req->packing;
	char layout[96];

	if (!map_role_is_packed(req->role))
		return 0;
	if (!p || !p->nchannels) {
		map_packing_default(req->role, &def);
		p = &def;
	}
	if (texture_channels(tex) >= p->nchannels)
		return 0;
	map_packing_format(p, layout, sizeof(layout));
	return error_set(err, ERR_FORMAT, "'%s': a packed %s map needs %d channels (%s, %s), the file has %d",
			 shown(req), map_role_name(req->role), p->nchannels, layout,
			 req->packing_from ? req->packing_from : "the default packing",
			 texture_channels(tex));
}

int texture_read_stored(const struct texture_request *req, struct texture *tex, struct error *err)
{
	struct image_read_options opt = { 0 };

	memset(tex, 0, sizeof(*tex));
	opt.max_pixels = req->max_pixels;
	/* one open: image_read_8bit checks the limit on the header before allocating */
	if (image_read_8bit(req->path, &opt, &tex->raw, &tex->img, &tex->info, err) ||
	    check_packing(req, tex, err) || pick_channel(req, tex, err)) {
		texture_release(tex);
		return -1;
	}
	if (req->min_channels && texture_channels(tex) < req->min_channels) {
		error_set(err, ERR_FORMAT, "'%s': a %s map needs %d channels, the file has %d",
			  shown(req), map_role_name(req->role), req->min_channels, texture_channels(tex));
		texture_release(tex);
		return -1;
	}
	return 0;
}

int texture_read(const struct texture_request *req, struct texture *tex, struct error *err)
{
	if (texture_read_stored(req, tex, err))
		return -1;
	if (tex->raw.data && expand_raw(tex, NULL, 0, shown(req), err)) {
		texture_release(tex);
		return -1;
	}
	return 0;
}

/* The space to decode from, by the precedence of texture.h. */
static int decode_space(const struct color_config *cfg, const struct texture_request *req,
			struct texture *tex, struct error *err)
{
	const char *given = NULL, *from = NULL;
	int is_float = tex->info.file_type == PIXEL_HALF || tex->info.file_type == PIXEL_FLOAT;

	if (map_role_is_packed(req->role)) {	/* separate data channels: never decoded */
		tex->is_color = 0;
		snprintf(tex->space, sizeof(tex->space), "raw");
		return 0;
	}
	if (req->colorspace && *req->colorspace) {
		given = req->colorspace;
		from = req->colorspace_from ? req->colorspace_from : "--colorspace";
	} else if (req->rules_colorspace && *req->rules_colorspace) {
		given = req->rules_colorspace;
		from = req->rules_colorspace_from ? req->rules_colorspace_from : "the rules";
	}
	if (given) {
		if (!color_space_known(cfg, given))
			return error_set(err, ERR_NOTFOUND,
					 "'%s': unknown colour space '%s' (from %s; config '%s')",
					 shown(req), given, from, color_config_source(cfg));
		tex->is_color = !color_space_is_data(cfg, given);
		return color_space_canonical(cfg, given, tex->space, sizeof(tex->space), err);
	}
	if (map_role_is_data(req->role)) {
		tex->is_color = 0;
		snprintf(tex->space, sizeof(tex->space), "raw");
		return 0;
	}
	tex->is_color = 1;
	if (tex->info.colorspace[0] && color_space_known(cfg, tex->info.colorspace)) {
		if (color_space_is_data(cfg, tex->info.colorspace))
			tex->is_color = 0;
		return color_space_canonical(cfg, tex->info.colorspace, tex->space, sizeof(tex->space), err);
	}
	if (tex->info.colorspace[0])
		snprintf(tex->note, sizeof(tex->note),
			 "the file's colour space '%.60s' is not in config '%.100s'; decoded as %s",
			 tex->info.colorspace, color_config_source(cfg), is_float ? "linear" : "sRGB");
	if (is_float) {
		snprintf(tex->space, sizeof(tex->space), "%s", color_linear_space(cfg));
		return 0;
	}
	return color_space_canonical(cfg, "sRGB", tex->space, sizeof(tex->space), err);
}

/*
 * An 8-bit file holds 256 values per channel, so a separable conversion
 * (each output channel a function of its own input channel only, as the
 * sRGB and gamma curves are) is three 256-entry tables: OpenColorIO
 * converts 512 probe pixels instead of every texel (for an sRGB map it
 * spent most of the check's own time in powf).  Grey ramps give the
 * tables; a ramp with its channels shifted against each other must read
 * the same through them, else the conversion mixes channels (a matrix, a
 * 3D LUT): *separable is then 0 and every texel goes through OpenColorIO.
 * The probe values are the floats the bytes stand for (unorm8_table), so
 * the tables give exactly what converting the texels would.
 */
static int tables_8bit(const struct color_config *cfg, const struct texture *tex, const char *linear,
		       float lut[3][256], int *separable, struct error *err)
{
	float grid[256], probe[2 * 256 * 3];
	int nc = texture_channels(tex) >= 3 ? 3 : 1, k, ch;

	*separable = 0;
	unorm8_table(grid);
	for (k = 0; k < 256; k++) {
		float *g = probe + 3 * k, *m = probe + 3 * (256 + k);

		g[0] = g[1] = g[2] = grid[k];
		m[0] = grid[k];
		m[1] = grid[(k + 85) & 255];
		m[2] = grid[(k + 170) & 255];
	}
	if (color_convert(cfg, tex->space, linear, probe, 512, 3, err))
		return -1;
	for (k = 0; k < 256; k++) {
		const float *g = probe + 3 * k, *m = probe + 3 * (256 + k);

		if (m[0] != g[0] || m[1] != probe[3 * ((k + 85) & 255) + 1] ||
		    m[2] != probe[3 * ((k + 170) & 255) + 2])
			return 0;
		for (ch = 0; ch < 3; ch++)
			lut[ch][k] = g[ch];
		if (nc == 1)	/* grey, as color_convert does it: R = G = B, then the mean */
			lut[0][k] = (g[0] + g[1] + g[2]) / 3.0f;
	}
	*separable = 1;
	return 0;
}

/* A float image's texels through OpenColorIO, whole. */
static int convert_floats(const struct color_config *cfg, struct texture *tex, const char *linear,
			  struct error *err)
{
	size_t n = (size_t)tex->img.width * (size_t)tex->img.height;

	return color_convert(cfg, tex->space, linear, tex->img.data, n, tex->img.channels, err);
}

int texture_decode(const struct color_config *cfg, const struct texture_request *req,
		   struct texture *tex, struct error *err)
{
	const char *linear = color_linear_space(cfg);
	float lut[3][256];
	int separable = 0;

	if (decode_space(cfg, req, tex, err))
		return -1;
	if (!tex->is_color || !strcmp(tex->space, linear))	/* as stored */
		return tex->raw.data ? expand_raw(tex, NULL, 0, shown(req), err) : 0;
	if (!tex->raw.data)
		return convert_floats(cfg, tex, linear, err);
	if (tables_8bit(cfg, tex, linear, lut, &separable, err))
		return -1;
	if (separable)
		return expand_raw(tex, (const float (*)[256])lut, texture_channels(tex) >= 3 ? 3 : 1,
				  shown(req), err);
	return expand_raw(tex, NULL, 0, shown(req), err) || convert_floats(cfg, tex, linear, err);
}

int texture_decode_tables(const struct color_config *cfg, const struct texture_request *req,
			  struct texture *tex, float tables[4][256], struct error *err)
{
	const char *linear = color_linear_space(cfg);
	float lut[3][256];
	int separable = 0, ch, nc = texture_channels(tex) >= 3 ? 3 : 1;

	if (!tex->raw.data || texture_channels(tex) > 4)
		return 0;
	if (decode_space(cfg, req, tex, err))
		return -1;
	for (ch = 0; ch < 4; ch++)
		unorm8_table(tables[ch]);
	if (!tex->is_color || !strcmp(tex->space, linear))	/* as stored */
		return 1;
	if (tables_8bit(cfg, tex, linear, lut, &separable, err))
		return -1;
	for (ch = 0; separable && ch < nc; ch++)	/* as expand_raw() takes them */
		memcpy(tables[ch], lut[ch], sizeof(lut[ch]));
	return separable;
}

int texture_load(const struct color_config *cfg, const struct texture_request *req,
		 struct texture *tex, struct error *err)
{
	if (texture_read_stored(req, tex, err))
		return -1;
	if (texture_decode(cfg, req, tex, err)) {
		texture_release(tex);
		return -1;
	}
	return 0;
}

int texture_resample(struct texture *tex, int w, int h, const char *display, struct error *err)
{
	struct image out = { 0 };
	float *src = NULL, *dst = NULL;
	size_t i, sn = (size_t)tex->img.width * (size_t)tex->img.height, dn = (size_t)w * (size_t)h;
	int c, nc = tex->img.channels, rc = -1;

	if (w == tex->img.width && h == tex->img.height)
		return 0;
	if (image_alloc(&out, w, h, nc, err))
		return -1;
	src = malloc(sn * sizeof(float));
	dst = malloc(dn * sizeof(float));
	if (!src || !dst) {
		error_set(err, ERR_NOMEM, "'%s': out of memory resampling to %dx%d", display, w, h);
		goto cleanup;
	}
	for (c = 0; c < nc; c++) {
		for (i = 0; i < sn; i++)
			src[i] = tex->img.data[i * (size_t)nc + (size_t)c];
		if (resample_plane(src, tex->img.width, tex->img.height, dst, w, h, RESAMPLE_BILINEAR, err))
			goto cleanup;
		for (i = 0; i < dn; i++)
			out.data[i * (size_t)nc + (size_t)c] = dst[i];
	}
	image_release(&tex->img);
	tex->img = out;
	out.data = NULL;
	rc = 0;
cleanup:
	image_release(&out);
	free(src);
	free(dst);
	return rc;
}

void texture_release(struct texture *tex)
{
	if (!tex)
		return;
	image_release(&tex->img);
	image_u8_release(&tex->raw);
}
