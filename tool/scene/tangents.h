/*
 * tangents.h - tangent frames for texel-space passes and normal mapping.
 *
 * mesh_triangle_frames(): per triangle, the directions of dP/du and dP/dv
 * from the UV gradients (unit; a basis around the geometric normal where
 * the UVs are degenerate) and the largest coordinate magnitude of its
 * corners, which sizes ray offsets.
 *
 * mesh_corner_tangents(): MikkTSpace tangents per corner (Mikkelsen 2008
 * and his mikktspace.c, the convention of Substance, xNormal, Blender and
 * Marmoset), so tangent-space normal maps from those bakers decode right.
 * Invariant of the output: every tangent is finite, unit and orthogonal
 * to its corner normal; every sign is +1 or -1; the bitangent is
 * sign * cross(N, T), as MikkTSpace defines it.
 *
 * tangent_frame_at(): the frame a pixel shader builds from those corners
 * at a point of a triangle.
 */
#ifndef LT_TANGENTS_H
#define LT_TANGENTS_H

#include <stddef.h>
#include "core/error.h"
#include "core/mesh.h"
#include "core/vec.h"

/* Per-triangle data the texel loop needs, computed once. */
struct tri_frame {
	struct vec3 tangent, bitangent;	/* dP/du, dP/dv directions (unit) */
	float magnitude;		/* largest |coordinate| of its corners (ray offsets) */
};

/* Needs m->corner_uvs; tri_normals from mesh_triangle_normals(). */
void mesh_triangle_frames(const struct mesh *m, const float *tri_normals, struct tri_frame *frames);

/*
 * MikkTSpace tangents: out[4 * (3 * t + c)] = (tx, ty, tz, sign) for
 * corner c of triangle t (12 * ntris floats, caller-owned).  Needs
 * m->corner_uvs (as the file has them: OBJ's u, v, the convention Blender
 * keeps) and unit corner normals, 9 * ntris floats: the file's, or
 * mesh_crease_normals() when it has none.  Corners MikkTSpace cannot give
 * a tangent (no usable UVs anywhere around them) get its default, +x,
 * Gram-Schmidt'ed against the normal, with sign -1 as MikkTSpace leaves
 * them.  O(n log n) in the triangle count.
 */
int mesh_corner_tangents(const struct mesh *m, const float *corner_normals, float *out,
			 struct error *err);

/*
 * The MikkTSpace frame at barycentrics (b1, b2) of corners 1 and 2 of
 * triangle tri (corner 0 has 1 - b1 - b2), from corner_tangents as
 * mesh_corner_tangents() fills them and n, the interpolated shading
 * normal (unit).  As MikkTSpace's pixel shader: t is the interpolated
 * corner tangent and b = sign * cross(n, t), sign from the interpolated
 * sign.  Here t is also Gram-Schmidt'ed against n, so (t, b, n) is
 * orthonormal and a tangent-space vector maps back by dot products; b's
 * direction is the shader's exactly (cross(n, t) has no component along
 * n either way).  A zero or non-finite t falls back to v3_basis(n).
 */
static inline void tangent_frame_at(const float *corner_tangents, size_t tri, float b1, float b2,
				    struct vec3 n, struct vec3 *t, struct vec3 *b)
{
	const float *ct = corner_tangents + 12 * tri;
	float w0 = 1.0f - b1 - b2;
	struct vec3 ti = v3_add(v3_add(v3_scale(v3_load(ct), w0), v3_scale(v3_load(ct + 4), b1)),
				v3_scale(v3_load(ct + 8), b2));
	float sign = w0 * ct[3] + b1 * ct[7] + b2 * ct[11];
	struct vec3 tp = v3_sub(ti, v3_scale(n, v3_dot(n, ti))), tb, bb;
	float len = v3_length(tp);

	if (len > 0.0f && isfinite(len)) {
		*t = v3_scale(tp, 1.0f / len);
	} else {	/* the fallback basis only when needed: the renderer calls this per pixel sample */
		v3_basis(n, &tb, &bb);
		*t = tb;
	}
	*b = v3_scale(v3_cross(n, *t), sign < 0.0f ? -1.0f : 1.0f);
}

#endif
