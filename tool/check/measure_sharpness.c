/*
 * measure_sharpness.c - effective resolution of a map along u and v, for
 * the map and per tile, and the normal map's fine-band slope.
 *
 * One pass of the band pyramid (band_energy.h) gives the octave energies,
 * along each axis and per tile, and collects the bands of rows and columns
 * the resampling detector (resampling.h) transforms.  Per axis the
 * resampling part answers when it finds an enlargement (a small one whose
 * weak mirror the tiles do not confirm, when the blur part agrees with it:
 * weak_mirror_agrees); otherwise the blur part (below) does.  An axis
 * across one found enlarged is judged on the source's own lines
 * (source_lines): its candidates in tiles of them
 * (confirm_across), its blur part on the map decimated to them
 * (blur_decimated; with candidates of its own, the larger of that and
 * across_enlarged), so the copies the enlargement made cannot vote.  An
 * axis found enlarged reads m / n, or what its source reads where that
 * is clearly less (enlarged_readings): an enlargement never reads
 * sharper than the content it holds.
 */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include "check/band_energy.h"
#include "check/measure.h"
#include "check/plane_src.h"
#include "check/resampling.h"
#include "check/rounding_noise.h"
#include "core/resample.h"

#define MIN_MAP_SIZE 64		/* three levels of at least BAND_MIN_LEVEL_SIZE */

/*
 * The blur part: resolution from the band energies.  A map band-limited at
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
 * the reference octave is itself nearly empty next to the one below, the
 * map is blurred beyond it: the next coarser octave becomes the reference
 * and the one it replaces is judged too, so a heavier blur reads lower
 * (2^-(R) at most, R the reference) instead of stopping at 0.25.
 */
#define REFERENCE_BAND 2	/* top octaves judged from this one (at least): 0 and 1 */
#define EDGE_RATIO 0.5		/* E[b] / E[b + 1] of step edges (power ~ 1/f^3) */
#define EMPTY_RATIO 0.1		/* an octave this short next to the one below is empty */

static double blur_resolution(const double *e, int nbands)
{
	double missing = 0.0, expect;
	int b, r = REFERENCE_BAND;

	while (r + 2 < nbands && !(e[r] >= EMPTY_RATIO * e[r + 1]))
		r++;
	expect = EDGE_RATIO * e[r];
	for (b = r - 1; b >= 0; b--) {
		double fill = expect > 0.0 ? e[b] / expect : 1.0;

		missing += fill >= 1.0 ? 0.0 : 1.0 - fill;
		expect = EDGE_RATIO * (e[b] > expect ? e[b] : expect);
	}
	return pow(2.0, -missing);
}

/*
 * The blur along one axis of a map enlarged along the other by 1 / r: the
 * top octave along u at level b spans v frequencies up to 2^-(b + 1)
 * cycles per texel, of which the enlargement left those below r / 2, so
 * the octaves along u keep min(1, 2^b r) of what they would hold (for a
 * spectrum flat along v) and would read the map soft along u.  Each is
 * divided by that share before judging.
 */
static double across_keep(double r, int b)
{
	return fmin(1.0, ldexp(r, b));
}

static double across_enlarged(const double *e, int nbands, double r)
{
	double c[BAND_MAX];
	int b;

	for (b = 0; b < nbands; b++)
		c[b] = e[b] / across_keep(r, b);
	return blur_resolution(c, nbands);
}

/*
 * Detail under the rounding noise (issue 9.1).  A map stored in 8 bits
 * carries its rounding's white noise (rounding_noise.h), whose energy per
 * octave rises with frequency (each octave spans twice the frequencies of
 * the one below): once the content's top octaves are below it, they hold
 * that noise and blur_resolution reads the map sharp, whatever it holds
 * (a smooth sky enlarged 4x by triangle read 0.996 for 0.25).  Such an
 * axis has no detail to measure.  Its top octaves (those blur_resolution
 * always judges, 0 and 1) are compared with what the rounding puts there,
 * rounding * rounding_noise_axis_share(b); across an axis found enlarged
 * by 1 / r they are first lifted by across_enlarged's share min(1, 2^b r)
 * (the noise, added after the enlargement, is not cut, so that lift only
 * overstates the content: it never makes an axis not measured).  An axis
 * not measured holds at most NOISE_MARGIN times the noise in both.  The
 * margin is where the noise alone fills octave 0: blur_resolution asks of
 * it EDGE_RATIO times octave 1, and the noise puts share(0) / share(1)
 * (4.4) times octave 1's floor there, so with octave 1 under 1 /
 * EDGE_RATIO times that many floors (8.8) octave 0 reads full whatever
 * the content holds; octave 0 under as many floors holds at most 7.8 of
 * content, where a map with detail holds hundreds.  Tiles use the same
 * margin on their 2-D octaves (whose ratio, 4.3, is nearly the same).
 * Measured (docs/measurements.md, "Detail under the 8-bit noise (issue
 * 9.1)"): the bench's six maps' axes the bands read at 256 at least 18.7
 * floors (the WaterBottle's flat paint), the held-out maps with detail at
 * least 166; the five held-out skies' enlargements from 0.5.
 */
#define NOISE_MARGIN (rounding_noise_axis_share(0) / rounding_noise_axis_share(1) / EDGE_RATIO)

/* The larger of the top two octaves' energies over their rounding floor (0: none given). */
static double over_rounding(const double *e, int nbands, double rounding,
			    const struct resampling_axis *other, int share_2d)
{
	double most = 0.0;
	int b;

	if (!(rounding > 0.0))
		return 0.0;
	for (b = 0; b < REFERENCE_BAND && b < nbands; b++) {
		double keep = other && other->detected ? across_keep(other->resolution, b) : 1.0;
		double share = share_2d ? rounding_noise_share(b) : rounding_noise_axis_share(b);

		most = fmax(most, e[b] / keep / (rounding * share));
	}
	return most;
}

/* -- entry points ------------------------------------------------------ */

static int check_plane_args(const void *p, int w, int h, int tile, const char *what,
			    struct error *err)
{
	if (!p || w <= 0 || h <= 0)
		return error_set(err, ERR_INVALID, "cannot measure %s of an empty %dx%d map",
				 what, w, h);
	if (tile && (tile < 16 || tile > 256 || (tile & (tile - 1))))
		return error_set(err, ERR_INVALID, "cannot measure %s in tiles of %d texels", what, tile);
	if (w < MIN_MAP_SIZE || h < MIN_MAP_SIZE)
		return error_set(err, ERR_FORMAT, "cannot measure %s of a %dx%d map: "
				 "it needs at least %dx%d texels", what, w, h,
				 MIN_MAP_SIZE, MIN_MAP_SIZE);
	return 0;
}

/* NaN/Inf or an empty mask found by the scan, as an error; 0 if neither. */
static int scan_error(const struct band_energy *bands, const char *what, struct error *err)
{
	if (bands->nonfinite)
		return error_set(err, ERR_FORMAT, "cannot measure %s: the map holds NaN or Inf", what);
	if (!(bands->count > 0.0))
		return error_set(err, ERR_FORMAT, "cannot measure %s: no texel is inside the mask",
				 what);
	return 0;
}

/*
 * An axis reads 'read': its enlargement's m / n when it has one, or what
 * its source reads when less (enlarged_readings), else its bands.
 */
static void set_axis(struct sharpness_result *out, int a, const struct resampling_axis *r,
		     double blur, double read, double source)
{
	struct sharpness_axis *ax = &out->axis[a];

	ax->resampled = r->detected;
	ax->nearest = r->nearest;
	ax->source = r->source;
	ax->score = r->score;
	ax->blur_resolution = blur;
	ax->source_resolution = source;
	out->effective_resolution_uv[a] = read;
}

/*
 * Tile t reads, per axis, the map's resampling where it shows it, else its
 * own blur (its 2-D band energies: a tile is too small to split by axis),
 * NAN where those hold no more than the rounding noise (over_rounding).
 */
static int tile_readings(const struct plane_src *plane0, const uint8_t *mask,
			 const struct resampling_result *rs, const struct band_energy *bands,
			 double rounding, struct sharpness_tiles *tiles, struct error *err)
{
	size_t n = (size_t)bands->nx * (size_t)bands->ny, t;
	signed char *shows[2] = { NULL, NULL };
	const struct resampling_axis *ax[2] = { &rs->u, &rs->v };
	int a, b, ret = -1;

	tiles->tile = bands->tile;
	tiles->nx = bands->nx;
	tiles->ny = bands->ny;
	tiles->resolution = malloc(n * sizeof(float));
	if (!tiles->resolution) {
		error_set(err, ERR_NOMEM, "out of memory measuring tiles");
		goto cleanup;
	}
	for (a = 0; a < 2; a++) {
		if (!ax[a]->detected)
			continue;
		shows[a] = malloc(n);
		if (!shows[a]) {
			error_set(err, ERR_NOMEM, "out of memory measuring tiles");
			goto cleanup;
		}
		if (resampling_tiles(plane0, mask, ax[a], a, bands->tile, bands->nx, bands->ny,
				     shows[a], err))
			goto cleanup;
	}
	for (t = 0; t < n; t++) {
		double e[BAND_MAX], r = NAN;

		for (b = 0; b < bands->tile_bands; b++) {
			e[b] = bands->tile_energy[(size_t)b * n + t];
			if (bands->tile_count[(size_t)b * n + t] < BAND_TILE_MIN_SIDE * BAND_TILE_MIN_SIDE)
				break;
		}
		if (b >= REFERENCE_BAND + 1 && e[0] + e[1] + e[2] > 0.0 &&
		    !(rounding > 0.0 && over_rounding(e, b, rounding, NULL, 1) <= NOISE_MARGIN))
			r = blur_resolution(e, b);
		for (a = 0; a < 2; a++)
			if (shows[a] && shows[a][t] > 0 && !(r <= ax[a]->resolution))
				r = ax[a]->resolution;
		tiles->resolution[t] = (float)r;
	}
	ret = 0;
cleanup:
	free(shows[0]);
	free(shows[1]);
	if (ret)
		sharpness_tiles_release(tiles);
	return ret;
}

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
 * is read afterwards on the source's lines (blur_decimated), and the blur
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

static int confirm_locally(const struct plane_src *plane0, const uint8_t *mask,
			   struct resampling_axis *ax, int a, double blur, int span, const uint8_t *keep,
			   int whole, struct error *err)
{
	int tw = a ? span : CONFIRM_TILE, th = a ? CONFIRM_TILE : span;
	int nx = tiles_across(plane0->w, tw, a && whole), ny = tiles_across(plane0->h, th, !a && whole);
	signed char *shows;
	float *phase;
	int t, i, judged[RESAMPLING_MAX_CANDIDATES], yes[RESAMPLING_MAX_CANDIDATES];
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
	for (i = 0; i < ax->ncand; i++) {
		const signed char *s = shows + (size_t)i * (size_t)nx * (size_t)ny;

		for (t = 0, judged[i] = 0, yes[i] = 0; t < nx * ny; t++) {
			judged[i] += s[t] >= 0;
			yes[i] += s[t] > 0;
		}
		agree[i] = resampling_in_phase(s, phase + (size_t)i * (size_t)nx * (size_t)ny, a, CONFIRM_TILE,
					       nx, ny, n);
	}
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
 * The lines of a map of n lines enlarged from ax->source along one axis
 * that show the source's own lines, one per source line, into lines[];
 * returns how many.  Replication: the first line of each run of copies
 * (line i starts source texel floor((i m + p) / n) when (i m + p) mod n <
 * m, the fitted phase p), every one a source line exactly.  Interpolation
 * with texel centres aligned (resampling.h): line i's centre falls on
 * source coordinate (i + 1/2) m / n - 1/2, so source line j is nearest to
 * line round((j + 1/2) n / m - 1/2), at most m / (2 n) of a source texel
 * away (0 at odd integer factors), which an interpolating kernel (triangle,
 * Catmull-Rom, Lanczos) passes nearly unchanged.  Picking lines is no
 * filter: unlike reducing the map back (docs/measurements.md, dropped),
 * it leaves the other axis's spectrum as the source had it.
 */
static int source_lines(const struct resampling_axis *ax, int n, int *lines)
{
	int m = ax->source, k = 0, i, j;

	if (ax->nearest) {
		for (i = 0; i < n; i++)
			if (i == 0 || ((long long)i * m + ax->phase) % n < m)
				lines[k++] = i;
		return k;
	}
	for (j = 0; j < m; j++) {
		i = (int)lround((j + 0.5) * n / m - 0.5);
		lines[k++] = plane_clampi(i, 0, n - 1);
	}
	return k;
}

/*
 * An axis found enlarged repeats (replication) or blends (interpolation)
 * the lines across the other: a square tile of 64 lines under a 4x
 * enlargement holds 16 independent ones, whose random phases agree as 1 /
 * sqrt(16) instead of 1 / sqrt(64), and a false source then shows in the
 * tiles (sergei's 107 to 123 of 256 in u under skin.tga's v
 * enlargements, the WaterBottle decal's 52 under a 4x v replication).
 * So axis a, across 'other' (enlarged), is confirmed from all its
 * candidates on the source's own lines only (source_lines), in tiles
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
	k = source_lines(other, n, lines);
	for (i = 0; i < k; i++)
		keep[lines[i]] = 1;
	span = (int)ceil((double)CONFIRM_TILE * n / k);
	ret = confirm_locally(plane0, mask, ax, a, blur, span < n ? span : n, keep, other->nearest,
			      err);
	free(keep);
	free(lines);
	return ret;
}

/*
 * The band pass, the blur part along each axis and, unless 'resample' is
 * 0, the resampling search with its candidates confirmed locally: what
 * every reading of a map starts from.  bands and rc are the caller's to
 * release, also on failure.
 */
static int analyse(const struct plane_src *planes, int nplanes, const uint8_t *mask, int tile,
		   int resample, const char *what, struct band_energy *bands,
		   struct resampling_collect **rc, struct resampling_result *rs, double blur[2],
		   struct error *err)
{
	struct band_energy_request req = { BAND_MAX, tile, NULL, NULL, 0 };
	struct resampling_result found;
	double total = 0.0;
	int b;

	memset(bands, 0, sizeof(*bands));
	memset(rs, 0, sizeof(*rs));
	rs->u.resolution = rs->v.resolution = 1.0;
	*rc = NULL;
	if (resample) {
		*rc = resampling_collect_new(planes[0].w, planes[0].h, nplanes, err);
		if (!*rc)
			return -1;
		req.row_fn = resampling_collect_row;
		req.row_ctx = *rc;
		req.row_align = resampling_collect_align(*rc);
	}
	if (band_energy_measure(planes, nplanes, mask, &req, bands, err) ||
	    scan_error(bands, what, err))
		return -1;
	if (bands->nbands < REFERENCE_BAND + 1)
		return error_set(err, ERR_FORMAT, "cannot measure %s: the mask's islands are too small "
				 "(too few texels at 1/%d of the map's resolution)", what,
				 1 << bands->nbands);
	for (b = 0; b <= REFERENCE_BAND; b++)
		total += bands->energy[b];
	/* flat: nothing above float rounding of the mean level */
	if (!(total > 1e-12 * (bands->mean * bands->mean + 1e-12)))
		return error_set(err, ERR_FORMAT, "cannot measure %s: the map is flat", what);
	blur[0] = blur_resolution(bands->energy_u, bands->nbands);
	blur[1] = blur_resolution(bands->energy_v, bands->nbands);
	if (resample && resampling_detect(*rc, &planes[0], mask, bands->blockiness, rs, err))
		return -1;
	if (!resample)
		return 0;
	/*
	 * v first on all lines; u across it when it is enlarged; then v
	 * again across u when u is (confirm_across).  An axis not enlarged
	 * across is read on all lines, as it always was.
	 */
	found = *rs;
	if (confirm_locally(&planes[0], mask, &rs->v, 1, blur[1], CONFIRM_TILE, NULL, 0, err) ||
	    (rs->v.detected ? confirm_across(&planes[0], mask, &rs->u, 0, blur[0], &rs->v, err)
			    : confirm_locally(&planes[0], mask, &rs->u, 0, blur[0], CONFIRM_TILE, NULL, 0,
					      err)))
		return -1;
	if (rs->u.detected && found.v.detected) {
		rs->v = found.v;
		if (confirm_across(&planes[0], mask, &rs->v, 1, blur[1], &rs->u, err))
			return -1;
	}
	return 0;
}

/*
 * A dw x dh copy of the map's planes to fill: its values (one or three per
 * texel, as planes[0]) in *buf, its mask in *dmask (NULL when the map has
 * none), out[] reading them.  Fails only out of memory.
 */
static int planes_alloc(const struct plane_src *planes, int nplanes, const uint8_t *mask, int dw,
			int dh, struct plane_src *out, float **buf, uint8_t **dmask, struct error *err)
{
	int ch = planes[0].plane ? 1 : 3, i;

	*buf = malloc((size_t)dw * (size_t)dh * (size_t)ch * sizeof(float));
	*dmask = mask ? malloc((size_t)dw * (size_t)dh) : NULL;
	if (!*buf || (mask && !*dmask)) {
		free(*buf);
		free(*dmask);
		*buf = NULL;
		*dmask = NULL;
		return error_set(err, ERR_NOMEM, "out of memory measuring resolution");
	}
	for (i = 0; i < nplanes; i++) {
		out[i] = planes[i];
		out[i].plane = planes[i].plane ? *buf : NULL;
		out[i].xyz = planes[i].plane ? NULL : *buf;
		out[i].w = dw;
		out[i].h = dh;
	}
	return 0;
}

/*
 * The map with only the lines along axis a that source_lines picks (its
 * planes read buf; mask NULL when the map has none): the map as it was
 * before that axis was enlarged.  Fails only out of memory.
 */
static int decimate(const struct plane_src *planes, int nplanes, const uint8_t *mask, int a,
		    const struct resampling_axis *ax, struct plane_src *out, float **buf,
		    uint8_t **dmask, struct error *err)
{
	int w = planes[0].w, h = planes[0].h, n = a ? h : w, ch = planes[0].plane ? 1 : 3;
	int *lines = malloc((size_t)n * sizeof(int)), k, x, y, dw, dh, c;

	*buf = NULL;
	*dmask = NULL;
	if (!lines)
		return error_set(err, ERR_NOMEM, "out of memory measuring resolution");
	k = source_lines(ax, n, lines);
	dw = a ? w : k;
	dh = a ? k : h;
	if (planes_alloc(planes, nplanes, mask, dw, dh, out, buf, dmask, err)) {
		free(lines);
		return -1;
	}
	for (y = 0; y < dh; y++)
		for (x = 0; x < dw; x++) {
			size_t from = (size_t)(a ? lines[y] : y) * (size_t)w + (size_t)(a ? x : lines[x]);
			size_t to = (size_t)y * (size_t)dw + (size_t)x;
			const float *src = planes[0].plane ? planes[0].plane : planes[0].xyz;

			for (c = 0; c < ch; c++)
				(*buf)[to * ch + c] = src[from * ch + c];
			if (mask)
				(*dmask)[to] = mask[from];
		}
	free(lines);
	return 0;
}

/*
 * The blur part along axis o (the other one) of a map enlarged along axis
 * a, read on the map decimated back along a (decimate): its octaves along
 * o then span the source's whole spectrum along a, as the source's did,
 * so no share of it has to be assumed (across_enlarged assumes a spectrum
 * flat along a, and lifted the top u octaves of sergei's soft face.tga to
 * read 0.92 to 1.00 for 0.64 under 3x and 4x v-only enlargements).  *done
 * is 0 when the decimated map is too small or cannot be read (its mask's
 * islands too small): the caller falls back on across_enlarged.  Fails
 * only out of memory.
 */
static int blur_decimated(const struct plane_src *planes, int nplanes, const uint8_t *mask,
			  int a, const struct resampling_axis *ax, const char *what, double *blur_o,
			  int *done, struct error *err)
{
	struct plane_src dec[2];
	struct band_energy bands;
	struct resampling_collect *rc = NULL;
	struct resampling_result rs;
	struct error local = ERROR_INIT;
	double blur[2];
	float *buf;
	uint8_t *dmask;
	int ret;

	*done = 0;
	if (ax->source < MIN_MAP_SIZE)
		return 0;
	if (decimate(planes, nplanes, mask, a, ax, dec, &buf, &dmask, err))
		return -1;
	ret = analyse(dec, nplanes, dmask, 0, 0, what, &bands, &rc, &rs, blur, &local);
	band_energy_release(&bands);
	resampling_collect_free(rc);
	free(buf);
	free(dmask);
	if (ret && local.code == ERR_NOMEM) {
		*err = local;
		return -1;
	}
	if (!ret) {
		*blur_o = blur[!a];
		*done = 1;
	}
	return 0;
}

/*
 * A soft source, enlarged (issue 9.1).  An axis found enlarged from m of n
 * lines read m / n whatever its source held, so a soft map enlarged a
 * little read sharper than itself: sergei's face.tga (256, 0.639 / 0.645,
 * under the face-diffuse rule's 0.65) enlarged 1.25x by triangle,
 * Catmull-Rom or Lanczos-3 read 0.801 / 0.801 and passed.  Its content
 * cannot read sharper than its source, so where the source reads clearly
 * less than m / n the axis reads the source's reading, e_s.  That is the
 * bench's convention (tests/bench/resolution.c: the content's truth, min(1
 * / f, what the original reads)): the blur part reads a soft map alike at
 * every scale (face.tga's Lanczos-3 reductions to 205, 171, 128 and 85
 * lines, picked back from their nearest enlargements, read 0.59 to 0.67),
 * so the physical e_s m / n (0.52 for 0.64 at 1.25x) would read it softer
 * than its content, and is not used.
 *
 * e_s: the blur part of the source brought back along every axis found
 * enlarged (source_reading) and, for an interpolation, the blur part on
 * the map over m / n, whichever is larger.  Both read a sharp source
 * low through the kernel's droop below the source's Nyquist (the
 * WaterBottle's 256 crop under Mitchell 1.25x along u: 0.67 on the source,
 * 0.81 on the map), a soft one near what it reads (face.tga under
 * Lanczos-3 1.25x: 0.64 on the source, 0.67 on the map, for 0.64).  The
 * source alone is the closer reading of a soft map under a sharp kernel,
 * but reads the droop of triangle, Mitchell and Blackman-Harris as lost
 * content (face.tga's 1.5x: 0.51 to 0.54, the larger one 0.59 to 0.60):
 * 9 readings of the bench's that were within 10% of the content's truth
 * were no longer, so the larger is read.  A replication's picked lines
 * are the source's exactly, and its steps lift the map's own bands
 * (face.tga nearest 1.25x: 0.87 of m / n): the picked lines alone.
 * Measured on the bench's crops (docs/measurements.md, "A soft source,
 * enlarged (issue 9.1)"): on every enlargement of the sharp maps e_s is
 * at least 1.008 m / n at 256 (the WaterBottle, Mitchell 1.25x u) and
 * 1.035 m / n at 1024; face.tga's at 1.25x 0.67 to 0.86 m / n.
 * The rule acts under SOFT_SOURCE_SHARE of m / n, 6% under the sharp
 * maps' lowest, so it moves no reading by less than 5%.
 */
#define SOFT_SOURCE_SHARE 0.95

/*
 * The map along axis a interpolated with Lanczos-3 at the centres of the
 * source's lines (source_lines' coordinates: source line j sits at (j +
 * 1/2) n / m - 1/2), the weights normalised; mask of the nearest line.
 * The map holds the source's spectrum below m / (2 n) cycles per texel,
 * where Lanczos-3 passes nearly all, so these are the source's lines up
 * to the enlargement's own kernel, without the blend of the fractional
 * phases a picked line (source_lines) carries (the WaterBottle's v under
 * triangle 1.25x: 0.61 picked, 0.81 here).  Fails only out of memory.
 */
#define LANCZOS_TAPS 6

static int interpolate_source(const struct plane_src *planes, int nplanes, const uint8_t *mask,
			      int a, const struct resampling_axis *ax, struct plane_src *out,
			      float **buf, uint8_t **dmask, struct error *err)
{
	int w = planes[0].w, h = planes[0].h, n = a ? h : w, ch = planes[0].plane ? 1 : 3;
	int m = ax->source, dw = a ? w : m, dh = a ? m : h, along = a ? w : h, i, j, c, k;
	const float *src = planes[0].plane ? planes[0].plane : planes[0].xyz;

	if (planes_alloc(planes, nplanes, mask, dw, dh, out, buf, dmask, err))
		return -1;
	for (j = 0; j < m; j++) {
		double centre = (j + 0.5) * n / m - 0.5, wt[LANCZOS_TAPS], sum = 0.0;
		int first = (int)floor(centre) - LANCZOS_TAPS / 2 + 1, line[LANCZOS_TAPS];
		int nearest = plane_clampi((int)lround(centre), 0, n - 1);

		for (k = 0; k < LANCZOS_TAPS; k++) {
			wt[k] = resample_filter_eval(RESAMPLE_LANCZOS3, centre - (first + k));
			line[k] = plane_clampi(first + k, 0, n - 1);
			sum += wt[k];
		}
		for (i = 0; i < along; i++) {
			size_t to = a ? (size_t)j * (size_t)dw + (size_t)i : (size_t)i * (size_t)dw + (size_t)j;

			for (c = 0; c < ch; c++) {
				double v = 0.0;

				for (k = 0; k < LANCZOS_TAPS; k++) {
					size_t from = a ? (size_t)line[k] * (size_t)w + (size_t)i
							: (size_t)i * (size_t)w + (size_t)line[k];

					v += wt[k] * src[from * ch + c];
				}
				(*buf)[to * ch + c] = (float)(v / sum);
			}
			if (mask)
				(*dmask)[to] = mask[a ? (size_t)nearest * (size_t)w + (size_t)i
						      : (size_t)i * (size_t)w + (size_t)nearest];
		}
	}
	return 0;
}

/*
 * What the source reads along each axis found enlarged (e_s, above): the
 * map brought back along u, then v, where each was enlarged (replication:
 * its picked lines, decimate; interpolation: interpolate_source), its
 * blur part.  src[a] is 0 for an axis not enlarged, or when the source is
 * too small or cannot be read (its mask's islands too small).  Fails only
 * out of memory.
 */
static int source_reading(const struct plane_src *planes, int nplanes, const uint8_t *mask,
			  const struct resampling_result *rs, const char *what, double src[2],
			  struct error *err)
{
	const struct resampling_axis *ax[2] = { &rs->u, &rs->v };
	struct plane_src back[2][2];
	const struct plane_src *cur = planes;
	const uint8_t *cmask = mask;
	float *buf[2] = { NULL, NULL };
	uint8_t *bmask[2] = { NULL, NULL };
	struct band_energy bands;
	struct resampling_collect *rc = NULL;
	struct resampling_result none;
	struct error local = ERROR_INIT;
	double blur[2];
	int a, ret = -1;

	src[0] = src[1] = 0.0;
	for (a = 0; a < 2; a++)
		if (ax[a]->detected && ax[a]->source < MIN_MAP_SIZE)
			return 0;
	for (a = 0; a < 2; a++) {
		if (!ax[a]->detected)
			continue;
		if (ax[a]->nearest ? decimate(cur, nplanes, cmask, a, ax[a], back[a], &buf[a], &bmask[a], err)
				   : interpolate_source(cur, nplanes, cmask, a, ax[a], back[a], &buf[a],
							&bmask[a], err))
			goto cleanup;
		cur = back[a];
		cmask = bmask[a];
	}
	ret = analyse(cur, nplanes, cmask, 0, 0, what, &bands, &rc, &none, blur, &local);
	band_energy_release(&bands);
	resampling_collect_free(rc);
	if (ret && local.code == ERR_NOMEM) {
		*err = local;
		goto cleanup;
	}
	for (a = 0; a < 2 && !ret; a++)
		src[a] = ax[a]->detected ? blur[a] : 0.0;
	ret = 0;
cleanup:
	for (a = 0; a < 2; a++) {
		free(buf[a]);
		free(bmask[a]);
	}
	return ret;
}

/*
 * The readings of the axes found enlarged: m / n, or e_s where that is
 * under SOFT_SOURCE_SHARE of it (above); read[] the axes' readings (the
 * blur part for an axis not enlarged), src[] e_s (0 for an axis not
 * enlarged or not asked).  The source's band pass runs only when an
 * axis's map reading over m / n leaves the rule a chance (a
 * replication's always: its steps lift that reading).  Fails only out of
 * memory.
 */
static int enlarged_readings(const struct plane_src *planes, int nplanes, const uint8_t *mask,
			     const struct resampling_result *rs, const double blur[2],
			     const char *what, double read[2], double src[2], struct error *err)
{
	const struct resampling_axis *ax[2] = { &rs->u, &rs->v };
	int a, ask = 0;

	src[0] = src[1] = 0.0;
	for (a = 0; a < 2; a++) {
		double r = ax[a]->resolution;

		read[a] = ax[a]->detected ? r : blur[a];
		ask |= ax[a]->detected && (ax[a]->nearest || blur[a] / r < SOFT_SOURCE_SHARE * r);
	}
	if (!ask || source_reading(planes, nplanes, mask, rs, what, src, err))
		return ask ? -1 : 0;
	for (a = 0; a < 2; a++) {
		double r = ax[a]->resolution, g;

		if (!ax[a]->detected || !(src[a] > 0.0))
			continue;
		g = ax[a]->nearest ? src[a] : fmax(src[a], blur[a] / r);
		src[a] = g;
		if (g < SOFT_SOURCE_SHARE * r)
			read[a] = g;
	}
	return 0;
}

static int sharpness_of_planes(const struct plane_src *planes, int nplanes, const uint8_t *mask,
			       int tile, double rounding, const char *what, struct sharpness_result *out,
			       struct sharpness_tiles *tiles, struct error *err)
{
	struct band_energy bands;
	struct resampling_collect *rc = NULL;
	struct resampling_result rs;
	double blur[2], read[2], src[2];
	int a, b, done, ret = -1;

	if (analyse(planes, nplanes, mask, tile, 1, what, &bands, &rc, &rs, blur, err))
		goto cleanup;
	/*
	 * The blur part of an axis across one found enlarged is read on the
	 * source's lines (blur_decimated) when the DCT allowed it no source
	 * at all, or when the enlargement is a replication (the lines picked
	 * are the source's exactly: sergei's face.tga under a nearest 3x
	 * along v read u 1.000 through across_enlarged for 0.64, 0.598 here).
	 * With candidates that did not confirm, the axis may be enlarged too,
	 * and the decimated map, short along the other axis, has too few
	 * octaves to read that (skin.tga's Lanczos-3 3x v read 0.298 there
	 * for 0.332, across_enlarged 0.328): the larger of the two readings
	 * is kept.  Neither lifts an enlarged axis (its octaves above the
	 * source's Nyquist are empty in both), while each dims one that is
	 * not: across_enlarged by the rows blended at every phase (the
	 * WaterBottle at 512 under 3x and 4x v-only enlargements, u 0.62 to
	 * 0.72 for 1, 1.000 decimated), the decimated map by a
	 * non-interpolating kernel's blend of its picked rows (the
	 * WaterBottle's Blackman-Harris 2x at 256: 0.811 decimated, 0.996).
	 */
	for (a = 0; a < 2; a++) {
		const struct resampling_axis *other = a ? &rs.u : &rs.v;
		const struct resampling_axis *ax = a ? &rs.v : &rs.u;
		int only_dec;
		double dec = 0.0;

		if (!other->detected || ax->detected)
			continue;
		only_dec = ax->ncand == 0 || other->nearest;
		blur[a] = across_enlarged(a ? bands.energy_v : bands.energy_u, bands.nbands,
					  other->resolution);
		/* a full across_enlarged cannot be raised: the second band pass is skipped */
		if (!only_dec && blur[a] >= 1.0)
			continue;
		if (blur_decimated(planes, nplanes, mask, !a, other, what, &dec, &done, err))
			goto cleanup;
		if (done && (only_dec || dec > blur[a]))
			blur[a] = dec;
	}
	if (enlarged_readings(planes, nplanes, mask, &rs, blur, what, read, src, err))
		goto cleanup;
	out->nbands = bands.nbands;
	for (b = 0; b < BAND_MAX; b++)
		out->band_energy[b] = b < bands.nbands ? bands.energy[b] : 0.0;
	out->blockiness = bands.blockiness;
	set_axis(out, 0, &rs.u, blur[0], read[0], src[0]);
	set_axis(out, 1, &rs.v, blur[1], read[1], src[1]);
	for (a = 0; a < 2; a++) {
		const struct resampling_axis *ax = a ? &rs.v : &rs.u, *other = a ? &rs.u : &rs.v;

		if (ax->detected)
			continue;
		out->axis[a].over_rounding = over_rounding(a ? bands.energy_v : bands.energy_u,
							   bands.nbands, rounding, other, 0);
		out->axis[a].no_detail = rounding > 0.0 && out->axis[a].over_rounding <= NOISE_MARGIN;
		if (out->axis[a].no_detail)
			out->effective_resolution_uv[a] = NAN;
	}
	/* fmin of NAN and x is x: an axis not measured leaves the other's */
	out->effective_resolution = fmin(out->effective_resolution_uv[0], out->effective_resolution_uv[1]);
	if (tiles && tile_readings(&planes[0], mask, &rs, &bands, rounding, tiles, err))
		goto cleanup;
	ret = 0;
cleanup:
	band_energy_release(&bands);
	resampling_collect_free(rc);
	return ret;
}

void sharpness_tiles_release(struct sharpness_tiles *t)
{
	if (!t)
		return;
	free(t->resolution);
	t->resolution = NULL;
}

int measure_sharpness_rounded(const float *lum, int w, int h, const uint8_t *mask, int tile,
			      double rounding, struct sharpness_result *out,
			      struct sharpness_tiles *tiles, struct error *err)
{
	struct plane_src plane = { lum, NULL, 0, w, h };

	memset(out, 0, sizeof(*out));
	if (tiles)
		memset(tiles, 0, sizeof(*tiles));
	if (check_plane_args(lum, w, h, tiles ? tile : 0, "sharpness", err))
		return -1;
	return sharpness_of_planes(&plane, 1, mask, tiles ? tile : 0, rounding, "sharpness", out, tiles,
				   err);
}

int measure_sharpness_tiles(const float *lum, int w, int h, const uint8_t *mask, int tile,
			    struct sharpness_result *out, struct sharpness_tiles *tiles,
			    struct error *err)
{
	return measure_sharpness_rounded(lum, w, h, mask, tile, 0.0, out, tiles, err);
}

int measure_sharpness(const float *lum, int w, int h, const uint8_t *mask,
		      struct sharpness_result *out, struct error *err)
{
	return measure_sharpness_tiles(lum, w, h, mask, 0, out, NULL, err);
}

int measure_normal_sharpness_tiles(const float *xyz, int w, int h, const uint8_t *mask, int tile,
				   struct sharpness_result *out, struct sharpness_tiles *tiles,
				   struct error *err)
{
	struct plane_src slopes[2] = { { NULL, xyz, 0, w, h }, { NULL, xyz, 1, w, h } };

	memset(out, 0, sizeof(*out));
	if (tiles)
		memset(tiles, 0, sizeof(*tiles));
	if (check_plane_args(xyz, w, h, tiles ? tile : 0, "normal map sharpness", err))
		return -1;
	return sharpness_of_planes(slopes, 2, mask, tiles ? tile : 0, 0.0, "normal map sharpness", out,
				   tiles, err);
}

int measure_normal_sharpness(const float *xyz, int w, int h, const uint8_t *mask,
			     struct sharpness_result *out, struct error *err)
{
	return measure_normal_sharpness_tiles(xyz, w, h, mask, 0, out, NULL, err);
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
	struct band_energy_request req = { 1, 0, NULL, NULL, 0 };
	struct band_energy bands;

	*strength = 0.0;
	if (check_plane_args(xyz, w, h, 0, "normal detail", err) ||
	    band_energy_measure(slopes, 2, mask, &req, &bands, err))
		return -1;
	band_energy_release(&bands);
	if (scan_error(&bands, "normal detail", err))
		return -1;
	if (bands.nbands < 1)
		return error_set(err, ERR_FORMAT, "cannot measure normal detail: too few texels "
				 "inside the mask");
	*strength = sqrt(bands.energy[0]);
	return 0;
}
