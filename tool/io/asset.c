/*
 * asset.c - the asset manifest loader (through ini_file.c for line numbers).
 *
 * Paths are resolved once, here, against the folder of the file that named
 * them, so every later stage opens them as given.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "io/asset.h"
#include "io/ini_file.h"

static const char *const role_names[] = { "default", "face", "skin", "hair", "cloth" };
#define NROLES (int)(sizeof(role_names) / sizeof(role_names[0]))

const char *material_role_name(enum material_role r)
{
	return (int)r >= 0 && (int)r < NROLES ? role_names[r] : "?";
}

int material_role_parse(const char *s, enum material_role *out)
{
	int i;

	for (i = 0; i < NROLES; i++) {
		if (!strcmp(s, role_names[i])) {
			*out = (enum material_role)i;
			return 0;
		}
	}
	return -1;
}

const struct asset_material *asset_find_material(const struct asset *a, const char *name)
{
	int i;

	for (i = 0; i < a->nmaterials; i++)
		if (!strcmp(a->materials[i].name, name))
			return &a->materials[i];
	return NULL;
}

/* 'rel' against the folder of 'base' into out; absolute paths stay. */
static int resolve_path(const char *base, const char *rel, char *out, size_t outsize)
{
	const char *slash = strrchr(base, '/');
	int n;

	if (rel[0] == '/' || !slash)
		n = snprintf(out, outsize, "%s", rel);
	else
		n = snprintf(out, outsize, "%.*s/%s", (int)(slash - base), base, rel);
	return n < 0 || (size_t)n >= outsize ? -1 : 0;
}

struct load_ctx {
	struct asset *a;
	int section;		/* 0 none, 1 [asset], 2 [material] */
	int seen_asset;
	struct error *err;
};

static int on_section(void *user, const char *name, int line, struct error *err)
{
	struct load_ctx *c = user;
	struct asset *a = c->a;

	if (!strcmp(name, "asset")) {
		if (c->seen_asset)
			return error_set(err, ERR_FORMAT, "%s:%d: second [asset] section", a->path, line);
		c->seen_asset = 1;
		c->section = 1;
		return 0;
	}
	if (!strncmp(name, "material", 8) && (name[8] == ' ' || name[8] == '\t')) {
		const char *mat = name + 9;
		struct asset_material *m, *grown;
		int i;

		while (*mat == ' ' || *mat == '\t')
			mat++;
		if (!*mat || strlen(mat) >= MESH_NAME_MAX)
			return error_set(err, ERR_FORMAT, "%s:%d: bad material name in '[%s]'",
					 a->path, line, name);
		if (asset_find_material(a, mat))
			return error_set(err, ERR_FORMAT, "%s:%d: material '%s' given twice",
					 a->path, line, mat);
		grown = realloc(a->materials, (size_t)(a->nmaterials + 1) * sizeof(*grown));
		if (!grown)
			return error_set(err, ERR_NOMEM, "%s: out of memory", a->path);
		a->materials = grown;
		m = &a->materials[a->nmaterials++];
		memset(m, 0, sizeof(*m));
		snprintf(m->name, sizeof(m->name), "%s", mat);
		for (i = 0; i < ASSET_NMAPS; i++) {
			m->maps[i].channel = -1;
			m->maps[i].scale[0] = m->maps[i].scale[1] = 1.0f;
		}
		m->line = line;
		c->section = 2;
		return 0;
	}
	return error_set(err, ERR_FORMAT,
			 "%s:%d: unknown section '[%s]' (expected [asset] or [material NAME])",
			 a->path, line, name);
}

static int asset_key(struct load_ctx *c, const char *key, const char *value, int line,
		     struct error *err)
{
	struct asset *a = c->a;

	if (!strcmp(key, "name")) {
		if (!*value || strlen(value) >= sizeof(a->name))
			return error_set(err, ERR_FORMAT, "%s:%d: bad asset name '%s'", a->path, line, value);
		snprintf(a->name, sizeof(a->name), "%s", value);
		return 0;
	}
	if (!strcmp(key, "mesh")) {
		if (!*value || resolve_path(a->path, value, a->mesh, sizeof(a->mesh)))
			return error_set(err, ERR_FORMAT, "%s:%d: bad mesh path '%s'", a->path, line, value);
		a->mesh_line = line;
		return 0;
	}
	if (!strcmp(key, "units_per_mm")) {
		double v;

		/* 1e-9 (a mesh in 1000 km units) to 1e9 (in picometres): beyond, no scale is meant */
		if (ini_parse_numbers(value, &v, 1) || !(v >= 1e-9 && v <= 1e9))
			return error_set(err, ERR_FORMAT,
					 "%s:%d: units_per_mm '%s' is not a number of mesh units per millimetre "
					 "in [1e-9, 1e9] (0.001 for metres, 0.1 for centimetres, 1 for millimetres)",
					 a->path, line, value);
		a->units_per_mm = v;
		a->units_per_mm_line = line;
		return 0;
	}
	return error_set(err, ERR_FORMAT, "%s:%d: unknown key '%s' in [asset] (name, mesh, units_per_mm)",
			 a->path, line, key);
}

static int map_kind(const char *s, size_t len)
{
	int i;

	for (i = 0; i < ASSET_NMAPS; i++)
		if (strlen(map_role_name((enum map_role)i)) == len && !strncmp(s, map_role_name((enum map_role)i), len))
			return i;
	return -1;
}

static int map_key(struct load_ctx *c, struct asset_map *map, enum map_role role, const char *sub,
		   const char *key, const char *value, int line, struct error *err)
{
	const char *path = c->a->path;

	if (!sub) {
		if (!*value || resolve_path(path, value, map->path, sizeof(map->path)))
			return error_set(err, ERR_FORMAT, "%s:%d: bad path '%s' for '%s'",
					 path, line, value, key);
		map->line = line;
		return 0;
	}
	if (!strcmp(sub, "channel")) {
		static const char channels[] = "rgba";
		const char *p = strchr(channels, value[0]);

		if (!value[0] || value[1] || !p)
			return error_set(err, ERR_FORMAT, "%s:%d: channel '%s' for '%s' is not r, g, b or a",
					 path, line, value, key);
		map->channel = (int)(p - channels);
		return 0;
	}
	if (!strcmp(sub, "channels")) {
		char why[160];

		if (!map_role_is_packed(role))
			return error_set(err, ERR_FORMAT,
					 "%s:%d: '%s': only a packed map (orm) has .channels; use %s.channel for one channel",
					 path, line, key, map_role_name(role));
		if (map_packing_parse(value, &map->packing, why, sizeof(why)))
			return error_set(err, ERR_FORMAT, "%s:%d: %s = %s: %s", path, line, key, value, why);
		map->packing_line = line;
		return 0;
	}
	if (!strcmp(sub, "colorspace")) {
		if (!*value || strlen(value) >= sizeof(map->colorspace))
			return error_set(err, ERR_FORMAT, "%s:%d: bad colour space name '%s'",
					 path, line, value);
		snprintf(map->colorspace, sizeof(map->colorspace), "%s", value);
		map->colorspace_line = line;
		return 0;
	}
	return error_set(err, ERR_FORMAT,
			 "%s:%d: unknown key '%s' (a map takes .channel, .colorspace; a packed map .channels)",
			 path, line, key);
}

static int material_key(struct load_ctx *c, const char *key, const char *value, int line,
			struct error *err)
{
	struct asset *a = c->a;
	struct asset_material *m = &a->materials[a->nmaterials - 1];
	const char *dot = strchr(key, '.');
	int kind = map_kind(key, dot ? (size_t)(dot - key) : strlen(key)), i;

	if (kind >= 0)
		return map_key(c, &m->maps[kind], (enum map_role)kind, dot ? dot + 1 : NULL, key, value,
			       line, err);
	if (!strcmp(key, "role")) {
		if (material_role_parse(value, &m->role))
			return error_set(err, ERR_FORMAT,
					 "%s:%d: unknown role '%s' (face, skin, hair, cloth, default)",
					 a->path, line, value);
		m->role_given = 1;
		return 0;
	}
	if (!strcmp(key, "model")) {
		if (!*value || strlen(value) >= sizeof(m->model))
			return error_set(err, ERR_FORMAT, "%s:%d: bad model name '%s'", a->path, line, value);
		snprintf(m->model, sizeof(m->model), "%s", value);
		m->model_line = line;
		return 0;
	}
	if (!strcmp(key, "uv_flip")) {
		static const char *const flips[] = { "none", "u", "v", "uv" };

		for (i = 0; i < 4; i++)
			if (!strcmp(value, flips[i])) {
				m->uv_flip = i;		/* bit 0: u, bit 1: v */
				m->uv_flip_line = line;
				return 0;
			}
		return error_set(err, ERR_FORMAT, "%s:%d: uv_flip '%s' is not none, u, v or uv", a->path,
				 line, value);
	}
	if (!strncmp(key, "model.", 6) && key[6]) {
		struct asset_param *p, *grown;

		if (strlen(key + 6) >= sizeof(p->key) || strlen(value) >= sizeof(p->value))
			return error_set(err, ERR_FORMAT, "%s:%d: '%s' is too long", a->path, line, key);
		grown = realloc(m->params, (size_t)(m->nparams + 1) * sizeof(*grown));
		if (!grown)
			return error_set(err, ERR_NOMEM, "%s: out of memory", a->path);
		m->params = grown;
		p = &m->params[m->nparams++];
		snprintf(p->key, sizeof(p->key), "%s", key + 6);
		snprintf(p->value, sizeof(p->value), "%s", value);
		p->line = line;
		return 0;
	}
	{
		char known[320] = "role, model, model.*, uv_flip";
		for (i = 0; i < ASSET_NMAPS; i++) {
			strcat(known, ", ");
			strcat(known, map_role_name((enum map_role)i));
		}
		return error_set(err, ERR_FORMAT, "%s:%d: unknown key '%s' in [material %s] (%s)",
				 a->path, line, key, m->name, known);
	}
}

static int on_key(void *user, const char *section, const char *key, const char *value,
		  int line, struct error *err)
{
	struct load_ctx *c = user;

	if (c->section == 1)
		return asset_key(c, key, value, line, err);
	if (c->section == 2)
		return material_key(c, key, value, line, err);
	return error_set(err, ERR_FORMAT, "%s:%d: key '%s' outside a section ([asset] or [material NAME])",
			 c->a->path, line, key);
}

static void default_name(struct asset *a, const char *path)
{
	const char *base = strrchr(path, '/');
	const char *dot;

	base = base ? base + 1 : path;
	dot = strrchr(base, '.');
	snprintf(a->name, sizeof(a->name), "%.*s", dot && dot != base ? (int)(dot - base) : (int)strlen(base),
		 base);
}

/*
 * A flip of u reads the map at 1 - u: with uv' = offset + scale * uv,
 * 1 - uv' = (1 - offset) + (-scale) * uv, so the flip is one more
 * transform on top of the map's own, whatever key order gave them.
 */
static void apply_uv_flip(struct asset_material *m)
{
	int k, axis;

	for (k = 0; k < ASSET_NMAPS; k++)
		for (axis = 0; axis < 2; axis++)
			if (m->uv_flip & (1 << axis)) {
				m->maps[k].offset[axis] = 1.0f - m->maps[k].offset[axis];
				m->maps[k].scale[axis] = -m->maps[k].scale[axis];
			}
}

int asset_load(const char *path, struct asset *a, struct error *err)
{
	static const struct ini_callbacks cb = { on_section, on_key };
	struct load_ctx c;
	int i;

	memset(a, 0, sizeof(*a));
	memset(&c, 0, sizeof(c));
	if (strlen(path) >= sizeof(a->path))
		return error_set(err, ERR_INVALID, "path '%s' is too long", path);
	snprintf(a->path, sizeof(a->path), "%s", path);
	snprintf(a->named_in, sizeof(a->named_in), "%s", path);
	c.a = a;
	c.err = err;
	if (ini_file_parse(path, &cb, &c, err))
		goto fail;
	if (a->nmaterials == 0) {
		error_set(err, ERR_FORMAT, "%s: no [material NAME] section", path);
		goto fail;
	}
	if (!a->name[0])
		default_name(a, path);
	for (i = 0; i < a->nmaterials; i++)
		apply_uv_flip(&a->materials[i]);
	return 0;
fail:
	asset_release(a);
	return -1;
}

int asset_from_mesh(const char *mesh_path, const struct mesh *m, struct asset *a,
		    struct error *err)
{
	int i, k;

	memset(a, 0, sizeof(*a));
	if (strlen(mesh_path) >= sizeof(a->path))
		return error_set(err, ERR_INVALID, "path '%s' is too long", mesh_path);
	snprintf(a->path, sizeof(a->path), "%s", mesh_path);
	snprintf(a->mesh, sizeof(a->mesh), "%s", mesh_path);
	snprintf(a->named_in, sizeof(a->named_in), "%s", m->mtl_path[0] ? m->mtl_path : mesh_path);
	default_name(a, mesh_path);
	a->nmaterials = m->nmaterials > 0 ? m->nmaterials : 1;
	a->materials = calloc((size_t)a->nmaterials, sizeof(*a->materials));
	if (!a->materials) {
		a->nmaterials = 0;
		return error_set(err, ERR_NOMEM, "%s: out of memory", mesh_path);
	}
	for (i = 0; i < a->nmaterials; i++) {
		struct asset_material *mat = &a->materials[i];
		const struct mesh_material *mm = i < m->nmaterials ? &m->materials[i] : NULL;

		for (k = 0; k < ASSET_NMAPS; k++) {
			mat->maps[k].channel = -1;
			mat->maps[k].scale[0] = mat->maps[k].scale[1] = 1.0f;
		}
		if (!mm) {
			snprintf(mat->name, sizeof(mat->name), "default");
			continue;
		}
		snprintf(mat->name, sizeof(mat->name), "%s", mm->name);
		mat->has_kd = mm->has_kd;
		memcpy(mat->kd, mm->kd, sizeof(mat->kd));
		for (k = 0; k < ASSET_NMAPS; k++) {
			const struct mesh_map *src = &mm->maps[k];
			struct asset_map *dst = &mat->maps[k];

			if (!src->path[0])
				continue;
			if (resolve_path(mesh_path, src->path, dst->path, sizeof(dst->path))) {
				asset_release(a);
				return error_set(err, ERR_FORMAT, "%s: map path '%s' is too long", mesh_path,
						 src->path);
			}
			dst->line = src->line;
			memcpy(dst->scale, src->scale, sizeof(dst->scale));
			memcpy(dst->offset, src->offset, sizeof(dst->offset));
		}
	}
	return 0;
}

void asset_release(struct asset *a)
{
	int i;

	if (!a)
		return;
	for (i = 0; i < a->nmaterials; i++)
		free(a->materials[i].params);
	free(a->materials);
	a->materials = NULL;
	a->nmaterials = 0;
}
