/*
 * sharpness_source.c - readings of a map found enlarged, taken on its
 * source's own lines: which lines those are (sharpness_source_lines), the
 * blur part across the enlarged axis on them (sharpness_blur_decimated),
 * and what the source itself reads (sharpness_enlarged_readings: an
 * enlargement never reads sharper than the content it holds).  Each
 * builds the source as a new map and reads it with
 * measure_sharpness_analyse, as the map itself is read.
 */
#include <math.h>
#include <stdlib.h>
#include "check/sharpness.h"
#include "core/resample.h"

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
int sharpness_source_lines(const struct resampling_axis *ax, int n, int *lines)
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
 * The map with only the lines along axis a that sharpness_source_lines picks (its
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
	k = sharpness_source_lines(ax, n, lines);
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
 * so no share of it has to be assumed (sharpness_across_enlarged assumes a spectrum
 * flat along a, and lifted the top u octaves of sergei's soft face.tga to
 * read 0.92 to 1.00 for 0.64 under 3x and 4x v-only enlargements).  *done
 * is 0 when the decimated map is too small or cannot be read (its mask's
 * islands too small): the caller falls back on sharpness_across_enlarged.  Fails
 * only out of memory.
 */
int sharpness_blur_decimated(const struct plane_src *planes, int nplanes, const uint8_t *mask,
			     int a, const struct resampling_axis *ax, const char *what,
			     double *blur_o, int *done, struct error *err)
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
	if (ax->source < SHARPNESS_MIN_MAP_SIZE)
		return 0;
	if (decimate(planes, nplanes, mask, a, ax, dec, &buf, &dmask, err))
		return -1;
	ret = measure_sharpness_analyse(dec, nplanes, dmask, 0, 0, what, &bands, &rc, &rs, blur, NULL,
					&local);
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
 * source's lines (sharpness_source_lines' coordinates: source line j sits at (j +
 * 1/2) n / m - 1/2), the weights normalised; mask of the nearest line.
 * The map holds the source's spectrum below m / (2 n) cycles per texel,
 * where Lanczos-3 passes nearly all, so these are the source's lines up
 * to the enlargement's own kernel, without the blend of the fractional
 * phases a picked line (sharpness_source_lines) carries (the WaterBottle's v under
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
		if (ax[a]->detected && ax[a]->source < SHARPNESS_MIN_MAP_SIZE)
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
	ret = measure_sharpness_analyse(cur, nplanes, cmask, 0, 0, what, &bands, &rc, &none, blur, NULL,
					&local);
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
int sharpness_enlarged_readings(const struct plane_src *planes, int nplanes, const uint8_t *mask,
				const struct resampling_result *rs, const double blur[2],
				const char *what, double read[2], double src[2],
				struct error *err)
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
