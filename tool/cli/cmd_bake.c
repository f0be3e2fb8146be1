/*
 * cmd_bake.c - 'lightable bake ao': a separate AO map baked in UV space.
 *
 * Nested subcommands follow git's builtin/bundle.c: 'bake' looks up its
 * subcommand in a small table.  Everything that can be checked before the
 * bake is (options, mesh, output path writable), so a bad run fails in
 * milliseconds; outputs are written to temporary siblings and renamed only
 * when every file of the run is complete.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "bake/ao.h"
#include "scene/uv_overlap.h"
#include "cli/commands.h"
#include "cli/options.h"
#include "cli/warm_up.h"
#include "core/clock.h"
#include "core/fsutil.h"
#include "io/image_format.h"
#include "io/image_io.h"
#include "io/mesh_io.h"

#define BAKE_AO_DEFAULT_SAMPLES 256
#define BAKE_AO_DEFAULT_RES 1024
#define BAKE_AO_DEFAULT_MARGIN 16
#define BAKE_AO_DEFAULT_ERROR 0.0		/* off: every texel traces its whole budget */
#define MAX_MATERIALS 64

static const char bake_group_usage[] =
	"usage: lightable bake ao MESH -o OUT [options]\n"
	"\n"
	"subcommands:\n"
	"  ao       bake an ambient-occlusion map (lightable bake ao -h)\n";

struct bake_args {
	const char *mesh_path, *out_path, *bent_path;
	const char *materials[MAX_MATERIALS];
	int nmaterials;
	double distance;		/* as given: scene units, or percent of the diagonal */
	int distance_percent;
	int help_shown;
	enum pixel_type type;
	struct ao_options ao;
};

enum { O_OUTPUT = 'o', O_RES = 256, O_SIZE, O_SAMPLES, O_ERROR, O_DISTANCE, O_FALLOFF, O_BACKFACES,
       O_SUPERSAMPLE, O_MARGIN, O_MATERIAL, O_BENT, O_TYPE, O_SEED, O_THREADS };

static const struct cli_option bake_options[] = {
	{ "output", 'o', "FILE", O_OUTPUT, "the AO map to write (required)" },
	{ "res", 0, "N", O_RES, "square map of N x N texels (default 1024)" },
	{ "size", 0, "WxH", O_SIZE, "map of W x H texels" },
	{ "samples", 0, "N", O_SAMPLES, "rays per texel at most (default 256; docs/bake.md)" },
	{ "error", 0, "E", O_ERROR, "stop a texel at an estimated standard error of E, after 16\n"
	  "rays at least (default 0: every texel traces N rays)" },
	{ "distance", 0, "D", O_DISTANCE, "max ray length in scene units, or D% of the bounding-box\n"
	  "diagonal; 0 = unlimited (default 5%)" },
	{ "falloff", 0, "MODE", O_FALLOFF, "none (binary visibility within D), linear (default), smooth" },
	{ "backfaces", 0, "MODE", O_BACKFACES, "count (back-face hits occlude, default) or ignore" },
	{ "supersample", 0, "N", O_SUPERSAMPLE, "1, 2 or 4: NxN sample positions per texel (default 1)" },
	{ "margin", 0, "PX|all", O_MARGIN, "gutter fill in texels (default 16); all = until islands meet" },
	{ "material", 0, "NAME", O_MATERIAL, "bake only this OBJ material's faces (repeatable); the\n"
	  "whole mesh still occludes" },
	{ "bent-normals", 0, "FILE", O_BENT, "also write the bent normal map (tangent space, 0..1)" },
	{ "type", 0, "T", O_TYPE, "uint8, uint16, half or float (default by extension)" },
	{ "seed", 0, "N", O_SEED, "scramble seed (default 0); same seed, same pixels" },
	{ "threads", 0, "N", O_THREADS, "worker threads, 0 = all cores (default 0)" },
	{ "quiet", 'q', NULL, CLI_ID_QUIET, "no summary line" },
	{ "verbose", 'v', NULL, CLI_ID_VERBOSE, "also mesh statistics, the time of each step and every\n"
	  "pair of materials that overlap" },
	CLI_OPT_HELP,
};

static const struct cli_spec bake_spec = {
	"bake ao",
	"usage: lightable bake ao MESH -o OUT [options]\n",
	"Bakes a separate ambient-occlusion map in the mesh's UV space (the talk's\n"
	"Secret #4: keep AO out of the diffuse map, apply it to ambient light only).\n"
	"OUT's extension picks the format: .exr (half, or --type float), .tif (16-bit\n"
	"or float), .png (16-bit, or --type uint8), .tga (8-bit); 8-bit maps are\n"
	"dithered.  Linear, one channel, top row = v 1.\n",
	bake_options, CLI_NOPTIONS(bake_options), NULL, 0
};

const struct command cmd_bake_entry = {
	"bake", cmd_bake, "bake texture maps from a mesh (bake ao)", &bake_spec, NULL
};

static int on_bake_option(void *ctx, int id, const char *value)
{
	static const char *const falloffs[] = { "none", "linear", "smooth" };
	static const char *const backfaces[] = { "count", "ignore" };
	static const char *const types[] = { "uint8", "uint16", "half", "float" };
	static const enum pixel_type type_of[] = { PIXEL_U8, PIXEL_U16, PIXEL_HALF, PIXEL_FLOAT };
	struct bake_args *a = ctx;
	long v;
	int k;

	switch (id) {
	case O_OUTPUT:
		a->out_path = value;
		break;
	case O_RES:
		if (cli_parse_int(value, 1, 65536, &v))
			return cli_usage_error("bake ao", "--res takes a size from 1 to 65536, not '%s'", value);
		a->ao.width = a->ao.height = (int)v;
		break;
	case O_SIZE:
		if (cli_parse_size(value, &a->ao.width, &a->ao.height))
			return cli_usage_error("bake ao", "--size takes WxH (e.g. 2048x1024), not '%s'", value);
		break;
	case O_SAMPLES:
		if (cli_parse_int(value, 1, 1 << 20, &v))
			return cli_usage_error("bake ao", "--samples takes a count from 1 to 1048576, not '%s'", value);
		a->ao.samples = (int)v;
		break;
	case O_ERROR:
		if (cli_parse_double(value, 0.0, 0.5, &a->ao.target_error))
			return cli_usage_error("bake ao", "--error takes a standard error from 0 to 0.5, not '%s'", value);
		break;
	case O_DISTANCE: {
		char buf[64];
		size_t len = strlen(value);

		a->distance_percent = len > 1 && value[len - 1] == '%';
		if (len >= sizeof(buf))
			return cli_usage_error("bake ao", "--distance '%s' is too long", value);
		memcpy(buf, value, len + 1);
		if (a->distance_percent)
			buf[len - 1] = '\0';
		if (cli_parse_double(buf, 0.0, 1e30, &a->distance))
			return cli_usage_error("bake ao", "--distance takes a length >= 0 or a percentage, not '%s'", value);
		break;
	}
	case O_FALLOFF:
		if ((k = cli_pick_name(value, falloffs, 3)) < 0)
			return cli_usage_error("bake ao", "--falloff takes none, linear or smooth, not '%s'", value);
		a->ao.falloff = (enum ao_falloff)k;
		break;
	case O_BACKFACES:
		if ((k = cli_pick_name(value, backfaces, 2)) < 0)
			return cli_usage_error("bake ao", "--backfaces takes count or ignore, not '%s'", value);
		a->ao.backfaces = (enum ao_backfaces)k;
		break;
	case O_SUPERSAMPLE:
		if (cli_parse_int(value, 1, 4, &v) || v == 3)
			return cli_usage_error("bake ao", "--supersample takes 1, 2 or 4, not '%s'", value);
		a->ao.supersample = (int)v;
		break;
	case O_MARGIN:
		if (!strcmp(value, "all"))
			a->ao.margin = -1;
		else if (cli_parse_int(value, 0, 65536, &v))
			return cli_usage_error("bake ao", "--margin takes texels >= 0 or 'all', not '%s'", value);
		else
			a->ao.margin = (int)v;
		break;
	case O_MATERIAL:
		if (a->nmaterials == MAX_MATERIALS)
			return cli_usage_error("bake ao", "at most %d --material options", MAX_MATERIALS);
		a->materials[a->nmaterials++] = value;
		break;
	case O_BENT:
		a->bent_path = value;
		a->ao.want_bent_normals = 1;
		break;
	case O_TYPE:
		if ((k = cli_pick_name(value, types, 4)) < 0)
			return cli_usage_error("bake ao", "--type takes uint8, uint16, half or float, not '%s'", value);
		a->type = type_of[k];
		break;
	case O_SEED:
		if (cli_parse_int(value, 0, INT32_MAX, &v))
			return cli_usage_error("bake ao", "--seed takes a whole number >= 0, not '%s'", value);
		a->ao.seed = (uint64_t)v;
		break;
	case O_THREADS:
		if (cli_parse_int(value, 0, 1024, &v))
			return cli_usage_error("bake ao", "--threads takes a count >= 0, not '%s'", value);
		a->ao.threads = (int)v;
		break;
	}
	return 0;
}

static int parse_args(int argc, char **argv, struct bake_args *a)
{
	int rc;

	memset(a, 0, sizeof(*a));
	a->ao.width = a->ao.height = BAKE_AO_DEFAULT_RES;
	a->ao.samples = BAKE_AO_DEFAULT_SAMPLES;
	a->ao.target_error = BAKE_AO_DEFAULT_ERROR;
	a->distance = AO_DEFAULT_DISTANCE_PERCENT;
	a->distance_percent = 1;
	a->ao.falloff = AO_DEFAULT_FALLOFF;
	a->ao.supersample = 1;
	a->ao.margin = BAKE_AO_DEFAULT_MARGIN;
	rc = cli_parse_one(&bake_spec, argc, argv, on_bake_option, a, "mesh", &a->mesh_path,
			   &a->help_shown);
	if (rc || a->help_shown)
		return rc;
	if (!a->out_path)
		return cli_usage_error("bake ao", "no output given (-o FILE)");
	if (a->bent_path && !strcmp(a->bent_path, a->out_path))
		return cli_usage_error("bake ao", "--bent-normals must differ from -o");
	return 0;
}

struct progress_state {
	const char *name;
	int last_percent;
};

static void show_progress(void *ctx, size_t done, size_t total)
{
	struct progress_state *p = ctx;
	int percent = total ? (int)(100 * done / total) : 100;

	if (percent == p->last_percent)
		return;
	p->last_percent = percent;
	fprintf(stderr, "\rbaking '%s': %3d%%%s", p->name, percent, percent == 100 ? "\n" : "");
	fflush(stderr);
}

static const char *material_name(const struct mesh *m, int32_t i)
{
	return i >= 0 && i < m->nmaterials ? m->materials[i].name : "(none)";
}

#define OVERLAP_PAIRS_SHOWN 3	/* pairs named without -v */

/* Pairs of different materials by texels, most first; ties by (a, b). */
static int cmp_pair_texels(const void *pa, const void *pb)
{
	const struct uv_overlap_pair *a = pa, *b = pb;

	if (a->texels != b->texels)
		return a->texels > b->texels ? -1 : 1;
	if (a->a != b->a)
		return a->a < b->a ? -1 : 1;
	return (a->b > b->b) - (a->b < b->b);
}

/*
 * Overlapping UV islands (scene/uv_overlap.h): every pair of materials,
 * the first few by size (all with -v) on one line, then the materials
 * whose islands overlap themselves.
 */
static int warn_overlap(const char *mesh, const struct mesh *m, const struct uv_overlap *o,
			size_t covered, struct error *err)
{
	struct uv_overlap_pair *between = malloc((o->npairs ? o->npairs : 1) * sizeof(*between));
	const struct uv_overlap_pair *self = NULL;
	char list[2048] = "", more[64] = "";
	size_t i, nbetween = 0, nself = 0, shown;
	int len = 0;

	if (!between)
		return error_set(err, ERR_NOMEM, "'%s': out of memory listing its UV overlaps", mesh);
	for (i = 0; i < o->npairs; i++) {
		if (o->pairs[i].a != o->pairs[i].b) {
			between[nbetween++] = o->pairs[i];
		} else {
			self = self ? self : &o->pairs[i];
			nself++;
		}
	}
	if (nbetween > 1)
		qsort(between, nbetween, sizeof(*between), cmp_pair_texels);
	shown = cli_verbosity < 2 && nbetween > OVERLAP_PAIRS_SHOWN ? OVERLAP_PAIRS_SHOWN : nbetween;
	for (i = 0; i < shown && len >= 0 && (size_t)len < sizeof(list); i++)
		len += snprintf(list + len, sizeof(list) - (size_t)len, "%s'%s' and '%s' on %zu texels (%.2f%%)",
				i ? ", " : "", material_name(m, between[i].a), material_name(m, between[i].b),
				between[i].texels, 100.0 * (double)between[i].texels / (double)covered);
	if (shown < nbetween)
		snprintf(more, sizeof(more), " and %zu more (-v lists them all)", nbetween - shown);
	if (nbetween == 1)
		cli_warning("'%s': UV islands of materials %s overlap; bake each material to its own map "
			    "with --material NAME", mesh, list);
	else if (nbetween)
		cli_warning("'%s': UV islands of %zu pairs of materials overlap: %s%s; bake each material "
			    "to its own map with --material NAME", mesh, nbetween, list, more);
	if (nself == 1) {
		cli_warning("'%s': overlapping UV islands on %zu texels (%.2f%%, within texels x %d-%d, "
			    "y %d-%d: mirrored, stacked or folded UVs?); the lowest-numbered triangle wins each texel",
			    mesh, self->texels, 100.0 * (double)self->texels / (double)covered,
			    self->x0, self->x1, self->y0, self->y1);
	} else if (nself) {
		list[0] = '\0';
		len = 0;
		for (i = 0; i < o->npairs && len >= 0 && (size_t)len < sizeof(list); i++)
			if (o->pairs[i].a == o->pairs[i].b)
				len += snprintf(list + len, sizeof(list) - (size_t)len, "%s'%s' on %zu texels (%.2f%%)",
						len ? ", " : "", material_name(m, o->pairs[i].a), o->pairs[i].texels,
						100.0 * (double)o->pairs[i].texels / (double)covered);
		cli_warning("'%s': overlapping UV islands within %zu materials: %s (mirrored, stacked or folded "
			    "UVs?); the lowest-numbered triangle wins each texel", mesh, nself, list);
	}
	free(between);
	return 0;
}

static void warn_topology(const struct bake_args *a, const struct mesh *m, const struct ao_stats *st)
{
	const char *mesh = a->mesh_path;

	if (st->raster.outside_tris)
		cli_warning("'%s': %zu triangles have UVs outside [0,1]; only their part inside the map is baked",
			    mesh, st->raster.outside_tris);
	if (st->raster.degenerate_uv_tris)
		cli_warning("'%s': %zu triangles have zero UV area and were skipped", mesh,
			    st->raster.degenerate_uv_tris);
	if (st->raster.degenerate_world_tris)
		cli_warning("'%s': %zu triangles have zero area and were skipped", mesh,
			    st->raster.degenerate_world_tris);
	if (m->topo.skipped_faces)
		cli_warning("'%s': %zu faces could not be loaded", mesh, m->topo.skipped_faces);
	if (cli_verbosity >= 2)
		fprintf(stderr, "'%s': %zu vertices, %zu triangles, %d materials; %zu boundary, %zu non-manifold, "
			"%zu UV-seam edges; %zu faces outside the half-edge mesh; %zu texels covered\n", mesh,
			m->nverts, m->ntris, m->nmaterials, m->topo.boundary_edges, m->topo.nonmanifold_edges,
			m->topo.uv_seam_edges, m->topo.unlinked_faces, st->covered_texels);
}

/* Selected triangles for --material; NULL selection = all. */
static int select_materials(const struct bake_args *a, const struct mesh *m, uint8_t **sel,
			    struct error *err)
{
	int i;
	size_t t;

	*sel = NULL;
	if (!a->nmaterials)
		return 0;
	*sel = calloc(m->ntris ? m->ntris : 1, 1);
	if (!*sel)
		return error_set(err, ERR_NOMEM, "out of memory");
	for (i = 0; i < a->nmaterials; i++) {
		int mi = mesh_find_material(m, a->materials[i]);
		if (mi < 0) {
			char names[512] = "";
			int k;
			for (k = 0; k < m->nmaterials && strlen(names) < sizeof(names) - 140; k++) {
				strcat(names, k ? ", " : "");
				strncat(names, m->materials[k].name, 128);
			}
			return error_set(err, ERR_NOTFOUND, "'%s' has no material '%s' (it has: %s)",
					 a->mesh_path, a->materials[i], m->nmaterials ? names : "none");
		}
		for (t = 0; t < m->ntris; t++)
			if (m->tri_material && m->tri_material[t] == mi)
				(*sel)[t] = 1;
	}
	return 0;
}

/*
 * Before anything else: each output's extension and --type checked against
 * the formats' table (io/image_format.h), in C, so that a format that cannot
 * hold them fails now without waiting for OpenImageIO's module, which keeps
 * loading on another thread until the write needs it.
 */
static int check_outputs(const struct bake_args *a, struct error *err)
{
	char ext[32];
	enum pixel_type t;

	image_format_extension(a->out_path, ext, sizeof(ext));
	if (image_format_type(a->out_path, ext, a->type, 1, &t, err))
		return -1;
	if (!a->bent_path)
		return 0;
	image_format_extension(a->bent_path, ext, sizeof(ext));
	return image_format_type(a->bent_path, ext, a->type, 3, &t, err);
}

/* Writes every output to its claimed temporary, then renames them all into place. */
static int write_outputs(const struct bake_args *a, const struct ao_result *res,
			 struct image_write_options *wopt, const char *out_tmp,
			 const char *bent_tmp, struct error *err)
{
	if (image_write_into(out_tmp, a->out_path, &res->ao, wopt, err))
		return -1;
	wopt->colorspace = "raw";	/* bent normals are data */
	if (a->bent_path && image_write_into(bent_tmp, a->bent_path, &res->bent, wopt, err))
		return -1;
	if (fs_commit(out_tmp, a->out_path, err))
		return -1;
	return a->bent_path ? fs_commit(bent_tmp, a->bent_path, err) : 0;
}

/* The --material names joined by 'sep', each between 'quote's; "all" when none. */
static void join_materials(const struct bake_args *a, const char *sep, const char *quote, char *out,
			   size_t size)
{
	int i, len = 0;

	snprintf(out, size, "all");
	for (i = 0; i < a->nmaterials && len >= 0 && (size_t)len < size; i++)
		len += snprintf(out + len, size - (size_t)len, "%s%s%s%s", i ? sep : "", quote,
				a->materials[i], quote);
}

/* "unlimited", "0.638577 (5% of the bounding-box diagonal), linear falloff", "0.5, no falloff" */
static void describe_distance(const struct bake_args *a, char *out, size_t size)
{
	static const char *const falloffs[] = { "no falloff", "linear falloff", "smooth falloff" };

	if (a->ao.distance <= 0.0)
		snprintf(out, size, "unlimited");
	else if (a->distance_percent)
		snprintf(out, size, "%.6g (%g%% of the bounding-box diagonal), %s", a->ao.distance,
			 a->distance, falloffs[a->ao.falloff]);
	else
		snprintf(out, size, "%.6g, %s", a->ao.distance, falloffs[a->ao.falloff]);
}

static int bake_ao_main(int argc, char **argv)
{
	struct bake_args a;
	struct mesh m;
	struct ao_result res;
	struct error err = ERROR_INIT;
	struct progress_state prog = { NULL, -1 };
	char out_tmp[4200] = "", bent_tmp[4200] = "";
	char meta_vals[16][700], materials[640], names[600], distance[128];
	struct image_meta meta[16];
	struct image_write_options wopt;
	uint8_t *sel = NULL;
	double diag, t_start, t_load, t_claim, t_write;
	int rc, nmeta = 0, status = EXIT_OK, module;

	memset(&m, 0, sizeof(m));
	memset(&res, 0, sizeof(res));
	rc = parse_args(argc, argv, &a);
	if (rc || a.help_shown)
		return rc;

	if (check_outputs(&a, &err))
		return cli_fail(&err, EXIT_OUTPUT);
	/*
	 * .png, .exr and .tga are written in C (io/image_native.h): then
	 * OpenImageIO's module is never loaded, and both cores trace.  A .tif
	 * output needs it: it loads on another thread while the mesh loads,
	 * rasterises and is traced (io/image_io.h); the write, the first image
	 * call, waits for what is left of it (-v's "outputs").
	 */
	module = !image_write_native(a.out_path) || (a.bent_path && !image_write_native(a.bent_path));
	cli_warm_up(a.ao.threads, CLI_WARM_RAYS | (module ? CLI_WARM_IMAGES : 0));
	t_start = clock_age_seconds();	/* start-up: with the worker threads' start */
	if (mesh_read(a.mesh_path, &m, &err))
		return cli_fail(&err, EXIT_INPUT);
	t_load = clock_age_seconds() - t_start;
	if (!m.corner_uvs) {
		error_set(&err, ERR_FORMAT, "'%s' has no UVs: AO is baked in UV space; unwrap the mesh first",
			  a.mesh_path);
		status = cli_fail(&err, EXIT_INPUT);
		goto cleanup;
	}
	if (select_materials(&a, &m, &sel, &err)) {
		status = cli_fail(&err, EXIT_INPUT);
		goto cleanup;
	}
	/*
	 * Claim the outputs now: an unwritable path fails before the bake, not
	 * after (whether the format holds the type was checked above).
	 */
	if (fs_temp_sibling(a.out_path, out_tmp, sizeof(out_tmp), &err) ||
	    (a.bent_path && fs_temp_sibling(a.bent_path, bent_tmp, sizeof(bent_tmp), &err))) {
		status = cli_fail(&err, EXIT_OUTPUT);
		goto cleanup;
	}
	diag = mesh_diagonal(&m);
	a.ao.distance = a.distance_percent ? a.distance * 0.01 * diag : a.distance;
	a.ao.tri_selected = sel;
	a.ao.name = a.mesh_path;
	a.ao.want_overlap = 1;
	if (isatty(STDERR_FILENO) && cli_verbosity >= 1) {
		prog.name = a.mesh_path;
		a.ao.progress = show_progress;
		a.ao.progress_ctx = &prog;
	}
	if (ao_bake(&m, &a.ao, &res, &err)) {
		status = cli_fail(&err, EXIT_INPUT);
		goto cleanup;
	}
	t_claim = clock_age_seconds();
	if (module && image_io_load(&err)) {	/* what is left of the module's loading, timed apart from the write */
		status = cli_fail(&err, EXIT_OUTPUT);
		goto cleanup;
	}
	t_claim = clock_age_seconds() - t_claim;
	if (res.stats.overlap_skipped)
		cli_warning("'%s': overlapping UV islands not searched for at %dx%d (more than 2^32 sample points)",
			    a.mesh_path, a.ao.width, a.ao.height);
	if (warn_overlap(a.mesh_path, &m, &res.overlap, res.stats.covered_texels, &err)) {
		status = cli_fail(&err, EXIT_INPUT);
		goto cleanup;
	}
	warn_topology(&a, &m, &res.stats);
	join_materials(&a, ", ", "'", names, sizeof(names));
	snprintf(materials, sizeof(materials), "%s%s", a.nmaterials ? a.nmaterials > 1 ? "materials " :
		 "material " : "", a.nmaterials ? names : "all materials");
	describe_distance(&a, distance, sizeof(distance));

	/*
	 * Bake settings travel with the map, the short ones first: TGA keeps
	 * only what fits in its 323-character comment.
	 */
#define META(key, ...) do { snprintf(meta_vals[nmeta], sizeof(meta_vals[0]), __VA_ARGS__); \
		meta[nmeta].name = key; meta[nmeta].value = meta_vals[nmeta]; nmeta++; } while (0)
	META("Software", "lightable %s", LIGHTABLE_VERSION);
	META("lightable:bake", "ao");
	META("lightable:samples", "%d", a.ao.samples);
	META("lightable:error_target", "%g", a.ao.target_error);
	META("lightable:distance", "%.9g", a.ao.distance);
	META("lightable:falloff", "%s", a.ao.falloff == AO_FALLOFF_NONE ? "none" :
	     a.ao.falloff == AO_FALLOFF_LINEAR ? "linear" : "smooth");
	META("lightable:backfaces", "%s", a.ao.backfaces == AO_BACKFACES_COUNT ? "count" : "ignore");
	META("lightable:supersample", "%d", a.ao.supersample);
	META("lightable:margin", "%d", a.ao.margin);
	META("lightable:seed", "%llu", (unsigned long long)a.ao.seed);
	META("lightable:error_rms", "%.6f", res.stats.error_rms);
	META("lightable:rays_mean", "%.2f", res.stats.rays_per_texel);
	join_materials(&a, ",", "", names, sizeof(names));
	META("lightable:materials", "%s", names);
	META("lightable:mesh", "%s", a.mesh_path);
#undef META
	memset(&wopt, 0, sizeof(wopt));
	wopt.type = a.type;
	wopt.colorspace = "linear";
	wopt.meta = meta;
	wopt.nmeta = nmeta;
	wopt.dither = 1;	/* only 8-bit outputs are dithered */
	t_write = clock_age_seconds();
	if (write_outputs(&a, &res, &wopt, out_tmp, bent_tmp, &err)) {
		status = cli_fail(&err, EXIT_OUTPUT);
		goto cleanup;
	}
	out_tmp[0] = bent_tmp[0] = '\0';
	t_write = clock_age_seconds() - t_write;
	if (cli_verbosity >= 1) {
		char target[96] = "";
		if (a.ao.target_error > 0.0)
			snprintf(target, sizeof(target), " (target %g; %.1f%% of texels at the budget above it)",
				 a.ao.target_error, 100.0 * (double)res.stats.texels_at_budget /
				 (double)res.stats.covered_texels);
		fprintf(stderr, "baked '%s' %dx%d, %s -> '%s': %.2f s (trace %.2f s, %.1f Mrays/s), "
			"%.1f rays/texel of %d, est. error %.4f rms%s, distance %s\n",
			a.mesh_path, a.ao.width, a.ao.height, materials, a.out_path, clock_age_seconds(),
			res.stats.seconds, res.stats.seconds > 0 ? (double)res.stats.rays / res.stats.seconds * 1e-6 : 0.0,
			res.stats.rays_per_texel, a.ao.samples, res.stats.error_rms, target, distance);
	}
	if (cli_verbosity >= 2)
		fprintf(stderr, "'%s': seconds: start-up %.3f, mesh load %.3f, outputs %.3f, raster %.3f, scene %.3f, "
			"trace %.3f, gutters %.3f, overlaps %.3f, write %.3f\n", a.mesh_path, t_start, t_load, t_claim,
			res.stats.seconds_raster, res.stats.seconds_scene, res.stats.seconds,
			res.stats.seconds_fill, res.stats.seconds_overlap, t_write);
cleanup:
	if (out_tmp[0])
		unlink(out_tmp);
	if (bent_tmp[0])
		unlink(bent_tmp);
	free(sel);
	ao_result_release(&res);
	mesh_release(&m);
	return status;
}

int cmd_bake(int argc, char **argv)
{
	if (argc < 2 || !strcmp(argv[1], "-h") || !strcmp(argv[1], "--help")) {
		fputs(bake_group_usage, argc < 2 ? stderr : stdout);
		return argc < 2 ? EXIT_USAGE : EXIT_OK;
	}
	if (!strcmp(argv[1], "ao"))
		return bake_ao_main(argc - 1, argv + 1);
	cli_error("unknown bake target '%s' (lightable bake ao)", argv[1]);
	return EXIT_USAGE;
}
