/*
 * render_write.c - linear frames to the sheet and the sweep page (see
 * render_write.h).
 *
 * Invariant: nothing is displayed before the sheet's layout has passed its
 * size limit, and every displayed frame is released on every path; a
 * failure leaves no output (sweep_html_write is atomic; the _into form
 * leaves the caller's temporary to the caller).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <omp.h>
#include "io/image_io.h"
#include "render/render_write.h"
#include "render/sheet.h"
#include "render/sweep_html.h"

static const char *base_name(const char *path)
{
	const char *slash = strrchr(path, '/');

	return slash ? slash + 1 : path;
}

void render_title(char *out, size_t size, const char *asset_path, const char *rig_path,
		  const char *model)
{
	size_t used = 0;
	int n;

	out[0] = '\0';
	if (asset_path && *asset_path) {
		n = snprintf(out, size, "%s", base_name(asset_path));
		used = n > 0 ? (size_t)n : 0;
	}
	if (rig_path && *rig_path && used < size) {
		const char *rig = base_name(rig_path);
		size_t len = strlen(rig);

		if (len > 4 && !strcasecmp(rig + len - 4, ".rig"))
			len -= 4;
		n = snprintf(out + used, size - used, "%srig %.*s", used ? " | " : "", (int)len, rig);
		used += n > 0 ? (size_t)n : 0;
	}
	if (model && *model && used < size)
		snprintf(out + used, size - used, "%smodel %s", used ? " | " : "", model);
}

/* what: "cannot write 'sweep.html'" or "sheet", the start of every message */
static int check_frames(const char *what, const struct render_frame *frames, int n,
			const struct render_picture *pic, struct error *err)
{
	int k;

	if (!pic || !pic->display || !pic->display->cfg)
		return error_set(err, ERR_INVALID, "%s: no display set up", what);
	if (!frames || n < 1)
		return error_set(err, ERR_INVALID, "%s: no frames", what);
	for (k = 0; k < n; k++) {
		const struct image *img = frames[k].linear;

		if (!img || !img->data || img->width <= 0 || img->height <= 0 || img->channels < 3 ||
		    img->channels > 4)
			return error_set(err, ERR_INVALID, "%s: frame %d is not an RGB or RGBA image",
					 what, k + 1);
	}
	return 0;
}

static void release_all(struct image *imgs, int n)
{
	int k;

	for (k = 0; k < n; k++)
		image_release(&imgs[k]);
	free(imgs);
}

/*
 * Displays every frame, one after the other, each on all the threads
 * (display_apply_into: rows in parallel, each pixel its own); the error
 * kept is the first frame's.  NULL on failure, nothing left allocated.
 */
static struct image *display_all(const struct render_frame *frames, int n,
				 const struct render_picture *pic, struct error *err)
{
	struct image *out = calloc((size_t)n, sizeof(*out));
	int k;

	if (!out) {
		error_set(err, ERR_NOMEM, "display: out of memory for %d frames", n);
		return NULL;
	}
	for (k = 0; k < n; k++)
		if (image_alloc(&out[k], frames[k].linear->width, frames[k].linear->height, 3, err) ||
		    display_apply_into(pic->display, frames[k].linear, &out[k], 0, 0, pic->threads, err)) {
			release_all(out, n);
			return NULL;
		}
	return out;
}

void render_luminance_caption(char *out, size_t size, const struct render_frame *f, int n)
{
	size_t used;
	int k, lo = -1, hi = -1, first = 1;

	out[0] = '\0';
	for (k = 0; k < n; k++) {
		if (!isfinite(f[k].mean_luminance))
			continue;
		if (lo < 0 || f[k].mean_luminance < f[lo].mean_luminance)
			lo = k;
		if (hi < 0 || f[k].mean_luminance > f[hi].mean_luminance)
			hi = k;
	}
	if (lo < 0)
		return;
	used = (size_t)snprintf(out, size, "mean luminance (linear):");
	if (n > 4) {
		snprintf(out + used, size - used, " %.4g (%s) to %.4g (%s)", f[lo].mean_luminance,
			 f[lo].label ? f[lo].label : "", f[hi].mean_luminance,
			 f[hi].label ? f[hi].label : "");
		return;
	}
	for (k = 0; k < n && used < size; k++) {
		int w;

		if (!isfinite(f[k].mean_luminance))
			continue;
		w = snprintf(out + used, size - used, "%s %s %.4g", first ? "" : " |",
			     f[k].label ? f[k].label : "", f[k].mean_luminance);
		used += w > 0 ? (size_t)w : 0;
		first = 0;
	}
}

/*
 * Every frame's bands displayed into the sheet on all the threads, while
 * one of them first draws the title and caption lines (outside every
 * frame: no pixel is written twice, and OpenImageIO's text drawing, the
 * slowest part of a sheet after the display, overlaps it).  The first
 * error in frame order wins, then the lines': the message does not depend
 * on scheduling.
 */
static int display_frames_into(const struct render_frame *frames, int n, const struct render_picture *pic,
			       const struct sheet_cell *cells, const struct sheet_options *so,
			       const struct sheet_layout *layout, struct image *out, struct error *err)
{
	int threads = pic->threads > 0 ? pic->threads : omp_get_max_threads();
	int k, j, *first_band = calloc((size_t)n + 1, sizeof(int)), lines_rc = 0, total;
	struct error *errs = NULL, lines_err = ERROR_INIT;

	if (!first_band)
		return error_set(err, ERR_NOMEM, "sheet: out of memory for %d frames", n);
	for (k = 0; k < n; k++)
		first_band[k + 1] = first_band[k] + display_bands(frames[k].linear->height, threads);
	total = first_band[n];
	errs = calloc((size_t)total, sizeof(*errs));
	if (!errs) {
		free(first_band);
		return error_set(err, ERR_NOMEM, "sheet: out of memory for %d frames", n);
	}
	#pragma omp parallel num_threads(threads)
	{
		#pragma omp single nowait
		lines_rc = sheet_lines(so, layout, out, &lines_err);
		#pragma omp for schedule(dynamic, 1)
		for (j = 0; j < total; j++) {
			int f = 0, x, y, h, b, nb;

			while (j >= first_band[f + 1])
				f++;
			h = frames[f].linear->height;
			b = j - first_band[f];
			nb = first_band[f + 1] - first_band[f];
			sheet_frame_origin(layout, cells, f, &x, &y);
			display_apply_rows(pic->display, frames[f].linear, out, x, y, (int)((long)h * b / nb),
					   (int)((long)h * (b + 1) / nb), &errs[j]);
		}
	}
	for (j = 0; j < total; j++)
		if (errs[j].code != ERR_OK)
			break;
	if (j < total)
		error_set(err, errs[j].code, "%s", errs[j].msg);
	else if (lines_rc)
		error_set(err, lines_err.code, "%s", lines_err.msg);
	free(errs);
	free(first_band);
	return j < total || lines_rc ? -1 : 0;
}

int render_sheet(const struct render_frame *frames, int n, const struct render_picture *pic,
		 struct image *out, struct error *err)
{
	struct sheet_cell *cells = NULL;
	struct sheet_options so;
	struct sheet_layout layout;
	struct image *sizes = NULL;
	char caption[512];
	int k, rc = -1;

	out->width = out->height = out->channels = 0;
	out->data = NULL;
	if (check_frames("sheet", frames, n, pic, err))
		return -1;
	cells = calloc((size_t)n, sizeof(*cells));
	sizes = calloc((size_t)n, sizeof(*sizes));
	if (!cells || !sizes) {
		error_set(err, ERR_NOMEM, "sheet: out of memory for %d frames", n);
		goto done;
	}
	if (pic->caption)
		snprintf(caption, sizeof(caption), "%s", pic->caption);
	else
		render_luminance_caption(caption, sizeof(caption), frames, n);
	so = (struct sheet_options){ pic->title, caption, pic->columns, 0, NULL };

	/*
	 * The layout (and its size limit) from the frame sizes, before any
	 * pixel is displayed; then each frame is displayed straight into its
	 * place on the sheet, with no frame-sized copy on the way.
	 */
	for (k = 0; k < n; k++) {
		sizes[k] = (struct image){ frames[k].linear->width, frames[k].linear->height, 3,
					   frames[k].linear->data };
		cells[k] = (struct sheet_cell){ &sizes[k], frames[k].label };
	}
	if (sheet_begin(cells, n, &so, &layout, out, err))
		goto done;
	if (display_frames_into(frames, n, pic, cells, &so, &layout, out, err))
		goto done;
	rc = sheet_labels(cells, n, &layout, out, err);
done:
	if (rc)
		image_release(out);
	free(sizes);
	free(cells);
	return rc;
}

/* The page for the frames, to path (tmp NULL: atomically) or into tmp. */
static int write_sweep(const char *tmp, const char *path, const struct render_frame *frames,
		       int n, const struct render_picture *pic, struct error *err)
{
	static const char *const value_names[1] = { "mean luminance (linear)" };
	struct sweep_html_frame *pf = NULL;
	struct sweep_html_page page;
	struct image *shown = NULL;
	double *means = NULL;
	char subtitle[400], what[4200];
	int k, rc = -1;

	snprintf(what, sizeof(what), "cannot write '%s'", path);
	if (check_frames(what, frames, n, pic, err))
		return -1;
	if (n > SWEEP_HTML_MAX_FRAMES)
		return error_set(err, ERR_INVALID, "%s: %d frames (1 to %d)", what, n,
				 SWEEP_HTML_MAX_FRAMES);
	pf = calloc((size_t)n, sizeof(*pf));
	means = calloc((size_t)n, sizeof(*means));
	if (!pf || !means) {
		error_set(err, ERR_NOMEM, "%s: out of memory", what);
		goto done;
	}
	shown = display_all(frames, n, pic, err);
	if (!shown)
		goto done;
	for (k = 0; k < n; k++) {
		means[k] = frames[k].mean_luminance;
		pf[k] = (struct sweep_html_frame){ &shown[k], frames[k].label, &means[k] };
	}
	display_describe(pic->display, subtitle, sizeof(subtitle));
	page = (struct sweep_html_page){ pic->title ? pic->title : "lightable render sweep",
					 subtitle, pf, n, value_names, 1 };
	rc = tmp ? sweep_html_write_into(tmp, path, &page, err) : sweep_html_write(path, &page, err);
done:
	if (shown)
		release_all(shown, n);
	free(means);
	free(pf);
	return rc;
}

int render_write_sweep_html(const char *path, const struct render_frame *frames, int n,
			    const struct render_picture *pic, struct error *err)
{
	return write_sweep(NULL, path, frames, n, pic, err);
}

int render_write_sweep_html_into(const char *tmp, const char *path,
				 const struct render_frame *frames, int n,
				 const struct render_picture *pic, struct error *err)
{
	return write_sweep(tmp, path, frames, n, pic, err);
}
