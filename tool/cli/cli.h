/*
 * cli.h - what the command front-ends share.  Only tool/cli prints or picks
 * exit codes (curl's tool/lib split); everything below returns struct error.
 *
 * Exit status (docs/exit-codes.md):
 *   0  ok (warnings allowed)
 *   1  the assets broke rules (check found errors)
 *   2  bad command line (unknown option, bad value)
 *   3  an input file is missing, unreadable or malformed, or a limit refused it
 *   4  an output could not be written
 *   5  internal error (library failure, out of memory)
 */
#ifndef LT_CLI_H
#define LT_CLI_H

#include <stdio.h>
#include "core/error.h"

enum {
	EXIT_OK = 0,
	EXIT_FINDINGS = 1,
	EXIT_USAGE = 2,
	EXIT_INPUT = 3,
	EXIT_OUTPUT = 4,
	EXIT_INTERNAL = 5
};

struct cli_spec;

struct command {
	const char *name;
	int (*fn)(int argc, char **argv);
	const char *summary;
	const struct cli_spec *spec;	/* its option table (options.h): 'help NAME' prints it */
	const char *usage;		/* or a fixed text, for commands of subcommands */
};

/* Global verbosity: -q sets 0, default 1, -v sets 2. */
extern int cli_verbosity;

/* "lightable: error: <msg>" on stderr. */
void cli_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
void cli_warning(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/*
 * The one map from an error to an exit status: ERR_INVALID 2 (usage),
 * ERR_NOMEM and ERR_INTERNAL 5, ERR_IO 'exit_for_io' (EXIT_OUTPUT when the
 * failing step was a write; 0 means EXIT_INPUT), everything else 3 (a bad
 * or missing input, a limit).
 */
int cli_exit_status(const struct error *err, int exit_for_io);
/* Prints err and returns cli_exit_status(err, exit_for_io). */
int cli_fail(const struct error *err, int exit_for_io);
/* Usage error: prints the message and a hint, returns EXIT_USAGE. */
int cli_usage_error(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Strict numeric option parsing: whole string, range-checked. */
int cli_parse_int(const char *s, long lo, long hi, long *out);
int cli_parse_double(const char *s, double lo, double hi, double *out);
/* The index of value in names[n] (an option's fixed set of words), or -1. */
int cli_pick_name(const char *value, const char *const *names, int n);
/* "WxH", each side 1..65536. */
int cli_parse_size(const char *s, int *w, int *h);

/* Prints the command's help text to f. */
void cli_print_usage(FILE *f, const struct command *c);

#endif
