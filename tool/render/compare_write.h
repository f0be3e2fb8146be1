/*
 * compare_write.h - the pictures of `lightable render --compare`
 * (compare.h), through the display pipeline (display.h):
 *   - the contact sheet: each approach's first-sun frame in the talk's
 *     order, labelled with its model and time, and under each but the
 *     reference the heat map of its difference from skin.reference, all
 *     on one scale (compare_heat_scale) that the sheet's bar prints;
 *   - the sweep page (--sweep N --html): per sun, the approaches side by
 *     side as one frame of the page, with each approach's RMSE against
 *     the reference under that sun.
 * Each is built only from the compare result, the display and the texts,
 * so it is the same for any thread count.
 */
#ifndef LT_COMPARE_WRITE_H
#define LT_COMPARE_WRITE_H

#include "core/error.h"
#include "core/image.h"
#include "render/compare.h"
#include "render/render_write.h"

/* The sheet into out (a new 3-channel display image); pic's title and caption head and foot it. */
int compare_write_sheet(const struct compare_result *res, const struct render_picture *pic,
			struct image *out, struct error *err);

/*
 * The page of nsuns frames into tmp, the caller's claimed temporary for
 * path (sweep_html_write_into); labels[k] names sun k ("azimuth 45°").
 */
int compare_write_sweep_html_into(const char *tmp, const char *path, const struct compare_result *res,
				  int nsuns, const char *const *labels, const struct render_picture *pic,
				  struct error *err);

#endif
