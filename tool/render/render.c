/*
 * render.c - the frame loop (render.h): per 16 x 16 tile and per sample
 * position of the pixel's grid, one coherent stream of camera rays, the
 * shading inputs of every hit (textures filtered to the ray footprint,
 * normal mapping), then per sun one coherent stream of shadow rays from
 * the points that face it and the models' direct term.  Everything a tile
 * needs lives in per-thread scratch allocated once per thread.
 *
 * skin.12tap_combined's diffused light is gathered once per pixel and
 * triangle, as MSAA shades once per pixel: the pixel's samples on one
 * triangle form a group, and after the tile's last sample the 13 taps are
 * read once at the group's mean UV, times the sum of its samples'
 * post-scatter factors: a quarter of the reads at 2x2 samples.  The read
 * at the mean equals the mean of the reads where the gathered light is
 * linear across the pixel and differs where the lightmap steps inside it
 * (cast shadow edges, normal-map detail; docs/skin.md says by how much on
 * the head).  Specular, shadows and albedo stay per sample.  With --aa 1
 * a group is one sample, read at its own UV: the per-sample result.
 */
#include <float.h>
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>
#include "core/clock.h"
#include "core/sampling.h"
#include "render/render.h"
#include "render/skin_albedo.h"
#include "render/skin_light.h"
#include "render/sun_disc.h"
#include "scene/tangents.h"

#define TILE 16
#define TILE_PIXELS (TILE * TILE)
#define PI 3.14159265358979323846

/* One camera sample's hit, ready to shade under any sun. */
struct sample_point {
	int material;			/* -1: the ray missed */
	uint32_t tri;
	double p[3];			/* on the triangle, in double (ray_offset_origin) */
	float magnitude;
	struct vec3 ng;			/* geometric normal on the viewer's side */
	struct vec3 origin;		/* shadow ray origin on the viewer's side, made when first needed */
	int have_origin;
	float ao;
	struct shade_input in;		/* l is set per sun */
	int shadow_first;		/* index of its first shadow ray, -1: none for this sun */
	float visibility;		/* for this sun, without rays: 1 past the terminator, 0 below the horizon */
	float b1, b2;			/* barycentrics of the hit (the terminator lift) */
	int back;			/* the camera sees the triangle's back */
	/* a texture-space skin model's (skin_light.h): */
	int skin;			/* 1: its diffuse light is read from opt->skin */
	int grouped;			/* 1: ... once per pixel and triangle (struct skin_group) */
	float post[3];			/* albedo^(1 - mix), the post-scatter factor */
	float skin_ambient[3];		/* the shadow view: post * the diffused ambient light */
};

/* Per-pixel sums of a tile, floats per pixel: see acc_layout(). */
struct acc_layout {
	int sun, shadow, hits, n, p, albedo, direct, ambient, vis, ao, stride;
};

/* The samples of one pixel on one triangle of a grouped skin material (see the top). */
struct skin_group {
	uint32_t tri;
	int material;
	float u, v;			/* sums of the samples' UVs ... */
	float post[3];			/* ... and of their post-scatter factors */
	int count;
};

struct thread_scratch {
	struct RTCRayHit *prim;		/* TILE_PIXELS */
	struct sample_point *sp;	/* TILE_PIXELS */
	struct skin_group *group;	/* TILE_PIXELS * aa^2: pixel i's groups from i * aa^2 */
	int *ngroups;			/* TILE_PIXELS */
	struct RTCRay *shadow;		/* TILE_PIXELS * sun_samples */
	float *acc;			/* TILE_PIXELS * layout.stride */
	size_t *material_samples;
	size_t fallback_normals, shadow_rays, covered;
	double primary_s, shading_s, shadow_s;	/* monotonic */
};

struct render_ctx {
	const struct render_scene *s;
	const struct camera *cam;
	const struct render_options *opt;
	struct render_result *res;
	struct sun *suns;
	struct disc_point *disc;	/* aa^2 * sun_samples points of the sun's disc */
	float rotation[SUN_DISC_ROTATIONS][2];	/* cos, sin of the per-pixel turns of the set */
	struct acc_layout lay;
	int ntx, nty;
};

struct vec3 render_sweep_sun(struct vec3 rig_sun, int k, int n)
{
	double a = 2.0 * PI * (double)k / (double)(n > 0 ? n : 1);
	double c = cos(a), s = sin(a);

	/* rotation about +Y taking +Z towards +X */
	return v3((float)(c * rig_sun.x + s * rig_sun.z), rig_sun.y,
		  (float)(-s * rig_sun.x + c * rig_sun.z));
}

double render_sun_azimuth_deg(struct vec3 sun)
{
	double a = atan2((double)sun.x, (double)sun.z) * 180.0 / PI;

	if (a < 0.0)
		a += 360.0;
	return a >= 360.0 ? 0.0 : a;
}

static struct acc_layout acc_layout(int nsuns)
{
	struct acc_layout l;

	l.sun = 0;
	l.shadow = 3 * nsuns;
	l.hits = l.shadow + 3;
	l.n = l.hits + 1;
	l.p = l.n + 3;
	l.albedo = l.p + 3;
	l.direct = l.albedo + 3;
	l.ambient = l.direct + 3;
	l.vis = l.ambient + 3;
	l.ao = l.vis + 1;
	l.stride = l.ao + 1;
	return l;
}

static float clamp01(float x)
{
	/* NaN -> 0; comparisons, not fminf/fmaxf, which stay libm calls without -ffast-math */
	return x > 0.0f ? (x < 1.0f ? x : 1.0f) : 0.0f;
}

/* material_sample_rgb() of two maps of one shape and UV transform, reading the taps once. */
static void sample_rgb_pair(const struct material_texture *a, const struct material_texture *b,
			    float u, float v, float lod, float rgb_a[3], float rgb_b[3])
{
	float pa[4], pb[4], tu, tv;

	material_uv(a, u, v, &tu, &tv);
	mipmap_sample_pair(&a->mip, &b->mip, tu, tv, lod, pa, pb);
	if (a->mip.channels >= 3) {
		rgb_a[0] = pa[0];
		rgb_a[1] = pa[1];
		rgb_a[2] = pa[2];
	} else {
		rgb_a[0] = rgb_a[1] = rgb_a[2] = pa[0];
	}
	rgb_b[0] = pb[0];	/* a normal map has at least 3 channels (texture.c refuses fewer) */
	rgb_b[1] = pb[1];
	rgb_b[2] = pb[2];
}

/* The level of detail of texture t for the footprint (du, dv per pixel step in x and y). */
static float texture_lod(const struct material_texture *t, const float duv[4])
{
	const float *s = t->map->scale;

	return mipmap_lod(&t->mip, duv[0] * s[0], duv[1] * s[1], duv[2] * s[0], duv[3] * s[1]);
}

/*
 * The surface footprint of a sample's pixel step (Igehy 1999): the ray
 * differentials transferred to the hit's tangent plane, dP = t dD - ((t
 * dD . N) / (D . N)) D, then into UV space by the triangle's gradients.
 * duv = (du/dx, dv/dx, du/dy, dv/dy).
 */
static void uv_footprint(const struct render_triangle *rt, const struct camera_ray *cr, float t,
			 struct vec3 ng, float duv[4])
{
	float dn = v3_dot(cr->dir, ng), inv_dn;
	struct vec3 dx = v3_scale(cr->ddx, t), dy = v3_scale(cr->ddy, t);

	/* at grazing angles the footprint stretches without bound; past 1/1000 it reads the coarsest levels anyway */
	if (fabsf(dn) < 1e-3f)
		dn = dn < 0.0f ? -1e-3f : 1e-3f;
	inv_dn = 1.0f / dn;
	dx = v3_sub(dx, v3_scale(cr->dir, v3_dot(dx, ng) * inv_dn));
	dy = v3_sub(dy, v3_scale(cr->dir, v3_dot(dy, ng) * inv_dn));
	duv[0] = v3_dot(rt->grad_u, dx);
	duv[1] = v3_dot(rt->grad_v, dx);
	duv[2] = v3_dot(rt->grad_u, dy);
	duv[3] = v3_dot(rt->grad_v, dy);
}

static struct vec3 interp3(const float *c, float b0, float b1, float b2)
{
	return v3(b0 * c[0] + b1 * c[3] + b2 * c[6], b0 * c[1] + b1 * c[4] + b2 * c[7],
		  b0 * c[2] + b1 * c[5] + b2 * c[8]);
}

/*
 * A texture-space skin sample's sun-independent part: the post-scatter
 * factor (skin_albedo.h) and its shadow view, the diffused ambient light
 * when the lightmaps hold it, else the talk's unblurred ambient term.
 */
static void skin_setup(const struct render_ctx *c, struct sample_point *sp, const struct skin_params *p)
{
	const struct render_options *opt = c->opt;
	const struct skin_light *sl = opt->skin;
	int ch;

	for (ch = 0; ch < 3; ch++)
		sp->post[ch] = skin_albedo_factor(sp->in.albedo[ch], 1.0 - p->albedo_mix);
	if (sl->has_ambient && sp->grouped) {
		sp->skin_ambient[0] = sp->skin_ambient[1] = sp->skin_ambient[2] = 0.0f;	/* the group's */
	} else if (sl->has_ambient) {
		skin_light_read(sl, sp->material, sl->nsuns, sp->in.u, sp->in.v_coord, sp->skin_ambient);
		for (ch = 0; ch < 3; ch++)
			sp->skin_ambient[ch] *= sp->post[ch];
	} else {
		for (ch = 0; ch < 3; ch++)
			sp->skin_ambient[ch] = opt->ambient_irradiance[ch] * sp->ao * sp->in.albedo[ch];
	}
}

/* Everything about one camera hit that does not depend on the sun. */
static void shade_setup(const struct render_ctx *c, const struct RTCRayHit *h,
			const struct camera_ray *cr, struct thread_scratch *ts, struct sample_point *sp)
{
	const struct render_scene *s = c->s;
	const struct mesh *m = &s->mesh;
	uint32_t tri = h->hit.primID;
	const uint32_t *tv = m->tri_verts + 3 * (size_t)tri;
	const struct render_material *rm = &s->materials.materials[s->tri_material[tri]];
	const float *v0 = m->positions + 3 * (size_t)tv[0], *v1 = m->positions + 3 * (size_t)tv[1];
	const float *v2 = m->positions + 3 * (size_t)tv[2];
	float b1 = h->hit.u, b2 = h->hit.v, b0 = 1.0f - b1 - b2, duv[4] = { 0, 0, 0, 0 };
	struct shade_input *in = &sp->in;
	struct vec3 ng = v3_load(s->rays.tri_normals + 3 * (size_t)tri), ni;
	float mapped[3] = { 0.5f, 0.5f, 1.0f };
	/* a diffuse and a normal map of one shape and UV transform are read together */
	int pair = rm->diffuse_normal_paired, back, k;

	sp->tri = tri;
	sp->material = s->tri_material[tri];
	for (k = 0; k < 3; k++)
		sp->p[k] = (double)b0 * v0[k] + (double)b1 * v1[k] + (double)b2 * v2[k];
	sp->magnitude = s->tris[tri].magnitude;
	sp->have_origin = 0;
	sp->b1 = b1;
	sp->b2 = b2;
	ni = v3_normalize_or(interp3(s->corner_normals + 9 * (size_t)tri, b0, b1, b2), ng);
	in->u = in->v_coord = 0.0f;
	if (m->corner_uvs) {
		const float *uv = m->corner_uvs + 6 * (size_t)tri;

		in->u = b0 * uv[0] + b1 * uv[2] + b2 * uv[4];
		in->v_coord = b0 * uv[1] + b1 * uv[3] + b2 * uv[5];
		uv_footprint(&s->tris[tri], cr, h->ray.tfar, ng, duv);
	}
	in->v = v3_scale(cr->dir, -1.0f);

	if (pair) {
		sample_rgb_pair(rm->tex[MAP_DIFFUSE], rm->tex[MAP_NORMAL], in->u, in->v_coord,
				texture_lod(rm->tex[MAP_DIFFUSE], duv), in->albedo, mapped);
	} else if (rm->tex[MAP_DIFFUSE]) {
		const struct material_texture *t = rm->tex[MAP_DIFFUSE];

		material_sample_rgb(t, in->u, in->v_coord, texture_lod(t, duv), in->albedo);
	} else {
		for (k = 0; k < 3; k++)
			in->albedo[k] = rm->albedo[k];
	}
	for (k = 0; k < 3; k++) {
		in->albedo[k] = clamp01(in->albedo[k]);
		in->specular[k] = 1.0f;
	}
	if ((rm->needs & SHADING_NEEDS_SPECULAR) && rm->tex[MAP_SPECULAR]) {
		const struct material_texture *t = rm->tex[MAP_SPECULAR];

		material_sample_rgb(t, in->u, in->v_coord, texture_lod(t, duv), in->specular);
	}
	in->mask = 1.0f;
	in->mask_given = 0;
	if ((rm->needs & SHADING_NEEDS_MASK) && rm->tex[MAP_MASK]) {
		const struct material_texture *t = rm->tex[MAP_MASK];

		in->mask = material_sample_first(t, in->u, in->v_coord, texture_lod(t, duv));
		in->mask_given = 1;
	}
	sp->ao = 1.0f;
	if (rm->tex[MAP_AO]) {
		const struct material_texture *t = rm->tex[MAP_AO];

		sp->ao = clamp01(material_sample_first(t, in->u, in->v_coord, texture_lod(t, duv)));
	}

	/* the frame and the mapped normal of the front side; a back face sees them negated */
	in->n = ni;
	in->t = in->b = v3(0.0f, 0.0f, 0.0f);	/* unread unless a normal map or the model needs them */
	if (rm->tex[MAP_NORMAL] || (rm->needs & SHADING_NEEDS_TANGENTS)) {
		if (s->corner_tangents)
			tangent_frame_at(s->corner_tangents, tri, b1, b2, ni, &in->t, &in->b);
		else
			v3_basis(ni, &in->t, &in->b);
	}
	if (rm->tex[MAP_NORMAL]) {
		const struct material_texture *t = rm->tex[MAP_NORMAL];

		if (!pair)
			material_sample_rgb(t, in->u, in->v_coord, texture_lod(t, duv), mapped);
		ts->fallback_normals += (size_t)material_map_normal(mapped, in->t, in->b, &in->n);
	}
	back = v3_dot(ng, cr->dir) > 0.0f;
	sp->back = back;
	if (back) {
		ng = v3_scale(ng, -1.0f);
		ni = v3_scale(ni, -1.0f);
		in->n = v3_scale(in->n, -1.0f);
	}
	in->ng = ni;
	sp->ng = ng;
	sp->skin = c->opt->skin && shading_texture_space(rm->shading.model);
	sp->grouped = sp->skin && rm->shading.model == MODEL_SKIN_12TAP_COMBINED;
	if (sp->skin)
		skin_setup(c, sp, &rm->shading.skin);
}

/*
 * The shadow ray origin: the lifted hit, off the triangle's plane on the
 * viewer's side, which is the side the shading normal faces.  Rays are
 * cast only where N.L > 0, so they leave by that side even where the
 * facet itself faces away from the sun (the terminator band of a faceted
 * mesh): starting below would send them through the mesh.
 */
static struct vec3 shadow_origin(const struct render_scene *s, struct sample_point *sp)
{
	if (!sp->have_origin) {
		double p[3];

		render_scene_lift(s, sp->tri, sp->b1, sp->b2, sp->back, sp->p, p);
		sp->origin = ray_offset_origin(p, sp->ng, sp->magnitude);
		sp->have_origin = 1;
	}
	return sp->origin;
}

/* Shadow rays of every hit that faces sun k, then its direct term, accumulated. */
static void shade_sun(const struct render_ctx *c, struct thread_scratch *ts, int n, int k,
		      int sample, const int *pixel_index, const int *acc_index)
{
	const struct render_options *opt = c->opt;
	const struct sun *sun = &c->suns[k];
	const struct acc_layout *lay = &c->lay;
	int S = opt->sun_samples, i, q, nshadow = 0;
	double t0 = clock_wall_seconds(), t1, t2;

	for (i = 0; i < n; i++) {
		struct sample_point *sp = &ts->sp[i];
		const struct render_material *rm;

		float nl;

		sp->shadow_first = -1;
		if (sp->material < 0)
			continue;
		rm = &c->s->materials.materials[sp->material];
		nl = v3_dot(sp->in.n, sun->l);
		/*
		 * Rays only where N.L > 0.  Past the terminator, where a wrapping
		 * model (wrap, hair) still lights down to its horizon, the sun is
		 * behind the surface and any ray would report the surface itself:
		 * that band is left unshadowed, as the talk's hair takes no
		 * self-shadowing and a game applies wrap there without a shadow test.
		 */
		sp->visibility = nl > rm->horizon ? 1.0f : 0.0f;
		if (!(nl > 0.0f) || !(nl > rm->horizon))
			continue;
		sp->shadow_first = nshadow;
		for (q = 0; q < S; q++) {
			/* point sample * S + q of the set: the pixel's N x N x S points stratify the disc */
			struct vec3 d = sun->l;

			if (sun->one_minus_cos > 0.0f)
				d = sun_disc_dir(sun, &c->disc[sample * S + q],
						 sun_disc_turn(c->rotation, (uint32_t)pixel_index[i]));
			ray_set(&ts->shadow[nshadow++], shadow_origin(c->s, sp), d, INFINITY, sp->tri);
		}
	}
	if (nshadow)
		ray_occluded_coherent(&c->s->rays, ts->shadow, (unsigned)nshadow);
	ts->shadow_rays += (size_t)nshadow;
	t1 = clock_wall_seconds();
	for (i = 0; i < n; i++) {
		struct sample_point *sp = &ts->sp[i];
		const struct render_material *rm;
		struct shade_output out;
		float vis, *a;
		int ch;

		if (sp->material < 0)
			continue;
		rm = &c->s->materials.materials[sp->material];
		vis = sp->visibility;
		if (sp->shadow_first >= 0) {
			int open = 0;

			for (q = 0; q < S; q++)
				open += ts->shadow[sp->shadow_first + q].tfar >= 0.0f;	/* occluded: -inf */
			vis = (float)open / (float)S;
		}
		sp->in.l = sun->l;
		shade_eval(&rm->shading, &sp->in, &out);
		a = ts->acc + (size_t)acc_index[i] * (size_t)lay->stride;
		if (sp->skin) {
			/* the diffused light (sun and ambient) from texture space, the specular unblurred */
			float light[3] = { 0.0f, 0.0f, 0.0f };

			if (!sp->grouped)	/* else the group's, after the tile's last sample */
				skin_light_read(opt->skin, sp->material, k, sp->in.u, sp->in.v_coord, light);
			for (ch = 0; ch < 3; ch++) {
				float beauty = opt->sun_irradiance[ch] * vis * out.direct[ch] + sp->post[ch] * light[ch];

				a[lay->sun + 3 * k + ch] += beauty;
				if (k == 0) {
					a[lay->shadow + ch] += sp->skin_ambient[ch];
					a[lay->direct + ch] += beauty - sp->skin_ambient[ch];
					a[lay->ambient + ch] += sp->skin_ambient[ch];
				}
			}
			if (k == 0)
				a[lay->vis] += vis;
			continue;
		}
		for (ch = 0; ch < 3; ch++) {
			float direct = opt->sun_irradiance[ch] * vis * out.direct[ch];
			float ambient = opt->ambient_irradiance[ch] * sp->ao * sp->in.albedo[ch] *
					out.ambient_scale[ch];

			a[lay->sun + 3 * k + ch] += direct + ambient;
			if (k == 0) {
				a[lay->shadow + ch] += ambient;
				a[lay->direct + ch] += direct;
				a[lay->ambient + ch] += ambient;
			}
		}
		if (k == 0)
			a[lay->vis] += vis;
	}
	t2 = clock_wall_seconds();
	ts->shadow_s += t1 - t0;
	ts->shading_s += t2 - t1;
}

/* Sample sp joins pixel i's group of its triangle (aa2 = aa^2 groups a pixel at most). */
static void skin_group_add(struct thread_scratch *ts, int aa2, int i, const struct sample_point *sp)
{
	struct skin_group *g = ts->group + (size_t)i * (size_t)aa2;
	int j, n = ts->ngroups[i], ch;

	for (j = 0; j < n && g[j].tri != sp->tri; j++)
		;
	if (j == n) {
		memset(&g[j], 0, sizeof(g[j]));
		g[j].tri = sp->tri;
		g[j].material = sp->material;
		ts->ngroups[i]++;
	}
	g[j].u += sp->in.u;
	g[j].v += sp->in.v_coord;
	for (ch = 0; ch < 3; ch++)
		g[j].post[ch] += sp->post[ch];
	g[j].count++;
}

/*
 * Every group's diffused light, read once at its mean UV, added where
 * shade_sun() and skin_setup() add a sample's: each sun's frame and the
 * direct AOV, and the ambient one's to the shadow view and the ambient
 * AOV (and out of the direct one).
 */
static void skin_groups_shade(const struct render_ctx *c, struct thread_scratch *ts, int n)
{
	const struct skin_light *sl = c->opt->skin;
	const struct acc_layout *lay = &c->lay;
	int aa2 = c->opt->aa * c->opt->aa, i, j, k, ch;

	for (i = 0; i < n; i++) {
		float *a = ts->acc + (size_t)i * (size_t)lay->stride;

		for (j = 0; j < ts->ngroups[i]; j++) {
			const struct skin_group *g = ts->group + (size_t)i * (size_t)aa2 + j;
			float inv = 1.0f / (float)g->count, u = g->u * inv, v = g->v * inv, light[3];

			for (k = 0; k < c->opt->nsuns; k++) {
				skin_light_read(sl, g->material, k, u, v, light);
				for (ch = 0; ch < 3; ch++) {
					float t = g->post[ch] * light[ch];

					a[lay->sun + 3 * k + ch] += t;
					if (k == 0)
						a[lay->direct + ch] += t;
				}
			}
			if (!sl->has_ambient)
				continue;
			skin_light_read(sl, g->material, sl->nsuns, u, v, light);
			for (ch = 0; ch < 3; ch++) {
				float t = g->post[ch] * light[ch];

				a[lay->shadow + ch] += t;
				a[lay->ambient + ch] += t;
				a[lay->direct + ch] -= t;
			}
		}
	}
}

static void render_tile(const struct render_ctx *c, struct thread_scratch *ts, int tile)
{
	const struct render_options *opt = c->opt;
	const struct camera *cam = c->cam;
	const struct acc_layout *lay = &c->lay;
	struct render_result *res = c->res;
	int x0 = (tile % c->ntx) * TILE, y0 = (tile / c->ntx) * TILE;
	int x1 = x0 + TILE < cam->width ? x0 + TILE : cam->width;
	int y1 = y0 + TILE < cam->height ? y0 + TILE : cam->height;
	int N = opt->aa, tw = x1 - x0, n = tw * (y1 - y0), pixel_index[TILE_PIXELS], acc_index[TILE_PIXELS];
	float inv_n = 1.0f / (float)N;
	int s, i, k, x, y;

	memset(ts->acc, 0, (size_t)n * (size_t)lay->stride * sizeof(float));
	memset(ts->ngroups, 0, (size_t)n * sizeof(int));
	for (i = 0, y = y0; y < y1; y++)
		for (x = x0; x < x1; x++, i++) {
			pixel_index[i] = y * cam->width + x;
			acc_index[i] = i;
		}
	for (s = 0; s < N * N; s++) {
		float ox = ((float)(s % N) + 0.5f) * inv_n, oy = ((float)(s / N) + 0.5f) * inv_n;
		double t0 = clock_wall_seconds(), t1, t2;

		for (i = 0, y = y0; y < y1; y++)
			for (x = x0; x < x1; x++, i++) {
				struct RTCRayHit *h = &ts->prim[i];

				ray_set(&h->ray, cam->origin, camera_ray_dir(cam, (float)x + ox, (float)y + oy),
					INFINITY, RAY_NO_ORIGIN);
				h->hit.geomID = RTC_INVALID_GEOMETRY_ID;
				h->hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
			}
		ray_intersect_camera(&c->s->rays, ts->prim, (unsigned)n);
		t1 = clock_wall_seconds();
		for (i = 0; i < n; i++) {
			struct sample_point *sp = &ts->sp[i];
			struct camera_ray cr;
			float *a;

			if (ts->prim[i].hit.geomID == RTC_INVALID_GEOMETRY_ID) {
				sp->material = -1;
				continue;
			}
			/* the differentials only where they are used; one sample's share of the pixel */
			cr.origin = cam->origin;
			cr.dir = v3(ts->prim[i].ray.dir_x, ts->prim[i].ray.dir_y, ts->prim[i].ray.dir_z);
			camera_ray_differentials(cam, cr.dir, &cr.ddx, &cr.ddy);
			cr.ddx = v3_scale(cr.ddx, inv_n);
			cr.ddy = v3_scale(cr.ddy, inv_n);
			shade_setup(c, &ts->prim[i], &cr, ts, sp);
			if (sp->grouped)
				skin_group_add(ts, N * N, i, sp);
			ts->material_samples[sp->material]++;
			ts->covered++;
			a = ts->acc + (size_t)i * (size_t)lay->stride;
			a[lay->hits] += 1.0f;
			if (opt->want_aovs) {
				for (k = 0; k < 3; k++) {
					a[lay->p + k] += (float)sp->p[k];
					a[lay->albedo + k] += sp->in.albedo[k];
				}
				a[lay->n] += sp->in.n.x;
				a[lay->n + 1] += sp->in.n.y;
				a[lay->n + 2] += sp->in.n.z;
				a[lay->ao] += sp->ao;
			}
		}
		t2 = clock_wall_seconds();
		ts->primary_s += t1 - t0;
		ts->shading_s += t2 - t1;
		for (k = 0; k < opt->nsuns; k++)
			shade_sun(c, ts, n, k, s, pixel_index, acc_index);
	}
	if (opt->skin) {
		double t0 = clock_wall_seconds();

		skin_groups_shade(c, ts, n);
		ts->shading_s += clock_wall_seconds() - t0;
	}

	/* means over the pixel's samples (frames) or its covered samples (AOVs) */
	for (i = 0, y = y0; y < y1; y++)
		for (x = x0; x < x1; x++, i++) {
			const float *a = ts->acc + (size_t)i * (size_t)lay->stride;
			float cov = a[lay->hits] * inv_n * inv_n, per = inv_n * inv_n;
			float inv_hits = a[lay->hits] > 0.0f ? 1.0f / a[lay->hits] : 0.0f;
			float *px;
			int ch;

			for (k = 0; k < opt->nsuns; k++) {
				px = image_at(&res->sun[k], x, y);
				for (ch = 0; ch < 3; ch++)
					px[ch] = a[lay->sun + 3 * k + ch] * per;
				px[3] = cov;
			}
			px = image_at(&res->shadow, x, y);
			for (ch = 0; ch < 3; ch++)
				px[ch] = a[lay->shadow + ch] * per;
			px[3] = cov;
			if (!opt->want_aovs)
				continue;
			{
				struct vec3 nn = v3_normalize_or(v3_load(a + lay->n), v3(0, 0, 0));
				static const int rgb_layer[5] = { AOV_P, AOV_ALBEDO, AOV_DIRECT, AOV_AMBIENT, -1 };
				const int rgb_offset[4] = { lay->p, lay->albedo, lay->direct, lay->ambient };
				int l;

				px = image_at(&res->aov[AOV_N], x, y);
				px[0] = nn.x;
				px[1] = nn.y;
				px[2] = nn.z;
				for (l = 0; rgb_layer[l] >= 0; l++) {
					px = image_at(&res->aov[rgb_layer[l]], x, y);
					for (ch = 0; ch < 3; ch++)
						px[ch] = a[rgb_offset[l] + ch] * inv_hits;
				}
				*image_at(&res->aov[AOV_VISIBILITY], x, y) = a[lay->vis] * inv_hits;
				*image_at(&res->aov[AOV_AO], x, y) = a[lay->ao] * inv_hits;
				*image_at(&res->aov[AOV_COVERAGE], x, y) = cov;
			}
		}
}

static int validate(const struct camera *cam, const struct render_options *opt, struct error *err)
{
	if (cam->width <= 0 || cam->height <= 0)
		return error_set(err, ERR_INVALID, "image size %dx%d is empty", cam->width, cam->height);
	if (opt->aa < 1 || opt->aa > RENDER_MAX_AA)
		return error_set(err, ERR_INVALID, "--aa %d is not in 1..%d", opt->aa, RENDER_MAX_AA);
	if (opt->sun_samples < 1 || opt->sun_samples > RENDER_MAX_SUN_SAMPLES)
		return error_set(err, ERR_INVALID, "--sun-samples %d is not in 1..%d", opt->sun_samples,
				 RENDER_MAX_SUN_SAMPLES);
	if (opt->nsuns < 1 || opt->nsuns > RENDER_MAX_SUNS || !opt->suns)
		return error_set(err, ERR_INVALID, "%d suns is not in 1..%d", opt->nsuns, RENDER_MAX_SUNS);
	if (!(opt->sun_angular_diameter_deg >= 0.0 && opt->sun_angular_diameter_deg < 90.0))
		return error_set(err, ERR_INVALID, "sun angular diameter %g is not in [0, 90)",
				 opt->sun_angular_diameter_deg);
	return 0;
}

/* Every texture-space skin material in use has its light, for these suns. */
static int validate_skin(const struct render_scene *s, const struct render_options *opt, struct error *err)
{
	const struct material_set *ms = &s->materials;
	size_t t;

	for (t = 0; t < s->mesh.ntris; t++) {
		int i = s->tri_material[t];

		if (!shading_texture_space(ms->materials[i].shading.model))
			continue;
		if (!skin_light_has(opt->skin, i) || opt->skin->nsuns != opt->nsuns)
			return error_set(err, ERR_INVALID, "material '%s' (%s) has no texture-space light for "
					 "these %d suns (skin_light.h)", ms->materials[i].name,
					 shading_model_name(ms->materials[i].shading.model), opt->nsuns);
	}
	return 0;
}

static int alloc_result(struct render_result *res, const struct camera *cam,
			const struct render_options *opt, int nmaterials, struct error *err)
{
	static const int aov_channels[AOV_COUNT] = { 3, 3, 3, 3, 3, 1, 1, 1 };
	int k;

	memset(res, 0, sizeof(*res));
	res->width = cam->width;
	res->height = cam->height;
	res->sun = calloc((size_t)opt->nsuns, sizeof(*res->sun));
	res->stats.material_samples = calloc((size_t)nmaterials, sizeof(size_t));
	if (!res->sun || !res->stats.material_samples)
		return error_set(err, ERR_NOMEM, "out of memory for %d frames", opt->nsuns);
	res->nsuns = opt->nsuns;
	for (k = 0; k < opt->nsuns; k++)
		if (image_alloc(&res->sun[k], cam->width, cam->height, 4, err))
			return -1;
	if (image_alloc(&res->shadow, cam->width, cam->height, 4, err))
		return -1;
	for (k = 0; opt->want_aovs && k < AOV_COUNT; k++)
		if (image_alloc(&res->aov[k], cam->width, cam->height, aov_channels[k], err))
			return -1;
	return 0;
}

static void scratch_free(struct thread_scratch *ts)
{
	free(ts->prim);
	free(ts->sp);
	free(ts->shadow);
	free(ts->acc);
	free(ts->group);
	free(ts->ngroups);
	free(ts->material_samples);
}

static int scratch_alloc(struct thread_scratch *ts, const struct render_ctx *c, int nmaterials)
{
	memset(ts, 0, sizeof(*ts));
	/* Embree reads ray streams best 16-byte aligned; malloc gives that on x86-64 glibc */
	ts->prim = malloc(TILE_PIXELS * sizeof(*ts->prim));
	ts->sp = malloc(TILE_PIXELS * sizeof(*ts->sp));
	ts->shadow = malloc((size_t)TILE_PIXELS * (size_t)c->opt->sun_samples * sizeof(*ts->shadow));
	ts->acc = malloc((size_t)TILE_PIXELS * (size_t)c->lay.stride * sizeof(float));
	ts->group = malloc((size_t)TILE_PIXELS * (size_t)(c->opt->aa * c->opt->aa) * sizeof(*ts->group));
	ts->ngroups = malloc(TILE_PIXELS * sizeof(*ts->ngroups));
	ts->material_samples = calloc((size_t)nmaterials, sizeof(size_t));
	if (ts->prim && ts->sp && ts->shadow && ts->acc && ts->group && ts->ngroups && ts->material_samples)
		return 0;
	scratch_free(ts);
	return -1;
}

int render_frames(const struct render_scene *s, const struct camera *cam,
		  const struct render_options *opt, struct render_result *res, struct error *err)
{
	struct render_ctx c;
	int nmaterials = s->materials.nmaterials + 1, ntiles, k, failed = 0, team = 1, npoints;
	int threads = opt->threads > 0 ? opt->threads : omp_get_max_threads();
	double t0, wall, busy = 0.0;
	double primary_s = 0.0, shading_s = 0.0, shadow_s = 0.0;
	double primary_cpu = 0.0, shading_cpu = 0.0, shadow_cpu = 0.0;

	memset(res, 0, sizeof(*res));
	if (validate(cam, opt, err) || validate_skin(s, opt, err))
		return -1;
	if (alloc_result(res, cam, opt, nmaterials, err)) {
		render_result_release(res);
		return -1;
	}
	memset(&c, 0, sizeof(c));
	c.s = s;
	c.cam = cam;
	c.opt = opt;
	c.res = res;
	c.lay = acc_layout(opt->nsuns);
	c.ntx = (cam->width + TILE - 1) / TILE;
	c.nty = (cam->height + TILE - 1) / TILE;
	c.suns = malloc((size_t)opt->nsuns * sizeof(*c.suns));
	if (!c.suns) {
		render_result_release(res);
		return error_set(err, ERR_NOMEM, "out of memory for %d suns", opt->nsuns);
	}
	for (k = 0; k < opt->nsuns; k++)
		c.suns[k] = sun_make(opt->suns[k], opt->sun_angular_diameter_deg);
	npoints = opt->aa * opt->aa * opt->sun_samples;
	c.disc = malloc((size_t)npoints * sizeof(*c.disc));
	if (!c.disc) {
		free(c.suns);
		render_result_release(res);
		return error_set(err, ERR_NOMEM, "out of memory for the sun's disc samples");
	}
	sun_disc_points(c.disc, npoints, sun_disc_one_minus_cos(opt->sun_angular_diameter_deg));
	sun_disc_rotations(c.rotation);
	ntiles = c.ntx * c.nty;
	t0 = clock_wall_seconds();
	#pragma omp parallel num_threads(threads) \
		reduction(+:primary_s, shading_s, shadow_s, primary_cpu, shading_cpu, shadow_cpu)
	{
		struct thread_scratch ts;
		int tile, ok = !scratch_alloc(&ts, &c, nmaterials);
		/* the thread's CPU time, split between the passes as their wall times are */
		double cpu0 = clock_thread_seconds(), cpu, mono;

		ray_thread_init();
		#pragma omp single
		team = omp_get_num_threads();
		if (!ok) {
			#pragma omp atomic write
			failed = 1;
		}
		#pragma omp for schedule(dynamic, 1)
		for (tile = 0; tile < ntiles; tile++)
			if (ok)
				render_tile(&c, &ts, tile);
		if (ok) {
			#pragma omp critical
			{
				int m;

				for (m = 0; m < nmaterials; m++)
					res->stats.material_samples[m] += ts.material_samples[m];
				res->stats.fallback_normals += ts.fallback_normals;
				res->stats.shadow_rays += ts.shadow_rays;
				res->stats.covered_samples += ts.covered;
			}
			primary_s += ts.primary_s;
			shading_s += ts.shading_s;
			shadow_s += ts.shadow_s;
			cpu = clock_thread_seconds() - cpu0;
			mono = ts.primary_s + ts.shading_s + ts.shadow_s;
			if (mono > 0.0) {
				primary_cpu += cpu * ts.primary_s / mono;
				shading_cpu += cpu * ts.shading_s / mono;
				shadow_cpu += cpu * ts.shadow_s / mono;
			}
			scratch_free(&ts);
		}
	}
	wall = clock_wall_seconds() - t0;
	free(c.suns);
	free(c.disc);
	if (failed) {
		render_result_release(res);
		return error_set(err, ERR_NOMEM, "out of memory for the render's per-thread buffers");
	}
	res->stats.threads = team;
	res->stats.primary_rays = (size_t)cam->width * (size_t)cam->height * (size_t)(opt->aa * opt->aa);
	busy = primary_s + shading_s + shadow_s;
	res->stats.wall_ms = 1e3 * wall;
	res->stats.primary_cpu_ms = 1e3 * primary_cpu;
	res->stats.shading_cpu_ms = 1e3 * shading_cpu;
	res->stats.shadow_cpu_ms = 1e3 * shadow_cpu;
	if (busy > 0.0) {
		res->stats.primary_ms = 1e3 * wall * primary_s / busy;
		res->stats.shading_ms = 1e3 * wall * shading_s / busy;
		res->stats.shadow_ms = 1e3 * wall * shadow_s / busy;
	}
	return 0;
}

void render_result_release(struct render_result *res)
{
	int k;

	if (!res)
		return;
	for (k = 0; res->sun && k < res->nsuns; k++)
		image_release(&res->sun[k]);
	free(res->sun);
	image_release(&res->shadow);
	for (k = 0; k < AOV_COUNT; k++)
		image_release(&res->aov[k]);
	free(res->stats.material_samples);
	memset(res, 0, sizeof(*res));
}

double render_mean_luminance(const struct image *frame)
{
	size_t i, n = (size_t)frame->width * (size_t)frame->height;
	double lum = 0.0, cov = 0.0;

	if (frame->channels < 4)
		return 0.0;
	for (i = 0; i < n; i++) {
		const float *p = frame->data + 4 * i;

		lum += 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
		cov += p[3];
	}
	return cov > 0.0 ? lum / cov : 0.0;
}
