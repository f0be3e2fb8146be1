/*
 * texture.h - the one texture loader: every stage (check, render, the
 * skin passes) reads a map for a role through it, so they all see a map
 * the same way.
 *
 *   texture_read()     the file (limit checked before allocating), one
 *                      channel picked for a packed map; values as stored
 *   texture_read_stored()  the same, but an 8-bit file stays bytes
 *                      (tex.raw) until texture_decode() turns them to
 *                      floats in the same pass as the colour tables
 *   texture_decode()   colour roles to scene-linear through OpenColorIO;
 *                      data roles stay as stored
 *   texture_resample() to another size (the separable resampler)
 *
 * The space to decode from, by one precedence everywhere: forced (the
 * command line's --colorspace, the asset's MAP.colorspace) > the rules' >
 * the file's own tag > a default by type (sRGB for integer files, linear
 * for float files).  A data role is decoded only when a forced or rules
 * space says so; a packed role (orm) never is: its channels are separate
 * data (roughness, metalness, occlusion), whatever a tag or --colorspace
 * says.  A packed map must have the channels its packing uses (default
 * R G B: occlusion, roughness, metallic), checked before any pick.
 *
 * 8-bit files are read as bytes, never through OpenImageIO's conversion
 * to float (a quarter of a PNG decode's time, docs/benchmarks.md); a
 * byte k becomes k * (1/255), what that conversion gives (test_texture).
 * With a separable conversion (sRGB, gamma curves) the bytes decode
 * through 256-entry tables OpenColorIO fills, exactly what converting
 * each texel would give, in one pass from the bytes.
 *
 * Errors name req->display (the user's path) and, for a forced space,
 * where it was forced.
 */
#ifndef LT_TEXTURE_H
#define LT_TEXTURE_H

#include "core/error.h"
#include "core/image.h"
#include "core/map_role.h"
#include "io/color.h"
#include "io/image_io.h"

struct texture_request {
	const char *path;		/* the file to read */
	const char *display;		/* the name messages use; NULL = path */
	enum map_role role;		/* colour roles decode to linear, data roles stay as stored */
	int channel;			/* a packed map's channel 0..3, or -1 = all channels */
	const char *colorspace;		/* forced space, or NULL */
	const char *colorspace_from;	/* where it was forced ("--colorspace", "drake.asset:7") */
	const char *rules_colorspace;	/* the rules' space, or NULL */
	const char *rules_colorspace_from;	/* "default.rules:12 [rule diffuse]" */
	long long max_pixels;		/* 0 = IMAGE_DEFAULT_MAX_PIXELS */
	int min_channels;		/* fail when the map (after the channel pick) has fewer; 0 = any */
	const struct map_packing *packing;	/* a packed role's channels; NULL = the role's default */
	const char *packing_from;	/* where the packing was declared ("drake.asset:9"), or NULL */
};

struct texture {
	struct image img;		/* linear for colour maps, as stored for data maps */
	struct image_u8 raw;		/* texture_read_stored() of an 8-bit file: its bytes, img empty until decoded */
	struct image_info info;		/* the file's header (alpha_channel -1 after a channel pick) */
	int is_color;			/* decoded (or to be decoded) through OpenColorIO */
	char space[64];			/* the space decoded from; "raw" for data */
	char note[256];			/* "" or why a default space was used */
};

int texture_read(const struct texture_request *req, struct texture *tex, struct error *err);
int texture_read_stored(const struct texture_request *req, struct texture *tex, struct error *err);
/* The map's size and channels, whether it is still bytes (raw) or floats (img). */
int texture_width(const struct texture *tex);
int texture_height(const struct texture *tex);
int texture_channels(const struct texture *tex);
int texture_decode(const struct color_config *cfg, const struct texture_request *req,
		   struct texture *tex, struct error *err);
/*
 * For a map still in bytes (texture_read_stored): its decode as one table
 * per channel, tables[ch][k] the float texture_decode() gives byte k of
 * channel ch, the bytes left as they are, so a caller can decode and use
 * a texel in one pass.  1 with the tables filled (and tex->space and
 * is_color set as texture_decode() sets them) when the decode is one
 * table per channel: a data map, a linear one, a separable conversion; 0
 * when it is not or the map is not in bytes (use texture_decode()); -1 on
 * error.
 */
int texture_decode_tables(const struct color_config *cfg, const struct texture_request *req,
			  struct texture *tex, float tables[4][256], struct error *err);
/* texture_read_stored then texture_decode. */
int texture_load(const struct color_config *cfg, const struct texture_request *req,
		 struct texture *tex, struct error *err);
/* Resamples every channel to w x h (bilinear, or the area filter when shrinking). */
int texture_resample(struct texture *tex, int w, int h, const char *display, struct error *err);
void texture_release(struct texture *tex);	/* NULL-safe, idempotent */

#endif
