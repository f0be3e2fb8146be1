/*
 * rules.h - rule files (rules/NAME.rules, INI): which checks apply to which
 * files, with which thresholds and severities.  The format is documented in
 * docs/rules.md; in short:
 *
 *   [role diffuse]                 ; file names that give a file a role
 *   words = basecolor albedo d col ; words of the name (BaseColor, _D, -COL)
 *   match = Map-COL.*              ; and/or globs on the base name
 *
 *   [rule diffuse]                 ; settings for the files it selects
 *   role = diffuse                 ; selectors: role (all of), match (any of)
 *   darkness.level = 0.0126        ; CHECK.PARAM = VALUE
 *   darkness.severity = error      ; CHECK.severity, or FINDING.severity
 *
 * Rules come in layers (the tool's defaults, a repository's rules/, then
 * each --rules FILE|DIR), each a file or a directory's NAME.rules files in
 * name order.  A file's settings are the rules that select it, in layer and
 * file order: a later value overrides an earlier one, so a studio file of
 * three keys changes three things.  Roles by name: the last layer that
 * gives the file a role of a kind wins; inside a layer, the first [role]
 * section that matches.  Every value remembers the rule and line that set
 * it, so a finding can say which rule it broke.  Roles are the closed sets
 * enum map_role (core/map_role.h) and enum material_role (io/asset.h);
 * their names appear only where files are read or reports written.
 */
#ifndef LT_RULES_H
#define LT_RULES_H

#include <stddef.h>
#include "core/error.h"
#include "core/map_role.h"
#include "io/asset.h"

/*
 * The parameters a rule may set: X(ENUM, "key", type, lo, hi, builtin).
 * Limits whose builtin is NAN are "no limit" until a rule sets them; the
 * other builtins are working settings (tolerances, bake quality), not
 * thresholds, and are documented in docs/rules.md.  Severities are off
 * unless a rule sets them, with one exception: a file nothing checks is a
 * warning (unchecked.severity = 2) even with no rule at all, so a rule set
 * that forgets it cannot pass files silently.
 */
enum rule_type {
	RULE_NUMBER,	/* a decimal number in [lo, hi] */
	RULE_BOOL,	/* yes/no, true/false, on/off, 1/0 */
	RULE_SEVERITY,	/* off, info, warning, error */
	RULE_CHANNELS	/* a list of channel counts 1..4: stored as a bit mask */
};

#define RULE_PARAMS(X) \
	X(P_HISTOGRAM_SEVERITY, "histogram.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_HISTOGRAM_P1_MIN, "histogram.p1_min", RULE_NUMBER, 0, 1e6, NAN) \
	X(P_HISTOGRAM_P5_MIN, "histogram.p5_min", RULE_NUMBER, 0, 1e6, NAN) \
	X(P_HISTOGRAM_P50_MIN, "histogram.p50_min", RULE_NUMBER, 0, 1e6, NAN) \
	X(P_HISTOGRAM_P50_MAX, "histogram.p50_max", RULE_NUMBER, 0, 1e6, NAN) \
	X(P_HISTOGRAM_P95_MAX, "histogram.p95_max", RULE_NUMBER, 0, 1e6, NAN) \
	X(P_HISTOGRAM_P99_MAX, "histogram.p99_max", RULE_NUMBER, 0, 1e6, NAN) \
	X(P_HISTOGRAM_RANGE_MIN, "histogram.range_min", RULE_NUMBER, 1, 1e9, NAN) \
	X(P_HISTOGRAM_RANGE_MAX, "histogram.range_max", RULE_NUMBER, 1, 1e9, NAN) \
	X(P_HISTOGRAM_P1_SEVERITY, "histogram.p1.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_HISTOGRAM_P5_SEVERITY, "histogram.p5.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_HISTOGRAM_P50_SEVERITY, "histogram.p50.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_HISTOGRAM_P95_SEVERITY, "histogram.p95.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_HISTOGRAM_P99_SEVERITY, "histogram.p99.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_HISTOGRAM_RANGE_SEVERITY, "histogram.range.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_DARKNESS_SEVERITY, "darkness.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_DARKNESS_LEVEL, "darkness.level", RULE_NUMBER, 0, 1, 0.0126) \
	X(P_DARKNESS_MAX_FRACTION, "darkness.max_fraction", RULE_NUMBER, 0, 1, NAN) \
	X(P_BAKED_AO_SEVERITY, "baked_ao.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_BAKED_AO_MAX_K, "baked_ao.max_k", RULE_NUMBER, -10, 10, NAN) \
	X(P_BAKED_AO_QUICK_BAKE, "baked_ao.quick_bake", RULE_BOOL, 0, 1, 1) \
	X(P_BAKED_AO_BAKE_SIZE, "baked_ao.bake_size", RULE_NUMBER, 16, 8192, 512) \
	X(P_BAKED_AO_BAKE_SAMPLES, "baked_ao.bake_samples", RULE_NUMBER, 1, 4096, 32) \
	X(P_SHARPNESS_SEVERITY, "sharpness.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_SHARPNESS_MIN_RESOLUTION, "sharpness.min_resolution", RULE_NUMBER, 0, 1, NAN) \
	X(P_SHARPNESS_MIN_NORMAL_DETAIL, "sharpness.min_normal_detail", RULE_NUMBER, 0, 100, NAN) \
	X(P_SHARPNESS_NORMAL_DETAIL_SEVERITY, "sharpness.normal_detail.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_NORMAL_MAP_SEVERITY, "normal_map.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_NORMAL_MAP_LENGTH_TOLERANCE, "normal_map.length_tolerance", RULE_NUMBER, 0, 1, 0.1) \
	X(P_NORMAL_MAP_MAX_OFF_LENGTH, "normal_map.max_off_length_fraction", RULE_NUMBER, 0, 1, NAN) \
	X(P_NORMAL_MAP_MAX_NEGATIVE_BLUE, "normal_map.max_negative_blue_fraction", RULE_NUMBER, 0, 1, NAN) \
	X(P_NORMAL_MAP_SRGB_TAG, "normal_map.srgb_tag", RULE_BOOL, 0, 1, 1) \
	X(P_NORMAL_MAP_LENGTH_SEVERITY, "normal_map.length.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_NORMAL_MAP_BLUE_SEVERITY, "normal_map.blue.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_NORMAL_MAP_SRGB_TAG_SEVERITY, "normal_map.srgb_tag.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_NORMAL_MAP_NONFINITE_SEVERITY, "normal_map.nonfinite.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_PAIRING_SEVERITY, "pairing.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_PAIRING_MIN_COVERAGE_AGREEMENT, "pairing.min_coverage_agreement", RULE_NUMBER, 0, 1, NAN) \
	X(P_PAIRING_MIN_LAYOUT_CORRELATION, "pairing.min_layout_correlation", RULE_NUMBER, -1, 1, NAN) \
	X(P_PAIRING_ASPECT_TOLERANCE, "pairing.aspect_tolerance", RULE_NUMBER, 0, 1, 0.01) \
	X(P_PAIRING_COLORSPACE, "pairing.colorspace", RULE_BOOL, 0, 1, 1) \
	X(P_PAIRING_COVERAGE_SEVERITY, "pairing.coverage.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_PAIRING_LAYOUT_SEVERITY, "pairing.layout.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_PAIRING_ASPECT_SEVERITY, "pairing.aspect.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_PAIRING_COLORSPACE_SEVERITY, "pairing.colorspace.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_LAYOUT_SEVERITY, "layout.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_LAYOUT_MIN_FIT, "layout.min_fit", RULE_NUMBER, -1, 1, NAN) \
	X(P_LAYOUT_FLIP_MARGIN, "layout.flip_margin", RULE_NUMBER, 0, 2, NAN) \
	X(P_LAYOUT_GRID, "layout.grid", RULE_NUMBER, 16, 4096, 256) \
	X(P_LAYOUT_BAKE, "layout.bake", RULE_BOOL, 0, 1, 1) \
	X(P_LAYOUT_FIT_SEVERITY, "layout.fit.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_LAYOUT_FLIP_SEVERITY, "layout.flip.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_CONSISTENCY_SEVERITY, "consistency.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_CONSISTENCY_MAX_RATIO, "consistency.max_ratio", RULE_NUMBER, 1, 100, NAN) \
	X(P_HYGIENE_SEVERITY, "hygiene.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_HYGIENE_POWER_OF_TWO, "hygiene.power_of_two", RULE_BOOL, 0, 1, 0) \
	X(P_HYGIENE_MAX_SIZE, "hygiene.max_size", RULE_NUMBER, 1, 1e6, NAN) \
	X(P_HYGIENE_MIN_BITS, "hygiene.min_bits", RULE_NUMBER, 1, 64, NAN) \
	X(P_HYGIENE_CHANNELS, "hygiene.channels", RULE_CHANNELS, 0, 15, NAN) \
	X(P_HYGIENE_UNUSED_ALPHA, "hygiene.unused_alpha", RULE_BOOL, 0, 1, 0) \
	X(P_HYGIENE_NONFINITE, "hygiene.nonfinite", RULE_BOOL, 0, 1, 1) \
	X(P_HYGIENE_COLORSPACE_TAG, "hygiene.colorspace_tag", RULE_BOOL, 0, 1, 0) \
	X(P_HYGIENE_POWER_OF_TWO_SEVERITY, "hygiene.power_of_two.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_HYGIENE_SIZE_SEVERITY, "hygiene.size.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_HYGIENE_BITS_SEVERITY, "hygiene.bits.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_HYGIENE_CHANNELS_SEVERITY, "hygiene.channels.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_HYGIENE_ALPHA_SEVERITY, "hygiene.alpha.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_HYGIENE_NONFINITE_SEVERITY, "hygiene.nonfinite.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_HYGIENE_COLORSPACE_TAG_SEVERITY, "hygiene.colorspace_tag.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_HYGIENE_FORMAT, "hygiene.format", RULE_BOOL, 0, 1, 1) \
	X(P_HYGIENE_FORMAT_SEVERITY, "hygiene.format.severity", RULE_SEVERITY, 0, 3, NAN) \
	X(P_UNCHECKED_SEVERITY, "unchecked.severity", RULE_SEVERITY, 0, 3, 2)

enum rule_param {
#define RULE_ENUM(e, key, type, lo, hi, builtin) e,
	RULE_PARAMS(RULE_ENUM)
#undef RULE_ENUM
	RULE_NPARAMS
};

#define RULE_NAME_MAX 64

/* Where a value came from (formatted "rule diffuse, default.rules:18"). */
struct rule_origin {
	const char *file;	/* points into struct rules (or NULL: builtin) */
	int line;
	const char *rule;	/* the rule's name */
};

/* Values of one rule, or the resolved values for one file. */
struct rule_values {
	double value[RULE_NPARAMS];		/* valid where set[] */
	unsigned char set[RULE_NPARAMS];
	struct rule_origin origin[RULE_NPARAMS];
	char colorspace[64];			/* decode from this space; "" = not set */
	struct rule_origin colorspace_origin;
};

struct rule_role {		/* a [role NAME] section */
	enum map_role map;		/* the map role it gives, or MAP_ROLE_NONE */
	enum material_role material;	/* the material role it gives, or MATERIAL_ROLE_NONE */
	char **match;			/* globs on the base name */
	int nmatch;
	char **words;			/* name words: lowercase letters and digits only */
	int nwords;
	char **alone;			/* the same, matched only as the whole name (a number aside) */
	int nalone;
	struct map_packing packing;	/* a packed role's channels ('channels = ...'); 0 = the default */
	const char *file;
	int line;
	int layer;
};

struct rule {			/* a [rule NAME] section */
	char name[RULE_NAME_MAX];
	const char *file;
	int line;
	int layer;
	char **match;		/* any of these globs selects (NULL: any name) */
	int nmatch;
	enum map_role map_role;			/* selects files of this role; MAP_ROLE_NONE: any */
	enum material_role material_role;	/* MATERIAL_ROLE_NONE: any */
	struct rule_values values;
};

struct rule_layer {
	char path[4096];	/* the file or directory read */
	int first_file;		/* index into files[] */
};

struct rules {
	struct rule *rules;
	int nrules;
	struct rule_role *roles;
	int nroles;
	char **files;		/* the files loaded, in order (origins point here) */
	int nfiles;
	struct rule_layer *layers;
	int nlayers;
	char source[4096];	/* the layers for reports: "rules + studio.rules" */
};

/* An empty rule set (no layer yet). */
void rules_init(struct rules *r);
/*
 * Adds a layer: a rule file, or every NAME.rules file of a directory in
 * name order.  Errors name the file and line ("default.rules:12: unknown
 * key 'darkness.lvl'"); a failed layer leaves the earlier ones as they were.
 */
int rules_add(struct rules *r, const char *path, struct error *err);
/* rules_init() and one layer; on failure r is empty. */
int rules_load(const char *path, struct rules *r, struct error *err);
void rules_release(struct rules *r);	/* NULL-safe, idempotent */

/*
 * The roles a file name gives (see the top of this file).  Sets *map and
 * *material only where they are NONE on entry (an asset's roles win);
 * either pointer may be NULL.
 */
void rules_assign_roles(const struct rules *r, const char *path, enum map_role *map,
			enum material_role *material);
/*
 * The packing the [role] section that names a packed map gives it
 * ('channels = none roughness metallic' for glTF's metallicRoughness), or
 * NULL when that section gives none (the role's default applies).
 */
const struct map_packing *rules_packing(const struct rules *r, const char *path);

/*
 * Resolves the settings for one file: every rule that selects it, in order.
 * Returns the number of rules that selected it (0: no rule applies).
 */
int rules_resolve(const struct rules *r, const char *path, enum map_role map,
		  enum material_role material, struct rule_values *out);

/*
 * The words of a file's base name without its extension, lowercase: split
 * at every character that is not a letter or digit, between letters and
 * digits, before an uppercase letter that follows a lowercase one, and
 * before the last capital of a run followed by a lowercase letter
 * ("PF_WaterBottle_MR_baseColor" -> pf water bottle mr base color).
 * Returns the number of words (at most max; longer words are cut at 31
 * characters).
 */
int rules_name_words(const char *path, char words[][32], int max);
/* 1 when a run of consecutive name words, read together, is 'word' (lowercase alphanumerics). */
int rules_words_match(char words[][32], int nwords, const char *word);

/* Index of a key, or -1. */
int rule_param_find(const char *key);
const char *rule_param_key(enum rule_param p);
/* The builtin value of a parameter (NAN: no limit). */
double rule_param_builtin(enum rule_param p);

/* A value: what a rule set, else the builtin (NAN when neither). */
double rule_get(const struct rule_values *v, enum rule_param p);
/*
 * The severity of a finding named "CHECK" or "CHECK.SUB": the key
 * "NAME.severity" if set, else "CHECK.severity", else off (0).  Returned as
 * an int matching enum severity of check/report.h.
 */
int rule_severity(const struct rule_values *v, const char *finding);
/* Where parameter p was set: "rule diffuse, default.rules:18"; "" when builtin. */
void rule_origin_format(const struct rule_values *v, enum rule_param p, char *out, size_t outsize);

/* Case-insensitive glob match of a pattern against a path's base name (or the
 * whole path when the pattern holds a '/'). */
int rule_glob_match(const char *pattern, const char *path);

#endif
