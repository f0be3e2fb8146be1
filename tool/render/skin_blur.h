/*
 * skin_blur.h - what every texture-space skin pass stands on: the
 * prepared lightmap, the stretch-corrected 7-tap pass and the
 * coverage-aware bilinear tap.
 *
 * Planes are row-major floats, row 0 on top (image.h): texel (x, y) has
 * centre u = (x + 0.5) / W, v = 1 - (y + 0.5) / H.  A stretch plane holds,
 * per texel, two floats: the world-space size in mm of one texel step
 * along u (x) and along v (y) (skin_stretch.h).
 *
 * Seams (SHADING-REFERENCE 1.8): a texel island's neighbours on the
 * surface are elsewhere in UV, so no texture-space blur can read them.
 * skin_lightmap_prepare() pads the islands first (bake/dilate.h: each
 * gutter ring takes the mean of the ring inside it, so a field that varies
 * only across a straight edge continues at the edge's value), and every
 * pass then reads only valid texels (covered or padded) and divides by
 * the weights it read, so a tap beyond the padding or the image is dropped
 * rather than read as black.  A uniform field therefore leaves every
 * pass unchanged, at island borders too.  A covered texel whose
 * irradiance is not finite takes the mean of its finite neighbours (ring
 * by ring, as the padding), so one NaN neither spreads nor leaves a hole.
 *
 * Invariant: every output texel is a convex combination of valid input
 * texels (weights >= 0, divided by their sum), so outputs stay within the
 * inputs' range and finite; each texel is computed independently, so the
 * result is identical for any thread count.
 */
#ifndef LT_SKIN_BLUR_H
#define LT_SKIN_BLUR_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include "core/error.h"
#include "render/skin_params.h"
#include "render/skin_profile.h"

struct skin_lightmap {
	int width, height;
	int pad_texels;		/* as prepared (SKIN_PAD_ALL = every gutter texel) */
	float *irradiance;	/* 3 * w * h linear RGB, padded */
	uint8_t *covered;	/* the caller's coverage (texels that are surface) */
	uint8_t *valid;		/* covered and finite, or padded: what taps may read */
	float *rgba;		/* NULL, or (irradiance, 1) at valid texels and 0 elsewhere, 16-byte
				   aligned (skin_lightmap_pack: the 12-tap kernel reads it 4 wide) */
};

/*
 * Copies irradiance (3 floats per texel; only covered texels are read)
 * and pads it by pad_texels rings (SKIN_PAD_ALL, or 0 for renormalisation
 * alone).  Fails when no covered texel is finite.
 */
int skin_lightmap_prepare(struct skin_lightmap *lm, int width, int height, const float *irradiance,
			  const uint8_t *coverage, int pad_texels, struct error *err);
void skin_lightmap_release(struct skin_lightmap *lm);	/* NULL-safe */
/*
 * lm->rgba <- the irradiance premultiplied by validity, with validity as
 * a fourth float: (rgb, 1) at valid texels, 0 elsewhere.  A bilinear read
 * of it is four 4-wide loads whose rgb is skin_tap_bilinear()'s sum over
 * the valid corners and whose A is the weight of those corners.
 */
int skin_lightmap_pack(struct skin_lightmap *lm, int threads, struct error *err);

/*
 * Fills the texels of out (channels per texel) that are valid but not
 * covered from the covered ones, ring by ring, as prepare padded the
 * lightmap; for passes computed at covered texels only.
 */
int skin_lightmap_pad_output(const struct skin_lightmap *lm, float *out, int channels,
			     struct error *err);

/*
 * The step between 7-tap taps, in texels, for a Gaussian of sigma_texels.
 * SKIN_SPACING_LISTING: sigma (GPU Gems 3).  SKIN_SPACING_EXACT: the step
 * whose kernel, taps read by linear interpolation as a GPU reads them,
 * has variance sigma^2 at a texel centre.  A tap at t * s lands a
 * fraction f = frac(|t| s) past a texel and the interpolation adds
 * f (1 - f) to its variance, so the variance is
 *   V(s) = sum_t w_t ((t s)^2 + f_t (1 - f_t)),
 * which is linear in s between the points where some t s is a whole
 * number: multiples of 1/6 for |t| <= 3.  The table holds V at those
 * points, and the step is found by inverting the piecewise-linear V
 * exactly; past the table's 128 texels the interpolation's share (at most
 * 1/4 texel^2) is ignored.
 */
#define SKIN_7TAP_TABLE 769	/* steps j / 6 texels, j = 0 .. 768 */
struct skin_7tap {
	enum skin_tap_spacing spacing;
	float weight[SKIN_7TAP];	/* normalised to sum 1 */
	double variance;		/* of the normalised weights, tap steps^2 */
	double table[SKIN_7TAP_TABLE];	/* V(j / 6), texels^2 */
	double inv_slope[SKIN_7TAP_TABLE];	/* 1 / (V((j + 1) / 6) - V(j / 6)) */
	double inv_sqrt_variance;
};
void skin_7tap_init(struct skin_7tap *k, enum skin_tap_spacing spacing);
double skin_7tap_step(const struct skin_7tap *k, double sigma_texels);

/* A separable pass over one plane. */
struct skin_pass {
	int width, height, channels;	/* channels 1..4 */
	const uint8_t *valid;		/* texels computed and read */
	const float *stretch;		/* 2 per texel, mm per texel step along u and v */
	const struct skin_7tap *kernel;
	double size_floor_mm;		/* skin_size_floor_mm() */
	int threads;			/* 0 = every processor */
};

/*
 * One 7-tap pass along u (axis 0) or v (axis 1) of a Gaussian of
 * sigma_mm, its tap step from the centre texel's stretch (GPU Gems 3:
 * netFilterWidth = GaussWidth * stretch).  Writes every valid texel of
 * out, 0 elsewhere; in and out must differ.
 */
void skin_blur_pass(const struct skin_pass *ps, int axis, double sigma_mm, const float *in, float *out);

/*
 * The texel size a pass uses: at least floor_mm (so zero, tiny, negative
 * and NaN sizes give the widest kernel allowed, never an infinite one) and
 * at most 1e12 mm (an infinite size gives no blur).
 */
static inline double skin_size_mm(float size_mm, double floor_mm)
{
	double s = fabs((double)size_mm);

	return s >= floor_mm ? (s <= 1e12 ? s : 1e12) : floor_mm;
}

/*
 * The floor for p: the profile's widest Gaussian spans at most
 * p->sigma_max_texels texels (SHADING-REFERENCE 8.1: a kernel hundreds of
 * texels wide from a sliver's tiny size is a hazard, not physics).
 */
double skin_size_floor_mm(const struct skin_params *p);

/*
 * The combine weights of p divided by their sum per channel (GPU Gems 3's
 * normConst); a channel whose weights sum to zero puts all of its weight
 * on the first (narrowest) Gaussian, i.e. the unblurred irradiance.
 */
void skin_combine_weights(const struct skin_params *p, float w[SKIN_NGAUSS][3]);

/*
 * Bilinear tap at texel coordinates (x, y) (centres on whole numbers) that
 * reads only valid texels: adds b * value to acc for each valid corner of
 * bilinear weight b, and returns the sum of those b (0 = no valid
 * corner).  Outside the image counts as not valid.
 */
static inline float skin_tap_bilinear(const float *plane, int channels, const uint8_t *valid,
				      int w, int h, double x, double y, float *acc)
{
	double fx0 = floor(x), fy0 = floor(y);
	float fx = (float)(x - fx0), fy = (float)(y - fy0), used = 0.0f;
	int x0 = (int)fx0, y0 = (int)fy0, dx, dy, c;

	if (!(fx0 > -2.0 && fy0 > -2.0 && fx0 < w && fy0 < h))
		return 0.0f;	/* also NaN */
	for (dy = 0; dy < 2; dy++) {
		int yy = y0 + dy;
		float by = dy ? fy : 1.0f - fy;
		if (yy < 0 || yy >= h)
			continue;
		for (dx = 0; dx < 2; dx++) {
			int xx = x0 + dx;
			float b = (dx ? fx : 1.0f - fx) * by;
			size_t i = (size_t)yy * (size_t)w + (size_t)xx;
			if (xx < 0 || xx >= w || !valid[i] || b == 0.0f)
				continue;
			for (c = 0; c < channels; c++)
				acc[c] += b * plane[i * (size_t)channels + (size_t)c];
			used += b;
		}
	}
	return used;
}

/* 'threads' as OpenMP's num_threads: 0 = every processor. */
int skin_threads(int threads);

#endif
