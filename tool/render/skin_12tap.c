/* skin_12tap.c - the jittered 13-tap kernel: separate, combined and the fit of its scale (see skin_12tap.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "render/skin_12tap.h"
#include "render/skin_profile.h"

/* Four floats in one SSE register (a GCC / Clang vector extension; plain C elsewhere would need intrinsics). */
typedef float v4sf __attribute__((vector_size(16)));

/*
 * The kernel at texel coordinates (x, y) with texel sizes (su, sv) mm.
 * A tap whose four bilinear corners are inside the map is read directly:
 * from the packed RGBA copy when the lightmap has one, whose texels hold
 * (rgb, 1) where valid and 0 elsewhere (skin_lightmap_pack), so one
 * bilinear read gives skin_tap_bilinear()'s sum over the valid corners in
 * rgb and their weight in A with no test per corner; without it, when
 * all four corners are valid (an island's interior: nearly every tap).
 * The others go through skin_tap_bilinear(), which drops the corners it
 * may not read.
 */
static int taps_at(const struct skin_lightmap *lm, double x, double y, double su, double sv,
		   double scale_mm, float out[3])
{
	const float kx = (float)(scale_mm / su), ky = (float)(scale_mm / sv), xf = (float)x, yf = (float)y;
	const int w = lm->width, h = lm->height;
	/* sums as scalars, so they stay in registers (an array whose address the slow path takes would not) */
	float ar = 0, ag = 0, ab = 0, ur = 0, ug = 0, ub = 0;
	v4sf acc4 = { 0, 0, 0, 0 }, used4 = { 0, 0, 0, 0 };
	int i, any = 0;
	float any4 = 0.0f;	/* the packed reads' coverage: > 0 when one read a valid texel */

	for (i = 0; i < SKIN_12TAP; i++) {
		const float wr = (float)skin_12tap_weight[i][0], wg = (float)skin_12tap_weight[i][1];
		const float wb = (float)skin_12tap_weight[i][2];
		float tx = xf + (float)skin_12tap_offset[i][0] * kx, ty = yf - (float)skin_12tap_offset[i][1] * ky;
		float fx0 = floorf(tx), fy0 = floorf(ty), a[3] = { 0, 0, 0 }, b;
		int x0 = (int)fx0, y0 = (int)fy0;

		if (fx0 >= 0.0f && fy0 >= 0.0f && x0 + 1 < w && y0 + 1 < h) {
			size_t i0 = (size_t)y0 * (size_t)w + (size_t)x0;
			const uint8_t *v = lm->valid + i0;
			float fx = tx - fx0, fy = ty - fy0;
			float b00 = (1.0f - fx) * (1.0f - fy), b01 = fx * (1.0f - fy);
			float b10 = (1.0f - fx) * fy, b11 = fx * fy;

			if (lm->rgba) {
				/* four 4-wide loads and multiply-adds instead of twelve of each, and no branch */
				const v4sf *q0 = (const v4sf *)(lm->rgba + 4 * i0), *q1 = q0 + w;
				const v4sf wv = { wr, wg, wb, 0.0f };
				v4sf t = b00 * q0[0] + b01 * q0[1] + b10 * q1[0] + b11 * q1[1];

				acc4 += wv * t;
				used4 += wv * t[3];
				any4 += t[3];
				continue;
			}
			if (v[0] && v[1] && v[w] && v[w + 1]) {
				const float *p0 = lm->irradiance + 3 * i0, *p1 = p0 + 3 * (size_t)w;

				ar += wr * (b00 * p0[0] + b01 * p0[3] + b10 * p1[0] + b11 * p1[3]);
				ag += wg * (b00 * p0[1] + b01 * p0[4] + b10 * p1[1] + b11 * p1[4]);
				ab += wb * (b00 * p0[2] + b01 * p0[5] + b10 * p1[2] + b11 * p1[5]);
				ur += wr;
				ug += wg;
				ub += wb;
				any = 1;
				continue;
			}
		}
		b = skin_tap_bilinear(lm->irradiance, 3, lm->valid, w, h, tx, ty, a);
		if (b == 0.0f)
			continue;
		any = 1;
		ar += wr * a[0];
		ag += wg * a[1];
		ab += wb * a[2];
		ur += wr * b;
		ug += wg * b;
		ub += wb * b;
	}
	ar += acc4[0];
	ag += acc4[1];
	ab += acc4[2];
	ur += used4[0];
	ug += used4[1];
	ub += used4[2];
	any |= any4 > 0.0f;
	out[0] = ur > 0.0f ? ar / ur : 0.0f;
	out[1] = ug > 0.0f ? ag / ug : 0.0f;
	out[2] = ub > 0.0f ? ab / ub : 0.0f;
	return any;
}

/* Clamp-to-edge bilinear of the two-channel size plane at texel coordinates (x, y). */
static void size_at(const float *size, int w, int h, double x, double y, double floor_mm,
		    double *su, double *sv)
{
	double fx0 = floor(x), fy0 = floor(y), fx = x - fx0, fy = y - fy0, s[2] = { 0, 0 };
	int dx, dy, c;

	for (dy = 0; dy < 2; dy++)
		for (dx = 0; dx < 2; dx++) {
			double b = (dx ? fx : 1.0 - fx) * (dy ? fy : 1.0 - fy);
			int xx = (int)fx0 + dx, yy = (int)fy0 + dy;
			xx = xx < 0 ? 0 : xx >= w ? w - 1 : xx;
			yy = yy < 0 ? 0 : yy >= h ? h - 1 : yy;
			for (c = 0; c < 2; c++)
				s[c] += b * skin_size_mm(size[2 * ((size_t)yy * w + xx) + c], floor_mm);
		}
	*su = s[0];
	*sv = s[1];
}

/* The last stretch level: the smoothest there is. */
static const float *kernel_sizes(const struct skin_stretch *st)
{
	return st->level[st->nlevels - 1];
}

int skin_12tap_at(const struct skin_lightmap *lm, const struct skin_stretch *st, double scale_mm,
		  double size_floor_mm, double u, double v, float out[3])
{
	double x = u * lm->width - 0.5, y = (1.0 - v) * lm->height - 0.5, su, sv;
	/* the sizes clamp to the edge; the clamp keeps floor() in int range */
	double xs = x < -1.0 ? -1.0 : x > lm->width ? lm->width : x;
	double ys = y < -1.0 ? -1.0 : y > lm->height ? lm->height : y;

	out[0] = out[1] = out[2] = 0.0f;
	if (!isfinite(x) || !isfinite(y))
		return 0;
	size_at(kernel_sizes(st), st->width, st->height, xs, ys, size_floor_mm, &su, &sv);
	return taps_at(lm, x, y, su, sv, scale_mm, out);
}

/* One covered texel, sizes read at the texel itself. */
static void separate_texel(const struct skin_lightmap *lm, const float *size, double scale_mm,
			   double floor_mm, int x, int y, float out[3])
{
	size_t i = (size_t)y * lm->width + x;

	taps_at(lm, x, y, skin_size_mm(size[2 * i], floor_mm), skin_size_mm(size[2 * i + 1], floor_mm),
		scale_mm, out);
}

int skin_12tap_separate(const struct skin_lightmap *lm, const struct skin_stretch *st,
			double scale_mm, double size_floor_mm, int threads, float *out,
			struct error *err)
{
	const float *size = kernel_sizes(st);
	int y;

	if (st->width != lm->width || st->height != lm->height)
		return error_set(err, ERR_INVALID, "stretch map %dx%d does not match the lightmap %dx%d",
				 st->width, st->height, lm->width, lm->height);
	if (!(scale_mm > 0.0) || !isfinite(scale_mm))
		return error_set(err, ERR_INVALID, "invalid 12-tap scale %g mm", scale_mm);
	memset(out, 0, 3 * (size_t)lm->width * lm->height * sizeof(float));
	#pragma omp parallel for schedule(static) num_threads(skin_threads(threads))
	for (y = 0; y < lm->height; y++) {
		int x;
		for (x = 0; x < lm->width; x++)
			if (lm->covered[(size_t)y * lm->width + x])
				separate_texel(lm, size, scale_mm, size_floor_mm, x, y,
					       out + 3 * ((size_t)y * lm->width + x));
	}
	return skin_lightmap_pad_output(lm, out, 3, err);
}

/* RMSE over covered texels; row_sums holds one double per row. */
static double rmse_rows(const struct skin_lightmap *lm, const struct skin_stretch *st,
			double scale_mm, double size_floor_mm, const float *reference, int threads,
			double *row_sums)
{
	const float *size = kernel_sizes(st);
	double sum = 0.0;
	size_t count = 0, i, n = (size_t)lm->width * lm->height;
	int y;

	#pragma omp parallel for schedule(static) num_threads(skin_threads(threads))
	for (y = 0; y < lm->height; y++) {
		double s = 0.0;
		int x, c;
		for (x = 0; x < lm->width; x++) {
			size_t j = (size_t)y * lm->width + x;
			float o[3];
			if (!lm->covered[j])
				continue;
			separate_texel(lm, size, scale_mm, size_floor_mm, x, y, o);
			for (c = 0; c < 3; c++) {
				double d = (double)o[c] - reference[3 * j + c];
				s += d * d;
			}
		}
		row_sums[y] = s;
	}
	for (y = 0; y < lm->height; y++)	/* in order: the same sum for any thread count */
		sum += row_sums[y];
	for (i = 0; i < n; i++)
		count += lm->covered[i];
	return count ? sqrt(sum / (3.0 * (double)count)) : 0.0;
}

int skin_12tap_rmse(const struct skin_lightmap *lm, const struct skin_stretch *st,
		    double scale_mm, double size_floor_mm, const float *reference, int threads,
		    double *rmse, struct error *err)
{
	double *rows;

	if (st->width != lm->width || st->height != lm->height)
		return error_set(err, ERR_INVALID, "stretch map %dx%d does not match the lightmap %dx%d",
				 st->width, st->height, lm->width, lm->height);
	rows = malloc((size_t)lm->height * sizeof(double));
	if (!rows)
		return error_set(err, ERR_NOMEM, "out of memory for the 12-tap error");
	*rmse = rmse_rows(lm, st, scale_mm, size_floor_mm, reference, threads, rows);
	free(rows);
	return 0;
}

int skin_12tap_fit(const struct skin_lightmap *lm, const struct skin_stretch *st,
		   double size_floor_mm, const float *reference, double lo_mm, double hi_mm,
		   int threads, struct skin_12tap_fit *fit, struct error *err)
{
	/* Golden section: the bracket shrinks by 1/phi per evaluation. */
	const double invphi = 0.6180339887498949;
	double *rows, a, b, c1, c2, f1, f2;
	int j, best = 0;

	memset(fit, 0, sizeof(*fit));
	if (st->width != lm->width || st->height != lm->height)
		return error_set(err, ERR_INVALID, "stretch map %dx%d does not match the lightmap %dx%d",
				 st->width, st->height, lm->width, lm->height);
	if (!(lo_mm > 0.0) || !(hi_mm > lo_mm) || !isfinite(hi_mm))
		return error_set(err, ERR_INVALID, "invalid 12-tap scale range [%g, %g] mm", lo_mm, hi_mm);
	rows = malloc((size_t)lm->height * sizeof(double));
	if (!rows)
		return error_set(err, ERR_NOMEM, "out of memory for the 12-tap fit");
	for (j = 0; j < SKIN_12TAP_SWEEP; j++) {
		fit->sweep_mm[j] = lo_mm * pow(hi_mm / lo_mm, (double)j / (SKIN_12TAP_SWEEP - 1));
		fit->sweep_rmse[j] = rmse_rows(lm, st, fit->sweep_mm[j], size_floor_mm, reference,
					       threads, rows);
		if (fit->sweep_rmse[j] < fit->sweep_rmse[best])
			best = j;
	}
	fit->evaluations = SKIN_12TAP_SWEEP;
	fit->scale_mm = fit->sweep_mm[best];
	fit->rmse = fit->sweep_rmse[best];
	/* Refine in log(scale) between the sweep's neighbours of the best. */
	a = log(fit->sweep_mm[best > 0 ? best - 1 : 0]);
	b = log(fit->sweep_mm[best < SKIN_12TAP_SWEEP - 1 ? best + 1 : best]);
	c1 = b - invphi * (b - a);
	c2 = a + invphi * (b - a);
	f1 = rmse_rows(lm, st, exp(c1), size_floor_mm, reference, threads, rows);
	f2 = rmse_rows(lm, st, exp(c2), size_floor_mm, reference, threads, rows);
	fit->evaluations += 2;
	while (b - a > 1e-3) {		/* 0.1 % in scale */
		if (f1 < f2) {
			b = c2;
			c2 = c1;
			f2 = f1;
			c1 = b - invphi * (b - a);
			f1 = rmse_rows(lm, st, exp(c1), size_floor_mm, reference, threads, rows);
		} else {
			a = c1;
			c1 = c2;
			f1 = f2;
			c2 = a + invphi * (b - a);
			f2 = rmse_rows(lm, st, exp(c2), size_floor_mm, reference, threads, rows);
		}
		fit->evaluations++;
	}
	if (f1 < fit->rmse) {
		fit->rmse = f1;
		fit->scale_mm = exp(c1);
	}
	if (f2 < fit->rmse) {
		fit->rmse = f2;
		fit->scale_mm = exp(c2);
	}
	free(rows);
	return 0;
}
