/*
 * sharpness.h - the parts of the effective resolution (measure.h,
 * measure_sharpness.c), private to them:
 *
 *   sharpness_blur.c     the blur part: a resolution from octave energies,
 *                        across an enlarged axis too, and the 8-bit
 *                        rounding noise's floor under it;
 *   sharpness_confirm.c  the tiles' confirmation of the enlargements the
 *                        DCT offers (resampling.h);
 *   sharpness_source.c   readings on the source's own lines of an axis
 *                        found enlarged;
 *   measure_sharpness.c  the band pass they start from, and the entry
 *                        points.
 */
#ifndef LT_CHECK_SHARPNESS_H
#define LT_CHECK_SHARPNESS_H

#include <stdint.h>
#include "check/band_energy.h"
#include "check/plane_src.h"
#include "check/resampling.h"
#include "core/error.h"

#define SHARPNESS_MIN_MAP_SIZE 64	/* three levels of at least BAND_MIN_LEVEL_SIZE */
#define SHARPNESS_REFERENCE_BAND 2	/* top octaves judged from this one (at least): 0 and 1 */

/* sharpness_blur.c */
double sharpness_blur_resolution(const double *e, int nbands);
double sharpness_across_enlarged(const double *e, int nbands, double r);
/*
 * The axis (share_2d 0) or tile (1) octaves e hold no detail above the
 * rounding noise 'rounding' (0: not known, never); across 'other' when it
 * was found enlarged.  *over (may be NULL): the larger of the top two
 * octaves over their floor.
 */
int sharpness_no_detail(const double *e, int nbands, double rounding,
			const struct resampling_axis *other, int share_2d, double *over);

/*
 * The tiles' verdicts (resampling_tiles_candidates' out) from an axis's
 * confirmation on all its lines, kept per axis (0: u) so that the map's
 * tile readings (measure_sharpness.c) need not judge the same tiles for
 * the same source again: a verdict depends only on the plane, the mask,
 * the axis, the source, the tile size and the tiles' layout, all kept
 * here.  shows[a] holds nx[a] * ny[a] verdicts per candidate cand[a][i],
 * or is NULL; sharpness_shown_release frees them.
 */
struct sharpness_shown {
	int tile[2], nx[2], ny[2], ncand[2];
	int cand[2][RESAMPLING_MAX_CANDIDATES];
	signed char *shows[2];
};

void sharpness_shown_release(struct sharpness_shown *s);
/* The verdicts kept for tiles of 'tile' texels, nx by ny, on axis a at 'source', or NULL. */
const signed char *sharpness_shown_find(const struct sharpness_shown *s, int a, int source, int tile,
					int nx, int ny);

/*
 * sharpness_confirm.c: confirms, in place, the axes rs found enlarged;
 * fills shown (may be NULL; zeroed by the caller) with the verdicts of
 * the passes on all lines.
 */
int sharpness_confirm(const struct plane_src *plane0, const uint8_t *mask,
		      struct resampling_result *rs, const double blur[2],
		      struct sharpness_shown *shown, struct error *err);

/* sharpness_source.c */
int sharpness_source_lines(const struct resampling_axis *ax, int n, int *lines);
int sharpness_blur_decimated(const struct plane_src *planes, int nplanes, const uint8_t *mask,
			     int a, const struct resampling_axis *ax, const char *what,
			     double *blur_o, int *done, struct error *err);
int sharpness_enlarged_readings(const struct plane_src *planes, int nplanes, const uint8_t *mask,
				const struct resampling_result *rs, const double blur[2],
				const char *what, double read[2], double src[2],
				struct error *err);

/*
 * measure_sharpness.c: the band pass, the blur part along each axis and,
 * unless 'resample' is 0, the resampling search with its candidates
 * confirmed locally (shown, may be NULL: as sharpness_confirm).  bands,
 * rc and shown are the caller's to release, also on failure.
 */
int measure_sharpness_analyse(const struct plane_src *planes, int nplanes, const uint8_t *mask,
			      int tile, int resample, const char *what, struct band_energy *bands,
			      struct resampling_collect **rc, struct resampling_result *rs,
			      double blur[2], struct sharpness_shown *shown, struct error *err);

#endif
