/*
 * resampling.c - enlargement along u and v (see resampling.h).
 *
 * Invariants: the collected bands are sums of whole rows (columns) in row
 * order, each band written by one thread; the votes are integer counts;
 * so the result does not depend on the number of threads.
 */
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>
#include "check/resampling.h"
#include "core/dct.h"

#define MAX_BANDS 128		/* rows (columns) are averaged into at most this many bands */
#define HALF_WIDTH 8		/* sign pairs (c - d, c + d), d = 1 .. HALF_WIDTH, per candidate c */
#define MIN_FACTOR_DIV 5	/* candidates from n / 5 up: enlargements up to 5x */
#define MAX_DIV 16		/* and up to n - n / 16: from 1.07x (near Nyquist every real map is phase-locked) */
/*
 * A share of sign inversions (2p - 1) this high at the best candidate is a
 * resampling.  Measured (docs/measurements.md): originals at most 0.19,
 * enlargements by 1.25 to 4 with the six filters of the issue at least
 * 0.30 on the real maps' crops.
 */
#define MIN_SCORE 0.25
#define SCORE_SLACK 0.15	/* a smaller candidate this close to the best wins (see pick) */
#define REPEAT_MIN_PAIRS 8	/* a column with fewer counted pairs says nothing */
#define REPEAT_MIN_SHARE 0.9	/* of a line's pairs equal: it repeats the line before */
/*
 * Tiles: phase coherence |sum Y(f0 + d) Y(f0 - d)| / sum |Y(f0 + d)| |Y(f0 - d)|
 * over d = -1, 0, 1 bins and the tile's lines; lines of random phase give
 * about 1 / sqrt(lines), an enlargement near 1 (measured:
 * docs/measurements.md).
 */
#define TILE_MIN_COHERENCE 0.5
/*
 * A tile whose lines are alike (a straight edge or band across it on flat
 * paint: every line holds the same step) is coherent at every frequency,
 * the candidate's included, and cannot tell an enlargement; the control
 * tells it: the lines' Yc^2 at fc = f0 + TILE_CONTROL_BINS bins, a
 * frequency no mirror pair ties, keeps one phase too.  Such a tile still
 * confirms when it shows an interpolation's stopband: energy at fc well
 * under what a step's 1/f^2 power spectrum (Bracewell, "The Fourier
 * transform and its applications", the step's 1/(i 2 pi f)) carries over
 * from f0 - TILE_CONTROL_BINS bins, |Y(fc)|^2 fc^2 < TILE_EDGE_RATIO
 * |Y(f0 - 4)|^2 (f0 - 4)^2 (1 for a step).  Measured (docs/measurements.md,
 * tests/bench/resolution.c): without the control 14 of the 58 crops of
 * the originals' sweep read under 0.9 (8 of them found enlarged), with it
 * 12 (5); without the stopband exception 11 (2), but the WaterBottle's
 * true v mirrors (its horizontal bands) were lost, 15 to 25 of its 120
 * readings of the bench's 256 crop off, SheenCloth's 33 to 41.
 */
#define TILE_CONTROL_BINS 4
#define TILE_EDGE_RATIO 0.8
/*
 * A tile whose lines are one profile (the control's coherence this close
 * to 1: every line the same up to scale, as across a soft vertical edge or
 * ramp that spans the tile) is one line, and a stopband in one line's
 * spectrum is the profile's own softness as much as an interpolation's:
 * it says nothing either.  Measured (docs/measurements.md, "False sources
 * on originals"): the WaterBottle's 512 crop at (1536, 0) confirmed a
 * false u source 105 of 512 in 4 of 6 judged tiles, three of them such
 * tiles at the map's right border (coherence 1.000 at the candidate and
 * the control, stopband ratio 0.06).  Only lines equal to rounding count:
 * at 0.99 or 0.999 the WaterBottle's 1024 crop lost three true u sources
 * (Catmull-Rom 1.5x and 2x, Lanczos-3 1.5x; 35 of its 120 readings off for
 * 32), at 0.9999 none.
 */
#define TILE_ONE_PROFILE 0.9999
/*
 * JPEG grid harmonics.  A baseline JPEG codes 8x8 blocks (ITU-T T.81) and
 * its quantiser zeroes whole high coefficients u of them (at q~90 u = 6,
 * 7 of most blocks).  Along an axis of n texels, n a multiple of 8 and the
 * block grid at texel 0, the global DCT-II basis at index n u / 8 is,
 * block by block, +- the block DCT's basis u, so the zeroed coefficients
 * leave the global spectrum a zero with sign flips about n u / 8, a mirror
 * like an enlargement's (docs/measurements.md, "False sources on
 * originals": Map-COL's 256 crops at 192 and 224, the tangent map's at
 * 160).  So when the map is blocky enough to carry the grid, a candidate
 * within GRID_REACH of n u / 8 for u >= GRID_FIRST_ZEROED is not taken:
 * the coefficients a quantiser of quality 80 to 95 zeroes.  The lower ones
 * stay sources (u = 2, 4: 4x, 2x; u = 3: 8/3x, which the rule must not
 * hide).  The cost: a JPEG enlarged by exactly 8/7, 4/3 or 8/5 with its
 * grid aligned (896, 768, 640 to 1024), or a map that reads as blocky
 * without being a JPEG, is not found enlarged by the DCT (the blur part
 * still reads it).  The blockiness (deblock.h) of whole maps: the JPEG
 * originals 1.29 (the Lee tangent map) and 1.40 (Map-COL), the PNG and
 * TGA ones 0.88 to 1.04 (docs/measurements.md; crops spread much wider,
 * 0 to 5.7, where flat paint leaves few steps to compare).
 */
#define GRID_BLOCK 8
#define GRID_FIRST_ZEROED 5
#define GRID_MIN_BLOCKINESS 1.2
#define GRID_REACH 2
/*
 * The grid's own test, for a map whose blockiness is under
 * GRID_MIN_BLOCKINESS (large smooth slopes step at every texel and dilute
 * the block edges' steps: the Lee tangent map's 512 crops at (512, 0) and
 * (512, 256) read 0.80 and 0.83, their v found enlarged from the grid
 * harmonic 384 of 512).  The quantiser leaves the blocks it zeroed coefficients 6 and 7 of
 * quiet there on the grid and not off it: an 8-texel segment on the grid
 * holds only cosines u <= 5, one straddling a block edge (shifted by 4)
 * holds the edge's step.  So the share of segments whose coefficients 6
 * and 7 hold at most GRID_QUIET of their AC energy is counted along both
 * axes on the grid and shifted by half a block; a map never coded so has
 * the same share both ways.  Measured (docs/measurements.md, "False
 * sources on originals (issue 9.1)") on plane 0 as check reads it (linear
 * luminance; a normal map's x / z) for every crop of the originals' sweep
 * (tests/bench/resolution.c), the excess per axis: Map-COL 0.13 to 0.48,
 * the tangent map 0.08 to 0.38, the PNG and TGA originals -0.006 to 0.025;
 * both axes together, the tangent map's two crops 0.30 and 0.24.  At
 * GRID_QUIET 0.001 the JPEGs' lowest was 0.013, at 0.03 0.088.  It is
 * asked only when a candidate lies at a grid harmonic, so a map whose
 * candidates lie elsewhere costs nothing.  GRID_REACH is 2 since the crop
 * at (512, 0) confirmed 382, two off 384 (at 1, 4 of 19 tangent map
 * crops were left under 0.9 and one found enlarged; at 2, 3 and none).
 */
#define GRID_QUIET 0.01
#define GRID_MIN_QUIET_EXCESS 0.05
/*
 * One source grid's phase over the tiles (resampling_in_phase; issue 9.1,
 * docs/measurements.md, "Long straight edges").  A tile's pairs keep
 * their phase to within the coherence's spread (at coherence 0.5 over 64
 * lines a few tenths of a radian); PHASE_REACH pi / 3 holds a third of
 * the circle, so tiles of random phase fall in about a third of the time
 * (half with the mean and the drift fitted to them: the held-out forest
 * crop's false 644 of 1024, 57 of its 117 tiles).  The drift covers a
 * candidate up to 2 texels off the source (the WaterBottle's 256 crop
 * enlarged 2x by Catmull-Rom along v takes 127 of 128: at a reach of
 * pi / 4, 3 of its 12 tiles in phase without the drift, 11 with it), in
 * steps of 1 / 8 of a turn across the map.
 */
#define PHASE_REACH (PI / 3)
#define PHASE_MAX_DRIFT 2.0
#define PHASE_DRIFT_STEPS 16
#define TILE_KERNELS 5		/* f0 - 1, f0, f0 + 1 bins, the control and f0 - TILE_CONTROL_BINS */
#define TILE_ACC 7		/* a candidate's sums over a tile's lines (tile_lines) */
#define TILE_GROUP 16		/* tile lines summed side by side (tile_group) */
#define TILE_MIN_LINES 8	/* fully masked lines a tile needs to be judged */
#define TILE_REPEAT_SHARE 0.8	/* of the map's share of repeats a replicated tile shows */
#define PI 3.14159265358979323846

struct resampling_collect {
	int w, h, nplanes;
	int gv, sv;		/* rows per band and bands, for u */
	int gu, su;		/* columns per band and bands, for v */
	float *rows;		/* nplanes * sv * w sums */
	float *cols;		/* nplanes * su * h sums */
};

static void bands_of(int n, int *g, int *s)
{
	*g = n > MAX_BANDS ? n / MAX_BANDS : 1;
	*s = (n + *g - 1) / *g;
}

struct resampling_collect *resampling_collect_new(int w, int h, int nplanes, struct error *err)
{
	struct resampling_collect *c = calloc(1, sizeof(*c));

	if (c) {
		c->w = w;
		c->h = h;
		c->nplanes = nplanes;
		bands_of(h, &c->gv, &c->sv);
		bands_of(w, &c->gu, &c->su);
		c->rows = calloc((size_t)nplanes * (size_t)c->sv * (size_t)w, sizeof(float));
		c->cols = calloc((size_t)nplanes * (size_t)c->su * (size_t)h, sizeof(float));
	}
	if (!c || !c->rows || !c->cols) {
		resampling_collect_free(c);
		error_set(err, ERR_NOMEM, "out of memory looking for resampling in a %dx%d map", w, h);
		return NULL;
	}
	return c;
}

void resampling_collect_free(struct resampling_collect *c)
{
	if (!c)
		return;
	free(c->rows);
	free(c->cols);
	free(c);
}

int resampling_collect_align(const struct resampling_collect *c)
{
	return c->gv;
}

void resampling_collect_row(void *ctx, int plane, int y, const float *prepared)
{
	struct resampling_collect *c = ctx;
	float *band = c->rows + ((size_t)plane * (size_t)c->sv + (size_t)(y / c->gv)) * (size_t)c->w;
	float *col = c->cols + (size_t)plane * (size_t)c->su * (size_t)c->h + (size_t)y;
	int x, s;

	if (y % c->gv == 0)
		memcpy(band, prepared, (size_t)c->w * sizeof(float));
	else
		for (x = 0; x < c->w; x++)
			band[x] += prepared[x];
	for (s = 0; s < c->su; s++) {
		int x1 = (s + 1) * c->gu < c->w ? (s + 1) * c->gu : c->w;
		float sum = 0.0f;

		for (x = s * c->gu; x < x1; x++)
			sum += prepared[x];
		col[(size_t)s * (size_t)c->h] = sum;
	}
}

/* -- interpolation: sign inversions in the DCT ------------------------- */

/*
 * Adds, for every candidate index c, the sign inversions about c of the
 * 2-D DCT of 'bands' (nb bands of n sums, each of g lines but the last, of
 * 'last') into inv[c], and the pairs looked at into pairs[c].
 */
static int add_votes(float *bands, int nb, int n, int g, int last, long long *inv,
		     long long *pairs, struct error *err)
{
	struct dct_plan *pn = dct_plan_new(n, err), *pb = pn ? dct_plan_new(nb, err) : NULL;
	int nthreads = omp_get_max_threads(), ret = -1, c, b;
	size_t work = pb ? (dct_work_floats(pn) > dct_work_floats(pb) ? dct_work_floats(pn)
					 : dct_work_floats(pb)) : 0;
	float *spec = malloc((size_t)nb * (size_t)n * sizeof(float));
	float *ws = malloc((work + 2 * (size_t)(n > nb ? n : nb)) * (size_t)nthreads * sizeof(float));
	int big = (size_t)nb * (size_t)n >= PLANE_PARALLEL_TEXELS / 8;

	if (!pb)
		goto cleanup;
	if (!spec || !ws) {
		error_set(err, ERR_NOMEM, "out of memory looking for resampling");
		goto cleanup;
	}
	/* the bands' means along the axis, then across the bands */
	#pragma omp parallel for schedule(static) if (big)
	for (b = 0; b < nb; b++) {
		float *w = ws + (size_t)omp_get_thread_num() * (work + 2 * (size_t)(n > nb ? n : nb));
		float *row = bands + (size_t)b * (size_t)n, scale = 1.0f / (float)(b + 1 < nb ? g : last);
		int x;

		for (x = 0; x < n; x++)
			row[x] *= scale;
		dct_run(pn, row, spec + (size_t)b * (size_t)n, w);
	}
	#pragma omp parallel for schedule(static) if (big)
	for (c = 0; c < n; c++) {
		float *w = ws + (size_t)omp_get_thread_num() * (work + 2 * (size_t)(n > nb ? n : nb));
		float *in = w + work, *out = in + (n > nb ? n : nb);
		int k;

		for (k = 0; k < nb; k++)
			in[k] = spec[(size_t)k * (size_t)n + (size_t)c];
		dct_run(pb, in, out, w);
		for (k = 0; k < nb; k++)
			spec[(size_t)k * (size_t)n + (size_t)c] = out[k];
	}
	#pragma omp parallel for schedule(static) if (big)
	for (c = HALF_WIDTH; c < n - HALF_WIDTH; c++) {
		long long flips = 0;
		int k, d;

		for (k = 0; k < nb; k++) {
			const float *s = spec + (size_t)k * (size_t)n + (size_t)c;

			for (d = 1; d <= HALF_WIDTH; d++)
				flips += s[d] * s[-d] < 0.0f;
		}
		inv[c] += flips;
		pairs[c] += (long long)nb * HALF_WIDTH;
	}

	ret = 0;
cleanup:
	dct_plan_free(pn);
	dct_plan_free(pb);
	free(spec);
	free(ws);
	return ret;
}

int resampling_grid_harmonic(int c, int n)
{
	int u = (int)lround((double)c * GRID_BLOCK / n);

	if (n % GRID_BLOCK || u < GRID_FIRST_ZEROED || u >= GRID_BLOCK)
		return 0;
	return abs(c - n / GRID_BLOCK * u) <= GRID_REACH;
}

/*
 * The source sizes the shares of inversions allow, smallest first: the
 * smaller local maxima within SCORE_SLACK of the best (an enlargement by k
 * also flips signs about 3m when 3m < n, and pixel replication about every
 * odd multiple of m, as strongly as about m), then the best, when it
 * reaches MIN_SCORE.  The axis takes the first; the caller may move on to
 * the next when one does not show locally (resampling_take): a decal's
 * edges on flat paint flip signs about some indices over the whole map
 * too, above or below the true source (the WaterBottle's about 52 of 256
 * in u, under an enlargement's 85).  With grid set (a blocky map), no
 * JPEG grid harmonic is a candidate, nor the best (GRID_MIN_BLOCKINESS).
 */
static void pick(const long long *inv, const long long *pairs, int n, int grid, struct resampling_axis *a)
{
	int lo = n / MIN_FACTOR_DIV > HALF_WIDTH + 1 ? n / MIN_FACTOR_DIV : HALF_WIDTH + 1;
	int hi = n - n / MAX_DIV > n - HALF_WIDTH - 1 ? n - HALF_WIDTH - 1 : n - n / MAX_DIV, c, best = -1;
	double s[3];

#define SHARE(i) (pairs[i] > 0 ? 2.0 * (double)inv[i] / (double)pairs[i] - 1.0 : -1.0)
	for (c = lo; c <= hi; c++)
		if ((!grid || !resampling_grid_harmonic(c, n)) && (best < 0 || SHARE(c) > SHARE(best)))
			best = c;
	if (best < 0 || SHARE(best) < MIN_SCORE)
		return;
	a->ncand = 0;
	for (c = lo; c <= best && a->ncand < RESAMPLING_MAX_CANDIDATES; c++) {
		s[0] = SHARE(c - 1);
		s[1] = SHARE(c);
		s[2] = SHARE(c + 1);
		if (grid && resampling_grid_harmonic(c, n))
			continue;
		if (c == best || (s[1] >= MIN_SCORE && s[1] >= SHARE(best) - SCORE_SLACK &&
				  s[1] >= s[0] && s[1] >= s[2])) {
			a->cand[a->ncand] = c;
			a->cand_score[a->ncand++] = s[1];
		}
	}
	if (a->cand[a->ncand - 1] != best) {
		/* more smaller maxima than room: the best stays the last resort */
		a->cand[a->ncand - 1] = best;
		a->cand_score[a->ncand - 1] = SHARE(best);
	}
	resampling_take(a, 0, n);
#undef SHARE
}

void resampling_take(struct resampling_axis *a, int i, int n)
{
	a->detected = 1;
	a->source = a->cand[i];
	a->resolution = (double)a->cand[i] / n;
	a->score = a->cand_score[i];
}

/* -- pixel replication: repeated columns -------------------------------- */

/*
 * Line i along the axis (i >= 1) says something when at least
 * REPEAT_MIN_PAIRS of its texel pairs (i, i - 1) were counted, and repeats
 * its neighbour when nearly all of them are equal (JPEG blocks of flat
 * colour and smooth 8-bit ramps repeat texels too, but not along whole
 * lines; flat paint does, which is why the pattern is fitted below rather
 * than the repeats counted).
 */
static int line_known(const unsigned *pairs, int i)
{
	return pairs[i] >= REPEAT_MIN_PAIRS;
}

static int line_repeats(const unsigned *same, const unsigned *pairs, int i)
{
	return line_known(pairs, i) && same[i] >= REPEAT_MIN_SHARE * pairs[i];
}

/*
 * Replication of m source texels to n, at any rational factor n / m: line
 * i shows source texel floor((i m + p) / n) for some phase p in 0 .. n - 1
 * (p = m / 2 with texel centres aligned, as OpenImageIO's resample and
 * every common resizer do; other crops of the map shift it), so it repeats
 * line i - 1 exactly when (i m + p) mod n >= m.  For one m the lines fall
 * into n classes r = i m mod n; line i repeats under phase p when (r + p)
 * mod n lies in [m, n), a circular window over the classes, so the counts
 * of repeats and of known lines inside the window for every phase come
 * from prefix sums: O(n) per m.  The pattern fits when at least
 * REPEAT_FIT of the lines it predicts as repeats are repeats and at most
 * REPEAT_STRAY of the others are (flat paint repeating by chance); of the
 * fits the one with fewest lines wrong (predicted repeats that do not
 * repeat, plus repeats it does not predict) wins: with lines unknown
 * (flat) the patterns of m - 1 and m + 1 can slide along the known ones
 * and fit too, mostly not without a line wrong; and a pattern whose
 * repeats are a subset of the true one's leaves the true one's others
 * wrong.  On a tie (a known stretch too short to tell m from m + 1) the
 * phase nearest p = m / 2 wins, texel centres aligned, then the smallest
 * m (the most repeats).  Only m that can pass both
 * tests given the total of repeats are tried; an original has next to no
 * repeated lines and costs nothing.
 */
#define REPEAT_FIT 0.95		/* of the predicted repeats seen: 8-bit replication is exact */
#define REPEAT_STRAY 0.25	/* of the lines predicted new that repeat by chance */
#define REPEAT_MIN_LINES 16	/* predicted repeats seen: fewer say nothing */

static void judge_repeats(const unsigned *same, const unsigned *pairs, int n, struct resampling_axis *a)
{
	int lo = n / MIN_FACTOR_DIV, hi = n - n / MAX_DIV, known = 0, total = 0, i, m, best_m = -1;
	long long *cls, best_wrong = 0;
	int best_mdist = 0, best_phase = 0;
	double tn;

	for (i = 1; i < n; i++) {
		known += line_known(pairs, i);
		total += line_repeats(same, pairs, i);
	}
	if (known < n / 4 || total < REPEAT_MIN_LINES)
		return;
	/*
	 * Fitting m needs about n - m <= tn / REPEAT_FIT and m - m
	 * REPEAT_STRAY <= n - tn, tn the repeats scaled to all n lines (the
	 * unknown ones fall anywhere in the pattern); the range allows twice
	 * that, so only the cost depends on it.
	 */
	tn = (double)total * n / known;
	if (lo < (int)floor(n - 2.0 * tn / REPEAT_FIT))
		lo = (int)floor(n - 2.0 * tn / REPEAT_FIT);
	if (hi > (int)ceil((n - 0.5 * tn) / (1.0 - REPEAT_STRAY)))
		hi = (int)ceil((n - 0.5 * tn) / (1.0 - REPEAT_STRAY));
	if (lo < 16)
		lo = 16;
	if (lo > hi)
		return;
	cls = malloc(2 * ((size_t)n + 1) * sizeof(long long));
	if (!cls)
		return;		/* the DCT part still looks */
	for (m = lo; m <= hi; m++) {
		long long *rep = cls, *kn = cls + n + 1, best_in = -1, best_kin = 0;
		int p, r, w = n - m, dist, best_dist = n, best_p = 0;

		memset(cls, 0, 2 * ((size_t)n + 1) * sizeof(long long));
		for (i = 1, r = m % n; i < n; i++, r = (r + m) % n) {
			rep[r + 1] += line_repeats(same, pairs, i);
			kn[r + 1] += line_known(pairs, i);
		}
		for (r = 0; r < n; r++) {
			rep[r + 1] += rep[r];
			kn[r + 1] += kn[r];
		}
		/* phase p: classes r with (r + p) mod n in [m, n): r in [m - p, n - p) mod n */
		for (p = 0; p < n; p++) {
			int s = ((m - p) % n + n) % n, e = s + w;
			long long in, kin;

			if (e <= n) {
				in = rep[e] - rep[s];
				kin = kn[e] - kn[s];
			} else {
				in = rep[n] - rep[s] + rep[e - n];
				kin = kn[n] - kn[s] + kn[e - n];
			}
			dist = abs(p - m / 2);
			dist = dist < n - dist ? dist : n - dist;
			if (in > best_in || (in == best_in && dist < best_dist)) {
				best_in = in;
				best_kin = kin;
				best_dist = dist;
				best_p = p;
			}
		}
		if (best_kin >= REPEAT_MIN_LINES && best_in >= REPEAT_FIT * best_kin &&
		    total - best_in <= REPEAT_STRAY * (known - best_kin)) {
			long long wrong = (best_kin - best_in) + (total - best_in);

			/* m rises: on a tie the first fit, with the most repeats, stays */
			if (best_m < 0 || wrong < best_wrong ||
			    (wrong == best_wrong && best_dist < best_mdist)) {
				best_m = m;
				best_wrong = wrong;
				best_mdist = best_dist;
				best_phase = best_p;
			}
		}
	}
	free(cls);
	if (best_m < 0)
		return;
	a->detected = 1;
	a->nearest = 1;
	a->phase = best_phase;
	a->source = best_m;
	a->resolution = (double)best_m / n;
	a->score = 1.0;
}

/*
 * Counts equal neighbours along u (per column) and v (per row) over the
 * masked texels, in 2x2 blocks (the texel, its left, upper and upper-left
 * neighbours): a pair along u counts only where the block varies along v,
 * a pair along v only where it varies along u.  Replication copies whole
 * lines, variation across them included, so its pairs still count and are
 * equal; flat paint has equal pairs too, but no variation either way, so
 * it says nothing (a WaterBottle crop repeats 137 of its 255 rows by
 * chance when flat texels count, 21 with replication of none).
 */
static int count_repeats(const struct plane_src *p, const uint8_t *mask, struct resampling_result *out,
			 struct error *err)
{
	int w = p->w, h = p->h, nthreads = omp_get_max_threads(), t, x, y, ret = -1;
	unsigned *su = calloc((size_t)w * 2 * (size_t)nthreads, sizeof(unsigned));
	unsigned *sv = calloc((size_t)h * 2, sizeof(unsigned));
	float *bufs = malloc((size_t)w * 2 * (size_t)nthreads * sizeof(float));
	uint8_t *ones = mask ? NULL : malloc((size_t)w);	/* the rows of no mask: all texels in */

	if (!su || !sv || !bufs || (!mask && !ones)) {
		error_set(err, ERR_NOMEM, "out of memory looking for resampling in a %dx%d map", w, h);
		goto cleanup;
	}
	if (ones)
		memset(ones, 1, (size_t)w);
	#pragma omp parallel if ((size_t)w * (size_t)h >= PLANE_PARALLEL_TEXELS)
	{
		int tt = omp_get_thread_num(), y0, y1, yy, xx;
		unsigned *same = su + (size_t)tt * 2 * (size_t)w, *pairs = same + w;
		float *b0 = bufs + (size_t)tt * 2 * (size_t)w, *b1 = b0 + w;

		plane_thread_band(h, 1, tt, omp_get_num_threads(), &y0, &y1);
		for (yy = y0 > 0 ? y0 : 1; yy < y1; yy++) {
			const float *r = plane_src_row(p, yy, b0), *ru = plane_src_row(p, yy - 1, b1);
			const uint8_t *m = mask ? mask + (size_t)yy * (size_t)w : ones;
			const uint8_t *mu = mask ? m - w : ones;
			unsigned vs = 0, vp = 0;

			/*
			 * Without branches, in SIMD lanes: every count is an
			 * integer sum, the same in any order.
			 */
			#pragma omp simd reduction(+:vs, vp)
			for (xx = 1; xx < w; xx++) {
				float a = r[xx - 1], b = r[xx], c = ru[xx - 1], d = ru[xx];
				unsigned in = (m[xx] != 0) & (m[xx - 1] != 0) & (mu[xx] != 0) & (mu[xx - 1] != 0);
				unsigned du = in & ((a != c) | (b != d)), dv = in & ((a != b) | (c != d));

				pairs[xx] += du;
				same[xx] += du & (a == b);
				vp += dv;
				vs += dv & (b == d);
			}
			sv[2 * (size_t)yy] = vs;
			sv[2 * (size_t)yy + 1] = vp;
		}
	}
	for (t = 1; t < nthreads; t++)
		for (x = 0; x < 2 * w; x++)
			su[x] += su[(size_t)t * 2 * (size_t)w + (size_t)x];
	judge_repeats(su, su + w, w, &out->u);
	{
		unsigned *same = malloc((size_t)h * sizeof(unsigned)), *pairs = malloc((size_t)h * sizeof(unsigned));

		if (!same || !pairs) {
			free(same);
			free(pairs);
			error_set(err, ERR_NOMEM, "out of memory looking for resampling in a %dx%d map", w, h);
			goto cleanup;
		}
		for (y = 0; y < h; y++) {
			same[y] = sv[2 * (size_t)y];
			pairs[y] = sv[2 * (size_t)y + 1];
		}
		judge_repeats(same, pairs, h, &out->v);
		free(same);
		free(pairs);
	}
	ret = 0;
cleanup:
	free(su);
	free(sv);
	free(bufs);
	free(ones);
	return ret;
}

/* -- the JPEG grid ---------------------------------------------------- */

/*
 * The share of 8-texel segments of plane0, along u and v over the masked
 * texels, quiet at coefficients 6 and 7 (GRID_QUIET) when they start on
 * the 8-texel grid, less the same share for segments shifted by 4; counts
 * are integers summed over rows, so any thread count gives the same.
 */
static double grid_quiet_excess(const struct plane_src *p, const uint8_t *mask)
{
	double basis[2][GRID_BLOCK];
	long long quiet[2] = { 0, 0 }, count[2] = { 0, 0 };
	int a, i, u;

	/* the DCT-II basis u = 6, 7, unnormalised: its scale is one for both ratios below */
	for (u = 0; u < 2; u++)
		for (i = 0; i < GRID_BLOCK; i++)
			basis[u][i] = cos(PI * (2 * i + 1) * (u + GRID_BLOCK - 2) / (2.0 * GRID_BLOCK));
	for (a = 0; a < 2; a++) {
		int n = a ? p->h : p->w, m = a ? p->w : p->h, j;
		long long q0 = 0, q1 = 0, c0 = 0, c1 = 0;

		#pragma omp parallel for schedule(static) reduction(+:q0, q1, c0, c1) \
			if ((size_t)p->w * (size_t)p->h >= PLANE_PARALLEL_TEXELS)
		for (j = 0; j < m; j++) {
			int k, off;

			for (k = GRID_BLOCK / 2; k + GRID_BLOCK + GRID_BLOCK / 2 <= n; k += GRID_BLOCK)
				for (off = 0; off < 2; off++) {
					int start = k - GRID_BLOCK / 2 + off * GRID_BLOCK / 2, full = 1, ii;
					double v[GRID_BLOCK], mean = 0.0, ac = 0.0, c6 = 0.0, c7 = 0.0;

					for (ii = 0; ii < GRID_BLOCK && full; ii++) {
						int x = a ? j : start + ii, y = a ? start + ii : j;

						full = !mask || mask[(size_t)y * (size_t)p->w + (size_t)x];
						v[ii] = plane_src_at(p, x, y);
						mean += v[ii] / GRID_BLOCK;
					}
					if (!full)
						continue;
					for (ii = 0; ii < GRID_BLOCK; ii++) {
						ac += (v[ii] - mean) * (v[ii] - mean);
						c6 += basis[0][ii] * v[ii];
						c7 += basis[1][ii] * v[ii];
					}
					if (!(ac > 0.0))
						continue;	/* a flat segment says nothing */
					/* orthonormal: C_u = c_u / 2, and the AC energy is sum C_u^2 (Parseval) */
					if (off) {
						c1++;
						q1 += 0.25 * (c6 * c6 + c7 * c7) <= GRID_QUIET * ac;
					} else {
						c0++;
						q0 += 0.25 * (c6 * c6 + c7 * c7) <= GRID_QUIET * ac;
					}
				}
		}
		quiet[0] += q0;
		quiet[1] += q1;
		count[0] += c0;
		count[1] += c1;
	}
	if (count[0] == 0 || count[1] == 0)
		return 0.0;
	return (double)quiet[0] / (double)count[0] - (double)quiet[1] / (double)count[1];
}

/* -- both --------------------------------------------------------------- */

/* The JPEG grid rule's state: on, off, or not yet asked (grid_quiet_excess). */
struct grid_state {
	int on;			/* 1, 0, or -1: blockiness under the gate, not yet tested */
	const struct plane_src *plane0;
	const uint8_t *mask;
};

/*
 * Along an axis of n texels; the bands are g lines each of 'lines' in all.
 * A candidate at a grid harmonic of a map not blocky enough asks the grid
 * test once (for both axes) and, when the map carries the grid, the axis
 * is picked again without the harmonics.
 */
static int detect_axis(float *bands, int nb, int n, int g, int lines, int nplanes, struct grid_state *grid,
		       struct resampling_axis *a, struct error *err)
{
	long long *inv = calloc((size_t)n, sizeof(long long)), *pairs = calloc((size_t)n, sizeof(long long));
	int p, ret = -1;

	if (!inv || !pairs) {
		error_set(err, ERR_NOMEM, "out of memory looking for resampling");
		goto cleanup;
	}
	for (p = 0; p < nplanes; p++)
		if (add_votes(bands + (size_t)p * (size_t)nb * (size_t)n, nb, n, g, lines - (nb - 1) * g,
			      inv, pairs, err))
			goto cleanup;
	pick(inv, pairs, n, grid->on > 0, a);
	if (grid->on < 0) {
		int i, harmonic = 0;

		for (i = 0; i < a->ncand; i++)
			harmonic |= resampling_grid_harmonic(a->cand[i], n);
		if (harmonic) {
			grid->on = grid_quiet_excess(grid->plane0, grid->mask) >= GRID_MIN_QUIET_EXCESS;
			if (grid->on) {
				memset(a, 0, sizeof(*a));
				a->resolution = 1.0;
				pick(inv, pairs, n, 1, a);
			}
		}
	}
	ret = 0;
cleanup:
	free(inv);
	free(pairs);
	return ret;
}

int resampling_detect(struct resampling_collect *c, const struct plane_src *plane0,
		      const uint8_t *mask, double blockiness, struct resampling_result *out,
		      struct error *err)
{
	struct grid_state grid = { blockiness >= GRID_MIN_BLOCKINESS ? 1 : -1, plane0, mask };

	memset(out, 0, sizeof(*out));
	out->u.resolution = out->v.resolution = 1.0;
	if (count_repeats(plane0, mask, out, err))
		return -1;
	if (!out->u.detected &&
	    detect_axis(c->rows, c->sv, c->w, c->gv, c->h, c->nplanes, &grid, &out->u, err))
		return -1;
	if (!out->v.detected &&
	    detect_axis(c->cols, c->su, c->h, c->gu, c->w, c->nplanes, &grid, &out->v, err))
		return -1;
	return 0;
}

/* -- tiles ------------------------------------------------------------- */

/*
 * Hann-windowed exp(-i 2 pi (f0 + d / tile) (i - centre)), d = -1, 0, 1,
 * TILE_CONTROL_BINS and -TILE_CONTROL_BINS: the 2 * TILE_KERNELS floats
 * (re, im per d) of texel i at k + i * stride, so that a line's sums read
 * them texel by texel (tile_lines).
 */
static void tile_kernels(double f0, int tile, size_t stride, float *k)
{
	static const int bins[TILE_KERNELS] = { -1, 0, 1, TILE_CONTROL_BINS, -TILE_CONTROL_BINS };
	int d, i;

	for (d = 0; d < TILE_KERNELS; d++)
		for (i = 0; i < tile; i++) {
			double t = i - 0.5 * (tile - 1), win = 0.5 - 0.5 * cos(2.0 * PI * (i + 0.5) / tile);
			double a = -2.0 * PI * (f0 + (double)bins[d] / tile) * t;
			float *o = k + (size_t)i * stride + 2 * (size_t)d;

			o[0] = (float)(win * cos(a));
			o[1] = (float)(win * sin(a));
		}
}

/*
 * One tile line of 'tile' values (v[i * stride]) through the kernels of nf candidates (k:
 * candidate c's, tile_kernels' layout with stride 2 * TILE_KERNELS, at k +
 * c * 2 * TILE_KERNELS * tile): adds, per candidate c, Y(f0)^2 + 2 Y(f0 +
 * 1) Y(f0 - 1) (bins) to acc[c][0..1] (re, im) and its magnitude to
 * acc[c][2]; the control's to acc[c][3..6].
 *
 * Each of a candidate's 2 * TILE_KERNELS sums adds its float products
 * k v[i] as doubles in the order i = 0 .. tile - 1, as a loop per kernel
 * did; only the sums are interleaved (texel outer, the sums in registers),
 * so they no longer wait on one another: the same operations on the same
 * values, the same bits.
 */
static void tile_lines(const float *v, int stride, const float *k, int tile, int nf,
		       double acc[][TILE_ACC])
{
	double s[RESAMPLING_MAX_CANDIDATES * 2 * TILE_KERNELS];
	int i, j, c;

	for (c = 0; c < nf; c++) {
		const float *kc = k + 2 * TILE_KERNELS * (size_t)tile * (size_t)c;
		double sc[2 * TILE_KERNELS] = { 0 };

		for (i = 0; i < tile; i++) {
			const float *ki = kc + 2 * TILE_KERNELS * (size_t)i;
			float vi = v[(size_t)i * (size_t)stride];

			#pragma GCC unroll 10
			for (j = 0; j < 2 * TILE_KERNELS; j++)
				sc[j] += (double)(ki[j] * vi);
		}
		memcpy(s + 2 * TILE_KERNELS * c, sc, sizeof(sc));
	}
	for (c = 0; c < nf; c++) {
		const double *re = s + 2 * TILE_KERNELS * c, *im = re + 1;
		double *q = acc[c];

		/* re[2 d], im[2 d]: kernel d of tile_kernels' bins */
		/* Y0^2 + 2 Y+ Y- */
		q[0] += re[2] * re[2] - im[2] * im[2] + 2.0 * (re[0] * re[4] - im[0] * im[4]);
		q[1] += 2.0 * re[2] * im[2] + 2.0 * (re[0] * im[4] + im[0] * re[4]);
		q[2] += re[2] * re[2] + im[2] * im[2] + 2.0 * sqrt((re[0] * re[0] + im[0] * im[0]) *
								   (re[4] * re[4] + im[4] * im[4]));
		/* the control: Yc^2 (q[3..4]), |Yc|^2 (q[5]), and |Y(f0 - TILE_CONTROL_BINS)|^2 (q[6]) */
		q[3] += re[6] * re[6] - im[6] * im[6];
		q[4] += 2.0 * re[6] * im[6];
		q[5] += re[6] * re[6] + im[6] * im[6];
		q[6] += re[8] * re[8] + im[8] * im[8];
	}
}

/*
 * The tile at (x0, y0) of 'span' lines of 'tile' texels along axis a (0:
 * lines along u, one per row), texel by texel: texel i of line j at
 * block[i * span + j], the same values plane_src_at gives; ok[j] 0 when
 * keep (may be NULL) leaves out the line or the mask any of its texels
 * (the line says nothing).
 * Read row by row, each row's texels in order: a column read alone steps
 * by the map's width, whose 4 KiB multiples all fall in one set of the L1
 * cache.
 */
static void tile_gather(const struct plane_src *p, const uint8_t *mask, const uint8_t *keep, int x0, int y0,
			int a, int tile, int span, float *block, uint8_t *ok)
{
	size_t w = (size_t)p->w;
	int rows = a ? tile : span, n = a ? span : tile, r, i;

	for (i = 0; i < span; i++)
		ok[i] = !keep || keep[(a ? x0 : y0) + i];
	for (r = 0; r < rows; r++) {
		size_t o = (size_t)(y0 + r) * w + (size_t)x0;
		const uint8_t *m = mask ? mask + o : NULL;
		/* a: row r is texel r of every line; else it is line r */
		float *dst = a ? block + (size_t)r * (size_t)span : block + r;
		size_t step = a ? 1 : (size_t)span;

		if (!a && !ok[r]) {
			/* a line not kept says nothing: not read, its sums taken over zeros */
			for (i = 0; i < n; i++)
				dst[(size_t)i * step] = 0.0f;
			continue;
		}
		if (m && a) {
			#pragma omp simd
			for (i = 0; i < n; i++)
				ok[i] &= m[i] != 0;
		} else if (m) {
			ok[r] = !memchr(m, 0, (size_t)n);
		}
		if (p->plane && a)
			memcpy(dst, p->plane + o, (size_t)n * sizeof(float));
		else if (p->plane)
			for (i = 0; i < n; i++)
				dst[(size_t)i * step] = p->plane[o + (size_t)i];
		else
			for (i = 0; i < n; i++)
				dst[(size_t)i * step] = plane_slope(p->xyz + 3 * (o + (size_t)i), p->comp);
	}
}

/*
 * Up to TILE_GROUP gathered lines of a tile (line g's texel i at lines[i *
 * span + g], those with ok[g]), in line order, through tile_lines: each
 * line less its mean (the window's leakage of the level, alike in every
 * line, is coherent at any frequency: a tile of flat paint confirmed every
 * candidate); a flat line says nothing.  How many lines counted.  Each
 * line's sum adds its texels in order from 0.0 and its lines reach acc in
 * order, as one line at a time did: the lines' sums are only taken side by
 * side, one per SIMD lane, so they no longer wait on one another.
 */
static int tile_group(float *lines, int span, const uint8_t *ok, int ng, const float *k, int tile, int nf,
		      double acc[][TILE_ACC])
{
	double sum[TILE_GROUP];
	float lo[TILE_GROUP], hi[TILE_GROUP], mean[TILE_GROUP];
	int g, ii, counted = 0;

	for (g = 0; g < ng; g++) {
		sum[g] = 0.0;
		lo[g] = hi[g] = lines[g];
	}
	for (ii = 0; ii < tile; ii++) {
		const float *row = lines + (size_t)ii * (size_t)span;

		#pragma omp simd
		for (g = 0; g < ng; g++) {
			float v = row[g];

			sum[g] += v;
			lo[g] = v < lo[g] ? v : lo[g];
			hi[g] = v > hi[g] ? v : hi[g];
		}
	}
	for (g = 0; g < ng; g++)
		mean[g] = (float)(sum[g] / tile);
	for (ii = 0; ii < tile; ii++) {
		float *row = lines + (size_t)ii * (size_t)span;

		#pragma omp simd
		for (g = 0; g < ng; g++)
			row[g] -= mean[g];
	}
	for (g = 0; g < ng; g++) {
		if (!ok[g] || lo[g] == hi[g])
			continue;
		counted++;
		tile_lines(lines + g, span, k, tile, nf, acc);
	}
	return counted;
}

/*
 * The tiles for nf mirror frequencies f0[] at once (interpolation) or for
 * replication (nf 1, f0 unused): out[i * nx * ny + t].  The texels of a
 * tile line are gathered once for all of them.  Tile t is the map's tile
 * (t % nx, t / nx) times 'step' (1: every tile).
 */
static int tiles_run(const struct plane_src *plane0, const uint8_t *mask, const struct resampling_axis *axis,
		     const double *f0, int nf, int a, int tile, int span, const uint8_t *keep, int step,
		     int nx, int ny, signed char *out, float *phase, struct error *err)
{
	int w = plane0->w, h = plane0->h, t, i;
	size_t nt = (size_t)nx * (size_t)ny, texels = (size_t)w * (size_t)h;
	float *k = malloc(2 * TILE_KERNELS * (size_t)tile * (size_t)nf * sizeof(float));
	/* per thread: a tile's lines (tile_gather) and their mask verdicts */
	size_t per = (size_t)span * (size_t)tile;
	float *blocks = malloc(per * (size_t)omp_get_max_threads() * sizeof(float));
	uint8_t *oks = malloc((size_t)span * (size_t)omp_get_max_threads());

	if (!k || !blocks || !oks) {
		free(k);
		free(blocks);
		free(oks);
		return error_set(err, ERR_NOMEM, "out of memory looking for resampling in a %dx%d map", w, h);
	}
	for (i = 0; i < nf; i++)
		tile_kernels(f0[i], tile, 2 * TILE_KERNELS, k + 2 * TILE_KERNELS * (size_t)tile * (size_t)i);
	/* a spread subset reads only its tiles: a small pass runs on one thread (plane_src.h) */
	if (step > 1)
		texels = nt * (size_t)tile * (size_t)span;
	#pragma omp parallel for schedule(dynamic, 1) if (texels >= PLANE_PARALLEL_TEXELS)
	for (t = 0; t < nx * ny; t++) {
		int tw = a ? span : tile, th = a ? tile : span;
		int tx = t % nx * step, ty = t / nx * step, x0 = tx * tw, y0 = ty * th, lines = 0, c, x1, y1;
		double acc[RESAMPLING_MAX_CANDIDATES][TILE_ACC], same = 0.0, pairs = 0.0;
		float *block = blocks + per * (size_t)omp_get_thread_num();
		uint8_t *ok = oks + (size_t)span * (size_t)omp_get_thread_num();
		int j, j0;

		/*
		 * Tiles taller than 'tile' (keep given): the last across ends at
		 * the map's edge, overlapping the one before, so a map not a
		 * multiple of span tall is read across all of it.
		 */
		if (keep && a && x0 + tw > w && w >= tw)
			x0 = w - tw;
		if (keep && !a && y0 + th > h && h >= th)
			y0 = h - th;
		x1 = x0 + tw < w ? x0 + tw : w;
		y1 = y0 + th < h ? y0 + th : h;

		memset(acc, 0, sizeof(acc));
		for (c = 0; c < nf; c++) {
			out[(size_t)c * nt + (size_t)t] = -1;
			if (phase)
				phase[(size_t)c * nt + (size_t)t] = NAN;
		}
		if (x1 - x0 < tw || y1 - y0 < th)
			continue;	/* partial tiles at the edges: too short a window */
		tile_gather(plane0, mask, keep, x0, y0, a, tile, span, block, ok);
		for (j = 0; j < span; j++) {
			const float *line = block + j;
			int ii;

			if (!axis->nearest || !ok[j])
				continue;
			lines++;
			for (ii = 1; ii < tile; ii++) {
				pairs += 1.0;
				same += line[(size_t)ii * (size_t)span] == line[(size_t)(ii - 1) * (size_t)span];
			}
		}
		for (j0 = 0; j0 < span && !axis->nearest; j0 += TILE_GROUP)
			lines += tile_group(block + j0, span, ok + j0, span - j0 < TILE_GROUP ? span - j0 : TILE_GROUP,
					    k, tile, nf, acc);
		if (lines < TILE_MIN_LINES)
			continue;
		if (axis->nearest) {
			double expect = 1.0 - axis->resolution;	/* the map's share of repeats */

			out[t] = same >= TILE_REPEAT_SHARE * expect * pairs &&
				 same <= (1.0 - 0.5 * axis->resolution) * pairs;
		} else {
			for (c = 0; c < nf; c++) {
				const double *q = acc[c];
				double fp = f0[c] + (double)TILE_CONTROL_BINS / tile;
				double fm = f0[c] - (double)TILE_CONTROL_BINS / tile;
				double ctl = hypot(q[3], q[4]);
				int yes = q[2] > 0.0 && hypot(q[0], q[1]) >= TILE_MIN_COHERENCE * q[2];

				/* lines alike with no stopband (an edge), or one profile: nothing */
				if (yes && q[5] > 0.0 && ctl >= TILE_MIN_COHERENCE * q[5] &&
				    (ctl >= TILE_ONE_PROFILE * q[5] || q[5] * fp * fp >= TILE_EDGE_RATIO * q[6] * fm * fm))
					yes = -1;
				out[(size_t)c * nt + (size_t)t] = (signed char)yes;
				/*
				 * The pairs' phase less what the window's centre
				 * adds: the source grid's phase (resampling.h).
				 */
				if (phase && yes > 0)
					phase[(size_t)c * nt + (size_t)t] = (float)remainder(
						atan2(q[1], q[0]) - 4.0 * PI * f0[c] * ((a ? y0 : x0) + 0.5 * (tile - 1)),
						2.0 * PI);
			}
		}
	}
	free(k);
	free(blocks);
	free(oks);
	return 0;
}

/* The centre along axis a of tile t of nx across (resampling_tiles_candidates' layout). */
static double tile_centre(int t, int a, int nx, int tile)
{
	return (a ? t / nx : t % nx) * tile + 0.5 * (tile - 1);
}

int resampling_in_phase(const signed char *shows, const float *phase, int a, int tile, int nx, int ny,
			int n)
{
	int t, k, best = 0, nt = nx * ny;

	for (k = -PHASE_DRIFT_STEPS; k <= PHASE_DRIFT_STEPS; k++) {
		double slope = 2.0 * PI * PHASE_MAX_DRIFT * k / PHASE_DRIFT_STEPS / n, re = 0.0, im = 0.0, mean;
		int in = 0;

		for (t = 0; t < nt; t++)
			if (shows[t] > 0) {
				re += cos(phase[t] - slope * tile_centre(t, a, nx, tile));
				im += sin(phase[t] - slope * tile_centre(t, a, nx, tile));
			}
		mean = atan2(im, re);
		for (t = 0; t < nt; t++)
			in += shows[t] > 0 &&
			      fabs(remainder(phase[t] - slope * tile_centre(t, a, nx, tile) - mean, 2.0 * PI)) <=
				      PHASE_REACH;
		best = in > best ? in : best;
	}
	return best;
}

int resampling_tiles(const struct plane_src *plane0, const uint8_t *mask,
		     const struct resampling_axis *axis, int a, int tile, int nx, int ny,
		     signed char *out, struct error *err)
{
	double f0 = axis->source / (2.0 * (a ? plane0->h : plane0->w));

	return tiles_run(plane0, mask, axis, &f0, 1, a, tile, tile, NULL, 1, nx, ny, out, NULL, err);
}

int resampling_tiles_candidates(const struct plane_src *plane0, const uint8_t *mask,
				const struct resampling_axis *axis, int a, int tile, int span,
				const uint8_t *keep, int nx, int ny, signed char *out, float *phase,
				struct error *err)
{
	double f0[RESAMPLING_MAX_CANDIDATES];
	int i;

	for (i = 0; i < axis->ncand; i++)
		f0[i] = axis->cand[i] / (2.0 * (a ? plane0->h : plane0->w));
	return tiles_run(plane0, mask, axis, f0, axis->ncand, a, tile, span, keep, 1, nx, ny, out, phase, err);
}

int resampling_tiles_spread(const struct plane_src *plane0, const uint8_t *mask,
			    const struct resampling_axis *axis, int a, int tile, int step, int nx, int ny,
			    signed char *out, struct error *err)
{
	double f0[RESAMPLING_MAX_CANDIDATES];
	int i;

	for (i = 0; i < axis->ncand; i++)
		f0[i] = axis->cand[i] / (2.0 * (a ? plane0->h : plane0->w));
	return tiles_run(plane0, mask, axis, f0, axis->ncand, a, tile, tile, NULL, step, nx, ny, out, NULL,
			 err);
}
