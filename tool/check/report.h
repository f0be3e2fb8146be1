/*
 * report.h - what a check run produces, independent of how it is shown.
 *
 * The check stage fills a struct check_run; the report writers in tool/cli
 * (text, json, junit, html) only read it.  A file the tool could not check
 * (unreadable, malformed, refused by a limit) carries tool_error and is
 * still listed, so the other files are checked and reported.  A check that
 * ran but could not measure the map says so with a "not measured" finding
 * (check_file_add_not_measured), marked by its 'not_measured' field and
 * counted in check_run.not_measured, so no report can show an unjudged
 * map as a pass without saying so.
 */
#ifndef LT_CHECK_REPORT_H
#define LT_CHECK_REPORT_H

#include <stddef.h>
#include "core/error.h"
#include "core/image.h"

enum severity {
	SEV_OFF = 0,	/* check disabled by the rules */
	SEV_INFO,
	SEV_WARNING,	/* printed, does not block a commit */
	SEV_ERROR	/* blocks the commit: exit 1 */
};
const char *severity_name(enum severity s);
/* A layout reading (check_measurements.layout_*) in words: "as given", "flipped in u", ... */
const char *layout_reading_name(int reading);

/* One place a finding marks: a box and how much of it is marked. */
#define FINDING_REGIONS_MAX 4
struct finding_region {
	int x0, y0, x1, y1;	/* inclusive texel corners, row 0 on top */
	size_t texels;		/* marked texels inside */
	double fraction;	/* of the texels that matter inside the box, the marked ones */
};

struct finding {
	char check[48];		/* "darkness", "histogram.p1", "baked_ao", ... */
	enum severity severity;
	double value;		/* the measured number */
	double threshold;	/* the rule's limit it was compared with */
	char message[512];	/* "12.4% of texels below linear 0.0126 (limit 5%)" */
	int has_region;		/* where in the image: pixel bounding box */
	int x0, y0, x1, y1;	/* inclusive corners, row 0 on top */
	size_t region_texels;	/* marked texels (all inside the box) */
	double region_fraction;	/* of the texels that matter inside the box, the marked ones; NAN unknown */
	/* where the marked texels are dense: up to FINDING_REGIONS_MAX boxes, most marked first */
	struct finding_region regions[FINDING_REGIONS_MAX];
	int nregions;
	double regions_share;	/* of all marked texels, those inside regions[] */
	char rule[160];		/* where the threshold came from: "rule diffuse, default.rules:18"; "" = builtin */
	int not_measured;	/* 1: the check ran but could not judge the map (SEV_INFO; message says why) */
};

#define HISTOGRAM_BINS 64
/* Histogram of linear luminance on a log2 axis from 2^-12 to 2^0. */
#define HISTOGRAM_LOG2_MIN (-12.0)
#define HISTOGRAM_LOG2_MAX (0.0)

struct check_measurements {
	int has_percentiles;
	double p1, p5, p50, p95, p99;	/* linear luminance over the texels that matter */
	double dynamic_range;		/* p99 / p1 */
	int has_dark;
	double dark_fraction, dark_level;
	int has_baked_ao;		/* 0: "not measured" (no AO and no mesh) */
	double baked_ao_k, baked_ao_k_low, baked_ao_k_high;	/* slope and its 95% interval */
	double baked_ao_r;		/* correlation of log diffuse and log AO */
	char baked_ao_source[48];	/* "asset ao map", "asset orm map (R)", "--ao", "quick bake" */
	char baked_ao_why[300];		/* why not measured, "" when measured or not attempted */
	int has_effective_resolution;
	double effective_resolution;	/* fraction of nominal resolution carrying detail, 0..1: min of the two below */
	double effective_resolution_uv[2];	/* the same along u and along v */
	int effective_resolution_axis[2];	/* 1: that axis was measured (at least one when has_effective_resolution) */
	int has_normal_detail;
	double normal_detail_strength;	/* RMS slope of the normal map's high band */
	int has_normal_map;		/* a normal map's decode statistics */
	double normal_mean_length;	/* mean |2v - 1| */
	double normal_off_length_fraction;	/* texels whose length is off 1 by more than the tolerance */
	double normal_negative_blue_fraction;	/* texels with z < 0 */
	double coverage;		/* fraction of texels that matter (alpha or UV) */
	double histogram[HISTOGRAM_BINS];	/* fractions, sum 1 */
	int has_histogram;
	double mean_luminance;		/* linear, over the texels that matter (with the percentiles) */
	int has_pairing_layout;		/* the AO map was compared with a quick bake */
	double pairing_layout_r;	/* Spearman rank correlation, -1..1 */
	size_t pairing_layout_texels;	/* texels compared */
	int has_pairing_coverage;	/* the maps' content was compared (no mesh) */
	double pairing_coverage_iou;	/* intersection over union, 0..1 */
	int has_metal;			/* a metalness map was known (diffuse maps) */
	double metal_fraction;		/* of the texels that matter, those with metalness >= 0.5 (left out) */
	char metal_source[48];		/* "asset metallic map", "asset orm map (B)" */
	double flagged_fraction;	/* of the texels that matter, those some finding marked */
	double flagged_map_fraction;	/* of all texels, those some finding marked */
	int has_cast;			/* --cast: this map is an asset's skin/face diffuse */
	double cast_albedo, cast_ao;	/* mean linear albedo luminance, mean AO over covered texels */
	double cast_direct, cast_ambient;	/* luminance of albedo*E_sun*max(N.L,0), albedo*AO*E_ambient */
	int has_layout;			/* the map was compared with its mesh's UV layout */
	double layout_fit[4];		/* per reading: as given, flipped in u, in v, in both (NAN: none) */
	double layout_term[4][4];	/* per reading: islands, borders, seams, bake over chance (NAN: not measured) */
	int layout_best;		/* the reading that fits best, 0..3 as layout_fit */
	int layout_symmetric;		/* bit 1 << f: the layout is mirror-symmetric under flip f (1 u, 2 v, 3 both) */
};

struct check_file {
	char path[4096];		/* as the user named it (or the staged path) */
	char role[32];			/* "diffuse", "normal", "ao", ... or "" */
	char asset[4096];		/* the .asset it came from, or "" */
	char material[128];
	char material_role[16];		/* "face", "skin", ... or "" */
	int width, height, channels, bits;
	char colorspace[64];		/* the colour space the check decoded it from */
	struct check_measurements m;
	struct finding *findings;
	int nfindings, capfindings;
	struct image thumbnail;		/* display-referred RGB, at most 256 px wide; may be empty */
	struct image heatmap;		/* 1 channel 0..1, thumbnail size: where findings are; may be empty */
	int unchecked;			/* 1: nothing checked it but hygiene (the "unchecked" finding) */
	int tool_error;			/* exit status >= 2 when the file could not be checked */
	char error[1024];
};

/* One row of the cast comparison (--cast): an asset's skin under the standard rig. */
struct cast_row {
	char asset[4096];
	double mean_albedo, mean_ao;
	double direct, ambient;		/* mean sun and shadow response */
	double direct_ratio, ambient_ratio;	/* against the cast median */
	char verdict[256];		/* "" or "ambient too low: AO 0.41 vs median 0.72" */
	enum severity severity;
};

/* A cast of fewer assets has no meaningful median (check_consistency). */
#define CHECK_CAST_MIN_ASSETS 3

struct check_run {
	struct check_file *files;
	int nfiles, capfiles;
	struct cast_row *cast;
	int ncast;
	char rules_source[4096];	/* the rule layers in use, "a + b" */
#define CHECK_RUN_LAYERS_MAX 16
	const char *rule_layers[CHECK_RUN_LAYERS_MAX];	/* each layer's file or folder (the caller owns them) */
	int nrule_layers;
	char color_config[4096];	/* OCIO config in use */
	char rig[4096];			/* light rig of the cast comparison, or "" */
	char cast_note[320];		/* why the cast was not compared (too few assets), or "" */
	int errors, warnings, tool_errors;
	int not_checked;		/* files with the "unchecked" finding */
	int not_measured;		/* "not measured" findings of the files checked */
};

/* Appends a finding to f (grows the array); returns it, or NULL when out of memory. */
struct finding *check_file_add_finding(struct check_file *f, const char *check,
				       enum severity sev, double value, double threshold,
				       const char *fmt, ...) __attribute__((format(printf, 6, 7)));
/*
 * Appends an info finding of 'check' with not_measured set; the message is
 * "not measured: ..." or says what was not measured ("effective resolution
 * not measured: ..."), so it reads alone.  'threshold' is the rule's limit
 * the map could not be compared with (NAN: none).  Returns 0, or -1 with
 * err naming 'display' (the user's file) when out of memory.
 */
int check_file_add_not_measured(struct check_file *f, const char *display, const char *check,
				double threshold, struct error *err, const char *fmt, ...)
	__attribute__((format(printf, 6, 7)));
/* Appends a zeroed file entry; NULL when out of memory. */
struct check_file *check_run_add_file(struct check_run *run, const char *path);
void check_run_release(struct check_run *run);
/* Frees one file entry's findings and pictures (not the entry itself). */
void check_file_release(struct check_file *f);

#endif
