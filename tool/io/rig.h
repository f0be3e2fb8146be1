/*
 * rig.h - light rigs (presets/rigs/NAME.rig, INI), read by check and render.
 *
 *   [sun]
 *   direction = 0.5 0.7 0.5   ; towards the sun (the L of N.L), normalised on load
 *   color = 1 1 1             ; linear RGB, multiplied by intensity
 *   intensity = 4
 *   angular_diameter = 0.53   ; degrees, optional: the sun's disc for soft
 *                             ; shadows; 0 (the default) = a point, hard shadows
 *
 *   [ambient]
 *   color = 1 0.9 0.7
 *   intensity = 1
 *
 * The talk's lighting equation: direct = diffuse * sun * max(N.L, 0),
 * ambient = diffuse * AO * ambient_light.  Irradiance E_sun is
 * color * intensity on a surface facing the sun; E_ambient is
 * color * intensity from a uniform sky.  Every key but angular_diameter
 * is required; the disc changes only the shadows (visibility is the
 * fraction of the disc a point sees), not N.L, taken at the disc's centre.
 * A rig whose sun and ambient are both black is refused: it lights nothing.
 */
#ifndef LT_RIG_H
#define LT_RIG_H

#include "core/error.h"

struct rig {
	double sun_direction[3];	/* unit, towards the light */
	double sun_color[3];
	double sun_intensity;
	double sun_angular_diameter_deg;	/* [0, 90); 0 = a point sun */
	double ambient_color[3];
	double ambient_intensity;
	char path[4096];
};

/* Errors name the file and line. */
int rig_load(const char *path, struct rig *r, struct error *err);
/* Linear irradiance of each light (color * intensity), per channel. */
void rig_sun_irradiance(const struct rig *r, double e[3]);
void rig_ambient_irradiance(const struct rig *r, double e[3]);
/*
 * Rec. 709 luminance of E_sun + E_ambient: the light on a card facing the
 * sun under the open sky, what an incident-light meter reads.
 */
double rig_incident_luminance(const struct rig *r);

#endif
