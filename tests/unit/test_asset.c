/*
 * test_asset.c - asset manifests and light rigs: paths resolved against the
 * manifest's folder, packed-map channels, model parameters kept for render,
 * and each mistake reported with its file and line.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "io/asset.h"
#include "io/rig.h"
#include "scratch.h"
#include "test.h"

static void test_load(void)
{
	const char *path = scratch_file("drake.asset",
		"[asset]\n"
		"mesh = meshes/drake.obj\n"
		"\n"
		"[material skin]\n"
		"role = skin\n"
		"model = skin_sss\n"
		"diffuse = maps/drake_col.png\n"
		"ao = maps/drake_orm.png\n"
		"ao.channel = r\n"
		"diffuse.colorspace = sRGB\n"
		"model.wrap = 0.2\n"
		"[material shirt]\n"
		"role = cloth\n"
		"normal = /abs/shirt_nrm.png\n");
	struct asset a;
	struct error err = ERROR_INIT;
	const struct asset_material *m;
	char want[600];

	CHECK_OK(asset_load(path, &a, &err), &err);
	CHECK(!strcmp(a.name, "drake"));	/* from the file name */
	snprintf(want, sizeof(want), "%s/meshes/drake.obj", scratch);
	CHECK(!strcmp(a.mesh, want));
	CHECK(a.mesh_line == 2);
	CHECK(a.nmaterials == 2);
	m = asset_find_material(&a, "skin");
	CHECK(m != NULL);
	if (m) {
		CHECK(m->role == MATERIAL_SKIN && m->role_given);
		CHECK(!strcmp(m->model, "skin_sss"));
		snprintf(want, sizeof(want), "%s/maps/drake_col.png", scratch);
		CHECK(!strcmp(m->maps[ASSET_MAP_DIFFUSE].path, want));
		CHECK(m->maps[ASSET_MAP_DIFFUSE].line == 7);
		CHECK(!strcmp(m->maps[ASSET_MAP_DIFFUSE].colorspace, "sRGB"));
		CHECK(m->maps[ASSET_MAP_DIFFUSE].colorspace_line == 10);
		CHECK(m->maps[ASSET_MAP_DIFFUSE].channel == -1);
		CHECK(m->maps[ASSET_MAP_AO].channel == 0);
		CHECK(m->maps[ASSET_MAP_NORMAL].path[0] == '\0');
		CHECK(m->nparams == 1 && !strcmp(m->params[0].key, "wrap") &&
		      !strcmp(m->params[0].value, "0.2") && m->params[0].line == 11);
	}
	m = asset_find_material(&a, "shirt");
	CHECK(m && m->role == MATERIAL_CLOTH && !strcmp(m->maps[ASSET_MAP_NORMAL].path, "/abs/shirt_nrm.png"));
	CHECK(asset_find_material(&a, "hair") == NULL);
	asset_release(&a);
	asset_release(&a);
}

static void expect_error(const char *text, int line, const char *word)
{
	const char *path = scratch_file("bad.asset", text);
	struct asset a;
	struct error err = ERROR_INIT;
	char prefix[600];

	CHECK(asset_load(path, &a, &err) == -1);
	if (line > 0)
		snprintf(prefix, sizeof(prefix), "%s:%d:", path, line);
	else
		snprintf(prefix, sizeof(prefix), "%s:", path);
	if (strncmp(err.msg, prefix, strlen(prefix)) || !strstr(err.msg, word)) {
		fprintf(stderr, "expected '%s ... %s', got '%s'\n", prefix, word, err.msg);
		test_failures_in_case++;
	}
	CHECK(a.materials == NULL && a.nmaterials == 0);
}

static void test_errors(void)
{
	expect_error("[asset]\nmesh = x.obj\n[material a]\ndifuse = x.png\n", 4, "unknown key 'difuse'");
	expect_error("[asset]\nmesh = x.obj\n[material a]\nrole = elf\n", 4, "unknown role 'elf'");
	expect_error("[material a]\nao = x.png\nao.channel = q\n", 3, "not r, g, b or a");
	expect_error("[material a]\ndiffuse.gamma = 2\n", 2, "unknown key 'diffuse.gamma'");
	expect_error("[asset]\nmesh = x.obj\n", 0, "no [material NAME] section");
	expect_error("[material a]\nrole = skin\n[material a]\n", 3, "given twice");
	expect_error("[asset]\nmesh = a.obj\n[asset]\n", 3, "second [asset]");
	expect_error("[props]\nx = 1\n", 1, "unknown section '[props]'");
	expect_error("mesh = x.obj\n", 1, "outside a section");
	expect_error("[asset]\nnonsense line\n", 2, "syntax error");
	expect_error("[asset]\nlevel = 3\n", 2, "unknown key 'level' in [asset]");
}

static void test_rig(void)
{
	const char *path = scratch_file("t.rig",
		"[sun]\ndirection = 0 2 0\ncolor = 1 1 1\nintensity = 4\n"
		"[ambient]\ncolor = 1 0.9 0.7\nintensity = 1.1\n");
	struct rig r;
	struct error err = ERROR_INIT;
	double e[3];
	const char *root = getenv("LIGHTABLE_ROOT");
	char shipped[4096];

	CHECK_OK(rig_load(path, &r, &err), &err);
	CHECK_NEAR(r.sun_direction[1], 1.0, 1e-12);	/* normalised */
	rig_ambient_irradiance(&r, e);
	CHECK_NEAR(e[1], 0.99, 1e-12);
	rig_sun_irradiance(&r, e);
	CHECK_NEAR(e[0], 4.0, 1e-12);

	path = scratch_file("bad.rig", "[sun]\ndirection = 0 0 0\n");
	error_clear(&err);
	CHECK(rig_load(path, &r, &err) == -1 && strstr(err.msg, "bad.rig:2:") && strstr(err.msg, "zero"));
	path = scratch_file("bad.rig", "[sun]\ndirection = 0 1 0\ncolor = 1 1 1\nintensity = 4\n[ambient]\ncolor = 1 1\n");
	error_clear(&err);
	CHECK(rig_load(path, &r, &err) == -1 && strstr(err.msg, "bad.rig:6:"));
	path = scratch_file("bad.rig", "[sun]\ndirection = 0 1 0\ncolor = 1 1 1\nintensity = 4\n");
	error_clear(&err);
	CHECK(rig_load(path, &r, &err) == -1 && strstr(err.msg, "missing [ambient] color"));

	/* the shipped rig: white sun, yellow-ish ambient, 4:1 in luminance */
	snprintf(shipped, sizeof(shipped), "%s/presets/rigs/sun_shadow.rig", root ? root : "..");
	error_clear(&err);
	CHECK_OK(rig_load(shipped, &r, &err), &err);
	{
		double s[3], a[3], ls, la;

		rig_sun_irradiance(&r, s);
		rig_ambient_irradiance(&r, a);
		ls = 0.2126 * s[0] + 0.7152 * s[1] + 0.0722 * s[2];
		la = 0.2126 * a[0] + 0.7152 * a[1] + 0.0722 * a[2];
		CHECK(s[0] == s[1] && s[1] == s[2]);
		CHECK(a[0] > a[1] && a[1] > a[2]);
		CHECK_NEAR(ls / la, 4.0, 0.05);
	}
}

int main(int argc, char **argv)
{
	static const struct test_case cases[] = { T(test_load), T(test_errors), T(test_rig) };
	int rc;

	scratch_open("test_asset");
	rc = test_main("asset", cases, (int)(sizeof(cases) / sizeof(cases[0])), argc, argv);
	scratch_close();
	return rc;
}
