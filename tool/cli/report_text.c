/*
 * report_text.c - the default report: one line per finding, in the order
 * the files were named, then one summary line.  Tool errors (files that
 * could not be checked) are printed on stderr by cmd_check, not here.
 */
#include <errno.h>
#include <math.h>
#include <string.h>
#include "cli/reports.h"

static void put_finding(FILE *f, const struct check_file *cf, const struct finding *fd)
{
	fprintf(f, "%s: %s: %s: %s", cf->path, severity_name(fd->severity), fd->check, fd->message);
	if (fd->rule[0])
		fprintf(f, " [%s]", fd->rule);
	fputc('\n', f);
}

static void put_measurements(FILE *f, const struct check_file *cf)
{
	const struct check_measurements *m = &cf->m;

	fprintf(f, "%s: info: measured: %dx%d, %d channel%s, %d-bit, decoded from '%s'", cf->path,
		cf->width, cf->height, cf->channels, cf->channels == 1 ? "" : "s", cf->bits,
		cf->colorspace);
	if (cf->role[0] || cf->material_role[0])
		fprintf(f, ", role %s%s%s", cf->role, cf->role[0] && cf->material_role[0] ? "/" : "",
			cf->material_role);
	fprintf(f, ", %.1f%% of texels counted", 100.0 * m->coverage);
	if (m->has_percentiles)
		fprintf(f, "; linear p1 %.4f p5 %.4f p50 %.4f p95 %.4f p99 %.4f, range %.1f",
			m->p1, m->p5, m->p50, m->p95, m->p99, m->dynamic_range);
	if (m->has_dark)
		fprintf(f, "; %.2f%% below %.4g", 100.0 * m->dark_fraction, m->dark_level);
	if (m->has_baked_ao)
		fprintf(f, "; baked AO k %.2f [%.2f, %.2f] r %.2f (%s)", m->baked_ao_k, m->baked_ao_k_low,
			m->baked_ao_k_high, m->baked_ao_r, m->baked_ao_source);
	if (m->has_effective_resolution)
		fprintf(f, "; effective resolution %.2f", m->effective_resolution);
	if (m->has_normal_map)
		fprintf(f, "; normals mean length %.3f, %.2f%% off, %.2f%% negative blue",
			m->normal_mean_length, 100.0 * m->normal_off_length_fraction,
			100.0 * m->normal_negative_blue_fraction);
	if (m->has_normal_detail)
		fprintf(f, "; normal detail %.4f", m->normal_detail_strength);
	if (m->has_cast)
		fprintf(f, "; cast albedo %.3f AO %.3f direct %.3f ambient %.3f", m->cast_albedo,
			m->cast_ao, m->cast_direct, m->cast_ambient);
	fputc('\n', f);
}

int report_text_write(FILE *f, const struct check_run *run, int verbosity, struct error *err)
{
	enum severity least = verbosity <= 0 ? SEV_ERROR : verbosity == 1 ? SEV_WARNING : SEV_INFO;
	int i, k;

	for (i = 0; i < run->nfiles; i++) {
		const struct check_file *cf = &run->files[i];

		if (verbosity >= 2 && !cf->tool_error && cf->width > 0)
			put_measurements(f, cf);
		for (k = 0; k < cf->nfindings; k++)
			if (cf->findings[k].severity >= least)
				put_finding(f, cf, &cf->findings[k]);
	}
	if (verbosity >= 2)
		for (i = 0; i < run->ncast; i++) {
			const struct cast_row *r = &run->cast[i];

			fprintf(f, "%s: info: cast: albedo %.3f, AO %.3f, direct %.3f", r->asset,
				r->mean_albedo, r->mean_ao, r->direct);
			if (isfinite(r->direct_ratio))
				fprintf(f, " (%.2fx median), ambient %.3f (%.2fx median)%s%s\n",
					r->direct_ratio, r->ambient, r->ambient_ratio,
					r->verdict[0] ? ": " : "", r->verdict);
			else
				fprintf(f, ", ambient %.3f (no other asset to compare with)\n", r->ambient);
		}
	if (verbosity >= 1) {
		fprintf(f, "lightable check: %d file%s, %d error%s, %d warning%s", run->nfiles,
			run->nfiles == 1 ? "" : "s", run->errors, run->errors == 1 ? "" : "s",
			run->warnings, run->warnings == 1 ? "" : "s");
		if (run->tool_errors)
			fprintf(f, ", %d could not be checked", run->tool_errors);
		fprintf(f, " (rules '%s')\n", run->rules_source);
	}
	if (fflush(f) || ferror(f))
		return error_set(err, ERR_IO, "cannot write the report: %s", strerror(errno ? errno : EIO));
	return 0;
}
