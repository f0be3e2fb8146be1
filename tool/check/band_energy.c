/*
 * band_energy.c - the octave band energies (see band_energy.h).
 *
 * Cost: the full-resolution level is streamed through rings of rows (fill,
 * deblock, filter, residuals and 2x decimation in one pass), so the only
 * full-size memory is the caller's; coarser levels are a third of that.
 * Every pass is O(texels), and every sum is taken per row (and per tile
 * column) and then added in row order, so the result does not depend on
 * the number of threads.
 */
#include <math.h>
#include <omp.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include "check/band_energy.h"
#include "check/deblock.h"
#include "check/pull_push.h"

#define PI 3.14159265358979323846
#define RING_ROWS 32		/* rows kept per ring: a power of two >= 2 * HB_RADIUS + 1 */

/* -- half-band filters ------------------------------------------------- */

/*
 * Half-band low-pass: h[0] = 1/2, h[n] = sinc(n/2)/2 for odd |n| <= 11,
 * zero for even n, Lanczos-windowed and normalised; it cuts at a quarter of
 * the sampling rate (response 0.99 at 0.2 cycles/texel, 0.5 at 0.25, 0.01 at
 * 0.3), so the residual keeps the top octave.  Only the centre and six odd
 * taps are non-zero: taps[0] = h[0], taps[i] = h[2i - 1].
 */
#define HB_RADIUS 11
#define HB_TAPS ((HB_RADIUS + 1) / 2 + 1)
_Static_assert(HB_TAPS == 7, "halfband_column spells out the six tap pairs");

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
			sum += taps[i] * (row[plane_clampi(x - 2 * i + 1, 0, w - 1)] +
					  row[plane_clampi(x + 2 * i - 1, 0, w - 1)]);
		out[x] = sum;
	}
	{
		/* the taps in locals: a store to out may alias them, and would reload them per texel */
		const float t0 = taps[0], t1 = taps[1], t2 = taps[2], t3 = taps[3], t4 = taps[4];
		const float t5 = taps[5], t6 = taps[6];

		#pragma omp simd
		for (x = lo; x < hi; x++)
			out[x] = t0 * row[x] + t1 * (row[x - 1] + row[x + 1]) + t2 * (row[x - 3] + row[x + 3]) +
				 t3 * (row[x - 5] + row[x + 5]) + t4 * (row[x - 7] + row[x + 7]) +
				 t5 * (row[x - 9] + row[x + 9]) + t6 * (row[x - 11] + row[x + 11]);
	}
}

/*
 * Vertical half-band pass at row y of rows held at base + (r & rmask) * w:
 * a ring (rmask = RING_ROWS - 1) or a whole plane (rmask = -1).  Each
 * texel adds its taps' terms in float, centre first and then outwards,
 * as a pass per tap over the row did; one pass keeps the sum in a
 * register instead of storing and reading the row back per tap.
 */
static void halfband_column(const float *base, int rmask, int w, int h, int y, const float *taps,
			    float *low)
{
	const float *c = base + (size_t)(y & rmask) * (size_t)w, *up[HB_TAPS], *down[HB_TAPS];
	int x, i;

	for (i = 1; i < HB_TAPS; i++) {
		int ru = plane_clampi(y - 2 * i + 1, 0, h - 1), rd = plane_clampi(y + 2 * i - 1, 0, h - 1);

		up[i] = base + (size_t)(ru & rmask) * (size_t)w;
		down[i] = base + (size_t)(rd & rmask) * (size_t)w;
	}
	{
		/* the taps and rows in locals: a store to low may alias them, and would reload them per texel */
		const float t0 = taps[0], t1 = taps[1], t2 = taps[2], t3 = taps[3], t4 = taps[4];
		const float t5 = taps[5], t6 = taps[6];
		const float *u1 = up[1], *u2 = up[2], *u3 = up[3], *u4 = up[4], *u5 = up[5], *u6 = up[6];
		const float *d1 = down[1], *d2 = down[2], *d3 = down[3], *d4 = down[4], *d5 = down[5];
		const float *d6 = down[6];

		#pragma omp simd
		for (x = 0; x < w; x++) {
			float v = t0 * c[x];

			v += t1 * (u1[x] + d1[x]);
			v += t2 * (u2[x] + d2[x]);
			v += t3 * (u3[x] + d3[x]);
			v += t4 * (u4[x] + d4[x]);
			v += t5 * (u5[x] + d5[x]);
			v += t6 * (u6[x] + d6[x]);
			low[x] = v;
		}
	}
}

static float *ring_row(float *ring, int w, int y)
{
	return ring + (size_t)(y & (RING_ROWS - 1)) * (size_t)w;
}

/* -- residuals --------------------------------------------------------- */

/*
 * Per-row sums, ROW_SLOTS + 2 per tile column: the 2-D residual's sum of
 * squares and count, the u and v residuals' sums of squares, then each tile
 * column's 2-D sum of squares and count.
 */
#define ROW_SLOTS 4

/* One level's geometry: its size, its tiles' side (0: not followed) and the row stride. */
struct level_geom {
	int w, h;
	int tile, ntx;
	size_t stride;
};

/*
 * Each tile column's sum of squares of the 2-D residual and count over
 * row g's counted texels, into acc[2 k] and acc[2 k + 1].  A tile's sums
 * add its texels in order from 0.0, as a loop per tile did; the tiles are
 * only taken side by side (texel i of every tile, then i + 1), so their
 * sums do not wait on one another: the same bits.  The last tile may be
 * short (the map's width not a multiple of the tile): its texels past the
 * edge add nothing, as they were never added.
 */
static void tile_sums(const struct level_geom *lg, const float *g, const float *low, const uint8_t *m,
		      double *acc)
{
	int w = lg->w, tile = lg->tile, ntx = lg->ntx, i, k;

	for (k = 0; k < ntx; k++)
		acc[2 * k] = acc[2 * k + 1] = 0.0;
	for (i = 0; i < tile; i++)
		for (k = 0; k < ntx; k++) {
			int x = k * tile + i;
			float on, r;

			if (x >= w)
				continue;
			on = m ? (float)m[x] : 1.0f;
			r = g[x] - low[x];
			acc[2 * k] += (double)(on * r * r);
			acc[2 * k + 1] += on;
		}
}

/*
 * The residuals of row y (g minus its 2-D, horizontal and vertical
 * low-passes) over the counted texels (m: 0/1 bytes, NULL = all) into its
 * row sums; for even y, every other texel of low into next and the four
 * children's counts into mnext.
 */
static void residuals_and_decimate(const struct level_geom *lg, int y, const float *g,
				   const float *hlow, const float *low, const float *vlow,
				   const uint8_t *m, const uint8_t *m1, double *rows, float *next,
				   uint8_t *mnext)
{
	int w = lg->w, nw = w / 2, x;
	double s = 0.0, su = 0.0, sv = 0.0, c = 0.0, *acc = rows + (size_t)y * lg->stride;

	#pragma omp simd reduction(+:s, su, sv, c)
	for (x = 0; x < w; x++) {
		float on = m ? (float)m[x] : 1.0f;
		float r = g[x] - low[x], ru = g[x] - hlow[x], rv = g[x] - vlow[x];

		s += (double)(on * r * r);
		su += (double)(on * ru * ru);
		sv += (double)(on * rv * rv);
		c += on;
	}
	acc[0] = s;
	acc[1] = c;
	acc[2] = su;
	acc[3] = sv;
	if (lg->tile > 0 && lg->ntx > 0)
		tile_sums(lg, g, low, m, acc + ROW_SLOTS);
	if (y % 2 || y / 2 >= lg->h / 2)
		return;
	for (x = 0; x < nw; x++)
		next[(size_t)(y / 2) * (size_t)nw + (size_t)x] = low[2 * x];
	if (m)
		for (x = 0; x < nw; x++)
			mnext[(size_t)(y / 2) * (size_t)nw + (size_t)x] =
				(uint8_t)(m[2 * x] & m[2 * x + 1] & m1[2 * x] & m1[2 * x + 1]);
}

/* A level's sums, added in row order, into band b of out; the count of texels it had. */
static size_t add_level(const struct level_geom *lg, const double *rows, int b,
			struct band_energy *out, double *tsum, double *tcnt)
{
	double s = 0.0, su = 0.0, sv = 0.0;
	size_t count = 0, ntiles = (size_t)out->nx * (size_t)out->ny;
	int y, k;

	if (lg->tile > 0) {
		memset(tsum, 0, ntiles * sizeof(double));
		memset(tcnt, 0, ntiles * sizeof(double));
	}
	for (y = 0; y < lg->h; y++) {
		const double *acc = rows + (size_t)y * lg->stride;
		int ty = y / (lg->tile > 0 ? lg->tile : 1);

		s += acc[0];
		count += (size_t)acc[1];
		su += acc[2];
		sv += acc[3];
		for (k = 0; k < lg->ntx && lg->tile > 0 && ty < out->ny; k++) {
			tsum[(size_t)ty * (size_t)out->nx + (size_t)k] += acc[ROW_SLOTS + 2 * k];
			tcnt[(size_t)ty * (size_t)out->nx + (size_t)k] += acc[ROW_SLOTS + 2 * k + 1];
		}
	}
	if (count < BAND_MIN_TEXELS)
		return count;
	out->energy[b] += s / (double)count;
	out->energy_u[b] += su / (double)count;
	out->energy_v[b] += sv / (double)count;
	if (lg->tile > 0) {
		size_t t;
		double *te = out->tile_energy + (size_t)b * ntiles, *tc = out->tile_count + (size_t)b * ntiles;

		for (t = 0; t < ntiles; t++) {
			te[t] += tcnt[t] > 0.0 ? tsum[t] / tcnt[t] : 0.0;
			tc[t] = tcnt[t];
		}
	}
	return count;
}

/*
 * A coarser pyramid level (cur is w x h in memory): each thread filters its
 * band of rows horizontally into a ring just ahead of the row it is on, and
 * vertically from the ring one row at a time; the vertical low-pass alone
 * comes from cur.  ring: (RING_ROWS + 2) * w floats per thread.
 */
static void pyramid_level(const struct level_geom *lg, const float *cur, const uint8_t *m,
			  float *ring, int nthreads, float *next, uint8_t *mnext, double *rows)
{
	int w = lg->w, h = lg->h;
	float taps[HB_TAPS];

	halfband_taps(taps);
	#pragma omp parallel num_threads(nthreads) if ((size_t)w * (size_t)h >= PLANE_PARALLEL_TEXELS)
	{
		int t = omp_get_thread_num(), y0, y1, y, have;
		float *rg = ring + (size_t)t * (RING_ROWS + 2) * (size_t)w;
		float *low = rg + (size_t)RING_ROWS * (size_t)w, *vlow = low + w;

		plane_thread_band(h, 1, t, omp_get_num_threads(), &y0, &y1);
		have = (y0 - HB_RADIUS > 0 ? y0 - HB_RADIUS : 0) - 1;
		for (y = y0; y < y1; y++) {
			int need = y + HB_RADIUS < h ? y + HB_RADIUS : h - 1;
			const uint8_t *mr = m ? m + (size_t)y * (size_t)w : NULL;

			while (have < need) {
				have++;
				halfband_row(cur + (size_t)have * (size_t)w, w, taps, ring_row(rg, w, have));
			}
			halfband_column(rg, RING_ROWS - 1, w, h, y, taps, low);
			halfband_column(cur, -1, w, h, y, taps, vlow);
			residuals_and_decimate(lg, y, cur + (size_t)y * (size_t)w, ring_row(rg, w, y), low,
					       vlow, mr, mr && y + 1 < h ? mr + (size_t)w : mr, rows, next,
					       mnext);
		}
	}
}

/* -- level 0, streamed -------------------------------------------------- */

/* Counting mask at level 0 (0/1): texels whose 3x3 neighbourhood is masked. */
static void counted_row(const uint8_t *mask, int w, int h, int y, uint8_t *out)
{
	const uint8_t *a = mask + (size_t)(y > 0 ? y - 1 : 0) * (size_t)w;
	const uint8_t *b = mask + (size_t)y * (size_t)w;
	const uint8_t *c = mask + (size_t)(y + 1 < h ? y + 1 : y) * (size_t)w;
	int x;

	/* the borders clamp; inside, the same test without branches, in SIMD lanes */
	for (x = 0; x < w; x += w - 1 > 0 ? w - 1 : 1) {
		int l = x > 0 ? x - 1 : 0, r = x + 1 < w ? x + 1 : x;

		out[x] = (uint8_t)(a[l] && a[x] && a[r] && b[l] && b[x] && b[r] && c[l] && c[x] && c[r]);
	}
	#pragma omp simd
	for (x = 1; x < w - 1; x++)
		out[x] = (uint8_t)((a[x - 1] != 0) & (a[x] != 0) & (a[x + 1] != 0) & (b[x - 1] != 0) &
				   (b[x] != 0) & (b[x + 1] != 0) & (c[x - 1] != 0) & (c[x] != 0) &
				   (c[x + 1] != 0));
}

/*
 * Per-thread rings for level 0: filled rows deblocked along themselves (the
 * horizontal edges read up to 9 rows either side of the row they prepare),
 * prepared rows (fully deblocked), their horizontal half-band pass, the 2-D
 * and the vertical low-pass rows (the first also scratch for a filled row),
 * the correction row of the current horizontal block edge, a source row
 * buffer and two counting-mask rows.
 */
struct level0_ws {
	float *filled, *prepared, *hpass, *low, *vlow, *edge, *buf;
	uint8_t *m0, *m1;
	int edge_row;
};
#define LEVEL0_FLOATS(w) ((size_t)(3 * RING_ROWS + 5) * (size_t)(w))

static void level0_ws_init(struct level0_ws *ws, float *f, uint8_t *b, int w)
{
	ws->filled = f;
	ws->prepared = f + (size_t)RING_ROWS * (size_t)w;
	ws->hpass = f + 2 * (size_t)RING_ROWS * (size_t)w;
	ws->low = f + 3 * (size_t)RING_ROWS * (size_t)w;
	ws->vlow = ws->low + w;
	ws->edge = ws->vlow + w;
	ws->buf = ws->edge + w;
	ws->m0 = b;
	ws->m1 = b + w;
	ws->edge_row = -1;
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
	int sign_i, b = deblock_edge_of_row(p, h, &sign_i), x;
	float wt;

	memcpy(out, ring_row(ws->filled, w, p), (size_t)w * sizeof(float));
	if (b < 0)
		return;
	if (ws->edge_row != b) {
		const float *r[12];
		int k;

		for (k = 0; k < 12; k++)
			r[k] = ring_row(ws->filled, w, b - 6 + k);
		deblock_edge_row(r, w, ws->edge);
		ws->edge_row = b;
	}
	wt = deblock_ramp_weight(sign_i);
	#pragma omp simd
	for (x = 0; x < w; x++)
		out[x] += wt * ws->edge[x];
}

/*
 * Level 0: fill, deblock, half-band filters, residual energies over the
 * counted texels and decimation into level 1 (next, mnext), streamed row by
 * row; each thread warms its rings up from rows above its band.
 */
static void level0(const struct level_geom *lg, const struct plane_src *src, int plane,
		   const uint8_t *mask, const struct pull_push *pp,
		   const struct band_energy_request *req, float *ws_floats, uint8_t *ws_bytes,
		   int nthreads, float *next, uint8_t *mnext, double *rows)
{
	int w = src->w, h = src->h, align = req->row_align > 1 ? req->row_align : 1;
	float taps[HB_TAPS];

	halfband_taps(taps);
	#pragma omp parallel num_threads(nthreads) if ((size_t)w * (size_t)h >= PLANE_PARALLEL_TEXELS)
	{
		int t = omp_get_thread_num(), y0, y1, y, fhave, phave;
		struct level0_ws ws;

		level0_ws_init(&ws, ws_floats + (size_t)t * LEVEL0_FLOATS(w),
			       ws_bytes + 2 * (size_t)t * (size_t)w, w);
		plane_thread_band(h, align, t, omp_get_num_threads(), &y0, &y1);
		phave = (y0 - HB_RADIUS > 0 ? y0 - HB_RADIUS : 0) - 1;
		fhave = (phave + 1 - DEBLOCK_REACH > 0 ? phave + 1 - DEBLOCK_REACH : 0) - 1;
		for (y = y0; y < y1; y++) {
			int pneed = y + HB_RADIUS < h ? y + HB_RADIUS : h - 1;

			while (phave < pneed) {
				int p = phave + 1, fneed = p + DEBLOCK_REACH < h ? p + DEBLOCK_REACH : h - 1;

				while (fhave < fneed) {
					float *dst = ring_row(ws.filled, w, ++fhave);

					deblock_row(pull_push_fill_row(src, mask, pp, fhave, ws.buf, ws.low),
						    w, dst);
				}
				prepare_row(&ws, w, h, p);
				if (req->row_fn && p >= y0 && p < y1)
					req->row_fn(req->row_ctx, plane, p, ring_row(ws.prepared, w, p));
				halfband_row(ring_row(ws.prepared, w, p), w, taps, ring_row(ws.hpass, w, p));
				phave = p;
			}
			halfband_column(ws.hpass, RING_ROWS - 1, w, h, y, taps, ws.low);
			halfband_column(ws.prepared, RING_ROWS - 1, w, h, y, taps, ws.vlow);
			if (mask) {
				counted_row(mask, w, h, y, ws.m0);
				if (y % 2 == 0 && y + 1 < h)
					counted_row(mask, w, h, y + 1, ws.m1);
			}
			residuals_and_decimate(lg, y, ring_row(ws.prepared, w, y), ring_row(ws.hpass, w, y),
					       ws.low, ws.vlow, mask ? ws.m0 : NULL, ws.m1, rows, next,
					       mnext);
		}
	}
}

/* -- band energies ----------------------------------------------------- */

static void level_geom_init(struct level_geom *lg, int w, int h, int b, const struct band_energy *out)
{
	lg->w = w;
	lg->h = h;
	lg->tile = out->tile > 0 && b < out->tile_bands ? out->tile >> b : 0;
	lg->ntx = lg->tile > 0 ? out->nx : 0;
	lg->stride = ROW_SLOTS + 2 * (size_t)lg->ntx;
}

void band_energy_release(struct band_energy *b)
{
	if (!b)
		return;
	free(b->tile_energy);
	free(b->tile_count);
	b->tile_energy = b->tile_count = NULL;
}

int band_energy_measure(const struct plane_src *planes, int nplanes, const uint8_t *mask,
			const struct band_energy_request *req, struct band_energy *out,
			struct error *err)
{
	int w = planes[0].w, h = planes[0].h, nthreads = omp_get_max_threads(), p, b, ret = -1;
	int max_bands = req->max_bands < BAND_MAX ? req->max_bands : BAND_MAX;
	size_t n1 = (size_t)(w / 2) * (size_t)(h / 2), stride0, ntiles = 0;
	float *cur = NULL, *next = NULL, *wsf = NULL;
	uint8_t *wsb = NULL, *m = NULL, *mnext = NULL;
	double *rows = NULL, *tsum = NULL, *tcnt = NULL;
	struct pull_push pp;

	memset(out, 0, sizeof(*out));
	memset(&pp, 0, sizeof(pp));
	if (req->tile > 0) {
		out->tile = req->tile;
		out->nx = (w + req->tile - 1) / req->tile;
		out->ny = (h + req->tile - 1) / req->tile;
		for (b = 0; b < max_bands && (req->tile >> b) >= BAND_TILE_MIN_SIDE; b++)
			out->tile_bands = b + 1;
		ntiles = (size_t)out->nx * (size_t)out->ny;
	}
	stride0 = ROW_SLOTS + 2 * (size_t)out->nx;
	cur = malloc((n1 + 1) * sizeof(float));
	next = malloc((n1 / 4 + 1) * sizeof(float));
	wsf = malloc(LEVEL0_FLOATS(w) * (size_t)nthreads * sizeof(float));
	wsb = malloc(2 * (size_t)w * (size_t)nthreads);
	m = mask ? malloc(n1 + 1) : NULL;
	mnext = mask ? malloc(n1 / 4 + 1) : NULL;
	rows = malloc((size_t)h * (stride0 > 8 ? stride0 : 8) * sizeof(double));
	if (ntiles) {
		out->tile_energy = calloc(ntiles * (size_t)out->tile_bands, sizeof(double));
		out->tile_count = calloc(ntiles * (size_t)out->tile_bands, sizeof(double));
		tsum = malloc(ntiles * sizeof(double));
		tcnt = malloc(ntiles * sizeof(double));
	}
	if (!cur || !next || !wsf || !wsb || (mask && (!m || !mnext)) || !rows ||
	    (ntiles && (!out->tile_energy || !out->tile_count || !tsum || !tcnt))) {
		error_set(err, ERR_NOMEM, "out of memory measuring a %dx%d map", w, h);
		goto cleanup;
	}
	out->nbands = max_bands;
	for (p = 0; p < nplanes; p++) {
		int lw = w, lh = h;
		struct deblock_scan sc;

		deblock_scan_plane(&planes[p], mask, wsf, rows, &sc);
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
		pull_push_release(&pp);
		if (mask && pull_push_build(&planes[p], mask, wsf, &pp, err))
			goto cleanup;
		for (b = 0; b < max_bands; b++) {
			struct level_geom lg;
			float *swap;

			if (lw < BAND_MIN_LEVEL_SIZE || lh < BAND_MIN_LEVEL_SIZE)
				break;
			level_geom_init(&lg, lw, lh, b, out);
			if (b == 0)
				level0(&lg, &planes[p], p, mask, mask ? &pp : NULL, req, wsf, wsb, nthreads,
				       cur, m, rows);
			else
				pyramid_level(&lg, cur, m, wsf, nthreads, next, mnext, rows);
			if (add_level(&lg, rows, b, out, tsum, tcnt) < BAND_MIN_TEXELS)
				break;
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
	pull_push_release(&pp);
	free(cur);
	free(next);
	free(wsf);
	free(wsb);
	free(m);
	free(mnext);
	free(rows);
	free(tsum);
	free(tcnt);
	if (ret)
		band_energy_release(out);
	return ret;
}
