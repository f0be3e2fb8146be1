/*
 * options.h - one declarative option table per command (git's
 * parse-options shape): the same table drives getopt_long and prints the
 * command's -h text, so what a command accepts and what its help says
 * cannot drift apart.
 *
 *   static const struct cli_option opts[] = {
 *       { "output", 'o', "FILE", 'o', "the AO map to write (required)" },
 *       { "res", 0, "N", O_RES, "square map of N x N texels (default 1024)" },
 *       CLI_OPT_QUIET, CLI_OPT_VERBOSE, CLI_OPT_HELP,
 *   };
 *
 * cli_parse() handles -q, -v and -h itself (cli_verbosity, the help text on
 * stdout) and hands every other option to the command's callback, in the
 * order given; the callback validates the value and returns 0, or the exit
 * status of cli_usage_error().  An unknown option, a missing value and
 * a value given to a flag are usage errors naming the option.
 */
#ifndef LT_OPTIONS_H
#define LT_OPTIONS_H

#include <stdio.h>

struct cli_option {
	const char *name;	/* long name without "--" */
	int short_name;		/* 'o', or 0 for long only */
	const char *value;	/* placeholder of the value ("FILE", "N"); NULL: a flag */
	int id;			/* handed to the callback: the short name or the command's enum */
	const char *help;	/* help text; '\n' starts an indented continuation line */
};

/* The options every command has, with ids cli_parse() handles itself. */
enum { CLI_ID_QUIET = -100, CLI_ID_VERBOSE, CLI_ID_HELP };
#define CLI_OPT_QUIET { "quiet", 'q', NULL, CLI_ID_QUIET, "print errors only" }
#define CLI_OPT_VERBOSE { "verbose", 'v', NULL, CLI_ID_VERBOSE, "say more (statistics, timings)" }
#define CLI_OPT_HELP { "help", 'h', NULL, CLI_ID_HELP, "this text" }

struct cli_spec {
	const char *command;		/* "bake ao": for messages and "see 'lightable help ...'" */
	const char *synopsis;		/* "usage: ..." lines */
	const char *description;	/* paragraph(s) after the synopsis; may be NULL */
	const struct cli_option *options;
	int noptions;
	const char *epilog;		/* text after the options; may be NULL */
	int stop_at_operand;		/* 1: options end at the first operand (hook's "--" style) */
};
#define CLI_NOPTIONS(a) ((int)(sizeof(a) / sizeof((a)[0])))

/*
 * Parses argv[1..] (argv[0] is the command's name).  Returns the index of
 * the first operand (argc when none) on success, CLI_HELP_SHOWN after -h,
 * or -(exit status) of the first usage error (already printed).
 */
#define CLI_HELP_SHOWN (-1000)
int cli_parse(const struct cli_spec *spec, int argc, char **argv,
	      int (*on_option)(void *ctx, int id, const char *value), void *ctx);

/*
 * cli_parse() for a command of one operand ("lightable bake ao MESH"):
 * returns 0 with *operand set, or with *help_shown set after -h, else the
 * exit status of the usage error it printed (no operand, or more than
 * one: 'what' names it, "mesh").
 */
int cli_parse_one(const struct cli_spec *spec, int argc, char **argv,
		  int (*on_option)(void *ctx, int id, const char *value), void *ctx,
		  const char *what, const char **operand, int *help_shown);

/* The help text: synopsis, description, the option table, epilog. */
void cli_print_help(FILE *f, const struct cli_spec *spec);

#endif
