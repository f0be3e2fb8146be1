/*
 * color_fixture.h - the bundled OpenColorIO config for a unit test: found
 * through $LIGHTABLE_DATA (set to $LIGHTABLE_ROOT when the runner has not
 * set it), with $OCIO cleared so a user's config cannot change a test.
 */
#ifndef LT_COLOR_FIXTURE_H
#define LT_COLOR_FIXTURE_H

#include <stdio.h>
#include <stdlib.h>
#include "io/color.h"

/* The config, or NULL after saying why on stderr. */
static inline struct color_config *fixture_color_config(void)
{
	struct error err = ERROR_INIT;
	const char *root = getenv("LIGHTABLE_ROOT");
	struct color_config *cfg;

	if (root && !getenv("LIGHTABLE_DATA"))
		setenv("LIGHTABLE_DATA", root, 1);
	unsetenv("OCIO");
	cfg = color_config_load(NULL, &err);
	if (!cfg)
		fprintf(stderr, "colour config: %s\n", err.msg);
	return cfg;
}

#endif
