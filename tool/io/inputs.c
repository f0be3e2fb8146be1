/*
 * inputs.c - PATHs to the files a check reads (inputs.h).
 *
 * A folder is walked in name order (hidden entries and symlinked folders
 * skipped, so a link loop cannot recurse); an asset or mesh goes through
 * input_asset_open() and asset_expand(), one entry per expanded map, and
 * so do the assets and OBJ meshes a folder holds, before its images.
 */
#define _GNU_SOURCE
#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include "core/fsutil.h"
#include "core/grow.h"
#include "io/inputs.h"
#include "io/mesh_io.h"

#define FOLDER_DEPTH_MAX 32

/* The image formats maps come in (the ones OpenImageIO reads that art teams use). */
static const char *const image_exts[] = {
	"png", "jpg", "jpeg", "tga", "tif", "tiff", "exr", "psd", "bmp", "hdr", "dds", "webp"
};
static const char *const mesh_exts[] = { "obj", "ply", "off", "stl", "om" };

#define NELEM(a) ((int)(sizeof(a) / sizeof((a)[0])))

/* Copies as much of src as fits (paths here are bounded by ASSET_PATH_MAX). */
static void copy(char *dst, size_t size, const char *src)
{
	size_t n = strlen(src);

	if (n >= size)
		n = size - 1;
	memcpy(dst, src, n);
	dst[n] = '\0';
}

static const char *extension(const char *path)
{
	const char *slash = strrchr(path, '/'), *dot = strrchr(path, '.');

	return dot && (!slash || dot > slash) && dot[1] ? dot + 1 : "";
}

static int in_list(const char *ext, const char *const *list, int n)
{
	int i;

	for (i = 0; i < n; i++)
		if (!strcasecmp(ext, list[i]))
			return 1;
	return 0;
}

enum input_kind input_kind_of(const char *path)
{
	const char *ext = extension(path);
	struct stat st;

	if (stat(path, &st) == 0 && S_ISDIR(st.st_mode))
		return INPUT_FOLDER;
	if (in_list(ext, image_exts, NELEM(image_exts)))
		return INPUT_IMAGE;
	if (!strcasecmp(ext, "asset"))
		return INPUT_ASSET;
	if (in_list(ext, mesh_exts, NELEM(mesh_exts)))
		return INPUT_MESH;
	return INPUT_OTHER;
}

const char *input_image_extensions(void)
{
	return "png, jpg, jpeg, tga, tif, tiff, exr, psd, bmp, hdr, dds, webp";
}

/* ---- reading through the source -------------------------------------- */

/* Makes path readable; err holds only the reason ("No such file or directory"). */
static int fetch(const struct input_source *src, const char *path, int is_mesh, struct error *err)
{
	struct stat st;

	if (src && src->fetch)
		return src->fetch(src->ctx, path, is_mesh, err);
	if (stat(path, &st) != 0)
		return error_set(err, ERR_IO, "%s", strerror(errno));
	if (S_ISDIR(st.st_mode))
		return error_set(err, ERR_IO, "Is a directory");
	return 0;
}

/* ---- entries ------------------------------------------------------------ */

static struct input_file *add_file(struct input_set *set, const char *path, struct error *err)
{
	struct input_file *f;

	if (set->nfiles == set->capfiles) {
		int cap = set->capfiles ? 2 * set->capfiles : 16;
		struct input_file *grown = realloc(set->files, (size_t)cap * sizeof(*grown));

		if (!grown) {
			error_set(err, ERR_NOMEM, "out of memory listing '%s'", path);
			return NULL;
		}
		set->files = grown;
		set->capfiles = cap;
	}
	f = &set->files[set->nfiles++];
	memset(f, 0, sizeof(*f));
	copy(f->path, sizeof(f->path), path);
	f->role = MAP_ROLE_NONE;
	f->material_role = MATERIAL_ROLE_NONE;
	f->asset = f->material = f->mesh = -1;
	f->channel = -1;
	f->ao.channel = f->metallic.channel = -1;
	return f;
}

/* An entry that only reports a problem. */
static int add_error(struct input_set *set, const char *path, const struct error *e, struct error *err)
{
	struct input_file *f = add_file(set, path, err);

	if (!f)
		return -1;
	f->error = *e;
	if (!f->error.code)
		f->error.code = ERR_FORMAT;
	return 0;
}

static int add_image(struct input_set *set, const char *path, struct error *err)
{
	struct input_file *f = add_file(set, path, err);

	if (!f)
		return -1;
	f->mesh = set->cli_mesh;
	f->tri_selected = set->cli_selected;
	copy(f->note, sizeof(f->note), set->cli_note);
	if (set->opt.ao) {
		copy(f->ao.path, sizeof(f->ao.path), set->opt.ao);
		f->ao.role = MAP_AO;
		f->ao.channel = 0;
		snprintf(f->ao.source, sizeof(f->ao.source), "--ao");
	}
	return 0;
}

static int compare_names(const void *a, const void *b)
{
	return strcmp(*(char *const *)a, *(char *const *)b);
}

/* A folder's files, by kind, in walk order (name order, depth first). */
struct folder_files {
	char **images, **assets, **meshes;
	int nimages, nassets, nmeshes;
	size_t capimages, capassets, capmeshes;
};

static int push_name(char ***v, int *n, size_t *cap, char *name)
{
	if (array_grow((void **)v, cap, (size_t)*n + 1, sizeof(**v)))
		return -1;
	(*v)[(*n)++] = name;
	return 0;
}

static void folder_files_release(struct folder_files *ff)
{
	int i;

	for (i = 0; i < ff->nimages; i++)
		free(ff->images[i]);
	for (i = 0; i < ff->nassets; i++)
		free(ff->assets[i]);
	for (i = 0; i < ff->nmeshes; i++)
		free(ff->meshes[i]);
	free(ff->images);
	free(ff->assets);
	free(ff->meshes);
	memset(ff, 0, sizeof(*ff));
}

/*
 * The images, .asset manifests and OBJ meshes below dir into ff (a mesh
 * in another format names no maps: it is left out).  A folder that
 * cannot be opened is an entry's error.
 */
static int walk_folder(struct input_set *set, const char *dir, int depth, struct folder_files *ff,
		       struct error *err)
{
	DIR *d = opendir(dir);
	struct dirent *e;
	char **names = NULL;
	int n = 0, i, rc = 0;
	size_t cap = 0, dlen = strlen(dir);

	if (!d) {
		struct error why = ERROR_INIT;

		error_set(&why, ERR_IO, "cannot open folder '%s': %s", dir, strerror(errno));
		return add_error(set, dir, &why, err);
	}
	while ((e = readdir(d)) != NULL) {
		char *name;

		if (e->d_name[0] == '.')
			continue;
		if (asprintf(&name, "%s%s%s", dir, dlen && dir[dlen - 1] == '/' ? "" : "/", e->d_name) < 0 ||
		    push_name(&names, &n, &cap, name)) {
			rc = error_set(err, ERR_NOMEM, "out of memory listing '%s'", dir);
			break;
		}
	}
	closedir(d);
	if (!rc)
		qsort(names, (size_t)n, sizeof(*names), compare_names);
	for (i = 0; i < n; i++) {
		struct stat lst;
		enum input_kind kind;
		char *keep = NULL;

		if (rc || lstat(names[i], &lst) != 0) {
			free(names[i]);
			continue;
		}
		if (S_ISDIR(lst.st_mode)) {	/* a symlink to a folder is lstat'ed as a link: skipped */
			if (depth < FOLDER_DEPTH_MAX)
				rc = walk_folder(set, names[i], depth + 1, ff, err);
			free(names[i]);
			continue;
		}
		kind = input_kind_of(names[i]);
		if (kind == INPUT_IMAGE)
			rc = push_name(&ff->images, &ff->nimages, &ff->capimages, keep = names[i]);
		else if (kind == INPUT_ASSET)
			rc = push_name(&ff->assets, &ff->nassets, &ff->capassets, keep = names[i]);
		else if (kind == INPUT_MESH && !strcasecmp(extension(names[i]), "obj"))
			rc = push_name(&ff->meshes, &ff->nmeshes, &ff->capmeshes, keep = names[i]);
		if (rc) {
			rc = error_set(err, ERR_NOMEM, "out of memory listing '%s'", dir);
			keep = NULL;
		}
		if (!keep)
			free(names[i]);
	}
	free(names);
	return rc;
}

/* ---- assets --------------------------------------------------------------- */

static int add_problem(struct input_asset *a, const char *path, const struct error *e, struct error *err)
{
	struct input_problem *grown = realloc(a->problems, (size_t)(a->nproblems + 1) * sizeof(*grown));

	if (!grown)
		return error_set(err, ERR_NOMEM, "'%s': out of memory", a->path);
	a->problems = grown;
	copy(a->problems[a->nproblems].path, sizeof(a->problems[0].path), path);
	a->problems[a->nproblems++].err = *e;
	return 0;
}

/* "skin, face, hairs" */
static void material_names(const struct mesh *m, char *out, size_t size)
{
	size_t used = 0;
	int i;

	out[0] = '\0';
	for (i = 0; i < m->nmaterials && used + 1 < size; i++) {
		int n = snprintf(out + used, size - used, "%s%s", i ? ", " : "", m->materials[i].name);

		if (n < 0)
			break;
		used += (size_t)n < size - used ? (size_t)n : size - used - 1;
	}
	if (!m->nmaterials)
		snprintf(out, size, "none");
}

static int has_any_map(const struct asset *as)
{
	int i, k;

	for (i = 0; i < as->nmaterials; i++)
		for (k = 0; k < ASSET_NMAPS; k++)
			if (as->materials[i].maps[k].path[0])
				return 1;
	return 0;
}

static int file_exists(const char *path)
{
	struct stat st;

	return stat(path, &st) == 0;
}

/* A bare mesh: the mesh itself, and an asset of the maps its MTL names. */
static int open_mesh_asset(const char *path, const struct input_source *src, struct input_asset *out,
			   struct error *err)
{
	struct error why = ERROR_INIT;

	if (src && src->fetch && fetch(src, path, 1, &why))
		return error_set(err, why.code, "cannot open '%s': %s", path, why.msg);
	if (mesh_read(path, &out->mesh, err))
		return -1;
	out->has_mesh = 1;
	out->names_no_map = 1;	/* until its MTL names one */
	if (strcasecmp(extension(path), "obj"))
		return error_set(err, ERR_FORMAT,
				 "'%s' carries no materials or maps (only an OBJ names an MTL): name its maps in an .asset",
				 path);
	if (!out->mesh.mtl_path[0])
		return error_set(err, ERR_FORMAT,
				 "'%s' names no MTL file (no mtllib line), so no maps to check: name its maps in an .asset",
				 path);
	out->names_no_map = 0;	/* an MTL that is not there names maps we cannot know */
	if (out->mesh.mtl_missing && !file_exists(out->mesh.mtl_path))
		return error_set(err, ERR_IO, "cannot open the MTL file '%s' that '%s' names: %s",
				 out->mesh.mtl_path, path, strerror(ENOENT));
	if (out->mesh.mtl_missing)
		return error_set(err, ERR_IO, "cannot open one of the MTL files that '%s' names (mtllib)", path);
	if (asset_from_mesh(path, &out->mesh, &out->asset, err))
		return -1;
	out->names_no_map = !has_any_map(&out->asset);
	if (out->names_no_map)
		return error_set(err, ERR_FORMAT,
				 "'%s' (the MTL of '%s') names no texture map (map_Kd, map_Bump or norm, map_Ks, map_d, map_Pm, map_Pr)",
				 out->mesh.mtl_path, path);
	return 0;
}

static int open_manifest(const char *path, const struct input_source *src, struct input_asset *out,
			 struct error *err)
{
	struct asset *as = &out->asset;
	struct error why = ERROR_INIT;

	if (fetch(src, path, 0, &why))
		return error_set(err, why.code, "cannot open '%s': %s", path, why.msg);
	if (asset_load(path, as, err))
		return -1;
	if (!as->mesh[0])
		return 0;
	if (fetch(src, as->mesh, 1, &why)) {
		struct error e = ERROR_INIT;

		error_set(&e, why.code, "%s:%d: cannot open mesh '%s': %s", path, as->mesh_line, as->mesh,
			  why.msg);
		return add_problem(out, as->mesh, &e, err);
	}
	if (mesh_read(as->mesh, &out->mesh, &why)) {
		struct error e = ERROR_INIT;

		error_set(&e, why.code, "%s:%d: %s", path, as->mesh_line, why.msg);
		return add_problem(out, as->mesh, &e, err);
	}
	out->has_mesh = 1;
	return 0;
}

int input_asset_open(const char *path, const struct input_source *src, struct input_asset *out,
		     struct error *err)
{
	int i, rc;

	memset(out, 0, sizeof(*out));
	copy(out->path, sizeof(out->path), path);
	if (input_kind_of(path) == INPUT_MESH)
		rc = open_mesh_asset(path, src, out, err);
	else
		rc = open_manifest(path, src, out, err);
	if (!rc)
		rc = asset_expand(&out->asset, out->has_mesh ? &out->mesh : NULL, &out->x, err);
	for (i = 0; !rc && out->has_mesh && i < out->x.nmaterials; i++) {
		const struct expanded_material *em = &out->x.materials[i];
		struct error e = ERROR_INIT;
		char names[512];

		if (em->in_mesh)
			continue;
		material_names(&out->mesh, names, sizeof(names));
		error_set(&e, ERR_NOTFOUND, "%s:%d: material '%s' is not in mesh '%s' (its materials: %s)",
			  path, em->am->line, em->am->name, out->asset.mesh, names);
		rc = add_problem(out, path, &e, err);
	}
	if (rc)
		input_asset_release(out);
	return rc;
}

void input_asset_release(struct input_asset *a)
{
	if (!a)
		return;
	asset_expansion_release(&a->x);
	asset_release(&a->asset);
	mesh_release(&a->mesh);
	free(a->problems);
	a->problems = NULL;
	a->nproblems = 0;
	a->has_mesh = 0;
}

int input_asset_find_map(const struct input_asset *a, const char *path)
{
	char want[ASSET_PATH_MAX], have[ASSET_PATH_MAX];
	int i;

	if (path_normalize(path, want, sizeof(want)))
		return -1;
	for (i = 0; i < a->x.nmaps; i++)
		if (!path_normalize(a->x.maps[i].map->path, have, sizeof(have)) && !strcmp(want, have))
			return i;
	return -1;
}

/* "drake.asset:7" */
static void named_at(const struct asset *as, int line, char *out, size_t size)
{
	snprintf(out, size, "%s:%d", as->named_in, line);
}

/* The AO or metalness a colour map of material am is checked against. */
static void companion(const struct asset *as, const struct asset_material *am, enum map_role want,
		      struct input_companion *c)
{
	const struct asset_map *own = &am->maps[want], *orm = &am->maps[MAP_ORM];
	struct map_packing p;
	int ch;

	memset(c, 0, sizeof(*c));
	c->channel = -1;
	if (own->path[0]) {
		copy(c->path, sizeof(c->path), own->path);
		c->role = want;
		c->channel = own->channel >= 0 ? own->channel : 0;
		copy(c->colorspace, sizeof(c->colorspace), own->colorspace);
		snprintf(c->source, sizeof(c->source), "asset %s map", map_role_name(want));
		return;
	}
	if (!orm->path[0])
		return;
	if (orm->packing.nchannels)
		p = orm->packing;
	else
		map_packing_default(MAP_ORM, &p);
	ch = map_packing_find(&p, want);
	if (ch < 0)
		return;
	copy(c->path, sizeof(c->path), orm->path);
	c->role = MAP_ORM;
	c->channel = ch;
	c->packing = p;
	if (orm->packing_line)
		named_at(as, orm->packing_line, c->packing_from, sizeof(c->packing_from));
	snprintf(c->source, sizeof(c->source), "asset orm map (%c)", "RGBA"[ch]);
}

/* The material that stands for the asset in a cast: skin, else face; -1. */
static int cast_material(const struct asset *as)
{
	int i;

	for (i = 0; i < as->nmaterials; i++)
		if (as->materials[i].role_given && as->materials[i].role == MATERIAL_SKIN)
			return i;
	for (i = 0; i < as->nmaterials; i++)
		if (as->materials[i].role_given && as->materials[i].role == MATERIAL_FACE)
			return i;
	return -1;
}

/*
 * "chars/drake/../../maps/x.png" as "maps/x.png" (what git status and a
 * file browser show) when both name the same file; as given otherwise (a
 * symlinked folder on the way, a file not there yet).
 */
static void shown_path(const char *path, char *out, size_t size)
{
	char norm[ASSET_PATH_MAX];
	struct stat a, b;

	if (path_normalize(path, norm, sizeof(norm)) || stat(path, &a) != 0 || stat(norm, &b) != 0 ||
	    a.st_dev != b.st_dev || a.st_ino != b.st_ino)
		return;	/* out keeps the path as given */
	copy(out, size, norm);
}

static int add_asset_map(struct input_set *set, int ai, int mi, struct error *err)
{
	const struct input_asset *ia = &set->assets[ai];
	const struct asset *as = &ia->asset;
	const struct expanded_map *em = &ia->x.maps[mi];
	const struct asset_material *am = &as->materials[em->first_material];
	const struct asset_map *map = em->map;
	struct input_file *f = add_file(set, map->path, err);
	struct error why = ERROR_INIT;

	if (!f)
		return -1;
	f->role = em->role;
	f->material_role = am->role_given ? am->role : MATERIAL_ROLE_NONE;
	f->asset = ai;
	f->material = em->first_material;
	if (ia->has_mesh && em->ntris > 0) {
		f->mesh = ai;
		f->tri_selected = em->tri_selected;
	}
	f->channel = map_role_is_packed(em->role) ? -1 : map->channel;
	if (map->colorspace[0]) {
		copy(f->colorspace, sizeof(f->colorspace), map->colorspace);
		named_at(as, map->colorspace_line, f->colorspace_from, sizeof(f->colorspace_from));
	}
	if (map->packing.nchannels) {
		f->packing = map->packing;
		named_at(as, map->packing_line, f->packing_from, sizeof(f->packing_from));
	}
	if (em->role == MAP_DIFFUSE || em->role == MAP_SPECULAR) {
		companion(as, am, MAP_AO, &f->ao);
		companion(as, am, MAP_METALLIC, &f->metallic);
	}
	f->cast = em->role == MAP_DIFFUSE && em->first_material == cast_material(as);
	if (fetch(set->opt.source, map->path, 0, &why))
		error_set(&f->error, why.code ? why.code : ERR_IO, "%s:%d: cannot open %s map '%s': %s",
			  as->named_in, map->line, map_role_name(em->role), map->path, why.msg);
	else
		shown_path(map->path, f->path, sizeof(f->path));	/* f->path holds map->path */
	if (f->ao.path[0])
		shown_path(f->ao.path, f->ao.path, sizeof(f->ao.path));
	if (f->metallic.path[0])
		shown_path(f->metallic.path, f->metallic.path, sizeof(f->metallic.path));
	return 0;
}

static int grow_assets(struct input_set *set, struct error *err)
{
	if (set->nassets == set->capassets) {
		int cap = set->capassets ? 2 * set->capassets : 4;
		struct input_asset *grown = realloc(set->assets, (size_t)cap * sizeof(*grown));

		if (!grown)
			return error_set(err, ERR_NOMEM, "out of memory");
		set->assets = grown;
		set->capassets = cap;
	}
	return 0;
}

/* The problems of an asset that concern the kept maps (all of them when keep is NULL). */
static int add_problems(struct input_set *set, const struct input_asset *ia, struct error *err)
{
	int i;

	for (i = 0; i < ia->nproblems; i++)
		if (add_error(set, ia->problems[i].path, &ia->problems[i].err, err))
			return -1;
	return 0;
}

/*
 * found_in_folder: a mesh found in a folder walk, not named, that names no
 * map (no MTL, or one without maps) is just a mesh: left out, no error.
 */
static int add_asset(struct input_set *set, const char *path,
		     int (*keep)(const char *map_path, void *ctx), void *ctx, int found_in_folder,
		     struct error *err)
{
	struct input_asset *ia;
	struct error why = ERROR_INIT;
	int i, ai, kept = 0;

	if (grow_assets(set, err))
		return -1;
	ia = &set->assets[set->nassets];
	if (input_asset_open(path, set->opt.source, ia, &why)) {
		if (why.code == ERR_NOMEM)
			return error_set(err, why.code, "%s", why.msg);
		if (found_in_folder && ia->names_no_map)
			return 0;
		return keep ? 0 : add_error(set, path, &why, err);
	}
	ai = set->nassets++;
	for (i = 0; keep && i < ia->x.nmaps; i++)
		kept += keep(ia->x.maps[i].map->path, ctx) != 0;
	if (keep && !kept)
		return 0;
	if (add_problems(set, &set->assets[ai], err))
		return -1;
	for (i = 0; i < set->assets[ai].x.nmaps; i++)
		if ((!keep || keep(set->assets[ai].x.maps[i].map->path, ctx)) && add_asset_map(set, ai, i, err))
			return -1;
	return 0;
}

/* ---- the set ------------------------------------------------------------- */

int inputs_init(struct input_set *set, const struct input_options *opt, struct error *err)
{
	struct input_asset *ia;
	const struct mesh *m;
	int i;

	memset(set, 0, sizeof(*set));
	set->opt = *opt;
	set->cli_mesh = -1;
	if (!opt->mesh) {
		if (opt->nmaterials)
			return error_set(err, ERR_INVALID, "--material needs --mesh (the mesh whose materials it names)");
		return 0;
	}
	if (grow_assets(set, err))
		return -1;
	ia = &set->assets[0];
	memset(ia, 0, sizeof(*ia));
	copy(ia->path, sizeof(ia->path), opt->mesh);
	if (opt->source && opt->source->fetch) {
		struct error why = ERROR_INIT;

		if (fetch(opt->source, opt->mesh, 1, &why))
			return error_set(err, why.code, "cannot open '%s' (--mesh): %s", opt->mesh, why.msg);
	}
	if (mesh_read(opt->mesh, &ia->mesh, err))
		return -1;
	ia->has_mesh = 1;
	set->nassets = 1;
	set->cli_mesh = 0;
	m = &ia->mesh;
	if (opt->nmaterials) {
		set->cli_selected = calloc(m->ntris ? m->ntris : 1, 1);
		if (!set->cli_selected)
			return error_set(err, ERR_NOMEM, "'%s': out of memory", opt->mesh);
	}
	for (i = 0; i < opt->nmaterials; i++) {
		int idx = mesh_find_material(m, opt->materials[i]);
		size_t t;

		if (idx < 0) {
			char names[512];

			material_names(m, names, sizeof(names));
			return error_set(err, ERR_INVALID, "--material '%s': mesh '%s' has no such material (its materials: %s)",
					 opt->materials[i], opt->mesh, names);
		}
		for (t = 0; t < m->ntris; t++)
			if (m->tri_material && m->tri_material[t] == idx)
				set->cli_selected[t] = 1;
	}
	if (!opt->nmaterials && m->nmaterials > 1) {
		char names[400];

		material_names(m, names, sizeof(names));
		snprintf(set->cli_note, sizeof(set->cli_note),
			 "coverage, AO and pairing use the UVs of all %d materials of '%s' (%s); --material NAME keeps one",
			 m->nmaterials, opt->mesh, names);
	}
	return 0;
}

/* The same file (both there): one inode. */
static int same_file(const struct stat *a, const char *path)
{
	struct stat b;

	return stat(path, &b) == 0 && a->st_dev == b.st_dev && a->st_ino == b.st_ino;
}

/* Whether entries [from, set->nfiles) list the file st is. */
static int listed_since(const struct input_set *set, int from, const struct stat *st)
{
	int i;

	for (i = from; i < set->nfiles; i++)
		if (!set->files[i].error.code && same_file(st, set->files[i].path))
			return 1;
	return 0;
}

/*
 * A folder as its owner keeps it: its .asset manifests first, then its
 * OBJ meshes whose MTL names maps (not one an asset of the folder already
 * uses), each as if named; then every image none of them lists, by its
 * name's role.  So 'check char/' checks the maps of char/model.obj with
 * their materials' UVs, as 'check char/model.obj' does.
 */
static int add_folder(struct input_set *set, const char *dir, struct error *err)
{
	struct folder_files ff;
	int i, k, first = set->nfiles, first_asset = set->nassets, rc = 0;

	memset(&ff, 0, sizeof(ff));
	if (walk_folder(set, dir, 0, &ff, err)) {
		folder_files_release(&ff);
		return -1;
	}
	for (i = 0; !rc && i < ff.nassets; i++)
		rc = add_asset(set, ff.assets[i], NULL, NULL, 0, err);
	for (i = 0; !rc && i < ff.nmeshes; i++) {
		struct stat st;
		int used = 0;

		if (stat(ff.meshes[i], &st) == 0)
			for (k = first_asset; k < set->nassets && !used; k++)
				used = set->assets[k].has_mesh && set->assets[k].asset.mesh[0] &&
				       same_file(&st, set->assets[k].asset.mesh);
		if (!used)
			rc = add_asset(set, ff.meshes[i], NULL, NULL, 1, err);
	}
	for (i = 0; !rc && i < ff.nimages; i++) {
		struct stat st;

		if (stat(ff.images[i], &st) == 0 && listed_since(set, first, &st))
			continue;	/* checked as its asset or MTL names it */
		rc = add_image(set, ff.images[i], err);
	}
	folder_files_release(&ff);
	return rc;
}

int inputs_add(struct input_set *set, const char *path, struct error *err)
{
	struct error why = ERROR_INIT;
	int before = set->nfiles;

	switch (input_kind_of(path)) {
	case INPUT_FOLDER:
		if (set->opt.no_recurse) {
			error_set(&why, ERR_INVALID, "'%s' is a folder (--no-recurse: name its images)", path);
			return add_error(set, path, &why, err);
		}
		if (add_folder(set, path, err))
			return -1;
		if (set->nfiles == before) {
			error_set(&why, ERR_NOTFOUND, "no image files in folder '%s' (%s)", path,
				  input_image_extensions());
			return add_error(set, path, &why, err);
		}
		return 0;
	case INPUT_ASSET:
	case INPUT_MESH:
		return add_asset(set, path, NULL, NULL, 0, err);
	case INPUT_OTHER:
		/* a name that is no file cannot be "unchecked for want of a role": it is not there */
		if (!set->opt.source && !file_exists(path)) {
			error_set(&why, ERR_NOTFOUND, "cannot open '%s': %s", path, strerror(ENOENT));
			return add_error(set, path, &why, err);
		}
		break;
	case INPUT_IMAGE:
		break;
	}
	return add_image(set, path, err);
}

int inputs_add_asset_maps(struct input_set *set, const char *path,
			  int (*keep)(const char *map_path, void *ctx), void *ctx, struct error *err)
{
	return add_asset(set, path, keep, ctx, 0, err);
}

void inputs_release(struct input_set *set)
{
	int i;

	if (!set)
		return;
	for (i = 0; i < set->nassets; i++)
		input_asset_release(&set->assets[i]);
	free(set->assets);
	free(set->files);
	free(set->cli_selected);
	memset(set, 0, sizeof(*set));
}
