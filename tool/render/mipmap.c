/* mipmap.c - the pyramid and its lookups (mipmap.h). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "render/mipmap.h"

/*
 * One axis of the box filter: output texel i averages the input over
 * [i s, (i + 1) s), s = in / out >= 1, each input texel j weighted by
 * its overlap with that interval (which never leaves [0, in)).
 */
static void box_axis(const float *src, int n_in, size_t stride_in, float *dst, int n_out,
		     size_t stride_out, int channels, size_t count, size_t step_in, size_t step_out)
{
	double s = (double)n_in / (double)n_out;
	size_t k;
	int i, j, c;

	if (n_in == 2 * n_out) {	/* halving, the common case: the mean of two */
		for (k = 0; k < count; k++) {
			const float *row = src + k * step_in;
			float *out = dst + k * step_out;

			for (i = 0; i < n_out; i++) {
				const float *p = row + (size_t)(2 * i) * stride_in;

				for (c = 0; c < channels; c++)
					out[(size_t)i * stride_out + (size_t)c] = 0.5f * (p[c] + p[stride_in + (size_t)c]);
			}
		}
		return;
	}
	for (k = 0; k < count; k++) {
		const float *row = src + k * step_in;
		float *out = dst + k * step_out;

		for (i = 0; i < n_out; i++) {
			double a = i * s, b = (i + 1) * s, acc[4] = { 0, 0, 0, 0 };
			int j0 = (int)floor(a), j1 = (int)ceil(b);

			if (j1 > n_in)
				j1 = n_in;
			for (j = j0; j < j1; j++) {
				double w = fmin(b, j + 1.0) - fmax(a, (double)j);
				const float *p = row + (size_t)j * stride_in;

				for (c = 0; c < channels; c++)
					acc[c] += w * p[c];
			}
			for (c = 0; c < channels; c++)
				out[(size_t)i * stride_out + (size_t)c] = (float)(acc[c] / s);
		}
	}
}

/* Level k + 1 from level k: along x into tmp, then along y. */
static void downsample(const struct mipmap *mm, int k, float *tmp)
{
	int w0 = mm->width[k], h0 = mm->height[k], w1 = mm->width[k + 1], h1 = mm->height[k + 1];
	size_t nc = (size_t)mm->channels;

	box_axis(mm->level[k], w0, nc, tmp, w1, nc, mm->channels, (size_t)h0, (size_t)w0 * nc,
		 (size_t)w1 * nc);
	box_axis(tmp, h0, (size_t)w1 * nc, mm->level[k + 1], h1, (size_t)w1 * nc, mm->channels,
		 (size_t)w1, nc, nc);
}

int mipmap_build(struct mipmap *mm, const struct image *img, struct error *err)
{
	size_t total = 0, off = 0, n, i;
	float *tmp;
	int k;

	memset(mm, 0, sizeof(*mm));
	if (img->channels < 1 || img->channels > 4 || img->width < 1 || img->height < 1)
		return error_set(err, ERR_INVALID, "cannot filter a %dx%d image of %d channels",
				 img->width, img->height, img->channels);
	mm->channels = img->channels;
	mm->width[0] = img->width;
	mm->height[0] = img->height;
	for (k = 0;; k++) {
		total += (size_t)mm->width[k] * (size_t)mm->height[k] * (size_t)mm->channels;
		if ((mm->width[k] == 1 && mm->height[k] == 1) || k + 1 == MIPMAP_MAX_LEVELS)
			break;
		mm->width[k + 1] = mm->width[k] > 1 ? mm->width[k] / 2 : 1;
		mm->height[k + 1] = mm->height[k] > 1 ? mm->height[k] / 2 : 1;
	}
	mm->levels = k + 1;
	mm->level[0] = malloc(total * sizeof(float));
	/* the first pass along x of level 1 is the largest intermediate */
	tmp = malloc((size_t)(mm->width[mm->levels > 1 ? 1 : 0]) * (size_t)mm->height[0] *
		     (size_t)mm->channels * sizeof(float));
	if (!mm->level[0] || !tmp) {
		free(tmp);
		mipmap_release(mm);
		return error_set(err, ERR_NOMEM, "out of memory for a %dx%d mip pyramid", img->width,
				 img->height);
	}
	for (k = 0; k < mm->levels; k++) {
		mm->level[k] = mm->level[0] + off;
		off += (size_t)mm->width[k] * (size_t)mm->height[k] * (size_t)mm->channels;
	}
	n = (size_t)img->width * (size_t)img->height * (size_t)img->channels;
	for (i = 0; i < n; i++) {
		float v = img->data[i];

		if (!isfinite(v)) {
			v = 0.0f;
			mm->nonfinite++;
		}
		mm->level[0][i] = v;
	}
	for (k = 0; k + 1 < mm->levels; k++)
		downsample(mm, k, tmp);
	free(tmp);
	return 0;
}

void mipmap_release(struct mipmap *mm)
{
	if (!mm)
		return;
	free(mm->level[0]);
	memset(mm, 0, sizeof(*mm));
}

float mipmap_lod(const struct mipmap *mm, float dudx, float dvdx, float dudy, float dvdy)
{
	float w = (float)mm->width[0], h = (float)mm->height[0];
	float x2 = dudx * dudx * w * w + dvdx * dvdx * h * h;
	float y2 = dudy * dudy * w * w + dvdy * dvdy * h * h;
	float rho2 = x2 > y2 ? x2 : y2;

	return rho2 > 0.0f ? 0.5f * log2f(rho2) : -INFINITY;	/* log2(sqrt(rho2)); NaN -> -inf */
}


/* Where a bilinear lookup reads: four texel offsets (in texels) and their weights. */
struct bilinear_taps {
	size_t t[4];
	float w[4];
};

/*
 * The taps of level k at (u, v) in [0, 1]: the lower texel index is in
 * [-1, size - 1], so wrapping is one compare on each side.
 */
static void bilinear_taps(int w, int h, float u, float v, float weight, struct bilinear_taps *b)
{
	float fx = u * (float)w - 0.5f, fy = (1.0f - v) * (float)h - 0.5f;
	float x0f = floorf(fx), y0f = floorf(fy), tx = fx - x0f, ty = fy - y0f;
	int x0 = (int)x0f, y0 = (int)y0f, x1, y1;

	x0 = x0 < 0 ? w - 1 : (x0 >= w ? w - 1 : x0);
	y0 = y0 < 0 ? h - 1 : (y0 >= h ? h - 1 : y0);
	x1 = x0 + 1 == w ? 0 : x0 + 1;
	y1 = y0 + 1 == h ? 0 : y0 + 1;
	b->t[0] = (size_t)y0 * w + x0;
	b->t[1] = (size_t)y0 * w + x1;
	b->t[2] = (size_t)y1 * w + x0;
	b->t[3] = (size_t)y1 * w + x1;
	b->w[0] = (1.0f - tx) * (1.0f - ty) * weight;
	b->w[1] = tx * (1.0f - ty) * weight;
	b->w[2] = (1.0f - tx) * ty * weight;
	b->w[3] = tx * ty * weight;
}

/* Accumulates the taps of level k into out. */
static void taps_add(const struct mipmap *mm, int k, const struct bilinear_taps *b, float *out)
{
	const float *l = mm->level[k];
	size_t nc = (size_t)mm->channels;
	int c, j;

	for (c = 0; c < mm->channels; c++) {
		float acc = 0.0f;

		for (j = 0; j < 4; j++)
			acc += b->w[j] * l[b->t[j] * nc + (size_t)c];
		out[c] += acc;
	}
}

static void bilinear_add(const struct mipmap *mm, int k, float u, float v, float weight, float *out)
{
	struct bilinear_taps b;

	bilinear_taps(mm->width[k], mm->height[k], u, v, weight, &b);
	taps_add(mm, k, &b, out);
}

/* The levels and weights of a trilinear lookup: k0 with w0, then k1 with w1 (w1 may be 0). */
static void trilinear_levels(const struct mipmap *mm, float lod, int *k0, float *w0, int *k1, float *w1)
{
	*k1 = 0;
	*w1 = 0.0f;
	*w0 = 1.0f;
	if (!(lod > 0.0f)) {	/* magnification, a texel-sized footprint, or NaN */
		*k0 = 0;
	} else if (lod >= (float)(mm->levels - 1)) {
		*k0 = mm->levels - 1;
	} else {
		*k0 = (int)lod;
		*w1 = lod - (float)*k0;
		*w0 = 1.0f - *w1;
		*k1 = *k0 + 1;
	}
}

/* u, v wrapped into [0, 1]; a non-finite coordinate reads (0, 0). */
static void wrap_uv(float *u, float *v)
{
	if (!isfinite(*u) || !isfinite(*v))
		*u = *v = 0.0f;
	*u -= floorf(*u);
	*v -= floorf(*v);
}

void mipmap_sample(const struct mipmap *mm, float u, float v, float lod, float *out)
{
	int c, k0, k1;
	float w0, w1;

	for (c = 0; c < mm->channels; c++)
		out[c] = 0.0f;
	wrap_uv(&u, &v);
	trilinear_levels(mm, lod, &k0, &w0, &k1, &w1);
	bilinear_add(mm, k0, u, v, w0, out);
	if (w1 > 0.0f)
		bilinear_add(mm, k1, u, v, w1, out);
}

int mipmap_same_shape(const struct mipmap *a, const struct mipmap *b)
{
	return a->levels == b->levels && a->width[0] == b->width[0] && a->height[0] == b->height[0];
}

void mipmap_sample_pair(const struct mipmap *a, const struct mipmap *b, float u, float v,
			float lod, float *out_a, float *out_b)
{
	struct bilinear_taps t;
	int c, k0, k1;
	float w0, w1;

	for (c = 0; c < a->channels; c++)
		out_a[c] = 0.0f;
	for (c = 0; c < b->channels; c++)
		out_b[c] = 0.0f;
	wrap_uv(&u, &v);
	trilinear_levels(a, lod, &k0, &w0, &k1, &w1);
	bilinear_taps(a->width[k0], a->height[k0], u, v, w0, &t);
	taps_add(a, k0, &t, out_a);
	taps_add(b, k0, &t, out_b);
	if (w1 > 0.0f) {
		bilinear_taps(a->width[k1], a->height[k1], u, v, w1, &t);
		taps_add(a, k1, &t, out_a);
		taps_add(b, k1, &t, out_b);
	}
}

float mipmap_sample_level0(const struct mipmap *mm, int channel, float u, float v)
{
	float px[4] = { 0, 0, 0, 0 };

	wrap_uv(&u, &v);
	bilinear_add(mm, 0, u, v, 1.0f, px);
	return px[channel < mm->channels ? channel : mm->channels - 1];
}
