/*
 * measure.h - the numeric measurements behind the checks, as pure functions
 * on float buffers (no files, no rules), so each can be validated alone.
 *
 * Buffers are row-major, row 0 on top, w * h floats (one channel) unless
 * said otherwise.  'mask' (may be NULL) marks the texels that matter: non-zero
 * = counted.
 */
#ifndef LT_CHECK_MEASURE_H
#define LT_CHECK_MEASURE_H

#include <stddef.h>
#include <stdint.h>
#include "core/error.h"

/* Rec. 709 luminance of linear RGB. */
static inline float luminance709(float r, float g, float b)
{
	return 0.2126f * r + 0.7152f * g + 0.0722f * b;
}

/*
 * Baked-in AO: regress log(diffuse luminance) on log(AO) over masked texels
 * where both are above a floor, with a robust estimator; k ~ 1 means AO was
 * multiplied in, k ~ 0 clean.  The fit is within UV islands (each connected
 * part of the mask has its own intercept; no mask: one island), so albedo
 * differences between pieces do not read as AO.  'diffuse_lum' is linear,
 * 'ao' linear and of the diffuse map's size (the caller resamples).  Fails
 * (ERR_FORMAT) when fewer than 256 texels qualify or the AO has no spread
 * to regress on.  Method and validation: docs/measurements.md.
 */
struct baked_ao_result {
	double k;		/* slope */
	double k_low, k_high;	/* 95% interval */
	double r;		/* correlation of the logs */
	size_t texels;		/* texels used */
};
int measure_baked_ao(const float *diffuse_lum, const float *ao, int w, int h,
		     const uint8_t *mask, struct baked_ao_result *out, struct error *err);

/*
 * Effective resolution: the fraction (0..1] of the map's nominal
 * resolution that carries real detail, along u and along v.  Two parts
 * answer (docs/measurements.md):
 *
 * - resampling (resampling.h): a map enlarged from m texels along an axis
 *   by any common filter, pixel replication included, reads m / n along
 *   that axis, exactly;
 * - blur (band_energy.h): otherwise, the octave band energies along that
 *   axis; a map band-limited at 1/k of its Nyquist reads about 1/k, a
 *   sharp map 1, a Gaussian blur of sigma texels about 0.4 to 0.6 / sigma
 *   (sigma 1), down to 2^-(bands - 2).
 *
 * effective_resolution is the smaller of the two axes.  Independent of
 * overall contrast (and offset).  Fails (ERR_FORMAT) on maps under 64x64,
 * NaN/Inf, masks too small to measure three octaves, and flat maps ("the
 * map is flat").
 */
struct sharpness_axis {
	int resampled;		/* enlarged along this axis (the resampling part answered) */
	int nearest;		/* by pixel replication */
	int source;		/* the size it was enlarged from, in texels */
	double score;		/* resampling evidence: share of DCT sign inversions, -1..1 */
	double blur_resolution;	/* what the band energies alone read */
	double source_resolution;	/* enlarged: what its source reads along it (0: not asked) */
	int no_detail;		/* its top octaves hold no more than the rounding noise: not measured */
	double over_rounding;	/* the larger of those octaves over its rounding floor (0: none given) */
};

struct sharpness_result {
	double effective_resolution;	/* min of the two below */
	double effective_resolution_uv[2];	/* along u (rows), along v (columns) */
	struct sharpness_axis axis[2];	/* u, v (diagnostic) */
	double band_energy[8];	/* energy per octave band, finest first (diagnostic) */
	int nbands;
	double blockiness;	/* JPEG 8x8 block-edge steps vs. others; ~1 = none (diagnostic) */
};
int measure_sharpness(const float *lum, int w, int h, const uint8_t *mask,
		      struct sharpness_result *out, struct error *err);
/* The same for a normal map: bands of its slopes x/z and y/z ('xyz' as below). */
int measure_normal_sharpness(const float *xyz, int w, int h, const uint8_t *mask,
			     struct sharpness_result *out, struct error *err);

/*
 * The measure per tile as well: tile x tile texels (a power of two >= 16),
 * nx * ny of them from the top left (the last row and column may be
 * partial).  A tile reads the resampling of its axes where it shows the
 * map's own resampling signature (an enlargement that covers only part of
 * the map reads only there), else its blur; NAN where too few of its
 * texels count.  The whole-map result is the same as without tiles.
 */
struct sharpness_tiles {
	int tile, nx, ny;
	float *resolution;	/* nx * ny, row-major */
};
int measure_sharpness_tiles(const float *lum, int w, int h, const uint8_t *mask, int tile,
			    struct sharpness_result *out, struct sharpness_tiles *tiles,
			    struct error *err);
int measure_normal_sharpness_tiles(const float *xyz, int w, int h, const uint8_t *mask, int tile,
				   struct sharpness_result *out, struct sharpness_tiles *tiles,
				   struct error *err);
void sharpness_tiles_release(struct sharpness_tiles *t);	/* NULL-safe, idempotent */

/*
 * The same for a map stored in code values whose rounding adds 'rounding'
 * to each texel's variance (rounding_noise.h; 0: none known, as above).
 * An axis the blur part reads whose top two octaves hold no more than
 * NOISE_MARGIN times what that noise puts there has no detail to measure
 * (issue 9.1, docs/measurements.md, "Detail under the 8-bit noise"): its
 * no_detail is set and its effective_resolution_uv NAN, and
 * effective_resolution is the other axis's (NAN when neither is
 * measured); its tiles alike are NAN.  'tiles' may be NULL (tile unused).
 */
int measure_sharpness_rounded(const float *lum, int w, int h, const uint8_t *mask, int tile,
			      double rounding, struct sharpness_result *out,
			      struct sharpness_tiles *tiles, struct error *err);

/*
 * Normal map detail strength: RMS of the finest octave's slope (x/z, y/z of
 * the decoded normal) over masked texels; a normal map blurred or upscaled
 * loses it.  'xyz' is 3-channel interleaved decoded (-1..1) normals.  Equals
 * sqrt(band_energy[0]) of measure_normal_sharpness(), so a caller that wants
 * both can call that alone.
 */
int measure_normal_detail(const float *xyz, int w, int h, const uint8_t *mask,
			  double *strength, struct error *err);

/*
 * UV layout: does a map belong to a layout, and which way up?  On a square
 * grid over the UV square (the map reduced by the caller, the layout's
 * coverage and seam sample pairs rasterized at the same size), the map is
 * read as given and mirrored in u, in v and in both (the layout stays put)
 * and each reading gets terms near 0 for a map unrelated to the layout and
 * towards 1 for a map made for it: the islands' colour and detail differ
 * from the background's, the island borders are edges in the map, the two
 * sides of each UV seam read alike, and (with 'bake') the map orders
 * texels as the mesh's own AO does.  A term is NAN when the layout cannot
 * show it (no background, no seams, no bake).  Each term's chance level is
 * measured on the same grid (the map turned by 90 degrees).  Fails
 * (ERR_INVALID) on grids that are not square or under 16x16, (ERR_FORMAT)
 * on NaN/Inf.  Method and validation: docs/measurements.md.
 */
enum layout_flip {
	LAYOUT_AS_GIVEN = 0,
	LAYOUT_FLIP_U = 1,	/* bit flags: u, v */
	LAYOUT_FLIP_V = 2,
	LAYOUT_FLIP_UV = 3,
	LAYOUT_NREADINGS = 4
};
enum layout_term { LAYOUT_ISLANDS, LAYOUT_BORDERS, LAYOUT_SEAMS, LAYOUT_BAKE, LAYOUT_NTERMS };

struct layout_input {
	const float *map;		/* w * h * channels, interleaved (display-referred for colour maps) */
	int w, h, channels;		/* a square grid; 1 to 3 channels */
	const uint8_t *coverage;	/* w * h: non-zero inside the islands */
	const float *seam_xy;		/* 4 floats per pair: side 0 (x, y), side 1 (x, y), texel units */
	size_t nseam_pairs;
	const float *bake;		/* w * h: the mesh's AO, or NULL */
};

struct layout_grid_result {
	double term[LAYOUT_NREADINGS][LAYOUT_NTERMS];	/* by enum layout_flip; NAN where not measured */
	double chance[LAYOUT_NTERMS];			/* each term's mean over the map turned 90 degrees */
	int uniform;					/* one value over 90% of the grid: every term NAN */
};
int measure_layout_grid(const struct layout_input *in, struct layout_grid_result *out, struct error *err);

/*
 * The fit of each reading over several grids: each term's excess over its
 * chance level, averaged over the grids, then the median over the terms
 * (one term alone cannot make a reading fit).  'symmetric' holds bit
 * (1 << flip) for each flip the layout is symmetric under
 * (layout_symmetry()): a reading and its mirror then share the better fit,
 * and the reading with fewer flips is named.
 */
struct layout_result {
	double fit[LAYOUT_NREADINGS];			/* NAN: nothing to measure */
	double excess[LAYOUT_NREADINGS][LAYOUT_NTERMS];	/* over chance, mean over the grids */
	enum layout_flip best;				/* the highest fit (fewest flips on a tie) */
	unsigned symmetric;
};
void measure_layout_fit(const struct layout_grid_result *grids, int ngrids, unsigned symmetric,
			struct layout_result *out);

/* A coverage mask and its mirror share this much (IoU): the layout is symmetric under that flip. */
#define LAYOUT_SYMMETRIC_OVERLAP 0.98
unsigned layout_symmetry(const uint8_t *coverage, int w, int h);

#endif
