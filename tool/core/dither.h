/*
 * dither.h - the one ordered dither of 8-bit writes: an 8x8 Bayer matrix
 * (Bayer 1973, "An optimum method for two-level rendition of
 * continuous-tone pictures"), threshold (i + 0.5) / 64 - 0.5 of one 8-bit
 * step, added to a colour value before it is rounded to the nearest code.
 * Its mean is 0, so a flat area keeps its level; its period is 8 texels.
 * The C writers (io/image_native.c) and OpenImageIO's path
 * (io/image_oiio.cpp) add the same offsets, so both give the same codes.
 */
#ifndef LT_DITHER_H
#define LT_DITHER_H

/* The offset at texel (x, y), in 8-bit steps: -0.49 to +0.49. */
static inline float dither_bayer8(int x, int y)
{
	static const unsigned char bayer[8][8] = {
		{  0, 32,  8, 40,  2, 34, 10, 42 },
		{ 48, 16, 56, 24, 50, 18, 58, 26 },
		{ 12, 44,  4, 36, 14, 46,  6, 38 },
		{ 60, 28, 52, 20, 62, 30, 54, 22 },
		{  3, 35, 11, 43,  1, 33,  9, 41 },
		{ 51, 19, 59, 27, 49, 17, 57, 25 },
		{ 15, 47,  7, 39, 13, 45,  5, 37 },
		{ 63, 31, 55, 23, 61, 29, 53, 21 },
	};

	return ((float)bayer[y & 7][x & 7] + 0.5f) / 64.0f - 0.5f;
}

#endif
