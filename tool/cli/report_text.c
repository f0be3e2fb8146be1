/*
 * report_text.c - the default report: one line per finding, in the order
 * the files were named, then one summary line.  At the default verbosity
 * the lines are the warnings, the errors and every "not measured" finding
 * (an unjudged map must not read as a pass); -v adds the other infos.  Tool errors (files that
 * could not be checked) are printed on stderr by cmd_check, not here.
 */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli/reports.h"

static void put_finding(FILE *f, const struct check_file *cf, const struct finding *fd)
{
	fprintf(f, "%s: %s: %s: %s", cf->path, severity_name(fd->severity), fd->check, fd->message);
	if (fd->rule[0])
		fprintf(f, " [%s]", fd->rule);
	fputc('\n', f);
}

/* An axis's effective resolution, or "not measured" (under the rounding noise). */
static void put_axis(FILE *f, const struct check_measurements *m, int axis)
{
	if (m->effective_resolution_axis[axis])
		fprintf(f, "%.2f", m->effective_resolution_uv[axis]);
	else
		fputs("not measured", f);
}

static void put_measurements(FILE *f, const struct check_file *cf)
{
	const struct check_measurements *m = &cf->m;

	fprintf(f, "%s: info: measured: %dx%d, %d channel%s, %d-bit", cf->path, cf->width, cf->height,
		cf->channels, cf->channels == 1 ? "" : "s", cf->bits);
	if (cf->unchecked) {	/* hygiene only: nothing was decoded or counted */
		fprintf(f, ", not checked%s%s\n", cf->material_role[0] ? ", material role " : "",
			cf->material_role);
		return;
	}
	fprintf(f, ", decoded from '%s'", cf->colorspace);
	if (cf->role[0] || cf->material_role[0])
		fprintf(f, ", role %s%s%s", cf->role, cf->role[0] && cf->material_role[0] ? "/" : "",
			cf->material_role);
	fprintf(f, ", %.1f%% of texels counted", 100.0 * m->coverage);
	if (m->has_percentiles)
		fprintf(f, "; linear p1 %.4f p5 %.4f p50 %.4f p95 %.4f p99 %.4f, range %.1f",
			m->p1, m->p5, m->p50, m->p95, m->p99, m->dynamic_range);
	if (m->has_metal)
		fprintf(f, "; %.1f%% metal left out (%s)", 100.0 * m->metal_fraction, m->metal_source);
	if (m->has_dark)
		fprintf(f, "; %.2f%% below %.4g", 100.0 * m->dark_fraction, m->dark_level);
	if (m->has_baked_ao)
		fprintf(f, "; baked AO k %.2f [%.2f, %.2f] r %.2f (%s)", m->baked_ao_k, m->baked_ao_k_low,
			m->baked_ao_k_high, m->baked_ao_r, m->baked_ao_source);
	if (m->has_effective_resolution) {
		fprintf(f, "; effective resolution %.2f (u ", m->effective_resolution);
		put_axis(f, m, 0);
		fputs(", v ", f);
		put_axis(f, m, 1);
		fputc(')', f);
	}
	if (m->has_normal_map)
		fprintf(f, "; normals mean length %.3f, %.2f%% off, %.2f%% negative blue",
			m->normal_mean_length, 100.0 * m->normal_off_length_fraction,
			100.0 * m->normal_negative_blue_fraction);
	if (m->has_normal_detail)
		fprintf(f, "; normal detail %.4f", m->normal_detail_strength);
	if (m->has_pairing_layout)
		fprintf(f, "; AO layout rank correlation %.2f", m->pairing_layout_r);
	if (m->has_pairing_coverage)
		fprintf(f, "; AO coverage IoU %.2f", m->pairing_coverage_iou);
	if (m->has_layout) {
		fprintf(f, "; layout fits %s (fit %.2f", layout_reading_name(m->layout_best),
			m->layout_fit[m->layout_best]);
		if (m->layout_best)
			fprintf(f, " vs %.2f as given", m->layout_fit[0]);
		fputc(')', f);
	}
	if (m->has_cast)
		fprintf(f, "; cast albedo %.3f AO %.3f direct %.3f ambient %.3f", m->cast_albedo,
			m->cast_ao, m->cast_direct, m->cast_ambient);
	fputc('\n', f);
}

/*
 * The run's not-measured findings in report order, each with how many
 * files have one that reads as it does (the same check and message) and
 * whether it is the first of them.
 */
struct alike {
	const struct finding *fd;
	int files, first;
};

static struct alike *alike_not_measured(const struct check_run *run, int *count)
{
	struct alike *a;
	int i, k, n = 0, x, y;

	for (i = 0; i < run->nfiles; i++)
		for (k = 0; k < run->files[i].nfindings; k++)
			n += run->files[i].findings[k].not_measured != 0;
	*count = n;
	a = calloc(n ? (size_t)n : 1, sizeof(*a));
	if (!a)
		return NULL;
	for (i = 0, n = 0; i < run->nfiles; i++)
		for (k = 0; k < run->files[i].nfindings; k++)
			if (run->files[i].findings[k].not_measured)
				a[n++].fd = &run->files[i].findings[k];
	/* a file has at most one finding per check and reason: each alike one is another file's */
	for (x = 0; x < n; x++) {
		a[x].files = 1;
		a[x].first = 1;
		for (y = 0; y < n; y++)
			if (y != x && !strcmp(a[y].fd->check, a[x].fd->check) &&
			    !strcmp(a[y].fd->message, a[x].fd->message)) {
				a[x].files++;
				a[x].first &= y > x;
			}
	}
	return a;
}

/*
 * At the default verbosity the not-measured findings print with the
 * warnings (a map a check could not judge must not read as a pass), and
 * those many files share (a folder of diffuse maps with no mesh: "no AO
 * map and no mesh") once, with their count, after the files' lines; -v
 * names each file.
 */
int report_text_write(FILE *f, const struct check_run *run, int verbosity, struct error *err)
{
	enum severity least = verbosity <= 0 ? SEV_ERROR : verbosity == 1 ? SEV_WARNING : SEV_INFO;
	struct alike *alike = NULL;
	int i, k, nalike = 0, x = 0;

	if (verbosity == 1 && !(alike = alike_not_measured(run, &nalike)))
		return error_set(err, ERR_NOMEM, "out of memory writing the report");
	for (i = 0; i < run->nfiles; i++) {
		const struct check_file *cf = &run->files[i];

		if (verbosity >= 2 && !cf->tool_error && cf->width > 0)
			put_measurements(f, cf);
		for (k = 0; k < cf->nfindings; k++) {
			const struct finding *fd = &cf->findings[k];
			int alone = fd->not_measured && verbosity == 1 && alike[x++].files == 1;

			if (fd->severity >= least || alone)
				put_finding(f, cf, fd);
		}
	}
	for (x = 0; x < nalike; x++)
		if (alike[x].files > 1 && alike[x].first)
			fprintf(f, "%d files: info: %s: %s (-v names them)\n", alike[x].files, alike[x].fd->check,
				alike[x].fd->message);
	free(alike);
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
				fprintf(f, ", ambient %.3f (not compared: %d asset%s in the cast, a median needs %d)\n",
					r->ambient, run->ncast, run->ncast == 1 ? "" : "s", CHECK_CAST_MIN_ASSETS);
		}
	if (verbosity >= 1) {
		fprintf(f, "lightable check: %d file%s, %d error%s, %d warning%s", run->nfiles,
			run->nfiles == 1 ? "" : "s", run->errors, run->errors == 1 ? "" : "s",
			run->warnings, run->warnings == 1 ? "" : "s");
		if (run->not_checked)
			fprintf(f, ", %d not checked", run->not_checked);
		if (run->not_measured)
			fprintf(f, ", %d not measured", run->not_measured);
		if (run->tool_errors)
			fprintf(f, ", %d could not be checked", run->tool_errors);
		if (!run->nrule_layers)
			fprintf(f, " (rules '%s')\n", run->rules_source);
		else
			for (i = 0; i < run->nrule_layers; i++)
				fprintf(f, "%s'%s'%s", i ? " + " : " (rules ", run->rule_layers[i],
					i + 1 == run->nrule_layers ? ")\n" : "");
	}
	if (fflush(f) || ferror(f))
		return error_set(err, ERR_IO, "cannot write the report: %s", strerror(errno ? errno : EIO));
	return 0;
}
