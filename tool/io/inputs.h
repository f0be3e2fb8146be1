/*
 * inputs.h - what a command's PATHs name, as plain structs: images, .asset
 * manifests, meshes (with their MTL) and folders (recursively: their
 * .asset manifests and OBJ meshes with an MTL that names maps, as if
 * named, then the images none of those names) become the list of files
 * to check, each with the asset,
 * material, mesh, triangles and companion maps (AO, metalness) it belongs
 * to.  check reads the list; render opens one asset or mesh with
 * input_asset_open().
 *
 * Invariants: every file is opened by the path it is listed under, after
 * source->fetch() made it readable (a staged commit fetches from the git
 * index), so a message that names the path names what the user knows.  A
 * problem known before any pixel is read (a missing map, mesh or MTL, a
 * material the mesh lacks, a folder without images) is one entry's error,
 * never fatal for the other entries.  Entries keep the order the PATHs
 * were given; a folder's files come in name order.
 */
#ifndef LT_INPUTS_H
#define LT_INPUTS_H

#include <stdint.h>
#include "core/error.h"
#include "core/map_role.h"
#include "core/mesh.h"
#include "io/asset.h"
#include "io/asset_expand.h"

enum input_kind { INPUT_OTHER, INPUT_IMAGE, INPUT_ASSET, INPUT_MESH, INPUT_FOLDER };

/* By name (a folder by stat): the image extensions OpenImageIO reads for maps, .asset, mesh formats. */
enum input_kind input_kind_of(const char *path);
/* "png, jpg, jpeg, ...": the image extensions a folder is searched for. */
const char *input_image_extensions(void);

/* Where files are read from; NULL means the file system, as named. */
struct input_source {
	/*
	 * Makes 'path' readable under that name; for a mesh (is_mesh) also the
	 * MTL files it names.  0, or -1 with err (ERR_NOTFOUND, ERR_IO) when
	 * there is no such file.
	 */
	int (*fetch)(void *ctx, const char *path, int is_mesh, struct error *err);
	void *ctx;
};

/* A map a check reads beside the one it checks: its AO, its metalness. */
struct input_companion {
	char path[ASSET_PATH_MAX];	/* "" = none */
	enum map_role role;		/* MAP_AO, MAP_METALLIC, or MAP_ORM (one channel of it) */
	int channel;			/* the channel to use, -1 = the first */
	struct map_packing packing;	/* of a packed map */
	char packing_from[ASSET_PATH_MAX + 16];
	char colorspace[64];		/* "" = data, as stored */
	char source[48];		/* "asset ao map", "asset orm map (R)", "--ao" */
};

struct input_asset {
	char path[ASSET_PATH_MAX];	/* the .asset or mesh, as named */
	struct asset asset;
	struct mesh mesh;
	int has_mesh;
	struct asset_expansion x;	/* materials -> triangles -> maps */
	struct input_problem *problems;	/* what is wrong but not fatal (a missing MTL for an asset, ...) */
	int nproblems;
	int names_no_map;		/* set when opening a bare mesh failed because it names no map
					   (no MTL, or an MTL without maps): a folder's plain mesh */
};

struct input_problem {
	char path[ASSET_PATH_MAX];	/* the file it concerns */
	struct error err;
};

struct input_file {
	char path[ASSET_PATH_MAX];	/* to read, and to show */
	enum map_role role;		/* MAP_ROLE_NONE: the rules decide from the name */
	enum material_role material_role;	/* MATERIAL_ROLE_NONE: the name decides */
	int asset;			/* index into assets[] of the asset naming it, or -1 */
	int material;			/* index of the asset material that first names it, or -1 */
	int mesh;			/* index into assets[] whose mesh gives its UVs, or -1 */
	const uint8_t *tri_selected;	/* its triangles in that mesh (NULL = all); owned by the set */
	int channel;			/* one channel of the file (MAP.channel), -1 = all */
	struct map_packing packing;	/* a packed map's channels (orm.channels); 0 = by name or default */
	char packing_from[ASSET_PATH_MAX + 16];
	char colorspace[64];		/* forced (MAP.colorspace), "" = none */
	char colorspace_from[ASSET_PATH_MAX + 16];
	struct input_companion ao, metallic;
	int cast;			/* the map that stands for its asset in --cast (skin, else face diffuse) */
	char note[512];			/* an info finding for the report, "" = none */
	struct error error;		/* known before reading; code ERR_OK when none */
};

struct input_options {
	int no_recurse;			/* a folder is an error, not its images */
	const char *mesh;		/* --mesh: the UVs of every image named */
	const char *const *materials;	/* --material: only these materials' triangles */
	int nmaterials;
	const char *ao;			/* --ao: the AO map of every image named */
	const struct input_source *source;
};

struct input_set {
	struct input_options opt;
	struct input_asset *assets;
	int nassets, capassets;
	struct input_file *files;
	int nfiles, capfiles;
	int cli_mesh;			/* index into assets[] of --mesh, or -1 */
	uint8_t *cli_selected;		/* --material's triangles, or NULL */
	char cli_note[512];		/* why --mesh without --material may mix materials */
};

/*
 * Starts a set: loads --mesh and finds --material's faces.  Errors here are
 * the command line's (ERR_INVALID for a material the mesh lacks, naming
 * its materials; the mesh's own errors as mesh_read gives them).
 */
int inputs_init(struct input_set *set, const struct input_options *opt, struct error *err);
/* Adds what PATH names; -1 only when out of memory (file problems become entries). */
int inputs_add(struct input_set *set, const char *path, struct error *err);
/*
 * Adds the maps of the .asset 'path' for which keep(map path) is non-zero
 * (a staged commit: the staged maps an unstaged asset names), with the
 * asset's roles, mesh and companions.  Adds nothing when no map is kept.
 */
int inputs_add_asset_maps(struct input_set *set, const char *path,
			  int (*keep)(const char *map_path, void *ctx), void *ctx, struct error *err);
void inputs_release(struct input_set *set);	/* NULL-safe, idempotent */

/*
 * Opens a .asset or a mesh (a bare mesh is an asset of its MTL's maps):
 * the manifest, the mesh, the expansion.  Fails (naming the file, and its
 * line for a manifest) when the manifest is malformed or a bare mesh
 * cannot be read, has no MTL, or its MTL names no map; problems that
 * leave the rest usable (an asset's mesh missing, a material the mesh
 * lacks) are listed in out->problems.
 */
int input_asset_open(const char *path, const struct input_source *src, struct input_asset *out,
		     struct error *err);
void input_asset_release(struct input_asset *a);	/* NULL-safe, idempotent */
/* The expanded map of out->x that names 'path' (compared normalised), or -1. */
int input_asset_find_map(const struct input_asset *a, const char *path);

#endif
