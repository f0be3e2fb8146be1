/*
 * cmd_check.c - 'lightable check': the artists' pre-commit checks.
 *
 * PATHs become the input list of io/inputs.h (images, .asset manifests,
 * meshes, folders), each file gets its roles and rules (io/rules.h), and
 * the files are checked in parallel (OpenMP, one map per thread, the
 * biggest first so no core idles at the end); each fills its own,
 * pre-allocated entry of the run, so the report reads the same for any
 * --threads.  A file whose key (check/cache.h: its content, its
 * companions', the rules' values for it, the tool's build) has an entry
 * in the cache takes the entry instead of a check, so an unchanged map
 * costs a file read; --no-cache checks every file and writes nothing.  A file the tool cannot check is reported on
 * stderr and in the report and the others go on; the exit status says the
 * worst that happened: 0 clean (warnings allowed), 1 rules broken or
 * nothing checked at all, 3 a file could not be checked (2 bad command
 * line, 4 a report not written, 5 internal).
 */
#define _GNU_SOURCE
#include <omp.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#include "check/cache.h"
#include "check/checks.h"
#include "cli/commands.h"
#include "cli/options.h"
#include "cli/report_html.h"
#include "cli/reports.h"
#include "cli/staged.h"
#include "cli/staged_inputs.h"
#include "cli/warm_up.h"
#include "core/build_id.h"
#include "core/fsutil.h"
#include "io/image_io.h"
#include "io/inputs.h"
#include "scene/rays.h"

enum report_format { FORMAT_TEXT, FORMAT_JSON, FORMAT_JUNIT };

struct check_args {
	const char *html_path, *ao_path, *mesh_path, *colorspace, *colorconfig, *rig_path;
	const char **rules_paths;	/* --rules, in order: layers over the defaults */
	int nrules_paths;
	const char **materials;		/* --material */
	int nmaterials;
	int no_default_rules, no_recurse, no_cache;
	long cache_mib;			/* --cache-size */
	enum report_format format;
	int cast, staged, threads;
	long long max_pixels;
	char **paths;
	int npaths;
};

/* What the rules say of one input file. */
struct job {
	enum map_role role;
	enum material_role material_role;
	const struct map_packing *packing;
	struct rule_values rules;
	int nrules;			/* rules that select it */
};

struct check_ctx {
	const struct check_args *args;
	struct rules rules;
	struct color_config *color;
	struct rig rig;
	struct input_set inputs;
	struct input_source source;	/* the index, with --staged */
	struct staged_list staged;
	int staged_loaded;
	struct job *jobs;
	char cache_dir[4096];		/* "" = no cache */
	time_t started;			/* entries used from then on are this run's: never pruned */
	char tool_id[512];		/* version, build id and libraries: part of every key */
	unsigned char color_digest[CHECK_CACHE_DIGEST];	/* the colour config's content */
	unsigned char (*mesh_digest)[CHECK_CACHE_DIGEST];	/* per inputs.assets[] with a mesh */
};

/* ---- options ---------------------------------------------------------- */

#define CACHE_MIB_DEFAULT 1024		/* about a thousand maps' results (docs/precommit.md) */

enum { O_RULES = 256, O_NO_DEFAULT_RULES, O_FORMAT, O_HTML, O_CAST, O_RIG, O_STAGED, O_AO, O_MESH,
       O_MATERIAL, O_NO_RECURSE, O_COLORSPACE, O_COLORCONFIG, O_MAX_PIXELS, O_THREADS, O_NO_CACHE,
       O_CACHE_SIZE };

static const struct cli_option check_options[] = {
	{ "rules", 0, "FILE|DIR", O_RULES, "rules over the defaults: a file, or a directory of *.rules\n"
	  "(repeatable, later ones win)" },
	{ "no-default-rules", 0, NULL, O_NO_DEFAULT_RULES, "only the --rules given: not the tool's rules,\n"
	  "nor the repository's rules/ or .lightable/rules" },
	{ "format", 0, "FMT", O_FORMAT, "text (default), json or junit, on stdout" },
	{ "html", 0, "FILE", O_HTML, "also write a self-contained HTML report" },
	{ "cast", 0, NULL, O_CAST, "compare the assets' skin under the standard rig" },
	{ "rig", 0, "FILE", O_RIG, "the rig for --cast (default presets/rigs/sun_shadow.rig)" },
	{ "staged", 0, NULL, O_STAGED, "check the staged content of added or modified files" },
	{ "ao", 0, "FILE", O_AO, "the AO map for the images named (baked-AO check, pairing)" },
	{ "mesh", 0, "FILE", O_MESH, "the mesh for the images named (UV coverage, quick AO bake, UV layout)" },
	{ "material", 0, "NAME", O_MATERIAL, "with --mesh: only this material's faces (repeatable);\n"
	  "'lightable info MESH' lists them" },
	{ "no-recurse", 0, NULL, O_NO_RECURSE, "a folder PATH is an error instead of its images" },
	{ "colorspace", 0, "NAME", O_COLORSPACE, "decode the images from this colour space" },
	{ "colorconfig", 0, "FILE", O_COLORCONFIG, "OpenColorIO config (default: $OCIO, then the bundled one)" },
	{ "max-pixels", 0, "N", O_MAX_PIXELS, "refuse images larger than N pixels, before reading them" },
	{ "threads", 0, "N", O_THREADS, "files checked at once, 0 = all cores (default 0)" },
	{ "no-cache", 0, NULL, O_NO_CACHE, "check every file again: neither read nor write the results\n"
	  "kept in .git/lightable (or $XDG_CACHE_HOME/lightable)" },
	{ "cache-size", 0, "MIB", O_CACHE_SIZE, "keep that folder within MIB mebibytes, dropping the results\n"
	  "used least recently (default 1024; about 1 MiB a map)" },
	{ "quiet", 'q', NULL, CLI_ID_QUIET, "print errors only, no summary" },
	{ "verbose", 'v', NULL, CLI_ID_VERBOSE, "also print info findings, measurements and the cast table" },
	CLI_OPT_HELP,
};

static const struct cli_spec check_spec = {
	"check",
	"usage: lightable check [options] PATH...\n"
	"       lightable check --staged [options]\n",
	"Checks texture maps against the rules (rules/*.rules): linear-space histogram\n"
	"and unlightable texels of diffuse maps, AO baked into diffuse, blurry face maps,\n"
	"normal-map decoding, AO/diffuse pairing, cast consistency (--cast) and file\n"
	"hygiene.  PATH is an image, an .asset manifest, a mesh with an MTL file, or a\n"
	"folder (its images, recursively).  An image nothing gives a map role is\n"
	"reported 'not checked'.\n",
	check_options, CLI_NOPTIONS(check_options),
	"Each finding prints as 'file: severity: check: message [rule]'.  Exit status:\n"
	"0 clean (warnings allowed), 1 errors found or no file checked, 2 bad command\n"
	"line, 3 a file could not be checked (the others are still checked), 4 report\n"
	"not written, 5 internal.\n",
	0
};

const struct command cmd_check_entry = {
	"check", cmd_check, "check texture maps and assets against the rules", &check_spec, NULL
};

static int on_check_option(void *ctx, int id, const char *value)
{
	struct check_args *a = ctx;
	long v;

	switch (id) {
	case O_RULES: a->rules_paths[a->nrules_paths++] = value; break;
	case O_NO_DEFAULT_RULES: a->no_default_rules = 1; break;
	case O_HTML: a->html_path = value; break;
	case O_CAST: a->cast = 1; break;
	case O_RIG: a->rig_path = value; break;
	case O_STAGED: a->staged = 1; break;
	case O_AO: a->ao_path = value; break;
	case O_MESH: a->mesh_path = value; break;
	case O_MATERIAL: a->materials[a->nmaterials++] = value; break;
	case O_NO_RECURSE: a->no_recurse = 1; break;
	case O_NO_CACHE: a->no_cache = 1; break;
	case O_COLORSPACE: a->colorspace = value; break;
	case O_COLORCONFIG: a->colorconfig = value; break;
	case O_FORMAT:
		if (!strcmp(value, "text"))
			a->format = FORMAT_TEXT;
		else if (!strcmp(value, "json"))
			a->format = FORMAT_JSON;
		else if (!strcmp(value, "junit"))
			a->format = FORMAT_JUNIT;
		else
			return cli_usage_error("check", "--format takes text, json or junit, not '%s'", value);
		break;
	case O_MAX_PIXELS:
		if (cli_parse_int(value, 1, 1L << 40, &v))
			return cli_usage_error("check", "--max-pixels takes a pixel count >= 1, not '%s'", value);
		a->max_pixels = v;
		break;
	case O_CACHE_SIZE:
		if (cli_parse_int(value, 0, 1L << 30, &v))
			return cli_usage_error("check", "--cache-size takes mebibytes >= 0, not '%s'", value);
		a->cache_mib = v;
		break;
	case O_THREADS:
		if (cli_parse_int(value, 0, 4096, &v))
			return cli_usage_error("check", "--threads takes a count >= 0, not '%s'", value);
		a->threads = (int)v;
		break;
	}
	return 0;
}

static void release_args(struct check_args *a)
{
	free(a->rules_paths);
	free(a->materials);
	a->rules_paths = NULL;
	a->materials = NULL;
}

/* 0 to go on, -1 after -h, else the exit status of a usage error. */
static int parse_args(int argc, char **argv, struct check_args *a)
{
	int first;

	memset(a, 0, sizeof(*a));
	a->cache_mib = CACHE_MIB_DEFAULT;
	/* repeatable options: never more values than arguments */
	a->rules_paths = calloc((size_t)argc + 1, sizeof(*a->rules_paths));
	a->materials = calloc((size_t)argc + 1, sizeof(*a->materials));
	if (!a->rules_paths || !a->materials) {
		cli_error("out of memory");
		return EXIT_INTERNAL;
	}
	first = cli_parse(&check_spec, argc, argv, on_check_option, a);
	if (first == CLI_HELP_SHOWN)
		return -1;
	if (first < 0)
		return -first;
	a->paths = argv + first;
	a->npaths = argc - first;
	if (a->staged && a->npaths)
		return cli_usage_error("check", "--staged checks what git has staged: give no PATH");
	if (!a->staged && !a->npaths)
		return cli_usage_error("check", "nothing to check: give image, .asset, mesh or folder paths, or --staged");
	if (a->no_default_rules && !a->nrules_paths)
		return cli_usage_error("check", "--no-default-rules needs --rules FILE|DIR (else there are no rules)");
	if (a->nmaterials && !a->mesh_path)
		return cli_usage_error("check", "--material needs --mesh (the mesh whose materials it names)");
	return 0;
}

/* ---- setup ------------------------------------------------------------ */

/* The tool's rules and, outside --staged, the rules of the repository around us. */
static int load_default_rules(struct check_ctx *c, struct error *err)
{
	char tool[4096], repo[4096], real_tool[4096], real_repo[4096];

	if (c->args->no_default_rules)
		return 0;
	if (paths_rules_dir(tool, sizeof(tool), err) || rules_add(&c->rules, tool, err))
		return -1;
	if (c->args->staged || !paths_repository_rules(repo, sizeof(repo)))
		return 0;
	/* running inside lightable's own checkout: its rules/ are the defaults */
	if (realpath(tool, real_tool) && realpath(repo, real_repo) && !strcmp(real_tool, real_repo))
		return 0;
	return rules_add(&c->rules, repo, err);
}

static int load_setup(struct check_ctx *c, struct error *err)
{
	const struct check_args *a = c->args;
	char path[4096];
	int i;

	rules_init(&c->rules);
	if (load_default_rules(c, err))
		return -1;
	if (!a->staged)	/* with --staged they layer over the index's rules (enter_staged) */
		for (i = 0; i < a->nrules_paths; i++)
			if (rules_add(&c->rules, a->rules_paths[i], err))
				return -1;
	c->color = color_config_load(a->colorconfig, err);
	if (!c->color)
		return -1;
	if (a->colorspace && !color_space_known(c->color, a->colorspace))
		return error_set(err, ERR_INVALID, "unknown colour space '%s' (--colorspace) in config '%s'",
				 a->colorspace, color_config_source(c->color));
	if (a->cast) {
		if (a->rig_path)
			snprintf(path, sizeof(path), "%s", a->rig_path);
		else if (paths_data_file("rigs/sun_shadow.rig", path, sizeof(path), err))
			return -1;
		if (rig_load(path, &c->rig, err))
			return -1;
	}
	return 0;
}

/*
 * The staged files worth writing out: assets and meshes now (the inputs
 * are read from them), images as their checks reach them (run_job), so
 * extracting a blob overlaps with checking others, and a cached result
 * needs no blob at all.
 */
static int staged_wanted(const char *path, void *ctx)
{
	enum input_kind k = input_kind_of(path);

	(void)ctx;
	if (k == INPUT_IMAGE)
		return STAGED_DEFER;
	return k == INPUT_ASSET || k == INPUT_MESH ? STAGED_WRITE : STAGED_SKIP;
}

/*
 * --staged: the index's files, read inside its mirror; the repository's
 * rules from the index, then --rules as given (read from the working
 * directory, where the user named them).
 */
static int enter_staged(struct check_ctx *c, struct error *err)
{
	char dir[4096];
	int i, found;

	if (staged_collect_matching(&c->staged, staged_wanted, c, err))
		return -1;
	c->staged_loaded = 1;
	if (staged_enter(&c->staged, err))
		return -1;
	found = c->args->no_default_rules ? 0 : staged_rules_layer(&c->staged, dir, sizeof(dir), err);
	if (found < 0 || (found && rules_add(&c->rules, dir, err)))
		return -1;
	if (c->args->nrules_paths) {
		staged_leave(&c->staged);
		for (i = 0; i < c->args->nrules_paths; i++)
			if (rules_add(&c->rules, c->args->rules_paths[i], err))
				return -1;
		if (staged_enter(&c->staged, err))
			return -1;
	}
	c->source.fetch = staged_fetch;
	c->source.ctx = &c->staged;
	return 0;
}

static int collect_inputs(struct check_ctx *c, struct error *err)
{
	const struct check_args *a = c->args;
	struct input_options opt;
	int i;

	memset(&opt, 0, sizeof(opt));
	opt.no_recurse = a->no_recurse;
	opt.mesh = a->mesh_path;
	opt.materials = a->materials;
	opt.nmaterials = a->nmaterials;
	opt.ao = a->ao_path;
	opt.source = c->staged_loaded ? &c->source : NULL;
	if (inputs_init(&c->inputs, &opt, err))
		return -1;
	if (a->staged)
		return staged_inputs_add(&c->inputs, &c->staged, err);
	for (i = 0; i < a->npaths; i++)
		if (inputs_add(&c->inputs, a->paths[i], err))
			return -1;
	return 0;
}

/* Roles (the input's, else the name's), packing and rules of every input file. */
static int resolve_jobs(struct check_ctx *c, struct error *err)
{
	int i;

	c->jobs = calloc((size_t)(c->inputs.nfiles ? c->inputs.nfiles : 1), sizeof(*c->jobs));
	if (!c->jobs)
		return error_set(err, ERR_NOMEM, "out of memory");
	for (i = 0; i < c->inputs.nfiles; i++) {
		const struct input_file *f = &c->inputs.files[i];
		struct job *j = &c->jobs[i];

		j->role = f->role;
		j->material_role = f->material_role;
		rules_assign_roles(&c->rules, f->path, &j->role, &j->material_role);
		if (f->packing.nchannels)
			j->packing = &f->packing;
		else if (map_role_is_packed(j->role))
			j->packing = rules_packing(&c->rules, f->path);
		j->nrules = rules_resolve(&c->rules, f->path, j->role, j->material_role, &j->rules);
	}
	return 0;
}

/* ---- running ---------------------------------------------------------- */

static int named_png(const char *path)
{
	size_t n = strlen(path);

	return n > 4 && !strcasecmp(path + n - 4, ".png");
}

/*
 * Whether the run will load OpenImageIO: a map or --ao file not named
 * .png (io/image_png.c reads PNG without it) or --cast (its renders draw
 * text labels).  The HTML report's pictures are PNGs, written in C
 * (io/image_native.h).  A wrong guess costs only time: a .png that is no
 * PNG still loads the module when it is read.
 */
static int needs_openimageio(const struct check_ctx *c)
{
	int i;

	if (c->args->cast || (c->args->ao_path && !named_png(c->args->ao_path)))
		return 1;
	for (i = 0; i < c->inputs.nfiles; i++)
		if (!named_png(c->inputs.files[i].path))
			return 1;
	return 0;
}

/* A file's error as an exit status (cli_exit_status: one map for every command). */
static int exit_for(enum err_code code)
{
	struct error e = ERROR_INIT;

	e.code = code;
	return cli_exit_status(&e, EXIT_INPUT);
}

static void companion_of(const struct input_companion *from, struct check_companion *to)
{
	if (!from->path[0])
		return;
	to->path = from->path;
	to->display = from->path;
	to->role = from->role;
	to->channel = from->channel;
	to->packing = from->packing.nchannels ? &from->packing : NULL;
	to->packing_from = from->packing_from[0] ? from->packing_from : NULL;
	to->colorspace = from->colorspace;
	to->source = from->source;
}

/*
 * The UV scale the map's material gives it (an MTL's -s), into scale, 0 0
 * when none is known; a negative scale (an asset's uv_flip, or -s with a
 * minus) reads the map mirrored along that axis, into flip's bits.
 */
static void map_uv_scale(const struct input_set *set, const struct input_file *f, float scale[2],
			 int *flip)
{
	const struct asset_map *m;
	int k;

	scale[0] = scale[1] = 0.0f;
	*flip = 0;
	if (f->asset < 0 || f->material < 0 || f->role == MAP_ROLE_NONE || (int)f->role >= ASSET_NMAPS)
		return;
	m = &set->assets[f->asset].asset.materials[f->material].maps[f->role];
	for (k = 0; k < 2; k++) {
		scale[k] = fabsf(m->scale[k]);
		if (m->scale[k] < 0.0f)
			*flip |= 1 << k;
	}
}

/*
 * The check's input for file i, with the entry's names filled; 1 when
 * there is nothing to check (a problem known before reading: out says it).
 */
static int input_of(const struct check_ctx *c, int i, struct check_file *out, struct check_input *in)
{
	const struct input_file *f = &c->inputs.files[i];
	const struct job *j = &c->jobs[i];
	const struct input_set *set = &c->inputs;

	snprintf(out->role, sizeof(out->role), "%s", j->role != MAP_ROLE_NONE ? map_role_name(j->role) : "");
	snprintf(out->material_role, sizeof(out->material_role), "%s",
		 j->material_role != MATERIAL_ROLE_NONE ? material_role_name(j->material_role) : "");
	if (f->asset >= 0) {
		snprintf(out->asset, sizeof(out->asset), "%s", set->assets[f->asset].path);
		if (f->material >= 0)
			snprintf(out->material, sizeof(out->material), "%s",
				 set->assets[f->asset].asset.materials[f->material].name);
	}
	if (f->error.code) {
		out->tool_error = exit_for(f->error.code);
		snprintf(out->error, sizeof(out->error), "%s", f->error.msg);
		return 1;
	}
	memset(in, 0, sizeof(*in));
	in->path = in->display = f->path;
	in->role = j->role;
	in->material_role = j->material_role;
	in->packing = j->packing;
	in->packing_from = f->packing_from[0] ? f->packing_from : NULL;
	in->nrules = j->nrules;
	in->note = f->note;
	in->rules = &j->rules;
	in->color = c->color;
	if (f->colorspace[0]) {
		in->colorspace = f->colorspace;
		in->colorspace_from = f->colorspace_from;
	} else if (c->args->colorspace) {
		in->colorspace = c->args->colorspace;
		in->colorspace_from = "--colorspace";
	}
	in->channel = f->channel;
	in->max_pixels = c->args->max_pixels;
	if (f->mesh >= 0 && set->assets[f->mesh].has_mesh)
		in->mesh = &set->assets[f->mesh].mesh;
	in->tri_selected = f->tri_selected;
	map_uv_scale(set, f, in->uv_scale, &in->uv_flip);
	companion_of(&f->ao, &in->ao);
	companion_of(&f->metallic, &in->metallic);
	in->rig = c->args->cast && f->cast ? &c->rig : NULL;
	return 0;
}

/* ---- the result cache ------------------------------------------------------- */

/* dir/.git: "dir/.git" when a folder; a worktree's '.git' file points to its own, whose 'commondir' names the shared one. */
static int git_dir_at(const char *dir, char *out, size_t size)
{
	char path[4200], line[4096], common[4096];
	struct stat st;
	FILE *f;
	size_t n;

	snprintf(path, sizeof(path), "%s/.git", dir);
	if (stat(path, &st) != 0)
		return -1;
	if (S_ISDIR(st.st_mode))
		return snprintf(out, size, "%s", path) >= (int)size ? -1 : 0;
	f = fopen(path, "r");
	if (!f)
		return -1;
	n = fgets(line, sizeof(line), f) ? strcspn(line, "\r\n") : 0;
	fclose(f);
	line[n] = '\0';
	if (strncmp(line, "gitdir: ", 8))
		return -1;
	if ((line[8] == '/' ? snprintf(path, sizeof(path), "%s", line + 8) :
	     snprintf(path, sizeof(path), "%s/%s", dir, line + 8)) >= (int)sizeof(path))
		return -1;
	snprintf(common, sizeof(common), "%.4000s/commondir", path);
	f = fopen(common, "r");
	if (f) {
		n = fgets(line, sizeof(line), f) ? strcspn(line, "\r\n") : 0;
		fclose(f);
		line[n] = '\0';
		if (line[0] == '/')
			snprintf(path, sizeof(path), "%s", line);
		else if (line[0])
			snprintf(path + strlen(path), sizeof(path) - strlen(path), "/%s", line);
	}
	return snprintf(out, size, "%s", path) >= (int)size ? -1 : 0;
}

/* dir is one of $GIT_CEILING_DIRECTORIES (colon-separated): git looks no higher, nor do we. */
static int is_ceiling(const char *dir)
{
	const char *list = getenv("GIT_CEILING_DIRECTORIES"), *p;
	size_t n = strlen(dir);

	for (p = list; p && *p; p += strcspn(p, ":"), p += *p == ':') {
		size_t len = strcspn(p, ":");

		while (len > 1 && p[len - 1] == '/')
			len--;
		if (len == n && !strncmp(p, dir, n))
			return 1;
	}
	return 0;
}

/*
 * Where results are kept: in the repository's git folder, which clones
 * never share and 'git clean' never empties (with --staged git names it;
 * otherwise the first '.git' above the current directory, as git finds
 * it, $GIT_CEILING_DIRECTORIES included), else
 * $XDG_CACHE_HOME/lightable ($HOME/.cache, the XDG Base Directory
 * Specification's default); "" when there is neither.
 */
static void find_cache_dir(struct check_ctx *c)
{
	char dir[4096], git[4096];
	const char *xdg = getenv("XDG_CACHE_HOME"), *home = getenv("HOME");
	char *slash;

	c->cache_dir[0] = '\0';
	if (c->args->no_cache)
		return;
	if (c->staged_loaded && c->staged.git_dir[0]) {
		snprintf(c->cache_dir, sizeof(c->cache_dir), "%.4000s/lightable/cache", c->staged.git_dir);
		return;
	}
	if (!c->args->staged && getcwd(dir, sizeof(dir))) {
		for (;;) {
			if (git_dir_at(dir, git, sizeof(git)) == 0) {
				snprintf(c->cache_dir, sizeof(c->cache_dir), "%.4000s/lightable/cache", git);
				return;
			}
			slash = strrchr(dir, '/');
			if (!slash || slash == dir)
				break;
			*slash = '\0';
			if (is_ceiling(dir))
				break;
		}
	}
	if (xdg && xdg[0] == '/')	/* the spec: a relative path is invalid, and ignored */
		snprintf(c->cache_dir, sizeof(c->cache_dir), "%.4000s/lightable", xdg);
	else if (home && home[0] == '/')
		snprintf(c->cache_dir, sizeof(c->cache_dir), "%.4000s/.cache/lightable", home);
}

/* What every key shares: the tool's build, its libraries, the colour config, the meshes. */
static int prepare_cache(struct check_ctx *c, struct error *err)
{
	const char *config = color_config_source(c->color);
	struct error ignored = ERROR_INIT;
	int i;

	find_cache_dir(c);
	if (!c->cache_dir[0])
		return 0;
	snprintf(c->tool_id, sizeof(c->tool_id), "lightable %s build %s; %s; %s", LIGHTABLE_VERSION, build_id(),
		 image_io_version(), color_io_version());
	/* a config's content when it is a file (a built-in one is named by the version) */
	if (check_cache_file_digest(config, c->color_digest, &ignored))
		check_cache_digest(config, strlen(config), c->color_digest);
	c->mesh_digest = calloc((size_t)(c->inputs.nassets ? c->inputs.nassets : 1), sizeof(*c->mesh_digest));
	if (!c->mesh_digest)
		return error_set(err, ERR_NOMEM, "out of memory");
	for (i = 0; i < c->inputs.nassets; i++)
		if (c->inputs.assets[i].has_mesh)
			check_cache_mesh_digest(&c->inputs.assets[i].mesh, c->mesh_digest[i]);
	return 0;
}

/* A file's content in a key: git's blob id for a staged file, else a SHA-256 of its bytes. */
static int key_content(struct check_ctx *c, struct check_cache_key *k, const char *name, const char *path)
{
	unsigned char d[CHECK_CACHE_DIGEST];
	struct error ignored = ERROR_INIT;
	int e = c->staged_loaded ? staged_find(&c->staged, path) : -1;

	if (e >= 0 && c->staged.entries[e].oid[0]) {
		check_cache_key_str(k, name, "git blob");
		check_cache_key_str(k, "oid", c->staged.entries[e].oid);
		return 0;
	}
	if ((e >= 0 && staged_entry_write(&c->staged, e, &ignored)) ||
	    check_cache_file_digest(path, d, &ignored))
		return -1;	/* unreadable: the check says why, uncached */
	check_cache_key_str(k, name, "sha256");
	check_cache_key_add(k, "content", d, sizeof(d));
	return 0;
}

/* The key of file i's check; -1 when it has none (a file that cannot be read). */
static int job_key(struct check_ctx *c, int i, const struct check_input *in, char key[CHECK_CACHE_KEY_HEX])
{
	const struct input_file *f = &c->inputs.files[i];
	struct check_cache_key k;

	check_cache_key_init(&k);
	check_cache_key_str(&k, "tool", c->tool_id);
	check_cache_key_add(&k, "color config", c->color_digest, CHECK_CACHE_DIGEST);
	check_cache_key_input(&k, in);
	if (in->mesh)
		check_cache_key_add(&k, "mesh content", c->mesh_digest[f->mesh], CHECK_CACHE_DIGEST);
	if ((in->nrules && key_content(c, &k, "map", in->path)) ||
	    (in->ao.path && key_content(c, &k, "ao map", in->ao.path)) ||
	    (in->metallic.path && key_content(c, &k, "metalness map", in->metallic.path))) {
		check_cache_key_release(&k);
		return -1;
	}
	return check_cache_key_final(&k, key);
}

/* ---- checking ---------------------------------------------------------------- */

/* File i's check (its blobs written first with --staged), and its result into the cache when keyed. */
static void run_check(struct check_ctx *c, int i, struct check_file *out, const char *key, int threads)
{
	struct check_input in;
	struct error err = ERROR_INIT, ignored = ERROR_INIT;

	if (input_of(c, i, out, &in))
		return;
	in.threads = threads;
	if (c->staged_loaded && (staged_ready(&c->staged, in.path, &err) || staged_ready(&c->staged, in.ao.path, &err) ||
				 staged_ready(&c->staged, in.metallic.path, &err))) {
		out->tool_error = exit_for(err.code);
		snprintf(out->error, sizeof(out->error), "%s", err.msg);
		return;
	}
	if (check_map(&in, out, &err)) {
		out->tool_error = exit_for(err.code);
		snprintf(out->error, sizeof(out->error), "%s", err.msg);
		return;
	}
	if (key && key[0])	/* a cache that cannot be written is only slower */
		check_cache_store(c->cache_dir, key, out, &ignored);
}

/*
 * After a run that wrote entries: the folder back within --cache-size.
 * Every rebuild of the tool makes every key new, so without this the
 * folder only grows.  A prune that fails is only a fuller folder.
 */
static void prune_cache(struct check_ctx *c)
{
	struct error ignored = ERROR_INIT;
	unsigned long long kept = 0;
	int removed = 0;

	if (check_cache_prune(c->cache_dir, (unsigned long long)c->args->cache_mib << 20, c->started,
			      &removed, &kept, &ignored) == 0 && removed && cli_verbosity >= 2)
		fprintf(stderr, "lightable: cache: %d result%s used least recently removed, %.1f MiB kept in '%s'\n",
			removed, removed == 1 ? "" : "s", (double)kept / (1 << 20), c->cache_dir);
}

/* 1 when file i's result came from the cache; else its key ("" = none) for run_check. */
static int from_cache(struct check_ctx *c, int i, struct check_file *out, char key[CHECK_CACHE_KEY_HEX])
{
	struct check_input in;

	key[0] = '\0';
	if (!c->cache_dir[0] || input_of(c, i, out, &in))
		return 0;
	if (job_key(c, i, &in, key)) {
		key[0] = '\0';
		return 0;
	}
	return check_cache_load(c->cache_dir, key, out, NULL, 0);
}

/* A guess at a file's work, to start the biggest first: its bytes, thrice for the sharpness measure. */
static double job_cost(const struct check_ctx *c, int i)
{
	const struct input_file *f = &c->inputs.files[i];
	struct stat st;
	double bytes = stat(f->path, &st) == 0 ? (double)st.st_size : 0;
	int e = c->staged_loaded ? staged_find(&c->staged, f->path) : -1;

	if (e >= 0 && !c->staged.entries[e].written && c->staged.entries[e].size_hint > 0)
		bytes = (double)c->staged.entries[e].size_hint;	/* a placeholder: the work tree's size */
	return check_enabled(&c->jobs[i].rules, "sharpness") ? 3 * bytes : bytes;
}

struct ordered { int index; double cost; };

static int by_cost(const void *a, const void *b)
{
	const struct ordered *x = a, *y = b;

	if (x->cost != y->cost)
		return x->cost < y->cost ? 1 : -1;
	return x->index - y->index;	/* a total order: the same on every run */
}

/*
 * Every file: the cached ones first (a key and a read each), then the
 * rest, biggest first, one map per thread; a map checked alone gets
 * every thread (its quick bake, its sharpness measure), never both kinds
 * of parallelism at once.
 */
static int run_all(struct check_ctx *c, struct check_run *run, int threads, struct error *err)
{
	int n = c->inputs.nfiles, k, nmiss = 0;
	struct ordered *order = calloc((size_t)(n ? n : 1), sizeof(*order));
	char (*keys)[CHECK_CACHE_KEY_HEX] = calloc((size_t)(n ? n : 1), sizeof(*keys));
	int *miss = calloc((size_t)(n ? n : 1), sizeof(*miss));

	if (!order || !keys || !miss) {
		free(order);
		free(keys);
		free(miss);
		return error_set(err, ERR_NOMEM, "out of memory");
	}
	for (k = 0; k < n; k++) {
		order[k].index = k;
		order[k].cost = job_cost(c, k);
	}
	qsort(order, (size_t)n, sizeof(*order), by_cost);
	#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
	for (k = 0; k < n; k++)
		miss[k] = !from_cache(c, order[k].index, &run->files[order[k].index], keys[order[k].index]);
	for (k = 0; k < n; k++)
		if (miss[k])
			order[nmiss++] = order[k];
	if (nmiss == 1)		/* outside a parallel region: its own loops get the threads */
		run_check(c, order[0].index, &run->files[order[0].index], keys[order[0].index], threads);
	else {
		#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
		for (k = 0; k < nmiss; k++)
			run_check(c, order[k].index, &run->files[order[k].index], keys[order[k].index], 1);
	}
	if (nmiss && c->cache_dir[0])
		prune_cache(c);
	free(order);
	free(keys);
	free(miss);
	return 0;
}

static int run_cast(struct check_ctx *c, struct check_run *run, struct error *err)
{
	struct check_file **files;
	const struct rule_values **rules;
	int i, n = 0, rc;

	run->cast = calloc((size_t)(run->nfiles ? run->nfiles : 1), sizeof(*run->cast));
	files = calloc((size_t)(run->nfiles ? run->nfiles : 1), sizeof(*files));
	rules = calloc((size_t)(run->nfiles ? run->nfiles : 1), sizeof(*rules));
	if (!run->cast || !files || !rules) {
		free(files);
		free(rules);
		return error_set(err, ERR_NOMEM, "out of memory");
	}
	for (i = 0; i < run->nfiles; i++) {
		struct check_file *f = &run->files[i];
		struct cast_row *r = &run->cast[n];

		if (!c->inputs.files[i].cast || !f->m.has_cast)
			continue;
		snprintf(r->asset, sizeof(r->asset), "%s", f->asset);
		r->mean_albedo = f->m.cast_albedo;
		r->mean_ao = f->m.cast_ao;
		r->direct = f->m.cast_direct;
		r->ambient = f->m.cast_ambient;
		files[n] = f;
		rules[n] = &c->jobs[i].rules;
		n++;
	}
	run->ncast = n;
	if (n < CHECK_CAST_MIN)
		snprintf(run->cast_note, sizeof(run->cast_note),
			 "the cast has %d asset%s: a median of fewer than %d is not meaningful (each would be compared with itself or the mean of two), so nothing is compared; give %d or more",
			 n, n == 1 ? "" : "s", CHECK_CAST_MIN, CHECK_CAST_MIN);
	rc = check_consistency(run->cast, files, n, rules, err);
	free(files);
	free(rules);
	return rc;
}

static void count_findings(struct check_run *run)
{
	int i, k;

	run->errors = run->warnings = run->tool_errors = run->not_checked = run->not_measured = 0;
	for (i = 0; i < run->nfiles; i++) {
		const struct check_file *f = &run->files[i];

		run->tool_errors += f->tool_error != 0;
		run->not_checked += f->unchecked && !f->tool_error;
		for (k = 0; k < f->nfindings; k++) {
			run->errors += f->findings[k].severity == SEV_ERROR;
			run->warnings += f->findings[k].severity == SEV_WARNING;
			/* a file that failed keeps no judgement to count (its findings are partial) */
			run->not_measured += f->findings[k].not_measured && !f->tool_error;
		}
	}
}

static int write_reports(const struct check_ctx *c, const struct check_run *run)
{
	struct error err = ERROR_INIT;
	int rc = 0;

	switch (c->args->format) {
	case FORMAT_TEXT: rc = report_text_write(stdout, run, cli_verbosity, &err); break;
	case FORMAT_JSON: rc = report_json_write(stdout, run, &err); break;
	case FORMAT_JUNIT: rc = report_junit_write(stdout, run, &err); break;
	}
	if (!rc && c->args->html_path)
		rc = report_html_write(c->args->html_path, run, &err);
	if (rc) {
		cli_error("%s", err.msg);
		return EXIT_OUTPUT;
	}
	return 0;
}

static void release_ctx(struct check_ctx *c)
{
	free(c->jobs);
	free(c->mesh_digest);
	inputs_release(&c->inputs);
	rules_release(&c->rules);
	color_config_free(c->color);
	if (c->staged_loaded)
		staged_list_release(&c->staged);
}

/*
 * The --html page's folder takes a file (fs_temp_sibling), checked before
 * the run; the empty claim is removed, the page is written at the end.
 */
static int claim_html(const char *path, struct error *err)
{
	char tmp[4096];

	if (fs_temp_sibling(path, tmp, sizeof(tmp), err))
		return -1;
	unlink(tmp);
	return 0;
}

/* The worst status of the run: tool errors, then findings; a run that checked nothing is 1. */
static int run_status(const struct check_run *run)
{
	int i, status = EXIT_OK, checked = 0;

	for (i = 0; i < run->nfiles; i++) {
		const struct check_file *f = &run->files[i];

		if (f->tool_error > status)
			status = f->tool_error;
		checked += !f->tool_error && !f->unchecked;
	}
	if (status == EXIT_OK && (run->errors || (run->not_checked && !checked)))
		status = EXIT_FINDINGS;
	return status;
}

int cmd_check(int argc, char **argv)
{
	struct check_args args;
	struct check_ctx c;
	struct check_run run;
	struct error err = ERROR_INIT;
	int i, status, threads;

	memset(&c, 0, sizeof(c));
	memset(&run, 0, sizeof(run));
	status = parse_args(argc, argv, &args);
	if (status) {
		release_args(&args);
		return status < 0 ? EXIT_OK : status;
	}
	c.args = &args;
	c.started = time(NULL);
	/* an --html path that cannot be written fails now, not after every map is checked */
	if (args.html_path && claim_html(args.html_path, &err)) {
		status = cli_fail(&err, EXIT_OUTPUT);
		release_args(&args);
		return status;
	}
	threads = args.threads > 0 ? args.threads : omp_get_num_procs();
	cli_warm_up(threads, 0);
	if (load_setup(&c, &err) || (args.staged && enter_staged(&c, &err)) ||
	    collect_inputs(&c, &err) || resolve_jobs(&c, &err)) {
		if (c.staged_loaded)
			staged_leave(&c.staged);
		status = cli_fail(&err, 0);
		goto cleanup;
	}
	/* OpenImageIO loads while the cache is read, only when something will need it */
	if (needs_openimageio(&c)) {
		/*
		 * A map with a mesh may need a quick bake: Embree's workers
		 * start before the preload takes the loader's lock, or the
		 * scene's first build waits for the whole load (scene/rays.h).
		 */
		for (i = 0; i < c.inputs.nfiles; i++)
			if (c.inputs.files[i].mesh >= 0)
				break;
		if (i < c.inputs.nfiles)
			ray_warm_up(threads);
		image_io_preload();
	}
	snprintf(run.rules_source, sizeof(run.rules_source), "%s", c.rules.source);
	for (i = 0; i < c.rules.nlayers && i < CHECK_RUN_LAYERS_MAX; i++)
		run.rule_layers[run.nrule_layers++] = c.rules.layers[i].path;
	snprintf(run.color_config, sizeof(run.color_config), "%s", color_config_source(c.color));
	if (args.cast)
		snprintf(run.rig, sizeof(run.rig), "%s", c.rig.path);
	for (i = 0; i < c.inputs.nfiles; i++) {
		if (!check_run_add_file(&run, c.inputs.files[i].path)) {
			error_set(&err, ERR_NOMEM, "out of memory");
			status = cli_fail(&err, 0);
			goto cleanup;
		}
	}
	if (prepare_cache(&c, &err) || run_all(&c, &run, threads, &err)) {
		if (c.staged_loaded)
			staged_leave(&c.staged);
		status = cli_fail(&err, 0);
		goto cleanup;
	}
	if (c.staged_loaded)
		staged_leave(&c.staged);	/* reports go where the user named them */
	if (args.cast && run_cast(&c, &run, &err)) {
		status = cli_fail(&err, 0);
		goto cleanup;
	}
	count_findings(&run);
	for (i = 0; i < run.nfiles; i++)
		if (run.files[i].tool_error)
			cli_error("%s", run.files[i].error);
	if (run.cast_note[0])
		cli_warning("--cast: %s", run.cast_note);
	status = run_status(&run);
	i = write_reports(&c, &run);
	if (i > status)
		status = i;
cleanup:
	check_run_release(&run);
	release_ctx(&c);
	release_args(&args);
	return status;
}

int cmd_check_validate(int nargs, char **args)
{
	struct check_args a;
	struct check_ctx c;
	struct error err = ERROR_INIT;
	char **argv = calloc((size_t)nargs + 3, sizeof(*argv));
	int status, i;

	if (!argv) {
		cli_error("out of memory");
		return EXIT_INTERNAL;
	}
	argv[0] = (char *)"check";
	argv[1] = (char *)"--staged";
	for (i = 0; i < nargs; i++)
		argv[2 + i] = args[i];
	memset(&c, 0, sizeof(c));
	status = parse_args(nargs + 2, argv, &a);
	if (status < 0)	/* -h among the options: not an option for a hook */
		status = cli_usage_error("hook", "'-h' is no option for the hook's check");
	if (!status) {
		c.args = &a;
		if (load_setup(&c, &err))
			status = cli_fail(&err, 0);
		for (i = 0; !status && i < a.nrules_paths; i++)
			if (rules_add(&c.rules, a.rules_paths[i], &err))
				status = cli_fail(&err, 0);
		release_ctx(&c);
	}
	release_args(&a);
	free(argv);
	return status;
}
