/* options.c - getopt_long and the -h text from one option table (options.h). */
#include <getopt.h>
#include <stdlib.h>
#include <string.h>
#include "cli/cli.h"
#include "cli/options.h"

#define HELP_COLUMN 27	/* where the help text starts: "  -o, --output FILE" fits in 25 */
#define MAX_OPTIONS 96

static int is_builtin(int id)
{
	return id == CLI_ID_QUIET || id == CLI_ID_VERBOSE || id == CLI_ID_HELP;
}

/*
 * getopt_long hands back the 'val' of a long option and the character of
 * a short one, so each table row gets a private val (256 + row) and short
 * names map back to their row.
 */
int cli_parse(const struct cli_spec *spec, int argc, char **argv,
	      int (*on_option)(void *ctx, int id, const char *value), void *ctx)
{
	struct option longopts[MAX_OPTIONS + 1];
	char shortopts[3 * MAX_OPTIONS + 4];
	size_t ns = 0;
	int i, opt;

	if (spec->noptions > MAX_OPTIONS)
		return -EXIT_INTERNAL;
	shortopts[ns++] = spec->stop_at_operand ? '+' : ':';
	if (spec->stop_at_operand)
		shortopts[ns++] = ':';
	for (i = 0; i < spec->noptions; i++) {
		const struct cli_option *o = &spec->options[i];

		longopts[i].name = o->name;
		longopts[i].has_arg = o->value ? required_argument : no_argument;
		longopts[i].flag = NULL;
		longopts[i].val = 256 + i;
		if (o->short_name) {
			shortopts[ns++] = (char)o->short_name;
			if (o->value)
				shortopts[ns++] = ':';
		}
	}
	memset(&longopts[spec->noptions], 0, sizeof(longopts[0]));
	shortopts[ns] = '\0';
	optind = 0;	/* GNU getopt: full re-initialisation between commands */
	opterr = 0;
	while ((opt = getopt_long(argc, argv, shortopts, longopts, NULL)) != -1) {
		const struct cli_option *o = NULL;
		int rc;

		if (opt >= 256 && opt < 256 + spec->noptions)
			o = &spec->options[opt - 256];
		for (i = 0; !o && opt > 0 && opt < 256 && i < spec->noptions; i++)
			if (spec->options[i].short_name == opt && opt != ':' && opt != '?')
				o = &spec->options[i];
		if (!o) {
			const char *arg = argv[optind - 1];

			if (opt == ':')
				return -cli_usage_error(spec->command, "option '%s' needs a value", arg);
			/* "--flag=value" for a flag comes back as '?' too */
			if (!strncmp(arg, "--", 2) && strchr(arg, '='))
				return -cli_usage_error(spec->command, "option '%.*s' takes no value",
							(int)(strchr(arg, '=') - arg), arg);
			if (optopt && optopt < 256 && arg[0] == '-' && arg[1] != '-')
				return -cli_usage_error(spec->command, "unknown option '-%c'", optopt);
			return -cli_usage_error(spec->command, "unknown option '%s'", arg);
		}
		if (is_builtin(o->id)) {
			if (o->id == CLI_ID_QUIET)
				cli_verbosity = 0;
			else if (o->id == CLI_ID_VERBOSE)
				cli_verbosity = 2;
			else {
				cli_print_help(stdout, spec);
				return CLI_HELP_SHOWN;
			}
			continue;
		}
		rc = on_option(ctx, o->id, optarg);
		if (rc)
			return -rc;
	}
	return optind;
}

static void print_option(FILE *f, const struct cli_option *o)
{
	char left[128];
	const char *h = o->help, *nl;
	int n;

	n = snprintf(left, sizeof(left), "  %s%c%s--%s%s%s", o->short_name ? "-" : " ",
		     o->short_name ? o->short_name : ' ', o->short_name ? ", " : "  ", o->name,
		     o->value ? " " : "", o->value ? o->value : "");
	fputs(left, f);
	if (n >= HELP_COLUMN - 1)
		fprintf(f, "\n%*s", HELP_COLUMN, "");
	else
		fprintf(f, "%*s", HELP_COLUMN - n, "");
	while ((nl = strchr(h, '\n'))) {
		fprintf(f, "%.*s\n%*s", (int)(nl - h), h, HELP_COLUMN, "");
		h = nl + 1;
	}
	fprintf(f, "%s\n", h);
}

void cli_print_help(FILE *f, const struct cli_spec *spec)
{
	int i;

	fputs(spec->synopsis, f);
	if (spec->description)
		fprintf(f, "\n%s", spec->description);
	fputc('\n', f);
	for (i = 0; i < spec->noptions; i++)
		print_option(f, &spec->options[i]);
	if (spec->epilog)
		fprintf(f, "\n%s", spec->epilog);
}

int cli_parse_one(const struct cli_spec *spec, int argc, char **argv,
		  int (*on_option)(void *ctx, int id, const char *value), void *ctx,
		  const char *what, const char **operand, int *help_shown)
{
	int first = cli_parse(spec, argc, argv, on_option, ctx);

	*help_shown = first == CLI_HELP_SHOWN;
	if (*help_shown)
		return 0;
	if (first < 0)
		return -first;
	if (first >= argc)
		return cli_usage_error(spec->command, "no %s given", what);
	if (first + 1 < argc)
		return cli_usage_error(spec->command, "one %s at a time ('%s' is extra)", what,
				       argv[first + 1]);
	*operand = argv[first];
	return 0;
}
