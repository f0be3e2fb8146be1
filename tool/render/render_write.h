/*
 * render_write.h - the picture outputs of `lightable render`, one call
 * each: linear frames in (render.h's premultiplied RGBA, or RGB), through
 * the display pipeline (display.h), out as
 *   - a labelled contact sheet (-o: "sun" | "shadow", a sweep's frames),
 *     sheet.h's layout, for the command to write as an 8-bit PNG with
 *     image_write_into();
 *   - the sweep page (--html), sweep_html.h, with each frame's mean
 *     luminance.
 * The linear EXRs need no display: --exr is image_write() of the beauty,
 * --aov is image_write_layers() (io/image_io.h) with the layers N and P
 * ("XYZ", P as PIXEL_FLOAT: half keeps 11 bits, so a head 100 units from
 * the origin would lose 0.05 units), albedo, direct, ambient ("RGB"),
 * visibility, ao, coverage ("Y").
 *
 * The page is written atomically, or into the command's claimed temporary
 * (the _into form); every error names the output's path.  Each frame's
 * rows are displayed in parallel (display_apply_into), the sheet's frames
 * straight into their places; each pixel depends on its own value alone,
 * so the thread count changes nothing.
 */
#ifndef LT_RENDER_WRITE_H
#define LT_RENDER_WRITE_H

#include <stddef.h>
#include "core/error.h"
#include "core/image.h"
#include "render/display.h"

struct render_frame {
	const struct image *linear;	/* RGB, or RGBA premultiplied by coverage */
	const char *label;		/* "sun", "shadow", "azimuth 30°" (UTF-8) */
	double mean_luminance;		/* linear, over covered pixels; NaN = not known */
};

struct render_picture {
	const struct display *display;	/* display_init()ed by the caller */
	const char *title;		/* render_title(); NULL = none */
	const char *caption;		/* the sheet's line under the frames; NULL = the mean luminances */
	int columns;			/* the sheet's columns; 0 = sheet.h's automatic choice */
	int threads;			/* threads displaying a frame's rows; 0 = OpenMP's default */
};

/*
 * "head.obj | rig sun_shadow | model lambert": the file names without
 * folders (and the rig's without ".rig"); any part may be NULL.
 */
void render_title(char *out, size_t size, const char *asset_path, const char *rig_path,
		  const char *model);

/*
 * The sheet's default caption: "mean luminance (linear): sun 0.412 |
 * shadow 0.128" for up to 4 frames, "mean luminance (linear): 0.1
 * (azimuth 180°) to 0.4 (azimuth 0°)" (lowest, then highest) for more;
 * frames whose mean is not finite are left out; "" when none is known.
 */
void render_luminance_caption(char *out, size_t size, const struct render_frame *frames, int n);

/*
 * The frames side by side (sheet.h), each labelled, under the title; the
 * caption, when pic->caption is NULL, is render_luminance_caption().  out
 * is a new 3-channel display image (pass a fresh or released one).  The
 * sheet's size limit is checked before any frame is displayed.
 */
int render_sheet(const struct render_frame *frames, int n, const struct render_picture *pic,
		 struct image *out, struct error *err);

/* The sweep page at path: frames in order, labels, mean luminance per frame. */
int render_write_sweep_html(const char *path, const struct render_frame *frames, int n,
			    const struct render_picture *pic, struct error *err);
/* The same into tmp, the command's claimed temporary for path (sweep_html_write_into). */
int render_write_sweep_html_into(const char *tmp, const char *path,
				 const struct render_frame *frames, int n,
				 const struct render_picture *pic, struct error *err);

#endif
