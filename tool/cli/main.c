/*
 * main.c - lightable's command table (git's git.c shape): global flags,
 * then one cmd_<name>() per command; 'help [COMMAND]' and --version.
 */
#include <embree3/rtcore.h>
#include <cjson/cJSON.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>
#include "cli/commands.h"
#include "io/color.h"
#include "io/image_io.h"
#include "io/image_exr.h"
#include "io/image_png.h"
#include "io/mesh_io.h"

static int cmd_help(int argc, char **argv);

static const struct command help_entry = {
	"help", cmd_help, "show help for lightable or one command", NULL,
	"usage: lightable help [COMMAND]\n"
};

static const struct command *const commands[] = {
	&cmd_check_entry,
	&cmd_bake_entry,
	&cmd_info_entry,
	&cmd_render_entry,
	&cmd_hook_entry,
	&help_entry,
};
#define NCOMMANDS (sizeof(commands) / sizeof(commands[0]))

static void print_overview(FILE *f)
{
	size_t i;

	fputs("usage: lightable [--version] [-h] COMMAND [ARGS]\n\n"
	      "lightable checks, bakes and renders game character texture assets.\n\n"
	      "commands:\n", f);
	for (i = 0; i < NCOMMANDS; i++)
		fprintf(f, "  %-8s %s\n", commands[i]->name, commands[i]->summary);
	fputs("\n'lightable help COMMAND' or 'lightable COMMAND -h' shows a command's options.\n"
	      "exit status: 0 ok, 1 assets broke rules, 2 bad command line, 3 bad input file,\n"
	      "4 output not written, 5 internal error (docs/exit-codes.md)\n", f);
}

static const struct command *find_command(const char *name)
{
	size_t i;

	for (i = 0; i < NCOMMANDS; i++)
		if (!strcmp(commands[i]->name, name))
			return commands[i];
	return NULL;
}

static int cmd_help(int argc, char **argv)
{
	const struct command *c;

	if (argc < 2) {
		print_overview(stdout);
		return EXIT_OK;
	}
	c = find_command(argv[1]);
	if (!c) {
		cli_error("unknown command '%s'", argv[1]);
		return EXIT_USAGE;
	}
	cli_print_usage(stdout, c);
	return EXIT_OK;
}

static void print_version(void)
{
	printf("lightable %s\n", LIGHTABLE_VERSION);
	printf("  %s\n", image_io_version());
	printf("  %s (PNG reads and writes)\n", image_png_version());
	printf("  %s (EXR writes)\n", image_exr_version());
	printf("  %s\n", color_io_version());
	printf("  %s\n", mesh_io_version());
	printf("  Embree %s\n", RTC_VERSION_STRING);
	printf("  inih r%s\n", LIGHTABLE_INIH_VERSION);
	printf("  cJSON %s\n", cJSON_Version());
#ifdef _OPENMP
	printf("  OpenMP %d\n", _OPENMP);
#endif
}

int main(int argc, char **argv)
{
	const struct command *c;
	int status;

	if (argc < 2) {
		print_overview(stderr);
		return EXIT_USAGE;
	}
	if (!strcmp(argv[1], "--version") || !strcmp(argv[1], "version")) {
		print_version();
		return EXIT_OK;
	}
	if (!strcmp(argv[1], "-h") || !strcmp(argv[1], "--help")) {
		print_overview(stdout);
		return EXIT_OK;
	}
	c = find_command(argv[1]);
	if (!c) {
		cli_error("unknown command '%s'", argv[1]);
		print_overview(stderr);
		return EXIT_USAGE;
	}
	status = c->fn(argc - 1, argv + 1);
	if (image_io_loading()) {
		/* a preload nobody needed is still in the loader (io/image_io.h):
		 * exit() would wait for it in the loader's lock; the command is done */
		fflush(NULL);
		_exit(status);
	}
	return status;
}
