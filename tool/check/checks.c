/*
 * checks.c - the check table and the per-map pipeline (see checks.h).
 *
 * Memory: the map is decoded in place, and once its mask, thumbnail and
 * cast numbers exist the image becomes its luminance in place, so an 8K
 * RGBA map peaks at its float image (1 GiB) plus a byte mask.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "scene/uv_raster.h"
#include "check/checks.h"
#include "check/measure.h"
#include "check/rounding_noise.h"

const struct check_def check_table[] = {
	{ "hygiene", check_hygiene },
	{ "histogram", check_histogram },
	{ "darkness", check_darkness },
	{ "normal_map", check_normal_map },
	{ "baked_ao", check_baked_ao },
	{ "sharpness", check_sharpness },
	{ "pairing", check_pairing },
	{ "layout", check_layout },
};
const int check_count = (int)(sizeof(check_table) / sizeof(check_table[0]));

#define THUMB_MAX_WIDTH 256

int check_enabled(const struct rule_values *v, const char *check)
{
	size_t n = strlen(check);
	int p;

	for (p = 0; p < RULE_NPARAMS; p++) {
		const char *key = rule_param_key((enum rule_param)p);
		size_t len = strlen(key);

		if (v->set[p] && v->value[p] > 0 && !strncmp(key, check, n) && key[n] == '.' &&
		    len > 9 && !strcmp(key + len - 9, ".severity"))
			return 1;
	}
	return 0;
}

struct finding *check_report(struct map_state *s, const char *name, enum rule_param limit,
			     double value, double threshold, struct error *err,
			     const char *fmt, ...)
{
	int sev = rule_severity(s->in->rules, name);
	struct finding *f;
	char msg[512];
	va_list ap;

	if (sev <= SEV_OFF)
		return NULL;
	va_start(ap, fmt);
	vsnprintf(msg, sizeof(msg), fmt, ap);
	va_end(ap);
	f = check_file_add_finding(s->out, name, (enum severity)sev, value, threshold, "%s", msg);
	if (!f) {
		error_set(err, ERR_NOMEM, "'%s': out of memory", s->in->display);
		return NULL;
	}
	rule_origin_format(s->in->rules, limit, f->rule, sizeof(f->rule));
	return f;
}

void check_region(struct finding *f, const struct bbox *b)
{
	if (!f || b->x0 > b->x1)
		return;
	f->has_region = 1;
	f->x0 = b->x0;
	f->y0 = b->y0;
	f->x1 = b->x1;
	f->y1 = b->y1;
}

/*
 * The dense regions: the map cut into cells (at most REGION_CELLS across,
 * at least 8 texels), a cell is dense when at least half of the texels
 * that matter in it are marked, and each 8-connected group of dense cells
 * is a region, boxed to its marked texels.  Half: a box then says "mostly
 * marked" and never reads less than 50% (the HTML report prints each
 * box's own share).
 */
#define REGION_CELLS 32

struct cell { size_t counted, marked; int label; };

static void flood(struct cell *c, int gw, int gh, int start, int label, int *stack)
{
	int top = 0;

	stack[top++] = start;
	c[start].label = label;
	while (top) {
		int k = stack[--top], cx = k % gw, cy = k / gw, dx, dy;

		for (dy = -1; dy <= 1; dy++)
			for (dx = -1; dx <= 1; dx++) {
				int nx = cx + dx, ny = cy + dy, q;

				if (nx < 0 || ny < 0 || nx >= gw || ny >= gh)
					continue;
				q = ny * gw + nx;
				if (c[q].label == -1) {
					c[q].label = label;
					stack[top++] = q;
				}
			}
	}
}

static int compare_regions(const void *a, const void *b)
{
	const struct finding_region *x = a, *y = b;

	return x->texels < y->texels ? 1 : x->texels > y->texels ? -1 : 0;
}

/* The texels that matter inside box b. */
static size_t counted_in(const struct map_state *s, int x0, int y0, int x1, int y1)
{
	size_t counted = 0;
	int y;

	for (y = y0; y <= y1; y++) {
		const uint8_t *row = s->mask + (size_t)y * (size_t)s->w;

		if (x1 >= x0)
			counted += check_count_nonzero(row + x0, (size_t)(x1 - x0 + 1));
	}
	return counted;
}

/* The texels marked(s, i, ctx) marks, as bytes (only texels that matter are asked). */
void check_regions(struct map_state *s, struct finding *f,
		   int (*marked)(const struct map_state *s, size_t i, const void *ctx), const void *ctx,
		   struct error *err)
{
	size_t i, n = (size_t)s->w * (size_t)s->h;
	uint8_t *hit;

	if (!f)
		return;
	hit = malloc(n);	/* marked() once per texel: it is the caller's test, maybe not cheap */
	if (!hit) {
		error_set(err, ERR_NOMEM, "'%s': out of memory", s->in->display);
		return;
	}
	for (i = 0; i < n; i++)
		hit[i] = s->mask[i] && marked(s, i, ctx);
	check_regions_marked(s, f, hit, err);
	free(hit);
}

void check_regions_marked(struct map_state *s, struct finding *f, const uint8_t *hit, struct error *err)
{
	int side = s->w > s->h ? s->w : s->h, cs = (side + REGION_CELLS - 1) / REGION_CELLS;
	int gw, gh, ncells, nlabels = 0, i, k, x, y;
	size_t all_marked = 0, in_box;
	struct cell *cells;
	int *stack;
	struct finding_region *found;
	struct bbox box;

	if (!f)
		return;
	cs = cs < 8 ? 8 : cs;
	gw = (s->w + cs - 1) / cs;
	gh = (s->h + cs - 1) / cs;
	ncells = gw * gh;
	cells = calloc((size_t)ncells, sizeof(*cells));
	stack = malloc((size_t)ncells * sizeof(*stack));
	found = calloc((size_t)ncells, sizeof(*found));
	if (!cells || !stack || !found) {
		error_set(err, ERR_NOMEM, "'%s': out of memory", s->in->display);
		goto cleanup;
	}
	bbox_init(&box);
	for (y = 0; y < s->h; y++) {
		struct cell *crow = &cells[(y / cs) * gw];
		const uint8_t *mrow = s->mask + (size_t)y * (size_t)s->w, *hrow = hit + (size_t)y * (size_t)s->w;
		int cx;

		/* a row of a cell at a time, its counts in registers, not one store per texel */
		for (cx = 0; cx < gw; cx++) {
			int x0 = cx * cs, xend = x0 + cs < s->w ? x0 + cs : s->w, first = -1, last = -1;
			size_t counted = check_count_nonzero(mrow + x0, (size_t)(xend - x0));
			size_t nmarked = check_count_nonzero(hrow + x0, (size_t)(xend - x0));

			for (x = x0; nmarked && x < xend && first < 0; x++)
				if (hrow[x])
					first = x;
			for (x = xend - 1; nmarked && x >= x0 && last < 0; x--)
				if (hrow[x])
					last = x;
			if (nmarked) {
				bbox_add(&box, first, y);
				bbox_add(&box, last, y);
			}
			crow[cx].counted += counted;
			crow[cx].marked += nmarked;
			all_marked += nmarked;
		}
	}
	if (!all_marked)
		goto cleanup;
	check_region(f, &box);
	f->region_texels = all_marked;
	in_box = counted_in(s, box.x0, box.y0, box.x1, box.y1);
	f->region_fraction = in_box ? (double)all_marked / (double)in_box : NAN;
	for (i = 0; i < ncells; i++)
		cells[i].label = cells[i].counted && 2 * cells[i].marked >= cells[i].counted ? -1 : -2;
	for (i = 0; i < ncells; i++)
		if (cells[i].label == -1)
			flood(cells, gw, gh, i, nlabels++, stack);
	for (k = 0; k < nlabels; k++) {
		found[k].x0 = found[k].y0 = 1 << 30;
		found[k].x1 = found[k].y1 = -1;
	}
	for (y = box.y0; nlabels && y <= box.y1; y++) {	/* every marked texel is inside the box */
		const struct cell *crow = &cells[(y / cs) * gw];
		const uint8_t *hrow = hit + (size_t)y * (size_t)s->w;
		int cx;

		/* a cell's run of the row at a time: one label, counted in registers */
		for (cx = box.x0 / cs; cx <= box.x1 / cs; cx++) {
			int label = crow[cx].label, x0 = cx * cs, xend = x0 + cs < s->w ? x0 + cs : s->w;
			int first = -1, last = -1;
			size_t texels = 0;
			struct finding_region *r;

			if (label < 0)
				continue;
			for (x = x0; x < xend; x++)
				if (hrow[x]) {
					texels++;
					first = first < 0 ? x : first;
					last = x;
				}
			if (!texels)
				continue;
			r = &found[label];
			r->texels += texels;
			r->x0 = first < r->x0 ? first : r->x0;
			r->y0 = y < r->y0 ? y : r->y0;
			r->x1 = last > r->x1 ? last : r->x1;
			r->y1 = y > r->y1 ? y : r->y1;
		}
	}
	qsort(found, (size_t)nlabels, sizeof(*found), compare_regions);
	f->nregions = nlabels < FINDING_REGIONS_MAX ? nlabels : FINDING_REGIONS_MAX;
	for (k = 0; k < f->nregions; k++) {
		struct finding_region *r = &found[k];
		size_t counted = counted_in(s, r->x0, r->y0, r->x1, r->y1);

		r->fraction = counted ? (double)r->texels / (double)counted : NAN;
		f->regions[k] = *r;
		f->regions_share += (double)r->texels / (double)all_marked;
	}
cleanup:
	free(cells);
	free(stack);
	free(found);
}

/* ---- decoding ------------------------------------------------------- */

/* What the texture loader needs to read and decode this map. */
static void texture_request_of(const struct map_state *s, struct texture_request *req, char *origin,
			       size_t origin_size)
{
	const struct check_input *in = s->in;
	const struct rule_origin *o = &in->rules->colorspace_origin;

	memset(req, 0, sizeof(*req));
	req->path = in->path;
	req->display = in->display;
	req->role = in->role;
	req->channel = in->channel;
	req->colorspace = in->colorspace;
	req->colorspace_from = in->colorspace_from ? in->colorspace_from : "--colorspace";
	if (in->rules->colorspace[0]) {
		snprintf(origin, origin_size, "%s:%d [rule %s]", o->file ? o->file : "?", o->line,
			 o->rule ? o->rule : "?");
		req->rules_colorspace = in->rules->colorspace;
		req->rules_colorspace_from = origin;
	}
	req->max_pixels = in->max_pixels;
	req->min_channels = in->role == MAP_NORMAL && in->channel < 0 ? 3 : 0;
	req->packing = in->packing;
	req->packing_from = in->packing_from;
}

/* Index of the alpha channel, or -1. */
static int alpha_channel(const struct map_state *s)
{
	if (s->in->channel >= 0)
		return -1;
	int c = texture_channels(&s->tex);	/* bytes or floats */

	if (s->tex.info.alpha_channel >= 0 && s->tex.info.alpha_channel < c)
		return s->tex.info.alpha_channel;
	if (c == 4 || c == 2)
		return c - 1;
	return -1;
}

/*
 * The map to linear (colour) or as stored (data).  With tables given, an
 * 8-bit map whose decode is a table per channel stays bytes when
 * keep_bytes is set, and *tabled says so (thumbnail_and_luminance_8bit()
 * then decodes as it goes); otherwise the tables give a colour map's
 * rounding floor (rounding_noise.h), from its bytes before they become
 * floats: a map with alpha, such as sergei's face.tga, goes this way.
 */
static int decode(struct map_state *s, float (*tables)[256], int keep_bytes, int *tabled,
		  struct error *err)
{
	struct texture_request req;
	char origin[200];
	int rc = 0;

	texture_request_of(s, &req, origin, sizeof(origin));
	if (tables)
		rc = texture_decode_tables(s->in->color, &req, &s->tex, tables, err);
	if (rc > 0 && !keep_bytes) {
		if (s->tex.is_color)
			s->rounding = rounding_noise_rgb8(s->tex.raw.data, (size_t)s->w * (size_t)s->h,
							  s->tex.raw.channels, alpha_channel(s),
							  (const float (*)[256])tables);
		rc = 0;
	}
	if (rc < 0 || (rc == 0 && texture_decode(s->in->color, &req, &s->tex, err)))
		return -1;
	if (tabled)
		*tabled = rc;
	snprintf(s->out->colorspace, sizeof(s->out->colorspace), "%s", s->tex.space);
	if (s->tex.note[0])
		check_file_add_finding(s->out, "decode", SEV_INFO, 0, 0, "%s", s->tex.note);
	return 0;
}

/*
 * Luminance (linear for colour maps, the channel mean for data maps),
 * written over the image in place (texel i's value lands at index i, never
 * past what is still to be read) and the buffer shrunk to one plane: the
 * image is not needed after this, and an 8K map never holds both.
 */
static void image_to_luminance(struct map_state *s)
{
	size_t i, n = (size_t)s->w * (size_t)s->h;
	int c = s->tex.img.channels;
	float *d = s->tex.img.data, *shrunk;

	for (i = 0; i < n; i++) {
		const float *p = d + i * (size_t)c;
		float v;

		if (c >= 3)
			v = s->tex.is_color ? luminance709(p[0], p[1], p[2]) : (p[0] + p[1] + p[2]) * (1.0f / 3.0f);
		else
			v = p[0];
		d[i] = v;
	}
	shrunk = realloc(d, n * sizeof(float));
	s->lum = shrunk ? shrunk : d;	/* a failed shrink keeps the larger block */
	s->tex.img.data = NULL;
	image_release(&s->tex.img);
}

/* ---- texels that matter --------------------------------------------- */

static int build_coverage(struct map_state *s, struct error *err)
{
	const struct mesh *m = s->in->mesh;
	struct uv_raster_options opt;
	struct uv_raster r = { 0 };
	struct error why = ERROR_INIT;

	if (!m || !m->corner_uvs)
		return 0;
	memset(&opt, 0, sizeof(opt));
	opt.width = s->w;
	opt.height = s->h;
	opt.supersample = 1;
	opt.tri_selected = s->in->tri_selected;
	s->coverage = malloc((size_t)s->w * (size_t)s->h);
	if (!s->coverage)
		return error_set(err, ERR_NOMEM, "'%s': out of memory", s->in->display);
	if (uv_raster_build(m, &opt, &r, &why) || uv_raster_coverage(&r, s->coverage)) {
		uv_raster_release(&r);
		/* the raster does not know the map: say which one it was for */
		return error_set(err, why.code ? why.code : ERR_INTERNAL, "'%s': UV coverage: %s",
				 s->in->display, why.msg);
	}
	uv_raster_release(&r);
	return 0;
}

static int build_mask(struct map_state *s, struct error *err)
{
	size_t i, n = (size_t)s->w * (size_t)s->h, kept = 0;
	int a = alpha_channel(s), c = s->tex.img.channels;

	s->mask = malloc(n);
	if (!s->mask)
		return error_set(err, ERR_NOMEM, "'%s': out of memory", s->in->display);
	s->alpha_used = 0;
	/* alpha is coverage only in colour maps; a data map's 4th channel is data */
	if (a >= 0 && s->tex.is_color)
		for (i = 0; i < n && !s->alpha_used; i++)
			s->alpha_used = s->tex.img.data[i * (size_t)c + (size_t)a] < 0.999f;
	if (!s->alpha_used && !s->coverage) {
		memset(s->mask, 1, n);
		kept = n;
	}
	for (i = 0; kept < n && i < n; i++) {	/* kept, a local: the byte stores may alias s */
		int keep = 1;

		if (s->alpha_used)
			keep = s->tex.img.data[i * (size_t)c + (size_t)a] > 0.5f;
		if (s->coverage)
			keep = keep && s->coverage[i];
		s->mask[i] = (uint8_t)keep;
		kept += (size_t)keep;
	}
	s->nmask = kept;
	if (s->nmask == 0) {
		check_file_add_finding(s->out, "coverage", SEV_INFO, 0, 0,
				       "no texel is opaque%s; every texel counted",
				       s->coverage ? " and covered by the mesh's UVs" : "");
		memset(s->mask, 1, n);
		s->nmask = n;
	}
	s->out->m.coverage = (double)s->nmask / (double)n;
	return 0;
}

/*
 * Metals have no diffuse: their base colour is the specular colour (glTF
 * 2.0, 3.9.2), so a diffuse map's metal texels (metalness >= 0.5 in the
 * asset's metalness map) are left out of the checks about diffuse
 * albedo.  Without a metalness map every texel that matters counts.
 */
static int build_albedo_mask(struct map_state *s, struct error *err)
{
	const struct check_companion *c = &s->in->metallic;
	struct check_measurements *m = &s->out->m;
	size_t i, n = (size_t)s->w * (size_t)s->h, metal = 0;
	struct error why = ERROR_INIT;
	float *plane = NULL;

	s->albedo_mask = s->mask;
	s->nalbedo = s->nmask;
	if (!c->path || s->in->role != MAP_DIFFUSE || !s->tex.is_color)
		return 0;
	if (check_read_companion(s, c, &plane, &why)) {
		if (why.code == ERR_NOMEM)
			return error_set(err, why.code, "%s", why.msg);
		/* the metalness map's own entry reports why it cannot be read */
		check_file_add_finding(s->out, "metal", SEV_INFO, NAN, CHECK_METAL_LEVEL,
				       "metalness not used (every texel counted as dielectric): %s", why.msg);
		return 0;
	}
	s->albedo_mask = malloc(n);
	if (!s->albedo_mask) {
		free(plane);
		s->albedo_mask = s->mask;
		return error_set(err, ERR_NOMEM, "'%s': out of memory", s->in->display);
	}
	s->nalbedo = 0;
	for (i = 0; i < n; i++) {
		int is_metal = s->mask[i] && plane[i] >= CHECK_METAL_LEVEL;

		metal += (size_t)is_metal;
		s->albedo_mask[i] = (uint8_t)(s->mask[i] && !is_metal);
		s->nalbedo += s->albedo_mask[i];
	}
	free(plane);
	m->has_metal = 1;
	m->metal_fraction = s->nmask ? (double)metal / (double)s->nmask : 0;
	snprintf(m->metal_source, sizeof(m->metal_source), "%s", c->source ? c->source : "metalness map");
	return 0;
}

/* ---- normal maps ---------------------------------------------------- */

/*
 * Decodes the normal map in place to packed xyz: v * 2 - 1 for files that
 * store 0..1 (integers, and floats that never go negative), as stored for
 * float files holding signed values.
 */
static void decode_normals(struct map_state *s)
{
	size_t i, n = (size_t)s->w * (size_t)s->h;
	int c = s->tex.img.channels, is_signed = 0;
	float *d = s->tex.img.data;

	if (s->tex.info.file_type == PIXEL_HALF || s->tex.info.file_type == PIXEL_FLOAT)
		for (i = 0; i < n * (size_t)c && !is_signed; i++)
			is_signed = d[i] < -0.01f;
	for (i = 0; i < n; i++) {
		const float *p = d + i * (size_t)c;
		float x = p[0], y = p[1], z = p[2];

		if (!is_signed) {
			x = 2.0f * x - 1.0f;
			y = 2.0f * y - 1.0f;
			z = 2.0f * z - 1.0f;
		}
		/* forward copy: the packed index never passes the strided one */
		d[3 * i] = x;
		d[3 * i + 1] = y;
		d[3 * i + 2] = z;
	}
	s->tex.img.channels = 3;
	s->normals = d;
}

/* ---- pictures ------------------------------------------------------- */

/* The thumbnail's sums to means, to display values (colour maps), clamped; frees count. */
static int finish_thumbnail(struct map_state *s, size_t *count, struct error *err)
{
	struct image *t = &s->out->thumbnail;
	int x, k;

	for (x = 0; x < s->tw * s->th; x++)
		for (k = 0; k < 3; k++)
			t->data[3 * x + k] /= (float)(count[x] ? count[x] : 1);
	free(count);
	if (s->tex.is_color &&
	    color_to_display(s->in->color, NULL, NULL, t->data, (size_t)s->tw * (size_t)s->th, 3, err))
		return -1;
	for (x = 0; x < s->tw * s->th * 3; x++)
		t->data[x] = t->data[x] < 0 ? 0 : t->data[x] > 1 ? 1 : t->data[x];
	return 0;
}

static int make_thumbnail(struct map_state *s, struct error *err)
{
	struct image *t = &s->out->thumbnail;
	size_t *count = NULL;
	int c = s->tex.img.channels, x, y, k;

	if (image_alloc(t, s->tw, s->th, 3, err))
		return -1;
	count = calloc((size_t)s->tw * (size_t)s->th, sizeof(*count));
	if (!count)
		return error_set(err, ERR_NOMEM, "'%s': out of memory", s->in->display);
	for (y = 0; y < s->h; y++) {
		int ty = s->thumb_y[y];
		const float *p = image_at(&s->tex.img, 0, y);

		for (x = 0; x < s->w;) {
			int tx = s->thumb_x[x], x0 = x;
			float *q = image_at(t, tx, ty);
			/* the run of texels of this thumbnail pixel, summed in registers in
			 * the same order as one q[k] += v per texel (the same floats) */
			float sum[3] = { q[0], q[1], q[2] };

			for (; x < s->w && s->thumb_x[x] == tx; x++, p += c)
				for (k = 0; k < 3; k++) {
					float v = p[c >= 3 ? k : 0];
					sum[k] += isfinite(v) ? v : 0.0f;
				}
			for (k = 0; k < 3; k++)
				q[k] = sum[k];
			count[(size_t)ty * (size_t)s->tw + (size_t)tx] += (size_t)(x - x0);
		}
	}
	return finish_thumbnail(s, count, err);
}

/*
 * One row of thumbnail_and_luminance_8bit() for a colour map of 3 or more
 * channels: the same floats in the same order, from locals the compiler
 * need not reload after each store (q, count, lum are distinct buffers).
 */
static void rgb_row_8bit(const int *restrict thumb_x, int w, float *restrict qrow, size_t *restrict count,
			 const unsigned char *restrict p, int c, const float tables[4][256], float *restrict lum)
{
	const float *r = tables[0], *g = tables[1], *b = tables[2];
	int x = 0;

	while (x < w) {
		int tx = thumb_x[x], x0 = x;
		float *q = qrow + 3 * (size_t)tx;
		float s0 = q[0], s1 = q[1], s2 = q[2];

		for (; x < w && thumb_x[x] == tx; x++, p += c) {
			float v0 = r[p[0]], v1 = g[p[1]], v2 = b[p[2]];

			s0 += v0;	/* table floats are finite */
			s1 += v1;
			s2 += v2;
			lum[x] = luminance709(v0, v1, v2);
		}
		q[0] = s0;
		q[1] = s1;
		q[2] = s2;
		count[tx] += (size_t)(x - x0);
	}
}

/*
 * An 8-bit map without alpha whose decode is a table per channel
 * (texture_decode_tables): its thumbnail and luminance straight from the
 * bytes, so its float image (48 MB for a 2K RGB map, written once and
 * read twice) never exists.  The same floats as decode(), make_thumbnail()
 * and image_to_luminance() in turn: each texel is its table's float, summed
 * in the same order, weighed by the same expression.
 */
static int thumbnail_and_luminance_8bit(struct map_state *s, const float tables[4][256], struct error *err)
{
	struct image *t = &s->out->thumbnail;
	const unsigned char *p = s->tex.raw.data;
	size_t *count = NULL, i = 0;
	int c = s->tex.raw.channels, x, y, k;
	const float *r = tables[0], *g = tables[c >= 3 ? 1 : 0], *b = tables[c >= 3 ? 2 : 0];

	if (image_alloc(t, s->tw, s->th, 3, err))
		return -1;
	count = calloc((size_t)s->tw * (size_t)s->th, sizeof(*count));
	s->lum = image_buffer_alloc((size_t)s->w * (size_t)s->h * sizeof(float), 0);
	if (!count || !s->lum) {
		free(count);
		return error_set(err, ERR_NOMEM, "'%s': out of memory", s->in->display);
	}
	for (y = 0; y < s->h; y++) {
		int ty = s->thumb_y[y];

		if (c >= 3 && s->tex.is_color) {	/* the common case, its tests out of the loop */
			rgb_row_8bit(s->thumb_x, s->w, image_at(t, 0, ty), count + (size_t)ty * (size_t)s->tw,
				     p, c, tables, s->lum + i);
			p += (size_t)s->w * (size_t)c;
			i += (size_t)s->w;
			continue;
		}
		for (x = 0; x < s->w;) {
			int tx = s->thumb_x[x], x0 = x;
			float *q = image_at(t, tx, ty);
			float sum[3] = { q[0], q[1], q[2] };

			for (; x < s->w && s->thumb_x[x] == tx; x++, p += c, i++) {
				float v[3] = { r[p[0]], g[p[c >= 3 ? 1 : 0]], b[p[c >= 3 ? 2 : 0]] };

				for (k = 0; k < 3; k++)
					sum[k] += v[k];	/* table floats are finite */
				if (c >= 3)
					s->lum[i] = s->tex.is_color ? luminance709(v[0], v[1], v[2]) :
						    (v[0] + v[1] + v[2]) * (1.0f / 3.0f);
				else
					s->lum[i] = v[0];
			}
			for (k = 0; k < 3; k++)
				q[k] = sum[k];
			count[(size_t)ty * (size_t)s->tw + (size_t)tx] += (size_t)(x - x0);
		}
	}
	/* a pass over the bytes only the sharpness check reads (check_sharpness.c) */
	if (s->tex.is_color && check_enabled(s->in->rules, "sharpness"))
		s->rounding = rounding_noise_rgb8(s->tex.raw.data, (size_t)s->w * (size_t)s->h, c, -1, tables);
	image_u8_release(&s->tex.raw);
	return finish_thumbnail(s, count, err);
}

/* Heat sums to fractions of each thumbnail pixel's texels. */
static int make_heatmap(struct map_state *s, struct error *err)
{
	int *cols, *rows, x, y;
	struct image *hm = &s->out->heatmap;

	if (image_alloc(hm, s->tw, s->th, 1, err))
		return -1;
	cols = calloc((size_t)s->tw, sizeof(int));
	rows = calloc((size_t)s->th, sizeof(int));
	if (!cols || !rows) {
		free(cols);
		free(rows);
		return error_set(err, ERR_NOMEM, "'%s': out of memory", s->in->display);
	}
	for (x = 0; x < s->w; x++)
		cols[(long long)x * s->tw / s->w]++;
	for (y = 0; y < s->h; y++)
		rows[(long long)y * s->th / s->h]++;
	for (y = 0; y < s->th; y++) {
		for (x = 0; x < s->tw; x++) {
			size_t i = (size_t)y * (size_t)s->tw + (size_t)x;
			int texels = cols[x] * rows[y];
			float v = s->heat[i] / (float)(texels > 0 ? texels : 1);
			hm->data[i] = v > 1.0f ? 1.0f : v;
		}
	}
	free(cols);
	free(rows);
	return 0;
}

/* The share of the texels that matter that some finding marked (the HTML report's "where it fails"). */
static void count_flagged(struct map_state *s)
{
	size_t n = (size_t)s->w * (size_t)s->h, flagged, all;

	/* flagged[] holds 0 or 1 (check_heat, check_darkness): its sum is its count of non-zero bytes */
	all = check_count_nonzero(s->flagged, n);
	flagged = check_count_nonzero_both(s->flagged, s->mask, n);
	s->out->m.flagged_fraction = s->nmask ? (double)flagged / (double)s->nmask : 0;
	s->out->m.flagged_map_fraction = n ? (double)all / (double)n : 0;
}

/* ---- the pipeline --------------------------------------------------- */

static int read_map(struct map_state *s, struct error *err)
{
	struct texture_request req;
	char origin[200];

	texture_request_of(s, &req, origin, sizeof(origin));
	if (texture_read_stored(&req, &s->tex, err))	/* an 8-bit map stays bytes until decode() */
		return -1;
	s->w = texture_width(&s->tex);
	s->h = texture_height(&s->tex);
	s->out->width = s->w;
	s->out->height = s->h;
	s->out->channels = s->tex.info.channels;
	s->out->bits = s->tex.info.bits_per_sample;
	return 0;
}

static void release_state(struct map_state *s)
{
	texture_release(&s->tex);
	free(s->lum);
	if (s->albedo_mask != s->mask)
		free(s->albedo_mask);
	free(s->mask);
	free(s->flagged);
	free(s->coverage);
	free(s->ao);
	free(s->heat);
	free(s->thumb_x);
	free(s->thumb_y);
	s->thumb_x = s->thumb_y = NULL;
	s->lum = s->ao = s->heat = s->normals = NULL;
	s->mask = s->coverage = s->albedo_mask = s->flagged = NULL;
}

/*
 * Why nothing checks the map ("" when something does), and the finding
 * that says so: a map never passes silently (docs/check.md, "Not checked").
 */
static int report_unchecked(const struct check_input *in, struct check_file *out, struct error *err)
{
	int sev = rule_severity(in->rules, "unchecked");
	char words[16][32], list[300] = "";
	int i, n;
	size_t used = 0;
	struct finding *f;

	if (sev <= SEV_OFF)
		return 0;
	out->unchecked = 1;
	if (in->role != MAP_ROLE_NONE) {
		f = check_file_add_finding(out, "unchecked", (enum severity)sev, NAN, NAN,
					   "not checked: no rule selects this %s map; add a [rule] for it (docs/rules.md)",
					   map_role_name(in->role));
	} else {
		n = rules_name_words(in->display, words, 16);
		for (i = 0; i < n && used + 1 < sizeof(list); i++) {
			int k = snprintf(list + used, sizeof(list) - used, "%s%s", i ? " " : "", words[i]);

			if (k < 0)
				break;
			used += (size_t)k;
		}
		f = check_file_add_finding(out, "unchecked", (enum severity)sev, NAN, NAN,
					   "not checked: no map role (no .asset or MTL names it, and no [role] matches the words of its name: %s); name it in an .asset or add a word to a [role] (docs/check.md, \"Not checked\")",
					   n ? list : "none");
	}
	if (!f)
		return error_set(err, ERR_NOMEM, "'%s': out of memory", in->display);
	rule_origin_format(in->rules, P_UNCHECKED_SEVERITY, f->rule, sizeof(f->rule));
	return 0;
}

int check_map(const struct check_input *in, struct check_file *out, struct error *err)
{
	struct map_state s;
	float tables[4][256];
	int i, rc = -1, bytes_only, floor_only, tabled = 0;

	memset(&s, 0, sizeof(s));
	s.in = in;
	s.out = out;
	snprintf(out->role, sizeof(out->role), "%s", in->role != MAP_ROLE_NONE ? map_role_name(in->role) : "");
	snprintf(out->material_role, sizeof(out->material_role), "%s",
		 in->material_role != MATERIAL_ROLE_NONE ? material_role_name(in->material_role) : "");
	if (in->note && in->note[0] &&
	    !check_file_add_finding(out, "mesh", SEV_INFO, NAN, NAN, "%s", in->note)) {
		error_set(err, ERR_NOMEM, "'%s': out of memory", in->display);
		goto cleanup;
	}
	if (in->nrules == 0) {	/* nothing at all applies: not even read */
		rc = report_unchecked(in, out, err);
		goto cleanup;
	}
	if (read_map(&s, err))
		goto cleanup;
	s.tw = s.w < THUMB_MAX_WIDTH ? s.w : THUMB_MAX_WIDTH;
	s.th = (int)((long long)s.h * s.tw / s.w);
	if (s.th < 1)
		s.th = 1;
	s.heat = calloc((size_t)s.tw * (size_t)s.th, sizeof(float));
	s.flagged = calloc((size_t)s.w * (size_t)s.h, 1);
	s.thumb_x = malloc((size_t)s.w * sizeof(int));
	s.thumb_y = malloc((size_t)s.h * sizeof(int));
	if (!s.heat || !s.flagged || !s.thumb_x || !s.thumb_y) {
		error_set(err, ERR_NOMEM, "'%s': out of memory", in->display);
		goto cleanup;
	}
	for (i = 0; i < s.w; i++)	/* the thumbnail cell of a texel, once, not a division per texel */
		s.thumb_x[i] = (int)((long long)i * s.tw / s.w);
	for (i = 0; i < s.h; i++)
		s.thumb_y[i] = (int)((long long)i * s.th / s.h);
	if (check_hygiene(&s, err))
		goto cleanup;
	if (in->role == MAP_ROLE_NONE) {	/* not checked: hygiene only */
		rc = report_unchecked(in, out, err);
		goto cleanup;
	}
	/*
	 * No alpha, no normals, no cast: the bytes suffice
	 * (thumbnail_and_luminance_8bit).  Else an 8-bit map the sharpness
	 * check reads takes its rounding floor from the bytes (decode).
	 */
	bytes_only = s.tex.raw.data && alpha_channel(&s) < 0 && in->role != MAP_NORMAL && !in->rig;
	floor_only = !bytes_only && s.tex.raw.data && in->role != MAP_NORMAL &&
		     check_enabled(in->rules, "sharpness");
	if (decode(&s, bytes_only || floor_only ? tables : NULL, bytes_only, &tabled, err) ||
	    build_coverage(&s, err) || build_mask(&s, err) || build_albedo_mask(&s, err))
		goto cleanup;
	if (bytes_only && tabled) {
		if (thumbnail_and_luminance_8bit(&s, (const float (*)[256])tables, err))
			goto cleanup;
	} else {
		if (make_thumbnail(&s, err))
			goto cleanup;
		if (in->rig && s.tex.is_color && check_cast_measure(&s, err))
			goto cleanup;
		if (in->role == MAP_NORMAL && s.tex.img.channels >= 3)
			decode_normals(&s);
		else
			image_to_luminance(&s);
	}
	for (i = 0; i < check_count; i++) {
		if (check_table[i].run == check_hygiene)
			continue;	/* ran on the raw values */
		if (check_table[i].run(&s, err))
			goto cleanup;
	}
	if (make_heatmap(&s, err))
		goto cleanup;
	count_flagged(&s);
	rc = 0;
cleanup:
	release_state(&s);
	return rc;
}
