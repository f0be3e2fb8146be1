/*
 * sheet.c - the contact sheet's layout and drawing (see sheet.h).
 *
 * Invariant: sheet_compose() draws exactly what sheet_layout() computed;
 * nothing else decides a position, so tests (and the skin compare, which
 * adds heat maps) can rely on the layout's numbers.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "io/image_io.h"
#include "render/sheet.h"

static const float sheet_ink[3] = { 1.0f, 1.0f, 1.0f };
/* caption and scale text a step quieter than the title and labels */
static const float sheet_ink_quiet[3] = { 0.8f, 0.8f, 0.8f };

static int imax(int a, int b)
{
	return a > b ? a : b;
}

static int imin(int a, int b)
{
	return a < b ? a : b;
}

static int has_text(const char *s)
{
	return s && *s;
}

/* Width and height of a text's label box, 0 x 0 for no text. */
static int measure(const char *text, int size_px, int *w, int *h, struct error *err)
{
	*w = *h = 0;
	if (!has_text(text))
		return 0;
	return image_text_size(text, size_px, w, h, err);
}

static int check_cells(const struct sheet_cell *cells, int n, struct error *err)
{
	int i;

	if (!cells || n < 1 || n > SHEET_MAX_FRAMES)
		return error_set(err, ERR_INVALID, "sheet: %d frames (1 to %d)", n, SHEET_MAX_FRAMES);
	for (i = 0; i < n; i++) {
		const struct image *img = cells[i].img;

		if (!img || !img->data || img->width <= 0 || img->height <= 0 || img->channels != 3)
			return error_set(err, ERR_INVALID,
					 "sheet: frame %d ('%s') is not a display RGB image", i + 1,
					 has_text(cells[i].label) ? cells[i].label : "");
	}
	return 0;
}

/* Scale row: low label, bar, high label, then the text; widths of its parts. */
struct scale_row {
	int low_w, high_w, text_w, h;
};

static int measure_scale(const struct sheet_scale *sc, int label_px, struct scale_row *r,
			 struct error *err)
{
	int h1, h2, h3;

	if (!sc->stops || sc->nstops < 2)
		return error_set(err, ERR_INVALID, "sheet: a colour scale needs 2 or more stops, not %d",
				 sc->nstops);
	if (measure(has_text(sc->low) ? sc->low : "", label_px, &r->low_w, &h1, err) ||
	    measure(has_text(sc->high) ? sc->high : "", label_px, &r->high_w, &h2, err) ||
	    measure(sc->text, label_px, &r->text_w, &h3, err))
		return -1;
	/* the bar is a label box high, so the row is one even band */
	if (image_text_size("0", label_px, &h2, &r->h, err))
		return -1;
	return 0;
}

int sheet_layout(const struct sheet_cell *cells, int n, const struct sheet_options *opt,
		 struct sheet_layout *l, struct error *err)
{
	static const struct sheet_options none = { 0 };
	const struct sheet_options *o = opt ? opt : &none;
	int title_w, title_h, cap_w, cap_h, grid_w, grid_h, content_w, i, y;
	struct scale_row sr = { 0, 0, 0, 0 };
	long long width, height;

	memset(l, 0, sizeof(*l));
	if (check_cells(cells, n, err))
		return -1;
	for (i = 0; i < n; i++) {
		l->cell_w = imax(l->cell_w, cells[i].img->width);
		l->cell_h = imax(l->cell_h, cells[i].img->height);
	}
	if (o->columns < 0)
		return error_set(err, ERR_INVALID, "sheet: %d columns", o->columns);
	if (o->columns > 0)
		l->columns = imin(o->columns, n);
	else if (n <= 4)
		l->columns = n;
	else
		l->columns = (int)ceil(sqrt((double)n));
	l->rows = (n + l->columns - 1) / l->columns;
	/* a label about 1/20 of the frame: readable at 256 px (12 px), not shouting at 2K (48 px) */
	l->label_px = o->label_px > 0 ? o->label_px : imin(imax(l->cell_h / 20, 12), 48);
	l->title_px = l->label_px * 5 / 4;
	l->gap_px = imax(4, l->label_px / 2);

	if (measure(o->title, l->title_px, &title_w, &title_h, err) ||
	    measure(o->caption, l->label_px, &cap_w, &cap_h, err))
		return -1;
	if (o->scale && measure_scale(o->scale, l->label_px, &sr, err))
		return -1;

	grid_w = l->columns * l->cell_w + (l->columns - 1) * l->gap_px;
	grid_h = l->rows * l->cell_h + (l->rows - 1) * l->gap_px;
	content_w = imax(grid_w, imax(title_w, cap_w));
	if (o->scale) {
		/* a third of the grid, at least 64 px to read, at most 512 px */
		l->bar_w = imin(imax(grid_w / 3, 64), 512);
		l->bar_h = sr.h;
		content_w = imax(content_w, sr.low_w + l->gap_px + l->bar_w + l->gap_px + sr.high_w +
					    (sr.text_w ? l->gap_px + sr.text_w : 0));
	}

	y = l->gap_px;
	l->title_y = l->caption_y = l->scale_y = -1;
	if (title_h) {
		l->title_y = y;
		y += title_h + l->gap_px;
	}
	l->grid_y = y;
	y += grid_h + l->gap_px;
	if (cap_h) {
		l->caption_y = y;
		y += cap_h + l->gap_px;
	}
	if (o->scale) {
		l->scale_y = y;
		y += sr.h + l->gap_px;
	}
	width = (long long)content_w + 2LL * l->gap_px;
	height = y;
	if (width * height > SHEET_MAX_PIXELS)
		return error_set(err, ERR_LIMIT,
				 "sheet: %d frames of %dx%d make a %lldx%lld sheet, above the limit of %lld pixels",
				 n, l->cell_w, l->cell_h, width, height, SHEET_MAX_PIXELS);
	l->width = (int)width;
	l->height = (int)height;
	l->grid_x = (l->width - grid_w) / 2;
	if (o->scale)
		l->bar_x = l->grid_x + sr.low_w + l->gap_px;
	return 0;
}

void sheet_cell_origin(const struct sheet_layout *l, int i, int *x, int *y)
{
	*x = l->grid_x + (i % l->columns) * (l->cell_w + l->gap_px);
	*y = l->grid_y + (i / l->columns) * (l->cell_h + l->gap_px);
}

/*
 * Text lines start at the grid's left edge when they fit from there, else
 * at the gap (a title wider than the grid made the sheet wider).
 */
static int line_x(const struct sheet_layout *l, int line_w)
{
	return l->grid_x + line_w <= l->width - l->gap_px ? l->grid_x : l->gap_px;
}

static void blit(struct image *dst, const struct image *src, int x0, int y0)
{
	int y;

	for (y = 0; y < src->height; y++)
		memcpy(image_at(dst, x0, y0 + y), image_at(src, 0, y),
		       sizeof(float) * 3 * (size_t)src->width);
}

/* The bar: stops spread evenly over its width, linear between them, sampled at pixel centres. */
static void draw_bar(struct image *out, const struct sheet_layout *l, const struct sheet_scale *sc,
		     int x0)
{
	int x, y, c;

	for (x = 0; x < l->bar_w; x++) {
		double t = ((double)x + 0.5) / (double)l->bar_w * (double)(sc->nstops - 1);
		int k = (int)t < sc->nstops - 1 ? (int)t : sc->nstops - 2;
		double f = t - k;
		float rgb[3];

		for (c = 0; c < 3; c++)
			rgb[c] = (float)((1.0 - f) * sc->stops[3 * k + c] + f * sc->stops[3 * (k + 1) + c]);
		for (y = 0; y < l->bar_h; y++)
			memcpy(image_at(out, x0 + x, l->scale_y + y), rgb, sizeof(rgb));
	}
}

static int draw_scale(struct image *out, const struct sheet_layout *l,
		      const struct sheet_scale *sc, struct error *err)
{
	struct scale_row sr;
	int x, w;

	if (measure_scale(sc, l->label_px, &sr, err))
		return -1;
	w = sr.low_w + l->gap_px + l->bar_w + l->gap_px + sr.high_w +
	    (sr.text_w ? l->gap_px + sr.text_w : 0);
	x = line_x(l, w);
	if (image_draw_text(out, x, l->scale_y, has_text(sc->low) ? sc->low : "", l->label_px,
			    sheet_ink_quiet, err))
		return -1;
	x += sr.low_w + l->gap_px;
	draw_bar(out, l, sc, x);
	x += l->bar_w + l->gap_px;
	if (image_draw_text(out, x, l->scale_y, has_text(sc->high) ? sc->high : "", l->label_px,
			    sheet_ink_quiet, err))
		return -1;
	x += sr.high_w + l->gap_px;
	if (has_text(sc->text) &&
	    image_draw_text(out, x, l->scale_y, sc->text, l->label_px, sheet_ink_quiet, err))
		return -1;
	return 0;
}

static int draw_line(struct image *out, const struct sheet_layout *l, int y, const char *text,
		     int size_px, const float ink[3], struct error *err)
{
	int w, h;

	if (y < 0 || !has_text(text))
		return 0;
	if (image_text_size(text, size_px, &w, &h, err))
		return -1;
	return image_draw_text(out, line_x(l, w), y, text, size_px, ink, err);
}

int sheet_begin(const struct sheet_cell *cells, int n, const struct sheet_options *opt,
		struct sheet_layout *l, struct image *out, struct error *err)
{
	int x, y, k, fx, fy, i;

	out->width = out->height = out->channels = 0;
	out->data = NULL;
	if (sheet_layout(cells, n, opt, l, err) || image_alloc(out, l->width, l->height, 3, err))
		return -1;
	/*
	 * The background everywhere but the frames, which their owner fills
	 * next: each sheet pixel is written once.  A row meets the frames of
	 * one grid row at most, left to right in cell order.
	 */
	for (y = 0; y < l->height; y++) {
		float *row = image_at(out, 0, y);

		for (x = 0, k = 0; k <= n; k++) {
			int end = l->width;

			fx = l->width;
			if (k < n) {
				sheet_frame_origin(l, cells, k, &fx, &fy);
				if (y < fy || y >= fy + cells[k].img->height)
					continue;
				end = fx;
			}
			for (i = 3 * x; i < 3 * end; i++)
				row[i] = SHEET_BACKGROUND;
			if (k < n)
				x = fx + cells[k].img->width;
		}
	}
	return 0;
}

void sheet_frame_origin(const struct sheet_layout *l, const struct sheet_cell *cells, int i, int *x,
			int *y)
{
	sheet_cell_origin(l, i, x, y);
	*x += (l->cell_w - cells[i].img->width) / 2;
	*y += (l->cell_h - cells[i].img->height) / 2;
}

/*
 * The label of the frame at (fx, fy), fw x fh, in its top-left corner,
 * clipped at the frame's edges: drawn on a copy of the part of the frame
 * it can touch (its box and a label size around it, which holds every
 * glyph), not of the whole frame; a shift by whole pixels moves the
 * text's pixels unchanged.
 */
static int draw_label(struct image *out, const struct sheet_layout *l, int fx, int fy, int fw, int fh,
		      const char *label, struct error *err)
{
	struct image part = { 0, 0, 0, NULL };
	int inset = imax(2, l->gap_px / 2), m = l->label_px, w, h, x0, y0, x1, y1, y, rc;

	if (image_text_size(label, l->label_px, &w, &h, err))
		return -1;
	x0 = imax(0, inset - m);
	y0 = imax(0, inset - m);
	x1 = imin(fw, inset + w + m);
	y1 = imin(fh, inset + h + m);
	if (x1 <= x0 || y1 <= y0)
		return 0;
	if (image_alloc(&part, x1 - x0, y1 - y0, 3, err))
		return -1;
	for (y = y0; y < y1; y++)
		memcpy(image_at(&part, 0, y - y0), image_at(out, fx + x0, fy + y), sizeof(float) * 3 * (size_t)part.width);
	rc = image_draw_text(&part, inset - x0, inset - y0, label, l->label_px, sheet_ink, err);
	if (!rc)
		for (y = y0; y < y1; y++)
			memcpy(image_at(out, fx + x0, fy + y), image_at(&part, 0, y - y0),
			       sizeof(float) * 3 * (size_t)part.width);
	image_release(&part);
	return rc;
}

int sheet_labels(const struct sheet_cell *cells, int n, const struct sheet_layout *l, struct image *out,
		 struct error *err)
{
	int k, x, y;

	for (k = 0; k < n; k++) {
		if (!has_text(cells[k].label))
			continue;
		sheet_frame_origin(l, cells, k, &x, &y);
		if (draw_label(out, l, x, y, cells[k].img->width, cells[k].img->height, cells[k].label, err))
			return -1;
	}
	return 0;
}

int sheet_lines(const struct sheet_options *opt, const struct sheet_layout *l, struct image *out,
		struct error *err)
{
	static const struct sheet_options none = { 0 };
	const struct sheet_options *o = opt ? opt : &none;

	if (draw_line(out, l, l->title_y, o->title, l->title_px, sheet_ink, err) ||
	    draw_line(out, l, l->caption_y, o->caption, l->label_px, sheet_ink_quiet, err) ||
	    (o->scale && draw_scale(out, l, o->scale, err)))
		return -1;
	return 0;
}

int sheet_compose(const struct sheet_cell *cells, int n, const struct sheet_options *opt,
		  struct image *out, struct error *err)
{
	struct sheet_layout l;
	int k, x, y;

	if (sheet_begin(cells, n, opt, &l, out, err))
		return -1;
	for (k = 0; k < n; k++) {
		sheet_frame_origin(&l, cells, k, &x, &y);
		blit(out, cells[k].img, x, y);
	}
	if (sheet_labels(cells, n, &l, out, err) || sheet_lines(opt, &l, out, err)) {
		image_release(out);
		return -1;
	}
	return 0;
}
