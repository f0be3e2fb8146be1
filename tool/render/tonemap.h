/*
 * tonemap.h - Hable's filmic curve (presets/tonemap/filmic.ini): linear
 * scene values in, display-referred linear [0, 1] out; the OCIO display
 * transform comes after it.
 *
 *   f(x) = (x (A x + C B) + D E) / (x (A x + B) + D F) - E / F
 *   out  = clamp(f(bias * 2^EV * x) / f(W), 0, 1)
 *
 * (SHADING-REFERENCE 6.1.)  The loader refuses constants for which f does
 * not rise on [0, inf), so clamping the curve's input to [0, W] is the
 * same as clamping its output to [0, 1], and no input reaches the poles
 * the denominator has for negative x.
 */
#ifndef LT_TONEMAP_H
#define LT_TONEMAP_H

#include <stddef.h>
#include "core/error.h"

struct tonemap {
	float a, b, c, d, e, f;	/* shoulder, linear strength, linear angle, toe strength, toe num, toe denom */
	float white;		/* W, linear white point */
	float exposure_bias;
	float white_scale;	/* 1 / f(W), set by tonemap_load() or tonemap_prepare() */
};

/* presets/tonemap/filmic.ini (every key required); path NULL = the shipped one. */
int tonemap_load(const char *path, struct tonemap *tm, struct error *err);
/* Checks the constants and sets white_scale; 'where' names them in errors. */
int tonemap_prepare(struct tonemap *tm, const char *where, struct error *err);

/* f(bias * x) / f(W), unclamped, for x >= 0: the curve as SHADING-REFERENCE tabulates it. */
float tonemap_curve(const struct tonemap *tm, float x);

/*
 * The exposure in stops that brings the scene value 'scene' (> 0) to
 * 'display' (in (0, 1)) through the curve: the curve's own inverse, by
 * bisection (it rises on [0, W / bias], from 0 to 1).  0 when either is
 * out of range.
 */
double tonemap_exposure_for(const struct tonemap *tm, double scene, double display);

/*
 * n RGB pixels (3n floats) in place: times 2^exposure_ev, then the clamped
 * curve per channel.  NaN and negative values give 0, +Inf gives 1.
 */
void tonemap_apply(const struct tonemap *tm, float *rgb, size_t n, float exposure_ev);

#endif
