/*
 * test_resampling.c - the enlargement detector (tool/check/resampling.h)
 * on synthetic maps whose source size is known exactly: pixel replication
 * at non-integer factors beside flat paint, and decals of flat colour
 * enlarged by interpolation, where the DCT finds a false source besides
 * the true one.  The real maps' confusion table: test_resolution_real.c.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "check/measure.h"
#include "check/resampling.h"
#include "core/resample.h"
#include "core/sampling.h"
#include "measure_fixtures.h"
#include "test.h"


/* Uniform [0, 1) from a counter: the same map on every run. */
static double unit_hash(uint32_t seed, uint32_t i)
{
	return (hash_combine(seed, i) >> 8) * (1.0 / 16777216.0);
}

/*
 * An m x m source: 8-bit white noise in rows [flat, m), one flat level
 * above (paint that fills whole rows: every texel pair there repeats, as
 * 118 of a WaterBottle crop's 256 rows do); then replicated to n x n with
 * texel centres aligned (source texel floor((i + 0.5) m / n), as
 * OpenImageIO's resample does).
 */
static float *replicated(int m, int n, int flat, uint32_t seed)
{
	float *src = malloc((size_t)m * m * sizeof(float)), *out = malloc((size_t)n * n * sizeof(float));
	int x, y;

	for (y = 0; y < m; y++)
		for (x = 0; x < m; x++)
			src[(size_t)y * m + x] = y < flat ? 0.5f :
				floorf((float)unit_hash(seed, (uint32_t)(y * m + x)) * 255.0f) / 255.0f;
	for (y = 0; y < n; y++)
		for (x = 0; x < n; x++)
			out[(size_t)y * n + x] = src[(size_t)((2 * y + 1) * m / (2 * n)) * m +
						     (size_t)((2 * x + 1) * m / (2 * n))];
	free(src);
	return out;
}

/*
 * Replication reads its source size exactly along both axes at 1.25 and
 * 1.5, with over half of the rows flat: the flat rows repeat too, but say
 * nothing (no variation across them), and the repeat pattern of m to n
 * is fitted, not counted.  Exact: the readings are integers over n.
 */
static void replication_beside_flat_paint(void)
{
	static const int sources[] = { 205, 171, 128, 85 };
	int n = 256, i;

	for (i = 0; i < 4; i++) {
		int m = sources[i];
		float *p = replicated(m, n, m * 55 / 100, 3 + (uint32_t)i);
		struct sharpness_result r;
		struct error err = ERROR_INIT;

		CHECK_OK(measure_sharpness(p, n, n, NULL, &r, &err), &err);
		CHECK(r.axis[0].nearest && r.axis[1].nearest);
		CHECK_NEAR(r.effective_resolution_uv[0], (double)m / n, 0.5 / n);
		CHECK_NEAR(r.effective_resolution_uv[1], (double)m / n, 0.5 / n);
		free(p);
	}
}

/* Flat paint alone repeats by chance along both axes: no replication is read into it. */
static void flat_paint_is_not_replication(void)
{
	int n = 256;
	float *p = replicated(n, n, n * 55 / 100, 11);
	struct sharpness_result r;
	struct error err = ERROR_INIT;

	CHECK_OK(measure_sharpness(p, n, n, NULL, &r, &err), &err);
	CHECK(!r.axis[0].resampled && !r.axis[1].resampled);
	free(p);
}

/*
 * A tile whose rows are one profile, a soft step (an erf of sigma 2
 * texels, each row the same up to a scale of 1 to 1.5), says nothing about
 * a source of 26 of 64 texels along u: its rows agree in phase at every
 * frequency (coherence exactly 1 at the candidate and at the control) and
 * the Gaussian's fall, exp(-2 (pi sigma f)^2) in amplitude, leaves a
 * "stopband" of 10^-3 of a step's 1/f^2 at f0 + 4 bins, which alone let
 * the tile confirm any candidate (the WaterBottle's right border, 105 of
 * 512).  A tile of the same profile with independent noise of 1/50 of the
 * step on each row (lines no longer one profile) still is judged: the
 * rule leaves the edges' stopband exception as it was.  Rows scaled in
 * float keep the control's coherence within rounding of 1, over the
 * 0.9999 the rule asks.
 */
static void one_profile_says_nothing(void)
{
	int n = 64, x, y, k;

	for (k = 0; k < 2; k++) {
		float *p = malloc((size_t)n * n * sizeof(float));
		struct plane_src src = { p, NULL, 0, n, n };
		struct resampling_axis ax;
		signed char out = 9;
		struct error err = ERROR_INIT;

		memset(&ax, 0, sizeof(ax));
		ax.detected = 1;
		ax.ncand = 1;
		ax.cand[0] = ax.source = 26;
		ax.resolution = 26.0 / n;
		for (y = 0; y < n; y++)
			for (x = 0; x < n; x++)
				p[(size_t)y * n + x] = (float)((1.0 + 0.5 * y / n) *
					0.5 * (1.0 + erf((x - 31.5) / (2.0 * sqrt(2.0)))) +
					(k ? 0.02 * (unit_hash(7, (uint32_t)(y * n + x)) - 0.5) : 0.0));
		CHECK_OK(resampling_tiles_candidates(&src, NULL, &ax, 0, n, n, NULL, 1, 1, &out, NULL, &err), &err);
		if (k == 0)
			CHECK(out == -1);
		else
			CHECK(out >= 0);
		free(p);
	}
}

/*
 * A field of long soft vertical edges, 120 of them at irregular (hashed)
 * columns, each spanning 15 to 45% of the height at a hashed place (erf
 * steps of sigma 'sigma' texels and hashed heights), over white noise of
 * 1/250 (an 8-bit level): the geometry of the held-out forest photo's crop
 * (the KDE wallpaper Path, 2560x1600.jpg at 1024x1024+1536+288), whose
 * tree trunks cross every row of most tiles.  w x h, the edges' columns
 * scaled by w / h (so a w-wide source holds the same field).
 */
static void trunks(float *p, int w, int h, double sigma, uint32_t seed)
{
	int e, x, y;

	for (y = 0; y < h; y++)
		for (x = 0; x < w; x++) {
			double v = 0.5;

			for (e = 0; e < 120; e++) {
				double at = unit_hash(seed, 1000 + (uint32_t)e) * w;
				double level = unit_hash(seed, 2000 + (uint32_t)e) - 0.5;
				double y0 = unit_hash(seed, 3000 + (uint32_t)e) * h * 0.8;
				double y1 = y0 + (0.15 + 0.3 * unit_hash(seed, 4000 + (uint32_t)e)) * h;

				if (y >= y0 && y < y1)
					v += 0.4 * level * erf((x + 0.5 - at) / (sigma * sqrt(2.0)));
			}
			v += 0.004 * (unit_hash(seed, (uint32_t)(y * w + x)) - 0.5);
			p[(size_t)y * w + x] = (float)v;
		}
}

/*
 * Such edges hold a false source in the tiles: a soft step crossing every
 * line of a tile makes them alike and its falloff passes for a stopband,
 * so 322 of 512 (the forest crop's 644 of 1024) shows in 60 to 77% of
 * the tiles of an original, over the 45% a candidate needs
 * (sharpness_confirm.c, CONFIRM_SHARE).  But each tile's pairs then take
 * the phase of its own edges, not of one source grid: 49 to 64% of the
 * tiles that show it lie within PHASE_REACH of a common grid phase (seeds
 * 1 to 5), under the 70% asked (CONFIRM_IN_PHASE).  The same field drawn
 * at 322 columns and enlarged to 512 by Lanczos-3 keeps one grid phase in
 * every tile that shows it (asked: all but one, and 80% of the judged).
 * Fails with the phase ignored (every tile that shows it counted in phase).
 */
static void edges_keep_no_grid_phase(void)
{
	int n = 512, m = 322, nt = 64, k, t;

	for (k = 0; k < 10; k++) {
		uint32_t seed = 1 + (uint32_t)(k / 2);
		int enlarged = k % 2, judged = 0, yes = 0, in;
		float *p = malloc((size_t)n * n * sizeof(float)), *src = malloc((size_t)m * n * sizeof(float));
		float phase[64];
		signed char out[64];
		struct plane_src ps = { p, NULL, 0, n, n };
		struct resampling_axis ax;
		struct error err = ERROR_INIT;

		if (enlarged) {
			trunks(src, m, n, 1.0 * m / n, seed);
			CHECK_OK(resample_plane(src, m, n, p, n, n, RESAMPLE_LANCZOS3, &err), &err);
		} else {
			trunks(p, n, n, 1.0, seed);
		}
		for (t = 0; t < n * n; t++)
			p[t] = floorf(p[t] * 255.0f + 0.5f) / 255.0f;
		memset(&ax, 0, sizeof(ax));
		ax.detected = 1;
		ax.ncand = 1;
		ax.cand[0] = ax.source = m;
		ax.resolution = (double)m / n;
		CHECK_OK(resampling_tiles_candidates(&ps, NULL, &ax, 0, 64, 64, NULL, 8, 8, out, phase, &err),
			 &err);
		for (t = 0; t < nt; t++) {
			judged += out[t] >= 0;
			yes += out[t] > 0;
		}
		in = resampling_in_phase(out, phase, 0, 64, 8, 8, n);
		CHECK(judged >= nt - 2 && yes >= 0.45 * judged);
		if (enlarged)
			CHECK(in >= yes - 1 && in >= 0.8 * judged);
		else
			CHECK(in < 0.7 * yes);
		free(p);
		free(src);
	}
}

/*
 * White noise of m x m enlarged to n x n (bilinear; m = n: the noise
 * itself), its 8x8 blocks coded with the coefficients u >= 6 or v >= 6
 * zeroed (dct8_cut_blocks), as a q~90 quantiser zeroes them in most of
 * Map-COL's blocks; with 'shade', 4 (sin(2 pi x / 64) + sin(2 pi y / 64))
 * added after the coding.  r: what the sharpness measure reads of it.
 */
#define PI 3.14159265358979323846

static void coded_noise_reading(int m, int n, int shade, const char *what, struct sharpness_result *r)
{
	float *src = malloc((size_t)m * m * sizeof(float)), *p = malloc((size_t)n * n * sizeof(float));
	struct error err = ERROR_INIT;
	int i;

	for (i = 0; i < m * m; i++)
		src[i] = (float)(0.25 + 0.5 * unit_hash(21, (uint32_t)i));
	CHECK_OK(resample_plane(src, m, m, p, n, n, RESAMPLE_BILINEAR, &err), &err);
	dct8_cut_blocks(p, n, 6);
	if (shade)
		for (i = 0; i < n * n; i++)
			p[i] += (float)(4.0 * (sin(2.0 * PI * (i % n) / 64.0) + sin(2.0 * PI * (i / n) / 64.0)));
	CHECK_OK(measure_sharpness(p, n, n, NULL, r, &err), &err);
	printf("  %s%s: blockiness %.2f, u %.3f%s, v %.3f%s\n", what, shade ? " under shading" : "",
	       r->blockiness, r->effective_resolution_uv[0], r->axis[0].resampled ? " (enlarged)" : "",
	       r->effective_resolution_uv[1], r->axis[1].resampled ? " (enlarged)" : "");
	free(src);
	free(p);
}

/* An enlargement from m of n, found along both axes within half a texel (the DCT reads whole indices). */
static void check_enlarged_from(const struct sharpness_result *r, int m, int n)
{
	CHECK(r->axis[0].resampled && r->axis[1].resampled);
	CHECK_NEAR(r->effective_resolution_uv[0], (double)m / n, 0.5 / n);
	CHECK_NEAR(r->effective_resolution_uv[1], (double)m / n, 0.5 / n);
}

/*
 * The JPEG grid harmonics (resampling.c, GRID_MIN_BLOCKINESS): white noise
 * of 256 with its blocks' coefficients 6 and 7 zeroed has a zero with sign
 * flips at 256 * 6 / 8 = 192 along both axes, which read as an enlargement
 * from 192 (0.750), as Map-COL's crops did.  It is not found enlarged.
 * The same coding of noise enlarged 2x (bilinear, 128 to 256) keeps its
 * true source at the harmonic u = 4 (n / 2), a factor of the issue: 0.5
 * along both axes, within half a texel of the source (the DCT reads whole
 * indices); and noise enlarged 8/3 (96 to 256) its source at u = 3, a
 * coefficient no JPEG quantiser of quality 80 or more zeroes: 0.375.
 */
static void jpeg_grid_harmonics_are_not_sources(void)
{
	int n = 256, k;

	for (k = 0; k < 3; k++) {
		int m = k == 0 ? n : k == 1 ? n / 2 : 3 * n / 8;
		struct sharpness_result r;

		coded_noise_reading(m, n, 0, k == 0 ? "original" : k == 1 ? "2x" : "8/3x", &r);
		if (k == 0)
			CHECK(!r.axis[0].resampled && !r.axis[1].resampled);
		else
			check_enlarged_from(&r, m, n);
	}
}

/*
 * The grid's own test (resampling.c, GRID_QUIET, GRID_MIN_QUIET_EXCESS):
 * the same coded noise under smooth shading, 4 (sin(2 pi x / 64) + sin(2
 * pi y / 64)) added after the coding, whose steps at every texel dilute
 * the block edges' (blockiness 1.14, under GRID_MIN_BLOCKINESS, as the Lee
 * tangent map's 512 crops at 0.80 and 0.83), read 0.750 enlarged along
 * both axes without the test; the shading leaves an 8-texel segment on the
 * grid quiet at coefficients 6 and 7 and one across a block edge not, so
 * the test finds the grid and neither axis is enlarged.  The 2x
 * enlargement under the same coding and shading keeps its source at u = 4
 * (0.5 within half a texel).
 */
static void jpeg_grid_under_smooth_shading(void)
{
	int n = 256, k;

	for (k = 0; k < 2; k++) {
		int m = k == 0 ? n : n / 2;
		struct sharpness_result r;

		coded_noise_reading(m, n, 1, k == 0 ? "original" : "2x", &r);
		CHECK(r.blockiness < 1.2);
		if (k == 0)
			CHECK(!r.axis[0].resampled && !r.axis[1].resampled);
		else
			check_enlarged_from(&r, m, n);
	}
}

TEST_MAIN("resampling",
	  T(replication_beside_flat_paint),
	  T(flat_paint_is_not_replication),
	  T(one_profile_says_nothing),
	  T(edges_keep_no_grid_phase),
	  T(jpeg_grid_harmonics_are_not_sources),
	  T(jpeg_grid_under_smooth_shading))
