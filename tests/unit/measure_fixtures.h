/*
 * measure_fixtures.h - the degradations the measurement tests apply to
 * maps whose answer is then known: a band limit (down by k and back up,
 * Lanczos-3 both ways: effective resolution 1/k), a Gaussian blur, and
 * the pass an OpenImageIO enlargement along v makes along u, and the 8x8
 * block DCT the JPEG fixtures code blocks with.  Included by the
 * measurement tests and tests/bench/resolution.c.
 */
#ifndef LT_MEASURE_FIXTURES_H
#define LT_MEASURE_FIXTURES_H

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "core/image.h"
#include "core/resample.h"
#include "io/image_io.h"
#include "test.h"

/* Downsamples src by k and back up into out, both with Lanczos-3. */
static inline void band_limit(const float *src, float *out, int w, int h, int k)
{
	float *small = malloc((size_t)(w / k) * (h / k) * sizeof(float));
	struct error err = ERROR_INIT;

	CHECK_OK(resample_plane(src, w, h, small, w / k, h / k, RESAMPLE_LANCZOS3, &err), &err);
	CHECK_OK(resample_plane(small, w / k, h / k, out, w, h, RESAMPLE_LANCZOS3, &err), &err);
	free(small);
}

/* Separable Gaussian blur of src into out, sigma in texels, clamped borders. */
static inline void gaussian_blur(const float *src, float *out, int w, int h, double sigma)
{
	int r = (int)ceil(4.0 * sigma), x, y, k;
	float *tmp = malloc((size_t)w * h * sizeof(float));
	float *kw = malloc((size_t)(2 * r + 1) * sizeof(float));
	double sum = 0.0;

	for (k = -r; k <= r; k++)
		sum += exp(-0.5 * k * k / (sigma * sigma));
	for (k = -r; k <= r; k++)
		kw[k + r] = (float)(exp(-0.5 * k * k / (sigma * sigma)) / sum);
	for (y = 0; y < h; y++) {
		const float *row = src + (size_t)y * w;

		for (x = 0; x < w; x++) {
			float a = 0.0f;

			if (x >= r && x + r < w)
				for (k = -r; k <= r; k++)
					a += kw[k + r] * row[x + k];
			else
				for (k = -r; k <= r; k++)
					a += kw[k + r] * row[x + k < 0 ? 0 : x + k >= w ? w - 1 : x + k];
			tmp[(size_t)y * w + x] = a;
		}
	}
	for (y = 0; y < h; y++) {
		float *o = out + (size_t)y * w;

		memset(o, 0, (size_t)w * sizeof(float));
		for (k = -r; k <= r; k++) {
			const float *row = tmp + (size_t)(y + k < 0 ? 0 : y + k >= h ? h - 1 : y + k) * w;

			for (x = 0; x < w; x++)
				o[x] += kw[k + r] * row[x];
		}
	}
	free(tmp);
	free(kw);
}

/*
 * A baseline JPEG block's transform (ITU-T T.81 A.3.3): the orthonormal
 * 8-point DCT-II basis c[u][x], coefficients coef[v][u] of a block
 * blk[y][x] (rows, then columns), and back (the basis is orthonormal, so
 * its transpose inverts it).
 */
static inline void dct8_basis(double c[8][8])
{
	int u, x;

	for (u = 0; u < 8; u++)
		for (x = 0; x < 8; x++)
			c[u][x] = (u ? sqrt(2.0 / 8.0) : sqrt(1.0 / 8.0)) *
				  cos((2 * x + 1) * u * 3.14159265358979323846 / 16.0);
}

/* out = M in M^T, M the basis c (forward) or its transpose (inverse). */
static inline void dct8_apply(const double c[8][8], const double in[8][8], double out[8][8], int inverse)
{
	double t[8][8];
	int i, j, k;

#define DCT8_M(r, q) (inverse ? c[q][r] : c[r][q])
	for (k = 0; k < 8; k++)
		for (j = 0; j < 8; j++) {
			t[k][j] = 0.0;
			for (i = 0; i < 8; i++)
				t[k][j] += DCT8_M(j, i) * in[k][i];
		}
	for (i = 0; i < 8; i++)
		for (j = 0; j < 8; j++) {
			out[i][j] = 0.0;
			for (k = 0; k < 8; k++)
				out[i][j] += DCT8_M(i, k) * t[k][j];
		}
#undef DCT8_M
}

static inline void dct8_forward(const double c[8][8], const double blk[8][8], double coef[8][8])
{
	dct8_apply(c, blk, coef, 0);
}

static inline void dct8_inverse(const double c[8][8], const double coef[8][8], double blk[8][8])
{
	dct8_apply(c, coef, blk, 1);
}

/*
 * p (n x n, n a multiple of 8) with every 8x8 block from (0, 0) coded as a
 * baseline JPEG codes it (the transform above) with its coefficients u >=
 * from or v >= from zeroed, as a quantiser zeroes the top ones, and the
 * rest kept.
 */
static inline void dct8_cut_blocks(float *p, int n, int from)
{
	double c[8][8], blk[8][8], coef[8][8];
	int bx, by, u, v, x, y;

	dct8_basis(c);
	for (by = 0; by < n; by += 8)
		for (bx = 0; bx < n; bx += 8) {
			for (y = 0; y < 8; y++)
				for (x = 0; x < 8; x++)
					blk[y][x] = p[(size_t)(by + y) * n + bx + x];
			dct8_forward(c, blk, coef);
			for (v = 0; v < 8; v++)
				for (u = 0; u < 8; u++)
					if (u >= from || v >= from)
						coef[v][u] = 0.0;
			dct8_inverse(c, coef, blk);
			for (y = 0; y < 8; y++)
				for (x = 0; x < 8; x++)
					p[(size_t)(by + y) * n + bx + x] = (float)blk[y][x];
		}
}

/*
 * The pass an enlargement along v makes along u, which it does not scale:
 * OpenImageIO's resize filters both axes, so along u every output texel
 * is the source's texels weighted by the kernel at whole-texel offsets:
 * the identity for an interpolating kernel (nearest, triangle, Catmull-Rom,
 * Lanczos-3: zero at every non-zero integer), a blur for Mitchell ((1, 16,
 * 1) / 18: 1-texel stripes of 0 and 1 come out 0.111 and 0.889) and
 * Blackman-Harris (0.100 and 0.900).  The taps, at offsets -KEPT_TAPS_R ..
 * KEPT_TAPS_R, are read off an impulse column enlarged along v only; out
 * is img (any channels, stored values) after them along u, clamped at the
 * borders.  Returns 1 for the identity (out not made), 0, or -1 (err).
 */
#define KEPT_TAPS_R 4

static inline int kept_axis_pass(const struct image *img, const char *filter, struct image *out,
				 struct error *err)
{
	struct image imp = { 0 }, up = { 0 };
	float taps[2 * KEPT_TAPS_R + 1];
	int x, y, c, k, w = 4 * KEPT_TAPS_R + 1, identity = 1;

	if (image_alloc(&imp, w, 16, 1, err))
		return -1;
	for (y = 0; y < 16; y++)
		for (x = 0; x < w; x++)
			image_at(&imp, x, y)[0] = x == w / 2 ? 1.0f : 0.0f;
	if (image_resize(&imp, w, 20, filter, &up, err)) {
		image_release(&imp);
		return -1;
	}
	for (k = -KEPT_TAPS_R; k <= KEPT_TAPS_R; k++) {
		taps[k + KEPT_TAPS_R] = image_at(&up, w / 2 + k, 10)[0];
		identity &= fabsf(taps[k + KEPT_TAPS_R] - (k == 0 ? 1.0f : 0.0f)) < 1e-6f;
	}
	image_release(&imp);
	image_release(&up);
	if (identity)
		return 1;
	if (image_alloc(out, img->width, img->height, img->channels, err))
		return -1;
	for (y = 0; y < img->height; y++)
		for (x = 0; x < img->width; x++)
			for (c = 0; c < img->channels; c++) {
				float sum = 0.0f;

				for (k = -KEPT_TAPS_R; k <= KEPT_TAPS_R; k++) {
					int xs = x + k < 0 ? 0 : x + k >= img->width ? img->width - 1 : x + k;

					sum += taps[k + KEPT_TAPS_R] * image_at(img, xs, y)[c];
				}
				image_at(out, x, y)[c] = sum;
			}
	return 0;
}

#endif
