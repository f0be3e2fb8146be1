/*
 * sheet.h - a labelled contact sheet: N display-referred frames in a grid
 * ("sun" | "shadow"; a sweep's "azimuth 30°" frames; later the skin
 * compare's approaches and heat maps), with a title line, an optional
 * caption line and an optional colour scale bar under the grid.
 *
 * Layout (deterministic: integers from the frame sizes, the texts and
 * the options only):
 *
 *   +------------------------------------------+
 *   | title                                    |   title line, font title_px
 *   | +--------+ +--------+ +--------+         |
 *   | |label   | |label   | |label   |         |   cells of cell_w x cell_h (the largest
 *   | |        | |        | |        |         |   frame; smaller ones centred), gap_px
 *   | +--------+ +--------+ +--------+         |   apart and from the edges, row-major
 *   | caption                                  |   caption line, font label_px
 *   | low [=========bar=========] high  text   |   scale bar, font label_px
 *   +------------------------------------------+
 *
 * The sheet is as wide as the widest of the grid, the title, the caption
 * and the scale row (plus gaps); the grid is centred in it.  Labels sit in
 * each frame's top-left corner on image_draw_text()'s box.  Columns: the
 * option, else all frames in one row up to 4 (sun | shadow side by side),
 * else ceil(sqrt(N)) (12 sweep frames: 4 x 3).
 */
#ifndef LT_SHEET_H
#define LT_SHEET_H

#include "core/error.h"
#include "core/image.h"

#define SHEET_MAX_FRAMES 1024
/* 2^26 pixels (8192 x 8192): 768 MiB of float RGB, the most a sheet may take */
#define SHEET_MAX_PIXELS (1LL << 26)
/* display value of the sheet behind and between the frames: darker than display.h's frame background */
#define SHEET_BACKGROUND 0.08f

struct sheet_cell {
	const struct image *img;	/* display-referred RGB (3 channels) in [0, 1] */
	const char *label;		/* UTF-8, drawn in the frame's corner; NULL or "" = none */
};

/* A colour bar for heat maps: the ramp the frames were coloured with, and its value range. */
struct sheet_scale {
	const float *stops;		/* nstops display RGB triples, evenly spaced from low to high */
	int nstops;			/* >= 2; linear interpolation between stops */
	const char *low, *high;		/* the ends' values as text ("0", "0.05") */
	const char *text;		/* what the colour means ("|skin.sog - reference|, linear"); may be NULL */
};

struct sheet_options {
	const char *title;		/* first line (asset, rig, model); NULL = none */
	const char *caption;		/* line under the grid; NULL = none */
	int columns;			/* 0 = automatic (above) */
	int label_px;			/* label font size; 0 = cell height / 20, within 12..48 */
	const struct sheet_scale *scale;	/* NULL = no bar */
};

struct sheet_layout {
	int width, height;		/* the whole sheet */
	int columns, rows;
	int cell_w, cell_h;
	int gap_px;
	int label_px, title_px;		/* font sizes */
	int grid_x, grid_y;		/* top-left corner of cell 0 */
	int title_y, caption_y, scale_y;	/* top of each line, -1 when absent */
	int bar_x, bar_w, bar_h;	/* the scale's bar (bar_w 0 when absent) */
};

/* Computes the layout (measuring the texts); fails on bad frames or a sheet above the limits. */
int sheet_layout(const struct sheet_cell *cells, int n, const struct sheet_options *opt,
		 struct sheet_layout *out, struct error *err);
/* Top-left corner of cell i's frame area (cell_w x cell_h). */
void sheet_cell_origin(const struct sheet_layout *l, int i, int *x, int *y);

/*
 * Draws the sheet into out (a new 3-channel image, overwritten: pass a
 * fresh or released one); opt may be NULL.  The same as sheet_begin(),
 * each frame copied to sheet_frame_origin(), sheet_labels() and
 * sheet_lines().
 */
int sheet_compose(const struct sheet_cell *cells, int n, const struct sheet_options *opt,
		  struct image *out, struct error *err);

/*
 * The sheet in parts, for a caller that puts the frames in place itself
 * (render_sheet() displays each frame straight into the sheet).
 * sheet_begin() lays the sheet out (the cells need only their images'
 * sizes) and allocates out with the background everywhere but the
 * frames' rectangles, which the caller must fill.  sheet_labels() draws
 * each frame's label on the frame found in place, clipped at its edges;
 * sheet_lines() the title, caption and scale, which lie outside every
 * frame, so it may run while the frames are being filled.  On failure out
 * is left to the caller to release.
 */
int sheet_begin(const struct sheet_cell *cells, int n, const struct sheet_options *opt,
		struct sheet_layout *l, struct image *out, struct error *err);
/* Top-left corner of frame i in the sheet: its cell's, centred when smaller. */
void sheet_frame_origin(const struct sheet_layout *l, const struct sheet_cell *cells, int i, int *x,
			int *y);
int sheet_labels(const struct sheet_cell *cells, int n, const struct sheet_layout *l, struct image *out,
		 struct error *err);
int sheet_lines(const struct sheet_options *opt, const struct sheet_layout *l, struct image *out,
		struct error *err);

#endif
