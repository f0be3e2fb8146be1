/* commands.h - the command table's entries (one cmd_<name>() per command). */
#ifndef LT_COMMANDS_H
#define LT_COMMANDS_H

#include "cli/cli.h"

int cmd_bake(int argc, char **argv);	/* nested: bake ao */
extern const struct command cmd_bake_entry;
int cmd_check(int argc, char **argv);
extern const struct command cmd_check_entry;
int cmd_hook(int argc, char **argv);	/* nested: hook install|uninstall */
extern const struct command cmd_hook_entry;

#endif
