/*
 * check_pairing.c - a map and its asset companions must fit together
 * (Secret #5, "make sure your AO and diffuse match"):
 *   - colour space tags fit the map's role (colour maps colour, data maps
 *     data or linear);
 *   - a diffuse map's AO has the same aspect (it may be lower resolution,
 *     Secret #4: "can be lower-res");
 *   - their coverage agrees: the texels that hold content in each map
 *     (what is not the border's background colour, or alpha, or the mesh's
 *     UV coverage) overlap, measured as intersection over union on the
 *     diffuse map's grid.  A map filled edge to edge (a scan, a gutter
 *     dilated until islands meet) shows no layout and is not compared.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "check/checks.h"

static int is_colour_role(const char *role)
{
	return !strcmp(role, "diffuse") || !strcmp(role, "specular");
}

static int check_tags(struct map_state *s, struct error *err)
{
	const struct color_config *cfg = s->in->color;
	const char *cs = s->info.colorspace, *role = s->in->map_role;
	char canonical[64];
	struct error ignored = ERROR_INIT;
	int data;

	if (!s->info.colorspace_tagged || !cs[0] || !role[0] || !strcmp(role, "normal") ||
	    rule_get(s->in->rules, P_PAIRING_COLORSPACE) <= 0 || !color_space_known(cfg, cs) ||
	    color_space_canonical(cfg, cs, canonical, sizeof(canonical), &ignored))
		return 0;
	data = color_space_is_data(cfg, cs);
	if (is_colour_role(role) && data &&
	    !check_report(s, "pairing.colorspace", P_PAIRING_COLORSPACE, 0, 1, err,
			  "a %s map tagged '%s' (data): readers will not decode its colours", role, cs) &&
	    err->code)
		return -1;
	if (!is_colour_role(role) && !data && strcmp(canonical, color_linear_space(cfg)) &&
	    !check_report(s, "pairing.colorspace", P_PAIRING_COLORSPACE, 1, 0, err,
			  "an %s map tagged '%s' (colour): it is data, readers that honour the tag will decode it",
			  role, cs) && err->code)
		return -1;
	return 0;
}

/*
 * Content of a plane: 1 where the value differs from the background, the
 * value (in 1/255 steps) that holds at least half of the border texels.
 * Returns 0 when there is no such background (the map is filled).
 */
static int content_mask(const float *v, int w, int h, uint8_t *out)
{
	size_t hist[258] = { 0 }, border = 0, i, n = (size_t)w * (size_t)h;
	int x, y, mode = 0;

	for (y = 0; y < h; y++) {
		for (x = 0; x < w; x++) {
			float f;
			int q;

			if (y != 0 && y != h - 1 && x != 0 && x != w - 1)
				continue;
			f = v[(size_t)y * (size_t)w + (size_t)x];
			q = isfinite(f) ? (int)lrintf(f * 255.0f) : 257;
			hist[q < 0 ? 0 : q > 256 ? 256 : q]++;
			border++;
		}
	}
	for (x = 1; x < 257; x++)
		if (hist[x] > hist[mode])
			mode = x;
	if (2 * hist[mode] < border)
		return 0;
	for (i = 0; i < n; i++)
		out[i] = !(fabsf(v[i] * 255.0f - (float)mode) <= 2.0f);
	return 1;
}

static int check_coverage(struct map_state *s, struct error *err)
{
	double min_agree = rule_get(s->in->rules, P_PAIRING_MIN_COVERAGE_AGREEMENT);
	size_t i, n = (size_t)s->w * (size_t)s->h, inter = 0, uni = 0;
	uint8_t *mine = NULL, *theirs = NULL;
	const uint8_t *ref;
	int have_mine, rc = -1;
	struct bbox box;
	struct finding *f;
	double agree;

	if (isnan(min_agree) || !s->ao || strcmp(s->ao_source, "quick bake") == 0)
		return 0;
	mine = malloc(n);
	theirs = malloc(n);
	if (!mine || !theirs) {
		error_set(err, ERR_NOMEM, "'%s': out of memory", s->in->display);
		goto cleanup;
	}
	if (s->coverage || s->alpha_used) {
		ref = s->mask;
		have_mine = 1;
	} else {
		have_mine = content_mask(s->lum, s->w, s->h, mine);
		ref = mine;
	}
	if (!have_mine || !content_mask(s->ao, s->w, s->h, theirs)) {
		check_file_add_finding(s->out, "pairing.coverage", SEV_INFO, NAN, min_agree,
				       "coverage not compared: %s fills the whole map",
				       have_mine ? "the AO map" : "this map");
		rc = 0;
		goto cleanup;
	}
	bbox_init(&box);
	for (i = 0; i < n; i++) {
		inter += ref[i] && theirs[i];
		uni += ref[i] || theirs[i];
	}
	agree = uni ? (double)inter / (double)uni : 1.0;
	if (agree < min_agree) {
		for (i = 0; i < n; i++)
			if (!ref[i] != !theirs[i])
				bbox_add(&box, (int)(i % (size_t)s->w), (int)(i / (size_t)s->w));
		f = check_report(s, "pairing.coverage", P_PAIRING_MIN_COVERAGE_AGREEMENT, agree, min_agree,
				 err, "the AO map's coverage agrees with this map's on %.1f%% of their texels (intersection over union, limit %.1f%%): is it baked for another UV layout?",
				 100.0 * agree, 100.0 * min_agree);
		if (!f && err->code)
			goto cleanup;
		check_region(f, &box);
		if (f)
			for (i = 0; i < n; i++)
				if (!ref[i] != !theirs[i])
					check_heat(s, (int)(i % (size_t)s->w), (int)(i / (size_t)s->w), 1.0f);
	}
	rc = 0;
cleanup:
	free(mine);
	free(theirs);
	return rc;
}

static int check_aspect(struct map_state *s, struct error *err)
{
	double tol = rule_get(s->in->rules, P_PAIRING_ASPECT_TOLERANCE), mine, theirs, off;
	struct image_read_options opt = { 0 };
	struct image_info info;
	struct error ignored = ERROR_INIT;

	opt.max_pixels = s->in->max_pixels;
	if (image_read_info(s->in->ao.path, &opt, &info, &ignored))
		return 0;	/* the AO map's own entry reports why */
	mine = (double)s->w / s->h;
	theirs = (double)info.width / info.height;
	off = fabs(theirs / mine - 1.0);
	if (!isnan(tol) && off > tol &&
	    !check_report(s, "pairing.aspect", P_PAIRING_ASPECT_TOLERANCE, off, tol, err,
			  "the AO map is %dx%d, this map %dx%d: aspects differ by %.1f%% (tolerance %.1f%%), so they cannot share a UV layout",
			  info.width, info.height, s->w, s->h, 100.0 * off, 100.0 * tol) && err->code)
		return -1;
	return 0;
}

int check_pairing(struct map_state *s, struct error *err)
{
	if (!check_enabled(s->in->rules, "pairing"))
		return 0;
	if (check_tags(s, err))
		return -1;
	if (!s->in->ao.path || strcmp(s->in->map_role, "diffuse"))
		return 0;
	if (check_aspect(s, err) || check_ao_plane(s, err))
		return -1;
	return check_coverage(s, err);
}
