/*
 * rules.h - rule files (rules/NAME.rules, INI): which checks apply to which
 * files, with which thresholds and severities.  The format is documented in
 * docs/rules.md; in short:
 *
 *   [role diffuse]                 ; file names that give a file a role
 *   match = *_diffuse.* *_albedo.*
 *
 *   [rule diffuse]                 ; settings for the files it selects
 *   role = diffuse                 ; selectors: role (all of), match (any of)
 *   darkness.level = 0.0126        ; CHECK.PARAM = VALUE
 *   darkness.severity = error      ; CHECK.severity, or FINDING.severity
 *
 * A file's settings are the rules that select it, layered in file order
 * (a directory's NAME.rules files in name order): a later value overrides an
 * earlier one.  Every value remembers the rule and line that set it, so a
 * finding can say which rule it broke.
 */
#ifndef LT_RULES_H
#define LT_RULES_H

#include <stddef.h>
#include "core/error.h"

/*
 * The parameters a rule may set: X(ENUM, "key", type, lo, hi, builtin).
 * Limits whose builtin is NAN are "no limit" until a rule sets them; the
 * other builtins are working settings (tolerances, bake quality), not
 * thresholds, and are documented in docs/rules.md.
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
	X(P_HYGIENE_COLORSPACE_TAG_SEVERITY, "hygiene.colorspace_tag.severity", RULE_SEVERITY, 0, 3, NAN)

enum rule_param {
#define RULE_ENUM(e, key, type, lo, hi, builtin) e,
	RULE_PARAMS(RULE_ENUM)
#undef RULE_ENUM
	RULE_NPARAMS
};

/* Roles: a map role (what the map is) and a material role (what it is on). */
#define RULE_MAP_ROLES "diffuse normal ao specular mask"
#define RULE_MATERIAL_ROLES "face skin hair cloth default"
#define RULE_ROLE_MAX 16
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
	char role[RULE_ROLE_MAX];
	char **match;
	int nmatch;
	const char *file;
	int line;
};

struct rule {			/* a [rule NAME] section */
	char name[RULE_NAME_MAX];
	const char *file;
	int line;
	char **match;		/* any of these globs selects (NULL: any name) */
	int nmatch;
	char roles[2][RULE_ROLE_MAX];	/* all of these roles select ("" unused) */
	int nroles;
	struct rule_values values;
};

struct rules {
	struct rule *rules;
	int nrules;
	struct rule_role *roles;
	int nroles;
	char **files;		/* the files loaded, in order (origins point here) */
	int nfiles;
	char source[4096];	/* the file or directory given */
};

/*
 * Loads a rule file, or every NAME.rules file of a directory in name order.
 * Errors name the file and line: "default.rules:12: unknown key 'darkness.lvl'".
 */
int rules_load(const char *path, struct rules *r, struct error *err);
void rules_release(struct rules *r);	/* NULL-safe, idempotent */

/*
 * The roles a file name gives: the first [role] section of each kind whose
 * globs match.  Fills map_role / material_role only where they are "" on
 * entry (an asset's roles win).
 */
void rules_assign_roles(const struct rules *r, const char *path,
			char map_role[RULE_ROLE_MAX], char material_role[RULE_ROLE_MAX]);

/*
 * Resolves the settings for one file: every rule that selects it, in order.
 * Returns the number of rules that selected it (0: no rule applies).
 */
int rules_resolve(const struct rules *r, const char *path, const char *map_role,
		  const char *material_role, struct rule_values *out);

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
