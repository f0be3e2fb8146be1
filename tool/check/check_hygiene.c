/*
 * check_hygiene.c - file facts every map should get right, on the values
 * as stored: dimensions, bit depth, channels, alpha use, NaN/Inf, whether
 * the file says which colour space it is in, and whether its contents are
 * the format its extension says.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>
#include "check/checks.h"

/* Extensions and the OpenImageIO format name (ImageInput::format_name()) of their contents. */
static const struct {
	const char *ext, *format, *shown;
} formats[] = {
	{ "png", "png", "PNG" }, { "jpg", "jpeg", "JPEG" }, { "jpeg", "jpeg", "JPEG" },
	{ "jpe", "jpeg", "JPEG" }, { "tga", "targa", "TGA" }, { "tif", "tiff", "TIFF" },
	{ "tiff", "tiff", "TIFF" }, { "exr", "openexr", "OpenEXR" }, { "psd", "psd", "PSD" },
	{ "bmp", "bmp", "BMP" }, { "hdr", "hdr", "Radiance HDR" }, { "dds", "dds", "DDS" },
	{ "webp", "webp", "WebP" },
};
#define NFORMATS (int)(sizeof(formats) / sizeof(formats[0]))

static const char *shown_format(const char *oiio_name)
{
	int i;

	for (i = 0; i < NFORMATS; i++)
		if (!strcmp(formats[i].format, oiio_name))
			return formats[i].shown;
	return oiio_name;
}

/*
 * A JPEG renamed .png: OpenImageIO reads it anyway (it tries every reader
 * when the extension's fails), but engines, importers and the pre-commit
 * framework's file filters go by the extension.
 */
static int check_format(struct map_state *s, struct error *err)
{
	const char *path = s->in->display, *slash = strrchr(path, '/'), *dot = strrchr(path, '.');
	const char *have = s->tex.info.format;
	int i;

	if (rule_get(s->in->rules, P_HYGIENE_FORMAT) <= 0 || !have[0] || !dot || (slash && dot < slash))
		return 0;
	for (i = 0; i < NFORMATS; i++) {
		if (strcasecmp(dot + 1, formats[i].ext))
			continue;
		if (!strcmp(formats[i].format, have))
			return 0;
		if (!check_report(s, "hygiene.format", P_HYGIENE_FORMAT, 0, 1, err,
				  "the file holds %s data but is named '%s' (a %s extension): readers that go by the name will fail on it; rename it '.%s' or convert it",
				  shown_format(have), dot, formats[i].shown,
				  !strcmp(have, "jpeg") ? "jpg" : !strcmp(have, "targa") ? "tga" :
				  !strcmp(have, "openexr") ? "exr" : have) && err->code)
			return -1;
		return 0;
	}
	return 0;
}

static int is_power_of_two(int v)
{
	return v > 0 && (v & (v - 1)) == 0;
}

static int next_power_of_two(int v)
{
	int p = 1;

	while (p < v && p < (1 << 30))
		p <<= 1;
	return p;
}

static int check_dimensions(struct map_state *s, struct error *err)
{
	const struct rule_values *v = s->in->rules;
	double max_size = rule_get(v, P_HYGIENE_MAX_SIZE);
	int big = s->w > s->h ? s->w : s->h;

	if (rule_get(v, P_HYGIENE_POWER_OF_TWO) > 0 && (!is_power_of_two(s->w) || !is_power_of_two(s->h))) {
		int bad = is_power_of_two(s->w) ? s->h : s->w;

		if (!check_report(s, "hygiene.power_of_two", P_HYGIENE_POWER_OF_TWO, bad,
				  next_power_of_two(bad), err,
				  "%dx%d is not a power of two in both dimensions (mip chains and block compression want 2^n; next is %d)",
				  s->w, s->h, next_power_of_two(bad)) && err->code)
			return -1;
	}
	if (!isnan(max_size) && big > max_size &&
	    !check_report(s, "hygiene.size", P_HYGIENE_MAX_SIZE, big, max_size, err,
			  "%dx%d is larger than %.0f texels on a side", s->w, s->h, max_size) && err->code)
		return -1;
	return 0;
}

static int check_storage(struct map_state *s, struct error *err)
{
	const struct rule_values *v = s->in->rules;
	double min_bits = rule_get(v, P_HYGIENE_MIN_BITS);
	double allowed = rule_get(v, P_HYGIENE_CHANNELS);
	int c = s->tex.info.channels;

	if (!isnan(min_bits) && s->tex.info.bits_per_sample < min_bits &&
	    !check_report(s, "hygiene.bits", P_HYGIENE_MIN_BITS, s->tex.info.bits_per_sample, min_bits,
			  err, "%d bits per sample, the rule wants at least %.0f",
			  s->tex.info.bits_per_sample, min_bits) && err->code)
		return -1;
	if (!isnan(allowed) && (c < 1 || c > 4 || !((unsigned)allowed & (1u << (c - 1))))) {
		char list[16] = "";
		int k, n = 0;

		for (k = 0; k < 4; k++)
			if ((unsigned)allowed & (1u << k))
				n += snprintf(list + n, sizeof(list) - (size_t)n, "%s%d", n ? " or " : "", k + 1);
		if (!check_report(s, "hygiene.channels", P_HYGIENE_CHANNELS, c, allowed, err,
				  "%d channel%s, the rule allows %s", c, c == 1 ? "" : "s", list) &&
		    err->code)
			return -1;
	}
	return 0;
}

/* The alpha channel's range, over the bytes of an 8-bit map (never NaN) or the floats of others. */
static void alpha_range(struct map_state *s, int a, float *amin, float *amax, size_t *nonfinite,
			struct bbox *box)
{
	size_t i, n = (size_t)s->w * (size_t)s->h;
	int c = texture_channels(&s->tex), k;

	if (s->tex.raw.data) {
		unsigned lo = 255, hi = 0;

		for (i = 0; a >= 0 && i < n; i++) {
			unsigned v = s->tex.raw.data[i * (size_t)c + (size_t)a];

			lo = v < lo ? v : lo;
			hi = v > hi ? v : hi;
		}
		if (a >= 0) {	/* the floats these bytes decode to (io/texture.h) */
			*amin = (float)lo * (1.0f / 255.0f);
			*amax = (float)hi * (1.0f / 255.0f);
		}
		return;
	}
	for (i = 0; i < n; i++) {
		const float *p = s->tex.img.data + i * (size_t)c;
		int bad = 0;

		for (k = 0; k < c; k++)
			bad |= !isfinite(p[k]);
		if (bad) {
			++*nonfinite;
			bbox_add(box, (int)(i % (size_t)s->w), (int)(i / (size_t)s->w));
			check_heat(s, (int)(i % (size_t)s->w), (int)(i / (size_t)s->w), 1.0f);
		}
		if (a >= 0 && isfinite(p[a])) {
			*amin = p[a] < *amin ? p[a] : *amin;
			*amax = p[a] > *amax ? p[a] : *amax;
		}
	}
}

static int check_values(struct map_state *s, struct error *err)
{
	const struct rule_values *v = s->in->rules;
	size_t n = (size_t)s->w * (size_t)s->h, nonfinite = 0;
	int c = texture_channels(&s->tex);
	int a = s->in->channel < 0 && s->tex.info.alpha_channel >= 0 && s->tex.info.alpha_channel < c
		? s->tex.info.alpha_channel : -1;
	float amin = INFINITY, amax = -INFINITY;
	struct bbox box;
	struct finding *f;

	bbox_init(&box);
	alpha_range(s, a, &amin, &amax, &nonfinite, &box);
	if (nonfinite && rule_get(v, P_HYGIENE_NONFINITE) > 0) {
		f = check_report(s, "hygiene.nonfinite", P_HYGIENE_NONFINITE, (double)nonfinite, 0, err,
				 "%zu texel%s NaN or Inf (%.4f%% of the map)", nonfinite,
				 nonfinite == 1 ? " is" : "s are", 100.0 * (double)nonfinite / (double)n);
		if (!f && err->code)
			return -1;
		check_region(f, &box);
	}
	if (a >= 0 && rule_get(v, P_HYGIENE_UNUSED_ALPHA) > 0 && amin >= 0.999f &&
	    !check_report(s, "hygiene.alpha", P_HYGIENE_UNUSED_ALPHA, amin, 0.999, err,
			  "the alpha channel is opaque everywhere (min %.3f): drop it, it costs %d%% of the map's memory",
			  amin, 100 / c) && err->code)
		return -1;
	if (a >= 0 && rule_get(v, P_HYGIENE_UNUSED_ALPHA) > 0 && amax <= 0.001f &&
	    !check_report(s, "hygiene.alpha", P_HYGIENE_UNUSED_ALPHA, amax, 0.001, err,
			  "the alpha channel is 0 everywhere: the map is invisible where alpha is used") &&
	    err->code)
		return -1;
	return 0;
}

int check_hygiene(struct map_state *s, struct error *err)
{
	if (check_format(s, err) || check_dimensions(s, err) || check_storage(s, err) || check_values(s, err))
		return -1;
	if (rule_get(s->in->rules, P_HYGIENE_COLORSPACE_TAG) > 0 && !s->tex.info.colorspace_tagged &&
	    !check_report(s, "hygiene.colorspace_tag", P_HYGIENE_COLORSPACE_TAG, 0, 1, err,
			  "no colour space tag in the file (readers will assume %s)",
			  s->tex.info.colorspace[0] ? s->tex.info.colorspace : "sRGB") && err->code)
		return -1;
	return 0;
}
