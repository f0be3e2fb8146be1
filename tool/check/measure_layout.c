/*
 * measure_layout.c - does a map belong to a UV layout, and which way up?
 * (measure.h).  One grid at a time (the caller reduces the map to a few
 * square grids over the UV square); on each, the map is read as given,
 * mirrored in u, in v and in both, while the layout never moves, so every
 * reading is judged by the same islands, borders and seams.
 *
 * The terms, each an effect size near 0 for a map unrelated to the layout:
 *   islands  how much the map's colour and detail tell island texels from
 *            background texels (at least FAR_TEXELS from every island):
 *            their mutual information over the groups' entropy (Theil's
 *            uncertainty coefficient);
 *   borders  2 AUC - 1 of the detail (gradient magnitude over the
 *            channels) on the island borders against the texels at least
 *            two texels from any border; AUC is the Mann-Whitney
 *            probability that a border texel reads higher (ties half);
 *   seams    2 w - 1, w the share of seam sample pairs whose two sides read
 *            closer than each side reads from points as far away in the
 *            other directions;
 *   bake     Pearson's r of the map's and the bake's ranks over the islands.
 *
 * What a term reads by chance depends on the map (a map whose edges differ
 * from its middle "fits" any layout with margins a little) and on the
 * layout, so each term is taken against its chance level: its mean over
 * the map turned by 90 degrees (transposed, in its four flips, each at four
 * nudges of 0 or 1/16 of the grid), readings that keep the map's own
 * structure, its edges at the edges and its symmetries, but put nothing
 * where the layout needs it.  measure_layout_fit() combines the grids: per
 * reading, each term's excess over chance averaged over the grids, then
 * the median over the terms, so one term that fits by coincidence (a
 * symmetric map on mirrored seams) cannot carry a reading alone.
 *
 * Ranks and quantile levels come from one histogram of each plane (65536
 * steps between its least and greatest value; values in one step tie), and
 * every reading is one pass over the grid that fills the groups'
 * histograms: no sorting, and the result is the same on every run.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "check/measure.h"

/*
 * A way of reading the map: layout texel (x, y) reads map texel
 * flip(transpose(x, y)) + (dx, dy), wrapping around.  The four readings
 * the check reports are flips alone; the transposed ones measure chance.
 */
struct reading { int flip, dx, dy, transpose; };

static size_t read_index(const struct reading *r, int x, int y, int g)
{
	if (r->transpose) {
		int t = x;
		x = y;
		y = t;
	}
	if (r->flip & LAYOUT_FLIP_U)
		x = g - 1 - x;
	if (r->flip & LAYOUT_FLIP_V)
		y = g - 1 - y;
	/* 0 <= dx, dy < g: one subtraction wraps */
	x += r->dx;
	y += r->dy;
	x -= x >= g ? g : 0;
	y -= y >= g ? g : 0;
	return (size_t)y * (size_t)g + (size_t)x;
}

/*
 * Bilinear sample of the map (c channels interleaved, texel centres at
 * i + 0.5) at layout point (x, y) through reading r, into out[0..c).
 */
static void sample_read(const float *p, int g, int c, const struct reading *r, double x, double y,
			double *out)
{
	const float *a, *b, *d, *e;
	int x0, y0, x1, y1, k;
	double fx, fy;

	if (r->transpose) {
		double t = x;
		x = y;
		y = t;
	}
	if (r->flip & LAYOUT_FLIP_U)
		x = g - x;
	if (r->flip & LAYOUT_FLIP_V)
		y = g - y;
	/* clamp at the map's edges, then shift with wrap-around */
	x = x - 0.5 < 0 ? 0 : x - 0.5 > g - 1 ? g - 1 : x - 0.5;
	y = y - 0.5 < 0 ? 0 : y - 0.5 > g - 1 ? g - 1 : y - 0.5;
	x0 = (int)x;
	y0 = (int)y;
	fx = x - x0;
	fy = y - y0;
	x1 = (x0 + 1 < g ? x0 + 1 : x0) + r->dx;
	y1 = (y0 + 1 < g ? y0 + 1 : y0) + r->dy;
	x0 += r->dx;
	y0 += r->dy;
	x0 -= x0 >= g ? g : 0;
	y0 -= y0 >= g ? g : 0;
	x1 -= x1 >= g ? g : 0;
	y1 -= y1 >= g ? g : 0;
	a = p + ((size_t)y0 * g + x0) * c;
	b = p + ((size_t)y0 * g + x1) * c;
	d = p + ((size_t)y1 * g + x0) * c;
	e = p + ((size_t)y1 * g + x1) * c;
	for (k = 0; k < c; k++)
		out[k] = (1 - fy) * ((1 - fx) * a[k] + fx * b[k]) + fy * ((1 - fx) * d[k] + fx * e[k]);
}

static double l1(const double *a, const double *b, int c)
{
	double s = 0.0;
	int k;

	for (k = 0; k < c; k++)
		s += fabs(a[k] - b[k]);
	return s;
}

/* Gradient magnitude over all channels (central differences, clamped borders). */
static void detail_plane(const float *p, int g, int c, float *d)
{
	int x, y, k;

	for (y = 0; y < g; y++) {
		const float *up = p + (size_t)(y > 0 ? y - 1 : y) * g * c;
		const float *dn = p + (size_t)(y + 1 < g ? y + 1 : y) * g * c;
		const float *row = p + (size_t)y * g * c;

		for (x = 0; x < g; x++) {
			float s = 0.0f;

			for (k = 0; k < c; k++) {
				float gx = row[(x + 1 < g ? x + 1 : x) * c + k] - row[(x > 0 ? x - 1 : x) * c + k];
				float gy = dn[x * c + k] - up[x * c + k];

				s += gx * gx + gy * gy;
			}
			d[(size_t)y * g + x] = sqrtf(s);
		}
	}
}

#define STEPS 65536

/*
 * Mid-ranks of v[i * stride] (i < n) as fractions 0..1, from a histogram
 * of STEPS steps between the least and greatest value (values in one step
 * tie; a constant plane ranks 0.5 everywhere).  hist holds STEPS counts.
 */
static void ranks_of(const float *v, size_t n, size_t stride, uint32_t *hist, float *rank)
{
	float lo = v[0], hi = v[0];
	double scale;
	uint32_t below = 0;
	size_t i;
	int q;

	for (i = 1; i < n; i++) {
		lo = v[i * stride] < lo ? v[i * stride] : lo;
		hi = v[i * stride] > hi ? v[i * stride] : hi;
	}
	if (!(hi > lo)) {
		for (i = 0; i < n; i++)
			rank[i] = 0.5f;
		return;
	}
	scale = (STEPS - 1) / ((double)hi - lo);
	memset(hist, 0, STEPS * sizeof(*hist));
	for (i = 0; i < n; i++)
		hist[(int)((v[i * stride] - lo) * scale)]++;
	/* each step's count becomes twice its mid-rank: 2 * (texels below) + (texels in it) */
	for (q = 0; q < STEPS; q++) {
		uint32_t c = hist[q];

		hist[q] = 2 * below + c;
		below += c;
	}
	for (i = 0; i < n; i++)
		rank[i] = (float)(0.5 * hist[(int)((v[i * stride] - lo) * scale)] / (double)n);
}

/* Quantile level 0..levels-1 of every texel, from its mid-rank. */
static void levels_of(const float *rank, size_t n, int levels, uint8_t *level)
{
	size_t i;

	for (i = 0; i < n; i++) {
		int l = (int)(rank[i] * levels);

		level[i] = (uint8_t)(l < levels ? l : levels - 1);
	}
}

/* Distance (8-connected steps, capped at 255) of every texel to the nearest covered one. */
static void distance_outside(const uint8_t *cov, int g, uint8_t *dist)
{
	size_t i, n = (size_t)g * (size_t)g;
	int x, y, pass;

	for (i = 0; i < n; i++)
		dist[i] = cov[i] ? 0 : 255;
	/* two-pass chamfer transform with unit weights (chessboard distance) */
	for (pass = 0; pass < 2; pass++) {
		for (y = pass ? g - 1 : 0; pass ? y >= 0 : y < g; y += pass ? -1 : 1) {
			for (x = pass ? g - 1 : 0; pass ? x >= 0 : x < g; x += pass ? -1 : 1) {
				size_t k = (size_t)y * g + x;
				int dy, dx, best = dist[k];

				for (dy = -1; dy <= 1; dy++)
					for (dx = -1; dx <= 1; dx++) {
						int xx = x + dx, yy = y + dy;

						if ((dy || dx) && xx >= 0 && yy >= 0 && xx < g && yy < g &&
						    dist[(size_t)yy * g + xx] + 1 < best)
							best = dist[(size_t)yy * g + xx] + 1;
					}
				dist[k] = (uint8_t)best;
			}
		}
	}
}

/*
 * Texels this far from every island are background: the gutter next to an
 * island may hold its dilated or painted-over border (sergei's painted
 * skin runs 2 to 6 texels past its islands at 256 across).
 */
#define FAR_TEXELS 4

/*
 * Per texel, two groups: islands (1 covered, 2 background, 0 between) in
 * the low bits, borders (1 on a border: a texel whose 8-neighbourhood holds
 * both covered and uncovered texels; 2 at least two texels from every
 * border; 0 next to one) in the high bits.
 */
static void layout_groups(const uint8_t *cov, const uint8_t *dist, int g, uint8_t *group)
{
	int x, y, dx, dy;

	for (y = 0; y < g; y++)
		for (x = 0; x < g; x++) {
			size_t k = (size_t)y * g + x;
			int in = 0, out = 0;

			for (dy = -1; dy <= 1; dy++)
				for (dx = -1; dx <= 1; dx++) {
					int xx = x + dx, yy = y + dy;

					if (xx >= 0 && yy >= 0 && xx < g && yy < g) {
						in |= cov[(size_t)yy * g + xx] != 0;
						out |= cov[(size_t)yy * g + xx] == 0;
					}
				}
			group[k] = (uint8_t)(cov[k] ? 1 : dist[k] >= FAR_TEXELS ? 2 : 0);
			group[k] |= (uint8_t)((in && out ? 1 : 2) << 2);
		}
	/* texels next to a border are in neither border group */
	for (y = 0; y < g; y++)
		for (x = 0; x < g; x++) {
			size_t k = (size_t)y * g + x;

			if ((group[k] >> 2) != 2)
				continue;
			for (dy = -1; dy <= 1; dy++)
				for (dx = -1; dx <= 1; dx++) {
					int xx = x + dx, yy = y + dy;

					if (xx >= 0 && yy >= 0 && xx < g && yy < g &&
					    (group[(size_t)yy * g + xx] >> 2) == 1)
						group[k] = (uint8_t)(group[k] & 3);
				}
		}
}

/* Quantile levels per channel (3 channels: 4^3 colours; 1 channel: 8 values), times 4 of detail. */
#define DETAIL_LEVELS 4
#define MAX_BINS (4 * 4 * 4 * DETAIL_LEVELS)
/* Detail levels the border AUC compares (ties within a level count half). */
#define AUC_LEVELS 256
/* One bin holding more than this share of the texels: nothing to tell groups by. */
#define UNIFORM_SHARE 0.9
/* The chance readings: 4 flips of the transposed map, each at 4 nudges. */
#define CHANCE_READINGS 8

struct layout_work {
	const struct layout_input *in;
	uint16_t *bin;			/* colour and detail bin of each map texel */
	int nbins;
	uint8_t *dlevel;		/* AUC_LEVELS detail level of each map texel */
	uint8_t *group;			/* layout_groups() */
	float *map_rank, *bake_rank;	/* bake_rank < 0 off the islands; NULL without a bake */
};

/* Theil's uncertainty coefficient of the groups given the bins: MI / H(group). */
static double group_information(const uint32_t count[2][MAX_BINS], int nbins)
{
	double n1 = 0, n2 = 0, total, mi = 0.0, p1, p2, top = 0;
	int b, k;

	for (b = 0; b < nbins; b++) {
		n1 += count[0][b];
		n2 += count[1][b];
		if (count[0][b] + count[1][b] > top)
			top = count[0][b] + count[1][b];
	}
	total = n1 + n2;
	/* a map that is one colour almost everywhere has nothing to tell the groups by */
	if (!n1 || !n2 || top > UNIFORM_SHARE * total)
		return NAN;
	p1 = n1 / total;
	p2 = n2 / total;
	for (b = 0; b < nbins; b++) {
		double pb = (count[0][b] + count[1][b]) / total;

		for (k = 0; k < 2; k++) {
			double pj = count[k][b] / total;

			if (pj > 0)
				mi += pj * log(pj / (pb * (k ? p2 : p1)));
		}
	}
	return mi / (-p1 * log(p1) - p2 * log(p2));
}

/* 2 AUC - 1 from two histograms of levels. */
static double auc_effect(const uint32_t count[2][AUC_LEVELS])
{
	double n1 = 0, n2 = 0, below = 0, wins = 0;
	int l;

	for (l = 0; l < AUC_LEVELS; l++) {
		wins += count[0][l] * (below + 0.5 * count[1][l]);
		below += count[1][l];
		n1 += count[0][l];
		n2 += count[1][l];
	}
	return n1 && n2 ? 2.0 * wins / (n1 * n2) - 1.0 : NAN;
}

/* Is (x, y) on the grid (texel units)? */
static int on_grid(double x, double y, int g)
{
	return x >= 0.0 && y >= 0.0 && x <= g && y <= g;
}

/*
 * Seam agreement through reading r: each seam sample pair wins when its
 * two sides read closer (L1 over the channels) than each side reads from
 * the points as far from it as its partner in the three other directions
 * (-d, and d turned either way), so a smooth map cannot win just because
 * the two sides of a slit lie close together.  2 * wins / pairs - 1 over
 * the pairs that decide (a tie, where a flat map reads the same everywhere,
 * says nothing): 0 for a map unrelated to the seams, 1 when every seam
 * closes.  NAN with fewer than 8 deciding pairs.
 */
#define SEAM_PAIRS 1024

static double seam_term(const struct layout_input *in, const struct reading *r)
{
	const int g = in->w, c = in->channels;
	double wins = 0.0;
	size_t i, used = 0;

	/* at most SEAM_PAIRS pairs, evenly through the list: plenty for a share of wins */
	size_t step = in->nseam_pairs > SEAM_PAIRS ? (in->nseam_pairs + SEAM_PAIRS - 1) / SEAM_PAIRS : 1;

	for (i = 0; i < in->nseam_pairs; i += step) {
		const float *q = in->seam_xy + 4 * i;
		double dx = q[2] - q[0], dy = q[3] - q[1], a[3], b[3], o[3], near = 0.0, pair;
		double cx[6], cy[6];
		int k, m = 0;

		sample_read(in->map, g, c, r, q[0], q[1], a);
		sample_read(in->map, g, c, r, q[2], q[3], b);
		/* around side 0: -d, and d turned left and right; the same around side 1 */
		cx[0] = q[0] - dx; cy[0] = q[1] - dy;
		cx[1] = q[0] - dy; cy[1] = q[1] + dx;
		cx[2] = q[0] + dy; cy[2] = q[1] - dx;
		cx[3] = q[2] + dx; cy[3] = q[3] + dy;
		cx[4] = q[2] + dy; cy[4] = q[3] - dx;
		cx[5] = q[2] - dy; cy[5] = q[3] + dx;
		for (k = 0; k < 6; k++) {
			if (!on_grid(cx[k], cy[k], g))
				continue;
			sample_read(in->map, g, c, r, cx[k], cy[k], o);
			near += l1(k < 3 ? a : b, o, c);
			m++;
		}
		pair = l1(a, b, c);
		/* a tie (both sides and their surroundings alike: a flat map) says nothing */
		if (!m || pair == near / m)
			continue;
		wins += pair < near / m;
		used++;
	}
	return used < 8 ? NAN : 2.0 * wins / (double)used - 1.0;
}

/* Every term of reading r: one pass over the layout fills the groups' histograms. */
static void measure_reading(const struct layout_work *k, const struct reading *r, double *t)
{
	const struct layout_input *in = k->in;
	const int g = in->w;
	uint32_t islands[2][MAX_BINS], borders[2][AUC_LEVELS];
	double sa = 0, sb = 0, sab = 0, saa = 0, sbb = 0, m = 0;
	int x, y;

	memset(islands, 0, sizeof(islands));
	memset(borders, 0, sizeof(borders));
	for (y = 0; y < g; y++)
		for (x = 0; x < g; x++) {
			size_t l = (size_t)y * g + x, j = read_index(r, x, y, g);
			int gi = k->group[l] & 3, gb = k->group[l] >> 2;

			if (gi)
				islands[gi - 1][k->bin[j]]++;
			if (gb)
				borders[gb - 1][k->dlevel[j]]++;
			if (k->bake_rank && k->bake_rank[l] >= 0) {
				double a = k->map_rank[j], b = k->bake_rank[l];

				sa += a;
				sb += b;
				sab += a * b;
				saa += a * a;
				sbb += b * b;
				m++;
			}
		}
	t[LAYOUT_ISLANDS] = group_information(islands, k->nbins);
	t[LAYOUT_BORDERS] = auc_effect(borders);
	t[LAYOUT_SEAMS] = seam_term(in, r);
	t[LAYOUT_BAKE] = NAN;
	if (m >= 16) {
		double cab = sab - sa * sb / m, caa = saa - sa * sa / m, cbb = sbb - sb * sb / m;

		if (caa > 0 && cbb > 0)
			t[LAYOUT_BAKE] = cab / sqrt(caa * cbb);
	}
}

/*
 * A map that holds one value (within 2/255 per channel of the channels'
 * medians) over more than UNIFORM_SHARE of the grid: a black emissive map,
 * a flat roughness map; it shows no layout to compare with.
 */
static int nearly_uniform(const struct layout_input *in, const float *rank)
{
	size_t n = (size_t)in->w * (size_t)in->w, i, close = 0;
	float median[3];
	int c;

	for (c = 0; c < in->channels; c++) {
		const float *rk = rank + (size_t)c * n;
		float best = 2.0f;

		/* the texel whose rank is nearest one half holds the median */
		median[c] = in->map[c];
		for (i = 0; i < n; i++)
			if (fabsf(rk[i] - 0.5f) < best) {
				best = fabsf(rk[i] - 0.5f);
				median[c] = in->map[i * (size_t)in->channels + (size_t)c];
			}
	}
	for (i = 0; i < n; i++) {
		int near = 1;

		for (c = 0; c < in->channels; c++)
			near = near && fabsf(in->map[i * (size_t)in->channels + (size_t)c] - median[c]) <= 2.0f / 255.0f;
		close += (size_t)near;
	}
	return close > UNIFORM_SHARE * (double)n;
}

static void set_unmeasured(struct layout_grid_result *out)
{
	int f, t;

	for (t = 0; t < LAYOUT_NTERMS; t++) {
		out->chance[t] = NAN;
		for (f = 0; f < LAYOUT_NREADINGS; f++)
			out->term[f][t] = NAN;
	}
}

int measure_layout_grid(const struct layout_input *in, struct layout_grid_result *out, struct error *err)
{
	const int g = in->w;
	size_t n = (size_t)g * (size_t)g, i;
	struct layout_work k;
	uint32_t *hist = NULL;
	float *rank = NULL, *detail = NULL;
	uint8_t *level = NULL, *dist = NULL;
	int f, t, c, levels = in->channels >= 3 ? 4 : 8, rc = -1;

	memset(out, 0, sizeof(*out));
	memset(&k, 0, sizeof(k));
	k.in = in;
	if (in->w < 16 || in->w != in->h)
		return error_set(err, ERR_INVALID, "the layout grid must be square and at least 16x16 (%dx%d)",
				 in->w, in->h);
	if (in->channels < 1 || in->channels > 3)
		return error_set(err, ERR_INVALID, "the map must have 1 to 3 channels (%d)", in->channels);
	for (i = 0; i < n * (size_t)in->channels; i++)
		if (!isfinite(in->map[i]))
			return error_set(err, ERR_FORMAT, "the map holds NaN or Inf");
	hist = malloc(STEPS * sizeof(uint32_t));
	rank = malloc(3 * n * sizeof(float));
	detail = malloc(n * sizeof(float));
	level = malloc(n);
	dist = malloc(n);
	k.bin = malloc(n * sizeof(uint16_t));
	k.dlevel = malloc(n);
	k.group = malloc(n);
	k.map_rank = malloc(n * sizeof(float));
	if (in->bake)
		k.bake_rank = malloc(n * sizeof(float));
	if (!hist || !rank || !detail || !level || !dist || !k.bin || !k.dlevel || !k.group || !k.map_rank ||
	    (in->bake && !k.bake_rank)) {
		error_set(err, ERR_NOMEM, "out of memory measuring the UV layout");
		goto cleanup;
	}
	for (c = 0; c < in->channels; c++)
		ranks_of(in->map + c, n, (size_t)in->channels, hist, rank + (size_t)c * n);
	if (nearly_uniform(in, rank)) {
		set_unmeasured(out);
		out->uniform = 1;
		rc = 0;
		goto cleanup;
	}
	/* the bins: colour (or value) levels, then detail levels */
	memset(k.bin, 0, n * sizeof(*k.bin));
	k.nbins = DETAIL_LEVELS;
	for (c = 0; c < in->channels; c++) {
		levels_of(rank + (size_t)c * n, n, levels, level);
		for (i = 0; i < n; i++)
			k.bin[i] = (uint16_t)(k.bin[i] * levels + level[i]);
		k.nbins *= levels;
	}
	detail_plane(in->map, g, in->channels, detail);
	ranks_of(detail, n, 1, hist, rank);
	levels_of(rank, n, DETAIL_LEVELS, level);
	for (i = 0; i < n; i++)
		k.bin[i] = (uint16_t)(k.bin[i] * DETAIL_LEVELS + level[i]);
	levels_of(rank, n, AUC_LEVELS, k.dlevel);
	/* the bake is compared with the channels' mean */
	if (in->bake) {
		for (i = 0; i < n; i++) {
			double sum = 0.0;

			for (c = 0; c < in->channels; c++)
				sum += in->map[i * (size_t)in->channels + (size_t)c];
			detail[i] = (float)(sum / in->channels);
		}
		ranks_of(detail, n, 1, hist, k.map_rank);
		/* the bake's ranks over the islands only */
		for (i = 0, c = 0; i < n; i++)
			if (in->coverage[i] && isfinite(in->bake[i]))
				detail[c++] = in->bake[i];
		if (c > 0)
			ranks_of(detail, (size_t)c, 1, hist, rank);
		for (i = 0, c = 0; i < n; i++)
			k.bake_rank[i] = in->coverage[i] && isfinite(in->bake[i]) ? rank[c++] : -1.0f;
	}
	distance_outside(in->coverage, g, dist);
	layout_groups(in->coverage, dist, g, k.group);
	for (f = 0; f < CHANCE_READINGS; f++) {
		struct reading r;
		double tt[LAYOUT_NTERMS];

		r.flip = f & 3;
		r.dx = (f >> 2) & 1 ? g / 16 : 0;
		r.dy = (f >> 2) & 1 ? g / 16 : 0;
		r.transpose = 1;
		measure_reading(&k, &r, tt);
		for (t = 0; t < LAYOUT_NTERMS; t++)
			out->chance[t] += tt[t] / CHANCE_READINGS;
	}
	for (f = 0; f < LAYOUT_NREADINGS; f++) {
		struct reading r = { f, 0, 0, 0 };

		measure_reading(&k, &r, out->term[f]);
	}
	rc = 0;
cleanup:
	free(hist);
	free(rank);
	free(detail);
	free(level);
	free(dist);
	free(k.bin);
	free(k.dlevel);
	free(k.group);
	free(k.map_rank);
	free(k.bake_rank);
	return rc;
}

static int compare_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return x < y ? -1 : x > y;
}

/*
 * Median of the finite terms, NAN when there are none.  The bake term,
 * where there is one (AO maps), counts twice: it compares the map with
 * what it should be, the mesh's own AO, while every baker fills an AO
 * map's gutters by dilation, which erases the island borders the borders
 * term looks for (a map lightable baked itself from this very mesh read
 * borders -0.14, bake +0.51, seams +0.12).
 */
static double median_finite(const double *v, int n)
{
	double a[LAYOUT_NTERMS + 1];
	int i, m = 0;

	for (i = 0; i < n; i++)
		if (!isnan(v[i]))
			a[m++] = v[i];
	if (n > LAYOUT_BAKE && !isnan(v[LAYOUT_BAKE]))
		a[m++] = v[LAYOUT_BAKE];
	if (!m)
		return NAN;
	qsort(a, (size_t)m, sizeof(double), compare_double);
	return m % 2 ? a[m / 2] : 0.5 * (a[m / 2 - 1] + a[m / 2]);
}

void measure_layout_fit(const struct layout_grid_result *grids, int ngrids, unsigned symmetric,
			struct layout_result *out)
{
	int f, t, g, s;

	memset(out, 0, sizeof(*out));
	out->symmetric = symmetric;
	for (f = 0; f < LAYOUT_NREADINGS; f++) {
		for (t = 0; t < LAYOUT_NTERMS; t++) {
			double sum = 0.0;
			int used = 0;

			for (g = 0; g < ngrids; g++) {
				double e = grids[g].term[f][t] - grids[g].chance[t];

				if (!isnan(e)) {
					sum += e;
					used++;
				}
			}
			out->excess[f][t] = used ? sum / used : NAN;
		}
		out->fit[f] = median_finite(out->excess[f], LAYOUT_NTERMS);
	}
	/* a layout symmetric under a flip cannot tell a reading from its mirror: both get the better fit */
	for (s = 1; s < LAYOUT_NREADINGS; s++) {
		if (!(symmetric & (1u << s)))
			continue;
		for (f = 0; f < LAYOUT_NREADINGS; f++) {
			double a = out->fit[f], b = out->fit[f ^ s];

			if (!isnan(b) && (isnan(a) || b > a))
				out->fit[f] = b;
		}
	}
	/* the reading with the fewest flips wins a tie */
	out->best = LAYOUT_AS_GIVEN;
	for (f = 1; f < LAYOUT_NREADINGS; f++)
		if (!isnan(out->fit[f]) && (isnan(out->fit[out->best]) || out->fit[f] > out->fit[out->best]))
			out->best = (enum layout_flip)f;
}

/* Share of the union that a mask and its mirror hold in common (IoU). */
static double mirror_overlap(const uint8_t *m, int w, int h, int flip)
{
	size_t inter = 0, uni = 0;
	int x, y;

	for (y = 0; y < h; y++)
		for (x = 0; x < w; x++) {
			int xx = flip & LAYOUT_FLIP_U ? w - 1 - x : x, yy = flip & LAYOUT_FLIP_V ? h - 1 - y : y;
			int a = m[(size_t)y * w + x] != 0, b = m[(size_t)yy * w + xx] != 0;

			inter += a && b;
			uni += a || b;
		}
	return uni ? (double)inter / (double)uni : 1.0;
}

unsigned layout_symmetry(const uint8_t *coverage, int w, int h)
{
	unsigned sym = 0;
	int f;

	for (f = 1; f < LAYOUT_NREADINGS; f++)
		if (mirror_overlap(coverage, w, h, f) >= LAYOUT_SYMMETRIC_OVERLAP)
			sym |= 1u << f;
	return sym;
}
