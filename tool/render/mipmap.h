/*
 * mipmap.h - textures filtered to the pixel footprint: a mip pyramid per
 * texture, built once, and trilinear lookups (Williams 1983, "Pyramidal
 * Parametrics"), wrapping with repeat.
 *
 * Level 0 is the texture; level k + 1 halves each side (rounding down,
 * at least 1) with a box filter: each texel is the area-weighted mean of
 * the level-k texels its footprint covers, so odd sizes keep every texel's
 * weight.  Texels that are NaN or infinite are read as 0 (and counted)
 * before the pyramid is built, so one bad texel cannot spread to a whole
 * level.  The level of detail is the isotropic one of the OpenGL 4.6
 * specification (sec. 8.14.1): lambda = log2 of the longer of the two
 * footprint axes in level-0 texels, so a footprint of one texel reads
 * level 0 and magnification reads level 0 bilinearly.
 *
 * Orientation as image.h: row 0 holds v = 1, texel (x, y) has centre
 * u = (x + 0.5) / W, v = 1 - (y + 0.5) / H.
 */
#ifndef LT_MIPMAP_H
#define LT_MIPMAP_H

#include <stddef.h>
#include "core/error.h"
#include "core/image.h"

#define MIPMAP_MAX_LEVELS 32

struct mipmap {
	int channels;
	int levels;
	int width[MIPMAP_MAX_LEVELS], height[MIPMAP_MAX_LEVELS];
	float *level[MIPMAP_MAX_LEVELS];	/* into one allocation, level[0] first */
	size_t nonfinite;			/* texels of the source read as 0 */
};

/* From img (copied; 1 to 4 channels). */
int mipmap_build(struct mipmap *mm, const struct image *img, struct error *err);
void mipmap_release(struct mipmap *mm);	/* NULL-safe, idempotent */

/*
 * The level of detail for a footprint given by the texture-coordinate
 * derivatives per pixel step in x and y; -inf for a zero footprint.
 */
float mipmap_lod(const struct mipmap *mm, float dudx, float dvdx, float dudy, float dvdy);
/* out[channels] at (u, v) (any real: repeat wrapping), trilinear between the levels around lod. */
void mipmap_sample(const struct mipmap *mm, float u, float v, float lod, float *out);
/*
 * Two pyramids of the same shape (mipmap_same_shape) at once, as
 * mipmap_sample() samples each: the texel indices and weights are worked
 * out once (a diffuse and a normal map usually share size and UVs).
 */
int mipmap_same_shape(const struct mipmap *a, const struct mipmap *b);
void mipmap_sample_pair(const struct mipmap *a, const struct mipmap *b, float u, float v,
			float lod, float *out_a, float *out_b);
/* One channel at level 0, bilinear (the alpha test). */
float mipmap_sample_level0(const struct mipmap *mm, int channel, float u, float v);

#endif
