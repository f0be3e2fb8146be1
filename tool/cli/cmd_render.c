/*
 * cmd_render.c - 'lightable render': an asset under the sun/shadow rig, in
 * sun and in shadow side by side, or with the sun swept around it.
 *
 * Thin, like cmd_bake.c: options, then every output claimed (a temporary
 * sibling each) before anything is loaded, so an unwritable path fails
 * first; the scene loads (render/render_scene.h: every bad input fails
 * here, naming its file and line), the frames render (render/render.h),
 * the picture side turns them into the display image (render/display.h,
 * render/sheet.h); each output is written to its temporary and all are
 * renamed into place only when every one is complete.
 */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "cli/commands.h"
#include "cli/options.h"
#include "cli/warm_up.h"
#include "core/clock.h"
#include "core/fsutil.h"
#include "io/color.h"
#include "io/image_io.h"
#include "io/rig.h"
#include "render/compare_write.h"
#include "render/display.h"
#include "render/render.h"
#include "render/render_write.h"

#define RENDER_DEFAULT_SIZE 1024
#define RENDER_DEFAULT_AA 2
#define METER_GREY 0.18	/* the photographer's 18% grey card, and display middle grey (sRGB code 118) */
#define RENDER_DEFAULT_FOV 30.0	/* vertical; a portrait lens: 2 atan(12 / 45) on a 24 mm high frame */

enum view_choice { VIEW_BOTH = 0, VIEW_SUN, VIEW_SHADOW };

struct render_args {
	const char *input, *out_path, *exr_path, *aov_path, *html_path, *rig_path, *colorconfig;
	const char *display, *view_transform;
	struct camera_view view;
	int yaw_given, pitch_given;
	enum camera_preset preset;
	int model_given;
	enum shading_model model;
	enum view_choice views;
	int sweep;			/* 0: the rig's sun only */
	double exposure;
	int texture_size;		/* --texture-size N; 0 = each skin material's own */
	int compare;			/* --compare: every skin approach (render/compare.h) */
	int view_given;
	int json, threads, aa, sun_samples, help_shown;
};

enum { O_OUTPUT = 'o', O_RIG = 256, O_MODEL, O_CAMERA, O_YAW, O_PITCH, O_FOV, O_SIZE, O_AA,
       O_SUN_SAMPLES, O_VIEW, O_SWEEP, O_EXPOSURE, O_DISPLAY, O_VIEW_TRANSFORM, O_EXR, O_AOV,
       O_HTML, O_FORMAT, O_COLORCONFIG, O_THREADS, O_TEXTURE_SIZE, O_COMPARE };

static const struct cli_option render_options[] = {
	{ "output", 'o', "FILE", O_OUTPUT, "the display image to write, .png (required)" },
	{ "rig", 0, "FILE", O_RIG, "light rig (default presets/rigs/sun_shadow.rig)" },
	{ "model", 0, "NAME", O_MODEL, "shade every material with this model: lambert, wrap,\n"
	  "blinn_phong, hair, cloth, sheen, or a skin model: skin.lambert, skin.sog,\n"
	  "skin.12tap_separate, skin.12tap_combined, skin.bent_normals, skin.blended_normals,\n"
	  "skin.reference (default: each material's own)" },
	{ "compare", 0, NULL, O_COMPARE, "every skin approach on the skin materials (skin.lambert, sog,\n"
	  "12tap_separate, 12tap_combined, bent_normals, blended_normals,\n"
	  "reference): a sheet with each one's difference from skin.reference,\n"
	  "a table (or --format json) of their times and errors" },
	{ "texture-size", 0, "N", O_TEXTURE_SIZE, "the skin models' texture-space passes over N x N texels\n"
	  "(default: each material's resolution, else its diffuse map's size)" },
	{ "camera", 0, "NAME", O_CAMERA, "front (default), three-quarter, side or back" },
	{ "yaw", 0, "DEG", O_YAW, "camera turned about +Y from the front (+Z) towards +X" },
	{ "pitch", 0, "DEG", O_PITCH, "camera raised, looking down, in (-90, 90)" },
	{ "fov", 0, "DEG", O_FOV, "vertical field of view (default 30)" },
	{ "size", 0, "WxH", O_SIZE, "pixels of each view (default 1024x1024)" },
	{ "aa", 0, "N", O_AA, "N x N samples per pixel, 1..16 (default 2)" },
	{ "sun-samples", 0, "N", O_SUN_SAMPLES, "shadow rays per sample on the sun's disc, 1..64\n"
	  "(default 1; a rig with angular_diameter 0 needs 1)" },
	{ "view", 0, "NAME", O_VIEW, "sun (direct + ambient), shadow (ambient only) or both\n"
	  "side by side (default)" },
	{ "sweep", 0, "N", O_SWEEP, "N sun azimuths around the asset at the rig's elevation,\n"
	  "one sheet (2..360)" },
	{ "exposure", 0, "EV", O_EXPOSURE, "stops over the rig's incident metering (default 0)" },
	{ "display", 0, "NAME", O_DISPLAY, "OpenColorIO display (default: the config's)" },
	{ "view-transform", 0, "NAME", O_VIEW_TRANSFORM, "OpenColorIO view (default: the display's)" },
	{ "exr", 0, "FILE", O_EXR, "also write the linear beauty (before exposure and tonemap)" },
	{ "aov", 0, "FILE", O_AOV, "also write the AOVs as one multi-layer EXR: N, P, albedo,\n"
	  "direct, ambient, visibility, ao, coverage" },
	{ "html", 0, "FILE", O_HTML, "with --sweep: also write one self-contained page with the\n"
	  "frames, a slider and arrow keys to move the light" },
	{ "format", 0, "FMT", O_FORMAT, "text (default) or json, on stdout" },
	{ "colorconfig", 0, "FILE", O_COLORCONFIG, "OpenColorIO config (default: $OCIO, then the bundled one)" },
	{ "threads", 0, "N", O_THREADS, "worker threads, 0 = all cores (default 0)" },
	{ "quiet", 'q', NULL, CLI_ID_QUIET, "no summary line" },
	{ "verbose", 'v', NULL, CLI_ID_VERBOSE, "also print per-pass timings, rays and materials" },
	CLI_OPT_HELP,
};

static const struct cli_spec render_spec = {
	"render",
	"usage: lightable render ASSET|MESH -o OUT.png [options]\n",
	"Renders an asset (an .asset manifest, or a mesh with its MTL) under the\n"
	"sun/shadow rig, in linear light, with each material's shading model:\n"
	"  direct  = albedo * E_sun * max(N.L, 0) * visibility * model\n"
	"  ambient = albedo * AO * E_ambient\n"
	"The 'sun' view is direct + ambient, the 'shadow' view ambient alone, from the\n"
	"same camera hits; the summary prints their mean-luminance ratio.  --sweep moves\n"
	"the sun around the asset (the talk's Secret #1: hacks look great in stills).\n",
	render_options, CLI_NOPTIONS(render_options),
	"Exit status: 0 ok, 2 bad command line, 3 an input is missing or malformed,\n"
	"4 an output could not be written, 5 internal error.\n",
	0
};

const struct command cmd_render_entry = {
	"render", cmd_render, "preview an asset under the sun/shadow rig", &render_spec, NULL
};

static int on_render_option(void *ctx, int id, const char *value)
{
	static const char *const views[] = { "both", "sun", "shadow" };
	static const char *const formats[] = { "text", "json" };
	struct render_args *a = ctx;
	double d;
	long v;
	int k;

	switch (id) {
	case O_OUTPUT: a->out_path = value; break;
	case O_RIG: a->rig_path = value; break;
	case O_EXR: a->exr_path = value; break;
	case O_AOV: a->aov_path = value; break;
	case O_HTML: a->html_path = value; break;
	case O_DISPLAY: a->display = value; break;
	case O_VIEW_TRANSFORM: a->view_transform = value; break;
	case O_COLORCONFIG: a->colorconfig = value; break;
	case O_MODEL:
		if (shading_model_parse(value, &a->model))
			return cli_usage_error("render", "--model takes one of %s, not '%s'", SHADING_MODEL_NAMES,
					       value);
		a->model_given = 1;
		break;
	case O_CAMERA:
		if (camera_preset_parse(value, &a->preset))
			return cli_usage_error("render", "--camera takes front, three-quarter, side or back, "
					       "not '%s'", value);
		break;
	case O_YAW:
		if (cli_parse_double(value, -360.0, 360.0, &a->view.yaw_deg))
			return cli_usage_error("render", "--yaw takes degrees in [-360, 360], not '%s'", value);
		a->yaw_given = 1;
		break;
	case O_PITCH:
		if (cli_parse_double(value, -89.9, 89.9, &a->view.pitch_deg))
			return cli_usage_error("render", "--pitch takes degrees in (-90, 90), not '%s'", value);
		a->pitch_given = 1;
		break;
	case O_FOV:
		if (cli_parse_double(value, 0.1, 170.0, &a->view.fov_deg))
			return cli_usage_error("render", "--fov takes degrees in [0.1, 170], not '%s'", value);
		break;
	case O_SIZE:
		if (cli_parse_size(value, &a->view.width, &a->view.height))
			return cli_usage_error("render", "--size takes WxH, each 1..65536 (e.g. 1024x1024), "
					       "not '%s'", value);
		break;
	case O_AA:
		if (cli_parse_int(value, 1, RENDER_MAX_AA, &v))
			return cli_usage_error("render", "--aa takes 1..%d (N x N samples per pixel), not '%s'",
					       RENDER_MAX_AA, value);
		a->aa = (int)v;
		break;
	case O_SUN_SAMPLES:
		if (cli_parse_int(value, 1, RENDER_MAX_SUN_SAMPLES, &v))
			return cli_usage_error("render", "--sun-samples takes 1..%d, not '%s'",
					       RENDER_MAX_SUN_SAMPLES, value);
		a->sun_samples = (int)v;
		break;
	case O_VIEW:
		if ((k = cli_pick_name(value, views, 3)) < 0)
			return cli_usage_error("render", "--view takes sun, shadow or both, not '%s'", value);
		a->views = (enum view_choice)k;
		a->view_given = 1;
		break;
	case O_SWEEP:
		if (cli_parse_int(value, 2, RENDER_MAX_SUNS, &v))
			return cli_usage_error("render", "--sweep takes 2..%d sun positions, not '%s'",
					       RENDER_MAX_SUNS, value);
		a->sweep = (int)v;
		break;
	case O_EXPOSURE:
		if (cli_parse_double(value, -64.0, 64.0, &d))
			return cli_usage_error("render", "--exposure takes stops in [-64, 64], not '%s'", value);
		a->exposure = d;
		break;
	case O_FORMAT:
		if ((k = cli_pick_name(value, formats, 2)) < 0)
			return cli_usage_error("render", "--format takes text or json, not '%s'", value);
		a->json = k == 1;
		break;
	case O_COMPARE:
		a->compare = 1;
		break;
	case O_TEXTURE_SIZE:
		if (cli_parse_int(value, SKIN_RESOLUTION_MIN, SKIN_RESOLUTION_MAX, &v))
			return cli_usage_error("render", "--texture-size takes %d..%d texels, not '%s'",
					       SKIN_RESOLUTION_MIN, SKIN_RESOLUTION_MAX, value);
		a->texture_size = (int)v;
		break;
	case O_THREADS:
		if (cli_parse_int(value, 0, 1024, &v))
			return cli_usage_error("render", "--threads takes a count >= 0, not '%s'", value);
		a->threads = (int)v;
		break;
	}
	return 0;
}

/* 1 when path ends in ext (".png"). */
static int has_extension(const char *path, const char *ext)
{
	size_t n = strlen(path), k = strlen(ext);

	return n > k && !strcmp(path + n - k, ext);
}

static int parse_args(int argc, char **argv, struct render_args *a)
{
	const char *outs[4];
	int rc, i, j;

	memset(a, 0, sizeof(*a));
	a->view.width = a->view.height = RENDER_DEFAULT_SIZE;
	a->view.fov_deg = RENDER_DEFAULT_FOV;
	a->aa = RENDER_DEFAULT_AA;
	a->sun_samples = 1;
	a->preset = CAMERA_FRONT;
	rc = cli_parse_one(&render_spec, argc, argv, on_render_option, a, "asset or mesh", &a->input,
			   &a->help_shown);
	if (rc || a->help_shown)
		return rc;
	if (!a->out_path)
		return cli_usage_error("render", "no output given (-o FILE.png)");
	/* checked here, so a wrong extension fails before anything is touched */
	if (!has_extension(a->out_path, ".png"))
		return cli_usage_error("render", "-o '%s': the display image is a .png", a->out_path);
	if (a->exr_path && !has_extension(a->exr_path, ".exr"))
		return cli_usage_error("render", "--exr '%s': the linear beauty is an .exr", a->exr_path);
	if (a->aov_path && !has_extension(a->aov_path, ".exr"))
		return cli_usage_error("render", "--aov '%s': the AOV layers are an .exr", a->aov_path);
	if (a->html_path && !a->sweep)
		return cli_usage_error("render", "--html writes the sweep's page: give --sweep N too");
	if (a->compare && a->model_given)
		return cli_usage_error("render", "--compare renders every skin model: leave out --model");
	if (a->compare && (a->exr_path || a->aov_path || a->view_given))
		return cli_usage_error("render", "--compare shows the sun view of every approach: leave out %s",
				       a->exr_path ? "--exr" : a->aov_path ? "--aov" : "--view");
	if (a->html_path && !has_extension(a->html_path, ".html"))
		return cli_usage_error("render", "--html '%s': the sweep page is an .html", a->html_path);
	outs[0] = a->out_path;
	outs[1] = a->exr_path;
	outs[2] = a->aov_path;
	outs[3] = a->html_path;
	for (i = 0; i < 4; i++)
		for (j = i + 1; j < 4; j++)
			if (outs[i] && outs[j] && !strcmp(outs[i], outs[j]))
				return cli_usage_error("render", "two outputs are both '%s'", outs[i]);
	return 0;
}

/* Everything a run holds, released in one place. */
struct render_run {
	struct render_args a;
	struct color_config *colors;
	struct rig rig;
	struct render_scene scene;
	int scene_loaded;
	struct camera cam;
	struct vec3 *suns;
	struct render_result res;
	struct skin_light skin;			/* the skin materials' texture-space light */
	int skin_ready;
	struct compare_result cmp;		/* --compare */
	struct display disp;
	struct image sheet;
	struct render_frame frames[RENDER_MAX_SUNS + 1];	/* what the sheet and the page show */
	char labels[RENDER_MAX_SUNS + 1][48];
	int nframes;
	char title[600];
	char out_tmp[4200], exr_tmp[4200], aov_tmp[4200], html_tmp[4200];
	double t_start, load_ms, tonemap_ms;
};

static void run_release(struct render_run *r)
{
	if (r->out_tmp[0])
		unlink(r->out_tmp);
	if (r->exr_tmp[0])
		unlink(r->exr_tmp);
	if (r->aov_tmp[0])
		unlink(r->aov_tmp);
	if (r->html_tmp[0])
		unlink(r->html_tmp);
	image_release(&r->sheet);
	render_result_release(&r->res);
	if (r->skin_ready)
		skin_light_release(&r->skin);
	compare_result_release(&r->cmp);
	free(r->suns);
	if (r->scene_loaded)
		render_scene_release(&r->scene);
	color_config_free(r->colors);
}

/* Claims every output: an unwritable path fails before anything is loaded. */
static int claim_outputs(struct render_run *r, struct error *err)
{
	const struct render_args *a = &r->a;

	return fs_temp_sibling(a->out_path, r->out_tmp, sizeof(r->out_tmp), err) ||
	       (a->exr_path && fs_temp_sibling(a->exr_path, r->exr_tmp, sizeof(r->exr_tmp), err)) ||
	       (a->aov_path && fs_temp_sibling(a->aov_path, r->aov_tmp, sizeof(r->aov_tmp), err)) ||
	       (a->html_path && fs_temp_sibling(a->html_path, r->html_tmp, sizeof(r->html_tmp), err));
}

static int load(struct render_run *r, struct error *err)
{
	struct render_scene_options so;
	struct tonemap tm;
	char rig_path[4096];

	r->colors = color_config_load(r->a.colorconfig, err);
	if (!r->colors)
		return -1;
	if (r->a.rig_path)
		snprintf(rig_path, sizeof(rig_path), "%s", r->a.rig_path);
	else if (paths_data_file("rigs/sun_shadow.rig", rig_path, sizeof(rig_path), err))
		return -1;
	if (rig_load(rig_path, &r->rig, err))
		return -1;
	if (r->rig.sun_angular_diameter_deg == 0.0 && r->a.sun_samples > 1)
		r->a.sun_samples = 1;	/* a point sun: one ray says it all */
	/*
	 * --exposure adds to the rig's incident metering: an 18% grey card
	 * facing the sun shows as display middle grey (linear 0.18).
	 */
	if (tonemap_load(NULL, &tm, err) ||
	    display_init(&r->disp, r->colors, &tm, r->a.display, r->a.view_transform,
			 (float)(r->a.exposure + tonemap_exposure_for(&tm, METER_GREY * rig_incident_luminance(&r->rig),
									 METER_GREY)), err))
		return -1;
	memset(&so, 0, sizeof(so));
	so.materials.colors = r->colors;
	so.materials.model_override = r->a.model_given || r->a.compare;
	so.materials.override_skin_only = r->a.compare;
	/* --compare loads with a texture-space model, then switches (they all read the same maps) */
	so.materials.model = r->a.compare ? MODEL_SKIN_REFERENCE : r->a.model;
	so.threads = r->a.threads;
	if (render_scene_load(&r->scene, r->a.input, &so, err))
		return -1;
	r->scene_loaded = 1;
	return 0;
}

/* 1 when a and b name the same existing file. */
static int same_file(const char *a, const char *b)
{
	struct stat sa, sb;

	return a && b && !stat(a, &sa) && !stat(b, &sb) && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

/*
 * An output that names one of the inputs (a map, the mesh, the asset, the
 * rig) would replace it when the outputs are renamed into place: refused,
 * after loading (the inputs are known then) and before anything is written.
 */
static int check_outputs_not_inputs(const struct render_run *r, struct error *err)
{
	const struct render_args *a = &r->a;
	const struct material_set *ms = &r->scene.materials;
	const char *outs[4] = { a->out_path, a->exr_path, a->aov_path, a->html_path };
	const char *ins[4] = { a->input, r->scene.asset.mesh, r->scene.mesh.mtl_path, r->rig.path };
	int i, k;

	for (i = 0; i < 4; i++) {
		for (k = 0; k < 4; k++)
			if (same_file(outs[i], ins[k]))
				return error_set(err, ERR_INVALID, "output '%s' is the input '%s'", outs[i], ins[k]);
		for (k = 0; k < ms->ntextures; k++)
			if (same_file(outs[i], ms->textures[k].map->path))
				return error_set(err, ERR_INVALID, "output '%s' is the %s map '%s'", outs[i],
						 map_role_name(ms->textures[k].role), ms->textures[k].map->path);
	}
	return 0;
}

/* Warnings the scene collected, and the one about AO. */
static void warn_scene(const struct render_run *r)
{
	const struct render_scene *s = &r->scene;
	int i, any_ao = 0, any_space = 0;

	for (i = 0; i < s->materials.nwarnings; i++)
		cli_warning("%s", s->materials.warnings[i]);
	for (i = 0; i <= s->materials.nmaterials; i++) {
		any_ao |= s->materials.materials[i].tex[MAP_AO] != NULL;
		any_space |= shading_texture_space(s->materials.materials[i].shading.model);
	}
	if (!any_ao)
		cli_warning("'%s': no AO map, so the ambient term uses AO = 1", r->a.input);
	if (any_space && !s->units_given)
		cli_warning("'%s': no [asset] units_per_mm, so the skin models take the mesh to be in metres "
			    "(units_per_mm = %g); their scattering is in mm", r->a.input, RENDER_UNITS_PER_MM);
}

/* The skin materials' texture-space light for the render's suns, when any material needs it. */
static int light_skin(struct render_run *r, const struct render_options *opt, int with_ambient,
		      int all_skin, struct error *err)
{
	struct skin_light_options so;
	int i;

	memset(&so, 0, sizeof(so));
	so.resolution = r->a.texture_size;
	so.all_skin = all_skin;
	so.sun_samples = opt->sun_samples;
	so.sun_angular_diameter_deg = opt->sun_angular_diameter_deg;
	so.threads = opt->threads;
	if (skin_light_init(&r->skin, &r->scene, &so, err))
		return -1;
	r->skin_ready = 1;
	for (i = 0; i < r->skin.nwarnings; i++)
		cli_warning("%s", r->skin.warnings[i]);
	if (!r->skin.nmats)
		return 0;
	return skin_light_irradiance(&r->skin, &r->scene, opt->suns, opt->nsuns, opt->sun_irradiance,
				     opt->ambient_irradiance, with_ambient, &so, err);
}

static int render(struct render_run *r, struct error *err)
{
	struct render_options opt;
	struct vec3 rig_sun = v3((float)r->rig.sun_direction[0], (float)r->rig.sun_direction[1],
				 (float)r->rig.sun_direction[2]);
	double e[3];
	int k, n = r->a.sweep ? r->a.sweep : 1;

	if (!r->a.yaw_given || !r->a.pitch_given) {
		struct camera_view pv = r->a.view;

		camera_preset_view(r->a.preset, &pv);
		if (!r->a.yaw_given)
			r->a.view.yaw_deg = pv.yaw_deg;
		if (!r->a.pitch_given)
			r->a.view.pitch_deg = pv.pitch_deg;
	}
	if (camera_frame(&r->cam, &r->a.view, r->scene.lo, r->scene.hi, err))
		return -1;
	r->suns = malloc((size_t)n * sizeof(*r->suns));
	if (!r->suns)
		return error_set(err, ERR_NOMEM, "out of memory");
	for (k = 0; k < n; k++)
		r->suns[k] = render_sweep_sun(rig_sun, k, n);
	memset(&opt, 0, sizeof(opt));
	opt.aa = r->a.aa;
	opt.sun_samples = r->a.sun_samples;
	opt.threads = r->a.threads;
	opt.nsuns = n;
	opt.suns = r->suns;
	rig_sun_irradiance(&r->rig, e);
	for (k = 0; k < 3; k++)
		opt.sun_irradiance[k] = (float)e[k];
	rig_ambient_irradiance(&r->rig, e);
	for (k = 0; k < 3; k++)
		opt.ambient_irradiance[k] = (float)e[k];
	opt.sun_angular_diameter_deg = r->rig.sun_angular_diameter_deg;
	opt.want_aovs = r->a.aov_path != NULL;
	if (r->a.compare) {
		struct compare_options co;

		memset(&co, 0, sizeof(co));
		co.render = opt;
		co.skin.resolution = r->a.texture_size;
		if (compare_run(&r->scene, &r->cam, &co, &r->cmp, err))
			return -1;
		for (k = 0; k < r->cmp.nwarnings; k++)
			cli_warning("%s", r->cmp.warnings[k]);
		return 0;
	}
	/*
	 * The skin lightmaps of the ambient alone make the shadow view's
	 * diffused ambient; without that view (or the AOVs), the shadow frame
	 * takes the unblurred ambient term and one pass per sun is saved.
	 */
	if (light_skin(r, &opt, (r->a.views != VIEW_SUN && !r->a.sweep) || opt.want_aovs, 0, err) ||
	    skin_light_pass(&r->skin, &r->scene, opt.threads, err))
		return -1;
	opt.skin = r->skin.nmats ? &r->skin : NULL;
	return render_frames(&r->scene, &r->cam, &opt, &r->res, err);
}

/* The models the materials in view use, "lambert" or "lambert, hair". */
static void models_in_view(const struct render_run *r, char *out, size_t size)
{
	const struct material_set *ms = &r->scene.materials;
	size_t len = 0;
	int i, j, m;

	out[0] = '\0';
	for (m = 0; m < MODEL_COUNT; m++)
		for (i = 0; i <= ms->nmaterials; i++) {
			if (ms->materials[i].shading.model != (enum shading_model)m ||
			    !r->res.stats.material_samples[i])
				continue;
			for (j = 0; j < i; j++)
				if (ms->materials[j].shading.model == (enum shading_model)m &&
				    r->res.stats.material_samples[j])
					break;
			if (j == i && len < size)
				len += (size_t)snprintf(out + len, size - len, "%s%s", len ? ", " : "",
							shading_model_name((enum shading_model)m));
		}
}

/* The frames shown: the views, or the sweep's suns, each labelled with its mean luminance. */
static void pick_frames(struct render_run *r)
{
	const struct render_args *a = &r->a;
	int i, n = 0;

	if (a->sweep) {
		for (i = 0; i < r->res.nsuns; i++) {
			snprintf(r->labels[n], sizeof(r->labels[n]), "azimuth %.0f\xc2\xb0",
				 render_sun_azimuth_deg(r->suns[i]));
			r->frames[n++].linear = &r->res.sun[i];
		}
	} else {
		if (a->views != VIEW_SHADOW) {
			snprintf(r->labels[n], sizeof(r->labels[n]), "sun");
			r->frames[n++].linear = &r->res.sun[0];
		}
		if (a->views != VIEW_SUN) {
			snprintf(r->labels[n], sizeof(r->labels[n]), "shadow");
			r->frames[n++].linear = &r->res.shadow;
		}
	}
	for (i = 0; i < n; i++) {
		r->frames[i].label = r->labels[i];
		r->frames[i].mean_luminance = render_mean_luminance(r->frames[i].linear);
	}
	r->nframes = n;
}

/* The display image: the frames on one labelled sheet (render_write.h). */
static int compose_sheet(struct render_run *r, struct error *err)
{
	struct render_picture pic;
	char models[128], shown[160], lum[512], caption[800];
	double t0 = clock_wall_seconds(), sun_l = render_mean_luminance(&r->res.sun[0]);
	double shadow_l = render_mean_luminance(&r->res.shadow);

	pick_frames(r);
	models_in_view(r, models, sizeof(models));
	render_title(r->title, sizeof(r->title), r->a.input, r->rig.path,
		     models[0] ? models : "(nothing in view)");
	display_describe(&r->disp, shown, sizeof(shown));
	render_luminance_caption(lum, sizeof(lum), r->frames, r->nframes);
	if (shadow_l > 0.0 && !r->a.sweep)
		snprintf(caption, sizeof(caption), "%s; sun / shadow %.2f; %s", lum, sun_l / shadow_l, shown);
	else
		snprintf(caption, sizeof(caption), "%s; %s", lum, shown);
	memset(&pic, 0, sizeof(pic));
	pic.display = &r->disp;
	pic.title = r->title;
	pic.caption = caption;
	pic.threads = r->res.stats.threads;
	if (render_sheet(r->frames, r->nframes, &pic, &r->sheet, err))
		return -1;
	r->tonemap_ms = 1e3 * (clock_wall_seconds() - t0);
	return 0;
}

/* Where the skin models' mm came from, for the compare's caption and table. */
static void units_text(const struct render_run *r, char *out, size_t size)
{
	snprintf(out, size, "units_per_mm %g (%s)", r->scene.units_per_mm,
		 r->scene.units_given ? "the asset's" : "the default: no [asset] units_per_mm");
}

/* --compare's sheet: the approaches and their heat maps (compare_write.h). */
static int compose_compare_sheet(struct render_run *r, struct error *err)
{
	struct render_picture pic;
	char shown[160], units[160], caption[800];
	double t0 = clock_wall_seconds();
	int k;

	render_title(r->title, sizeof(r->title), r->a.input, r->rig.path, "compare");
	display_describe(&r->disp, shown, sizeof(shown));
	units_text(r, units, sizeof(units));
	snprintf(caption, sizeof(caption), "texture space %dx%d, %s; errors in linear RGB over covered pixels; %s",
		 r->cmp.texture_width, r->cmp.texture_height, units, shown);
	memset(&pic, 0, sizeof(pic));
	pic.display = &r->disp;
	pic.title = r->title;
	pic.caption = caption;
	pic.threads = r->cmp.threads;
	if (compare_write_sheet(&r->cmp, &pic, &r->sheet, err))
		return -1;
	for (k = 0; r->a.sweep && k < r->a.sweep; k++)
		snprintf(r->labels[k], sizeof(r->labels[k]), "azimuth %.0f\xc2\xb0",
			 render_sun_azimuth_deg(r->suns[k]));
	r->tonemap_ms = 1e3 * (clock_wall_seconds() - t0);
	return 0;
}

static int write_outputs(struct render_run *r, struct error *err)
{
	const struct render_args *a = &r->a;
	struct image_write_options wo;
	const struct image *beauty = a->views == VIEW_SHADOW ? &r->res.shadow : &r->res.sun[0];

	/*
	 * OpenImageIO's PNG writer options (its format documentation, "PNG"):
	 * zlib level 1 with the 'up' filter (PNG_FILTER_UP = 32) encoded a
	 * 2048 x 1100 sun | shadow sheet in 0.11 s instead of 0.29 s at the
	 * defaults (level 6, adaptive filters), for a file 22% larger.
	 */
	static const struct image_meta png_fast[2] = {
		{ "png:compressionLevel", "1" }, { "png:filter", "32" }
	};

	memset(&wo, 0, sizeof(wo));
	wo.type = PIXEL_U8;
	wo.meta = png_fast;
	wo.nmeta = 2;
	if (strstr(r->disp.display, "sRGB"))
		wo.colorspace = "sRGB";
	if (image_write_into(r->out_tmp, a->out_path, &r->sheet, &wo, err))
		return -1;
	if (a->exr_path) {
		memset(&wo, 0, sizeof(wo));
		wo.type = PIXEL_FLOAT;
		wo.colorspace = "linear";
		if (image_write_into(r->exr_tmp, a->exr_path, beauty, &wo, err))
			return -1;
	}
	if (a->aov_path) {
		static const char *const names[AOV_COUNT] = {
			"N", "P", "albedo", "direct", "ambient", "visibility", "ao", "coverage"
		};
		static const char *const letters[AOV_COUNT] = {
			"XYZ", "XYZ", "RGB", "RGB", "RGB", "Y", "Y", "Y"
		};
		struct image_layer layers[AOV_COUNT];
		int k;

		for (k = 0; k < AOV_COUNT; k++) {
			layers[k].name = names[k];
			layers[k].channels = letters[k];
			layers[k].img = &r->res.aov[k];
			/* positions far from the origin need float; half keeps 11 bits */
			layers[k].type = k == AOV_P ? PIXEL_FLOAT : PIXEL_HALF;
		}
		if (image_write_layers_into(r->aov_tmp, a->aov_path, layers, AOV_COUNT, NULL, err))
			return -1;
	}
	if (a->html_path) {
		struct render_picture pic;
		const char *labels[RENDER_MAX_SUNS];
		int k;

		memset(&pic, 0, sizeof(pic));
		pic.display = &r->disp;
		pic.title = r->title;
		pic.threads = a->compare ? r->cmp.threads : r->res.stats.threads;
		for (k = 0; k < a->sweep; k++)
			labels[k] = r->labels[k];
		if (a->compare ? compare_write_sweep_html_into(r->html_tmp, a->html_path, &r->cmp, a->sweep, labels,
							       &pic, err)
			       : render_write_sweep_html_into(r->html_tmp, a->html_path, r->frames, r->nframes, &pic, err))
			return -1;
	}
	if (fs_commit(r->out_tmp, a->out_path, err))
		return -1;
	r->out_tmp[0] = '\0';
	if (a->exr_path) {
		if (fs_commit(r->exr_tmp, a->exr_path, err))
			return -1;
		r->exr_tmp[0] = '\0';
	}
	if (a->aov_path) {
		if (fs_commit(r->aov_tmp, a->aov_path, err))
			return -1;
		r->aov_tmp[0] = '\0';
	}
	if (a->html_path) {
		if (fs_commit(r->html_tmp, a->html_path, err))
			return -1;
		r->html_tmp[0] = '\0';
	}
	return 0;
}

static double coverage_fraction(const struct render_result *res)
{
	size_t i, n = (size_t)res->width * (size_t)res->height;
	double c = 0.0;

	for (i = 0; i < n; i++)
		c += res->shadow.data[4 * i + 3];
	return n ? c / (double)n : 0.0;
}

/* Pixels a material covers: its samples over the samples per pixel. */
static double material_pixels(const struct render_run *r, int i)
{
	return (double)r->res.stats.material_samples[i] / (double)(r->a.aa * r->a.aa);
}

/* Prints root on stdout when ok (every field was added) and frees it; -1 when out of memory. */
static int print_tree(cJSON *root, int ok)
{
	char *text = ok ? cJSON_Print(root) : NULL;

	cJSON_Delete(root);
	if (!text)
		return -1;
	printf("%s\n", text);
	free(text);
	return 0;
}

static int print_json(const struct render_run *r, double total_ms)
{
	const struct render_stats *st = &r->res.stats;
	const struct material_set *ms = &r->scene.materials;
	double sun_l = render_mean_luminance(&r->res.sun[0]), shadow_l = render_mean_luminance(&r->res.shadow);
	cJSON *root = cJSON_CreateObject(), *views, *o, *mats, *t, *rays;
	int i, ok = root != NULL;

	ok = ok && (views = cJSON_AddObjectToObject(root, "views")) != NULL &&
	     (o = cJSON_AddObjectToObject(views, "sun")) != NULL &&
	     cJSON_AddNumberToObject(o, "mean_luminance", sun_l) &&
	     (o = cJSON_AddObjectToObject(views, "shadow")) != NULL &&
	     cJSON_AddNumberToObject(o, "mean_luminance", shadow_l) &&
	     (shadow_l > 0.0 ? cJSON_AddNumberToObject(root, "sun_shadow_ratio", sun_l / shadow_l)
			     : cJSON_AddNullToObject(root, "sun_shadow_ratio")) &&
	     cJSON_AddNumberToObject(root, "coverage_fraction", coverage_fraction(&r->res)) &&
	     (mats = cJSON_AddArrayToObject(root, "materials")) != NULL;
	for (i = 0; ok && i <= ms->nmaterials; i++) {
		cJSON *m;

		if (i == ms->nmaterials && !st->material_samples[i])
			continue;	/* the default material, when no triangle needs it */
		ok = (m = cJSON_CreateObject()) != NULL && cJSON_AddItemToArray(mats, m) &&
		     cJSON_AddStringToObject(m, "name", ms->materials[i].name) &&
		     cJSON_AddStringToObject(m, "model", shading_model_name(ms->materials[i].shading.model)) &&
		     cJSON_AddNumberToObject(m, "pixels", floor(material_pixels(r, i) + 0.5));
	}
	ok = ok && (t = cJSON_AddObjectToObject(root, "timings_ms")) != NULL &&
	     cJSON_AddNumberToObject(t, "load", r->load_ms) &&
	     cJSON_AddNumberToObject(t, "primary", st->primary_ms) &&
	     cJSON_AddNumberToObject(t, "shadow", st->shadow_ms) &&
	     cJSON_AddNumberToObject(t, "shading", st->shading_ms) &&
	     cJSON_AddNumberToObject(t, "tonemap", r->tonemap_ms) &&
	     cJSON_AddNumberToObject(t, "total", total_ms) &&
	     (rays = cJSON_AddObjectToObject(root, "rays")) != NULL &&
	     cJSON_AddNumberToObject(rays, "primary", (double)st->primary_rays) &&
	     cJSON_AddNumberToObject(rays, "shadow", (double)st->shadow_rays) &&
	     cJSON_AddNumberToObject(root, "fallback_normals", (double)st->fallback_normals) &&
	     cJSON_AddNumberToObject(root, "threads", st->threads);
	return print_tree(root, ok);
}

static void print_summary(const struct render_run *r, double total_ms)
{
	const struct render_stats *st = &r->res.stats;
	const struct material_set *ms = &r->scene.materials;
	double sun_l = render_mean_luminance(&r->res.sun[0]), shadow_l = render_mean_luminance(&r->res.shadow);
	int i;

	if (cli_verbosity < 1)
		return;
	printf("rendered '%s' %dx%d (%dx%d samples per pixel, %d sun%s): sun %.4f, shadow %.4f, "
	       "sun/shadow %.2f; coverage %.1f%%; %.0f ms\n", r->a.input, r->res.width, r->res.height,
	       r->a.aa, r->a.aa, r->res.nsuns, r->res.nsuns == 1 ? "" : "s", sun_l, shadow_l,
	       shadow_l > 0.0 ? sun_l / shadow_l : 0.0, 100.0 * coverage_fraction(&r->res), total_ms);
	if (cli_verbosity < 2)
		return;
	printf("  timings: load %.1f ms, primary %.1f ms, shading %.1f ms, shadow %.1f ms, "
	       "tonemap %.1f ms (%d threads)\n", r->load_ms, st->primary_ms, st->shading_ms, st->shadow_ms,
	       r->tonemap_ms, st->threads);
	printf("  render passes' CPU time, all threads: primary %.1f ms, shading %.1f ms, shadow %.1f ms\n",
	       st->primary_cpu_ms, st->shading_cpu_ms, st->shadow_cpu_ms);
	printf("  rays: %zu primary, %zu shadow; %zu samples on the asset; %zu fallback normals\n",
	       st->primary_rays, st->shadow_rays, st->covered_samples, st->fallback_normals);
	if (r->skin_ready && r->skin.nmats)
		printf("  skin texture space: set-up %.1f ms (texel G-buffers, stretch maps), lightmaps %.1f ms "
		       "(%d per material, %zu rays), passes %.1f ms; units_per_mm %g (%s)\n", r->skin.setup_ms,
		       r->skin.irradiance_ms, r->skin.nlights, r->skin.rays, r->skin.pass_ms, r->scene.units_per_mm,
		       r->scene.units_given ? "the asset's" : "the default");
	for (i = 0; i <= ms->nmaterials; i++)
		if (i < ms->nmaterials || st->material_samples[i])
			printf("  material '%s': %s, %.0f pixels\n", ms->materials[i].name,
			       shading_model_name(ms->materials[i].shading.model), material_pixels(r, i));
}

/* --compare --format json: exactly the object. */
static int print_compare_json(const struct render_run *r)
{
	cJSON *root = cJSON_CreateObject(), *ref, *list;
	int k, ok = root != NULL;

	ok = ok && cJSON_AddNumberToObject(root, "threads", r->cmp.threads) &&
	     (ref = cJSON_AddObjectToObject(root, "reference")) != NULL &&
	     cJSON_AddNumberToObject(ref, "ms", r->cmp.approach[COMPARE_REFERENCE].total_ms) &&
	     (list = cJSON_AddArrayToObject(root, "approaches")) != NULL;
	for (k = 0; ok && k < COMPARE_APPROACHES; k++) {
		const struct compare_approach *ap = &r->cmp.approach[k];
		cJSON *o;

		ok = (o = cJSON_CreateObject()) != NULL && cJSON_AddItemToArray(list, o) &&
		     cJSON_AddStringToObject(o, "model", shading_model_name(ap->model)) &&
		     cJSON_AddNumberToObject(o, "texture_ms", ap->texture_ms) &&
		     cJSON_AddNumberToObject(o, "final_ms", ap->final_ms) &&
		     cJSON_AddNumberToObject(o, "total_ms", ap->total_ms) &&
		     cJSON_AddNumberToObject(o, "rmse_vs_reference", ap->rmse_vs_reference) &&
		     cJSON_AddNumberToObject(o, "max_vs_reference", ap->max_vs_reference) &&
		     cJSON_AddNumberToObject(o, "rmse_vs_sog", ap->rmse_vs_sog) &&
		     cJSON_AddNumberToObject(o, "terminator_red_minus_blue", ap->terminator_red_minus_blue);
	}
	return print_tree(root, ok);
}

/* --compare's table on stdout (unless -q). */
static void print_compare_table(const struct render_run *r)
{
	char units[160];
	int k;

	if (cli_verbosity < 1)
		return;
	units_text(r, units, sizeof(units));
	printf("compare '%s' %dx%d (%dx%d samples per pixel), texture space %dx%d, %s, %d threads\n",
	       r->a.input, r->cam.width, r->cam.height, r->a.aa, r->a.aa, r->cmp.texture_width,
	       r->cmp.texture_height, units, r->cmp.threads);
	printf("set-up once per asset (texel G-buffers, stretch maps): %.1f ms; the lightmaps, shared: %.1f ms\n",
	       r->cmp.setup_ms, r->cmp.irradiance_ms);
	printf("%-22s %10s %9s %9s %11s %10s %11s %14s\n", "model", "texture ms", "final ms", "total ms",
	       "rmse vs ref", "max vs ref", "rmse vs sog", "terminator R-B");
	for (k = 0; k < COMPARE_APPROACHES; k++) {
		const struct compare_approach *ap = &r->cmp.approach[k];

		printf("%-22s %10.1f %9.1f %9.1f %11.5f %10.4f %11.5f %14.4f\n", shading_model_name(ap->model),
		       ap->texture_ms, ap->final_ms, ap->total_ms, ap->rmse_vs_reference, ap->max_vs_reference,
		       ap->rmse_vs_sog, ap->terminator_red_minus_blue);
	}
}

int cmd_render(int argc, char **argv)
{
	struct render_run r;
	struct error err = ERROR_INIT;
	int rc, status = EXIT_OK;

	memset(&r, 0, sizeof(r));
	rc = parse_args(argc, argv, &r.a);
	if (rc || r.a.help_shown)
		return rc;
	r.t_start = clock_wall_seconds();
	/* the sheet's labels need OpenImageIO: it loads while the colour config, rig and mesh are read */
	cli_warm_up(r.a.threads, CLI_WARM_RAYS | CLI_WARM_IMAGES);
	if (claim_outputs(&r, &err)) {
		status = cli_fail(&err, EXIT_OUTPUT);
		goto cleanup;
	}
	if (load(&r, &err) || check_outputs_not_inputs(&r, &err)) {
		status = cli_fail(&err, EXIT_INPUT);
		goto cleanup;
	}
	r.load_ms = 1e3 * (clock_wall_seconds() - r.t_start);
	warn_scene(&r);
	if (render(&r, &err) || (r.a.compare ? compose_compare_sheet(&r, &err) : compose_sheet(&r, &err))) {
		status = cli_fail(&err, EXIT_INPUT);
		goto cleanup;
	}
	if (write_outputs(&r, &err)) {
		status = cli_fail(&err, EXIT_OUTPUT);
		goto cleanup;
	}
	if (r.a.compare && !r.a.json) {
		print_compare_table(&r);
	} else if (r.a.json) {
		if (r.a.compare ? print_compare_json(&r) : print_json(&r, 1e3 * (clock_wall_seconds() - r.t_start))) {
			error_set(&err, ERR_NOMEM, "out of memory for the JSON report");
			status = cli_fail(&err, 0);
		}
	} else {
		print_summary(&r, 1e3 * (clock_wall_seconds() - r.t_start));
	}
cleanup:
	run_release(&r);
	return status;
}
