/*
 * tonemap.c - Hable's filmic curve and its preset (see tonemap.h).
 *
 * Why the input clamp is exact: f's derivative has the sign of
 *   A B (1 - C) x^2 + 2 A D (F - E) x + B D (C F - E)
 * (differentiate the quotient; the cubic terms cancel), which is >= 0 for
 * all x >= 0 when A, B, D > 0, 0 <= C <= 1 and 0 <= E <= C F (then F >= E
 * too).  With those constants the denominator A x^2 + B x + D F is > 0 on
 * [0, inf), f(0) = 0 and f rises, so f(x) / f(W) reaches 1 at x = W and
 * clamping x to [0, W] clamps the output to [0, 1].  Both published sets
 * pass: C F = 0.03 against E = 0.02 (blog) and 0.01 (GDC).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <errno.h>
#include <stddef.h>
#include "core/fsutil.h"
#include "io/ini_file.h"
#include "render/tonemap.h"

static const struct {
	const char *key;
	size_t offset;
} tonemap_keys[] = {
	{ "shoulder_strength", offsetof(struct tonemap, a) },
	{ "linear_strength", offsetof(struct tonemap, b) },
	{ "linear_angle", offsetof(struct tonemap, c) },
	{ "toe_strength", offsetof(struct tonemap, d) },
	{ "toe_numerator", offsetof(struct tonemap, e) },
	{ "toe_denominator", offsetof(struct tonemap, f) },
	{ "linear_white", offsetof(struct tonemap, white) },
	{ "exposure_bias", offsetof(struct tonemap, exposure_bias) },
};
#define NKEYS ((int)(sizeof(tonemap_keys) / sizeof(tonemap_keys[0])))

/*
 * f(x) before normalisation (SHADING-REFERENCE 6.1), over one denominator:
 *   f(x) = x (A (F - E) x + B (C F - E)) / (F (x (A x + B) + D F))
 * (put - E/F over the common denominator; the D E F terms cancel).  The
 * same function without the cancellation of "... - E/F": f(0) is exactly
 * 0, and with the constants tonemap_prepare() accepts, f(x) >= 0.
 */
static float filmic(const struct tonemap *tm, float x)
{
	float num = x * (tm->a * (tm->f - tm->e) * x + tm->b * (tm->c * tm->f - tm->e));

	return num / (tm->f * (x * (tm->a * x + tm->b) + tm->d * tm->f));
}

int tonemap_prepare(struct tonemap *tm, const char *where, struct error *err)
{
	float fw;

	if (!(tm->a > 0 && tm->b > 0 && tm->d > 0 && tm->f > 0 && tm->c >= 0 && tm->c <= 1 &&
	      tm->e >= 0 && tm->e <= tm->c * tm->f))
		return error_set(err, ERR_FORMAT,
				 "%s: the curve must rise from 0: needs shoulder_strength, linear_strength, "
				 "toe_strength, toe_denominator > 0, linear_angle in [0, 1] and "
				 "0 <= toe_numerator <= linear_angle * toe_denominator", where);
	if (!(tm->white > 0 && isfinite(tm->white) && tm->exposure_bias > 0 &&
	      isfinite(tm->exposure_bias)))
		return error_set(err, ERR_FORMAT,
				 "%s: linear_white and exposure_bias must be positive numbers", where);
	fw = filmic(tm, tm->white);
	if (!(fw > 0 && isfinite(fw)))
		return error_set(err, ERR_FORMAT, "%s: the curve is flat (f(linear_white) = %g)",
				 where, fw);
	tm->white_scale = 1.0f / fw;
	return 0;
}

struct load_ctx {
	const char *path;
	struct tonemap *tm;
	unsigned seen;
};

static int on_section(void *user, const char *name, int line, struct error *err)
{
	struct load_ctx *c = user;

	if (strcmp(name, "filmic"))
		return error_set(err, ERR_FORMAT, "%s:%d: unknown section '[%s]' (filmic)", c->path,
				 line, name);
	return 0;
}

static int on_key(void *user, const char *section, const char *key, const char *value,
		  int line, struct error *err)
{
	struct load_ctx *c = user;
	char *end;
	float v;
	int i;

	if (strcmp(section, "filmic"))
		return error_set(err, ERR_FORMAT, "%s:%d: key '%s' outside [filmic]", c->path, line,
				 key);
	for (i = 0; i < NKEYS; i++)
		if (!strcmp(key, tonemap_keys[i].key))
			break;
	if (i == NKEYS)
		return error_set(err, ERR_FORMAT,
				 "%s:%d: unknown key '%s' in [filmic] (shoulder_strength, linear_strength, "
				 "linear_angle, toe_strength, toe_numerator, toe_denominator, linear_white, "
				 "exposure_bias)", c->path, line, key);
	errno = 0;
	v = strtof(value, &end);
	while (*end == ' ' || *end == '\t')
		end++;
	if (end == value || *end || errno || !isfinite(v))
		return error_set(err, ERR_FORMAT, "%s:%d: %s '%s' is not a number", c->path, line, key,
				 value);
	memcpy((char *)c->tm + tonemap_keys[i].offset, &v, sizeof(v));
	c->seen |= 1u << i;
	return 0;
}

int tonemap_load(const char *path, struct tonemap *tm, struct error *err)
{
	static const struct ini_callbacks cb = { on_section, on_key };
	char found[4096];
	struct load_ctx c;
	int i;

	if (!path) {
		if (paths_data_file("tonemap/filmic.ini", found, sizeof(found), err))
			return -1;
		path = found;
	}
	memset(tm, 0, sizeof(*tm));
	c.path = path;
	c.tm = tm;
	c.seen = 0;
	if (ini_file_parse(path, &cb, &c, err))
		return -1;
	for (i = 0; i < NKEYS; i++)
		if (!(c.seen & (1u << i)))
			return error_set(err, ERR_FORMAT, "%s: missing %s in [filmic]", path,
					 tonemap_keys[i].key);
	return tonemap_prepare(tm, path, err);
}

float tonemap_curve(const struct tonemap *tm, float x)
{
	return filmic(tm, tm->exposure_bias * x) * tm->white_scale;
}

double tonemap_exposure_for(const struct tonemap *tm, double scene, double display)
{
	double lo = 0.0, hi = tm->white / tm->exposure_bias;
	int i;

	if (!(scene > 0.0) || !(display > 0.0 && display < 1.0) || isinf(scene))
		return 0.0;
	for (i = 0; i < 64; i++) {	/* 2^-64 of the range: past float's precision */
		double mid = 0.5 * (lo + hi);

		if (tonemap_curve(tm, (float)mid) < display)
			lo = mid;
		else
			hi = mid;
	}
	return log2(0.5 * (lo + hi) / scene);
}

void tonemap_apply(const struct tonemap *tm, float *rgb, size_t n, float exposure_ev)
{
	float scale = tm->exposure_bias * exp2f(exposure_ev);
	size_t i;

	for (i = 0; i < 3 * n; i++) {
		/*
		 * Comparisons, not fminf / fmaxf (calls at -O2): NaN fails
		 * x > 0 and gives 0; +Inf and all x >= W end at W, which maps to 1.
		 */
		float x = rgb[i] * scale, y;

		x = x > 0.0f ? (x < tm->white ? x : tm->white) : 0.0f;
		y = filmic(tm, x) * tm->white_scale;
		rgb[i] = y < 1.0f ? y : 1.0f;
	}
}
