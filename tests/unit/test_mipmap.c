/*
 * test_mipmap.c - the render's filtered texture lookups against values
 * worked out by hand: the box filter's area weights on odd sizes, the
 * level of detail of a footprint, trilinear blending, repeat wrapping,
 * and a checkerboard of one-texel cells that a footprint of 8 texels must
 * see as its mean, not as one of its texels (nearest or level 0 would
 * give 0 or 1).
 */
#include <math.h>
#include <string.h>
#include "render/mipmap.h"
#include "test.h"

static int build(struct mipmap *mm, int w, int h, int c, float (*fn)(int x, int y, int ch))
{
	struct image img = { 0 };
	struct error err = ERROR_INIT;
	int x, y, k, rc;

	if (image_alloc(&img, w, h, c, &err))
		return -1;
	for (y = 0; y < h; y++)
		for (x = 0; x < w; x++)
			for (k = 0; k < c; k++)
				image_at(&img, x, y)[k] = fn(x, y, k);
	rc = mipmap_build(mm, &img, &err);
	image_release(&img);
	return rc;
}

static float ramp_x(int x, int y, int ch)
{
	(void)y;
	return (float)x + 10.0f * (float)ch;
}

/*
 * 5 -> 2 texels: each output covers 2.5 inputs, so out0 = (x0 + x1 +
 * 0.5 x2) / 2.5 = (0 + 1 + 1) / 2.5 = 0.8 and out1 = (0.5 x2 + x3 + x4) /
 * 2.5 = (1 + 3 + 4) / 2.5 = 3.2; 2 -> 1: 2.0, the mean.  Every level of a
 * ramp keeps the ramp's mean, 2.
 */
static void test_box_odd(void)
{
	struct mipmap mm;

	CHECK(build(&mm, 5, 3, 2, ramp_x) == 0);
	CHECK(mm.levels == 3);
	CHECK(mm.width[1] == 2 && mm.height[1] == 1 && mm.width[2] == 1 && mm.height[2] == 1);
	CHECK_NEAR(mm.level[1][0], 0.8, 1e-6);
	CHECK_NEAR(mm.level[1][2], 3.2, 1e-6);
	CHECK_NEAR(mm.level[1][3], 13.2, 1e-6);	/* channel 1 = ramp + 10 */
	CHECK_NEAR(mm.level[2][0], 2.0, 1e-6);
	mipmap_release(&mm);
	mipmap_release(&mm);	/* idempotent */
}

static float checker(int x, int y, int ch)
{
	(void)ch;
	return (float)((x + y) & 1);
}

/*
 * A 64 x 64 checkerboard: a footprint of 1/64 in u is one texel (lod 0),
 * 8/64 is 3; lod 3 reads the 8 x 8 level, where every texel is 0.5.  At
 * level 0 the texel centre reads the texel (0 or 1), halfway between two
 * centres the bilinear mean 0.5.
 */
static void test_footprint(void)
{
	struct mipmap mm;
	float px[1];

	CHECK(build(&mm, 64, 64, 1, checker) == 0);
	CHECK_NEAR(mipmap_lod(&mm, 1.0f / 64, 0, 0, 1.0f / 64), 0.0, 1e-6);
	CHECK_NEAR(mipmap_lod(&mm, 8.0f / 64, 0, 0, 2.0f / 64), 3.0, 1e-6);	/* the longer axis */
	CHECK(isinf(mipmap_lod(&mm, 0, 0, 0, 0)) && mipmap_lod(&mm, 0, 0, 0, 0) < 0);
	mipmap_sample(&mm, 0.5f / 64, 1.0f - 0.5f / 64, 0.0f, px);		/* texel (0, 0) */
	CHECK_NEAR(px[0], 0.0, 1e-6);
	mipmap_sample(&mm, 1.5f / 64, 1.0f - 0.5f / 64, -2.0f, px);	/* texel (1, 0), magnified */
	CHECK_NEAR(px[0], 1.0, 1e-6);
	mipmap_sample(&mm, 1.0f / 64, 1.0f - 0.5f / 64, 0.0f, px);		/* between them */
	CHECK_NEAR(px[0], 0.5, 1e-6);
	mipmap_sample(&mm, 0.123f, 0.456f, 3.0f, px);
	CHECK_NEAR(px[0], 0.5, 1e-6);
	mipmap_sample(&mm, 0.123f, 0.456f, 100.0f, px);			/* past the last level */
	CHECK_NEAR(px[0], 0.5, 1e-6);
	mipmap_release(&mm);
}

/*
 * Trilinear: at lod 0.25 a sample is 0.75 of level 0's and 0.25 of level
 * 1's, checked on a step (texels 8..15 = 1), which level 1 blurs; a linear
 * ramp would read the same at every level and could not tell.
 */
static float step16(int x, int y, int ch)
{
	(void)y;
	(void)ch;
	return x >= 8 ? 1.0f : 0.0f;
}

static void test_trilinear_and_wrap(void)
{
	struct mipmap mm;
	float a[1], b[1], c[1];

	CHECK(build(&mm, 16, 4, 1, step16) == 0);
	/* level 0 at texel 8's centre, u = 8.5 / 16: 1 */
	mipmap_sample(&mm, 8.5f / 16, 0.5f, 0.0f, a);
	CHECK_NEAR(a[0], 1.0, 1e-6);
	mipmap_sample(&mm, 8.5f / 16, 0.5f, 0.25f, b);
	{
		float l0[1], l1[1];

		mipmap_sample(&mm, 8.5f / 16, 0.5f, 0.0f, l0);
		mipmap_sample(&mm, 8.5f / 16, 0.5f, 1.0f, l1);
		CHECK_NEAR(b[0], 0.75 * l0[0] + 0.25 * l1[0], 1e-6);
		CHECK(l1[0] < l0[0]);	/* level 1 blurs the step */
	}
	/* repeat: u + 3 and u - 2 read what u reads; v too */
	mipmap_sample(&mm, 0.3f, 0.2f, 0.7f, a);
	mipmap_sample(&mm, 3.3f, -1.8f, 0.7f, b);
	mipmap_sample(&mm, -1.7f, 5.2f, 0.7f, c);
	CHECK_NEAR(a[0], b[0], 1e-5);
	CHECK_NEAR(a[0], c[0], 1e-5);
	/* across the seam at u = 0: texel 15 (1) and texel 0 (0) blend */
	mipmap_sample(&mm, 0.0f, 0.5f, 0.0f, a);
	CHECK_NEAR(a[0], 0.5, 1e-6);
	CHECK_NEAR(mipmap_sample_level0(&mm, 0, 1.0f / 32 + 0.5f, 0.5f), 1.0, 1e-6);
	mipmap_release(&mm);
}

static float with_nan(int x, int y, int ch)
{
	(void)ch;
	if (x == 1 && y == 1)
		return NAN;
	if (x == 2 && y == 0)
		return INFINITY;
	return 1.0f;
}

/* NaN and Inf texels read as 0, are counted, and cannot reach other levels. */
static void test_nonfinite(void)
{
	struct mipmap mm;
	float px[1];
	int k;

	CHECK(build(&mm, 4, 4, 1, with_nan) == 0);
	CHECK(mm.nonfinite == 2);
	for (k = 0; k < mm.levels; k++) {
		size_t i, n = (size_t)mm.width[k] * mm.height[k];

		for (i = 0; i < n; i++)
			CHECK(isfinite(mm.level[k][i]));
	}
	CHECK_NEAR(mm.level[2][0], 14.0 / 16.0, 1e-6);
	mipmap_sample(&mm, NAN, 0.5f, NAN, px);		/* a NaN coordinate reads somewhere, finitely */
	CHECK(isfinite(px[0]));
	mipmap_release(&mm);
}

/* Two pyramids of one shape read together give what each gives alone, bit for bit. */
static void test_pair(void)
{
	struct mipmap a, b;
	float pa[4], pb[4], qa[4], qb[4];
	int k, c, same = 1;

	CHECK(build(&a, 24, 12, 3, ramp_x) == 0);
	CHECK(build(&b, 24, 12, 1, checker) == 0);
	CHECK(mipmap_same_shape(&a, &b));
	for (k = 0; k < 50; k++) {
		float u = -1.3f + 0.137f * k, v = 0.71f - 0.093f * k, lod = -1.0f + 0.19f * k;

		mipmap_sample_pair(&a, &b, u, v, lod, pa, pb);
		mipmap_sample(&a, u, v, lod, qa);
		mipmap_sample(&b, u, v, lod, qb);
		for (c = 0; c < 3; c++)
			same = same && pa[c] == qa[c];
		same = same && pb[0] == qb[0];
	}
	CHECK(same);
	mipmap_release(&b);
	CHECK(build(&b, 12, 12, 1, checker) == 0);
	CHECK(!mipmap_same_shape(&a, &b));
	mipmap_release(&a);
	mipmap_release(&b);
}

TEST_MAIN("mipmap", T(test_box_odd), T(test_footprint), T(test_trilinear_and_wrap),
	  T(test_nonfinite), T(test_pair))
