/*
 * report_json.c - --format json through cJSON.  The schema is documented
 * in docs/check.md; a number that was not measured is null, never a guess.
 */
#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli/reports.h"

/* Numbers that are NaN or infinite become null (JSON has neither). */
static int add_number(cJSON *o, const char *key, double v)
{
	return (isfinite(v) ? cJSON_AddNumberToObject(o, key, v) : cJSON_AddNullToObject(o, key)) != NULL;
}

static int add_measured(cJSON *o, const char *key, int has, double v)
{
	return has ? add_number(o, key, v) : cJSON_AddNullToObject(o, key) != NULL;
}

static int add_string_or_null(cJSON *o, const char *key, const char *s)
{
	return (s && *s ? cJSON_AddStringToObject(o, key, s) : cJSON_AddNullToObject(o, key)) != NULL;
}

/* [u, v], null when not measured, each element null when that axis was not ('axis' NULL: both were). */
static int add_pair(cJSON *o, const char *key, int has, const double v[2], const int axis[2])
{
	cJSON *a;
	int k;

	if (!has)
		return cJSON_AddNullToObject(o, key) != NULL;
	if (!(a = cJSON_AddArrayToObject(o, key)))
		return 0;
	for (k = 0; k < 2; k++) {
		cJSON *e = !axis || axis[k] ? cJSON_CreateNumber(v[k]) : cJSON_CreateNull();

		if (!e || !cJSON_AddItemToArray(a, e)) {
			cJSON_Delete(e);
			return 0;
		}
	}
	return 1;
}

/*
 * "layout": the best reading's fit and flip ("none", "u", "v", "uv"), the
 * fit as given, the flips the layout is mirror-symmetric under (a reading
 * and its mirror read the same), and every reading's fit and terms (each
 * term's excess over its chance level); null when not measured.
 */
static int add_layout(cJSON *o, const struct check_measurements *m)
{
	static const char *const flips[4] = { "none", "u", "v", "uv" };
	static const char *const terms[4] = { "islands", "borders", "seams", "bake" };
	cJSON *l, *readings, *r, *sym, *s;
	int f, t;

	if (!m->has_layout)
		return cJSON_AddNullToObject(o, "layout") != NULL;
	if (!(l = cJSON_AddObjectToObject(o, "layout")) ||
	    !add_number(l, "fit", m->layout_fit[m->layout_best]) ||
	    !cJSON_AddStringToObject(l, "best_flip", flips[m->layout_best & 3]) ||
	    !add_number(l, "fit_as_given", m->layout_fit[0]) ||
	    !(sym = cJSON_AddArrayToObject(l, "symmetric")))
		return 0;
	for (f = 1; f < 4; f++)
		if ((m->layout_symmetric & (1 << f)) &&
		    (!(s = cJSON_CreateString(flips[f])) || !cJSON_AddItemToArray(sym, s)))
			return 0;
	if (!(readings = cJSON_AddObjectToObject(l, "readings")))
		return 0;
	for (f = 0; f < 4; f++) {
		if (!(r = cJSON_AddObjectToObject(readings, flips[f])) || !add_number(r, "fit", m->layout_fit[f]))
			return 0;
		for (t = 0; t < 4; t++)
			if (!add_number(r, terms[t], m->layout_term[f][t]))
				return 0;
	}
	return 1;
}

static int add_measurements(cJSON *file, const struct check_measurements *m)
{
	cJSON *o = cJSON_AddObjectToObject(file, "measurements"), *p, *hist, *bins;
	int ok = o != NULL, i;

	if (!ok)
		return 0;
	if (m->has_percentiles) {
		ok = (p = cJSON_AddObjectToObject(o, "linear_percentiles")) != NULL &&
		     add_number(p, "p1", m->p1) && add_number(p, "p5", m->p5) &&
		     add_number(p, "p50", m->p50) && add_number(p, "p95", m->p95) &&
		     add_number(p, "p99", m->p99);
	} else {
		ok = cJSON_AddNullToObject(o, "linear_percentiles") != NULL;
	}
	ok = ok && add_measured(o, "dynamic_range", m->has_percentiles, m->dynamic_range) &&
	     add_measured(o, "mean_luminance", m->has_percentiles, m->mean_luminance) &&
	     add_measured(o, "dark_fraction", m->has_dark, m->dark_fraction) &&
	     add_measured(o, "dark_level", m->has_dark, m->dark_level) &&
	     add_measured(o, "baked_ao_k", m->has_baked_ao, m->baked_ao_k) &&
	     add_measured(o, "baked_ao_k_low", m->has_baked_ao, m->baked_ao_k_low) &&
	     add_measured(o, "baked_ao_k_high", m->has_baked_ao, m->baked_ao_k_high) &&
	     add_measured(o, "baked_ao_r", m->has_baked_ao, m->baked_ao_r) &&
	     add_string_or_null(o, "baked_ao_source", m->has_baked_ao ? m->baked_ao_source : NULL) &&
	     add_measured(o, "effective_resolution", m->has_effective_resolution,
			  m->effective_resolution) &&
	     add_pair(o, "effective_resolution_uv", m->has_effective_resolution,
		      m->effective_resolution_uv, m->effective_resolution_axis) &&
	     add_measured(o, "normal_detail_strength", m->has_normal_detail,
			  m->normal_detail_strength) &&
	     add_measured(o, "normal_mean_length", m->has_normal_map, m->normal_mean_length) &&
	     add_measured(o, "normal_off_length_fraction", m->has_normal_map,
			  m->normal_off_length_fraction) &&
	     add_measured(o, "normal_negative_blue_fraction", m->has_normal_map,
			  m->normal_negative_blue_fraction) &&
	     add_number(o, "coverage", m->coverage) &&
	     add_measured(o, "metal_fraction", m->has_metal, m->metal_fraction) &&
	     add_string_or_null(o, "metal_source", m->has_metal ? m->metal_source : NULL) &&
	     add_measured(o, "pairing_layout_correlation", m->has_pairing_layout, m->pairing_layout_r) &&
	     add_measured(o, "pairing_coverage_iou", m->has_pairing_coverage, m->pairing_coverage_iou) &&
	     add_number(o, "flagged_fraction", m->flagged_fraction) &&
	     add_string_or_null(o, "baked_ao_not_measured", m->baked_ao_why) &&
	     add_layout(o, m);
	if (ok && m->has_cast) {
		ok = (p = cJSON_AddObjectToObject(o, "cast")) != NULL &&
		     add_number(p, "albedo", m->cast_albedo) && add_number(p, "ao", m->cast_ao) &&
		     add_number(p, "direct", m->cast_direct) && add_number(p, "ambient", m->cast_ambient);
	} else if (ok) {
		ok = cJSON_AddNullToObject(o, "cast") != NULL;
	}
	if (!ok)
		return 0;
	if (!m->has_histogram)
		return cJSON_AddNullToObject(o, "histogram") != NULL;
	if (!(hist = cJSON_AddObjectToObject(o, "histogram")) ||
	    !add_number(hist, "log2_min", HISTOGRAM_LOG2_MIN) ||
	    !add_number(hist, "log2_max", HISTOGRAM_LOG2_MAX) ||
	    !(bins = cJSON_AddArrayToObject(hist, "fractions")))
		return 0;
	for (i = 0; i < HISTOGRAM_BINS; i++) {
		cJSON *n = cJSON_CreateNumber(m->histogram[i]);
		if (!n || !cJSON_AddItemToArray(bins, n)) {
			cJSON_Delete(n);
			return 0;
		}
	}
	return 1;
}

static int add_finding(cJSON *list, const struct finding *fd)
{
	cJSON *o = cJSON_CreateObject(), *r, *arr;
	int k;

	if (!o || !cJSON_AddItemToArray(list, o)) {
		cJSON_Delete(o);
		return 0;
	}
	if (!cJSON_AddStringToObject(o, "check", fd->check) ||
	    !cJSON_AddStringToObject(o, "severity", severity_name(fd->severity)) ||
	    !add_number(o, "value", fd->value) || !add_number(o, "threshold", fd->threshold) ||
	    !cJSON_AddStringToObject(o, "message", fd->message) ||
	    !add_string_or_null(o, "rule", fd->rule) ||
	    !cJSON_AddBoolToObject(o, "not_measured", fd->not_measured))
		return 0;
	if (!fd->has_region)
		return cJSON_AddNullToObject(o, "region") != NULL && cJSON_AddArrayToObject(o, "regions") != NULL;
	if (!(r = cJSON_AddObjectToObject(o, "region")) || !add_number(r, "x0", fd->x0) ||
	    !add_number(r, "y0", fd->y0) || !add_number(r, "x1", fd->x1) || !add_number(r, "y1", fd->y1) ||
	    (fd->region_texels && (!add_number(r, "texels", (double)fd->region_texels) ||
				   !add_number(r, "fraction", fd->region_fraction))))
		return 0;
	if (!(arr = cJSON_AddArrayToObject(o, "regions")))
		return 0;
	for (k = 0; k < fd->nregions; k++) {
		const struct finding_region *g = &fd->regions[k];
		cJSON *b = cJSON_CreateObject();

		if (!b || !cJSON_AddItemToArray(arr, b)) {
			cJSON_Delete(b);
			return 0;
		}
		if (!add_number(b, "x0", g->x0) || !add_number(b, "y0", g->y0) || !add_number(b, "x1", g->x1) ||
		    !add_number(b, "y1", g->y1) || !add_number(b, "texels", (double)g->texels) ||
		    !add_number(b, "fraction", g->fraction))
			return 0;
	}
	return 1;
}

static int add_file(cJSON *arr, const struct check_file *cf)
{
	cJSON *o = cJSON_CreateObject(), *fa;
	int k;

	if (!o || !cJSON_AddItemToArray(arr, o)) {
		cJSON_Delete(o);
		return 0;
	}
	if (!cJSON_AddStringToObject(o, "path", cf->path) || !add_string_or_null(o, "role", cf->role) ||
	    !add_string_or_null(o, "material_role", cf->material_role) ||
	    !add_string_or_null(o, "asset", cf->asset) || !add_string_or_null(o, "material", cf->material) ||
	    !add_string_or_null(o, "error", cf->tool_error ? cf->error : NULL) ||
	    !cJSON_AddBoolToObject(o, "checked", !cf->tool_error && !cf->unchecked))
		return 0;
	if (cf->width > 0 && (!add_number(o, "width", cf->width) || !add_number(o, "height", cf->height) ||
			      !add_number(o, "channels", cf->channels) || !add_number(o, "bits", cf->bits) ||
			      !add_string_or_null(o, "colorspace", cf->colorspace)))
		return 0;
	if (!add_measurements(o, &cf->m) || !(fa = cJSON_AddArrayToObject(o, "findings")))
		return 0;
	for (k = 0; k < cf->nfindings; k++)
		if (!add_finding(fa, &cf->findings[k]))
			return 0;
	return 1;
}

static int add_cast(cJSON *root, const struct check_run *run)
{
	cJSON *arr = cJSON_AddArrayToObject(root, "cast");
	int i;

	if (!arr)
		return 0;
	for (i = 0; i < run->ncast; i++) {
		const struct cast_row *r = &run->cast[i];
		cJSON *o = cJSON_CreateObject();

		if (!o || !cJSON_AddItemToArray(arr, o)) {
			cJSON_Delete(o);
			return 0;
		}
		if (!cJSON_AddStringToObject(o, "asset", r->asset) ||
		    !add_number(o, "mean_albedo", r->mean_albedo) || !add_number(o, "mean_ao", r->mean_ao) ||
		    !add_number(o, "direct", r->direct) || !add_number(o, "ambient", r->ambient) ||
		    !add_number(o, "direct_ratio", r->direct_ratio) ||
		    !add_number(o, "ambient_ratio", r->ambient_ratio) ||
		    !add_string_or_null(o, "verdict", r->verdict) ||
		    !cJSON_AddStringToObject(o, "severity", severity_name(r->severity)))
			return 0;
	}
	return 1;
}

int report_json_write(FILE *f, const struct check_run *run, struct error *err)
{
	cJSON *root = cJSON_CreateObject(), *files, *summary, *layers = NULL;
	char *text = NULL;
	int i, ok;

	ok = root && cJSON_AddStringToObject(root, "tool", "lightable " LIGHTABLE_VERSION) &&
	     cJSON_AddStringToObject(root, "rules", run->rules_source) &&
	     (layers = cJSON_AddArrayToObject(root, "rule_layers")) != NULL &&
	     cJSON_AddStringToObject(root, "color_config", run->color_config) &&
	     add_string_or_null(root, "rig", run->rig) &&
	     (summary = cJSON_AddObjectToObject(root, "summary")) &&
	     add_number(summary, "files", run->nfiles) && add_number(summary, "errors", run->errors) &&
	     add_number(summary, "warnings", run->warnings) &&
	     add_number(summary, "tool_errors", run->tool_errors) &&
	     add_number(summary, "not_checked", run->not_checked) &&
	     add_number(summary, "not_measured", run->not_measured) &&
	     (files = cJSON_AddArrayToObject(root, "files"));
	for (i = 0; ok && i < run->nrule_layers; i++) {
		cJSON *l = cJSON_CreateString(run->rule_layers[i]);

		ok = l && cJSON_AddItemToArray(layers, l);
	}
	for (i = 0; ok && i < run->nfiles; i++)
		ok = add_file(files, &run->files[i]);
	ok = ok && add_cast(root, run) && add_string_or_null(root, "cast_note", run->cast_note) &&
	     (text = cJSON_Print(root)) != NULL;
	cJSON_Delete(root);
	if (!ok) {
		free(text);
		return error_set(err, ERR_NOMEM, "out of memory writing the JSON report");
	}
	fputs(text, f);
	fputc('\n', f);
	free(text);
	if (fflush(f) || ferror(f))
		return error_set(err, ERR_IO, "cannot write the report: %s", strerror(errno ? errno : EIO));
	return 0;
}
