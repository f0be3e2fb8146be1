/*
 * sweep_pictures.c - the render's picture outputs on frames known in
 * closed form, for tests/cli/test_sweep_page.sh: a white Lambert sphere
 * under a sun and sky of fixed irradiance (below, not the standard rig's
 * 4 and 1.1, and shown at EV 0: no metering), lit by a sun sweeping round it.
 *
 *   sweep_pictures OUT_DIR N [SIZE]
 *
 * Frame k (k = 0..N-1) is the sphere seen from +Z (orthographic, radius
 * 0.45 of SIZE, default 96 px), sun at elevation 30 degrees and azimuth
 * 360 k / N from +Z towards +X: linear RGBA premultiplied by coverage,
 * E_sun * max(N.L, 0) + E_ambient with E_sun = 3, E_ambient = 0.5 (the
 * talk's units: a white Lambert surface facing the sun reflects E_sun).
 * Writes OUT_DIR/sweep.html (render_write_sweep_html) and OUT_DIR/sweep.png
 * (render_sheet, 8-bit) through the bundled colour config's default view,
 * and prints each frame's mean luminance, one per line.
 * Exit status 0, 2 on bad use, 3 when a write fails.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/color.h"
#include "io/image_io.h"
#include "render/display.h"
#include "render/render_write.h"

#define PI 3.14159265358979323846

static int sphere_frame(struct image *img, int size, double azimuth_deg, double *mean,
			struct error *err)
{
	const double e_sun = 3.0, e_ambient = 0.5, elevation = 30.0 * PI / 180.0;
	const double az = azimuth_deg * PI / 180.0, r = 0.45 * size;
	double l[3] = { cos(elevation) * sin(az), sin(elevation), cos(elevation) * cos(az) };
	double sum = 0, covered = 0;
	int x, y;

	if (image_alloc(img, size, size, 4, err))
		return -1;
	for (y = 0; y < size; y++)
		for (x = 0; x < size; x++) {
			/* pixel centre, y up, in units of the radius */
			double px = (x + 0.5 - 0.5 * size) / r, py = (0.5 * size - y - 0.5) / r;
			double d2 = px * px + py * py, nz, ndotl, v;
			float *p = image_at(img, x, y);

			if (d2 >= 1.0)
				continue;
			nz = sqrt(1.0 - d2);
			ndotl = px * l[0] + py * l[1] + nz * l[2];
			v = e_sun * (ndotl > 0 ? ndotl : 0) + e_ambient;
			p[0] = p[1] = p[2] = (float)v;
			p[3] = 1.0f;
			sum += v;
			covered += 1;
		}
	*mean = covered > 0 ? sum / covered : 0;
	return 0;
}

int main(int argc, char **argv)
{
	struct error err = ERROR_INIT;
	struct color_config *cfg = NULL;
	struct display disp;
	struct render_frame *frames = NULL;
	struct image *imgs = NULL;
	char (*labels)[32] = NULL;
	char path[4096];
	int n, size, k, rc = 3;

	if (argc < 3 || argc > 4 || (n = atoi(argv[2])) < 1 || n > 360 ||
	    (size = argc == 4 ? atoi(argv[3]) : 96) < 8 || size > 4096) {
		fprintf(stderr, "usage: sweep_pictures OUT_DIR N(1..360) [SIZE(8..4096)]\n");
		return 2;
	}
	frames = calloc((size_t)n, sizeof(*frames));
	imgs = calloc((size_t)n, sizeof(*imgs));
	labels = calloc((size_t)n, sizeof(*labels));
	if (!frames || !imgs || !labels)
		goto done;
	cfg = color_config_load(NULL, &err);
	if (!cfg || display_init(&disp, cfg, NULL, NULL, NULL, 0.0f, &err))
		goto done;
	for (k = 0; k < n; k++) {
		double az = 360.0 * k / n;

		snprintf(labels[k], sizeof(labels[k]), "azimuth %g\xc2\xb0", az);
		frames[k].label = labels[k];
		frames[k].linear = &imgs[k];
		if (sphere_frame(&imgs[k], size, az, &frames[k].mean_luminance, &err))
			goto done;
		printf("%.6f\n", frames[k].mean_luminance);
	}
	{
		struct render_picture pic = { &disp, "sphere | rig analytic | model lambert", NULL, 0, 0 };
		struct image_write_options u8 = { PIXEL_U8, NULL, NULL, 0, 0 };
		struct image sheet = { 0, 0, 0, NULL };
		int bad;

		snprintf(path, sizeof(path), "%s/sweep.html", argv[1]);
		if (render_write_sweep_html(path, frames, n, &pic, &err))
			goto done;
		snprintf(path, sizeof(path), "%s/sweep.png", argv[1]);
		bad = render_sheet(frames, n, &pic, &sheet, &err) || image_write(path, &sheet, &u8, &err);
		image_release(&sheet);
		if (bad)
			goto done;
	}
	rc = 0;
done:
	if (rc)
		fprintf(stderr, "sweep_pictures: %s\n", err.msg[0] ? err.msg : "out of memory");
	for (k = 0; imgs && k < n; k++)
		image_release(&imgs[k]);
	free(imgs);
	free(frames);
	free(labels);
	color_config_free(cfg);
	return rc;
}
