/*
 * shade_skin.c - the per-point part of the skin.* models (Hable 2010,
 * "Uncharted 2: Character Lighting and Shading"; docs/skin.md):
 *
 *   skin.lambert          albedo * max(N.L, 0)               (approach 1)
 *   skin.bent_normals     albedo_c * saturate(N_c.L)          (approach 4)
 *   skin.blended_normals  albedo_c * lerp(N.L, G.L, b_c)      (approach 5)
 *   the texture-space models (skin.sog, skin.12tap_*, skin.reference):
 *                         no diffuse here, ambient_scale 0: their diffuse
 *                         and ambient light arrive diffused from the
 *                         texture-space passes (render/skin_light.h)
 *
 * and, for every one, the same Kelemen/Szirmay-Kalos specular
 * (render/skin_specular.h), white, its rho_s scaled by the specular map's
 * luminance, never blurred.  Keeping the specular identical across the
 * approaches makes their differences in --compare the diffusion's alone.
 *
 * Invariant: direct is finite and within shade_skin_bound(): the diffuse
 * factors lie in [0, 1] (skin_normals.h), the specular below
 * skin_specular_bound() (10 rho_s times the lobe's peak).
 */
#include "render/shade_models.h"
#include "render/skin_normals.h"
#include "render/skin_specular.h"

/* The specular map as rho_s's mask: its Rec. 709 luminance (ITU-R BT.709), in [0, 1]. */
static float specular_mask(const struct shade_point *p)
{
	return 0.2126f * p->specular[0] + 0.7152f * p->specular[1] + 0.0722f * p->specular[2];
}

void shade_skin(const struct skin_params *sp, enum shading_model m, const struct shade_point *p,
		struct shade_output *out)
{
	float diffuse[3] = { 0.0f, 0.0f, 0.0f }, ambient = 1.0f, spec;
	int c;

	switch (m) {
	case MODEL_SKIN_LAMBERT:
		diffuse[0] = diffuse[1] = diffuse[2] = shade_max(p->nl, 0.0f);
		break;
	case MODEL_SKIN_BENT_NORMALS:
		skin_bent_normals(p->n, p->g, p->l, sp->bent, diffuse);
		break;
	case MODEL_SKIN_BLENDED_NORMALS:
		skin_blended_normals(p->n, p->g, p->l, sp->blend, diffuse);
		break;
	default:
		ambient = 0.0f;		/* a texture-space model: the renderer adds its diffused light */
		break;
	}
	spec = skin_specular_ks(p->n, p->l, p->v, &sp->specular) * specular_mask(p);
	for (c = 0; c < 3; c++) {
		out->direct[c] = p->albedo[c] * diffuse[c] + spec;
		out->ambient_scale[c] = ambient;
	}
}

void shade_skin_bound(const struct skin_params *sp, enum shading_model m, float *direct_max,
		      float *ambient_scale_max)
{
	/* the specular map's luminance <= 1; rounded up by a float's step so the float spec stays under */
	float spec = (float)(skin_specular_bound(&sp->specular) * (1.0 + 1e-6));

	*direct_max = (shading_texture_space(m) ? 0.0f : 1.0f) + spec;
	*ambient_scale_max = shading_texture_space(m) ? 0.0f : 1.0f;
}
