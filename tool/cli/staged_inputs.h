/*
 * staged_inputs.h - a staged commit as check inputs: the staged files
 * (cli/staged.h), the index's assets (and OBJ meshes with their MTL) for
 * the staged maps they name, and
 * the repository's rules as the index has them.  Call both inside the
 * mirror (staged_enter), with the list as the inputs' source.
 */
#ifndef LT_STAGED_INPUTS_H
#define LT_STAGED_INPUTS_H

#include <stddef.h>
#include "cli/staged.h"
#include "io/inputs.h"

/*
 * Adds every staged image, asset and mesh to set: a staged map that an
 * index asset names (staged or committed) with that asset's roles, mesh
 * and companions, once; else one that an index MTL names, with the
 * materials and UVs of the index OBJ beside it that names that MTL.
 */
int staged_inputs_add(struct input_set *set, struct staged_list *list, struct error *err);
/*
 * The repository's rules from the index: '.lightable/rules/NAME.rules', else
 * 'rules/NAME.rules' at the top, fetched into the mirror; dir gets their
 * folder relative to the current directory.  1 when found, 0 when the
 * index has none, -1 on error.
 */
int staged_rules_layer(struct staged_list *list, char *dir, size_t size, struct error *err);

#endif
