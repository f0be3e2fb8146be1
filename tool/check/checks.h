/*
 * checks.h - the check stage: one map in, one struct check_file out.
 *
 *   read (limit first) -> hygiene -> decode (colour: OCIO to linear, data:
 *   as stored) -> texels that matter (alpha, or UV coverage; for a diffuse
 *   map with a metalness map, its dielectric texels) -> AO plane when a
 *   check needs it -> the checks of the table, each enabled by the file's
 *   rules -> thumbnail and heat map.
 *
 * A map nothing checks (no map role, or no rule selects it) gets an
 * "unchecked" finding instead, and only its hygiene: it never passes
 * silently.
 *
 * check_map() fills only the check_file it is given and shares nothing
 * writable, so the CLI runs it for many files in parallel; the order of the
 * findings inside a file is the table's order, whatever the threads.
 */
#ifndef LT_CHECKS_H
#define LT_CHECKS_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include "check/report.h"
#include "core/error.h"
#include "core/image.h"
#include "core/mesh.h"
#include "io/color.h"
#include "io/image_io.h"
#include "io/rig.h"
#include "io/rules.h"
#include "io/texture.h"

/* A map the current map is checked against (its AO, its metalness). */
struct check_companion {
	const char *path;		/* file to read; NULL = none */
	const char *display;		/* name for messages */
	enum map_role role;		/* MAP_AO, MAP_METALLIC, or MAP_ORM: one channel of a packed map */
	int channel;			/* the channel to use, -1 = the first */
	const struct map_packing *packing;	/* of a packed map; NULL = the default */
	const char *packing_from;	/* where the packing was declared, or NULL */
	const char *colorspace;		/* "" or NULL = as stored (data) */
	const char *source;		/* "asset ao map", "asset orm map (R)", "--ao" */
};

/* Metalness at or above this is metal: glTF 2.0 (3.9.2) and Substance's PBR
 * guide treat metalness as binary in practice (0 or 1, blends only at
 * transitions); the midpoint splits a transition evenly. */
#define CHECK_METAL_LEVEL 0.5

struct check_input {
	const char *path;		/* the file to read */
	const char *display;		/* the name reports use */
	enum map_role role;		/* MAP_DIFFUSE, ... or MAP_ROLE_NONE: not checked */
	enum material_role material_role;	/* MATERIAL_FACE, ... or MATERIAL_ROLE_NONE */
	const struct map_packing *packing;	/* a packed map's channels; NULL = the default */
	const char *packing_from;
	int nrules;			/* rules that select the file; 0: not checked */
	const char *note;		/* an info finding to add ("" or NULL = none) */
	const struct rule_values *rules;
	const struct color_config *color;
	const char *colorspace;		/* forced decode space (--colorspace, asset MAP.colorspace); NULL = rules/tag */
	const char *colorspace_from;	/* where it came from, for errors ("--colorspace", "drake.asset:7") */
	int channel;			/* packed map: use this channel only; -1 = all */
	long long max_pixels;
	const struct mesh *mesh;	/* NULL when no mesh is known */
	const uint8_t *tri_selected;	/* triangles of the map's material(s); NULL = all */
	struct check_companion ao;	/* the AO map, or path NULL */
	struct check_companion metallic;	/* the metalness map (diffuse maps), or path NULL */
	const struct rig *rig;		/* non-NULL: measure this map for the cast comparison */
	int threads;			/* for the quick bake: 0 = all */
	float uv_scale[2];		/* the material's UV scale (an MTL's -s), unsigned; 0 0 = 1 1 */
	int uv_flip;			/* the material reads its maps mirrored: bit 0 u, bit 1 v
					   (an asset's uv_flip, or a negative -s) */
};

/*
 * The state of one map while its checks run.  Planes are w * h, row 0 on
 * top.  Colour maps carry linear RGB in img and luminance in lum; data maps
 * (normal, ao, mask) carry the values as stored.
 */
struct map_state {
	const struct check_input *in;
	struct check_file *out;
	struct texture tex;		/* the map (io/texture.h): img, info, is_color, space */
	int w, h;
	int alpha_used;			/* alpha present and not all opaque */
	float *lum;			/* linear luminance (colour maps) or channel mean (data) */
	double rounding;		/* variance its codes' rounding adds to lum (rounding_noise.h; 0: not known) */
	uint8_t *mask;			/* texels that matter */
	size_t nmask;
	uint8_t *albedo_mask;		/* of those, the dielectric ones (== mask without a metalness map) */
	size_t nalbedo;
	uint8_t *flagged;		/* texels some finding marked (check_heat), w * h */
	uint8_t *coverage;		/* UV coverage from the mesh, or NULL */
	float *ao;			/* AO at w x h, or NULL (check_ao_plane) */
	char ao_source[48];
	char ao_error[1024];		/* why there is no AO plane */
	float *normals;			/* decoded normal map, 3 * w * h, or NULL */
	float *heat;			/* thumbnail-size sums of flagged texels */
	int tw, th;			/* thumbnail size */
	int *thumb_x, *thumb_y;		/* the thumbnail column of texel column x (w), row of row y (h) */
};

/* The checks, in report order. */
struct check_def {
	const char *name;
	int (*run)(struct map_state *s, struct error *err);
};
extern const struct check_def check_table[];
extern const int check_count;

int check_map(const struct check_input *in, struct check_file *out, struct error *err);

/* Helpers the check_*.c files share (checks.c). */
int check_enabled(const struct rule_values *v, const char *check);
/*
 * Adds a finding named 'name' with the severity its rules give, unless that
 * severity is off; 'limit' names the parameter whose origin is recorded.
 * Returns the finding, NULL when off or out of memory (err set for the latter).
 */
struct finding *check_report(struct map_state *s, const char *name, enum rule_param limit,
			     double value, double threshold, struct error *err,
			     const char *fmt, ...) __attribute__((format(printf, 7, 8)));
/* Marks texel (x, y) in the heat map (inline: the checks call it per texel). */
static inline void check_heat(struct map_state *s, int x, int y, float weight)
{
	if (!s->heat)
		return;
	if (s->flagged && weight > 0)
		s->flagged[(size_t)y * (size_t)s->w + (size_t)x] = 1;
	s->heat[(size_t)s->thumb_y[y] * (size_t)s->tw + (size_t)s->thumb_x[x]] += weight;
}
/*
 * Counting bytes that are not 0, 8 at a time.  For a byte b,
 * ((b & 0x7f) + 0x7f) | b has its top bit set exactly when b != 0 (the
 * sum carries into bit 7 for any low bits, b's own bit 7 covers the
 * rest; no carry leaves a byte, 0x7f + 0x7f < 0x100): check_nonzero8
 * gives 0x80 in each byte of v that is not 0.  Those bits moved to bit 0
 * and multiplied by 0x0101010101010101 add up in the top byte.
 */
static inline uint64_t check_nonzero8(uint64_t v)
{
	const uint64_t low7 = 0x7f7f7f7f7f7f7f7fULL;

	return (((v & low7) + low7) | v) & ~low7;
}

static inline size_t check_count8(uint64_t high_bits)
{
	return (size_t)(((high_bits >> 7) * 0x0101010101010101ULL) >> 56);
}

/* How many of the n bytes at p are not 0. */
static inline size_t check_count_nonzero(const uint8_t *p, size_t n)
{
	size_t i = 0, count = 0;

	for (; i + 8 <= n; i += 8) {
		uint64_t v;

		memcpy(&v, p + i, 8);
		count += check_count8(check_nonzero8(v));
	}
	for (; i < n; i++)
		count += p[i] != 0;
	return count;
}

/* How many i < n have both a[i] and b[i] not 0. */
static inline size_t check_count_nonzero_both(const uint8_t *a, const uint8_t *b, size_t n)
{
	size_t i = 0, count = 0;

	for (; i + 8 <= n; i += 8) {
		uint64_t u, v;

		memcpy(&u, a + i, 8);
		memcpy(&v, b + i, 8);
		count += check_count8(check_nonzero8(u) & check_nonzero8(v));
	}
	for (; i < n; i++)
		count += (a[i] != 0) & (b[i] != 0);
	return count;
}

/* A bounding box grown texel by texel; empty when x0 > x1. */
struct bbox { int x0, y0, x1, y1; };
static inline void bbox_init(struct bbox *b) { b->x0 = b->y0 = 1 << 30; b->x1 = b->y1 = -1; }
static inline void bbox_add(struct bbox *b, int x, int y)
{
	if (x < b->x0) b->x0 = x;
	if (x > b->x1) b->x1 = x;
	if (y < b->y0) b->y0 = y;
	if (y > b->y1) b->y1 = y;
}
/* Sets the finding's region (f may be NULL; an empty box sets nothing). */
void check_region(struct finding *f, const struct bbox *b);
/*
 * Where a finding's texels are: marked(s, i, ctx) says whether texel i
 * (one of the texels that matter) is marked.  Sets the overall box, the
 * marked share of its texels, and up to FINDING_REGIONS_MAX boxes where
 * the marked texels are dense, so a box over the whole map with a few
 * marked texels in it is never all the report says.  f may be NULL.
 */
void check_regions(struct map_state *s, struct finding *f,
		   int (*marked)(const struct map_state *s, size_t i, const void *ctx), const void *ctx,
		   struct error *err);
/* The same from a byte per texel (nonzero: marked; only texels that matter may be). */
void check_regions_marked(struct map_state *s, struct finding *f, const uint8_t *marked,
			  struct error *err);

/* The AO plane at the map's size: the companion map, else a quick bake. */
int check_ao_plane(struct map_state *s, struct error *err);
/* A companion map's one channel, through the texture loader, resampled to w x h. */
int check_read_companion(const struct map_state *s, const struct check_companion *c, float **plane,
			 struct error *err);
/* A quick bake of the mesh's AO (the rule's bake_size and bake_samples), at w x h. */
int check_quick_bake(struct map_state *s, float **plane, struct error *err);
/*
 * The same bake at width x height, not resampled (AO 1 = open; gutters
 * filled 4 texels).  like_bake_ao: with `bake ao`'s default reach
 * (AO_DEFAULT_DISTANCE_PERCENT, linear falloff) instead of unlimited
 * binary visibility, as the layout check compares an AO map with its like.
 */
int check_quick_bake_at(struct map_state *s, int width, int height, int like_bake_ao, float **plane,
			struct error *err);

int check_hygiene(struct map_state *s, struct error *err);
int check_histogram(struct map_state *s, struct error *err);
int check_darkness(struct map_state *s, struct error *err);
int check_normal_map(struct map_state *s, struct error *err);
int check_baked_ao(struct map_state *s, struct error *err);
int check_sharpness(struct map_state *s, struct error *err);
int check_pairing(struct map_state *s, struct error *err);
int check_layout(struct map_state *s, struct error *err);
/* Per map: the cast measurements (has_cast); needs the rig and a mesh. */
int check_cast_measure(struct map_state *s, struct error *err);
#define CHECK_CAST_MIN CHECK_CAST_MIN_ASSETS	/* report.h */
/*
 * Per run: compares the cast rows' direct and ambient against the cast
 * median (from CHECK_CAST_MIN assets; fewer get NaN ratios), fills verdicts and adds a "consistency" finding to each outlier's
 * file.  rows[i].asset names the asset, files[i] its diffuse map's entry.
 */
int check_consistency(struct cast_row *rows, struct check_file **files, int n,
		      const struct rule_values *const *rules, struct error *err);

#endif
