/*
 * sharpness_blur.c - the blur part of the effective resolution: what a
 * map's octave energies along an axis say of its resolution, what they
 * say across an axis enlarged, and whether they hold anything above the
 * noise of the map's rounding to its code values.  Pure functions of the
 * energies band_energy.h measures.
 */
#include <math.h>
#include "check/rounding_noise.h"
#include "check/sharpness.h"

/*
 * The blur part: resolution from the band energies.  A map band-limited at
 * 2^-m of its Nyquist frequency keeps only part of each octave above the
 * cut; the missing fractions of the top two octaves add up to m, and the
 * effective resolution is 2^-m (0.25 .. 1).
 *
 * What an octave should hold is predicted from the one below it: rho times
 * its energy.  Natural textures' power spectra fall about as 1/f^2 (equal
 * energy per octave, rho = 1; Field 1987, van der Schaaf & van Hateren
 * 1996) and clean step edges on flat ground as 1/f^3 (rho = 1/2); only the
 * edges' 1/2 is asked, so a base colour of crisp decals on flat paint (the
 * WaterBottle's) is not called blurry.  Octave 1 is judged against octave
 * 2; octave 0 against octave 1 or, when octave 1 is itself short, against
 * what octave 2 predicts for it, so one short octave neither lowers the bar
 * for the next nor hides a full one above it.  Octave b's fill is
 * min(1, E[b] / prediction) and 1 - fill is its missing fraction.  When
 * the reference octave is itself nearly empty next to the one below, the
 * map is blurred beyond it: the next coarser octave becomes the reference
 * and the one it replaces is judged too, so a heavier blur reads lower
 * (2^-(R) at most, R the reference) instead of stopping at 0.25.
 */
#define EDGE_RATIO 0.5		/* E[b] / E[b + 1] of step edges (power ~ 1/f^3) */
#define EMPTY_RATIO 0.1		/* an octave this short next to the one below is empty */

double sharpness_blur_resolution(const double *e, int nbands)
{
	double missing = 0.0, expect;
	int b, r = SHARPNESS_REFERENCE_BAND;

	while (r + 2 < nbands && !(e[r] >= EMPTY_RATIO * e[r + 1]))
		r++;
	expect = EDGE_RATIO * e[r];
	for (b = r - 1; b >= 0; b--) {
		double fill = expect > 0.0 ? e[b] / expect : 1.0;

		missing += fill >= 1.0 ? 0.0 : 1.0 - fill;
		expect = EDGE_RATIO * (e[b] > expect ? e[b] : expect);
	}
	return pow(2.0, -missing);
}

/*
 * The blur along one axis of a map enlarged along the other by 1 / r: the
 * top octave along u at level b spans v frequencies up to 2^-(b + 1)
 * cycles per texel, of which the enlargement left those below r / 2, so
 * the octaves along u keep min(1, 2^b r) of what they would hold (for a
 * spectrum flat along v) and would read the map soft along u.  Each is
 * divided by that share before judging.
 */
static double across_keep(double r, int b)
{
	return fmin(1.0, ldexp(r, b));
}

double sharpness_across_enlarged(const double *e, int nbands, double r)
{
	double c[BAND_MAX];
	int b;

	for (b = 0; b < nbands; b++)
		c[b] = e[b] / across_keep(r, b);
	return sharpness_blur_resolution(c, nbands);
}

/*
 * Detail under the rounding noise (issue 9.1).  A map stored in 8 bits
 * carries its rounding's white noise (rounding_noise.h), whose energy per
 * octave rises with frequency (each octave spans twice the frequencies of
 * the one below): once the content's top octaves are below it, they hold
 * that noise and sharpness_blur_resolution reads the map sharp, whatever it holds
 * (a smooth sky enlarged 4x by triangle read 0.996 for 0.25).  Such an
 * axis has no detail to measure.  Its top octaves (those sharpness_blur_resolution
 * always judges, 0 and 1) are compared with what the rounding puts there,
 * rounding * rounding_noise_axis_share(b); across an axis found enlarged
 * by 1 / r they are first lifted by sharpness_across_enlarged's share min(1, 2^b r)
 * (the noise, added after the enlargement, is not cut, so that lift only
 * overstates the content: it never makes an axis not measured).  An axis
 * not measured holds at most NOISE_MARGIN times the noise in both.  The
 * margin is where the noise alone fills octave 0: sharpness_blur_resolution asks of
 * it EDGE_RATIO times octave 1, and the noise puts share(0) / share(1)
 * (4.4) times octave 1's floor there, so with octave 1 under 1 /
 * EDGE_RATIO times that many floors (8.8) octave 0 reads full whatever
 * the content holds; octave 0 under as many floors holds at most 7.8 of
 * content, where a map with detail holds hundreds.  Tiles use the same
 * margin on their 2-D octaves (whose ratio, 4.3, is nearly the same).
 * Measured (docs/measurements.md, "Detail under the 8-bit noise (issue
 * 9.1)"): the bench's six maps' axes the bands read at 256 at least 18.7
 * floors (the WaterBottle's flat paint), the held-out maps with detail at
 * least 166; the five held-out skies' enlargements from 0.5.
 */
#define NOISE_MARGIN (rounding_noise_axis_share(0) / rounding_noise_axis_share(1) / EDGE_RATIO)

/* The larger of the top two octaves' energies over their rounding floor (0: none given). */
static double over_rounding(const double *e, int nbands, double rounding,
			    const struct resampling_axis *other, int share_2d)
{
	double most = 0.0;
	int b;

	if (!(rounding > 0.0))
		return 0.0;
	for (b = 0; b < SHARPNESS_REFERENCE_BAND && b < nbands; b++) {
		double keep = other && other->detected ? across_keep(other->resolution, b) : 1.0;
		double share = share_2d ? rounding_noise_share(b) : rounding_noise_axis_share(b);

		most = fmax(most, e[b] / keep / (rounding * share));
	}
	return most;
}

int sharpness_no_detail(const double *e, int nbands, double rounding,
			const struct resampling_axis *other, int share_2d, double *over)
{
	double o = over_rounding(e, nbands, rounding, other, share_2d);

	if (over)
		*over = o;
	return rounding > 0.0 && o <= NOISE_MARGIN;
}
