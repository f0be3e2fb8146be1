/*
 * resampling.h - was the map enlarged from a smaller one, along u and along
 * v, and from what size?
 *
 * Two signatures, each exact for what it looks for:
 *
 * - Interpolation (bilinear, bicubic, Lanczos, Blackman-Harris, ...): a
 *   map of n texels enlarged from m by any linear interpolation with texel
 *   centres aligned (as every common resizer does) has, along that axis, a
 *   DCT-II spectrum that is odd about index m: C[m + d] = -C[m - d] times
 *   the filter's response ratio, because the spectrum above the source's
 *   Nyquist is its mirror image.  The same method as resdet's (github
 *   0x09/resdet: sign inversions about the candidate index); the
 *   statistic here is our own: the share of sign inversions about each
 *   candidate, over the 2-D DCT of the map averaged down to at most 128
 *   bands of rows (columns for v), so a long slanted edge, which also
 *   flips signs about some indices in every row it crosses, lands in a few
 *   spectral rows instead of all of them.  An axis-aligned one does not:
 *   rect(x) step(y) is separable, its DCT F(k_u) G(k_v) puts a copy of G,
 *   odd about every k with k y0 / n whole, in every spectral row F
 *   reaches; its false sources are left to the tiles, where a line across
 *   such an edge is like all the others and says nothing.
 * - Pixel replication ("nearest"): whole columns (rows) repeat their
 *   neighbour in the pattern of m to n, line i repeating line i - 1 when
 *   (i m + p) mod n >= m for a phase p; the pattern is fitted for every m
 *   and p that the count of repeats allows, with texels of flat paint (no
 *   variation across the axis) left out.  JPEG noise aside this is exact.
 *
 * The DCT may allow several sources (a decal's edges on flat paint flip
 * signs about some index too); they are kept smallest first and the
 * caller takes the first that shows locally (resampling_take,
 * resampling_tiles_candidates).
 *
 * The DCT spectra come from the rows the band pass has prepared (filled
 * and deblocked), collected as it streams (resampling_collect_row is a
 * band_energy_row_fn); the repeats from the plane as stored.
 */
#ifndef LT_CHECK_RESAMPLING_H
#define LT_CHECK_RESAMPLING_H

#include <stdint.h>
#include "check/plane_src.h"
#include "core/error.h"

#define RESAMPLING_MAX_CANDIDATES 4

struct resampling_axis {
	int detected;		/* 1: enlarged along this axis */
	int nearest;		/* found by repeats (pixel replication) */
	int phase;		/* nearest: line i shows source texel floor((i source + phase) / size) */
	int source;		/* the size it was enlarged from, in texels */
	double resolution;	/* source / size (1 when not detected) */
	double score;		/* the share of sign inversions (2p - 1) at the source index */
	/* interpolation: the sources the DCT allows, smallest first; source is one of them */
	int ncand;
	int cand[RESAMPLING_MAX_CANDIDATES];
	double cand_score[RESAMPLING_MAX_CANDIDATES];
};

struct resampling_result {
	struct resampling_axis u, v;
};

struct resampling_collect;

/* For a w x h map of nplanes planes; NULL and err set when out of memory. */
struct resampling_collect *resampling_collect_new(int w, int h, int nplanes, struct error *err);
void resampling_collect_free(struct resampling_collect *c);	/* NULL-safe */
/* The band_energy_request.row_align the collection needs. */
int resampling_collect_align(const struct resampling_collect *c);
/* band_energy_row_fn: adds prepared row y of plane 'plane'. */
void resampling_collect_row(void *ctx, int plane, int y, const float *prepared);

/*
 * 1 when index c of an axis of n texels (n a multiple of 8) lies within
 * GRID_REACH of a JPEG grid harmonic n u / 8 of a coefficient a quantiser
 * zeroes (u = 5, 6, 7; resampling.c): a source there may be the grid's.
 */
int resampling_grid_harmonic(int c, int n);

/*
 * Detects from the collected rows, and from repeats in planes[0] over the
 * masked texels (mask NULL: all).  blockiness: the map's (deblock.h); a
 * map blocky enough to carry a JPEG grid, or one whose 8-texel segments
 * are quieter at coefficients 6 and 7 on the grid than off it (asked only
 * of a candidate at a harmonic), takes no source at the grid harmonics
 * n u / 8 of the coefficients a quantiser zeroes (u = 5, 6, 7;
 * resampling.c, GRID_MIN_BLOCKINESS, GRID_MIN_QUIET_EXCESS).  Fails only
 * out of memory.
 */
int resampling_detect(struct resampling_collect *c, const struct plane_src *plane0,
		      const uint8_t *mask, double blockiness, struct resampling_result *out,
		      struct error *err);

/* Makes candidate i the axis's source (n: the axis's size in texels). */
void resampling_take(struct resampling_axis *a, int i, int n);

/*
 * Where the map shows the signature it was found with, tile by tile
 * (tile x tile texels, 16 <= tile <= 256, nx * ny from the top left):
 * out[t] is 1 when tile t shows it along axis 'a' (0: u, 1: v), 0 when it
 * does not, -1 when it has too few masked lines to tell (interpolation:
 * lines that are not flat), or (interpolation) its lines are alike, as
 * across a straight edge, with no stopband above f0, or are one profile
 * (every line the same up to scale: one line's stopband is its own
 * softness).  Interpolation: the mirror pairs about the source Nyquist
 * f0 = source / (2 n) keep one phase over the tile (the windowed spectrum
 * obeys Y(f0 + d) Y(f0 - d) = e^(i phi) |Y(f0 - d)|^2 with phi fixed by
 * where the source grid falls); replication: the tile repeats texels as
 * often as the map does.  Fails only out of memory.
 */
int resampling_tiles(const struct plane_src *plane0, const uint8_t *mask,
		     const struct resampling_axis *axis, int a, int tile, int nx, int ny,
		     signed char *out, struct error *err);

/*
 * The same for every candidate of an interpolated axis at once, in one
 * pass: out[i * nx * ny + t] for candidate i (axis->ncand of them), in
 * tiles 'tile' texels along the axis and 'span' lines across it, of which
 * only those flagged in keep count (NULL: all; keep[y] for u, whose lines
 * are rows, keep[x] for v).  phase (NULL: not wanted), laid out as out:
 * where out is 1, the source grid's phase the tile's pairs show, in
 * radians (-pi .. pi): phi less 2 pi c m / n, c the tile's centre along
 * the axis (a sampled spectrum repeats every m / n cycles per texel, so
 * S(f0 + d) S(f0 - d) = |S(f0 - d)|^2 e^(-i 2 pi x0 m / n), x0 a source
 * sample's position from the window's centre: one value over the whole
 * map for an enlargement, whatever the tile).  NaN elsewhere.
 */
int resampling_tiles_candidates(const struct plane_src *plane0, const uint8_t *mask,
				const struct resampling_axis *axis, int a, int tile, int span,
				const uint8_t *keep, int nx, int ny, signed char *out, float *phase,
				struct error *err);

/*
 * The same on a spread subset of the square tiles, every 'step'-th of them
 * along both axes of the map: out[i * nx * ny + t] for tile (t % nx * step,
 * t / nx * step).  No phases: a coarse pass judges shares only.
 */
int resampling_tiles_spread(const struct plane_src *plane0, const uint8_t *mask,
			    const struct resampling_axis *axis, int a, int tile, int step, int nx, int ny,
			    signed char *out, struct error *err);

/*
 * How many of the nx * ny tiles that show a candidate (shows[t] > 0;
 * tiles 'tile' texels along axis a of n texels, laid out as
 * resampling_tiles_candidates lays them) show one source grid: their
 * phase within PHASE_REACH (resampling.c) of the phase of them all, best
 * over a drift of up to PHASE_MAX_DRIFT turns across the map (a
 * candidate a texel or two off the source, m + e, turns the phase by
 * 2 pi e c / n at c).  A false mirror of straight edges keeps each tile's
 * own phase (its edges'), spread over the circle.
 */
int resampling_in_phase(const signed char *shows, const float *phase, int a, int tile, int nx, int ny,
			int n);

#endif
