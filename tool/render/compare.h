/*
 * compare.h - `lightable render --compare`: every skin approach of Hable
 * 2010 on the same asset, camera and rig, each timed and measured against
 * skin.reference, as the talk's comparison slides do ("12-tap combined
 * cost .4 ms per head; the difference didn't balance the cost").
 *
 * The approaches, in the talk's order with the yardstick last
 * (compare_models): skin.lambert (standard diffuse, approach 1),
 * skin.sog (2), skin.12tap_separate (3), skin.12tap_combined (3a),
 * skin.bent_normals (4), skin.blended_normals (5), skin.reference.  Each
 * shades the skin materials (material_is_skin; every material when none
 * is); the others keep their own models.  Every approach has the same
 * unblurred KS specular, so their differences are the diffusion's.
 *
 * One scene is loaded; the skin materials' texture spaces (texel
 * G-buffers, stretch maps) are built once (setup_ms) and lit once per sun
 * (irradiance_ms): the lightmap is shared by the approaches that use it,
 * and each of those runs only its own pass on it.  An approach's
 * texture_ms is that lightmap plus its pass (what a render of that model
 * alone pays per sun), 0 for the per-pixel ones; final_ms is the render
 * passes' wall clock (render_stats.wall_ms); total_ms their sum.  Only
 * the sun view is rendered: the lightmaps hold no separate ambient light.
 *
 * The errors are over the covered pixels (alpha > 0; the camera hits are
 * the same for every approach, so are the alphas) of the first sun's
 * frame, in linear RGB (premultiplied, as the frames hold it): RMSE over
 * the pixels' three channels, and the largest channel difference.
 * terminator_red_minus_blue is the mean of (R - B) / (R + G + B) over the
 * covered pixels with 0 < N.L < 0.2 (N: the mapped shading normal of the
 * AOVs, L the first sun), where red bleeding into the shadow side shows.
 *
 * Invariant: every number is a function of the scene, the camera and the
 * options (the renders are deterministic), except the times.
 */
#ifndef LT_COMPARE_H
#define LT_COMPARE_H

#include "core/error.h"
#include "core/image.h"
#include "render/render.h"
#include "render/skin_light.h"

#define COMPARE_APPROACHES 7
#define COMPARE_REFERENCE (COMPARE_APPROACHES - 1)	/* its index in compare_models */
#define COMPARE_SOG 1
extern const enum shading_model compare_models[COMPARE_APPROACHES];

/* The terminator band: 0 < N.L < this. */
#define COMPARE_TERMINATOR_NL 0.2

struct compare_approach {
	enum shading_model model;
	double texture_ms, final_ms, total_ms;
	double rmse_vs_reference, max_vs_reference, rmse_vs_sog, terminator_red_minus_blue;
	struct render_result res;	/* its frames (the sun view; res.sun[k]) */
};

struct compare_result {
	struct compare_approach approach[COMPARE_APPROACHES];
	struct image normals;		/* the AOV N of the first sun's camera hits */
	int threads;
	double setup_ms;		/* the texture spaces, once per asset */
	double irradiance_ms;		/* the shared lightmaps, for all the suns */
	int texture_width, texture_height;	/* the first skin material's texture space (0: none) */
	char warnings[8][600];		/* the skin passes', for the command to print */
	int nwarnings;
};

struct compare_options {
	struct render_options render;	/* the suns and samples; skin and want_aovs are compare's */
	struct skin_light_options skin;
	const char *shading_preset;	/* NULL = the shipped presets */
};

/*
 * Renders every approach on s, whose skin materials were loaded with an
 * override to a skin model (material_options: model_override,
 * override_skin_only), and measures them.  On failure everything is
 * released.
 */
int compare_run(struct render_scene *s, const struct camera *cam, const struct compare_options *o,
		struct compare_result *res, struct error *err);
void compare_result_release(struct compare_result *res);	/* NULL-safe, idempotent */

/* The measures of compare.h's comment, over two frames of one size (RGBA premultiplied). */
double compare_rmse(const struct image *a, const struct image *b);
double compare_max_abs(const struct image *a, const struct image *b);
double compare_terminator(const struct image *frame, const struct image *normals, struct vec3 sun);

/*
 * The heat map of |a - ref| (the largest channel's, linear) as a display
 * image: the ramp of compare_ramp from 0 to 'high' (values above it
 * saturate), the background behind pixels neither frame covers.
 */
#define COMPARE_RAMP_STOPS 5
extern const float compare_ramp[COMPARE_RAMP_STOPS][3];
int compare_heat_map(const struct image *a, const struct image *ref, double high, const float background[3],
		     struct image *out, struct error *err);
/*
 * The heat maps' common top: the 99th percentile of the largest channel
 * difference over the covered pixels of every approach but the
 * reference, rounded up to 1, 2 or 5 times a power of ten (so a scale
 * reads as a round number); 1e-6 when every difference is 0.
 */
double compare_heat_scale(const struct compare_result *res);

#endif
