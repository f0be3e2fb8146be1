/*
 * uv_seams.h - the UV seams of a mesh: edges that are one edge in 3D (two
 * triangles share both of its welded vertices) but two edges in UV space
 * (the corners' UVs differ on the two sides).  A map painted or baked for
 * the layout holds the same surface on both sides of a seam, so the two
 * UV edges of a seam should read alike in it; a map made for other UVs (or
 * read flipped) puts unrelated texels there.
 *
 * Only edges whose two triangles are both selected count, and only when
 * exactly two triangles share the edge (a non-manifold edge has no
 * "other side").  Triangles of zero UV area are skipped.
 */
#ifndef LT_UV_SEAMS_H
#define LT_UV_SEAMS_H

#include <stddef.h>
#include <stdint.h>
#include "core/error.h"
#include "core/mesh.h"

struct uv_seam {
	uint32_t tri[2];	/* the triangle on each side */
	float uv[2][2][2];	/* [side][end][u, v]: end e is the same 3D vertex on both sides */
	float apex[2][2];	/* [side][u, v]: the triangle's third corner, inside of the edge */
};

/*
 * Finds the seams among the triangles with tri_selected[t] != 0 (NULL =
 * all).  *seams is malloc'd (the caller frees; NULL when there are none).
 * Fails (ERR_FORMAT) on a mesh without UVs.
 */
int uv_seams_find(const struct mesh *m, const uint8_t *tri_selected, struct uv_seam **seams,
		  size_t *nseams, struct error *err);

/*
 * Sample pairs along the seams on a w x h texel grid (texel (x, y) spans
 * [x, x + 1) x [y, y + 1), row 0 at v = 1): one pair per texel of the
 * longer side's length (at least one per seam), at matching fractions of
 * the edge, each point moved 'inset_texels' into its own triangle
 * (perpendicular to the edge, at most a third of the way to the apex), so
 * that a box-filtered map samples the island and not its gutter.  *xy gets
 * 4 floats per pair (side 0 x, y, side 1 x, y), malloc'd.
 */
int uv_seam_samples(const struct uv_seam *seams, size_t nseams, int w, int h, float inset_texels,
		    float **xy, size_t *npairs, struct error *err);

#endif
