/*
 * resolution.c - the full confusion table of the effective resolution
 * (issue 9): for each real map given, a CROP x CROP square reduced with
 * Lanczos-3 and enlarged back by 1.25, 1.5, 2, 3, 4 with OpenImageIO's six
 * filters, in the stored values, rounded to 8 bits and decoded as check
 * does; the same enlargements along v only; Gaussian blurs; the original.
 * Prints markdown: measured u / v per filter x factor (!: outside 10% of
 * the truth: 1 / factor along an enlarged axis, what the original reads
 * along one that is not, after the filter's own pass along it:
 * kept_axis_pass); per map the readings off, u and v apart (of 120), and
 * in all the cells (u / v pairs, of 60 per map) with either off.  Next to
 * each count, the same against the content's truth (issue 9.1, "A soft
 * source, enlarged" in docs/measurements.md): an enlarged axis's content
 * cannot be sharper than the original's along it, so its truth is min(1 /
 * factor, what the original reads along that axis); the axis not enlarged
 * keeps its truth.  The marks (!) stay those of 1 / factor.  A cell with
 * an axis under the 8-bit rounding noise (sharpness_axis.no_detail: the
 * floor from the codes' rounding, rounding_noise.h) is "n/m", counted
 * apart, neither hit nor miss (issue 9.1, "Detail under the 8-bit noise").
 * A map smaller than CROP is read whole (crop = min(CROP, its size)).
 *
 * 'sweep' reads originals only: crops of 256, 512 and 1024 of every map
 * given, at a 3 x 3 grid of offsets (0, the middle and the far end along
 * each axis, where the crop fits), each of which should read at least
 * SWEEP_MIN on both axes; it prints the count that do not, and which, and
 * per map the range of the crops' blockiness (deblock.h: the JPEG grid
 * harmonics rule of resampling.c asks for it).
 *
 *   resolution CROP MAP[:normal] ...      (tests/bench/resolution.sh runs both)
 *   resolution sweep MAP[:normal] ...
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check/measure.h"
#include "check/rounding_noise.h"
#include "io/color.h"
#include "io/image_io.h"
#include "../unit/measure_fixtures.h"

static const char *const filters[] = {
	"nearest", "triangle", "catmull-rom", "mitchell", "lanczos3", "blackman-harris"
};
static const double factors[] = { 1.25, 1.5, 2.0, 3.0, 4.0 };
static struct color_config *cfg;
static int crop, misses, cells, readings_off;
static int misses_content, readings_off_content;	/* against the content's truth */
static double original_uv[2];	/* what the current map's crop reads */
static double kept_u[6];	/* u truth of a v-only enlargement, per filter (kept_axis_truth) */
static int crop_max;		/* the CROP asked; crop is min(crop_max, the map's size) */
static int not_measurable;	/* cells with an axis under the rounding noise (no_detail) */
static double least_over;	/* the current map's lowest over_rounding of an axis the blur part read */
static float code_tables[3][256];	/* sRGB code k to linear, as decoded() converts */

#define SWEEP_MIN 0.9		/* an original's crop reads this much on both axes (docs/measurements.md) */

static void to_8bit(struct image *img)
{
	size_t i, n = (size_t)img->width * img->height * img->channels;

	for (i = 0; i < n; i++) {
		float v = img->data[i] < 0.0f ? 0.0f : img->data[i] > 1.0f ? 1.0f : img->data[i];

		img->data[i] = floorf(v * 255.0f + 0.5f) / 255.0f;
	}
}

/* The code tables: each code of grey converted as decoded() converts the map. */
static void make_code_tables(void)
{
	float grey[256 * 3];
	struct error err = ERROR_INIT;
	int k, c;

	for (k = 0; k < 256 * 3; k++)
		grey[k] = (float)(k / 3) / 255.0f;
	if (color_convert(cfg, "sRGB", "linear", grey, 256, 3, &err))
		fprintf(stderr, "%s\n", err.msg);
	for (c = 0; c < 3; c++)
		for (k = 0; k < 256; k++)
			code_tables[c][k] = grey[3 * k + c];
}

/*
 * Linear luminance (colour) or the decoded normals (normal) of stored RGB;
 * *rounding the variance its 8-bit codes' rounding adds to the luminance
 * (rounding_noise.h; 0 for normals).
 */
static float *decoded(const struct image *img, int is_normal, double *rounding)
{
	size_t i, n = (size_t)img->width * img->height;
	float *p = malloc(n * 3 * sizeof(float)), *lum;
	unsigned char *codes;
	struct error err = ERROR_INIT;

	memcpy(p, img->data, n * 3 * sizeof(float));
	*rounding = 0.0;
	if (is_normal) {
		for (i = 0; i < 3 * n; i++)
			p[i] = 2.0f * p[i] - 1.0f;
		return p;
	}
	codes = calloc(n, 3);
	for (i = 0; i < 3 * n; i++) {
		float v = p[i] < 0.0f ? 0.0f : p[i] > 1.0f ? 1.0f : p[i];

		codes[i] = (unsigned char)lrintf(v * 255.0f);
	}
	*rounding = rounding_noise_rgb8(codes, n, 3, -1, (const float (*)[256])code_tables);
	free(codes);
	if (color_convert(cfg, "sRGB", "linear", p, n, 3, &err))
		fprintf(stderr, "%s\n", err.msg);
	lum = malloc(n * sizeof(float));
	for (i = 0; i < n; i++)
		lum[i] = luminance709(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
	free(p);
	return lum;
}

static int measure(const float *p, int w, int h, int is_normal, double rounding,
		   struct sharpness_result *r)
{
	struct error err = ERROR_INIT;
	int rc = is_normal ? measure_normal_sharpness(p, w, h, NULL, r, &err)
			   : measure_sharpness_rounded(p, w, h, NULL, 0, rounding, r, NULL, &err);
	int a;

	if (rc)
		fprintf(stderr, "measure: %s\n", err.msg);
	for (a = 0; !rc && !is_normal && a < 2; a++)
		if (!r->axis[a].resampled && r->axis[a].over_rounding < least_over)
			least_over = r->axis[a].over_rounding;
	return rc;
}

static const char *mark(double v, double truth)
{
	return fabs(v / truth - 1.0) <= 0.10 ? "" : "!";
}

/*
 * What the crop reads along u after the pass a v-only enlargement by
 * 'filter' makes along u (kept_axis_pass: a blur for Mitchell and
 * Blackman-Harris), in the stored values, rounded to 8 bits: the truth
 * for u of that enlargement; what the original reads for an identity pass.
 */
static double kept_axis_truth(const struct image *c, int is_normal, const char *filter)
{
	struct image b = { 0 };
	struct sharpness_result r;
	struct error err = ERROR_INIT;
	double u = original_uv[0], rounding;
	int rc = kept_axis_pass(c, filter, &b, &err);
	float *p;

	if (rc < 0) {
		fprintf(stderr, "%s\n", err.msg);
		exit(1);
	}
	if (rc == 1)
		return u;
	to_8bit(&b);
	p = decoded(&b, is_normal, &rounding);
	if (!measure(p, crop, crop, is_normal, rounding, &r))
		u = r.effective_resolution_uv[0];
	free(p);
	image_release(&b);
	return u;
}

/* One table: filter rows, factor columns; enlarged in both axes or in v only. */
static void table(const struct image *c, int is_normal, int v_only)
{
	int f, k;

	printf("\n| %s | ", v_only ? "v only: filter (u truth)" : "filter");
	for (k = 0; k < 5; k++)
		printf("x%.2f (%.3f) | ", factors[k], (double)lround(crop / factors[k]) / crop);
	printf("\n|---|---:|---:|---:|---:|---:|\n");
	for (f = 0; f < 6; f++) {
		if (v_only)
			printf("| %s (%.3f) |", filters[f], kept_u[f]);
		else
			printf("| %s |", filters[f]);
		for (k = 0; k < 5; k++) {
			int m = (int)lround(crop / factors[k]);
			struct image small = { 0 }, up = { 0 };
			struct sharpness_result r;
			struct error err = ERROR_INIT;
			double truth = (double)m / crop, tu = v_only ? kept_u[f] : truth, rounding;
			float *p;

			if (image_resize(c, v_only ? crop : m, m, "lanczos3", &small, &err) ||
			    image_resize(&small, crop, crop, filters[f], &up, &err)) {
				fprintf(stderr, "%s\n", err.msg);
				exit(1);
			}
			to_8bit(&up);
			p = decoded(&up, is_normal, &rounding);
			if (!measure(p, crop, crop, is_normal, rounding, &r) &&
			    (r.axis[0].no_detail || r.axis[1].no_detail)) {
				/* neither hit nor miss: the cell has nothing to measure */
				printf(" n/m |");
				not_measurable++;
			} else if (!isnan(r.effective_resolution)) {
				const char *mu = mark(r.effective_resolution_uv[0], tu);
				const char *mv = mark(r.effective_resolution_uv[1], truth);
				const char *cu = mark(r.effective_resolution_uv[0],
						      v_only ? tu : fmin(truth, original_uv[0]));
				const char *cv = mark(r.effective_resolution_uv[1],
						      fmin(truth, original_uv[1]));

				printf(" %.3f%s / %.3f%s |", r.effective_resolution_uv[0], mu,
				       r.effective_resolution_uv[1], mv);
				cells++;
				misses += *mu || *mv;
				readings_off += (*mu != 0) + (*mv != 0);
				misses_content += *cu || *cv;
				readings_off_content += (*cu != 0) + (*cv != 0);
			}
			free(p);
			image_release(&small);
			image_release(&up);
		}
		printf("\n");
	}
}

/* MAP[:normal]: reads the map into img; returns 1 for a normal map. Exits on failure. */
static int read_map_arg(const char *arg, char *path, size_t size, struct image *img)
{
	const char *colon = strrchr(arg, ':');
	int is_normal = colon && !strcmp(colon, ":normal");
	struct error err = ERROR_INIT;

	snprintf(path, size, "%.*s", is_normal ? (int)(colon - arg) : (int)strlen(arg), arg);
	if (image_read(path, NULL, img, NULL, &err)) {
		fprintf(stderr, "%s\n", err.msg);
		exit(1);
	}
	return is_normal;
}

/* The cs x cs square of img at (x0, y0), as RGB (a grey map's one channel thrice). Exits on failure. */
static void crop_rgb(const struct image *img, int x0, int y0, int cs, struct image *c)
{
	struct error err = ERROR_INIT;
	int x, y, ch;

	if (image_alloc(c, cs, cs, 3, &err)) {
		fprintf(stderr, "%s\n", err.msg);
		exit(1);
	}
	for (y = 0; y < cs; y++)
		for (x = 0; x < cs; x++)
			for (ch = 0; ch < 3; ch++)
				c->data[((size_t)y * cs + x) * 3 + ch] =
					image_at(img, x0 + x, y0 + y)[img->channels >= 3 ? ch : 0];
}

static void one_map(const char *arg)
{
	char path[4096];
	struct image img = { 0 }, c = { 0 };
	int is_normal = read_map_arg(arg, path, sizeof(path), &img), s, ch;
	static const double sigmas[] = { 0.5, 1.0, 2.0, 4.0 };

	crop = crop_max;
	if (crop > img.width)
		crop = img.width;
	if (crop > img.height)
		crop = img.height;
	crop_rgb(&img, (img.width - crop) / 2, (img.height - crop) / 2, crop, &c);
	{
		double rounding;
		float *p = decoded(&c, is_normal, &rounding);
		struct sharpness_result r;

		original_uv[0] = original_uv[1] = 1.0;
		least_over = HUGE_VAL;
		if (!measure(p, crop, crop, is_normal, rounding, &r)) {
			original_uv[0] = r.effective_resolution_uv[0];
			original_uv[1] = r.effective_resolution_uv[1];
		}
		free(p);
	}
	printf("\n#### %s (%s, centre %dx%d; the original reads %.3f / %.3f)\n",
	       strrchr(path, '/') ? strrchr(path, '/') + 1 : path,
	       is_normal ? "normal map" : "colour, linear luminance", crop, crop, original_uv[0],
	       original_uv[1]);
	{
		int before = readings_off, before_content = readings_off_content;
		int cells_before = cells, f;

		for (f = 0; f < 6; f++)
			kept_u[f] = kept_axis_truth(&c, is_normal, filters[f]);

		table(&c, is_normal, 0);
		table(&c, is_normal, 1);
		printf("\n%d of %d readings (u and v apart) of this map outside 10%% of the truth "
		       "(%d of the content's truth).\n", readings_off - before,
		       2 * (cells - cells_before), readings_off_content - before_content);
		if (!is_normal)
			printf("Least top-octave energy over the 8-bit rounding floor of an axis the "
			       "bands read: %.2f.\n", least_over);
	}
	{
		double rounding;
		float *p = decoded(&c, is_normal, &rounding), *b;
		size_t n = (size_t)crop * crop * (is_normal ? 3 : 1), i;
		struct sharpness_result r;

		printf("\n| | original | sigma 0.5 | sigma 1 | sigma 2 | sigma 4 |\n|---|---:|---:|---:|---:|---:|\n| u / v |");
		if (!measure(p, crop, crop, is_normal, rounding, &r))
			printf(" %.3f / %.3f |", r.effective_resolution_uv[0], r.effective_resolution_uv[1]);
		b = malloc(n * sizeof(float));
		for (s = 0; s < 4; s++) {
			if (is_normal) {
				/* blur the stored channels, then decode: as a painter's tool would */
				float *plane = malloc((size_t)crop * crop * sizeof(float));
				float *out = malloc((size_t)crop * crop * sizeof(float));

				for (ch = 0; ch < 3; ch++) {
					for (i = 0; i < (size_t)crop * crop; i++)
						plane[i] = c.data[3 * i + ch];
					gaussian_blur(plane, out, crop, crop, sigmas[s]);
					for (i = 0; i < (size_t)crop * crop; i++)
						b[3 * i + ch] = 2.0f * out[i] - 1.0f;
				}
				free(plane);
				free(out);
			} else {
				gaussian_blur(p, b, crop, crop, sigmas[s]);
			}
			/* the blurs are not rounded: no floor */
			if (!measure(b, crop, crop, is_normal, 0.0, &r))
				printf(" %.3f / %.3f |", r.effective_resolution_uv[0], r.effective_resolution_uv[1]);
		}
		printf("\n");
		free(b);
		free(p);
	}
	image_release(&img);
	image_release(&c);
}

/*
 * The originals sweep of one map: crops of 256, 512, 1024 (those that
 * fit) at offsets 0, (W - crop) / 2 and W - crop along each axis (one
 * offset when the crop is the whole axis); *total and *low count crops and
 * those reading under SWEEP_MIN on an axis, each printed.
 */
static void sweep_map(const char *arg, int *total, int *low, int *enlarged)
{
	static const int crops[] = { 256, 512, 1024 };
	char path[4096];
	struct image img = { 0 };
	int is_normal = read_map_arg(arg, path, sizeof(path), &img), k, ix, iy, n = 0, bad = 0, enl = 0;
	double bmin = HUGE_VAL, bmax = -HUGE_VAL;
	const char *name = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;

	for (k = 0; k < 3; k++) {
		int cs = crops[k], nxo = img.width > cs ? 3 : 1, nyo = img.height > cs ? 3 : 1;

		if (cs > img.width || cs > img.height)
			continue;
		for (iy = 0; iy < nyo; iy++)
			for (ix = 0; ix < nxo; ix++) {
				int x0 = (img.width - cs) * ix / 2, y0 = (img.height - cs) * iy / 2;
				struct image c = { 0 };
				struct sharpness_result r;
				double rounding;
				float *p;

				crop_rgb(&img, x0, y0, cs, &c);
				p = decoded(&c, is_normal, &rounding);
				n++;
				if (measure(p, cs, cs, is_normal, rounding, &r)) {
					free(p);
					image_release(&c);
					continue;
				}
				bmin = fmin(bmin, r.blockiness);
				bmax = fmax(bmax, r.blockiness);
				if (r.axis[0].no_detail || r.axis[1].no_detail) {
					not_measurable++;
					printf("- %s %dx%d+%d+%d: not measurable (no detail above the rounding noise)\n",
					       name, cs, cs, x0, y0);
				} else if (r.effective_resolution_uv[0] < SWEEP_MIN ||
					   r.effective_resolution_uv[1] < SWEEP_MIN) {
					int e = r.axis[0].resampled || r.axis[1].resampled;

					bad++;
					enl += e;
					printf("- %s %dx%d+%d+%d: %.3f / %.3f%s\n", name, cs, cs, x0, y0,
					       r.effective_resolution_uv[0], r.effective_resolution_uv[1],
					       e ? " (found enlarged)" : "");
				}
				free(p);
				image_release(&c);
			}
	}
	printf("%s: %d of %d crops under %.2f on an axis, %d of them found enlarged (blockiness %.2f to %.2f)\n",
	       name, bad, n, SWEEP_MIN, enl, bmin, bmax);
	*total += n;
	*low += bad;
	*enlarged += enl;
	image_release(&img);
}

int main(int argc, char **argv)
{
	struct error err = ERROR_INIT;
	int i, sweep, total = 0, low = 0, enlarged = 0;

	if (argc < 3) {
		fprintf(stderr, "usage: resolution CROP MAP[:normal] ...\n       resolution sweep MAP[:normal] ...\n");
		return 2;
	}
	sweep = !strcmp(argv[1], "sweep");
	crop_max = sweep ? 0 : atoi(argv[1]);
	unsetenv("OCIO");
	cfg = color_config_load(NULL, &err);
	if (!cfg) {
		fprintf(stderr, "colour config: %s\n", err.msg);
		return 1;
	}
	make_code_tables();
	if (sweep) {
		printf("\nOriginals: crops of 256, 512, 1024 at a 3 x 3 grid of offsets reading under %.2f:\n\n",
		       SWEEP_MIN);
		for (i = 2; i < argc; i++)
			sweep_map(argv[i], &total, &low, &enlarged);
		printf("\n%d of %d crops of originals under %.2f on an axis, %d of them found enlarged; "
		       "%d not measurable.\n", low, total, SWEEP_MIN, enlarged, not_measurable);
	} else {
		for (i = 2; i < argc; i++)
			one_map(argv[i]);
		printf("\n%d of %d enlargement cells outside 10%% of the truth (marked !); %d of the "
		       "content's truth; %d not measurable (n/m: no detail above the 8-bit rounding "
		       "noise, neither hit nor miss).\n", misses, cells, misses_content, not_measurable);
	}
	color_config_free(cfg);
	return 0;
}
