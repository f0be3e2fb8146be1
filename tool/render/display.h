/*
 * display.h - a linear frame to the picture a lighting artist looks at.
 *
 * The pipeline, in this order (docs/render.md, "Display"):
 *   1. exposure: times 2^EV (--exposure EV), on scene-linear RGB;
 *   2. Hable's filmic curve (render/tonemap.h, presets/tonemap/filmic.ini):
 *      display-referred linear in [0, 1], NaN and negative values to 0;
 *   3. the OpenColorIO display/view of the config (--display,
 *      --view-transform; the bundled config's sRGB / Standard is the
 *      IEC 61966-2-1 curve), from the config's scene_linear role;
 *   4. clamp to [0, 1] (a studio view may overshoot), NaN to 0;
 *   5. over the background, for frames with coverage (render.h: RGBA,
 *      colour premultiplied by the coverage alpha): steps 1-4 run on the
 *      un-premultiplied colour and the result is blended with the
 *      background in display space, so edges are anti-aliased as the eye
 *      sees them and the background does not move with the exposure;
 *   6. rounded to the 8-bit grid (k / 255), so the image in memory is what
 *      the PNG holds and labels drawn on it, the sheet and the sweep page
 *      all show the same values.
 * Exposure comes before the curve (the curve's shoulder is where exposure
 * matters: Hable 2010, "Filmic Tonemapping Operators"; SHADING-REFERENCE
 * 6.1 applies ExposureBias to the exposed colour), the display transform
 * after it (the curve's output is display-referred linear light, which
 * the view then encodes).
 */
#ifndef LT_DISPLAY_H
#define LT_DISPLAY_H

#include "core/error.h"
#include "core/image.h"
#include "io/color.h"
#include "render/display_codes.h"
#include "render/tonemap.h"

/*
 * Display value of the background behind uncovered pixels: Blender's
 * default world colour, 0.0509 linear, which its sRGB view shows as 0.25;
 * a neutral dark grey that neither a sunlit nor a shadowed silhouette
 * disappears against.
 */
#define DISPLAY_BACKGROUND 0.25f

struct display {
	const struct color_config *cfg;	/* borrowed: outlives the display */
	struct tonemap tm;
	float exposure_ev;
	float background[3];		/* display-referred; display_init sets DISPLAY_BACKGROUND */
	char display[128], view[128];	/* resolved names, as the config spells them */
	struct display_codes codes;	/* steps 1-4 and 6 as tables, where exact (display_codes.h) */
};

/*
 * Sets up d (and its code tables): tm NULL loads the shipped presets/tonemap/filmic.ini;
 * display/view NULL or "" are the config's defaults; unknown names fail
 * listing the config's displays or views (color_display_resolve).  A
 * non-finite exposure is refused.
 */
int display_init(struct display *d, const struct color_config *cfg, const struct tonemap *tm,
		 const char *display, const char *view, float exposure_ev, struct error *err);

/*
 * linear to out: a new 3-channel image, display-referred, in [0, 1] on the
 * 8-bit grid.  linear has 3 channels (RGB, no background), or 4: RGB
 * premultiplied by the coverage in channel 3, composited over
 * d->background (coverage outside [0, 1] or NaN is clamped; NaN = 0).
 * out is overwritten (pass a fresh or released image).
 */
int display_apply(const struct display *d, const struct image *linear, struct image *out,
		  struct error *err);
/*
 * The same into the rectangle of out (3 channels) whose top-left corner
 * is (x0, y0), which must hold the whole frame; the rest of out is left
 * as it was.  Rows are displayed on 'threads' threads (0 = OpenMP's
 * default); each pixel depends on its own value alone.  Fully covered and uncovered pixels
 * read d->codes when exact; the others, and every pixel otherwise, go
 * through display_transform().
 */
int display_apply_into(const struct display *d, const struct image *linear, struct image *out,
		       int x0, int y0, int threads, struct error *err);
/*
 * Rows r0 .. r1 of the frame alone, on the calling thread (for a caller
 * with its own parallel loop; display_bands() splits a frame as
 * display_apply_into() does: band b of n is rows h b / n .. h (b + 1) / n).
 */
int display_apply_rows(const struct display *d, const struct image *linear, struct image *out,
		       int x0, int y0, int r0, int r1, struct error *err);
int display_bands(int height, int threads);

/*
 * Steps 1-4 on n un-premultiplied scene-linear RGB pixels (3n floats) in
 * place: exposure, curve, view, clamp to [0, 1] (before the background
 * and the grid): the per-pixel path display_codes.h tabulates.
 */
int display_transform(const struct display *d, float *rgb, size_t n, struct error *err);

/* "sRGB / Standard, exposure +0.0 EV, filmic" for titles and reports. */
void display_describe(const struct display *d, char *out, size_t size);

#endif
