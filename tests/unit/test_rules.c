/*
 * test_rules.c - rule files: layering, roles, globs, severities, and every
 * kind of mistake reported with its file and line.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "io/rules.h"
#include "scratch.h"
#include "test.h"

/* Loads text as a rule file; returns the load status and the error. */
static int load_text(const char *text, struct rules *r, struct error *err)
{
	const char *path = scratch_file("t.rules", text);

	error_clear(err);
	return rules_load(path, r, err);
}

static const char layered[] =
	"; comment\n"
	"[role diffuse]\n"
	"match = *_col.* *_albedo.*\n"
	"[role face]\n"
	"match = *face*\n"
	"\n"
	"[rule any]\n"
	"match = *.png *.jpg\n"
	"hygiene.severity = warning\n"
	"hygiene.nonfinite.severity = error\n"
	"[rule diffuse]\n"
	"role = diffuse\n"
	"darkness.level = 0.0126   ; the talk\n"
	"darkness.max_fraction = 0.05\n"
	"darkness.severity = error\n"
	"[rule face-diffuse]\n"
	"role = face diffuse\n"
	"darkness.max_fraction = 0.01\n"
	"colorspace = sRGB\n";

static void test_layering(void)
{
	struct rules r;
	struct rule_values v;
	struct error err = ERROR_INIT;
	char map_role[RULE_ROLE_MAX] = "", mat_role[RULE_ROLE_MAX] = "", origin[160];
	int n;

	CHECK_OK(load_text(layered, &r, &err), &err);
	CHECK(r.nrules == 3 && r.nroles == 2);
	rules_assign_roles(&r, "textures/Hero_Face_COL.png", map_role, mat_role);
	CHECK(!strcmp(map_role, "diffuse"));	/* globs ignore case */
	CHECK(!strcmp(mat_role, "face"));
	n = rules_resolve(&r, "textures/Hero_Face_COL.png", map_role, mat_role, &v);
	CHECK(n == 3);
	CHECK_NEAR(rule_get(&v, P_DARKNESS_LEVEL), 0.0126, 1e-12);
	CHECK_NEAR(rule_get(&v, P_DARKNESS_MAX_FRACTION), 0.01, 1e-12);	/* the later rule wins */
	CHECK(rule_severity(&v, "darkness") == 3);
	CHECK(rule_severity(&v, "hygiene.nonfinite") == 3);	/* its own severity */
	CHECK(rule_severity(&v, "hygiene.power_of_two") == 2);	/* inherits hygiene.severity */
	CHECK(rule_severity(&v, "baked_ao") == 0);		/* never set: off */
	CHECK(!strcmp(v.colorspace, "sRGB"));
	rule_origin_format(&v, P_DARKNESS_MAX_FRACTION, origin, sizeof(origin));
	CHECK(!strcmp(origin, "rule face-diffuse, t.rules:18"));

	/* a diffuse map that is not a face: the face rule does not select it */
	map_role[0] = mat_role[0] = '\0';
	rules_assign_roles(&r, "arm_albedo.jpg", map_role, mat_role);
	CHECK(!strcmp(map_role, "diffuse") && !mat_role[0]);
	n = rules_resolve(&r, "arm_albedo.jpg", map_role, mat_role, &v);
	CHECK(n == 2);
	CHECK_NEAR(rule_get(&v, P_DARKNESS_MAX_FRACTION), 0.05, 1e-12);
	CHECK(!v.colorspace[0]);

	/* an asset's role wins over the name; no rule for a .txt */
	strcpy(map_role, "normal");
	mat_role[0] = '\0';
	rules_assign_roles(&r, "skin_col.png", map_role, mat_role);
	CHECK(!strcmp(map_role, "normal"));
	CHECK(rules_resolve(&r, "notes.txt", "", "", &v) == 0);
	/* builtins: a working setting has one, a limit has none */
	CHECK_NEAR(rule_get(&v, P_NORMAL_MAP_LENGTH_TOLERANCE), 0.1, 1e-12);
	CHECK(isnan(rule_get(&v, P_HISTOGRAM_P1_MIN)));
	rules_release(&r);
	rules_release(&r);	/* idempotent */
}

static void test_globs(void)
{
	CHECK(rule_glob_match("*_col.*", "a/b/hero_COL.png"));
	CHECK(!rule_glob_match("*_col.*", "a/hero_col/x.png"));	/* base name only */
	CHECK(rule_glob_match("chars/*.png", "repo/chars/x.png"));	/* a tail of the path */
	CHECK(rule_glob_match("chars/*.png", "chars/x.png"));
	CHECK(!rule_glob_match("chars/*.png", "props/x.png"));
	CHECK(rule_glob_match("Map-COL.*", "Map-COL.jpg"));
}

/* Expects the load to fail with a message starting "t.rules:LINE:" and holding 'word'. */
static void expect_error(const char *text, int line, const char *word)
{
	struct rules r;
	struct error err = ERROR_INIT;
	char prefix[64];
	const char *base;

	CHECK(load_text(text, &r, &err) == -1);
	base = strstr(err.msg, "t.rules:");
	snprintf(prefix, sizeof(prefix), "t.rules:%d:", line);
	if (!base || strncmp(base, prefix, strlen(prefix)) || !strstr(err.msg, word)) {
		fprintf(stderr, "expected '%s ... %s', got '%s'\n", prefix, word, err.msg);
		test_failures_in_case++;
	}
	CHECK(err.code == ERR_FORMAT);
	CHECK(r.nrules == 0 && r.rules == NULL);	/* nothing half-loaded */
}

static void test_errors(void)
{
	expect_error("[rule a]\nmatch = *\ndarkness.lvl = 1\n", 3, "unknown key 'darkness.lvl'");
	expect_error("[rule a]\nmatch = *\nsparkle.level = 1\n", 3, "unknown check 'sparkle'");
	expect_error("[rule a]\nmatch = *\ndarkness.level = dark\n", 3, "not a number");
	expect_error("[rule a]\nmatch = *\ndarkness.level = 2\n", 3, "out of range");
	expect_error("[rule a]\nmatch = *\ndarkness.severity = fatal\n", 3, "bad severity 'fatal'");
	expect_error("[rule a]\nmatch = *\nhygiene.power_of_two = maybe\n", 3, "not yes or no");
	expect_error("[rule a]\nmatch = *\nhygiene.channels = 3 5\n", 3, "channel counts");
	expect_error("[rule a]\nrole = diffuse normal\n", 2, "at most one map role");
	expect_error("[rule a]\nrole = eyeball\n", 2, "unknown role 'eyeball'");
	expect_error("\n[rule a]\ndarkness.severity = error\n", 2, "selects no files");
	expect_error("[rule a]\nmatch = *\n[bogus]\n[rule b]\nmatch = *\n", 3, "unknown section");
	expect_error("[role skin]\nmatch = *\nrole = face\n", 3, "only 'match'");
	expect_error("match = *\n", 1, "outside a section");
	expect_error("[rule a]\nmatch = *\nthis line has no equals sign\n", 3, "syntax error");
	expect_error("[rule a\nmatch = *\n", 1, "syntax error");
	expect_error("[rule]\nmatch = *\n", 1, "needs one name");
}

static void test_directory(void)
{
	struct rules r;
	struct rule_values v;
	struct error err = ERROR_INIT;
	char dir[512], path[600];
	FILE *f;

	snprintf(dir, sizeof(dir), "%s/rules.d", scratch);
	mkdir(dir, 0755);
	snprintf(path, sizeof(path), "%s/20-strict.rules", dir);
	f = fopen(path, "w");
	fputs("[rule strict]\nmatch = *.png\ndarkness.max_fraction = 0.01\n", f);
	fclose(f);
	snprintf(path, sizeof(path), "%s/10-base.rules", dir);
	f = fopen(path, "w");
	fputs("[rule base]\nmatch = *.png\ndarkness.max_fraction = 0.2\ndarkness.severity = warning\n", f);
	fclose(f);
	snprintf(path, sizeof(path), "%s/README", dir);	/* not a .rules file: ignored */
	f = fopen(path, "w");
	fputs("not ini at all\n", f);
	fclose(f);
	CHECK_OK(rules_load(dir, &r, &err), &err);
	CHECK(r.nfiles == 2 && r.nrules == 2);
	CHECK(rules_resolve(&r, "x.png", "", "", &v) == 2);
	CHECK_NEAR(rule_get(&v, P_DARKNESS_MAX_FRACTION), 0.01, 1e-12);	/* 20- after 10- */
	CHECK(rule_severity(&v, "darkness") == 2);
	rules_release(&r);

	error_clear(&err);
	CHECK(rules_load("/nonexistent/x.rules", &r, &err) == -1);
	CHECK(err.code == ERR_IO && strstr(err.msg, "'/nonexistent/x.rules'"));
}

/* The shipped rules load, and give Map-COL.jpg the diffuse role. */
static void test_shipped_rules(void)
{
	struct rules r;
	struct rule_values v;
	struct error err = ERROR_INIT;
	char map_role[RULE_ROLE_MAX] = "", mat_role[RULE_ROLE_MAX] = "";
	const char *root = getenv("LIGHTABLE_ROOT");
	char dir[4096];

	snprintf(dir, sizeof(dir), "%s/rules", root ? root : ".");
	if (access(dir, R_OK) != 0)
		snprintf(dir, sizeof(dir), "../rules");
	CHECK_OK(rules_load(dir, &r, &err), &err);
	rules_assign_roles(&r, "Map-COL.jpg", map_role, mat_role);
	CHECK(!strcmp(map_role, "diffuse"));
	CHECK(rules_resolve(&r, "Map-COL.jpg", map_role, mat_role, &v) > 0);
	CHECK(rule_severity(&v, "darkness") == 3);
	CHECK(!isnan(rule_get(&v, P_DARKNESS_MAX_FRACTION)));
	rules_release(&r);
}

int main(int argc, char **argv)
{
	static const struct test_case cases[] = {
		T(test_layering), T(test_globs), T(test_errors), T(test_directory),
		T(test_shipped_rules),
	};
	int rc;

	scratch_open("test_rules");
	rc = test_main("rules", cases, (int)(sizeof(cases) / sizeof(cases[0])), argc, argv);
	scratch_close();
	return rc;
}
