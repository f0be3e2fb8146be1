/* texel_gbuffer.c - the texel G-buffer: raster + per-triangle frames + normals. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "bake/texel_gbuffer.h"

void mesh_triangle_normals(const struct mesh *m, float *out)
{
	size_t t;

	for (t = 0; t < m->ntris; t++) {
		struct vec3 p0 = v3_load(m->positions + 3 * (size_t)m->tri_verts[3 * t]);
		struct vec3 p1 = v3_load(m->positions + 3 * (size_t)m->tri_verts[3 * t + 1]);
		struct vec3 p2 = v3_load(m->positions + 3 * (size_t)m->tri_verts[3 * t + 2]);
		struct vec3 n = v3_normalize_or(v3_cross(v3_sub(p1, p0), v3_sub(p2, p0)), v3(0, 0, 1));
		out[3 * t] = n.x;
		out[3 * t + 1] = n.y;
		out[3 * t + 2] = n.z;
	}
}

/*
 * Corner normals for meshes whose file has none: per corner, the
 * area-weighted mean of the normals of the triangles around its vertex
 * that lie within CREASE_DEGREES of the corner's own triangle, so curved
 * surfaces shade smoothly and hard edges (a box's 90 degrees) stay hard.
 */
#define CREASE_DEGREES 60.0
static float *crease_corner_normals(const struct mesh *m, const float *tri_normals)
{
	size_t *start = calloc(m->nverts + 1, sizeof(size_t));
	uint32_t *ring = malloc(3 * m->ntris * sizeof(uint32_t));
	float *area = malloc(m->ntris * sizeof(float));
	float *cn = malloc(9 * m->ntris * sizeof(float));
	const float cos_crease = (float)cos(CREASE_DEGREES * 3.14159265358979323846 / 180.0);
	size_t t, v, i;
	int k;

	if (!start || !ring || !area || !cn) {
		free(cn);
		cn = NULL;
		goto cleanup;
	}
	for (t = 0; t < m->ntris; t++) {
		const uint32_t *tv = m->tri_verts + 3 * t;
		struct vec3 p0 = v3_load(m->positions + 3 * (size_t)tv[0]);
		area[t] = v3_length(v3_cross(v3_sub(v3_load(m->positions + 3 * (size_t)tv[1]), p0),
					     v3_sub(v3_load(m->positions + 3 * (size_t)tv[2]), p0)));
		for (k = 0; k < 3; k++)
			start[tv[k] + 1]++;
	}
	for (v = 0; v < m->nverts; v++)
		start[v + 1] += start[v];
	{
		size_t *fill = calloc(m->nverts, sizeof(size_t));
		if (!fill) {
			free(cn);
			cn = NULL;
			goto cleanup;
		}
		for (t = 0; t < m->ntris; t++)
			for (k = 0; k < 3; k++) {
				uint32_t vv = m->tri_verts[3 * t + k];
				ring[start[vv] + fill[vv]++] = (uint32_t)t;
			}
		free(fill);
	}
	for (t = 0; t < m->ntris; t++) {
		struct vec3 own = v3_load(tri_normals + 3 * t);
		for (k = 0; k < 3; k++) {
			uint32_t vv = m->tri_verts[3 * t + k];
			struct vec3 sum = v3(0, 0, 0);
			for (i = start[vv]; i < start[vv + 1]; i++) {
				struct vec3 n = v3_load(tri_normals + 3 * (size_t)ring[i]);
				if (v3_dot(n, own) >= cos_crease)
					sum = v3_add(sum, v3_scale(n, area[ring[i]]));
			}
			sum = v3_normalize_or(sum, own);
			cn[9 * t + 3 * k] = sum.x;
			cn[9 * t + 3 * k + 1] = sum.y;
			cn[9 * t + 3 * k + 2] = sum.z;
		}
	}
cleanup:
	free(start);
	free(ring);
	free(area);
	return cn;
}

static void triangle_frames(const struct mesh *m, const float *tri_normals,
			    struct tri_frame *frames)
{
	size_t t;
	int k;

	for (t = 0; t < m->ntris; t++) {
		const uint32_t *tv = m->tri_verts + 3 * t;
		const float *uv = m->corner_uvs + 6 * t;
		struct vec3 p0 = v3_load(m->positions + 3 * (size_t)tv[0]);
		struct vec3 e1 = v3_sub(v3_load(m->positions + 3 * (size_t)tv[1]), p0);
		struct vec3 e2 = v3_sub(v3_load(m->positions + 3 * (size_t)tv[2]), p0);
		float du1 = uv[2] - uv[0], dv1 = uv[3] - uv[1];
		float du2 = uv[4] - uv[0], dv2 = uv[5] - uv[1];
		float det = du1 * dv2 - du2 * dv1;
		struct vec3 n = v3_load(tri_normals + 3 * t), tdef, bdef;
		float mag = 0.0f;

		v3_basis(n, &tdef, &bdef);
		if (det != 0.0f && isfinite(det)) {
			float r = 1.0f / det;
			frames[t].tangent = v3_normalize_or(v3_scale(v3_sub(v3_scale(e1, dv2), v3_scale(e2, dv1)), r), tdef);
			frames[t].bitangent = v3_normalize_or(v3_scale(v3_sub(v3_scale(e2, du1), v3_scale(e1, du2)), r), bdef);
		} else {
			frames[t].tangent = tdef;
			frames[t].bitangent = bdef;
		}
		for (k = 0; k < 3; k++) {
			const float *p = m->positions + 3 * (size_t)tv[k];
			mag = fmaxf(mag, fmaxf(fabsf(p[0]), fmaxf(fabsf(p[1]), fabsf(p[2]))));
		}
		frames[t].magnitude = mag;
	}
}

int texel_gbuffer_build(struct texel_gbuffer *gb, const struct mesh *m,
			const struct uv_raster_options *opt, struct error *err)
{
	memset(gb, 0, sizeof(*gb));
	gb->mesh = m;
	if (uv_raster_build(m, opt, &gb->raster, err))
		return -1;
	gb->tri_normals = malloc(3 * (m->ntris ? m->ntris : 1) * sizeof(float));
	gb->frames = malloc((m->ntris ? m->ntris : 1) * sizeof(*gb->frames));
	if (!gb->tri_normals || !gb->frames)
		goto nomem;
	mesh_triangle_normals(m, gb->tri_normals);
	if (m->corner_normals) {
		gb->corner_normals = m->corner_normals;
	} else {
		gb->own_normals = crease_corner_normals(m, gb->tri_normals);
		if (!gb->own_normals)
			goto nomem;
		gb->corner_normals = gb->own_normals;
	}
	triangle_frames(m, gb->tri_normals, gb->frames);
	return 0;
nomem:
	texel_gbuffer_release(gb);
	return error_set(err, ERR_NOMEM, "out of memory for the texel G-buffer");
}

void texel_gbuffer_release(struct texel_gbuffer *gb)
{
	if (!gb)
		return;
	uv_raster_release(&gb->raster);
	free(gb->tri_normals);
	free(gb->own_normals);
	free(gb->frames);
	memset(gb, 0, sizeof(*gb));
}

void texel_gbuffer_point(const struct texel_gbuffer *gb, const struct uv_sample *s,
			 struct texel_point *sp)
{
	const struct mesh *m = gb->mesh;
	const uint32_t *tv = m->tri_verts + 3 * (size_t)s->tri;
	double w[3] = { 1.0 - (double)s->b1 - (double)s->b2, s->b1, s->b2 };
	struct vec3 ns = v3(0, 0, 0), ng = v3_load(gb->tri_normals + 3 * (size_t)s->tri);
	int k;

	sp->p[0] = sp->p[1] = sp->p[2] = 0.0;
	for (k = 0; k < 3; k++) {
		const float *p = m->positions + 3 * (size_t)tv[k];
		const float *n = gb->corner_normals + 9 * (size_t)s->tri + 3 * k;
		sp->p[0] += w[k] * p[0];
		sp->p[1] += w[k] * p[1];
		sp->p[2] += w[k] * p[2];
		ns = v3_add(ns, v3_scale(v3_load(n), (float)w[k]));
	}
	ns = v3_normalize_or(ns, ng);
	if (v3_dot(ns, ng) < 0.0f)	/* winding disagrees with the authored normals: trust the normals */
		ng = v3_scale(ng, -1.0f);
	sp->ns = ns;
	sp->ng = ng;
	/* Tangent frame around the shading normal (Gram-Schmidt on the UV tangent). */
	sp->t = v3_normalize_or(v3_sub(gb->frames[s->tri].tangent,
				       v3_scale(ns, v3_dot(ns, gb->frames[s->tri].tangent))), v3(1, 0, 0));
	sp->b = v3_cross(ns, sp->t);
	if (v3_dot(sp->b, gb->frames[s->tri].bitangent) < 0.0f)
		sp->b = v3_scale(sp->b, -1.0f);	/* mirrored UVs */
	sp->magnitude = gb->frames[s->tri].magnitude;
	sp->tri = s->tri;
}

