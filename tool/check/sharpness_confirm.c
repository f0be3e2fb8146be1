/*
 * sharpness_confirm.c - an enlargement the DCT offers (resampling.h) must
 * show in the map's tiles too.  Each axis's candidates, smallest source
 * first, are judged in tiles (resampling_tiles_candidates): the first
 * whose mirror pairs keep their phase over enough of them, in one source
 * grid, with the blur part agreeing, is the axis's source; none, and the
 * axis is not enlarged.  An axis across one found enlarged is judged on
 * the source's own lines (confirm_across).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "check/sharpness.h"

/*
 * An enlargement found in the DCT must show locally too: the mirror pairs
 * keep their phase (resampling_tiles) over CONFIRM_SHARE of the tiles that
 * can be judged, and the band energies must not call the axis far softer
 * (they read at least half of m / n; an enlargement's bands read about m /
 * n or more) nor far sharper (bands_agree, below).  Crisp edges on flat
 * paint flip DCT signs about some indices over the whole map (a step is
 * consistent with many source grids) but
 * leave few phase-locked pairs in the tiles between them; a sharp map that
 * holds an enlarged layer under its own fine detail (a sum of octaves of
 * noise) has the mirror too, but the detail on top breaks the phase.
 * Measured (docs/measurements.md): enlargements of the real maps' crops 62
 * to 100% of the tiles; the false mirrors of originals 17 to 49% (the
 * WaterBottle's flat paint and decals the most); of a blurred normal map
 * 50%, its bands reading 0.37 against 0.88.  Those shares counted tiles of
 * flat paint, which confirmed any candidate (resampling.c, tiles_run);
 * now that they say nothing the share asked is 0.45 (the bench's 256
 * crops: 0.55 left 21 WaterBottle readings off, 0.45 15; the
 * originals' sweep 12 of 58 crops under 0.9 at 0.45 and 0.55 alike).
 */
#define CONFIRM_TILE 64
#define CONFIRM_SHARE 0.45

/*
 * Nor may the bands call the axis far sharper than the source.  An axis
 * enlarged from m of n texels holds nothing above the source's Nyquist, m /
 * (2 n) cycles per texel, but the interpolation kernel's images of the
 * source spectrum, so above about 2x its top octave is nearly empty and the
 * bands read near m / n.  Measured (docs/measurements.md, "False sources on
 * originals (issue 9.1)"): every enlargement the bench's 256 and 1024
 * crops and the unit tests confirm reads at most 1.95 m / n (a 2x one,
 * 0.973 for 0.5; 4x at most 1.90); the WaterBottle's 512 crop at (1536, 0),
 * an original whose v took a false 166 of 512 from tiles of anti-aliased
 * label text on flat grey (a few strokes whose columns share their edges,
 * coherent by their shape), reads 0.873, 2.69 times 166 / 512.  The limit
 * sits at their geometric middle.  It cannot act at m / n >= 1 /
 * CONFIRM_MAX_SHARPER (the bands read at most 1): only sources under
 * 0.43 n.
 */
#define CONFIRM_MAX_SHARPER 2.3

/* The bands agree with an enlargement to 'resolution' (m / n) along the axis. */
static int bands_agree(double blur, double resolution)
{
	return blur >= 0.5 * resolution && blur <= CONFIRM_MAX_SHARPER * resolution;
}

/*
 * And the tiles that show it must show one source grid (issue 9.1, "Long
 * straight edges", docs/measurements.md).  A tile whose lines are alike
 * (a soft straight edge or seam crossing all of them) is coherent at any
 * frequency and its edge's falloff passes for a stopband (resampling.c,
 * TILE_EDGE_RATIO), so long axis-aligned edges confirm false sources:
 * held-out originals (a forest photo's tree trunks, 644 of 1024 in u in
 * 117 of 251 judged tiles; a soft painting's strokes, 518 of 1024 in 103
 * of 156).  Such a tile's pairs take the phase of its own edges, while an
 * enlargement's take the source grid's, one for the map
 * (resampling_in_phase).  Measured at PHASE_REACH pi / 3: those two 49%
 * and 51% of their yes tiles in phase; true enlargements 88 to 100% (the
 * WaterBottle's 256 crop enlarged along v by the five blending kernels,
 * the held-out FallenLeaf crop's Blackman-Harris 1.5x v-only, 7 of 8, a
 * tile from failing the share).  The limit sits between.  Only on an
 * axis read on all its lines: across an enlargement the WaterBottle's
 * 1024 crop enlarged 2x by Catmull-Rom takes u 534 of 1024 (the true 512
 * is no DCT candidate) in 44 of its 94 tiles, 29 of them in phase, a
 * reading within 10% of the truth that the rule lost (u 0.618 from the
 * blur part); the four held-out false sources were all on all lines.
 */
#define CONFIRM_IN_PHASE 0.7

static int one_grid_phase(int in_phase, int yes)
{
	return in_phase >= CONFIRM_IN_PHASE * yes;
}

/*
 * Small enlargements by the non-interpolating kernels (issue 9.1).  The
 * tiles judge the mirror pairs next to the source Nyquist f0, where the
 * enlargement holds the source's own top band: after a reduction and
 * Mitchell's (B = C = 1/3; Mitchell & Netravali, "Reconstruction filters
 * in computer graphics", SIGGRAPH 1988) response there, 0.38 of the
 * passband (its Fourier transform at half a cycle per source texel,
 * integrated from the kernel), the pairs sit near the 8-bit rounding's
 * noise, and a tile's phase coherence, about signal / (signal + noise),
 * falls under TILE_MIN_COHERENCE in most tiles.  It is worst at small
 * factors: the source's band near its Nyquist is squeezed into a map band
 * 1 / k as wide (k the factor), k times denser against the same rounding
 * noise per bin, so the pairs stand the least above the noise at 1.25x.
 * Measured (docs/measurements.md, "1.25x by the non-interpolating
 * kernels"): the Lee tangent map's 1024 crop enlarged 1.25x by Mitchell
 * and Blackman-Harris has its source 819 as the DCT's one candidate
 * (shares 0.31 to 0.60, its neighbours at most 0.23) but confirms in 20
 * to 45% of the tiles, and the blur part reads the kernel's passband
 * droop as lost detail (u 0.685 and 0.717 for 0.800).  So a candidate of a small
 * enlargement (source at least WEAK_MIN_SOURCE of the axis: factors up
 * to 1.43; the tangent map's crops confirm every true source from 1.5x)
 * that the tiles do not confirm is still taken when it shows in at least
 * WEAK_TILE_SHARE of them and the blur part, an independent reading,
 * agrees: at most m / n (the axis has no detail above the source's
 * Nyquist) and at least WEAK_DROOP of it (the droop: Mitchell and
 * Blackman-Harris read 0.86 and 0.90 of Lanczos-3's 0.794 on that crop).
 * The rule never reads the axis lower than its blur part does (the other
 * axis is then read across it, as across any enlargement); an original's
 * crisp axis reads more than any candidate's m / n, and a soft crop's
 * false mirrors show in no tile (the WaterBottle's
 * 512 crop at (1536, 1536): 454 of 512, 0 tiles, blur 0.818).  Only on an
 * axis read on all its lines: across an enlargement the axis's blur part
 * is read afterwards on the source's lines (sharpness_blur_decimated), and the blur
 * on all lines is no reading of it (the WaterBottle's 256 crop, nearest 4x
 * along v only: u took a false 207 of 256 against 0.740 on all rows, the
 * source's rows reading 1.000).  Nor at a JPEG grid harmonic n u / 8 of
 * the coefficients a quantiser zeroes (resampling_grid_harmonic: u = 5 to
 * 7, within the reach the DCT's pick uses), blocky or not: white noise summed over six octaves
 * (1/f^2), its 8x8 blocks' coefficients from 6 up zeroed, at 1024,
 * enlarged 1.25x by Mitchell, took 768 of 1024 (u = 6) for its source 819
 * (its blockiness under resampling.c's gate).
 */
#define WEAK_MIN_SOURCE 0.7
#define WEAK_TILE_SHARE 0.15
#define WEAK_DROOP 0.85

static int weak_mirror_agrees(const struct resampling_axis *ax, int n, double blur, int yes,
			      int judged)
{
	return !resampling_grid_harmonic(ax->source, n) && ax->source >= WEAK_MIN_SOURCE * n &&
	       judged > 0 && yes >= WEAK_TILE_SHARE * judged && blur <= ax->resolution &&
	       blur >= WEAK_DROOP * ax->resolution;
}

/*
 * How many tiles of 'span' lines an axis of n lines is cut into across the
 * axis confirmed (whole 0: enough to cover it, the last one overlapping
 * the one before).  Across a replication (whole 1) only whole tiles count,
 * as on the source itself: its picked lines are the source's lines, and
 * span holds CONFIRM_TILE of them, so the tiles are the ones the source's
 * own confirmation would judge, and u reads what the source reads.  A last
 * tile overlapping the one before (resampling.c, tiles_run) judged the
 * source's last lines twice: SheenCloth's weave (its u spectrum's comb
 * has teeth paired about 196 of 256, as a mirror would) confirmed a false
 * u source 196 under a nearest 1.5x v-only enlargement in 7 of 12 tiles,
 * where its 171-row source confirms it in 3 of 8 and reads u 1.000
 * (docs/measurements.md, "The confusion table (issue 9)", the SheenCloth
 * paragraph).  Across an interpolation the picked lines are
 * blends, no tiles of the source, and the overlap stays: without it the
 * WaterBottle's 256 crop lost true sources (11 to 14 readings off).  So it
 * does where fewer than ACROSS_MIN_WHOLE whole tiles fit: one row of 4
 * tiles then decides alone, and soft noise under two crisp decals
 * replicated 3x along v (85 source rows of a 256 map) confirmed a false u
 * source in it (u 0.680 for its blur part's 0.560; measured,
 * tests/unit/test_resolution_real.c, v_only_replication_reads_the_source).
 */
#define ACROSS_MIN_WHOLE 2

static int tiles_across(int n, int span, int whole)
{
	return whole && n / span >= ACROSS_MIN_WHOLE ? n / span : (n + span - 1) / span;
}

/*
 * An axis whose lines are alike (issue 9.1: the WaterBottle base colour's
 * horizontal bands, decals and label text on flat paint) hides its
 * enlargement from the DCT: the few long edges across it put one comb of
 * sign flips in every spectral row (resampling.h, rect(x) step(y)), and
 * the true source's mirror is not even a local maximum of the share (its
 * 1024 crop enlarged from 683 rows: share -0.10 to 0.17 at 683, while 240,
 * 295, 322, 459 or 751, teeth of the comb also in the original, take the
 * candidate list).  The tiles still see it: the source's mirror pairs keep
 * their phase in 65 to 72% of the judged tiles, against 5 to 11% at the
 * same indices in the original crop.  So when no candidate confirms and
 * the blur part reads the axis soft (under SCAN_MAX_BLUR: an original's
 * crisp axis reads 0.99 to 1, and is not scanned), the sources that the
 * bands allow (bands_agree: blur / CONFIRM_MAX_SHARPER to blur, an
 * enlargement's bands read at least m / n) are tried in the tiles, in
 * steps of n / SCAN_STEP_DIV (the tile share stays above 0.5 within 16 of
 * 683 at n = 1024: a 64-texel tile's bin is n / 32 indices wide) and then
 * in quarter steps about the best, and the best is taken when it shows in
 * SCAN_SHARE of the judged tiles, above CONFIRM_SHARE since it is the best
 * of up to n / SCAN_STEP_DIV + 4 tries.  Only in maps of at least
 * SCAN_MIN_TILES tiles: the statistic of a 256 crop's 16 tiles is too weak
 * for a maximum over that many tries.
 *
 * The steps are ranked on a spread subset of at most SCAN_SPREAD tiles
 * (every step-th tile along both axes of the map) and only the SCAN_KEEP
 * best there are judged on all tiles (one pass): the subset's shares are
 * no estimate of the map's (the WaterBottle's 1024 crop enlarged 1.5x in v
 * by Lanczos-3: 683 in 17 of 34 judged tiles of its subset, 101 of 151 of
 * all), but in every enlargement measured the true source ranked first
 * (docs/measurements.md, "The WaterBottle's v").  The quarter steps are
 * tried only about a best that shows in CONFIRM_SHARE of all the tiles:
 * they moved the share by at most 0.02 (its bin is 4 quarter steps wide),
 * so a best under that cannot reach SCAN_SHARE.
 *
 * Nor is a best near a JPEG grid harmonic n u / 8 of the coefficients a
 * quantiser zeroes taken (resampling_grid_harmonic, blocky or not, as
 * weak_mirror_agrees): the grid's mirror shows in the tiles as an
 * enlargement's does, and the scan's best lands anywhere on the tiles'
 * broad peak about it, so within half a coarse step more.  Measured on
 * the held-out photos (tests/bench/resolution_heldout.sh, TUNE; 2560x1600
 * JPEGs, v read 1.000): bests 320 of 512 (0 off 5 n / 8) and 638 and 637
 * of 1024 (2 and 3 off) in 62 to 78% of the tiles, all three found
 * enlarged without this rule; the WaterBottle's true sources lie 43 or
 * more from a harmonic.  Axis a, all its lines; it sets ax->detected,
 * source and resolution when it finds one.
 */
#define SCAN_MAX_BLUR 0.98
#define SCAN_STEP_DIV 128
#define SCAN_SHARE 0.6
#define SCAN_MIN_TILES 64
#define SCAN_SPREAD 64
#define SCAN_KEEP RESAMPLING_MAX_CANDIDATES	/* one pass over all tiles */

/*
 * judged[i] and yes[i]: how many of the nt tiles can tell, and show,
 * candidate i (shows laid out as resampling_tiles_candidates fills it).
 */
static void tile_counts(const signed char *shows, int nt, int ncand, int *judged, int *yes)
{
	int i, t;

	for (i = 0; i < ncand; i++) {
		const signed char *s = shows + (size_t)i * (size_t)nt;

		for (t = 0, judged[i] = 0, yes[i] = 0; t < nt; t++) {
			judged[i] += s[t] >= 0;
			yes[i] += s[t] > 0;
		}
	}
}

/* The up to SCAN_KEEP steps from lo to hi (every 'coarse') the subset shows most, best first: how many. */
static int scan_spread(const struct plane_src *plane0, const uint8_t *mask, int a, int lo, int hi,
		       int coarse, int *kept, struct error *err)
{
	int wx = plane0->w / CONFIRM_TILE, wy = plane0->h / CONFIRM_TILE, step = 1, nx, ny, nkept = 0, m, i, j;
	double share[SCAN_KEEP];
	struct resampling_axis probe;
	signed char *shows;

	while (((wx + step - 1) / step) * ((wy + step - 1) / step) > SCAN_SPREAD)
		step++;
	nx = (wx + step - 1) / step;
	ny = (wy + step - 1) / step;
	shows = malloc((size_t)nx * (size_t)ny * RESAMPLING_MAX_CANDIDATES);
	if (!shows)
		return error_set(err, ERR_NOMEM, "out of memory measuring tiles");
	for (m = lo; m <= hi;) {
		int judged[RESAMPLING_MAX_CANDIDATES], yes[RESAMPLING_MAX_CANDIDATES];

		memset(&probe, 0, sizeof(probe));
		for (; probe.ncand < RESAMPLING_MAX_CANDIDATES && m <= hi; m += coarse)
			probe.cand[probe.ncand++] = m;
		if (resampling_tiles_spread(plane0, mask, &probe, a, CONFIRM_TILE, step, nx, ny, shows, err)) {
			free(shows);
			return -1;
		}
		tile_counts(shows, nx * ny, probe.ncand, judged, yes);
		for (i = 0; i < probe.ncand; i++) {
			double s = judged[i] > 0 ? (double)yes[i] / judged[i] : 0.0;

			if (yes[i] == 0)
				continue;
			/* insert, best first; ties keep the smaller source first */
			for (j = nkept < SCAN_KEEP ? nkept++ : SCAN_KEEP; j > 0 && share[j - 1] < s; j--)
				if (j < SCAN_KEEP) {
					share[j] = share[j - 1];
					kept[j] = kept[j - 1];
				}
			if (j < SCAN_KEEP) {
				share[j] = s;
				kept[j] = probe.cand[i];
			}
		}
	}
	free(shows);
	return nkept;
}

/* c lies within reach of an index resampling_grid_harmonic calls a JPEG grid harmonic */
static int scan_at_grid(int c, int n, int reach)
{
	int d;

	for (d = 0; d <= reach; d++)
		if (resampling_grid_harmonic(c - d, n) || resampling_grid_harmonic(c + d, n))
			return 1;
	return 0;
}

static int scan_for_source(const struct plane_src *plane0, const uint8_t *mask,
			   struct resampling_axis *ax, int a, double blur, struct error *err)
{
	int n = a ? plane0->h : plane0->w, nx = (plane0->w + CONFIRM_TILE - 1) / CONFIRM_TILE;
	int ny = (plane0->h + CONFIRM_TILE - 1) / CONFIRM_TILE, nt = nx * ny;
	int lo = (int)ceil(blur * n / CONFIRM_MAX_SHARPER), hi = (int)floor(blur * n);
	int coarse = n / SCAN_STEP_DIV > 1 ? n / SCAN_STEP_DIV : 1, fine = coarse / 4 > 1 ? coarse / 4 : 1;
	int best = -1, best_judged = 0, best_yes = 0, i, m, pass, kept[SCAN_KEEP], nkept;
	struct resampling_axis probe;
	signed char *shows;

	if (!(blur < SCAN_MAX_BLUR) || nt < SCAN_MIN_TILES)
		return 0;
	if (hi > n - n / 16)
		hi = n - n / 16;	/* resampling.c's MAX_DIV: from 1.07x */
	nkept = scan_spread(plane0, mask, a, lo, hi, coarse, kept, err);
	if (nkept <= 0)
		return nkept;
	shows = malloc((size_t)nt * RESAMPLING_MAX_CANDIDATES);
	if (!shows)
		return error_set(err, ERR_NOMEM, "out of memory measuring tiles");
	/* pass 0: the kept steps on all tiles; then the quarter steps about the best */
	for (pass = 0, m = 0; pass < 2; pass++) {
		int judged[RESAMPLING_MAX_CANDIDATES], yes[RESAMPLING_MAX_CANDIDATES], centre = best;

		memset(&probe, 0, sizeof(probe));
		if (pass == 0)
			for (; probe.ncand < nkept; probe.ncand++)
				probe.cand[probe.ncand] = kept[probe.ncand];
		else if (best >= 0 && best_yes >= CONFIRM_SHARE * best_judged)
			for (m = centre - coarse / 2; m <= centre + coarse / 2; m += fine)
				if (m != centre && probe.ncand < RESAMPLING_MAX_CANDIDATES)
					probe.cand[probe.ncand++] = m;
		if (!probe.ncand)
			break;
		if (resampling_tiles_candidates(plane0, mask, &probe, a, CONFIRM_TILE, CONFIRM_TILE, NULL, nx,
						ny, shows, NULL, err)) {
			free(shows);
			return -1;
		}
		tile_counts(shows, nt, probe.ncand, judged, yes);
		for (i = 0; i < probe.ncand; i++)
			if (judged[i] >= SCAN_MIN_TILES / 2 &&
			    (best < 0 || (double)yes[i] * best_judged > (double)best_yes * judged[i])) {
				best = probe.cand[i];
				best_judged = judged[i];
				best_yes = yes[i];
			}
	}
	free(shows);
	if (best >= 0 && best_yes >= SCAN_SHARE * best_judged && !scan_at_grid(best, n, coarse / 2)) {
		ax->detected = 1;
		ax->source = best;
		ax->resolution = (double)best / n;
		ax->score = 0.0;	/* not the DCT's: its share there is no evidence */
	}
	return 0;
}

void sharpness_shown_release(struct sharpness_shown *s)
{
	int a;

	if (!s)
		return;
	for (a = 0; a < 2; a++) {
		free(s->shows[a]);
		s->shows[a] = NULL;
	}
}

const signed char *sharpness_shown_find(const struct sharpness_shown *s, int a, int source, int tile,
					int nx, int ny)
{
	int i;

	if (!s || !s->shows[a] || s->tile[a] != tile || s->nx[a] != nx || s->ny[a] != ny)
		return NULL;
	for (i = 0; i < s->ncand[a]; i++)
		if (s->cand[a][i] == source)
			return s->shows[a] + (size_t)i * (size_t)nx * (size_t)ny;
	return NULL;
}

/*
 * Keeps the verdicts of a pass on all lines for sharpness_shown_find (a
 * later pass on the same axis replaces them); without memory it keeps
 * none, and the readings judge the tiles again.
 */
static void shown_keep(struct sharpness_shown *s, int a, const struct resampling_axis *ax, int nx, int ny,
		       const signed char *shows)
{
	size_t n = (size_t)nx * (size_t)ny * (size_t)ax->ncand;
	signed char *copy = malloc(n);

	free(s->shows[a]);
	s->shows[a] = copy;
	if (!copy)
		return;
	memcpy(copy, shows, n);
	s->tile[a] = CONFIRM_TILE;
	s->nx[a] = nx;
	s->ny[a] = ny;
	s->ncand[a] = ax->ncand;
	memcpy(s->cand[a], ax->cand, sizeof(s->cand[a]));
}

/*
 * Axis a's candidates in tiles of CONFIRM_TILE by span lines (keep: only
 * those lines); with shown given (only on all lines), the verdicts are
 * kept there too.
 */
static int confirm_locally(const struct plane_src *plane0, const uint8_t *mask,
			   struct resampling_axis *ax, int a, double blur, int span, const uint8_t *keep,
			   int whole, struct sharpness_shown *shown, struct error *err)
{
	int tw = a ? span : CONFIRM_TILE, th = a ? CONFIRM_TILE : span;
	int nx = tiles_across(plane0->w, tw, a && whole), ny = tiles_across(plane0->h, th, !a && whole);
	signed char *shows;
	float *phase;
	int i, judged[RESAMPLING_MAX_CANDIDATES], yes[RESAMPLING_MAX_CANDIDATES];
	int agree[RESAMPLING_MAX_CANDIDATES];
	int n = a ? plane0->h : plane0->w;

	if (!ax->detected || ax->nearest)
		return 0;
	shows = malloc((size_t)nx * (size_t)ny * (size_t)ax->ncand);
	phase = malloc((size_t)nx * (size_t)ny * (size_t)ax->ncand * sizeof(float));
	if (!shows || !phase) {
		free(shows);
		free(phase);
		return error_set(err, ERR_NOMEM, "out of memory measuring tiles");
	}
	if (resampling_tiles_candidates(plane0, mask, ax, a, CONFIRM_TILE, span, keep, nx, ny, shows,
					phase, err)) {
		free(shows);
		free(phase);
		return -1;
	}
	if (shown && !keep)
		shown_keep(shown, a, ax, nx, ny, shows);
	tile_counts(shows, nx * ny, ax->ncand, judged, yes);
	for (i = 0; i < ax->ncand; i++)
		agree[i] = resampling_in_phase(shows + (size_t)i * (size_t)nx * (size_t)ny,
					       phase + (size_t)i * (size_t)nx * (size_t)ny, a, CONFIRM_TILE,
					       nx, ny, n);
	free(shows);
	free(phase);
	/* the first candidate that shows locally is the source (resampling_take) */
	for (i = 0; i < ax->ncand; i++) {
		resampling_take(ax, i, n);
		if (judged[i] > 0 && yes[i] >= CONFIRM_SHARE * judged[i] && bands_agree(blur, ax->resolution) &&
		    (keep || one_grid_phase(agree[i], yes[i])))
			break;
	}
	/* none: the first small enlargement that its bands agree with */
	if (i == ax->ncand && !keep)
		for (i = 0; i < ax->ncand; i++) {
			resampling_take(ax, i, n);
			if (weak_mirror_agrees(ax, n, blur, yes[i], judged[i]))
				break;
		}
	if (i == ax->ncand) {
		ax->detected = 0;
		ax->resolution = 1.0;
	}
	return 0;
}

/*
 * An axis found enlarged repeats (replication) or blends (interpolation)
 * the lines across the other: a square tile of 64 lines under a 4x
 * enlargement holds 16 independent ones, whose random phases agree as 1 /
 * sqrt(16) instead of 1 / sqrt(64), and a false source then shows in the
 * tiles (sergei's 107 to 123 of 256 in u under skin.tga's v
 * enlargements, the WaterBottle decal's 52 under a 4x v replication).
 * So axis a, across 'other' (enlarged), is confirmed from all its
 * candidates on the source's own lines only (sharpness_source_lines), in tiles
 * that hold CONFIRM_TILE of them, as many as a square tile of a map not
 * enlarged holds (the statistic TILE_MIN_COHERENCE was measured on).
 */
static int confirm_across(const struct plane_src *plane0, const uint8_t *mask,
			  struct resampling_axis *ax, int a, double blur,
			  const struct resampling_axis *other, struct error *err)
{
	int n = a ? plane0->w : plane0->h, *lines = malloc((size_t)n * sizeof(int)), k, i, span, ret;
	uint8_t *keep = calloc((size_t)n, 1);

	if (!keep || !lines) {
		free(keep);
		free(lines);
		return error_set(err, ERR_NOMEM, "out of memory measuring tiles");
	}
	k = sharpness_source_lines(other, n, lines);
	for (i = 0; i < k; i++)
		keep[lines[i]] = 1;
	span = (int)ceil((double)CONFIRM_TILE * n / k);
	ret = confirm_locally(plane0, mask, ax, a, blur, span < n ? span : n, keep, other->nearest, NULL,
			      err);
	free(keep);
	free(lines);
	return ret;
}

/* The axis's source came from scan_for_source: neither the repeats nor a DCT candidate of found. */
static int scanned(const struct resampling_axis *ax, const struct resampling_axis *found)
{
	int i;

	if (!ax->detected || ax->nearest)
		return 0;
	for (i = 0; i < found->ncand; i++)
		if (found->cand[i] == ax->source)
			return 0;
	return 1;
}

/*
 * The scan can find an axis's source only where the map shows an
 * enlargement or the axis is softer than the other: the other axis found
 * enlarged, or full (its blur part at least SCAN_OTHER_FULL, the issue's
 * 10% from 1: the WaterBottle's v-only enlargements read u 1.000; where
 * both axes were enlarged and the DCT saw neither, the axis of long edges
 * read 0.95 to 0.97, its lines alike).  A blur, a soft painting or a photo
 * out of focus softens both axes alike and leaves no source the tiles
 * confirm on either: measured (docs/measurements.md, "The WaterBottle's
 * v"), a scan of every soft axis read the same on every blurred map, at
 * 3.4 to 4.3 times the check CPU, and the WaterBottle blurred 3x3 reads
 * 0.69 and 0.73, under SCAN_OTHER_FULL.
 * Axis a was not confirmed though the DCT offered candidates (found);
 * other is the other axis as confirmed so far.
 */
#define SCAN_OTHER_FULL 0.9

static int scan_if_allowed(const struct plane_src *plane0, const uint8_t *mask,
			   struct resampling_axis *ax, const struct resampling_axis *found, int a,
			   const double blur[2], const struct resampling_axis *other, struct error *err)
{
	if (ax->detected || !found->detected || !(other->detected || blur[!a] >= SCAN_OTHER_FULL))
		return 0;
	return scan_for_source(plane0, mask, ax, a, blur[a], err);
}

/*
 * Confirms the axes rs found enlarged, in place (an axis none of whose
 * candidates confirms is not enlarged, unless the tiles' scan finds its
 * source).
 */
int sharpness_confirm(const struct plane_src *plane0, const uint8_t *mask,
		      struct resampling_result *rs, const double blur[2],
		      struct sharpness_shown *shown, struct error *err)
{
	struct resampling_result found;

	/*
	 * v first on all lines; u across it when it is enlarged; then v
	 * again across u when u is (confirm_across).  An axis not enlarged
	 * across is read on all lines, as it always was.  An axis no
	 * candidate confirmed is scanned (scan_if_allowed) once the other is
	 * known on all lines.  A v source that only the tiles found
	 * (scan_for_source) is no DCT candidate: u is then judged across it
	 * and, when it does not confirm there, on all lines as if v were not
	 * enlarged (the WaterBottle's 1024 crop enlarged 1.25x in both axes
	 * by Catmull-Rom and Lanczos-3: u's true 819 confirms on all lines,
	 * not on the source's rows), and the re-confirmation of v across u,
	 * which asks only the DCT's candidates, keeps it.  Never for a
	 * replication's source (skin.tga's nearest 4x in v).
	 */
	found = *rs;
	if (confirm_locally(plane0, mask, &rs->v, 1, blur[1], CONFIRM_TILE, NULL, 0, shown, err))
		return -1;
	if (rs->v.detected) {
		if (confirm_across(plane0, mask, &rs->u, 0, blur[0], &rs->v, err))
			return -1;
	} else {
		struct resampling_axis all;

		if (confirm_locally(plane0, mask, &rs->u, 0, blur[0], CONFIRM_TILE, NULL, 0, shown, err) ||
		    scan_if_allowed(plane0, mask, &rs->u, &found.u, 0, blur, &rs->v, err) ||
		    scan_if_allowed(plane0, mask, &rs->v, &found.v, 1, blur, &rs->u, err))
			return -1;
		all = rs->u;
		if (scanned(&rs->v, &found.v)) {
			rs->u = found.u;
			if (confirm_across(plane0, mask, &rs->u, 0, blur[0], &rs->v, err))
				return -1;
			if (!rs->u.detected && found.u.detected) {
				rs->u = all;
				if (scan_if_allowed(plane0, mask, &rs->u, &found.u, 0, blur, &rs->v, err))
					return -1;
			}
		}
	}
	if (rs->u.detected && found.v.detected) {
		struct resampling_axis first = rs->v;

		rs->v = found.v;
		if (confirm_across(plane0, mask, &rs->v, 1, blur[1], &rs->u, err))
			return -1;
		if (!rs->v.detected && scanned(&first, &found.v))
			rs->v = first;
	}
	return 0;
}
