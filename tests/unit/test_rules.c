/*
 * test_rules.c - rule files: layering (rules and layers), roles from name
 * words and globs, every naming convention docs/rules.md lists (and the
 * near misses it must not take), packed-map channels, severities, and
 * every kind of mistake reported with its file and line.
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
	enum map_role map_role = MAP_ROLE_NONE;
	enum material_role mat_role = MATERIAL_ROLE_NONE;
	char origin[160];
	int n;

	CHECK_OK(load_text(layered, &r, &err), &err);
	CHECK(r.nrules == 3 && r.nroles == 2);
	rules_assign_roles(&r, "textures/Hero_Face_COL.png", &map_role, &mat_role);
	CHECK(map_role == MAP_DIFFUSE);	/* globs ignore case */
	CHECK(mat_role == MATERIAL_FACE);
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
	map_role = MAP_ROLE_NONE;
	mat_role = MATERIAL_ROLE_NONE;
	rules_assign_roles(&r, "arm_albedo.jpg", &map_role, &mat_role);
	CHECK(map_role == MAP_DIFFUSE && mat_role == MATERIAL_ROLE_NONE);
	n = rules_resolve(&r, "arm_albedo.jpg", map_role, mat_role, &v);
	CHECK(n == 2);
	CHECK_NEAR(rule_get(&v, P_DARKNESS_MAX_FRACTION), 0.05, 1e-12);
	CHECK(!v.colorspace[0]);

	/* an asset's role wins over the name; no rule for a .txt */
	map_role = MAP_NORMAL;
	mat_role = MATERIAL_ROLE_NONE;
	rules_assign_roles(&r, "skin_col.png", &map_role, &mat_role);
	CHECK(map_role == MAP_NORMAL);
	CHECK(rules_resolve(&r, "notes.txt", MAP_ROLE_NONE, MATERIAL_ROLE_NONE, &v) == 0);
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
	expect_error("[role skin]\nmatch = *\nrole = face\n", 3, "unknown key 'role' in a [role] section");
	expect_error("[role skin]\n[rule a]\nmatch = *\n", 1, "matches no files");
	expect_error("[role diffuse]\nwords = base_color ++\n", 2, "'++' is no name word");
	expect_error("[role diffuse]\nwords = d\nchannels = ao\n", 3, "for packed roles (orm) only");
	expect_error("[role orm]\nwords = orm\nchannels = ao diffuse\n", 3, "'diffuse' is not a data role");
	expect_error("[role orm]\nwords = orm\nchannels = ao ao\n", 3, "'ao' is given twice");
	expect_error("[role orm]\nwords = orm\nchannels = ao - - - ao\n", 3, "more than 4 channels");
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
	CHECK(rules_resolve(&r, "x.png", MAP_ROLE_NONE, MATERIAL_ROLE_NONE, &v) == 2);
	CHECK_NEAR(rule_get(&v, P_DARKNESS_MAX_FRACTION), 0.01, 1e-12);	/* 20- after 10- */
	CHECK(rule_severity(&v, "darkness") == 2);
	rules_release(&r);

	error_clear(&err);
	CHECK(rules_load("/nonexistent/x.rules", &r, &err) == -1);
	CHECK(err.code == ERR_IO && strstr(err.msg, "'/nonexistent/x.rules'"));
}

static int shipped_rules(struct rules *r, struct error *err)
{
	const char *root = getenv("LIGHTABLE_ROOT");
	char dir[4096];

	snprintf(dir, sizeof(dir), "%s/rules", root ? root : ".");
	if (access(dir, R_OK) != 0)
		snprintf(dir, sizeof(dir), "../rules");
	return rules_load(dir, r, err);
}

/* The shipped rules load, and give Map-COL.jpg the diffuse role. */
static void test_shipped_rules(void)
{
	struct rules r;
	struct rule_values v;
	struct error err = ERROR_INIT;
	enum map_role map_role = MAP_ROLE_NONE;
	enum material_role mat_role = MATERIAL_ROLE_NONE;

	CHECK_OK(shipped_rules(&r, &err), &err);
	rules_assign_roles(&r, "Map-COL.jpg", &map_role, &mat_role);
	CHECK(map_role == MAP_DIFFUSE);
	CHECK(rules_resolve(&r, "Map-COL.jpg", map_role, mat_role, &v) > 0);
	CHECK(rule_severity(&v, "darkness") == 3);
	CHECK(!isnan(rule_get(&v, P_DARKNESS_MAX_FRACTION)));
	rules_release(&r);
}

static void test_name_words(void)
{
	static const struct { const char *name, *words; } cases[] = {
		{ "PF_WaterBottle_MR_baseColor.png", "pf water bottle mr base color" },
		{ "dir.d/Map-COL.jpg", "map col" },
		{ "technicalFabricSmall_orm_256.png", "technical fabric small orm 256" },
		{ "diffuseMidnight.jpg", "diffuse midnight" },
		{ "Infinite-Level_02_Tangent_SmoothUV.jpg", "infinite level 02 tangent smooth uv" },
		{ "T_HeroARM.tga", "t hero arm" },
		{ "HTMLParser2x.png", "html parser 2 x" },
		{ "normal.jpg", "normal" },
		{ ".hidden", "hidden" },
		{ "x.tar.gz", "x tar" },
	};
	char words[32][32], joined[256];
	size_t k;
	int i, n;

	for (k = 0; k < sizeof(cases) / sizeof(cases[0]); k++) {
		size_t used = 0;

		n = rules_name_words(cases[k].name, words, 32);
		joined[0] = '\0';
		for (i = 0; i < n; i++)
			used += (size_t)snprintf(joined + used, sizeof(joined) - used, "%s%s", i ? " " : "", words[i]);
		if (strcmp(joined, cases[k].words)) {
			fprintf(stderr, "'%s': words '%s', expected '%s'\n", cases[k].name, joined, cases[k].words);
			test_failures_in_case++;
		}
	}
	n = rules_name_words("Hero_Base_Color_D.png", words, 32);
	CHECK(rules_words_match(words, n, "basecolor"));	/* a run of words read together */
	CHECK(rules_words_match(words, n, "d"));
	CHECK(!rules_words_match(words, n, "ecol"));	/* never part of a word */
	CHECK(!rules_words_match(words, n, "herob"));
}

/*
 * Every convention docs/rules.md lists gives its role, as a suffix and as a
 * prefix, in any case; the near misses (a role word inside another word)
 * give none.  Sources per convention: docs/rules.md.
 */
static void test_conventions(void)
{
	static const struct { const char *name; enum map_role role; } cases[] = {
		/* Substance Painter's export presets, glTF/Sketchfab */
		{ "Hero_BaseColor.png", MAP_DIFFUSE }, { "hero_basecolor_2k.png", MAP_DIFFUSE },
		{ "PF_WaterBottle_MR_baseColor.png", MAP_DIFFUSE }, { "Hero_Base_Color.png", MAP_DIFFUSE },
		{ "Hero_Normal.png", MAP_NORMAL }, { "Hero_Roughness.png", MAP_ROUGHNESS },
		{ "Hero_Metallic.png", MAP_METALLIC }, { "Hero_Mixed_AO.png", MAP_AO },
		{ "Hero_AmbientOcclusion.png", MAP_AO }, { "Hero_OcclusionRoughnessMetallic.png", MAP_ORM },
		{ "PF_WaterBottle_MR_occlusionRoughnessMetallic.png", MAP_ORM },
		{ "Hero_metallicRoughness.png", MAP_ORM }, { "Hero_OcclusionRoughMetal.png", MAP_ORM },
		/* Unreal (T_ prefix, short suffixes, packed ORM) */
		{ "T_Hero_D.png", MAP_DIFFUSE }, { "T_Hero_N.tga", MAP_NORMAL }, { "T_Hero_ORM.png", MAP_ORM },
		{ "T_Hero_AO.png", MAP_AO }, { "T_Hero_S.png", MAP_SPECULAR }, { "T_Hero_Mask.png", MAP_MASK },
		/* Poly Haven / older pipelines, Blender's Node Wrangler tags */
		{ "rock_arm_2k.png", MAP_ORM }, { "rock_diff_2k.jpg", MAP_DIFFUSE }, { "rock_nor_gl_2k.png", MAP_NORMAL },
		{ "Hero_Albedo.png", MAP_DIFFUSE }, { "Hero_Diffuse.png", MAP_DIFFUSE }, { "Hero_Col.png", MAP_DIFFUSE },
		{ "Map-COL.jpg", MAP_DIFFUSE }, { "Map-SPEC.jpg", MAP_SPECULAR }, { "Hero_Spec.tga", MAP_SPECULAR },
		{ "Hero_Nrm.png", MAP_NORMAL }, { "Infinite-Level_02_Tangent_SmoothUV.jpg", MAP_NORMAL },
		{ "Hero_Occlusion.png", MAP_AO }, { "Hero_Opacity.png", MAP_OPACITY }, { "Hero_Alpha.png", MAP_OPACITY },
		{ "technicalFabricSmall_basecolor_256.png", MAP_DIFFUSE },
		{ "technicalFabricSmall_normal_256.png", MAP_NORMAL }, { "technicalFabricSmall_orm_256.png", MAP_ORM },
		/* prefixes, glued words, any case */
		{ "Diffuse_Hero.png", MAP_DIFFUSE }, { "diffuseMidnight.jpg", MAP_DIFFUSE }, { "NRM_hero.png", MAP_NORMAL },
		{ "ao_rock.png", MAP_AO }, { "normal.jpg", MAP_NORMAL }, { "HERO_D.PNG", MAP_DIFFUSE },
		{ "d_hero.png", MAP_DIFFUSE },
		/* the word nearest the end wins, the longer one on a tie */
		{ "Hero_Metal_D.png", MAP_DIFFUSE }, { "Hero_Arm_N.png", MAP_NORMAL }, { "Hero_Diff_Mask.png", MAP_MASK },
		/* id Tech 3 and Colobot: a part's name alone, numbered or not, is its colour map */
		{ "head.tga", MAP_DIFFUSE }, { "face.tga", MAP_DIFFUSE }, { "skin.tga", MAP_DIFFUSE },
		{ "hairs.tga", MAP_DIFFUSE }, { "textures_png/Face.PNG", MAP_DIFFUSE }, { "face02.png", MAP_DIFFUSE },
		{ "face_n.tga", MAP_NORMAL }, { "face_mask.png", MAP_MASK }, { "skin_s.tga", MAP_SPECULAR },
		{ "Hero_Face.png", MAP_ROLE_NONE }, { "face2x.png", MAP_ROLE_NONE }, { "faceplate.png", MAP_ROLE_NONE },
		{ "face_old.png", MAP_ROLE_NONE }, { "interface.png", MAP_ROLE_NONE },
		/* near misses: a role word inside another word is no role */
		{ "Hero_Dirt.png", MAP_ROLE_NONE }, { "Hero_Nose.png", MAP_ROLE_NONE }, { "abnormal.png", MAP_ROLE_NONE },
		{ "Collar.png", MAP_ROLE_NONE }, { "chaos.png", MAP_ROLE_NONE }, { "Boots.png", MAP_ROLE_NONE },
		{ "Body_tex_003.jpg", MAP_ROLE_NONE }, { "Hero_Dark.png", MAP_ROLE_NONE },
		{ "Spectre.png", MAP_ROLE_NONE }, { "Mascot.png", MAP_ROLE_NONE }, { "Disp_4096.jpg", MAP_ROLE_NONE },
	};
	static const struct { const char *name; enum material_role role; } materials[] = {
		{ "head.tga", MATERIAL_FACE }, { "Hero_Face_D.png", MATERIAL_FACE }, { "hairs.tga", MATERIAL_HAIR },
		{ "skin.tga", MATERIAL_SKIN }, { "technicalFabricSmall_basecolor_256.png", MATERIAL_CLOTH },
		{ "surface_col.png", MATERIAL_ROLE_NONE }, { "chair_d.png", MATERIAL_ROLE_NONE },
		{ "Forehead_D.png", MATERIAL_ROLE_NONE }, { "face02.png", MATERIAL_FACE },
	};
	struct rules r;
	struct error err = ERROR_INIT;
	const struct map_packing *p;
	size_t k;

	CHECK_OK(shipped_rules(&r, &err), &err);
	for (k = 0; k < sizeof(cases) / sizeof(cases[0]); k++) {
		enum map_role got = MAP_ROLE_NONE;

		rules_assign_roles(&r, cases[k].name, &got, NULL);
		if (got != cases[k].role) {
			fprintf(stderr, "'%s': role %s, expected %s\n", cases[k].name,
				got == MAP_ROLE_NONE ? "none" : map_role_name(got),
				cases[k].role == MAP_ROLE_NONE ? "none" : map_role_name(cases[k].role));
			test_failures_in_case++;
		}
	}
	for (k = 0; k < sizeof(materials) / sizeof(materials[0]); k++) {
		enum material_role got = MATERIAL_ROLE_NONE;

		rules_assign_roles(&r, materials[k].name, NULL, &got);
		if (got != materials[k].role) {
			fprintf(stderr, "'%s': material role %d, expected %d\n", materials[k].name, (int)got,
				(int)materials[k].role);
			test_failures_in_case++;
		}
	}
	/* glTF's metallicRoughness holds nothing in R (glTF 2.0, 3.9.2) */
	p = rules_packing(&r, "Hero_metallicRoughness.png");
	CHECK(p && p->nchannels == 3 && p->channel[0] == MAP_ROLE_NONE && p->channel[1] == MAP_ROUGHNESS &&
	      p->channel[2] == MAP_METALLIC);
	CHECK(rules_packing(&r, "T_Hero_ORM.png") == NULL);	/* the default packing */
	rules_release(&r);
}

/*
 * Layers: a studio file of three keys over the defaults changes those three
 * and nothing else; its [role] sections win over the defaults' for the
 * names they match; a failed layer leaves the others loaded.
 */
static void test_layers(void)
{
	struct rules r;
	struct rule_values before, after;
	struct error err = ERROR_INIT;
	enum map_role role = MAP_ROLE_NONE;
	const char *studio;
	int p, changed = 0;

	CHECK_OK(shipped_rules(&r, &err), &err);
	rules_resolve(&r, "Hero_D.png", MAP_DIFFUSE, MATERIAL_FACE, &before);
	studio = scratch_file("studio.rules",
			      "[rule studio]\nrole = diffuse\ndarkness.max_fraction = 0.2\n"
			      "histogram.p50_min = 0.02\nbaked_ao.severity = warning\n"
			      "[role diffuse]\nwords = tex\n");
	CHECK_OK(rules_add(&r, studio, &err), &err);
	CHECK(r.nlayers == 2 && strstr(r.source, " + ") && strstr(r.source, "studio.rules"));
	rules_resolve(&r, "Hero_D.png", MAP_DIFFUSE, MATERIAL_FACE, &after);
	for (p = 0; p < RULE_NPARAMS; p++)
		changed += before.set[p] != after.set[p] ||
			   (before.set[p] && before.value[p] != after.value[p]);
	CHECK(changed == 3);
	CHECK_NEAR(rule_get(&after, P_DARKNESS_MAX_FRACTION), 0.2, 1e-12);
	CHECK(rule_severity(&after, "darkness") == 3);	/* untouched: still the default's */
	rules_assign_roles(&r, "Body_tex_003.jpg", &role, NULL);
	CHECK(role == MAP_DIFFUSE);
	error_clear(&err);
	CHECK(rules_add(&r, scratch_file("bad.rules", "[rule x]\nmatch = *\ndarkness.lvl = 1\n"), &err) == -1);
	CHECK(r.nlayers == 2 && strstr(err.msg, "bad.rules:3:"));
	rules_resolve(&r, "Hero_D.png", MAP_DIFFUSE, MATERIAL_FACE, &after);
	CHECK_NEAR(rule_get(&after, P_DARKNESS_MAX_FRACTION), 0.2, 1e-12);
	rules_release(&r);
}

/* A file nothing checks is a warning even with no rule at all; a rule may change that. */
static void test_unchecked_severity(void)
{
	struct rules r;
	struct rule_values v;
	struct error err = ERROR_INIT;

	memset(&v, 0, sizeof(v));
	CHECK(rule_severity(&v, "unchecked") == 2);
	CHECK_OK(load_text("[rule strict]\nmatch = *.png\nunchecked.severity = error\n", &r, &err), &err);
	rules_resolve(&r, "x.png", MAP_ROLE_NONE, MATERIAL_ROLE_NONE, &v);
	CHECK(rule_severity(&v, "unchecked") == 3);
	rules_resolve(&r, "x.jpg", MAP_ROLE_NONE, MATERIAL_ROLE_NONE, &v);
	CHECK(rule_severity(&v, "unchecked") == 2);
	rules_release(&r);
}

int main(int argc, char **argv)
{
	static const struct test_case cases[] = {
		T(test_layering), T(test_globs), T(test_errors), T(test_directory),
		T(test_shipped_rules), T(test_name_words), T(test_conventions), T(test_layers),
		T(test_unchecked_severity),
	};
	int rc;

	scratch_open("test_rules");
	rc = test_main("rules", cases, (int)(sizeof(cases) / sizeof(cases[0])), argc, argv);
	scratch_close();
	return rc;
}
