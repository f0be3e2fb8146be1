/*
 * report_junit.c - --format junit for CI systems: one testsuite for the
 * run, one testcase per file (classname lightable.check.ROLE), one
 * <failure> per error finding, an <error> for a file the tool could not
 * check, warnings and "not measured" findings in the testcase's
 * <system-out>.  A file nothing checked is <skipped>; a file checked with
 * one check not measured is not (its other checks ran and count), so that
 * check's line goes to <system-out> and the suite's "not_measured"
 * property counts them: CI shows the file as run, and the count is there.
 */
#include <errno.h>
#include <string.h>
#include "cli/reports.h"

/* "path: severity: check: message [rule]", escaped: the text report's line. */
static void put_finding_line(FILE *f, const struct check_file *cf, const struct finding *fd)
{
	markup_put_escaped(f, cf->path);
	fputs(": ", f);
	markup_put_escaped(f, severity_name(fd->severity));
	fputs(": ", f);
	markup_put_escaped(f, fd->check);
	fputs(": ", f);
	markup_put_escaped(f, fd->message);
	if (fd->rule[0]) {
		fputs(" [", f);
		markup_put_escaped(f, fd->rule);
		fputc(']', f);
	}
}

static int count_errors(const struct check_file *cf)
{
	int k, n = 0;

	for (k = 0; k < cf->nfindings; k++)
		n += cf->findings[k].severity == SEV_ERROR;
	return n;
}

static void put_testcase(FILE *f, const struct check_file *cf)
{
	int k, shown = 0;

	fputs("    <testcase classname=\"lightable.check.", f);
	markup_put_escaped(f, cf->role[0] ? cf->role : "file");
	fputs("\" name=\"", f);
	markup_put_escaped(f, cf->path);
	fputs("\">\n", f);
	if (cf->tool_error) {
		fputs("      <error type=\"tool\" message=\"", f);
		markup_put_escaped(f, cf->error);
		fputs("\"/>\n", f);
	}
	for (k = 0; !cf->tool_error && cf->unchecked && k < cf->nfindings; k++) {
		const struct finding *fd = &cf->findings[k];

		if (strcmp(fd->check, "unchecked") || fd->severity == SEV_ERROR)
			continue;	/* an error-severity "unchecked" is a <failure> below */
		fputs("      <skipped message=\"", f);
		markup_put_escaped(f, fd->message);
		fputs("\"/>\n", f);
	}
	for (k = 0; k < cf->nfindings; k++) {
		const struct finding *fd = &cf->findings[k];

		shown += fd->severity == SEV_WARNING || fd->not_measured;
		if (fd->severity != SEV_ERROR)
			continue;
		fputs("      <failure type=\"", f);
		markup_put_escaped(f, fd->check);
		fputs("\" message=\"", f);
		markup_put_escaped(f, fd->message);
		fputs("\">", f);
		put_finding_line(f, cf, fd);
		fputs("</failure>\n", f);
	}
	if (shown) {
		fputs("      <system-out>", f);
		for (k = 0; k < cf->nfindings; k++) {
			const struct finding *fd = &cf->findings[k];

			if (fd->severity != SEV_WARNING && !fd->not_measured)
				continue;
			put_finding_line(f, cf, fd);
			fputc('\n', f);
		}
		fputs("</system-out>\n", f);
	}
	fputs("    </testcase>\n", f);
}

int report_junit_write(FILE *f, const struct check_run *run, struct error *err)
{
	int i, failures = 0, skipped = 0;

	for (i = 0; i < run->nfiles; i++) {
		failures += count_errors(&run->files[i]);
		skipped += run->files[i].unchecked && !run->files[i].tool_error;
	}
	fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n", f);
	fprintf(f, "<testsuites name=\"lightable check\" tests=\"%d\" failures=\"%d\" errors=\"%d\">\n",
		run->nfiles, failures, run->tool_errors);
	fprintf(f, "  <testsuite name=\"lightable check\" tests=\"%d\" failures=\"%d\" errors=\"%d\" skipped=\"%d\">\n",
		run->nfiles, failures, run->tool_errors, skipped);
	fputs("    <properties>\n      <property name=\"rules\" value=\"", f);
	markup_put_escaped(f, run->rules_source);
	fputs("\"/>\n      <property name=\"color_config\" value=\"", f);
	markup_put_escaped(f, run->color_config);
	fprintf(f, "\"/>\n      <property name=\"not_measured\" value=\"%d\"/>\n    </properties>\n",
		run->not_measured);
	for (i = 0; i < run->nfiles; i++)
		put_testcase(f, &run->files[i]);
	fputs("  </testsuite>\n</testsuites>\n", f);
	if (fflush(f) || ferror(f))
		return error_set(err, ERR_IO, "cannot write the report: %s", strerror(errno ? errno : EIO));
	return 0;
}
