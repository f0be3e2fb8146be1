/*
 * staged_inputs.c - what 'check --staged' checks: the staged files, with
 * the assets of the whole index (staged or committed) giving roles, meshes
 * and companions to the staged maps they name (staged_inputs.h).
 *
 * Invariant: every staged image is checked once: through the first index
 * asset (in git's order) that names it, else the OBJ beside the first
 * index MTL that names it, else on its own; a staged asset or OBJ checks
 * all of its maps, so its staged maps are not added again.
 */
#include <stdlib.h>
#include <string.h>
#include "cli/staged_inputs.h"
#include "core/fsutil.h"
#include "io/mtl.h"

struct index_asset {
	char *path;		/* relative to the current directory; for an MTL, its OBJ once found */
	char **maps;		/* the map paths it names, normalised */
	int nmaps;
	int staged;
	int added;
	int is_mtl;		/* an MTL of the index: path is the MTL until obj_of_mtl finds its OBJ */
	int no_obj;		/* an MTL no index OBJ names: its maps go by their names */
};

struct owner_ctx {
	const struct staged_list *list;
	struct index_asset *assets;
	int nassets;
	int *owner;		/* per staged entry: the index asset that names it, or -1 */
	int current;		/* the asset being added */
};

static int names_map(const struct index_asset *a, const char *normalised)
{
	int i;

	for (i = 0; i < a->nmaps; i++)
		if (!strcmp(a->maps[i], normalised))
			return 1;
	return 0;
}

static int push_map(struct index_asset *ia, const char *norm, struct error *err)
{
	char **grown = realloc(ia->maps, (size_t)(ia->nmaps + 1) * sizeof(*grown));

	if (grown)
		ia->maps = grown;
	if (!grown || !(grown[ia->nmaps] = strdup(norm)))
		return error_set(err, ERR_NOMEM, "out of memory reading '%s'", ia->path);
	ia->nmaps++;
	return 0;
}

/* The maps an index asset names (a broken or unreadable asset names none). */
static int read_asset_maps(struct staged_list *list, struct index_asset *ia, struct error *err)
{
	struct asset as;
	struct error why = ERROR_INIT;
	int i, k;

	if (staged_fetch(list, ia->path, 0, &why) || asset_load(ia->path, &as, &why))
		return 0;
	for (i = 0; i < as.nmaterials; i++) {
		for (k = 0; k < ASSET_NMAPS; k++) {
			char norm[ASSET_PATH_MAX];

			if (!as.materials[i].maps[k].path[0] ||
			    path_normalize(as.materials[i].maps[k].path, norm, sizeof(norm)))
				continue;
			if (push_map(ia, norm, err)) {
				asset_release(&as);
				return -1;
			}
		}
	}
	asset_release(&as);
	return 0;
}

/* The maps an index MTL names, against its folder (an unreadable or broken MTL names none). */
static int read_mtl_maps(struct staged_list *list, struct index_asset *ia, struct error *err)
{
	struct mtl_library lib;
	struct error why = ERROR_INIT;
	const char *slash = strrchr(ia->path, '/');
	int dirlen = slash ? (int)(slash - ia->path + 1) : 0, i, k, rc = 0;

	memset(&lib, 0, sizeof(lib));
	if (staged_fetch(list, ia->path, 0, &why) || mtl_read(ia->path, &lib, &why))
		return 0;
	for (i = 0; !rc && i < lib.nmaterials; i++)
		for (k = 0; !rc && k < MAP_ROLE_COUNT; k++) {
			const char *map = lib.materials[i].maps[k].path;
			char joined[2 * ASSET_PATH_MAX], norm[ASSET_PATH_MAX];

			if (!map[0])
				continue;
			snprintf(joined, sizeof(joined), "%.*s%s", map[0] == '/' ? 0 : dirlen, ia->path, map);
			if (!path_normalize(joined, norm, sizeof(norm)))
				rc = push_map(ia, norm, err);
		}
	mtl_release(&lib);
	return rc;
}

/* Whether the OBJ obj (fetched) names mtl (normalised) in an mtllib line. */
static int obj_names_mtl(const char *obj, const char *mtl)
{
	FILE *f = fopen(obj, "rb");
	const char *slash = strrchr(obj, '/');
	int dirlen = slash ? (int)(slash - obj + 1) : 0, found = 0;
	char line[4096];

	if (!f)
		return 0;
	while (!found && fgets(line, sizeof(line), f)) {
		char *p = line, joined[2 * ASSET_PATH_MAX], norm[ASSET_PATH_MAX];

		while (*p == ' ' || *p == '\t')
			p++;
		if (strncmp(p, "mtllib", 6) || (p[6] != ' ' && p[6] != '\t'))
			continue;
		for (p += 6; *p == ' ' || *p == '\t'; p++)
			;
		p[strcspn(p, "\r\n")] = '\0';
		snprintf(joined, sizeof(joined), "%.*s%s", p[0] == '/' ? 0 : dirlen, obj, p);
		found = !path_normalize(joined, norm, sizeof(norm)) && !strcmp(norm, mtl);
	}
	fclose(f);
	return found;
}

/*
 * The index OBJ that names the MTL ia->path, into ia->path; -1 when none.
 * Only the OBJs beside the MTL are read (the layout every exporter
 * writes), so a commit does not extract every mesh of the repository.
 */
static int obj_of_mtl(struct staged_list *list, struct index_asset *ia, char **objs, int nobjs)
{
	const char *slash = strrchr(ia->path, '/');
	size_t dirlen = slash ? (size_t)(slash - ia->path + 1) : 0;
	char mtl[ASSET_PATH_MAX];
	int i;

	if (path_normalize(ia->path, mtl, sizeof(mtl)))
		return -1;
	for (i = 0; i < nobjs; i++) {
		const char *oslash = strrchr(objs[i], '/');
		size_t odirlen = oslash ? (size_t)(oslash - objs[i] + 1) : 0;
		struct error ignored = ERROR_INIT;
		char *obj;

		if (odirlen != dirlen || strncmp(objs[i], ia->path, dirlen) ||
		    staged_fetch(list, objs[i], 1, &ignored) || !obj_names_mtl(objs[i], mtl))
			continue;
		if (!(obj = strdup(objs[i])))
			return -1;
		free(ia->path);
		ia->path = obj;
		ia->is_mtl = 0;
		return 0;
	}
	return -1;
}

/* keep() of inputs_add_asset_maps: the staged maps this asset owns. */
static int owned_by_current(const char *map_path, void *ctx)
{
	const struct owner_ctx *c = ctx;
	char norm[ASSET_PATH_MAX], entry[ASSET_PATH_MAX];
	int i;

	if (path_normalize(map_path, norm, sizeof(norm)))
		return 0;
	for (i = 0; i < c->list->n; i++)
		if (c->owner[i] == c->current &&
		    !path_normalize(c->list->entries[i].path, entry, sizeof(entry)) && !strcmp(entry, norm))
			return 1;
	return 0;
}

int staged_inputs_add(struct input_set *set, struct staged_list *list, struct error *err)
{
	struct owner_ctx c;
	char **paths = NULL, **mtls = NULL, **objs = NULL;
	int n = 0, nmtls = 0, nobjs = -1, i, j, rc = -1;

	memset(&c, 0, sizeof(c));
	c.list = list;
	if (staged_index_files(list, ":(top,icase)*.asset", &paths, &n, err) ||
	    staged_index_files(list, ":(top,icase)*.mtl", &mtls, &nmtls, err))
		goto cleanup;
	c.assets = calloc((size_t)(n + nmtls ? n + nmtls : 1), sizeof(*c.assets));
	c.owner = malloc((size_t)(list->n ? list->n : 1) * sizeof(int));
	if (!c.assets || !c.owner) {
		error_set(err, ERR_NOMEM, "out of memory listing the index's assets");
		goto cleanup;
	}
	/* the assets first: an .asset says more than an MTL (roles, companions, packing) */
	for (i = 0; i < n + nmtls; i++) {
		struct index_asset *ia = &c.assets[i];

		ia->is_mtl = i >= n;
		ia->path = ia->is_mtl ? mtls[i - n] : paths[i];
		if (ia->is_mtl)
			mtls[i - n] = NULL;	/* c.assets owns it now */
		else
			paths[i] = NULL;
		c.nassets++;
		for (j = 0; !ia->is_mtl && j < list->n; j++)
			if (!strcmp(list->entries[j].path, ia->path))
				ia->staged = 1;
		if (ia->is_mtl ? read_mtl_maps(list, ia, err) : read_asset_maps(list, ia, err))
			goto cleanup;
	}
	for (j = 0; j < list->n; j++) {
		char norm[ASSET_PATH_MAX];

		c.owner[j] = -1;
		if (input_kind_of(list->entries[j].path) != INPUT_IMAGE ||
		    path_normalize(list->entries[j].path, norm, sizeof(norm)))
			continue;
		for (i = 0; i < c.nassets && c.owner[j] < 0; i++)
			if (names_map(&c.assets[i], norm))
				c.owner[j] = i;
	}
	for (j = 0; j < list->n; j++) {
		const char *path = list->entries[j].path;
		int owner = c.owner[j], before = set->nfiles;
		struct index_asset *ia = owner >= 0 ? &c.assets[owner] : NULL;

		if (ia && ia->is_mtl && !ia->no_obj) {	/* its OBJ, found the first time it is needed */
			if (nobjs < 0 && staged_index_files(list, ":(top,icase)*.obj", &objs, &nobjs, err))
				goto cleanup;
			ia->no_obj = obj_of_mtl(list, ia, objs, nobjs) != 0;
			for (i = 0; !ia->no_obj && i < list->n; i++)
				if (!strcmp(list->entries[i].path, ia->path))
					ia->staged = 1;	/* a staged OBJ checks all its maps itself */
		}
		if (!ia || ia->no_obj) {
			if (inputs_add(set, path, err))
				goto cleanup;
			continue;
		}
		if (ia->staged || ia->added)
			continue;	/* checked through its asset */
		ia->added = 1;
		c.current = owner;
		if (inputs_add_asset_maps(set, ia->path, owned_by_current, &c, err))
			goto cleanup;
		if (set->nfiles > before)
			continue;
		/* an asset or OBJ that would not open: its staged maps still go, by their names */
		for (i = j; i < list->n; i++)
			if (c.owner[i] == owner && inputs_add(set, list->entries[i].path, err))
				goto cleanup;
	}
	rc = 0;
cleanup:
	for (i = 0; c.assets && i < c.nassets; i++) {
		staged_paths_free(c.assets[i].maps, c.assets[i].nmaps);
		free(c.assets[i].path);
	}
	free(c.assets);
	free(c.owner);
	staged_paths_free(paths, n);
	staged_paths_free(mtls, nmtls);
	if (nobjs > 0)
		staged_paths_free(objs, nobjs);
	return rc;
}

int staged_rules_layer(struct staged_list *list, char *dir, size_t size, struct error *err)
{
	static const char *const specs[] = { ":(top,glob).lightable/rules/*.rules", ":(top,glob)rules/*.rules" };
	static const char *const tops[] = { ".lightable/rules", "rules" };
	int k;

	for (k = 0; k < 2; k++) {
		char **paths = NULL;
		int n = 0, i;

		if (staged_index_files(list, specs[k], &paths, &n, err))
			return -1;
		for (i = 0; i < n; i++) {
			struct error why = ERROR_INIT;

			if (staged_fetch(list, paths[i], 0, &why)) {
				error_set(err, ERR_IO, "cannot read the staged rules '%s': %s", paths[i], why.msg);
				staged_paths_free(paths, n);
				return -1;
			}
		}
		staged_paths_free(paths, n);
		if (n) {
			char joined[4096 + 32];
			const char *p;
			size_t used = 0;

			/* the folder relative to the current directory: one ".." per prefix folder */
			joined[0] = '\0';
			for (p = list->prefix; *p; p++)
				if (*p == '/' && used + 4 < sizeof(joined))
					used += (size_t)snprintf(joined + used, sizeof(joined) - used, "../");
			snprintf(joined + used, sizeof(joined) - used, "%s", tops[k]);
			if ((size_t)snprintf(dir, size, "%s", joined) >= size)
				return error_set(err, ERR_LIMIT, "the rules folder's path is too long");
			return 1;
		}
	}
	return 0;
}
