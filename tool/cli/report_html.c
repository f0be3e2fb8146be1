/*
 * report_html.c - the --html report (see report_html.h for what it draws).
 *
 * Invariant: the page is self-contained and every byte of text that came
 * from the run goes through markup_put_escaped() (HTML-escaped).  Pictures are built
 * here as small float images, written as 8-bit PNG by image_write to a
 * temporary file, and streamed into the page as base64; the temporary file
 * is removed at once.  The page itself is written to a temporary sibling and
 * renamed over 'path' only when complete.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "cli/report_html.h"
#include "cli/reports.h"
#include "core/fsutil.h"
#include "io/image_io.h"

#ifndef LIGHTABLE_VERSION
#define LIGHTABLE_VERSION "unknown"
#endif

/* -- text ----------------------------------------------------------------- */

/* A number for people: three significant digits (whole numbers up to a
 * billion, not "1e+03"), a dash when not finite. */
static const char *num(char *buf, size_t size, double v)
{
	if (!isfinite(v))
		snprintf(buf, size, "&#8211;");
	else if (fabs(v) >= 1000 && fabs(v) < 1e9)
		snprintf(buf, size, "%.0f", v);
	else
		snprintf(buf, size, "%.3g", v);
	return buf;
}

/* IEC 61966-2-1 sRGB encoding: what 8-bit value a linear level is stored as. */
static int srgb8_of_linear(double v)
{
	double e;

	if (!(v > 0))
		return 0;
	e = v <= 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1.0 / 2.4) - 0.055;
	if (e > 1)
		e = 1;
	return (int)lround(e * 255.0);
}

/* The severity names ("error", "warning", "info", "off") double as CSS classes. */

static const char *severity_colour(enum severity s)
{
	switch (s) {
	case SEV_ERROR: return "#c62828";
	case SEV_WARNING: return "#d97706";
	case SEV_INFO: return "#2563eb";
	case SEV_OFF: break;
	}
	return "#64748b";
}

static enum severity worst_severity(const struct check_file *cf)
{
	enum severity worst = SEV_OFF;
	int i;

	for (i = 0; i < cf->nfindings; i++)
		if (cf->findings[i].severity > worst)
			worst = cf->findings[i].severity;
	return worst;
}

/* -- pictures ------------------------------------------------------------- */

static int put_file_base64(FILE *out, const char *path, struct error *err)
{
	/* a multiple of 3 bytes: only the last chunk can need '=' padding */
	unsigned char in[3 * 1024];
	FILE *f = fopen(path, "rb");
	size_t n;

	if (!f)
		return error_set(err, ERR_IO, "cannot read '%s': %s", path, strerror(errno));
	while ((n = fread(in, 1, sizeof(in), f)) > 0)
		markup_put_base64(out, in, n);	/* fread fills whole buffers before EOF */
	if (ferror(f)) {
		fclose(f);
		return error_set(err, ERR_IO, "cannot read '%s'", path);
	}
	fclose(f);
	return 0;
}

/* Writes img as an 8-bit PNG data: URI (the attribute value, unquoted). */
static int put_png_data_uri(FILE *out, const struct image *img, struct error *err)
{
	struct image_write_options opt = { .type = PIXEL_U8 };
	const char *dir = getenv("TMPDIR");
	char tmp[4096];
	int fd, rc;

	if (!dir || !*dir)
		dir = "/tmp";
	if (snprintf(tmp, sizeof(tmp), "%s/lightable-report-XXXXXX.png", dir) >= (int)sizeof(tmp))
		return error_set(err, ERR_INVALID, "TMPDIR '%s' is too long", dir);
	fd = mkstemps(tmp, 4);
	if (fd < 0)
		return error_set(err, ERR_IO, "cannot create a temporary file in '%s': %s",
				 dir, strerror(errno));
	close(fd);
	if (image_write(tmp, img, &opt, err)) {
		unlink(tmp);
		return -1;
	}
	fputs("data:image/png;base64,", out);
	rc = put_file_base64(out, tmp, err);
	unlink(tmp);
	return rc;
}

static float clamp01(float v)
{
	return v > 0 ? (v < 1 ? v : 1) : 0;	/* NaN goes to 0 */
}

/* Display RGB of pixel (x, y) of any channel count (1: grey; 2: grey+alpha). */
static void pixel_rgb(const struct image *img, int x, int y, float rgb[3])
{
	const float *p = image_at(img, x, y);

	if (img->channels >= 3) {
		rgb[0] = clamp01(p[0]);
		rgb[1] = clamp01(p[1]);
		rgb[2] = clamp01(p[2]);
	} else {
		rgb[0] = rgb[1] = rgb[2] = clamp01(p[0]);
	}
}

static int make_thumbnail_rgb(const struct image *src, struct image *dst, struct error *err)
{
	int x, y;

	if (image_alloc(dst, src->width, src->height, 3, err))
		return -1;
	for (y = 0; y < src->height; y++)
		for (x = 0; x < src->width; x++)
			pixel_rgb(src, x, y, image_at(dst, x, y));
	return 0;
}

/*
 * The heat map over a dimmed, grey copy of the thumbnail: flagged texels
 * from amber (weak) to red (strong), so where a check failed stands out
 * whatever colours the map has.
 */
static int make_heat_overlay(const struct image *thumb, const struct image *heat,
			     struct image *dst, struct error *err)
{
	int x, y;

	if (image_alloc(dst, heat->width, heat->height, 3, err))
		return -1;
	for (y = 0; y < heat->height; y++) {
		for (x = 0; x < heat->width; x++) {
			float *o = image_at(dst, x, y);
			float h = clamp01(*image_at(heat, x, y));
			float base = 0.15f, a;
			int c;

			if (thumb->data && thumb->width > 0 && thumb->height > 0) {
				float rgb[3];
				int tx = (int)((long long)x * thumb->width / heat->width);
				int ty = (int)((long long)y * thumb->height / heat->height);

				pixel_rgb(thumb, tx, ty, rgb);
				base = 0.2f + 0.55f * (0.2126f * rgb[0] + 0.7152f * rgb[1] + 0.0722f * rgb[2]);
			}
			a = h > 0.01f ? 0.4f + 0.35f * h : 0.0f;	/* the map stays visible under it */
			{
				float heat_rgb[3] = { 0.93f, 0.70f - 0.62f * h, 0.08f };
				for (c = 0; c < 3; c++)
					o[c] = (1 - a) * base + a * heat_rgb[c];
			}
		}
	}
	return 0;
}

static double heat_fraction(const struct image *heat)
{
	size_t i, n = (size_t)heat->width * (size_t)heat->height, hot = 0;

	for (i = 0; i < n; i++)
		if (heat->data[i * (size_t)heat->channels] > 0.01f)
			hot++;
	return n ? (double)hot / (double)n : 0;
}

static int image_present(const struct image *img)
{
	return img->data && img->width > 0 && img->height > 0 && img->channels > 0;
}

/* Boxes of the findings that say where, over a picture of the whole map. */
static void put_region_boxes(FILE *f, const struct check_file *cf)
{
	int i;

	if (cf->width <= 0 || cf->height <= 0)
		return;
	for (i = 0; i < cf->nfindings; i++) {
		const struct finding *fd = &cf->findings[i];
		int k, nboxes = fd->nregions ? fd->nregions : 1;

		if (!fd->has_region || fd->severity == SEV_OFF)
			continue;
		/* the dense regions when there are any: the overall box may span the map */
		for (k = 0; k < nboxes; k++) {
			int x0 = fd->nregions ? fd->regions[k].x0 : fd->x0, x1 = fd->nregions ? fd->regions[k].x1 : fd->x1;
			int y0 = fd->nregions ? fd->regions[k].y0 : fd->y0, y1 = fd->nregions ? fd->regions[k].y1 : fd->y1;
			double share = fd->nregions ? fd->regions[k].fraction : fd->region_fraction;

			fprintf(f, "<span class=\"box %s\" style=\"left:%.2f%%;top:%.2f%%;width:%.2f%%;height:%.2f%%\" title=\"",
				severity_name(fd->severity), 100.0 * x0 / cf->width, 100.0 * y0 / cf->height,
				100.0 * (x1 - x0 + 1) / cf->width, 100.0 * (y1 - y0 + 1) / cf->height);
			markup_put_escaped(f, fd->check);
			if (isfinite(share))
				fprintf(f, ": %.0f%% of the box's texels that matter marked", 100.0 * share);
			fputs("\"></span>", f);
		}
	}
}

static int put_pictures(FILE *f, const struct check_file *cf, struct error *err)
{
	struct image rgb = { 0 };
	int have_thumb = image_present(&cf->thumbnail);
	/* a heat map with nothing marked says nothing: leave it out */
	int have_heat = image_present(&cf->heatmap) && heat_fraction(&cf->heatmap) > 0;

	if (!have_thumb && !have_heat)
		return 0;
	fputs("<div class=\"pictures\">\n", f);
	if (have_thumb) {
		if (make_thumbnail_rgb(&cf->thumbnail, &rgb, err))
			return -1;
		fputs("<figure><div class=\"pic\"><img class=\"thumbnail\" alt=\"thumbnail of ", f);
		markup_put_escaped(f, cf->path);
		fprintf(f, "\" width=\"%d\" height=\"%d\" src=\"", rgb.width, rgb.height);
		if (put_png_data_uri(f, &rgb, err)) {
			image_release(&rgb);
			return -1;
		}
		image_release(&rgb);
		fputs("\">", f);
		put_region_boxes(f, cf);
		fputs("</div><figcaption>the map</figcaption></figure>\n", f);
	}
	if (have_heat) {
		if (make_heat_overlay(&cf->thumbnail, &cf->heatmap, &rgb, err))
			return -1;
		fputs("<figure><div class=\"pic\"><img class=\"heatmap\" alt=\"where ", f);
		markup_put_escaped(f, cf->path);
		fprintf(f, " fails\" width=\"%d\" height=\"%d\" src=\"", rgb.width, rgb.height);
		if (put_png_data_uri(f, &rgb, err)) {
			image_release(&rgb);
			return -1;
		}
		image_release(&rgb);
		fprintf(f, "\"></div><figcaption>where it fails: %.1f%% of the texels that matter are marked "
			"(they are %.1f%% of the map)</figcaption></figure>\n",
			100.0 * cf->m.flagged_fraction, 100.0 * cf->m.coverage);
	}
	fputs("</div>\n", f);
	return 0;
}

/* -- histogram (inline SVG) ----------------------------------------------- */

enum {
	SVG_W = 560, SVG_H = 230,
	PLOT_L = 78, PLOT_R = 16, PLOT_T = 34, PLOT_B = 56
};

static double hist_x(double linear)
{
	double l = linear > 0 ? log2(linear) : HISTOGRAM_LOG2_MIN;
	double pw = SVG_W - PLOT_L - PLOT_R;

	if (l < HISTOGRAM_LOG2_MIN)
		l = HISTOGRAM_LOG2_MIN;
	if (l > HISTOGRAM_LOG2_MAX)
		l = HISTOGRAM_LOG2_MAX;
	return PLOT_L + (l - HISTOGRAM_LOG2_MIN) / (HISTOGRAM_LOG2_MAX - HISTOGRAM_LOG2_MIN) * pw;
}

static int is_percentile_check(const char *check)
{
	return !strncmp(check, "histogram.p", 11) && check[11] >= '0' && check[11] <= '9';
}

/* A vertical line across the plot with a label near its top. */
static void put_vline(FILE *f, double linear, const char *colour, const char *dash,
		      int label_row, const char *label)
{
	double x = hist_x(linear);
	double right_edge = SVG_W - PLOT_R;
	int anchor_end = x > right_edge - 120;

	fprintf(f, "<line class=\"threshold\" x1=\"%.1f\" y1=\"%d\" x2=\"%.1f\" y2=\"%d\" stroke=\"%s\" stroke-width=\"2\"%s%s%s/>\n",
		x, PLOT_T, x, SVG_H - PLOT_B, colour,
		dash ? " stroke-dasharray=\"" : "", dash ? dash : "", dash ? "\"" : "");
	fprintf(f, "<text x=\"%.1f\" y=\"%d\" fill=\"%s\" text-anchor=\"%s\" class=\"lbl\">",
		anchor_end ? x - 4 : x + 4, PLOT_T + 12 + 13 * label_row, colour,
		anchor_end ? "end" : "start");
	markup_put_escaped(f, label);
	fputs("</text>\n", f);
}

static void put_histogram(FILE *f, const struct check_file *cf)
{
	const struct check_measurements *m = &cf->m;
	const struct finding *dark = NULL;
	double pw = SVG_W - PLOT_L - PLOT_R, ph = SVG_H - PLOT_T - PLOT_B;
	double peak = 0, bw = pw / HISTOGRAM_BINS;
	char label[160], a[32];
	int i, row = 0, e;

	for (i = 0; i < HISTOGRAM_BINS; i++)
		if (isfinite(m->histogram[i]) && m->histogram[i] > peak)
			peak = m->histogram[i];
	for (i = 0; i < cf->nfindings; i++)
		if (!strcmp(cf->findings[i].check, "darkness") && cf->findings[i].severity != SEV_OFF)
			dark = &cf->findings[i];

	fputs("<figure class=\"histo\"><svg class=\"histogram\" xmlns=\"http://www.w3.org/2000/svg\" ", f);
	fprintf(f, "viewBox=\"0 0 %d %d\" width=\"%d\" height=\"%d\" role=\"img\">\n", SVG_W, SVG_H, SVG_W, SVG_H);
	fputs("<title>linear luminance histogram of ", f);
	markup_put_escaped(f, cf->path);
	fputs("</title>\n", f);
	fprintf(f, "<rect x=\"%d\" y=\"%d\" width=\"%.0f\" height=\"%.0f\" class=\"plotbg\"/>\n",
		PLOT_L, PLOT_T, pw, ph);
	if (m->has_dark && m->dark_level > 0) {
		double x = hist_x(m->dark_level);
		fprintf(f, "<rect x=\"%d\" y=\"%d\" width=\"%.1f\" height=\"%.0f\" class=\"darkzone\"/>\n",
			PLOT_L, PLOT_T, x - PLOT_L, ph);
	}
	/* octave grid and the two axis rows: linear value, and its sRGB 8-bit code */
	for (e = (int)HISTOGRAM_LOG2_MIN; e <= (int)HISTOGRAM_LOG2_MAX; e += 2) {
		double v = ldexp(1.0, e), x = hist_x(v);
		const char *anchor = e == (int)HISTOGRAM_LOG2_MIN ? "start" :
				     e == (int)HISTOGRAM_LOG2_MAX ? "end" : "middle";

		if (e < 0)
			snprintf(a, sizeof(a), "1/%.0f", ldexp(1.0, -e));
		else
			snprintf(a, sizeof(a), "%.0f", v);
		fprintf(f, "<line x1=\"%.1f\" y1=\"%d\" x2=\"%.1f\" y2=\"%d\" class=\"grid\"/>\n",
			x, PLOT_T, x, SVG_H - PLOT_B + 4);
		fprintf(f, "<text x=\"%.1f\" y=\"%d\" text-anchor=\"%s\" class=\"tick\">%s</text>\n",
			x, SVG_H - PLOT_B + 17, anchor, a);
		fprintf(f, "<text x=\"%.1f\" y=\"%d\" text-anchor=\"%s\" class=\"tick srgb\">%d</text>\n",
			x, SVG_H - PLOT_B + 33, anchor, srgb8_of_linear(v));
	}
	fprintf(f, "<text x=\"%d\" y=\"%d\" text-anchor=\"end\" class=\"axis\">linear</text>\n",
		PLOT_L - 8, SVG_H - PLOT_B + 17);
	fprintf(f, "<text x=\"%d\" y=\"%d\" text-anchor=\"end\" class=\"axis\">sRGB 8-bit</text>\n",
		PLOT_L - 8, SVG_H - PLOT_B + 33);
	fprintf(f, "<text x=\"%d\" y=\"%d\" text-anchor=\"end\" class=\"axis\">%.1f%%</text>\n",
		PLOT_L - 8, PLOT_T + 10, 100.0 * peak);
	fprintf(f, "<text x=\"%d\" y=\"%d\" text-anchor=\"end\" class=\"axis\">0</text>\n",
		PLOT_L - 8, SVG_H - PLOT_B);
	fprintf(f, "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\" class=\"axis\">linear luminance (log scale)</text>\n",
		PLOT_L + (int)(pw / 2), SVG_H - 4);

	if (peak > 0) {
		fputs("<g class=\"bars\">\n", f);
		for (i = 0; i < HISTOGRAM_BINS; i++) {
			double v = isfinite(m->histogram[i]) && m->histogram[i] > 0 ? m->histogram[i] : 0;
			double h = v / peak * ph;

			if (h <= 0)
				continue;
			if (h < 1)
				h = 1;	/* a bin with any texels stays visible */
			fprintf(f, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\"/>\n",
				PLOT_L + i * bw + 0.4, PLOT_T + ph - h, bw - 0.8, h);
		}
		fputs("</g>\n", f);
	} else {
		fprintf(f, "<text x=\"%.0f\" y=\"%.0f\" text-anchor=\"middle\" class=\"axis\">no texels counted</text>\n",
			PLOT_L + pw / 2, PLOT_T + ph / 2);
	}

	if (m->has_dark && m->dark_level > 0) {
		snprintf(label, sizeof(label), "unlightable < %s", num(a, sizeof(a), m->dark_level));
		put_vline(f, m->dark_level,
			  dark && dark->severity >= SEV_WARNING ? severity_colour(dark->severity) : "#475569",
			  NULL, row++, label);
	}
	for (i = 0; i < cf->nfindings; i++) {
		const struct finding *fd = &cf->findings[i];

		if (fd->severity == SEV_OFF || !is_percentile_check(fd->check) ||
		    !(fd->threshold > 0) || fd->threshold > 1)
			continue;
		snprintf(label, sizeof(label), "%s limit %s", fd->check + 10,
			 num(a, sizeof(a), fd->threshold));
		put_vline(f, fd->threshold, severity_colour(fd->severity), "5 3", row++ % 3, label);
	}
	if (m->has_percentiles) {
		const double pv[3] = { m->p1, m->p50, m->p99 };
		const char *pn[3] = { "p1", "p50", "p99" };
		double xs[3];

		for (i = 0; i < 3; i++) {
			xs[i] = hist_x(pv[i]);
			fprintf(f, "<path d=\"M%.1f %d l-4 -7 h8 z\" class=\"pmark\"/>\n", xs[i], PLOT_T - 1);
		}
		/* marks closer than a label's width share one label: "p1-p99" */
		for (i = 0; i < 3; ) {
			int j = i;

			while (j + 1 < 3 && xs[j + 1] - xs[i] < 26)
				j++;
			fprintf(f, "<text x=\"%.1f\" y=\"%d\" text-anchor=\"middle\" class=\"tick\">%s%s%s</text>\n",
				(xs[i] + xs[j]) / 2, PLOT_T - 11, pn[i], i == j ? "" : "&#8211;", i == j ? "" : pn[j]);
			i = j + 1;
		}
	}
	fputs("</svg><figcaption>linear luminance of the texels that matter; bars: share of texels per bin (64 bins, 2^-12 to 1)", f);
	if (m->has_dark)
		fputs("; shaded: too dark to light", f);
	fputs("</figcaption></figure>\n", f);
}

/* -- numbers and findings ------------------------------------------------- */

static void put_row_start(FILE *f, const char *name)
{
	fputs("<tr><th>", f);
	fputs(name, f);
	fputs("</th><td>", f);
}

static void put_numbers(FILE *f, const struct check_file *cf)
{
	const struct check_measurements *m = &cf->m;
	char a[32], b[32], c[32], d[32], e[32];
	int k;

	fputs("<table class=\"numbers\">\n", f);
	if (cf->width > 0) {
		put_row_start(f, "size");
		fprintf(f, "%d &#215; %d, %d channel%s", cf->width, cf->height, cf->channels,
			cf->channels == 1 ? "" : "s");
		if (cf->bits > 0)
			fprintf(f, ", %d-bit", cf->bits);
		fputs("</td></tr>\n", f);
	}
	if (cf->colorspace[0]) {
		put_row_start(f, "decoded from");
		markup_put_escaped(f, cf->colorspace);
		fputs("</td></tr>\n", f);
	}
	if (m->coverage > 0) {
		put_row_start(f, "texels that matter");
		fprintf(f, "%.1f%% of the map (opaque and, with a mesh, covered by its UVs); every share below is of them",
			100.0 * m->coverage);
		fputs("</td></tr>\n", f);
	}
	if (m->has_metal) {
		put_row_start(f, "metal, left out");
		fprintf(f, "%.1f%% of the texels that matter have metalness &#8805; 0.5 (", 100.0 * m->metal_fraction);
		markup_put_escaped(f, m->metal_source);
		fputs("): not counted in the histogram, darkness and baked-AO numbers</td></tr>\n", f);
	}
	if (m->has_percentiles) {
		put_row_start(f, "linear percentiles");
		fprintf(f, "<span class=\"pct\">p1 <b>%s</b></span> <span class=\"pct\">p5 <b>%s</b></span> "
			"<span class=\"pct\">p50 <b>%s</b></span> <span class=\"pct\">p95 <b>%s</b></span> "
			"<span class=\"pct\">p99 <b>%s</b></span>",
			num(a, sizeof(a), m->p1), num(b, sizeof(b), m->p5), num(c, sizeof(c), m->p50),
			num(d, sizeof(d), m->p95), num(e, sizeof(e), m->p99));
		fprintf(f, "<div class=\"sub\">as sRGB 8-bit: p1 %d, p50 %d, p99 %d",
			srgb8_of_linear(m->p1), srgb8_of_linear(m->p50), srgb8_of_linear(m->p99));
		if (m->mean_luminance > 0)
			fprintf(f, "; mean %s", num(a, sizeof(a), m->mean_luminance));
		fputs("</div></td></tr>\n", f);
		put_row_start(f, "dynamic range");
		fprintf(f, "%s&#215; (p99 / p1)</td></tr>\n", num(a, sizeof(a), m->dynamic_range));
	}
	if (m->has_dark) {
		put_row_start(f, "too dark to light");
		fprintf(f, "%.2f%% of the texels counted are below linear %s (sRGB %d)</td></tr>\n",
			100.0 * m->dark_fraction, num(a, sizeof(a), m->dark_level),
			srgb8_of_linear(m->dark_level));
	}
	put_row_start(f, "baked-in AO k");
	if (m->has_baked_ao) {
		fprintf(f, "<b>%s</b> (95%% interval %s to %s), r = %s",
			num(a, sizeof(a), m->baked_ao_k), num(b, sizeof(b), m->baked_ao_k_low),
			num(c, sizeof(c), m->baked_ao_k_high), num(d, sizeof(d), m->baked_ao_r));
		if (m->baked_ao_source[0]) {
			fputs(", against ", f);
			markup_put_escaped(f, m->baked_ao_source);
		}
		fputs("<div class=\"sub\">diffuse &#8776; albedo &#215; AO<sup>k</sup>: 0 clean, 1 AO multiplied in</div>", f);
	} else {
		fputs("<span class=\"na\">not measured", f);
		if (m->baked_ao_why[0]) {
			fputs(": ", f);
			markup_put_escaped(f, m->baked_ao_why);
		}
		fputs("</span>", f);
	}
	fputs("</td></tr>\n", f);
	if (m->has_pairing_layout) {
		put_row_start(f, "AO layout");
		fprintf(f, "Spearman rank correlation <b>%s</b> with a quick bake of the mesh, over %zu texel%s "
			"(1: the AO map orders texels as the mesh's own AO does; 0: another layout)</td></tr>\n",
			num(a, sizeof(a), m->pairing_layout_r), m->pairing_layout_texels,
			m->pairing_layout_texels == 1 ? "" : "s");
	}
	if (m->has_pairing_coverage) {
		put_row_start(f, "AO coverage");
		fprintf(f, "the AO map's content and this map's overlap on <b>%.1f%%</b> of their union "
			"(intersection over union)</td></tr>\n", 100.0 * m->pairing_coverage_iou);
	}
	if (m->has_effective_resolution) {
		put_row_start(f, "effective resolution");
		fprintf(f, "<b>%.0f%%</b> of nominal", 100.0 * m->effective_resolution);
		if (cf->width > 0 && m->effective_resolution_axis[0] && m->effective_resolution_axis[1])
			fprintf(f, " (detail of a %.0f &#215; %.0f map)",
				m->effective_resolution_uv[0] * cf->width,
				m->effective_resolution_uv[1] * cf->height);
		fputs("<div class=\"sub\">", f);
		for (k = 0; k < 2; k++) {
			fprintf(f, "%salong %c ", k ? ", " : "", k ? 'v' : 'u');
			if (m->effective_resolution_axis[k])
				fprintf(f, "%.0f%%", 100.0 * m->effective_resolution_uv[k]);
			else
				fputs("<span class=\"na\">not measured</span>", f);
		}
		fputs("</div></td></tr>\n", f);
	}
	if (m->has_normal_map) {
		put_row_start(f, "normal decode");
		fprintf(f, "mean length %s; %.2f%% of texels off unit length; %.2f%% with negative blue</td></tr>\n",
			num(a, sizeof(a), m->normal_mean_length), 100.0 * m->normal_off_length_fraction,
			100.0 * m->normal_negative_blue_fraction);
	}
	if (m->has_cast) {
		put_row_start(f, "under the rig");
		fprintf(f, "albedo %s, AO %s; direct (sun) %s, ambient (shadow) %s</td></tr>\n",
			num(a, sizeof(a), m->cast_albedo), num(b, sizeof(b), m->cast_ao),
			num(c, sizeof(c), m->cast_direct), num(d, sizeof(d), m->cast_ambient));
	}
	if (m->has_layout) {
		put_row_start(f, "UV layout");
		fprintf(f, "fits these UVs <b>%s</b> (fit %s", layout_reading_name(m->layout_best),
			num(a, sizeof(a), m->layout_fit[m->layout_best]));
		if (m->layout_best)
			fprintf(f, " vs %s as given", num(b, sizeof(b), m->layout_fit[0]));
		fputs(")<div class=\"sub\">0: no better than chance (the map turned by 90&#176;); measured: "
		      "islands against background, borders, seams, and a quick AO bake for AO maps</div></td></tr>\n", f);
	}
	if (m->has_normal_detail) {
		put_row_start(f, "normal detail strength");
		fprintf(f, "%s (RMS slope of the finest octave)</td></tr>\n",
			num(a, sizeof(a), m->normal_detail_strength));
	}
	fputs("</table>\n", f);
}

static void put_findings(FILE *f, const struct check_file *cf)
{
	char a[32], b[32];
	int i, shown = 0;

	for (i = 0; i < cf->nfindings; i++)
		if (cf->findings[i].severity != SEV_OFF)
			shown++;
	if (!shown) {
		fputs("<p class=\"clean\">no findings: every rule that applies passed</p>\n", f);
		return;
	}
	fputs("<table class=\"findings\">\n<thead><tr><th>severity</th><th>check</th><th>message</th>"
	      "<th class=\"n\">value</th><th class=\"n\">limit</th><th>where</th></tr></thead>\n<tbody>\n", f);
	for (i = 0; i < cf->nfindings; i++) {
		const struct finding *fd = &cf->findings[i];

		if (fd->severity == SEV_OFF)
			continue;
		fprintf(f, "<tr class=\"finding %s\"><td><span class=\"pill %s\">%s</span></td><td class=\"check\">",
			severity_name(fd->severity), severity_name(fd->severity), severity_name(fd->severity));
		markup_put_escaped(f, fd->check);
		fputs("</td><td>", f);
		markup_put_escaped(f, fd->message);
		if (fd->rule[0]) {
			fputs("<div class=\"sub\">", f);
			markup_put_escaped(f, fd->rule);
			fputs("</div>", f);
		}
		fprintf(f, "</td><td class=\"n\">%s</td><td class=\"n\">%s",
			num(a, sizeof(a), fd->value), num(b, sizeof(b), fd->threshold));
		fputs("</td><td class=\"where\">", f);
		if (fd->has_region) {
			int k;

			fprintf(f, "x %d&#8211;%d, y %d&#8211;%d", fd->x0, fd->x1, fd->y0, fd->y1);
			if (fd->region_texels && isfinite(fd->region_fraction))
				fprintf(f, "<br>%.0f%% of the box marked", 100.0 * fd->region_fraction);
			for (k = 0; k < fd->nregions; k++)
				fprintf(f, "<br>dense: x %d&#8211;%d, y %d&#8211;%d (%.0f%% marked)", fd->regions[k].x0,
					fd->regions[k].x1, fd->regions[k].y0, fd->regions[k].y1,
					100.0 * fd->regions[k].fraction);
			if (fd->nregions)
				fprintf(f, "<br>the dense boxes hold %.0f%% of the marked texels", 100.0 * fd->regions_share);
		}
		fputs("</td></tr>\n", f);
	}
	fputs("</tbody></table>\n", f);
}

static void put_status_badge(FILE *f, const struct check_file *cf)
{
	enum severity worst = worst_severity(cf);
	int k, not_measured = 0;

	for (k = 0; k < cf->nfindings; k++)
		not_measured += cf->findings[k].not_measured;
	if (cf->tool_error)
		fputs("<span class=\"pill tool\">could not be checked</span>", f);
	else if (worst == SEV_ERROR)
		fputs("<span class=\"pill error\">fails</span>", f);
	else if (cf->unchecked)
		fputs("<span class=\"pill skip\">not checked</span>", f);
	else if (worst == SEV_WARNING)
		fputs("<span class=\"pill warning\">warnings</span>", f);
	else if (not_measured)	/* never a bare "passes" for a map a check could not judge */
		fprintf(f, "<span class=\"pill ok\">passes, %d not measured</span>", not_measured);
	else
		fputs("<span class=\"pill ok\">passes</span>", f);
}

static int put_file(FILE *f, const struct check_file *cf, int index, struct error *err)
{
	fprintf(f, "<section class=\"file\" id=\"file-%d\">\n<h2>", index + 1);
	put_status_badge(f, cf);
	fputs(" <span class=\"path\">", f);
	markup_put_escaped(f, cf->path);
	fputs("</span></h2>\n<p class=\"meta\">", f);
	if (cf->role[0]) {
		fputs("role <b>", f);
		markup_put_escaped(f, cf->role);
		fputs("</b>", f);
	}
	if (cf->material_role[0]) {
		fputs(cf->role[0] ? " on <b>" : "on <b>", f);
		markup_put_escaped(f, cf->material_role);
		fputs("</b>", f);
	}
	if (cf->asset[0]) {
		fputs(cf->role[0] ? " &#183; asset " : "asset ", f);
		markup_put_escaped(f, cf->asset);
		if (cf->material[0]) {
			fputs(", material ", f);
			markup_put_escaped(f, cf->material);
		}
	}
	fputs("</p>\n", f);
	if (cf->tool_error) {
		fprintf(f, "<p class=\"toolerror\">could not be checked (exit status %d): ", cf->tool_error);
		markup_put_escaped(f, cf->error[0] ? cf->error : "unknown error");
		fputs("</p>\n</section>\n", f);
		return 0;
	}
	fputs("<div class=\"body\">\n", f);
	if (put_pictures(f, cf, err))
		return -1;
	fputs("<div class=\"data\">\n", f);
	if (cf->m.has_histogram)
		put_histogram(f, cf);
	put_numbers(f, cf);
	fputs("</div>\n</div>\n", f);
	put_findings(f, cf);
	fputs("</section>\n", f);
	return 0;
}

/* -- the page ------------------------------------------------------------- */

static const char style_sheet[] =
	":root{--ink:#1e293b;--muted:#64748b;--line:#e2e8f0;--bg:#f1f5f9;--card:#fff;"
	"--err:#c62828;--warn:#d97706;--info:#2563eb;--ok:#15803d}\n"
	"*{box-sizing:border-box}\n"
	"body{margin:0;background:var(--bg);color:var(--ink);"
	"font:14px/1.45 system-ui,-apple-system,'Segoe UI',Roboto,'DejaVu Sans',sans-serif}\n"
	"header{background:#0f172a;color:#e2e8f0;padding:22px 32px 18px}\n"
	"header h1{margin:0 0 6px;font-size:22px;font-weight:600;color:#fff}\n"
	"header .verdict{font-size:16px;font-weight:600;margin:4px 0 10px}\n"
	"header .verdict.error{color:#fca5a5}header .verdict.warning{color:#fcd34d}"
	"header .verdict.ok{color:#86efac}header .verdict.tool{color:#f0abfc}\n"
	"header dl{display:grid;grid-template-columns:max-content 1fr;gap:2px 14px;margin:0;font-size:13px}\n"
	"header dt{color:#94a3b8}header dd{margin:0;word-break:break-all}\n"
	"main{padding:20px 32px 40px;max-width:1240px}\n"
	"h2{font-size:17px;margin:0 0 4px;font-weight:600;word-break:break-all}\n"
	"h3{font-size:15px;margin:0 0 10px}\n"
	".card,.file{background:var(--card);border:1px solid var(--line);border-radius:8px;"
	"padding:16px 20px;margin:0 0 18px;box-shadow:0 1px 2px rgba(15,23,42,.05)}\n"
	"table{border-collapse:collapse}\n"
	".summary,.cast,.findings{width:100%}\n"
	".summary td,.summary th,.cast td,.cast th,.findings td,.findings th{text-align:left;"
	"padding:6px 10px;border-bottom:1px solid var(--line);vertical-align:top}\n"
	"thead th{font-size:12px;text-transform:uppercase;letter-spacing:.04em;color:var(--muted);font-weight:600}\n"
	"td.n,th.n{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}\n"
	"a{color:inherit}\n"
	".pill{display:inline-block;border-radius:999px;padding:1px 9px;font-size:12px;font-weight:600;"
	"color:#fff;vertical-align:2px;white-space:nowrap}\n"
	".pill.error{background:var(--err)}.pill.warning{background:var(--warn)}.pill.info{background:var(--info)}"
	".pill.ok{background:var(--ok)}.pill.tool{background:#7e22ce}.pill.off{background:var(--muted)}"
	".pill.skip{background:#475569}\n"
	".meta{color:var(--muted);margin:0 0 12px}\n"
	".body{display:flex;flex-wrap:wrap;gap:20px;align-items:flex-start;margin-bottom:8px}\n"
	".pictures{display:flex;gap:14px;flex-wrap:wrap}\n"
	"figure{margin:0}\n"
	"figcaption{font-size:12px;color:var(--muted);margin-top:4px;max-width:560px}\n"
	".pic{position:relative;line-height:0;border:1px solid var(--line);"
	"background:repeating-conic-gradient(#e2e8f0 0 25%,#fff 0 50%) 0 0/16px 16px}\n"
	".pic img{max-width:256px;height:auto;image-rendering:auto}\n"
	".box{position:absolute;border:2px solid;border-radius:2px}\n"
	".box.error{border-color:var(--err)}.box.warning{border-color:var(--warn)}.box.info{border-color:var(--info)}\n"
	".data{flex:1;min-width:420px}\n"
	".histogram{display:block;max-width:100%;height:auto}\n"
	".histogram .plotbg{fill:#f8fafc;stroke:#cbd5e1}\n"
	".histogram .darkzone{fill:rgba(198,40,40,.09)}\n"
	".histogram .grid{stroke:#e2e8f0}\n"
	".histogram .bars rect{fill:#475569}\n"
	".histogram .pmark{fill:#0f172a}\n"
	".histogram text{font-family:inherit}\n"
	".histogram .tick{font-size:11px;fill:#475569}.histogram .tick.srgb{fill:#94a3b8}\n"
	".histogram .axis{font-size:11px;fill:#64748b}\n"
	".histogram .lbl{font-size:11px;font-weight:600}\n"
	".numbers{margin-top:10px;font-size:13px}\n"
	".numbers th{text-align:left;color:var(--muted);font-weight:500;padding:3px 14px 3px 0;"
	"vertical-align:top;white-space:nowrap}\n"
	".numbers td{padding:3px 0;font-variant-numeric:tabular-nums}\n"
	".pct{margin-right:10px;white-space:nowrap}\n"
	".sub{color:var(--muted);font-size:12px}\n"
	".na{color:var(--muted);font-style:italic}\n"
	".findings{margin-top:12px;font-size:13px}\n"
	".findings td.check{font-family:ui-monospace,'DejaVu Sans Mono',monospace;white-space:nowrap}\n"
	".findings td.where{white-space:nowrap;color:var(--muted);font-size:12px}\n"
	"tr.finding.error td{background:#fef2f2}tr.finding.warning td{background:#fffbeb}\n"
	".clean{color:var(--ok);font-weight:600;margin:8px 0 0}\n"
	".toolerror{background:#faf5ff;border-left:4px solid #7e22ce;padding:8px 12px;margin:0}\n"
	".cast tr.error td{background:#fef2f2}.cast tr.warning td{background:#fffbeb}\n"
	"footer{color:var(--muted);font-size:12px;padding:0 32px 24px}\n";

static void put_header(FILE *f, const struct check_run *run)
{
	const char *cls, *verdict;

	if (run->tool_errors > 0) {
		cls = "tool";
		verdict = "some files could not be checked";
	} else if (run->not_checked > 0 && run->not_checked == run->nfiles) {
		cls = "error";
		verdict = "nothing was checked";
	} else if (run->errors > 0) {
		cls = "error";
		verdict = "rules broken";
	} else if (run->warnings > 0) {
		cls = "warning";
		verdict = "passes, with warnings";
	} else if (run->not_measured > 0) {
		cls = "ok";	/* not measured is not a finding against the map, but the page must not say all is well */
		verdict = "all files pass what could be measured";
	} else {
		cls = "ok";
		verdict = "all files pass";
	}
	fprintf(f, "<header>\n<h1>lightable check</h1>\n<p class=\"verdict %s\">%s: "
		"%d file%s, %d error%s, %d warning%s",
		cls, verdict, run->nfiles, run->nfiles == 1 ? "" : "s",
		run->errors, run->errors == 1 ? "" : "s",
		run->warnings, run->warnings == 1 ? "" : "s");
	if (run->not_checked > 0)
		fprintf(f, ", %d not checked", run->not_checked);
	if (run->not_measured > 0)
		fprintf(f, ", %d not measured", run->not_measured);
	if (run->tool_errors > 0)
		fprintf(f, ", %d could not be checked", run->tool_errors);
	fputs("</p>\n<dl><dt>rules</dt><dd>", f);
	markup_put_escaped(f, run->rules_source[0] ? run->rules_source : "(none)");
	fputs("</dd><dt>colour config</dt><dd>", f);
	markup_put_escaped(f, run->color_config[0] ? run->color_config : "(none)");
	if (run->rig[0]) {
		fputs("</dd><dt>light rig</dt><dd>", f);
		markup_put_escaped(f, run->rig);
	}
	fputs("</dd></dl>\n</header>\n", f);
}

static void put_summary(FILE *f, const struct check_run *run)
{
	int i, j;

	fputs("<section class=\"card\"><h3>files</h3>\n<table class=\"summary\">\n"
	      "<thead><tr><th>status</th><th>file</th><th>role</th><th class=\"n\">errors</th>"
	      "<th class=\"n\">warnings</th></tr></thead>\n<tbody>\n", f);
	for (i = 0; i < run->nfiles; i++) {
		const struct check_file *cf = &run->files[i];
		int ne = 0, nw = 0;

		for (j = 0; j < cf->nfindings; j++) {
			ne += cf->findings[j].severity == SEV_ERROR;
			nw += cf->findings[j].severity == SEV_WARNING;
		}
		fputs("<tr><td>", f);
		put_status_badge(f, cf);
		fprintf(f, "</td><td><a href=\"#file-%d\">", i + 1);
		markup_put_escaped(f, cf->path);
		fputs("</a></td><td>", f);
		markup_put_escaped(f, cf->role);
		fprintf(f, "</td><td class=\"n\">%d</td><td class=\"n\">%d</td></tr>\n", ne, nw);
	}
	fputs("</tbody></table></section>\n", f);
}

static void put_cast(FILE *f, const struct check_run *run)
{
	char a[32], b[32], c[32], d[32], e[32], g[32];
	int i;

	fputs("<section class=\"card\"><h3>cast under the standard rig</h3>\n<table class=\"cast\">\n"
	      "<thead><tr><th>asset</th><th class=\"n\">mean albedo</th><th class=\"n\">mean AO</th>"
	      "<th class=\"n\">direct (sun)</th><th class=\"n\">ambient (shadow)</th>"
	      "<th class=\"n\">direct / median</th><th class=\"n\">ambient / median</th><th>verdict</th>"
	      "</tr></thead>\n<tbody>\n", f);
	for (i = 0; i < run->ncast; i++) {
		const struct cast_row *r = &run->cast[i];

		fprintf(f, "<tr class=\"%s\"><td>", severity_name(r->severity));
		markup_put_escaped(f, r->asset);
		fprintf(f, "</td><td class=\"n\">%s</td><td class=\"n\">%s</td><td class=\"n\">%s</td>"
			"<td class=\"n\">%s</td><td class=\"n\">%s</td><td class=\"n\">%s</td><td>",
			num(a, sizeof(a), r->mean_albedo), num(b, sizeof(b), r->mean_ao),
			num(c, sizeof(c), r->direct), num(d, sizeof(d), r->ambient),
			num(e, sizeof(e), r->direct_ratio), num(g, sizeof(g), r->ambient_ratio));
		if (r->severity != SEV_OFF && r->verdict[0])
			fprintf(f, "<span class=\"pill %s\">%s</span> ", severity_name(r->severity),
				severity_name(r->severity));
		markup_put_escaped(f, r->verdict[0] ? r->verdict : "consistent with the cast");
		fputs("</td></tr>\n", f);
	}
	fputs("</tbody></table>", f);
	if (run->cast_note[0]) {
		fputs("<p class=\"sub\">", f);
		markup_put_escaped(f, run->cast_note);
		fputs("</p>", f);
	}
	fputs("</section>\n", f);
}

static int put_page(FILE *f, const struct check_run *run, struct error *err)
{
	int i;

	fprintf(f, "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
		"<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
		"<meta name=\"generator\" content=\"lightable %s\">\n"
		"<title>lightable check: %d file%s, %d error%s, %d warning%s</title>\n<style>\n",
		LIGHTABLE_VERSION, run->nfiles, run->nfiles == 1 ? "" : "s",
		run->errors, run->errors == 1 ? "" : "s", run->warnings, run->warnings == 1 ? "" : "s");
	fputs(style_sheet, f);
	fputs("</style>\n</head>\n<body>\n", f);
	put_header(f, run);
	fputs("<main>\n", f);
	put_summary(f, run);
	if (run->ncast > 0 || run->cast_note[0])
		put_cast(f, run);
	for (i = 0; i < run->nfiles; i++)
		if (put_file(f, &run->files[i], i, err))
			return -1;
	fprintf(f, "</main>\n<footer>written by lightable %s &#183; 'lightable help check' explains each check</footer>\n"
		"</body>\n</html>\n", LIGHTABLE_VERSION);
	return 0;
}

int report_html_write(const char *path, const struct check_run *run, struct error *err)
{
	char tmp[4096];
	FILE *f = fs_open_atomic(path, tmp, sizeof(tmp), err);

	if (!f)
		return -1;
	if (put_page(f, run, err)) {
		fs_abandon(f, tmp);
		return -1;
	}
	return fs_commit_file(f, tmp, path, err);
}
