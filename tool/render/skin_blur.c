/* skin_blur.c - lightmap padding, the 7-tap step table and the separable pass (see skin_blur.h). */
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>
#include "scene/dilate.h"
#include "render/skin_blur.h"

int skin_threads(int threads)
{
	return threads > 0 ? threads : omp_get_num_procs();
}

double skin_size_floor_mm(const struct skin_params *p)
{
	return sqrt(p->variance_mm2[SKIN_NGAUSS - 1]) / p->sigma_max_texels;
}

/* Below this a channel's weights count as all zero (they are user input in [0, 1e3]). */
#define WEIGHT_SUM_MIN 1e-9

void skin_combine_weights(const struct skin_params *p, float w[SKIN_NGAUSS][3])
{
	int k, c;

	for (c = 0; c < 3; c++) {
		double sum = 0.0;
		for (k = 0; k < SKIN_NGAUSS; k++)
			sum += p->weight[k][c];
		for (k = 0; k < SKIN_NGAUSS; k++)
			w[k][c] = sum > WEIGHT_SUM_MIN ? (float)(p->weight[k][c] / sum) : (float)(k == 0);
	}
}

/*
 * Covered texels whose irradiance is not finite take the value the gutter
 * fill would give them (the mean of their finite neighbours, ring by
 * ring) and become valid, whatever the padding: they are surface.
 */
static int fill_nonfinite(struct skin_lightmap *lm, size_t bad, struct error *err)
{
	size_t n = (size_t)lm->width * (size_t)lm->height, i;
	float *copy;
	uint8_t *filled;
	int ret = -1;

	if (!bad)
		return 0;
	copy = malloc(3 * n * sizeof(float));
	filled = malloc(n);
	if (!copy || !filled) {
		error_set(err, ERR_NOMEM, "out of memory for a %dx%d lightmap", lm->width, lm->height);
		goto cleanup;
	}
	memcpy(copy, lm->irradiance, 3 * n * sizeof(float));
	memcpy(filled, lm->valid, n);
	if (dilate(copy, lm->width, lm->height, 3, filled, DILATE_ALL, err))
		goto cleanup;
	for (i = 0; i < n; i++)
		if (lm->covered[i] && !lm->valid[i]) {
			memcpy(lm->irradiance + 3 * i, copy + 3 * i, 3 * sizeof(float));
			lm->valid[i] = 1;
		}
	ret = 0;
cleanup:
	free(copy);
	free(filled);
	return ret;
}

int skin_lightmap_prepare(struct skin_lightmap *lm, int width, int height, const float *irradiance,
			  const uint8_t *coverage, int pad_texels, struct error *err)
{
	size_t n = (size_t)width * (size_t)height, i, usable = 0, covered = 0;

	memset(lm, 0, sizeof(*lm));
	if (width <= 0 || height <= 0)
		return error_set(err, ERR_INVALID, "invalid texture-space size %dx%d", width, height);
	lm->width = width;
	lm->height = height;
	lm->pad_texels = pad_texels;
	lm->irradiance = malloc(3 * n * sizeof(float));
	lm->covered = malloc(n);
	lm->valid = malloc(n);
	if (!lm->irradiance || !lm->covered || !lm->valid) {
		skin_lightmap_release(lm);
		return error_set(err, ERR_NOMEM, "out of memory for a %dx%d lightmap", width, height);
	}
	for (i = 0; i < n; i++) {
		const float *e = irradiance + 3 * i;
		int finite = isfinite(e[0]) && isfinite(e[1]) && isfinite(e[2]);
		lm->covered[i] = coverage[i] != 0;
		lm->valid[i] = lm->covered[i] && finite;
		covered += lm->covered[i];
		usable += lm->valid[i];
		if (lm->valid[i])
			memcpy(lm->irradiance + 3 * i, e, 3 * sizeof(float));
		else
			memset(lm->irradiance + 3 * i, 0, 3 * sizeof(float));
	}
	if (!usable) {
		skin_lightmap_release(lm);
		return error_set(err, ERR_INVALID, "no covered texel has a finite irradiance");
	}
	if (fill_nonfinite(lm, covered - usable, err) ||
	    dilate(lm->irradiance, width, height, 3, lm->valid, pad_texels, err)) {
		skin_lightmap_release(lm);
		return -1;
	}
	return 0;
}

int skin_lightmap_pack(struct skin_lightmap *lm, int threads, struct error *err)
{
	ptrdiff_t n = (ptrdiff_t)lm->width * lm->height, i;

	free(lm->rgba);
	lm->rgba = aligned_alloc(16, 16 * (size_t)(n ? n : 1));	/* a multiple of the alignment, as C11 asks */
	if (!lm->rgba)
		return error_set(err, ERR_NOMEM, "out of memory for a %dx%d lightmap", lm->width, lm->height);
	/* per texel, so any thread count packs the same */
	#pragma omp parallel for schedule(static) num_threads(skin_threads(threads))
	for (i = 0; i < n; i++) {
		float *q = lm->rgba + 4 * i;

		if (lm->valid[i]) {
			memcpy(q, lm->irradiance + 3 * i, 3 * sizeof(float));
			q[3] = 1.0f;
		} else {
			q[0] = q[1] = q[2] = q[3] = 0.0f;	/* whatever irradiance holds there: NaN reads 0 */
		}
	}
	return 0;
}

void skin_lightmap_release(struct skin_lightmap *lm)
{
	if (!lm)
		return;
	free(lm->rgba);
	free(lm->irradiance);
	free(lm->covered);
	free(lm->valid);
	memset(lm, 0, sizeof(*lm));
}

int skin_lightmap_pad_output(const struct skin_lightmap *lm, float *out, int channels,
			     struct error *err)
{
	size_t n = (size_t)lm->width * (size_t)lm->height;
	uint8_t *filled = malloc(n);
	int ret;

	if (!filled)
		return error_set(err, ERR_NOMEM, "out of memory for the gutter fill");
	memcpy(filled, lm->covered, n);
	ret = dilate(out, lm->width, lm->height, channels, filled, lm->pad_texels, err);
	free(filled);
	return ret;
}

/* V(s) at s = j / 6 for the normalised weights (see skin_blur.h). */
static double table_variance(const float *w, int j)
{
	double v = 0.0;
	int t;

	for (t = 0; t < SKIN_7TAP; t++) {
		int a = abs(t - 3) * j;		/* |t| s in sixths */
		double f = (double)(a % 6) / 6.0, ts = (double)a / 6.0;
		v += w[t] * (ts * ts + f * (1.0 - f));
	}
	return v;
}

void skin_7tap_init(struct skin_7tap *k, enum skin_tap_spacing spacing)
{
	double sum = 0.0;
	int t, j;

	k->spacing = spacing;
	for (t = 0; t < SKIN_7TAP; t++)
		sum += skin_7tap_weight[t];
	k->variance = 0.0;
	for (t = 0; t < SKIN_7TAP; t++) {
		k->weight[t] = (float)(skin_7tap_weight[t] / sum);
		k->variance += skin_7tap_weight[t] / sum * (t - 3) * (t - 3);
	}
	for (j = 0; j < SKIN_7TAP_TABLE; j++)
		k->table[j] = table_variance(k->weight, j);
	for (j = 0; j + 1 < SKIN_7TAP_TABLE; j++)	/* V grows on every interval: the outer taps move */
		k->inv_slope[j] = 1.0 / (k->table[j + 1] - k->table[j]);
	k->inv_slope[SKIN_7TAP_TABLE - 1] = 0.0;
	k->inv_sqrt_variance = 1.0 / sqrt(k->variance);
}

double skin_7tap_step(const struct skin_7tap *k, double sigma_texels)
{
	double target = sigma_texels * sigma_texels;
	int j;

	if (!(sigma_texels > 0.0))
		return 0.0;
	if (k->spacing == SKIN_SPACING_LISTING)
		return sigma_texels;
	if (target >= k->table[SKIN_7TAP_TABLE - 1])
		return sigma_texels * k->inv_sqrt_variance;
	/*
	 * The interpolation only adds variance (0 to 1/4 texel^2), so the step
	 * is at most sigma / sqrt(var): start at that table entry and walk
	 * down to the one at or below the target; past a texel that is one or
	 * two entries.
	 */
	j = (int)(6.0 * sigma_texels * k->inv_sqrt_variance);
	if (j > SKIN_7TAP_TABLE - 2)
		j = SKIN_7TAP_TABLE - 2;
	while (j > 0 && k->table[j] > target)
		j--;
	while (j < SKIN_7TAP_TABLE - 2 && k->table[j + 1] <= target)	/* rounding */
		j++;
	return (j + (target - k->table[j]) * k->inv_slope[j]) / 6.0;
}

/* The 7 taps at one step, as at most 14 (offset, weight) reads by linear interpolation. */
struct tap_table {
	int count, lo, hi;		/* reads, and the offsets' range */
	int offset[2 * SKIN_7TAP];
	float weight[2 * SKIN_7TAP];
};

static void tap_table_build(struct tap_table *tt, const float *wt, double step)
{
	int t, k;

	tt->count = 0;
	tt->lo = tt->hi = 0;
	for (t = 0; t < SKIN_7TAP; t++) {
		double p = (t - 3) * step, p0 = floor(p);
		float f = (float)(p - p0);
		for (k = 0; k < 2; k++) {
			float b = wt[t] * (k ? f : 1.0f - f);
			int off = (int)p0 + k;
			if (b == 0.0f)
				continue;
			tt->offset[tt->count] = off;
			tt->weight[tt->count++] = b;
			tt->lo = off < tt->lo ? off : tt->lo;
			tt->hi = off > tt->hi ? off : tt->hi;
		}
	}
}

/*
 * acc[0..C) += b * src[0..C), spelled out so that with a constant C the
 * sums stay in registers (a loop over an acc[] array kept them in memory).
 */
#define ACCUMULATE(C, acc, b, src) do { \
	(acc)[0] += (b) * (src)[0]; \
	if ((C) > 1) (acc)[1] += (b) * (src)[1]; \
	if ((C) > 2) (acc)[2] += (b) * (src)[2]; \
	if ((C) > 3) (acc)[3] += (b) * (src)[3]; } while (0)

/*
 * One row (axis 0) or one row of outputs of a column pass (axis 1),
 * inlined at every call with a constant C.
 */
static inline __attribute__((always_inline)) void pass_row(const struct skin_pass *ps, int axis, double sigma_mm, const float *in,
			    float *out, int y, int all_valid, const int C)
{
	const int w = ps->width, h = ps->height, len = axis ? h : w;
	const ptrdiff_t stride = axis ? (ptrdiff_t)w : 1;
	const float *wt = ps->kernel->weight;
	double last_sigma = -1.0, step = 0.0;
	struct tap_table tt = { 0, 0, 0, { 0 }, { 0 } };
	int x, k, c, have_table = 0;

	for (x = 0; x < w; x++) {
		size_t i = (size_t)y * (size_t)w + (size_t)x;
		const int at = axis ? y : x;
		float acc[4] = { 0, 0, 0, 0 }, wsum = 0.0f;
		float *o = out + i * (size_t)C;
		double sigma;

		if (!ps->valid[i]) {
			for (c = 0; c < C; c++)
				o[c] = 0.0f;
			continue;
		}
		sigma = sigma_mm / skin_size_mm(ps->stretch[2 * i + (size_t)axis], ps->size_floor_mm);
		if (sigma != last_sigma) {	/* constant over a triangle's texels */
			step = skin_7tap_step(ps->kernel, sigma);
			last_sigma = sigma;
			have_table = 0;
		}
		if (!(step > 0.0)) {
			for (c = 0; c < C; c++)
				o[c] = in[i * (size_t)C + (size_t)c];
			continue;
		}
		if (all_valid && (double)at - 3.0 * step - 1.0 >= 0.0 && (double)at + 3.0 * step + 1.0 < len) {
			/*
			 * Every read inside the map and valid.  The taps are symmetric:
			 * tap t at +t s reads n = floor(t s) and n + 1 with weights
			 * w (1 - f) and w f, tap -t reads -n and -(n + 1) with the same.
			 */
			const float *ctr = in + i * (size_t)C;
			ACCUMULATE(C, acc, wt[3], ctr);
			wsum = wt[3];
			for (k = 1; k <= 3; k++) {
				double p = k * step;
				int n = (int)p;
				float f = (float)(p - n), b0 = wt[3 + k] * (1.0f - f), b1 = wt[3 + k] * f;
				ptrdiff_t d0 = n * stride, d1 = (n + 1) * stride;
				ACCUMULATE(C, acc, b0, ctr + d0 * C);
				ACCUMULATE(C, acc, b0, ctr - d0 * C);
				ACCUMULATE(C, acc, b1, ctr + d1 * C);
				ACCUMULATE(C, acc, b1, ctr - d1 * C);
				wsum += 2.0f * (b0 + b1);
			}
		} else {
			if (!have_table) {
				tap_table_build(&tt, wt, step);
				have_table = 1;
			}
			for (k = 0; k < tt.count; k++) {
				int a = at + tt.offset[k];
				size_t j;
				if (a < 0 || a >= len)
					continue;
				j = (size_t)((ptrdiff_t)i + tt.offset[k] * stride);
				if (!ps->valid[j])
					continue;
				ACCUMULATE(C, acc, tt.weight[k], in + j * (size_t)C);
				wsum += tt.weight[k];
			}
		}
		for (c = 0; c < C; c++)	/* wsum >= the centre weight: the centre is valid */
			o[c] = acc[c] / wsum;
	}
}

void skin_blur_pass(const struct skin_pass *ps, int axis, double sigma_mm, const float *in, float *out)
{
	size_t n = (size_t)ps->width * (size_t)ps->height;
	int y, all_valid = memchr(ps->valid, 0, n) == NULL;

	#pragma omp parallel for schedule(static) num_threads(skin_threads(ps->threads))
	for (y = 0; y < ps->height; y++) {
		switch (ps->channels) {
		case 1: pass_row(ps, axis, sigma_mm, in, out, y, all_valid, 1); break;
		case 2: pass_row(ps, axis, sigma_mm, in, out, y, all_valid, 2); break;
		case 3: pass_row(ps, axis, sigma_mm, in, out, y, all_valid, 3); break;
		default: pass_row(ps, axis, sigma_mm, in, out, y, all_valid, 4); break;
		}
	}
}
