/*
 * resample.c - separable resampling: per output texel of each axis a short
 * list of (first source texel, weights), computed once, applied along rows
 * and then along columns.  Weights are normalised to sum to 1, so a
 * constant plane stays constant.
 */
#include <math.h>
#include <stdlib.h>
#include "resample.h"

#define PI 3.14159265358979323846

struct axis_weights {
	int taps;		/* weights per output texel */
	int *first;		/* first source index per output texel */
	float *w;		/* taps weights per output texel */
};

static double sinc(double x)
{
	if (fabs(x) < 1e-9)
		return 1.0;
	x *= PI;
	return sin(x) / x;
}

double resample_filter_eval(enum resample_filter f, double x)
{
	x = fabs(x);
	switch (f) {
	case RESAMPLE_BILINEAR:
		return x < 1.0 ? 1.0 - x : 0.0;
	case RESAMPLE_LANCZOS3:
		return x < 3.0 ? sinc(x) * sinc(x / 3.0) : 0.0;
	}
	return 0.0;
}

static double filter_radius(enum resample_filter f)
{
	return f == RESAMPLE_LANCZOS3 ? 3.0 : 1.0;
}

static void axis_release(struct axis_weights *a)
{
	free(a->first);
	free(a->w);
	a->first = NULL;
	a->w = NULL;
}

static int axis_build(struct axis_weights *a, int src, int dst, enum resample_filter f,
		      struct error *err)
{
	double scale = (double)src / dst;
	double widen = scale > 1.0 ? scale : 1.0;
	double support = filter_radius(f) * widen;
	int i, t;

	a->taps = (int)ceil(2.0 * support) + 1;
	a->first = malloc((size_t)dst * sizeof(*a->first));
	a->w = malloc((size_t)dst * (size_t)a->taps * sizeof(*a->w));
	if (!a->first || !a->w) {
		axis_release(a);
		return error_set(err, ERR_NOMEM, "out of memory for resampling weights");
	}
	for (i = 0; i < dst; i++) {
		double centre = (i + 0.5) * scale - 0.5;
		int first = (int)floor(centre - support) + 1;
		float *w = a->w + (size_t)i * (size_t)a->taps;
		double sum = 0.0;

		for (t = 0; t < a->taps; t++) {
			w[t] = (float)resample_filter_eval(f, (first + t - centre) / widen);
			sum += w[t];
		}
		for (t = 0; t < a->taps; t++)
			w[t] = (float)(w[t] / sum);
		a->first[i] = first;
	}
	return 0;
}

static inline int clampi(int v, int lo, int hi)
{
	return v < lo ? lo : v > hi ? hi : v;
}

int resample_plane(const float *src, int sw, int sh, float *dst, int dw, int dh,
		   enum resample_filter filter, struct error *err)
{
	struct axis_weights ax = { 0, NULL, NULL }, ay = { 0, NULL, NULL };
	float *tmp = NULL;
	int y, ret = -1;

	if (sw <= 0 || sh <= 0 || dw <= 0 || dh <= 0)
		return error_set(err, ERR_INVALID, "cannot resample %dx%d to %dx%d",
				 sw, sh, dw, dh);
	if (axis_build(&ax, sw, dw, filter, err) || axis_build(&ay, sh, dh, filter, err))
		goto cleanup;
	tmp = malloc((size_t)dw * (size_t)sh * sizeof(*tmp));
	if (!tmp) {
		error_set(err, ERR_NOMEM, "out of memory resampling %dx%d to %dx%d",
			  sw, sh, dw, dh);
		goto cleanup;
	}

	#pragma omp parallel for schedule(static)
	for (y = 0; y < sh; y++) {
		const float *row = src + (size_t)y * (size_t)sw;
		float *out = tmp + (size_t)y * (size_t)dw;
		int x, t;

		for (x = 0; x < dw; x++) {
			const float *w = ax.w + (size_t)x * (size_t)ax.taps;
			int first = ax.first[x];
			float sum = 0.0f;

			if (first >= 0 && first + ax.taps <= sw) {
				for (t = 0; t < ax.taps; t++)
					sum += w[t] * row[first + t];
			} else {
				for (t = 0; t < ax.taps; t++)
					sum += w[t] * row[clampi(first + t, 0, sw - 1)];
			}
			out[x] = sum;
		}
	}

	#pragma omp parallel for schedule(static)
	for (y = 0; y < dh; y++) {
		const float *w = ay.w + (size_t)y * (size_t)ay.taps;
		float *out = dst + (size_t)y * (size_t)dw;
		int x, t;

		for (x = 0; x < dw; x++)
			out[x] = 0.0f;
		for (t = 0; t < ay.taps; t++) {
			const float *row = tmp + (size_t)clampi(ay.first[y] + t, 0, sh - 1) * (size_t)dw;
			float wt = w[t];

			for (x = 0; x < dw; x++)
				out[x] += wt * row[x];
		}
	}
	ret = 0;
cleanup:
	free(tmp);
	axis_release(&ax);
	axis_release(&ay);
	return ret;
}
