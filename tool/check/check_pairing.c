/*
 * check_pairing.c - a map and its asset companions must fit together
 * (Secret #5, "make sure your AO and diffuse match"):
 *   - colour space tags fit the map's role (colour maps colour, data maps
 *     data or linear);
 *   - a diffuse map's AO has the same aspect (it may be lower resolution,
 *     Secret #4: "can be lower-res");
 *   - they share the UV layout.  When the mesh is known, the AO map must
 *     look like the mesh's own AO: its rank correlation with a quick bake
 *     over the covered texels (an AO map baked for another layout, flipped or
 *     from another mesh correlates near 0).  Without a mesh, the texels
 *     that hold content in each map (alpha, or what is not the border's
 *     background colour) must overlap, as intersection over union on the
 *     diffuse map's grid; a map filled edge to edge (a scan, a gutter
 *     dilated until islands meet) shows no layout and is not compared.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "check/checks.h"

static int check_tags(struct map_state *s, struct error *err)
{
	const struct color_config *cfg = s->in->color;
	const char *cs = s->tex.info.colorspace, *role = map_role_name(s->in->role);
	char canonical[64];
	struct error ignored = ERROR_INIT;
	int data, colour_role = !map_role_is_data(s->in->role);

	if (!s->tex.info.colorspace_tagged || !cs[0] || s->in->role == MAP_ROLE_NONE || s->in->role == MAP_NORMAL ||
	    rule_get(s->in->rules, P_PAIRING_COLORSPACE) <= 0 || !color_space_known(cfg, cs) ||
	    color_space_canonical(cfg, cs, canonical, sizeof(canonical), &ignored))
		return 0;
	data = color_space_is_data(cfg, cs);
	if (colour_role && data &&
	    !check_report(s, "pairing.colorspace", P_PAIRING_COLORSPACE, 0, 1, err,
			  "a %s map tagged '%s' (data): readers will not decode its colours", role, cs) &&
	    err->code)
		return -1;
	if (!colour_role && !data && strcmp(canonical, color_linear_space(cfg)) &&
	    !check_report(s, "pairing.colorspace", P_PAIRING_COLORSPACE, 1, 0, err,
			  "a%s %s map tagged '%s' (colour): it is data, readers that honour the tag will decode it",
			  strchr("aeiou", role[0]) ? "n" : "", role, cs) && err->code)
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

	if (isnan(min_agree) || !s->ao || strcmp(s->ao_source, "quick bake") == 0 || s->coverage)
		return 0;
	mine = malloc(n);
	theirs = malloc(n);
	if (!mine || !theirs) {
		error_set(err, ERR_NOMEM, "'%s': out of memory", s->in->display);
		goto cleanup;
	}
	if (s->alpha_used) {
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
	s->out->m.has_pairing_coverage = 1;
	s->out->m.pairing_coverage_iou = agree;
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

#define RANK_SAMPLES (1 << 16)	/* texels on a grid: plenty for a rank correlation */

struct ranked { float v; uint32_t i; };

static int compare_ranked(const void *a, const void *b)
{
	float x = ((const struct ranked *)a)->v, y = ((const struct ranked *)b)->v;

	return x < y ? -1 : x > y;
}

/* Ranks of v (ties get their mean rank) into rank. */
static void ranks(struct ranked *tmp, const float *v, double *rank, size_t n)
{
	size_t i, j, k;

	for (i = 0; i < n; i++) {
		tmp[i].v = v[i];
		tmp[i].i = (uint32_t)i;
	}
	qsort(tmp, n, sizeof(*tmp), compare_ranked);
	for (i = 0; i < n; i = j) {
		for (j = i + 1; j < n && tmp[j].v == tmp[i].v; j++)
			;
		for (k = i; k < j; k++)
			rank[tmp[k].i] = 0.5 * (double)(i + j - 1);
	}
}

/*
 * Spearman's rank correlation of a and b over masked texels (on a grid of
 * at most RANK_SAMPLES): two bakes of one layout agree in order even when
 * their distances and falloffs differ.  NaN when either is flat.
 */
static double rank_correlation(const float *a, const float *b, const uint8_t *mask, size_t n,
			       size_t *used, struct error *err)
{
	size_t i, m = 0, count = 0, step;
	float *va, *vb;
	double *ra, *rb, ma, sab = 0, saa = 0, sbb = 0, r = NAN;
	struct ranked *tmp;

	for (i = 0; i < n; i++)
		count += mask[i] && isfinite(a[i]) && isfinite(b[i]);
	step = count > RANK_SAMPLES ? (count + RANK_SAMPLES - 1) / RANK_SAMPLES : 1;
	va = malloc((count / step + 1) * sizeof(float));
	vb = malloc((count / step + 1) * sizeof(float));
	ra = malloc((count / step + 1) * sizeof(double));
	rb = malloc((count / step + 1) * sizeof(double));
	tmp = malloc((count / step + 1) * sizeof(*tmp));
	if (!va || !vb || !ra || !rb || !tmp) {
		error_set(err, ERR_NOMEM, "out of memory comparing AO maps");
		goto cleanup;
	}
	for (i = 0, count = 0; i < n; i++) {
		if (!mask[i] || !isfinite(a[i]) || !isfinite(b[i]))
			continue;
		if (count++ % step == 0) {
			va[m] = a[i];
			vb[m] = b[i];
			m++;
		}
	}
	*used = m;
	if (m < 2)
		goto cleanup;
	ranks(tmp, va, ra, m);
	ranks(tmp, vb, rb, m);
	ma = 0.5 * (double)(m - 1);	/* the mean rank */
	for (i = 0; i < m; i++) {
		sab += (ra[i] - ma) * (rb[i] - ma);
		saa += (ra[i] - ma) * (ra[i] - ma);
		sbb += (rb[i] - ma) * (rb[i] - ma);
	}
	if (saa > 0 && sbb > 0)
		r = sab / sqrt(saa * sbb);
cleanup:
	free(va);
	free(vb);
	free(ra);
	free(rb);
	free(tmp);
	return r;
}

static int check_ao_layout(struct map_state *s, struct error *err)
{
	double min_corr = rule_get(s->in->rules, P_PAIRING_MIN_LAYOUT_CORRELATION), r;
	size_t n = (size_t)s->w * (size_t)s->h, used;
	float *baked = NULL;
	struct finding *f;

	if (isnan(min_corr) || !s->ao || !s->coverage || strcmp(s->ao_source, "quick bake") == 0)
		return 0;
	if (check_quick_bake(s, &baked, err))
		return -1;
	used = 0;
	r = rank_correlation(s->ao, baked, s->mask, n, &used, err);
	free(baked);
	if (err->code)
		return -1;
	if (isnan(r)) {
		check_file_add_finding(s->out, "pairing.layout", SEV_INFO, NAN, min_corr,
				       "layout not compared: the AO map or the mesh's own AO is flat over the covered texels");
		return 0;
	}
	s->out->m.has_pairing_layout = 1;
	s->out->m.pairing_layout_r = r;
	s->out->m.pairing_layout_texels = used;
	if (r >= min_corr)
		return 0;
	f = check_report(s, "pairing.layout", P_PAIRING_MIN_LAYOUT_CORRELATION, r, min_corr, err,
			 "the AO map's rank correlation with the mesh's own AO is %.2f over %zu covered texel%s (limit %.2f): is it baked for another UV layout or mesh?",
			 r, used, used == 1 ? "" : "s", min_corr);
	return !f && err->code ? -1 : 0;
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
	if (!s->in->ao.path || (s->in->role != MAP_DIFFUSE))
		return 0;
	if (check_aspect(s, err) || check_ao_plane(s, err) || check_ao_layout(s, err))
		return -1;
	return check_coverage(s, err);
}
