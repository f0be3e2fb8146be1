/*
 * render.h - frames of an asset under the rig: the talk's equation with
 * no hidden factors,
 *
 *   direct  = E_sun * visibility * shade.direct    (lambert: albedo * max(N.L, 0))
 *   ambient = E_ambient * AO * albedo * shade.ambient_scale
 *
 * and two views from the same primary hits: 'sun' = direct + ambient,
 * 'shadow' = ambient only.  Several suns (a sweep) reuse the primary hits
 * and shading inputs; only the shadow rays and the direct term are redone
 * per sun.
 *
 * Invariant: a pixel's value depends only on the scene, the options and
 * the pixel's position.  Samples sit at the centres of an N x N grid of
 * strata in the pixel (--aa N); sun-disc points are one Owen-scrambled
 * Sobol set per render, turned per pixel by one of 256 angles a hash of
 * its index picks; threads only pick which 16 x 16
 * tiles they take, and each pixel sums its own samples in a fixed order,
 * so any thread count gives identical images.
 *
 * Frames are linear RGBA with alpha = coverage (the fraction of the
 * pixel's samples that hit the asset) and colour premultiplied by it
 * (background 0).  The AOVs are means over the pixel's covered samples
 * (0 where none hit), for the first sun.
 */
#ifndef LT_RENDER_H
#define LT_RENDER_H

#include <stddef.h>
#include "core/error.h"
#include "core/image.h"
#include "core/vec.h"
#include "render/camera.h"
#include "render/render_scene.h"
#include "render/skin_light.h"

#define RENDER_MAX_AA 16
#define RENDER_MAX_SUN_SAMPLES 64
#define RENDER_MAX_SUNS 360

struct render_options {
	int aa;				/* N: N x N samples per pixel, 1..RENDER_MAX_AA */
	int sun_samples;		/* shadow rays per sample on the sun's disc (1 for a point sun) */
	int threads;			/* 0 = all cores */
	int nsuns;			/* 1..RENDER_MAX_SUNS */
	const struct vec3 *suns;	/* towards each sun, unit; suns[0] is the AOVs' */
	float sun_irradiance[3];	/* E_sun, linear RGB */
	float ambient_irradiance[3];	/* E_ambient */
	double sun_angular_diameter_deg;	/* 0 = a point: hard shadows */
	int want_aovs;
	/*
	 * The texture-space light of the skin materials (skin_light.h), lit
	 * for exactly these suns: every material in use whose model is a
	 * texture-space one must have it.  NULL when none is.
	 */
	const struct skin_light *skin;
};

/* The AOV layers, in the order the multi-layer EXR writes them. */
enum render_aov {
	AOV_N = 0,		/* world shading normal after normal mapping (XYZ) */
	AOV_P,			/* world position (XYZ) */
	AOV_ALBEDO,		/* linear diffuse colour (RGB) */
	AOV_DIRECT,		/* E_sun * visibility * shade.direct (RGB) */
	AOV_AMBIENT,		/* E_ambient * AO * albedo * shade.ambient_scale (RGB) */
	AOV_VISIBILITY,		/* fraction of the sun's disc seen where N.L > 0; past the terminator
				   1 down to the model's horizon (wrap, hair: unshadowed), 0 below it */
	AOV_AO,			/* the AO map's value, 1 without one */
	AOV_COVERAGE,		/* fraction of the pixel's samples on the asset */
	AOV_COUNT
};

struct render_stats {
	size_t primary_rays, shadow_rays;
	size_t covered_samples;
	size_t fallback_normals;	/* samples whose mapped normal was zero, NaN or below the horizon */
	size_t *material_samples;	/* per render material (default last) */
	int threads;
	/*
	 * The loop's wall time shared out in proportion to the time each
	 * pass took on its threads: primary rays, shading (textures, normal
	 * mapping, the models, accumulation), shadow rays; and the threads'
	 * CPU time shared out the same way, summed over the threads.
	 */
	double wall_ms;
	double primary_ms, shading_ms, shadow_ms;
	double primary_cpu_ms, shading_cpu_ms, shadow_cpu_ms;
};

struct render_result {
	int width, height, nsuns;
	struct image *sun;		/* nsuns RGBA frames: direct + ambient */
	struct image shadow;		/* RGBA: ambient only */
	struct image aov[AOV_COUNT];	/* empty unless want_aovs */
	struct render_stats stats;
};

/* The sweep's sun k of n: the rig's elevation, its azimuth about +Y turned by 360 k / n degrees. */
struct vec3 render_sweep_sun(struct vec3 rig_sun, int k, int n);
/* The sun's azimuth in degrees [0, 360): from +Z towards +X. */
double render_sun_azimuth_deg(struct vec3 sun);

int render_frames(const struct render_scene *s, const struct camera *cam,
		  const struct render_options *opt, struct render_result *res, struct error *err);
void render_result_release(struct render_result *res);	/* NULL-safe, idempotent */

/*
 * Mean Rec. 709 luminance (0.2126 R + 0.7152 G + 0.0722 B, ITU-R BT.709)
 * over the covered samples of a premultiplied RGBA frame: the sum of
 * luminance over the sum of alpha; 0 for an empty frame.
 */
double render_mean_luminance(const struct image *frame);

#endif
