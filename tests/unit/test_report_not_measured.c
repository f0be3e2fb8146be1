/*
 * test_report_not_measured.c - a check that ran but could not judge a map
 * is visible in every report: check_file_add_not_measured marks the
 * finding, the text report prints its line and the count at the default
 * verbosity, JSON flags it and counts it, JUnit puts it in <system-out>
 * with a not_measured property, and an axis not measured is null in
 * effective_resolution_uv.  The run is built by hand (the count is
 * cmd_check's; here it is set as cmd_check would).
 */
#define _GNU_SOURCE
#include <math.h>
#include <stdlib.h>
#include "test.h"
#include "check/report.h"
#include "cli/reports.h"

/* A run of one face map: measured along u (0.28), not along v, with one soft-map error. */
static void make_run(struct check_run *run)
{
	struct error err = ERROR_INIT;
	struct check_file *f;

	memset(run, 0, sizeof(*run));
	snprintf(run->rules_source, sizeof(run->rules_source), "rules");
	f = check_run_add_file(run, "face_col.png");
	snprintf(f->role, sizeof(f->role), "diffuse");
	f->width = f->height = 256;
	f->channels = 3;
	f->bits = 8;
	f->m.has_effective_resolution = 1;
	f->m.effective_resolution = 0.28;
	f->m.effective_resolution_uv[0] = 0.28;
	/* not NAN (cJSON would print that as null anyway): the axis flag alone must make it null */
	f->m.effective_resolution_uv[1] = 0.9;
	f->m.effective_resolution_axis[0] = 1;
	CHECK(check_file_add_finding(f, "histogram.p50", SEV_INFO, 0.2, 0.04, "an ordinary info") != NULL);
	CHECK_OK(check_file_add_not_measured(f, "face_col.png", "sharpness", 0.65, &err,
					     "effective resolution not measured along %c: flat", 'v'), &err);
	CHECK(check_file_add_finding(f, "sharpness", SEV_ERROR, 0.28, 0.65, "soft (u 0.28, v not measured)") != NULL);
	run->errors = 1;
	run->not_measured = 1;
}

static int count_of(const char *hay, const char *needle)
{
	int n = 0;

	while ((hay = strstr(hay, needle)) != NULL) {
		n++;
		hay += strlen(needle);
	}
	return n;
}

/* What 'write' puts in a memory stream; the caller frees it. */
static char *written(const struct check_run *run, int verbosity, int format)
{
	struct error err = ERROR_INIT;
	char *buf = NULL;
	size_t len = 0;
	FILE *f = open_memstream(&buf, &len);
	int rc;

	if (!f)
		abort();
	rc = format == 0 ? report_text_write(f, run, verbosity, &err)
	   : format == 1 ? report_json_write(f, run, &err) : report_junit_write(f, run, &err);
	fclose(f);
	CHECK(rc == 0);
	return buf;
}

static void test_finding_is_marked(void)
{
	struct check_run run;
	const struct finding *fd;

	make_run(&run);
	fd = &run.files[0].findings[1];
	CHECK(run.files[0].nfindings == 3);
	CHECK(fd->not_measured == 1 && fd->severity == SEV_INFO && isnan(fd->value));
	CHECK(fd->threshold == 0.65);
	CHECK(strcmp(fd->message, "effective resolution not measured along v: flat") == 0);
	CHECK(run.files[0].findings[0].not_measured == 0 && run.files[0].findings[2].not_measured == 0);
	check_run_release(&run);
}

static void test_text_default_shows_it(void)
{
	struct check_run run;
	char *t;

	make_run(&run);
	t = written(&run, 1, 0);
	CHECK(t && strstr(t, "face_col.png: info: sharpness: effective resolution not measured along v: flat\n"));
	CHECK(t && strstr(t, "lightable check: 1 file, 1 error, 0 warnings, 1 not measured (rules 'rules')\n"));
	CHECK(t && !strstr(t, "an ordinary info"));	/* other infos stay behind -v */
	free(t);
	t = written(&run, 0, 0);	/* -q: errors only, no summary */
	CHECK(t && !strstr(t, "not measured along") && !strstr(t, "lightable check:"));
	free(t);
	t = written(&run, 2, 0);
	CHECK(t && strstr(t, "; effective resolution 0.28 (u 0.28, v not measured)\n"));
	free(t);
	run.not_measured = 0;
	t = written(&run, 1, 0);
	CHECK(t && strstr(t, "lightable check: 1 file, 1 error, 0 warnings (rules 'rules')\n"));
	free(t);
	check_run_release(&run);
}

static void test_json_and_junit(void)
{
	struct check_run run;
	char *t;

	make_run(&run);
	t = written(&run, 1, 1);
	CHECK(t && strstr(t, "\"not_measured\":\t1"));
	CHECK(t && count_of(t, "\"not_measured\":\ttrue") == 1 && count_of(t, "\"not_measured\":\tfalse") == 2);
	CHECK(t && strstr(t, "\"effective_resolution_uv\":\t[0.28, null]"));
	free(t);
	t = written(&run, 1, 2);
	CHECK(t && strstr(t, "<property name=\"not_measured\" value=\"1\"/>"));
	CHECK(t && strstr(t, "<system-out>face_col.png: info: sharpness: effective resolution not measured along v: flat\n"));
	CHECK(t && !strstr(t, "<skipped"));
	free(t);
	check_run_release(&run);
}

TEST_MAIN("report_not_measured",
	  T(test_finding_is_marked),
	  T(test_text_default_shows_it),
	  T(test_json_and_junit))
