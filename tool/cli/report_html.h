/*
 * report_html.h - the --html report: one self-contained page per check run.
 *
 * The page loads nothing from outside (no fonts, scripts or stylesheets
 * from the network): thumbnails and heat maps are PNGs (written by
 * image_write) inlined as base64 data: URIs, the histograms are inline SVG,
 * the style sheet is inline.  Every text taken from the run (file names,
 * messages, colour space names) is HTML-escaped.
 *
 * What the histogram draws, so the check stage can fill the run to match:
 *   - the bars: check_measurements.histogram (fractions on the log2 axis
 *     HISTOGRAM_LOG2_MIN..MAX), when has_histogram;
 *   - the unlightable level m.dark_level, when has_dark, shaded to its left;
 *     a finding named "darkness" colours it by its severity (its value and
 *     threshold are fractions of texels, so they are printed, not drawn);
 *   - for a finding named "histogram.p1" ... "histogram.p99" (any name
 *     starting "histogram.p" followed by a digit), its threshold, read as a
 *     linear luminance, as a vertical line in the finding's severity colour;
 *   - the measured p1, p50, p99 as small marks on the top edge.
 * Findings with severity SEV_OFF are not shown.
 */
#ifndef LT_REPORT_HTML_H
#define LT_REPORT_HTML_H

#include "check/report.h"
#include "core/error.h"

/* Writes the page for 'run' to 'path' atomically (temp sibling + rename). */
int report_html_write(const char *path, const struct check_run *run, struct error *err);

#endif
