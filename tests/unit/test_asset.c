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
#include "io/asset_expand.h"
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
		CHECK(!strcmp(m->maps[MAP_DIFFUSE].path, want));
		CHECK(m->maps[MAP_DIFFUSE].line == 7);
		CHECK(!strcmp(m->maps[MAP_DIFFUSE].colorspace, "sRGB"));
		CHECK(m->maps[MAP_DIFFUSE].colorspace_line == 10);
		CHECK(m->maps[MAP_DIFFUSE].channel == -1);
		CHECK(m->maps[MAP_AO].channel == 0);
		CHECK(m->maps[MAP_NORMAL].path[0] == '\0');
		CHECK(m->nparams == 1 && !strcmp(m->params[0].key, "wrap") &&
		      !strcmp(m->params[0].value, "0.2") && m->params[0].line == 11);
	}
	m = asset_find_material(&a, "shirt");
	CHECK(m && m->role == MATERIAL_CLOTH && !strcmp(m->maps[MAP_NORMAL].path, "/abs/shirt_nrm.png"));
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
	expect_error("[asset]\nunits_per_mm = 0\n[material a]\n", 2, "units_per_mm '0' is not a number");
	expect_error("[asset]\nunits_per_mm = cm\n[material a]\n", 2, "0.001 for metres");
	expect_error("[asset]\nunits_per_mm = 1e10\n[material a]\n", 2, "in [1e-9, 1e9]");
	expect_error("[material a]\nuv_flip = y\n", 2, "uv_flip 'y' is not none, u, v or uv");
}

/*
 * The mesh's unit, and uv_flip: every map of the material read mirrored
 * through its UV transform, v' = 1 - v, whatever order the keys came in.
 */
static void test_units_and_flip(void)
{
	const char *path = scratch_file("head.asset",
		"[asset]\nunits_per_mm = 0.05\n"
		"[material face]\nuv_flip = v\ndiffuse = col.png\nnormal = nrm.png\n"
		"[material eyes]\ndiffuse = eye.png\nuv_flip = uv\n"
		"[material teeth]\nuv_flip = none\ndiffuse = teeth.png\n");
	const struct asset_material *m;
	struct asset a;
	struct error err = ERROR_INIT;
	int k;

	CHECK_OK(asset_load(path, &a, &err), &err);
	CHECK(a.units_per_mm == 0.05 && a.units_per_mm_line == 2);
	m = asset_find_material(&a, "face");
	CHECK(m && m->uv_flip == ASSET_FLIP_V && m->uv_flip_line == 4);
	for (k = 0; m && k < ASSET_NMAPS; k++)	/* every map, named or not */
		CHECK(m->maps[k].scale[0] == 1.0f && m->maps[k].offset[0] == 0.0f &&
		      m->maps[k].scale[1] == -1.0f && m->maps[k].offset[1] == 1.0f);
	m = asset_find_material(&a, "eyes");
	CHECK(m && m->uv_flip == (ASSET_FLIP_U | ASSET_FLIP_V) && m->maps[MAP_DIFFUSE].scale[0] == -1.0f &&
	      m->maps[MAP_DIFFUSE].offset[0] == 1.0f && m->maps[MAP_DIFFUSE].scale[1] == -1.0f);
	m = asset_find_material(&a, "teeth");
	CHECK(m && m->uv_flip == 0 && m->maps[MAP_DIFFUSE].scale[1] == 1.0f && m->maps[MAP_DIFFUSE].offset[1] == 0.0f);
	asset_release(&a);
	/* without the key there is no unit: the renderer picks its default and says so */
	path = scratch_file("plain.asset", "[material a]\ndiffuse = x.png\n");
	CHECK_OK(asset_load(path, &a, &err), &err);
	CHECK(a.units_per_mm == 0.0 && a.units_per_mm_line == 0);
	asset_release(&a);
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
	/* incident light: 4 + 1.1 (0.2126 + 0.7152 * 0.9 + 0.0722 * 0.7) = 4.997502 */
	CHECK_NEAR(rig_incident_luminance(&r), 4.997502, 1e-9);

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

/*
 * Expansion: three asset materials over a mesh of four triangles in two
 * mesh materials (a: 0, 2; b: 1, 3) and one material the mesh lacks; the
 * diffuse map shared by 'a' and 'b' gets the union (all four), the normal
 * map only b's two.
 */
static void test_expand(void)
{
	const char *path = scratch_file("two.asset",
		"[material a]\ndiffuse = shared.png\n"
		"[material b]\ndiffuse = shared.png\nnormal = b_nrm.png\n"
		"[material ghost]\ndiffuse = ghost.png\n");
	struct mesh m;
	struct mesh_material mats[2];
	int32_t tri_material[4] = { 0, 1, 0, 1 };
	struct asset a;
	struct asset_expansion x;
	struct error err = ERROR_INIT;
	int i;

	memset(&m, 0, sizeof(m));
	memset(mats, 0, sizeof(mats));
	strcpy(mats[0].name, "a");
	strcpy(mats[1].name, "b");
	m.ntris = 4;
	m.tri_material = tri_material;
	m.nmaterials = 2;
	m.materials = mats;
	CHECK_OK(asset_load(path, &a, &err), &err);
	CHECK_OK(asset_expand(&a, &m, &x, &err), &err);
	if (err.code)
		return;
	CHECK(x.nmaterials == 3);
	CHECK(x.materials[0].in_mesh && x.materials[0].ntris == 2 && x.materials[0].mesh_material == 0);
	CHECK(x.materials[1].in_mesh && x.materials[1].ntris == 2);
	CHECK(!x.materials[2].in_mesh && x.materials[2].ntris == 0);
	for (i = 0; i < 4; i++)
		CHECK(x.tri_material[i] == tri_material[i]);
	CHECK(x.nmaps == 3);
	CHECK(x.maps[0].role == MAP_DIFFUSE && x.maps[0].ntris == 4 && x.maps[0].first_material == 0);
	CHECK(x.maps[1].role == MAP_NORMAL && x.maps[1].ntris == 2 && x.maps[1].tri_selected &&
	      x.maps[1].tri_selected[1] && !x.maps[1].tri_selected[0]);
	CHECK(x.maps[2].ntris == 0 && x.maps[2].first_material == 2);
	asset_expansion_release(&x);
	asset_expansion_release(&x);	/* idempotent */

	/* a mesh without materials: the one asset material is all of it */
	m.nmaterials = 0;
	m.materials = NULL;
	asset_release(&a);
	path = scratch_file("one.asset", "[material body]\ndiffuse = body.png\n");
	CHECK_OK(asset_load(path, &a, &err), &err);
	CHECK_OK(asset_expand(&a, &m, &x, &err), &err);
	CHECK(x.materials[0].in_mesh && x.materials[0].ntris == 4 && !x.materials[0].tri_selected);
	CHECK(x.maps[0].ntris == 4 && !x.maps[0].tri_selected);
	asset_expansion_release(&x);
	asset_release(&a);
}

/*
 * Packed and PBR maps: orm, metallic and roughness keys, orm.channels in
 * R G B A order, the default glTF/Unreal packing, the mistakes with their
 * line; and the role names every message lists, in enum order.
 */
static void test_packed(void)
{
	const char *path = scratch_file("pbr.asset",
		"[material body]\n"
		"diffuse = body_basecolor.png\n"
		"orm = body_orm.png\n"
		"orm.channels = roughness metallic ao\n"
		"metallic = body_metal.png\n"
		"roughness = body_rough.png\n"
		"[material visor]\n"
		"orm = visor_orm.png\n");
	struct asset a;
	struct error err = ERROR_INIT;
	struct map_packing def;
	char text[128], why[160];
	size_t used = 0;
	int k;

	CHECK_OK(asset_load(path, &a, &err), &err);
	if (a.nmaterials == 2) {
		const struct asset_map *orm = &a.materials[0].maps[MAP_ORM];

		CHECK(orm->packing.nchannels == 3 && orm->packing_line == 4);
		CHECK(map_packing_find(&orm->packing, MAP_AO) == 2 && map_packing_find(&orm->packing, MAP_METALLIC) == 1);
		CHECK(a.materials[0].maps[MAP_METALLIC].line == 5 && a.materials[0].maps[MAP_ROUGHNESS].line == 6);
		CHECK(a.materials[1].maps[MAP_ORM].packing.nchannels == 0);	/* the default applies */
	}
	asset_release(&a);
	map_packing_default(MAP_ORM, &def);
	map_packing_format(&def, text, sizeof(text));
	CHECK(!strcmp(text, "ao roughness metallic"));
	CHECK(map_packing_parse("- roughness metallic", &def, why, sizeof(why)) == 0 && def.channel[0] == MAP_ROLE_NONE);
	CHECK(map_packing_parse("ao normal", &def, why, sizeof(why)) == -1);	/* normals are three channels */
	CHECK(map_packing_parse("none none", &def, why, sizeof(why)) == -1 && strstr(why, "no channel"));
	CHECK(asset_load(scratch_file("bad.asset", "[material m]\ndiffuse.channels = ao\n"), &a, &err) == -1);
	CHECK(strstr(err.msg, "bad.asset:2:") && strstr(err.msg, "only a packed map (orm) has .channels"));
	error_clear(&err);
	CHECK(asset_load(scratch_file("bad2.asset", "[material m]\norm.channels = ao roughness diffuse\n"), &a, &err) == -1);
	CHECK(strstr(err.msg, "bad2.asset:2: orm.channels = ao roughness diffuse: 'diffuse' is not a data role"));
	for (k = 0; k < MAP_ROLE_COUNT; k++)
		used += (size_t)snprintf(text + used, sizeof(text) - used, "%s%s", k ? " " : "",
					 map_role_name((enum map_role)k));
	CHECK(!strcmp(text, map_role_names()));
	CHECK(map_role_is_packed(MAP_ORM) && map_role_is_data(MAP_ORM) && !map_role_is_packed(MAP_AO));
}

int main(int argc, char **argv)
{
	static const struct test_case cases[] = { T(test_load), T(test_errors), T(test_rig), T(test_expand),
						  T(test_packed), T(test_units_and_flip) };
	int rc;

	scratch_open("test_asset");
	rc = test_main("asset", cases, (int)(sizeof(cases) / sizeof(cases[0])), argc, argv);
	scratch_close();
	return rc;
}
