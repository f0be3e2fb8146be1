/*
 * measure_sharpness.c - effective resolution of a map from its octave band
 * energies, and the normal map's fine-band slope.
 *
 * Band energies come from a pyramid of half-band low-pass filters: at each
 * level the residual (level minus its low-pass) holds the top octave of that
 * level, and its mean square over the masked texels is the variance the map
 * carries in that octave of the original.  Before the first level, texels
 * outside the mask are filled smoothly (pull-push) and JPEG block edges are
 * smoothed where they step more than the texture around them, so neither
 * gutters nor block artefacts enter a band.
 *
 * Cost: the full-resolution level is streamed through rings of rows (fill,
 * deblock, filter, residual and 2x decimation in one pass), so the only
 * full-size memory is the caller's; coarser levels are a third of that.
 * Every pass is O(texels), and every sum is taken per row and then added in
 * row order, so the result does not depend on the number of threads.
 */
#include <math.h>
#include <omp.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include "measure.h"

#define PI 3.14159265358979323846
#define MAX_BANDS 8
#define MIN_LEVEL_SIZE 16	/* the pyramid stops below this side length */
#define MIN_BAND_TEXELS 64	/* a band over fewer masked texels is not measured */
#define MIN_MAP_SIZE 64		/* three levels of at least MIN_LEVEL_SIZE */
#define NORMAL_MIN_Z 0.05f	/* slopes of steeper normals are clamped */
#define RING_ROWS 32		/* rows kept per ring: a power of two >= 2 * HB_RADIUS + 1 */
#define PARALLEL_TEXELS (1 << 21)	/* smaller passes run on one thread: starting and
					   joining threads costs more than they save */

static inline int clampi(int v, int lo, int hi)
{
	return v < lo ? lo : v > hi ? hi : v;
}

/* -- the plane measured ------------------------------------------------- */

/*
 * A plane read row by row: a float plane as given, or one slope (x/z or
 * y/z) of interleaved normals, computed as rows are asked for, so a normal
 * map needs no full-size slope buffer.
 */
struct plane_src {
	const float *plane;	/* w * h, or NULL */
	const float *xyz;	/* 3 * w * h normals when plane is NULL */
	int comp;		/* 0: x/z, 1: y/z */
	int w, h;
};

/* Row y of the plane: a pointer into it, or computed into buf (w floats). */
static const float *src_row(const struct plane_src *s, int y, float *buf)
{
	const float *n;
	int x;

	if (s->plane)
		return s->plane + (size_t)y * (size_t)s->w;
	n = s->xyz + 3 * (size_t)y * (size_t)s->w;
	#pragma omp simd
	for (x = 0; x < s->w; x++) {
		float z = n[3 * x + 2];

		/* NaN stays NaN (fmaxf would drop it): the caller reports it */
		z = z >= NORMAL_MIN_Z || z != z ? z : NORMAL_MIN_Z;
		buf[x] = n[3 * x + s->comp] / z;
	}
	return buf;
}

/* -- half-band pyramid ------------------------------------------------- */

/*
 * Half-band low-pass: h[0] = 1/2, h[n] = sinc(n/2)/2 for odd |n| <= 11,
 * zero for even n, Lanczos-windowed and normalised; it cuts at a quarter of
 * the sampling rate (response 0.99 at 0.2 cycles/texel, 0.5 at 0.25, 0.01 at
 * 0.3), so the residual keeps the top octave.  Only the centre and six odd
 * taps are non-zero: taps[0] = h[0], taps[i] = h[2i - 1].
 */
#define HB_RADIUS 11
#define HB_TAPS ((HB_RADIUS + 1) / 2 + 1)

static double sinc(double x)
{
	return fabs(x) < 1e-12 ? 1.0 : sin(PI * x) / (PI * x);
}

static void halfband_taps(float taps[HB_TAPS])
{
	double h[HB_TAPS], sum;
	int i;

	h[0] = 0.5;
	sum = h[0];
	for (i = 1; i < HB_TAPS; i++) {
		int n = 2 * i - 1;

		h[i] = 0.5 * sinc(n / 2.0) * sinc((double)n / (HB_RADIUS + 1));
		sum += 2.0 * h[i];
	}
	for (i = 0; i < HB_TAPS; i++)
		taps[i] = (float)(h[i] / sum);
}

/* Horizontal half-band pass of one row (interior vectorised, borders clamped). */
static void halfband_row(const float *row, int w, const float *taps, float *out)
{
	int x, i, lo = HB_RADIUS < w ? HB_RADIUS : w, hi = w - HB_RADIUS > lo ? w - HB_RADIUS : lo;

	for (x = 0; x < w; x++) {
		float sum;

		if (x == lo)
			x = hi;
		if (x >= w)
			break;
		sum = taps[0] * row[x];
		for (i = 1; i < HB_TAPS; i++)
			sum += taps[i] * (row[clampi(x - 2 * i + 1, 0, w - 1)] +
					  row[clampi(x + 2 * i - 1, 0, w - 1)]);
		out[x] = sum;
	}
	#pragma omp simd
	for (x = lo; x < hi; x++)
		out[x] = taps[0] * row[x] + taps[1] * (row[x - 1] + row[x + 1]) +
			 taps[2] * (row[x - 3] + row[x + 3]) + taps[3] * (row[x - 5] + row[x + 5]) +
			 taps[4] * (row[x - 7] + row[x + 7]) + taps[5] * (row[x - 9] + row[x + 9]) +
			 taps[6] * (row[x - 11] + row[x + 11]);
}

/* Vertical half-band pass at row y from a ring of horizontally filtered rows. */
static void halfband_column(const float *ring, int w, int h, int y, const float *taps, float *low)
{
	const float *centre = ring + (size_t)(y & (RING_ROWS - 1)) * (size_t)w;
	int x, i;

	#pragma omp simd
	for (x = 0; x < w; x++)
		low[x] = taps[0] * centre[x];
	for (i = 1; i < HB_TAPS; i++) {
		int ru = clampi(y - 2 * i + 1, 0, h - 1), rd = clampi(y + 2 * i - 1, 0, h - 1);
		const float *up = ring + (size_t)(ru & (RING_ROWS - 1)) * (size_t)w;
		const float *down = ring + (size_t)(rd & (RING_ROWS - 1)) * (size_t)w;
		float tap = taps[i];

		#pragma omp simd
		for (x = 0; x < w; x++)
			low[x] += tap * (up[x] + down[x]);
	}
}

/*
 * The residual g - low over the counted texels (m: 0/1 bytes, NULL = all)
 * into rows[2y] (sum of squares) and rows[2y + 1] (count); for even y, every
 * other texel of low into next and of the four children's counts into mnext.
 */
static void residual_and_decimate(const float *g, const float *low, const uint8_t *m,
				  const uint8_t *m1, int w, int h, int y, double *rows,
				  float *next, uint8_t *mnext)
{
	int nw = w / 2, x;
	double s = 0.0, c = 0.0;

	if (m) {
		#pragma omp simd reduction(+:s, c)
		for (x = 0; x < w; x++) {
			float r = g[x] - low[x], on = (float)m[x];

			s += (double)(on * r * r);
			c += on;
		}
	} else {
		#pragma omp simd reduction(+:s)
		for (x = 0; x < w; x++) {
			float r = g[x] - low[x];

			s += (double)(r * r);
		}
		c = w;
	}
	rows[2 * (size_t)y] = s;
	rows[2 * (size_t)y + 1] = c;
	if (y % 2 || y / 2 >= h / 2)
		return;
	for (x = 0; x < nw; x++)
		next[(size_t)(y / 2) * (size_t)nw + (size_t)x] = low[2 * x];
	if (m)
		for (x = 0; x < nw; x++)
			mnext[(size_t)(y / 2) * (size_t)nw + (size_t)x] =
				(uint8_t)(m[2 * x] & m[2 * x + 1] & m1[2 * x] & m1[2 * x + 1]);
}

static void sum_rows(const double *rows, int h, double *sum, size_t *count)
{
	int y;

	*sum = 0.0;
	*count = 0;
	for (y = 0; y < h; y++) {
		*sum += rows[2 * (size_t)y];
		*count += (size_t)rows[2 * (size_t)y + 1];
	}
}

/* Rows [y0, y1) of thread t of nt, in one contiguous band. */
static void thread_band(int h, int t, int nt, int *y0, int *y1)
{
	*y0 = (int)((long long)h * t / nt);
	*y1 = (int)((long long)h * (t + 1) / nt);
}

/*
 * A coarser pyramid level (cur is w x h in memory): each thread filters its
 * band of rows horizontally into a ring just ahead of the row it is on, and
 * vertically from the ring one row at a time.  ring: (RING_ROWS + 1) * w
 * floats per thread.
 */
static void pyramid_level(const float *cur, const uint8_t *m, int w, int h, float *ring,
			  int nthreads, float *next, uint8_t *mnext, double *rows)
{
	float taps[HB_TAPS];

	halfband_taps(taps);
	#pragma omp parallel num_threads(nthreads) if ((size_t)w * (size_t)h >= PARALLEL_TEXELS)
	{
		int t = omp_get_thread_num(), y0, y1, y, have;
		float *rg = ring + (size_t)t * (RING_ROWS + 1) * (size_t)w;
		float *low = rg + (size_t)RING_ROWS * (size_t)w;

		thread_band(h, t, omp_get_num_threads(), &y0, &y1);
		have = (y0 - HB_RADIUS > 0 ? y0 - HB_RADIUS : 0) - 1;
		for (y = y0; y < y1; y++) {
			int need = y + HB_RADIUS < h ? y + HB_RADIUS : h - 1;
			const uint8_t *mr = m ? m + (size_t)y * (size_t)w : NULL;

			while (have < need) {
				have++;
				halfband_row(cur + (size_t)have * (size_t)w, w, taps,
					     rg + (size_t)(have & (RING_ROWS - 1)) * (size_t)w);
			}
			halfband_column(rg, w, h, y, taps, low);
			residual_and_decimate(cur + (size_t)y * (size_t)w, low, mr,
					      mr && y + 1 < h ? mr + (size_t)w : mr, w, h, y, rows,
					      next, mnext);
		}
	}
}

/* -- JPEG blocks ------------------------------------------------------- */

/*
 * A baseline JPEG codes 8x8 blocks independently; at low quality the
 * quantised DC and low AC terms leave a step at every block edge, which a
 * band filter reads as fine detail (a 4x-upscaled face map saved at quality
 * 10 read 0.48 instead of 0.26 without this).  Blockiness is the mean
 * squared step across the 8-texel grid over the mean squared step elsewhere
 * (after Wang, Sheikh & Bovik 2002, "No-reference perceptual quality
 * assessment of JPEG compressed images"): about 1 for a map that never was a
 * JPEG.  It is reported; the deblocking below does not depend on it.
 */
#define JPEG_BLOCK 8

struct scan {
	double blockiness;
	double sum, count;	/* of the masked texels */
	int nonfinite;		/* a masked texel is NaN or Inf */
};

/* Masked sum, count and NaN/Inf of one row into acc[4..6]. */
static void scan_row_values(const float *r, const uint8_t *m, int w, double *acc)
{
	double sum = 0.0, count = 0.0, bad = 0.0;
	int x;

	#pragma omp simd reduction(+:sum, count, bad)
	for (x = 0; x < w; x++) {
		float on = m ? (float)(m[x] != 0) : 1.0f;
		float v = on > 0.0f ? r[x] : 0.0f;

		sum += v;
		count += on;
		bad += (v - v != 0.0f || v != v) ? 1.0 : 0.0;	/* Inf - Inf and NaN are NaN */
	}
	acc[4] += sum;
	acc[5] += count;
	acc[6] += bad;
}

/*
 * One pass over a plane: its blockiness and the masked texels' sum, count
 * and NaN/Inf.  rows: 8 doubles per row.
 */
static void scan_plane(const struct plane_src *src, const uint8_t *mask, float *bufs,
		       double *rows, struct scan *out)
{
	double edge = 0.0, inner = 0.0, nedge = 0.0, ninner = 0.0, bad = 0.0;
	int w = src->w, h = src->h, y;

	#pragma omp parallel if ((size_t)w * (size_t)h >= PARALLEL_TEXELS)
	{
		int t = omp_get_thread_num(), y0, y1, yy;
		float *b[2];
		const float *r, *r1;

		b[0] = bufs + 2 * (size_t)t * (size_t)w;
		b[1] = b[0] + w;
		thread_band(h, t, omp_get_num_threads(), &y0, &y1);
		r = y0 < y1 ? src_row(src, y0, b[0]) : NULL;
		for (yy = y0; yy < y1; yy++) {
			const uint8_t *m = mask ? mask + (size_t)yy * (size_t)w : NULL;
			double all = 0.0, at_edge = 0.0, nall = 0.0, nat = 0.0, *acc = rows + 8 * (size_t)yy;
			int x, row_edge = yy % JPEG_BLOCK == JPEG_BLOCK - 1;

			memset(acc, 0, 8 * sizeof(double));
			scan_row_values(r, m, w, acc);
			/* steps right (x to x + 1) from every texel with both ends masked */
			#pragma omp simd reduction(+:all, nall)
			for (x = 0; x < w - 1; x++) {
				float on = m ? (float)(m[x] & m[x + 1]) : 1.0f;
				float dx = r[x + 1] - r[x];

				all += (double)(on * dx * dx);
				nall += on;
			}
			for (x = JPEG_BLOCK - 1; x < w - 1; x += JPEG_BLOCK) {
				float on = m ? (float)(m[x] & m[x + 1]) : 1.0f;
				float dx = r[x + 1] - r[x];

				at_edge += (double)(on * dx * dx);
				nat += on;
			}
			acc[0] = all - at_edge;
			acc[1] = at_edge;
			acc[2] = nall - nat;
			acc[3] = nat;
			if (yy + 1 < h) {
				/* steps down; the row below goes in the buffer the row above is not in */
				r1 = src_row(src, yy + 1, r == b[0] ? b[1] : b[0]);
				all = nall = 0.0;
				#pragma omp simd reduction(+:all, nall)
				for (x = 0; x < w; x++) {
					float on = m ? (float)(m[x] & m[x + (size_t)w]) : 1.0f;
					float dy = r1[x] - r[x];

					all += (double)(on * dy * dy);
					nall += on;
				}
				acc[row_edge] += all;
				acc[2 + row_edge] += nall;
				r = r1;
			}
		}
	}
	memset(out, 0, sizeof(*out));
	for (y = 0; y < h; y++) {
		const double *acc = rows + 8 * (size_t)y;

		inner += acc[0];
		edge += acc[1];
		ninner += acc[2];
		nedge += acc[3];
		out->sum += acc[4];
		out->count += acc[5];
		bad += acc[6];
	}
	out->nonfinite = bad > 0.0;
	out->blockiness = nedge > 0.0 && ninner > 0.0 && inner > 0.0 ? (edge / nedge) / (inner / ninner) : 1.0;
}

/*
 * Deblocking: at each block edge the step in excess of the gradients either
 * side, less twice the same measure at the middle of the two blocks (the
 * texture's own activity there; a soft threshold as in wavelet shrinkage,
 * Donoho 1995), is spread as a ramp over the four texels each side.  A
 * textured edge that steps no more than its blocks' interiors stays as it
 * is; the flat steps of an over-compressed map go.  Vertical edges are
 * deblocked along each row, then horizontal edges from those rows, each
 * edge from the rows as they were before any horizontal edge was touched,
 * so a row can be deblocked from its neighbours alone.
 */
#define DEBLOCK_ACTIVITY 2.0f
static const float deblock_ramp[4] = { 0.4375f, 0.3125f, 0.1875f, 0.0625f };

/* Step between p[-stride] and p[0] beyond the mean gradient either side. */
static inline float step_excess(const float *p, ptrdiff_t stride)
{
	return (p[0] - p[-stride]) - 0.5f * ((p[-stride] - p[-2 * stride]) + (p[stride] - p[0]));
}

static inline float shrink(float e, float t)
{
	return e > t ? e - t : e < -t ? e + t : 0.0f;
}

/* Correction of a block edge whose excess step is at c (neighbours at +-stride). */
static inline float edge_correction(const float *c, ptrdiff_t stride)
{
	float a = fabsf(step_excess(c - JPEG_BLOCK / 2 * stride, stride));
	float b = fabsf(step_excess(c + JPEG_BLOCK / 2 * stride, stride));

	return shrink(step_excess(c, stride), DEBLOCK_ACTIVITY * (a > b ? a : b));
}

/* out = row with its vertical block edges deblocked (corrections from row). */
static void deblock_row(const float *row, int w, float *out)
{
	int x, i;

	memcpy(out, row, (size_t)w * sizeof(float));
	for (x = JPEG_BLOCK; x + JPEG_BLOCK / 2 + 1 < w; x += JPEG_BLOCK) {
		float e = edge_correction(row + x, 1);

		for (i = 0; i < 4; i++) {
			out[x - 1 - i] += e * deblock_ramp[i];
			out[x + i] -= e * deblock_ramp[i];
		}
	}
}

/*
 * The horizontal block edge whose ramp covers row y: edge row B (a multiple
 * of 8) covers rows B - 4 .. B + 3; -1 when y is near none (top and bottom
 * of the map).  *sign_i: +i + 1 above the edge (rows B - 1 - i), -(i + 1)
 * below it (rows B + i).
 */
static int edge_of_row(int y, int h, int *sign_i)
{
	int b = (y + JPEG_BLOCK / 2) / JPEG_BLOCK * JPEG_BLOCK;

	if (b < JPEG_BLOCK || b + JPEG_BLOCK / 2 + 1 >= h)
		return -1;
	*sign_i = y >= b ? -(y - b + 1) : b - y;
	return b;
}

/* -- gutters ----------------------------------------------------------- */

/*
 * Pull-push fill (Gortler et al. 1996, "The Lumigraph", sec. 3.4): texels
 * outside the mask get a smooth blend of the masked texels around them, so
 * the band filters see no edge where an island meets its gutter.  The pull
 * averages masked texels 2x2 up to 1x1, the push blends each level's gaps
 * with the bilinear-upsampled coarser level down to level 1; level 0 takes
 * its gaps from level 1 as its rows are streamed (fill_row).
 */
struct pp_level {
	int w, h;
	float *v, *wt;
};

#define PP_MAX_LEVELS 32

/* Bilinear sample of level b at the centre of texel (x, y) of the level above it (2x finer). */
static inline float upsample_at(const struct pp_level *b, int x, int y)
{
	int x0 = x % 2 ? (x - 1) / 2 : x / 2 - 1, y0 = y % 2 ? (y - 1) / 2 : y / 2 - 1;
	float tx = x % 2 ? 0.25f : 0.75f, ty = y % 2 ? 0.25f : 0.75f;
	int xa = clampi(x0, 0, b->w - 1), xb = clampi(x0 + 1, 0, b->w - 1);
	const float *ra = b->v + (size_t)clampi(y0, 0, b->h - 1) * (size_t)b->w;
	const float *rb = b->v + (size_t)clampi(y0 + 1, 0, b->h - 1) * (size_t)b->w;

	return (1 - ty) * ((1 - tx) * ra[xa] + tx * ra[xb]) + ty * ((1 - tx) * rb[xa] + tx * rb[xb]);
}

static void pp_release(struct pp_level *lv, int n)
{
	int k;

	for (k = 0; k < n; k++) {
		free(lv[k].v);
		free(lv[k].wt);
	}
}

/*
 * Pulls the masked plane up to 1x1 and pushes back down to level 1.
 * lv[0] is level 1 (half size), lv[n-1] is 1x1; returns n, or -1 when out
 * of memory.  bufs: 2 * w floats per thread.
 */
static int pull_push(const struct plane_src *src, const uint8_t *mask, float *bufs,
		     struct pp_level *lv)
{
	int w = src->w, h = src->h, n, k, y;

	lv[0].w = (w + 1) / 2;
	lv[0].h = (h + 1) / 2;
	lv[0].v = malloc((size_t)lv[0].w * (size_t)lv[0].h * sizeof(float));
	lv[0].wt = malloc((size_t)lv[0].w * (size_t)lv[0].h * sizeof(float));
	n = 1;
	if (!lv[0].v || !lv[0].wt)
		goto nomem;
	#pragma omp parallel for schedule(static) if ((size_t)w * (size_t)h >= PARALLEL_TEXELS)
	for (y = 0; y < lv[0].h; y++) {
		float *b0 = bufs + 2 * (size_t)omp_get_thread_num() * (size_t)w;
		int ya = 2 * y, yb = 2 * y + 1 < h ? 2 * y + 1 : 2 * y, x;
		const float *ra = src_row(src, ya, b0), *rb = src_row(src, yb, b0 + w);
		const uint8_t *ma = mask + (size_t)ya * (size_t)w, *mb = mask + (size_t)yb * (size_t)w;

		for (x = 0; x < lv[0].w; x++) {
			int xa = 2 * x, xb = 2 * x + 1 < w ? 2 * x + 1 : 2 * x;
			float sw = 0.0f, sv = 0.0f;

			/* odd edges count their last texel once */
			sw += ma[xa] ? 1.0f : 0.0f;
			sv += ma[xa] ? ra[xa] : 0.0f;
			if (xb != xa) {
				sw += ma[xb] ? 1.0f : 0.0f;
				sv += ma[xb] ? ra[xb] : 0.0f;
			}
			if (yb != ya) {
				sw += mb[xa] ? 1.0f : 0.0f;
				sv += mb[xa] ? rb[xa] : 0.0f;
				if (xb != xa) {
					sw += mb[xb] ? 1.0f : 0.0f;
					sv += mb[xb] ? rb[xb] : 0.0f;
				}
			}
			lv[0].v[(size_t)y * (size_t)lv[0].w + (size_t)x] = sw > 0.0f ? sv / sw : 0.0f;
			lv[0].wt[(size_t)y * (size_t)lv[0].w + (size_t)x] = sw < 1.0f ? sw : 1.0f;
		}
	}
	while ((lv[n - 1].w > 1 || lv[n - 1].h > 1) && n < PP_MAX_LEVELS) {
		struct pp_level *a = &lv[n - 1], *b = &lv[n];

		b->w = (a->w + 1) / 2;
		b->h = (a->h + 1) / 2;
		b->v = malloc((size_t)b->w * (size_t)b->h * sizeof(float));
		b->wt = malloc((size_t)b->w * (size_t)b->h * sizeof(float));
		n++;
		if (!b->v || !b->wt)
			goto nomem;
		for (y = 0; y < b->h; y++) {
			int x;

			for (x = 0; x < b->w; x++) {
				double sv = 0.0, sw = 0.0;
				int dx, dy;

				for (dy = 0; dy < 2; dy++)
					for (dx = 0; dx < 2; dx++) {
						int sx = 2 * x + dx, sy = 2 * y + dy;
						size_t j;

						if (sx >= a->w || sy >= a->h)
							continue;
						j = (size_t)sy * (size_t)a->w + (size_t)sx;
						sv += (double)a->v[j] * a->wt[j];
						sw += a->wt[j];
					}
				b->v[(size_t)y * (size_t)b->w + (size_t)x] = sw > 0.0 ? (float)(sv / sw) : 0.0f;
				b->wt[(size_t)y * (size_t)b->w + (size_t)x] = sw < 1.0 ? (float)sw : 1.0f;
			}
		}
	}
	for (k = n - 2; k >= 0; k--) {
		struct pp_level *a = &lv[k];

		#pragma omp parallel for schedule(static) if ((size_t)a->w * (size_t)a->h >= PARALLEL_TEXELS)
		for (y = 0; y < a->h; y++) {
			int x;

			for (x = 0; x < a->w; x++) {
				size_t j = (size_t)y * (size_t)a->w + (size_t)x;

				if (a->wt[j] < 1.0f)
					a->v[j] = a->wt[j] * a->v[j] +
						  (1.0f - a->wt[j]) * upsample_at(&lv[k + 1], x, y);
			}
		}
	}
	return n;
nomem:
	pp_release(lv, n);
	return -1;
}

/* Row y of the map with its gaps filled from pushed level 1 (fill1 NULL: no mask). */
static const float *fill_row(const struct plane_src *src, const uint8_t *mask,
			     const struct pp_level *fill1, int y, float *buf, float *out)
{
	const float *r = src_row(src, y, buf);
	const uint8_t *m;
	int x;

	if (!fill1)
		return r;
	m = mask + (size_t)y * (size_t)src->w;
	for (x = 0; x < src->w; x++)
		out[x] = m[x] ? r[x] : upsample_at(fill1, x, y);
	return out;
}

/* Counting mask at level 0 (0/1): texels whose 3x3 neighbourhood is masked. */
static void counted_row(const uint8_t *mask, int w, int h, int y, uint8_t *out)
{
	const uint8_t *a = mask + (size_t)(y > 0 ? y - 1 : 0) * (size_t)w;
	const uint8_t *b = mask + (size_t)y * (size_t)w;
	const uint8_t *c = mask + (size_t)(y + 1 < h ? y + 1 : y) * (size_t)w;
	int x;

	for (x = 0; x < w; x++) {
		int l = x > 0 ? x - 1 : 0, r = x + 1 < w ? x + 1 : x;

		out[x] = (uint8_t)(a[l] && a[x] && a[r] && b[l] && b[x] && b[r] && c[l] && c[x] && c[r]);
	}
}

/* -- level 0, streamed -------------------------------------------------- */

/*
 * Per-thread rings for level 0: filled rows deblocked along themselves (the
 * horizontal edges read up to 9 rows either side of the row they prepare),
 * prepared rows (fully deblocked), their horizontal half-band pass, one
 * low-pass row (also scratch for a filled row), the
 * correction row of the current horizontal block edge, two source row
 * buffers and two counting-mask rows.
 */
struct level0_ws {
	float *filled, *prepared, *hpass, *low, *edge, *buf;
	uint8_t *m0, *m1;
	int edge_row;
};
#define LEVEL0_FLOATS(w) ((size_t)(3 * RING_ROWS + 4) * (size_t)(w))

static void level0_ws_init(struct level0_ws *ws, float *f, uint8_t *b, int w)
{
	ws->filled = f;
	ws->prepared = f + (size_t)RING_ROWS * (size_t)w;
	ws->hpass = f + 2 * (size_t)RING_ROWS * (size_t)w;
	ws->low = f + 3 * (size_t)RING_ROWS * (size_t)w;
	ws->edge = ws->low + w;
	ws->buf = ws->edge + w;
	ws->m0 = b;
	ws->m1 = b + w;
	ws->edge_row = -1;
}

static float *ring_row(float *ring, int w, int y)
{
	return ring + (size_t)(y & (RING_ROWS - 1)) * (size_t)w;
}

/*
 * Prepares row p: the filled ring holds rows already deblocked along
 * themselves (vertical block edges); this adds the horizontal edges'
 * correction, computed from those rows p - 9 .. p + 9, as a 2-D pass of
 * rows then columns would.
 */
static void prepare_row(struct level0_ws *ws, int w, int h, int p)
{
	float *out = ring_row(ws->prepared, w, p);
	int sign_i, b = edge_of_row(p, h, &sign_i), x;

	memcpy(out, ring_row(ws->filled, w, p), (size_t)w * sizeof(float));
	if (b < 0)
		return;
	if (ws->edge_row != b) {
		/* excess steps across edge row b, from rows b - 6 .. b + 5 (as edge_correction) */
		const float *r[12];
		int k;

		for (k = 0; k < 12; k++)
			r[k] = ring_row(ws->filled, w, b - 6 + k);
		#pragma omp simd
		for (x = 0; x < w; x++) {
			float above = fabsf((r[2][x] - r[1][x]) - 0.5f * ((r[1][x] - r[0][x]) + (r[3][x] - r[2][x])));
			float at = (r[6][x] - r[5][x]) - 0.5f * ((r[5][x] - r[4][x]) + (r[7][x] - r[6][x]));
			float below = fabsf((r[10][x] - r[9][x]) - 0.5f * ((r[9][x] - r[8][x]) + (r[11][x] - r[10][x])));

			ws->edge[x] = shrink(at, DEBLOCK_ACTIVITY * (above > below ? above : below));
		}
		ws->edge_row = b;
	}
	{
		float wt = sign_i > 0 ? deblock_ramp[sign_i - 1] : -deblock_ramp[-sign_i - 1];

		#pragma omp simd
		for (x = 0; x < w; x++)
			out[x] += wt * ws->edge[x];
	}
}

/*
 * Level 0: fill, deblock, half-band filter, residual energy over the
 * counted texels and decimation into level 1 (next, mnext), streamed row by
 * row; each thread warms its rings up from rows above its band.
 */
static void level0(const struct plane_src *src, const uint8_t *mask, const struct pp_level *fill1,
		   float *ws_floats, uint8_t *ws_bytes, int nthreads, float *next, uint8_t *mnext,
		   double *rows)
{
	int w = src->w, h = src->h;
	float taps[HB_TAPS];

	halfband_taps(taps);
	#pragma omp parallel num_threads(nthreads) if ((size_t)w * (size_t)h >= PARALLEL_TEXELS)
	{
		int t = omp_get_thread_num(), y0, y1, y, fhave, phave;
		struct level0_ws ws;

		level0_ws_init(&ws, ws_floats + (size_t)t * LEVEL0_FLOATS(w),
			       ws_bytes + 2 * (size_t)t * (size_t)w, w);
		thread_band(h, t, omp_get_num_threads(), &y0, &y1);
		phave = (y0 - HB_RADIUS > 0 ? y0 - HB_RADIUS : 0) - 1;
		fhave = (phave + 1 - 9 > 0 ? phave + 1 - 9 : 0) - 1;
		for (y = y0; y < y1; y++) {
			int pneed = y + HB_RADIUS < h ? y + HB_RADIUS : h - 1;

			while (phave < pneed) {
				int p = phave + 1, fneed = p + 9 < h ? p + 9 : h - 1;

				while (fhave < fneed) {
					float *dst = ring_row(ws.filled, w, ++fhave);

					deblock_row(fill_row(src, mask, fill1, fhave, ws.buf, ws.low), w, dst);
				}
				prepare_row(&ws, w, h, p);
				halfband_row(ring_row(ws.prepared, w, p), w, taps, ring_row(ws.hpass, w, p));
				phave = p;
			}
			halfband_column(ws.hpass, w, h, y, taps, ws.low);
			if (mask) {
				counted_row(mask, w, h, y, ws.m0);
				if (y % 2 == 0 && y + 1 < h)
					counted_row(mask, w, h, y + 1, ws.m1);
			}
			residual_and_decimate(ring_row(ws.prepared, w, y), ws.low, mask ? ws.m0 : NULL,
					      ws.m1, w, h, y, rows, next, mnext);
		}
	}
}

/* -- band energies ----------------------------------------------------- */

struct bands {
	double energy[MAX_BANDS];	/* summed over planes */
	int nbands;
	double blockiness;		/* mean over planes */
	double mean;			/* of the masked texels, over planes */
	double count;			/* masked texels per plane */
	int nonfinite;			/* some masked texel is NaN or Inf */
};

/*
 * energy[b] (summed over the planes) is the mean square, over the counted
 * texels of level b, of level b minus its half-band low-pass.  At most
 * max_bands bands.
 */
static int band_energies(const struct plane_src *planes, int nplanes, const uint8_t *mask,
			 int max_bands, struct bands *out, struct error *err)
{
	int w = planes[0].w, h = planes[0].h, nthreads = omp_get_max_threads(), p, b, ret = -1;
	size_t n1 = (size_t)(w / 2) * (size_t)(h / 2);
	float *cur = malloc((n1 + 1) * sizeof(float)), *next = malloc((n1 / 4 + 1) * sizeof(float));
	float *wsf = malloc(LEVEL0_FLOATS(w) * (size_t)nthreads * sizeof(float));
	uint8_t *wsb = malloc(2 * (size_t)w * (size_t)nthreads);
	uint8_t *m = mask ? malloc(n1 + 1) : NULL, *mnext = mask ? malloc(n1 / 4 + 1) : NULL;
	double *rows = malloc((size_t)h * 8 * sizeof(double));
	struct pp_level lv[PP_MAX_LEVELS];
	int nlv = 0;

	memset(out, 0, sizeof(*out));
	if (!cur || !next || !wsf || !wsb || (mask && (!m || !mnext)) || !rows) {
		error_set(err, ERR_NOMEM, "out of memory measuring a %dx%d map", w, h);
		goto cleanup;
	}
	out->nbands = max_bands;
	for (p = 0; p < nplanes; p++) {
		int lw = w, lh = h;
		struct scan sc;

		scan_plane(&planes[p], mask, wsf, rows, &sc);
		out->blockiness += sc.blockiness / nplanes;
		out->mean += sc.count > 0.0 ? sc.sum / sc.count / nplanes : 0.0;
		out->count = sc.count;
		if (sc.nonfinite || !(sc.count > 0.0)) {
			/* nothing to filter: the caller reports which */
			out->nonfinite |= sc.nonfinite;
			out->nbands = 0;
			ret = 0;
			goto cleanup;
		}
		pp_release(lv, nlv);
		nlv = 0;
		if (mask && (nlv = pull_push(&planes[p], mask, wsf, lv)) < 0) {
			nlv = 0;
			error_set(err, ERR_NOMEM, "out of memory filling the gutters of a %dx%d map", w, h);
			goto cleanup;
		}
		for (b = 0; b < max_bands; b++) {
			size_t count;
			double sum;
			float *swap;

			if (lw < MIN_LEVEL_SIZE || lh < MIN_LEVEL_SIZE)
				break;
			if (b == 0)
				level0(&planes[p], mask, mask ? &lv[0] : NULL, wsf, wsb, nthreads,
				       cur, m, rows);
			else
				pyramid_level(cur, m, lw, lh, wsf, nthreads, next, mnext, rows);
			sum_rows(rows, lh, &sum, &count);
			if (count < MIN_BAND_TEXELS)
				break;
			out->energy[b] += sum / (double)count;
			lw /= 2;
			lh /= 2;
			if (b > 0) {
				swap = cur;
				cur = next;
				next = swap;
				if (m)
					memcpy(m, mnext, (size_t)lw * (size_t)lh);
			}
		}
		/* the level-1 buffer has to be 'cur' again for the next plane */
		if (b > 1 && (b - 1) % 2) {
			float *swap = cur;

			cur = next;
			next = swap;
		}
		if (b < out->nbands)
			out->nbands = b;
	}
	ret = 0;
cleanup:
	pp_release(lv, nlv);
	free(cur);
	free(next);
	free(wsf);
	free(wsb);
	free(m);
	free(mnext);
	free(rows);
	return ret;
}

/*
 * Effective resolution from the band energies.  A map band-limited at
 * 2^-m of its Nyquist frequency keeps only part of each octave above the
 * cut; the missing fractions of the top two octaves add up to m, and the
 * effective resolution is 2^-m (0.25 .. 1).
 *
 * What an octave should hold is predicted from the one below it: rho times
 * its energy.  Natural textures' power spectra fall about as 1/f^2 (equal
 * energy per octave, rho = 1; Field 1987, van der Schaaf & van Hateren
 * 1996) and clean step edges on flat ground as 1/f^3 (rho = 1/2); only the
 * edges' 1/2 is asked, so a base colour of crisp decals on flat paint (the
 * WaterBottle's) is not called blurry.  Octave 1 is judged against octave
 * 2; octave 0 against octave 1 or, when octave 1 is itself short, against
 * what octave 2 predicts for it, so one short octave neither lowers the bar
 * for the next nor hides a full one above it.  Octave b's fill is
 * min(1, E[b] / prediction) and 1 - fill is its missing fraction.  When
 * octave 2 or 3 is itself nearly empty next to the one below, the map is
 * blurred beyond a quarter of its resolution and reads 0.25.
 */
#define REFERENCE_BAND 2	/* top octaves judged from this one: 0 and 1 */
#define EDGE_RATIO 0.5		/* E[b] / E[b + 1] of step edges (power ~ 1/f^3) */
#define EMPTY_RATIO 0.1		/* an octave this short next to the one below is empty */

static double effective_resolution(const double *e, int nbands)
{
	double missing = 0.0, expect = EDGE_RATIO * e[REFERENCE_BAND];
	int b;

	for (b = REFERENCE_BAND; b + 1 < nbands && b < REFERENCE_BAND + 2; b++)
		if (!(e[b] >= EMPTY_RATIO * e[b + 1]))
			return 0.25;
	for (b = REFERENCE_BAND - 1; b >= 0; b--) {
		double fill = expect > 0.0 ? e[b] / expect : 1.0;

		missing += fill >= 1.0 ? 0.0 : 1.0 - fill;
		expect = EDGE_RATIO * (e[b] > expect ? e[b] : expect);
	}
	return pow(2.0, -missing);
}

/* -- entry points ------------------------------------------------------ */

static int check_plane_args(const void *p, int w, int h, const char *what, struct error *err)
{
	if (!p || w <= 0 || h <= 0)
		return error_set(err, ERR_INVALID, "cannot measure %s of an empty %dx%d map",
				 what, w, h);
	if (w < MIN_MAP_SIZE || h < MIN_MAP_SIZE)
		return error_set(err, ERR_FORMAT, "cannot measure %s of a %dx%d map: "
				 "it needs at least %dx%d texels", what, w, h,
				 MIN_MAP_SIZE, MIN_MAP_SIZE);
	return 0;
}

/* NaN/Inf or an empty mask found by the scan, as an error; 0 if neither. */
static int scan_error(const struct bands *bands, const char *what, struct error *err)
{
	if (bands->nonfinite)
		return error_set(err, ERR_FORMAT, "cannot measure %s: the map holds NaN or Inf", what);
	if (!(bands->count > 0.0))
		return error_set(err, ERR_FORMAT, "cannot measure %s: no texel is inside the mask",
				 what);
	return 0;
}

static int sharpness_of_planes(const struct plane_src *planes, int nplanes, const uint8_t *mask,
			       const char *what, struct sharpness_result *out, struct error *err)
{
	struct bands bands;
	double total = 0.0;
	int b;

	if (band_energies(planes, nplanes, mask, MAX_BANDS, &bands, err) ||
	    scan_error(&bands, what, err))
		return -1;
	if (bands.nbands < REFERENCE_BAND + 1)
		return error_set(err, ERR_FORMAT, "cannot measure %s: the mask's islands are too "
				 "small (too few texels at 1/%d of the map's resolution)", what,
				 1 << bands.nbands);
	for (b = 0; b <= REFERENCE_BAND; b++)
		total += bands.energy[b];
	/* flat: nothing above float rounding of the mean level */
	if (!(total > 1e-12 * (bands.mean * bands.mean + 1e-12)))
		return error_set(err, ERR_FORMAT, "cannot measure %s: the map is flat", what);
	out->nbands = bands.nbands;
	for (b = 0; b < MAX_BANDS; b++)
		out->band_energy[b] = b < bands.nbands ? bands.energy[b] : 0.0;
	out->blockiness = bands.blockiness;
	out->effective_resolution = effective_resolution(bands.energy, bands.nbands);
	return 0;
}

int measure_sharpness(const float *lum, int w, int h, const uint8_t *mask,
		      struct sharpness_result *out, struct error *err)
{
	struct plane_src plane = { lum, NULL, 0, w, h };

	memset(out, 0, sizeof(*out));
	if (check_plane_args(lum, w, h, "sharpness", err))
		return -1;
	return sharpness_of_planes(&plane, 1, mask, "sharpness", out, err);
}

int measure_normal_sharpness(const float *xyz, int w, int h, const uint8_t *mask,
			     struct sharpness_result *out, struct error *err)
{
	struct plane_src slopes[2] = { { NULL, xyz, 0, w, h }, { NULL, xyz, 1, w, h } };

	memset(out, 0, sizeof(*out));
	if (check_plane_args(xyz, w, h, "normal map sharpness", err))
		return -1;
	return sharpness_of_planes(slopes, 2, mask, "normal map sharpness", out, err);
}

/*
 * Detail strength: RMS of the top-octave slope vector, sqrt(E0(x/z) +
 * E0(y/z)), in slope units (tan of the tilt).  Blurring or upscaling a
 * normal map removes it; a flat normal map has 0.
 */
int measure_normal_detail(const float *xyz, int w, int h, const uint8_t *mask,
			  double *strength, struct error *err)
{
	struct plane_src slopes[2] = { { NULL, xyz, 0, w, h }, { NULL, xyz, 1, w, h } };
	struct bands bands;

	*strength = 0.0;
	if (check_plane_args(xyz, w, h, "normal detail", err) ||
	    band_energies(slopes, 2, mask, 1, &bands, err) ||
	    scan_error(&bands, "normal detail", err))
		return -1;
	if (bands.nbands < 1)
		return error_set(err, ERR_FORMAT, "cannot measure normal detail: too few texels "
				 "inside the mask");
	*strength = sqrt(bands.energy[0]);
	return 0;
}
