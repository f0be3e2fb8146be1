/*
 * check_histogram.c - percentiles of linear luminance over the texels that
 * matter, and the dynamic range p99 / p1 ("The Unlightables": a diffuse
 * map's histogram is what the ambient light shows, Hable 2010).
 *
 * One pass, no sort: texels are binned on their float bits (exponent and
 * the top 8 mantissa bits, 256 bins per octave, bins at most 0.4% wide)
 * from 2^-24 to 2^8, and a percentile is interpolated inside its bin.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "check/checks.h"

#define SUB_BITS 8
#define OCT_MIN (-24)
#define OCT_MAX 8
#define NBINS ((OCT_MAX - OCT_MIN) << SUB_BITS)
#define NCOPIES 4

/* Bin of a positive value; -1 for 0, negatives and tiny values (the zero bin). */
static int fine_bin(float v)
{
	union { float f; uint32_t u; } b;
	int e;

	if (!(v >= 0x1p-24f))
		return -1;
	if (v >= 0x1p8f)
		return NBINS - 1;
	b.f = v;
	e = (int)((b.u >> 23) & 0xff) - 127;
	return ((e - OCT_MIN) << SUB_BITS) | (int)((b.u >> (23 - SUB_BITS)) & ((1u << SUB_BITS) - 1));
}

static double bin_low(int bin)
{
	int e = (bin >> SUB_BITS) + OCT_MIN;
	int m = bin & ((1 << SUB_BITS) - 1);

	return ldexp(1.0 + m / (double)(1 << SUB_BITS), e);
}

static double percentile(const size_t *bins, size_t zero, size_t total, double q)
{
	double target = q * (double)total, cum = (double)zero;
	int b;

	if (target <= cum)
		return 0.0;
	for (b = 0; b < NBINS; b++) {
		if (cum + (double)bins[b] >= target && bins[b]) {
			double frac = (target - cum) / (double)bins[b];
			double lo = bin_low(b), hi = b + 1 < NBINS ? bin_low(b + 1) : lo;
			return lo + frac * (hi - lo);
		}
		cum += (double)bins[b];
	}
	return bin_low(NBINS - 1);
}

struct limit {
	const char *name;
	enum rule_param param;
	int index;		/* into the measured values below */
	int is_min;
	const char *what;	/* what breaking it means */
};

static const struct limit limits[] = {
	{ "histogram.p1", P_HISTOGRAM_P1_MIN, 0, 1, "the darkest 1% of texels get too little ambient light" },
	{ "histogram.p5", P_HISTOGRAM_P5_MIN, 1, 1, "the darkest 5% of texels get too little ambient light" },
	{ "histogram.p50", P_HISTOGRAM_P50_MIN, 2, 1, "the map is dark overall" },
	{ "histogram.p50", P_HISTOGRAM_P50_MAX, 2, 0, "the map is bright overall" },
	{ "histogram.p95", P_HISTOGRAM_P95_MAX, 3, 0, "the brightest 5% are brighter than real non-metals" },
	{ "histogram.p99", P_HISTOGRAM_P99_MAX, 4, 0, "the brightest 1% are brighter than real non-metals" },
	{ "histogram.range", P_HISTOGRAM_RANGE_MIN, 5, 1, "the map is flat" },
	{ "histogram.range", P_HISTOGRAM_RANGE_MAX, 5, 0, "too much black against the brights: the shadow side goes flat" },
};

struct past_limit { double threshold; int below; };

static int is_past(const struct map_state *s, size_t i, const void *ctx)
{
	const struct past_limit *l = ctx;

	return s->albedo_mask[i] && isfinite(s->lum[i]) &&
	       (l->below ? s->lum[i] < l->threshold : s->lum[i] > l->threshold);
}

/* Where the texels past a percentile limit are. */
static void limit_region(struct map_state *s, struct finding *f, double threshold, int below,
			 struct error *err)
{
	struct past_limit l = { threshold, below };

	check_regions(s, f, is_past, &l, err);
}

int check_histogram(struct map_state *s, struct error *err)
{
	struct check_measurements *m = &s->out->m;
	size_t *slots, *bins, zero, total, i, n = (size_t)s->w * (size_t)s->h;
	const float *lum = s->lum;
	const uint8_t *am = s->albedo_mask;
	double sum = 0, values[6];
	int b, k;

	if (!s->tex.is_color || !s->lum)
		return 0;
	/*
	 * Without a branch on the texel: slot 0 the zero bin, 1..NBINS the
	 * bins, NBINS + 1 the texels not counted (outside the albedo mask, or
	 * not finite).  sum adds 0.0 for those, which leaves a sum that starts
	 * at +0 unchanged.  Neighbouring texels mostly fall in one bin, and
	 * each increment would wait for the one before it in memory: texel i
	 * counts in copy i % NCOPIES, the copies summed after (integers, so
	 * the same counts).
	 */
	slots = calloc((size_t)NCOPIES * (NBINS + 2), sizeof(*slots));
	if (!slots)
		return error_set(err, ERR_NOMEM, "'%s': out of memory", s->in->display);
	for (i = 0; i < n; i++) {
		float v = lum[i];
		int in = (am[i] != 0) & (isfinite(v) != 0);

		slots[(i % NCOPIES) * (NBINS + 2) + (size_t)(in ? fine_bin(v) + 1 : NBINS + 1)]++;
		sum += in ? (double)v : 0.0;
	}
	for (k = 1; k < NCOPIES; k++)
		for (b = 0; b < NBINS + 2; b++)
			slots[b] += slots[(size_t)k * (NBINS + 2) + (size_t)b];
	zero = slots[0];
	total = n - slots[NBINS + 1];
	bins = slots + 1;
	if (total == 0) {
		free(slots);
		return 0;
	}
	m->has_percentiles = 1;
	m->p1 = percentile(bins, zero, total, 0.01);
	m->p5 = percentile(bins, zero, total, 0.05);
	m->p50 = percentile(bins, zero, total, 0.50);
	m->p95 = percentile(bins, zero, total, 0.95);
	m->p99 = percentile(bins, zero, total, 0.99);
	/* p1 floored at the histogram's lowest bin, 2^-12, so black texels give a number */
	m->dynamic_range = m->p99 / fmax(m->p1, ldexp(1.0, (int)HISTOGRAM_LOG2_MIN));
	m->mean_luminance = sum / (double)total;
	memset(m->histogram, 0, sizeof(m->histogram));
	m->histogram[0] = (double)zero / (double)total;
	for (b = 0; b < NBINS; b++) {
		double centre, pos;
		int slot;

		if (!bins[b])
			continue;
		centre = 0.5 * (bin_low(b) + (b + 1 < NBINS ? bin_low(b + 1) : bin_low(b)));
		pos = (log2(centre) - HISTOGRAM_LOG2_MIN) / (HISTOGRAM_LOG2_MAX - HISTOGRAM_LOG2_MIN);
		slot = (int)floor(pos * HISTOGRAM_BINS);
		slot = slot < 0 ? 0 : slot >= HISTOGRAM_BINS ? HISTOGRAM_BINS - 1 : slot;
		m->histogram[slot] += (double)bins[b] / (double)total;
	}
	m->has_histogram = 1;
	free(slots);

	values[0] = m->p1;
	values[1] = m->p5;
	values[2] = m->p50;
	values[3] = m->p95;
	values[4] = m->p99;
	values[5] = m->dynamic_range;
	for (k = 0; k < (int)(sizeof(limits) / sizeof(limits[0])); k++) {
		const struct limit *l = &limits[k];
		double t = rule_get(s->in->rules, l->param), v = values[l->index];
		struct finding *f;

		if (isnan(t) || (l->is_min ? v >= t : v <= t))
			continue;
		if (l->index == 5)
			f = check_report(s, l->name, l->param, v, t, err,
					 "dynamic range p99/p1 = %.1f (%.4f / %.4f linear), %s %.1f: %s",
					 v, m->p99, m->p1, l->is_min ? "below" : "above", t, l->what);
		else
			f = check_report(s, l->name, l->param, v, t, err,
					 "%s of linear luminance is %.4f, %s %.4f: %s", l->name + 10, v,
					 l->is_min ? "below" : "above", t, l->what);
		if (!f && err->code)
			return -1;
		if (l->index < 5)
			limit_region(s, f, t, l->is_min, err);
		if (err->code)
			return -1;
	}
	return 0;
}
