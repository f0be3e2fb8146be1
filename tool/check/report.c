/*
 * report.c - growing the check run's arrays; the writers live in tool/cli.
 *
 * Findings and file entries are appended in the order the caller produces
 * them, so a report reads the same for any thread count as long as each
 * file's checks run in one thread (cmd_check fills one entry per file).
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "check/report.h"

const char *severity_name(enum severity s)
{
	switch (s) {
	case SEV_OFF: return "off";
	case SEV_INFO: return "info";
	case SEV_WARNING: return "warning";
	case SEV_ERROR: return "error";
	}
	return "unknown";
}

const char *layout_reading_name(int reading)
{
	static const char *const names[4] = {
		"as given", "flipped in u", "flipped in v", "flipped in u and v"
	};

	return names[reading & 3];
}

struct finding *check_file_add_finding(struct check_file *f, const char *check,
				       enum severity sev, double value, double threshold,
				       const char *fmt, ...)
{
	struct finding *fi;
	va_list ap;

	if (f->nfindings == f->capfindings) {
		int cap = f->capfindings ? 2 * f->capfindings : 8;
		struct finding *grown = realloc(f->findings, (size_t)cap * sizeof(*grown));
		if (!grown)
			return NULL;
		f->findings = grown;
		f->capfindings = cap;
	}
	fi = &f->findings[f->nfindings++];
	memset(fi, 0, sizeof(*fi));
	snprintf(fi->check, sizeof(fi->check), "%s", check);
	fi->severity = sev;
	fi->value = value;
	fi->threshold = threshold;
	va_start(ap, fmt);
	vsnprintf(fi->message, sizeof(fi->message), fmt, ap);
	va_end(ap);
	return fi;
}

int check_file_add_not_measured(struct check_file *f, const char *display, const char *check,
				double threshold, struct error *err, const char *fmt, ...)
{
	struct finding *fi = check_file_add_finding(f, check, SEV_INFO, NAN, threshold, "%s", "");
	va_list ap;

	if (!fi)
		return error_set(err, ERR_NOMEM, "'%s': out of memory", display);
	fi->not_measured = 1;
	va_start(ap, fmt);
	vsnprintf(fi->message, sizeof(fi->message), fmt, ap);
	va_end(ap);
	return 0;
}

struct check_file *check_run_add_file(struct check_run *run, const char *path)
{
	struct check_file *f;

	if (run->nfiles == run->capfiles) {
		int cap = run->capfiles ? 2 * run->capfiles : 16;
		struct check_file *grown = realloc(run->files, (size_t)cap * sizeof(*grown));
		if (!grown)
			return NULL;
		run->files = grown;
		run->capfiles = cap;
	}
	f = &run->files[run->nfiles++];
	memset(f, 0, sizeof(*f));
	snprintf(f->path, sizeof(f->path), "%s", path);
	return f;
}

void check_run_release(struct check_run *run)
{
	int i;

	if (!run)
		return;
	for (i = 0; i < run->nfiles; i++)
		check_file_release(&run->files[i]);
	free(run->files);
	free(run->cast);
	memset(run, 0, sizeof(*run));
}

void check_file_release(struct check_file *f)
{
	free(f->findings);
	f->findings = NULL;
	f->nfindings = f->capfindings = 0;
	image_release(&f->thumbnail);
	image_release(&f->heatmap);
}
