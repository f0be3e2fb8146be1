/* rig.c - the light rig loader (through ini_file.c for line numbers). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "io/ini_file.h"
#include "io/rig.h"

enum { SEEN_SUN_DIR = 1, SEEN_SUN_COLOR = 2, SEEN_SUN_INT = 4,
       SEEN_AMB_COLOR = 8, SEEN_AMB_INT = 16, SEEN_ALL = 31 };

struct load_ctx {
	struct rig *r;
	int seen;
};

static int on_key(void *user, const char *section, const char *key, const char *value,
		  int line, struct error *err)
{
	struct load_ctx *c = user;
	struct rig *r = c->r;
	int sun = !strcmp(section, "sun"), amb = !strcmp(section, "ambient");
	double v[3];

	if (!sun && !amb)
		return error_set(err, ERR_FORMAT, "%s:%d: key '%s' outside [sun] or [ambient]",
				 r->path, line, key);
	if (sun && !strcmp(key, "direction")) {
		double len;

		if (ini_parse_numbers(value, v, 3))
			return error_set(err, ERR_FORMAT, "%s:%d: direction '%s' is not three numbers",
					 r->path, line, value);
		len = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
		if (!(len > 1e-9))
			return error_set(err, ERR_FORMAT, "%s:%d: direction is zero", r->path, line);
		r->sun_direction[0] = v[0] / len;
		r->sun_direction[1] = v[1] / len;
		r->sun_direction[2] = v[2] / len;
		c->seen |= SEEN_SUN_DIR;
		return 0;
	}
	if (sun && !strcmp(key, "angular_diameter")) {
		/* below 90 degrees the disc is a cap of the sky a point can face */
		if (ini_parse_numbers(value, v, 1) || v[0] < 0 || v[0] >= 90)
			return error_set(err, ERR_FORMAT,
					 "%s:%d: angular_diameter '%s' is not a number of degrees in [0, 90)",
					 r->path, line, value);
		r->sun_angular_diameter_deg = v[0];
		return 0;
	}
	if (!strcmp(key, "color")) {
		if (ini_parse_numbers(value, v, 3) || v[0] < 0 || v[1] < 0 || v[2] < 0)
			return error_set(err, ERR_FORMAT,
					 "%s:%d: color '%s' is not three non-negative numbers",
					 r->path, line, value);
		memcpy(sun ? r->sun_color : r->ambient_color, v, sizeof(v));
		c->seen |= sun ? SEEN_SUN_COLOR : SEEN_AMB_COLOR;
		return 0;
	}
	if (!strcmp(key, "intensity")) {
		if (ini_parse_numbers(value, v, 1) || v[0] < 0)
			return error_set(err, ERR_FORMAT,
					 "%s:%d: intensity '%s' is not a non-negative number",
					 r->path, line, value);
		*(sun ? &r->sun_intensity : &r->ambient_intensity) = v[0];
		c->seen |= sun ? SEEN_SUN_INT : SEEN_AMB_INT;
		return 0;
	}
	return error_set(err, ERR_FORMAT, "%s:%d: unknown key '%s' in [%s] (%s)", r->path, line, key,
			 section, sun ? "direction, color, intensity, angular_diameter" : "color, intensity");
}

static int on_section(void *user, const char *name, int line, struct error *err)
{
	struct load_ctx *c = user;

	if (strcmp(name, "sun") && strcmp(name, "ambient"))
		return error_set(err, ERR_FORMAT, "%s:%d: unknown section '[%s]' (sun, ambient)",
				 c->r->path, line, name);
	return 0;
}

int rig_load(const char *path, struct rig *r, struct error *err)
{
	static const struct ini_callbacks cb = { on_section, on_key };
	static const char *const what[] = {
		"[sun] direction", "[sun] color", "[sun] intensity",
		"[ambient] color", "[ambient] intensity"
	};
	struct load_ctx c = { r, 0 };
	int i;

	memset(r, 0, sizeof(*r));
	snprintf(r->path, sizeof(r->path), "%s", path);
	if (ini_file_parse(path, &cb, &c, err))
		return -1;
	for (i = 0; i < 5; i++)
		if (!(c.seen & (1 << i)))
			return error_set(err, ERR_FORMAT, "%s: missing %s", path, what[i]);
	/*
	 * A rig whose lights are all black lights nothing: every render under
	 * it is black and there is nothing to meter the exposure on, so it is
	 * refused rather than answered with a black picture and success.
	 */
	if (!(rig_incident_luminance(r) > 0))
		return error_set(err, ERR_FORMAT,
				 "%s: the rig gives no light (the [sun] and [ambient] colour times intensity "
				 "are both black)", path);
	return 0;
}

void rig_sun_irradiance(const struct rig *r, double e[3])
{
	int i;

	for (i = 0; i < 3; i++)
		e[i] = r->sun_color[i] * r->sun_intensity;
}

void rig_ambient_irradiance(const struct rig *r, double e[3])
{
	int i;

	for (i = 0; i < 3; i++)
		e[i] = r->ambient_color[i] * r->ambient_intensity;
}

double rig_incident_luminance(const struct rig *r)
{
	double s[3], a[3];

	rig_sun_irradiance(r, s);
	rig_ambient_irradiance(r, a);
	/* ITU-R BT.709 luminance weights */
	return 0.2126 * (s[0] + a[0]) + 0.7152 * (s[1] + a[1]) + 0.0722 * (s[2] + a[2]);
}
