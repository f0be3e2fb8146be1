/*
 * measure_sharpness.c - effective resolution of a map along u and v, for
 * the map and per tile, and the normal map's fine-band slope.
 *
 * One pass of the band pyramid (band_energy.h) gives the octave energies,
 * along each axis and per tile, and collects the bands of rows and columns
 * the resampling detector (resampling.h) transforms.  Per axis the
 * resampling part answers when it finds an enlargement the tiles confirm
 * (sharpness_confirm.c; a small one whose weak mirror they do not, when
 * the blur part agrees with it); otherwise the blur part
 * (sharpness_blur.c) does.  An axis across one found enlarged is judged
 * on the source's own lines (sharpness_source.c): its candidates in tiles
 * of them, its blur part on the map decimated to them
 * (sharpness_blur_decimated; with candidates of its own, the larger of
 * that and sharpness_across_enlarged), so the copies the enlargement made
 * cannot vote.  An axis found enlarged reads m / n, or what its source
 * reads where that is clearly less (sharpness_enlarged_readings): an
 * enlargement never reads sharper than the content it holds.  An axis
 * whose top octaves hold no more than the map's 8-bit rounding noise is
 * not measured (sharpness_no_detail).
 */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include "check/measure.h"
#include "check/sharpness.h"

/* -- entry points ------------------------------------------------------ */

static int check_plane_args(const void *p, int w, int h, int tile, const char *what,
			    struct error *err)
{
	if (!p || w <= 0 || h <= 0)
		return error_set(err, ERR_INVALID, "cannot measure %s of an empty %dx%d map",
				 what, w, h);
	if (tile && (tile < 16 || tile > 256 || (tile & (tile - 1))))
		return error_set(err, ERR_INVALID, "cannot measure %s in tiles of %d texels", what, tile);
	if (w < SHARPNESS_MIN_MAP_SIZE || h < SHARPNESS_MIN_MAP_SIZE)
		return error_set(err, ERR_FORMAT, "cannot measure %s of a %dx%d map: "
				 "it needs at least %dx%d texels", what, w, h,
				 SHARPNESS_MIN_MAP_SIZE, SHARPNESS_MIN_MAP_SIZE);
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
 * its source reads when less (sharpness_enlarged_readings), else its bands.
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
			 const struct sharpness_shown *shown, double rounding, struct sharpness_tiles *tiles,
			 struct error *err)
{
	size_t n = (size_t)bands->nx * (size_t)bands->ny, t;
	signed char *shows[2] = { NULL, NULL };
	const struct resampling_axis *ax[2] = { &rs->u, &rs->v };
	const signed char *kept;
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
		/*
		 * The confirmation judged these tiles for this source already
		 * when its layout was the bands' (sharpness_shown): the same
		 * verdicts, not judged twice.  A replication's tiles are not
		 * kept (its confirmation reads no tiles).
		 */
		kept = ax[a]->nearest ? NULL : sharpness_shown_find(shown, a, ax[a]->source, bands->tile,
								   bands->nx, bands->ny);
		if (kept)
			memcpy(shows[a], kept, n);
		else if (resampling_tiles(plane0, mask, ax[a], a, bands->tile, bands->nx, bands->ny,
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
		if (b >= SHARPNESS_REFERENCE_BAND + 1 && e[0] + e[1] + e[2] > 0.0 &&
		    !sharpness_no_detail(e, b, rounding, NULL, 1, NULL))
			r = sharpness_blur_resolution(e, b);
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

/* sharpness.h */
int measure_sharpness_analyse(const struct plane_src *planes, int nplanes, const uint8_t *mask,
			      int tile, int resample, const char *what, struct band_energy *bands,
			      struct resampling_collect **rc, struct resampling_result *rs,
			      double blur[2], struct sharpness_shown *shown, struct error *err)
{
	struct band_energy_request req = { BAND_MAX, tile, NULL, NULL, 0 };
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
	if (bands->nbands < SHARPNESS_REFERENCE_BAND + 1)
		return error_set(err, ERR_FORMAT, "cannot measure %s: the mask's islands are too small "
				 "(too few texels at 1/%d of the map's resolution)", what,
				 1 << bands->nbands);
	for (b = 0; b <= SHARPNESS_REFERENCE_BAND; b++)
		total += bands->energy[b];
	/* flat: nothing above float rounding of the mean level */
	if (!(total > 1e-12 * (bands->mean * bands->mean + 1e-12)))
		return error_set(err, ERR_FORMAT, "cannot measure %s: the map is flat", what);
	blur[0] = sharpness_blur_resolution(bands->energy_u, bands->nbands);
	blur[1] = sharpness_blur_resolution(bands->energy_v, bands->nbands);
	if (!resample)
		return 0;
	if (resampling_detect(*rc, &planes[0], mask, bands->blockiness, rs, err))
		return -1;
	return sharpness_confirm(&planes[0], mask, rs, blur, shown, err);
}

static int sharpness_of_planes(const struct plane_src *planes, int nplanes, const uint8_t *mask,
			       int tile, double rounding, const char *what, struct sharpness_result *out,
			       struct sharpness_tiles *tiles, struct error *err)
{
	struct band_energy bands;
	struct resampling_collect *rc = NULL;
	struct resampling_result rs;
	struct sharpness_shown shown;
	double blur[2], read[2], src[2];
	int a, b, done, ret = -1;

	memset(&shown, 0, sizeof(shown));
	if (measure_sharpness_analyse(planes, nplanes, mask, tile, 1, what, &bands, &rc, &rs, blur, &shown,
				      err))
		goto cleanup;
	/*
	 * The blur part of an axis across one found enlarged is read on the
	 * source's lines (sharpness_blur_decimated) when the DCT allowed it no source
	 * at all, or when the enlargement is a replication (the lines picked
	 * are the source's exactly: sergei's face.tga under a nearest 3x
	 * along v read u 1.000 through sharpness_across_enlarged for 0.64, 0.598 here).
	 * With candidates that did not confirm, the axis may be enlarged too,
	 * and the decimated map, short along the other axis, has too few
	 * octaves to read that (skin.tga's Lanczos-3 3x v read 0.298 there
	 * for 0.332, sharpness_across_enlarged 0.328): the larger of the two readings
	 * is kept.  Neither lifts an enlarged axis (its octaves above the
	 * source's Nyquist are empty in both), while each dims one that is
	 * not: sharpness_across_enlarged by the rows blended at every phase (the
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
		blur[a] = sharpness_across_enlarged(a ? bands.energy_v : bands.energy_u, bands.nbands,
					  other->resolution);
		/* a full sharpness_across_enlarged cannot be raised: the second band pass is skipped */
		if (!only_dec && blur[a] >= 1.0)
			continue;
		if (sharpness_blur_decimated(planes, nplanes, mask, !a, other, what, &dec, &done, err))
			goto cleanup;
		if (done && (only_dec || dec > blur[a]))
			blur[a] = dec;
	}
	if (sharpness_enlarged_readings(planes, nplanes, mask, &rs, blur, what, read, src, err))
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
		out->axis[a].no_detail = sharpness_no_detail(a ? bands.energy_v : bands.energy_u,
							     bands.nbands, rounding, other, 0,
							     &out->axis[a].over_rounding);
		if (out->axis[a].no_detail)
			out->effective_resolution_uv[a] = NAN;
	}
	/* fmin of NAN and x is x: an axis not measured leaves the other's */
	out->effective_resolution = fmin(out->effective_resolution_uv[0], out->effective_resolution_uv[1]);
	if (tiles && tile_readings(&planes[0], mask, &rs, &bands, &shown, rounding, tiles, err))
		goto cleanup;
	ret = 0;
cleanup:
	sharpness_shown_release(&shown);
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
