/* cli.c - error printing, exit-status mapping and strict option parsing. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include "cli/cli.h"
#include "cli/options.h"

int cli_verbosity = 1;

static void vreport(const char *kind, const char *fmt, va_list ap)
{
	fprintf(stderr, "lightable: %s: ", kind);
	vfprintf(stderr, fmt, ap);
	fputc('\n', stderr);
}

void cli_error(const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vreport("error", fmt, ap);
	va_end(ap);
}

void cli_warning(const char *fmt, ...)
{
	va_list ap;

	if (cli_verbosity < 1)
		return;
	va_start(ap, fmt);
	vreport("warning", fmt, ap);
	va_end(ap);
}

int cli_exit_status(const struct error *err, int exit_for_io)
{
	switch (err->code) {
	case ERR_INVALID:
		return EXIT_USAGE;
	case ERR_NOMEM:
	case ERR_INTERNAL:
		return EXIT_INTERNAL;
	case ERR_IO:
		return exit_for_io ? exit_for_io : EXIT_INPUT;
	case ERR_OK:
	case ERR_FORMAT:
	case ERR_NOTFOUND:
	case ERR_LIMIT:
		break;
	}
	return EXIT_INPUT;
}

int cli_fail(const struct error *err, int exit_for_io)
{
	cli_error("%s", err->msg[0] ? err->msg : "unknown error");
	return cli_exit_status(err, exit_for_io);
}

int cli_usage_error(const char *cmd, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vreport("error", fmt, ap);
	va_end(ap);
	fprintf(stderr, "see 'lightable help %s'\n", cmd);
	return EXIT_USAGE;
}

int cli_parse_int(const char *s, long lo, long hi, long *out)
{
	char *end;
	long v;

	if (!s || !*s)
		return -1;
	errno = 0;
	v = strtol(s, &end, 10);
	if (errno || *end || v < lo || v > hi)
		return -1;
	*out = v;
	return 0;
}

int cli_parse_double(const char *s, double lo, double hi, double *out)
{
	char *end;
	double v;

	if (!s || !*s)
		return -1;
	errno = 0;
	v = strtod(s, &end);
	if (errno || *end || !isfinite(v) || v < lo || v > hi)
		return -1;
	*out = v;
	return 0;
}

int cli_pick_name(const char *value, const char *const *names, int n)
{
	int i;

	for (i = 0; i < n; i++)
		if (!strcmp(value, names[i]))
			return i;
	return -1;
}

int cli_parse_size(const char *s, int *w, int *h)
{
	const char *x = strchr(s, 'x');
	char buf[64];
	long a, b;

	if (!x || (size_t)(x - s) >= sizeof(buf))
		return -1;
	memcpy(buf, s, (size_t)(x - s));
	buf[x - s] = '\0';
	if (cli_parse_int(buf, 1, 65536, &a) || cli_parse_int(x + 1, 1, 65536, &b))
		return -1;
	*w = (int)a;
	*h = (int)b;
	return 0;
}

void cli_print_usage(FILE *f, const struct command *c)
{
	if (c->spec)
		cli_print_help(f, c->spec);
	else
		fputs(c->usage, f);
}
