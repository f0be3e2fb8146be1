/* commands.h - the command table's entries (one cmd_<name>() per command). */
#ifndef LT_COMMANDS_H
#define LT_COMMANDS_H

#include "cli/cli.h"

int cmd_bake(int argc, char **argv);	/* nested: bake ao */
extern const struct command cmd_bake_entry;
int cmd_check(int argc, char **argv);
extern const struct command cmd_check_entry;
/*
 * Parses the check options args[0..nargs) as 'check --staged ARGS' would and
 * loads what they name (rules, colour config, rig) without checking any
 * file; prints the first problem and returns its exit status, 0 when they
 * are good ('hook install' refuses options the hook could never run).
 */
int cmd_check_validate(int nargs, char **args);
int cmd_info(int argc, char **argv);
extern const struct command cmd_info_entry;
int cmd_render(int argc, char **argv);
extern const struct command cmd_render_entry;
int cmd_hook(int argc, char **argv);	/* nested: hook install|uninstall */
extern const struct command cmd_hook_entry;

#endif
