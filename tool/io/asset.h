/*
 * asset.h - asset manifests (*.asset, INI), read by check and render.
 *
 *   [asset]
 *   name = drake                 ; default: the file's base name
 *   mesh = drake.obj             ; optional; paths are relative to the .asset file
 *   units_per_mm = 0.1           ; mesh units per millimetre (here centimetres):
 *                                ; the skin models' scattering distances are in mm
 *
 *   [material skin]              ; NAME = the OBJ usemtl name
 *   role = skin                  ; face | skin | hair | cloth | default
 *                                ; (omitted: the map names decide, docs/rules.md)
 *   model = skin_sss             ; shading model (render checks the name)
 *   diffuse = drake_skin_col.png ; maps: every map role (core/map_role.h)
 *   ao = drake_ao.png            ; or an orm map, whose AO channel feeds the AO checks:
 *   orm = drake_orm.png          ; packed occlusion, roughness, metallic (R G B)
 *   orm.channels = ao roughness metallic   ; what each channel holds (R first)
 *   metallic = drake_metal.png   ; a separate metalness map
 *   ao.channel = r               ; MAP.channel: r g b a (one channel of any map)
 *   diffuse.colorspace = sRGB    ; MAP.colorspace: decode from this space
 *   model.wrap = 0.2             ; model.* keys are kept, unparsed, for render
 *   uv_flip = v                  ; u | v | uv | none: every map of the material is read
 *                                ; mirrored (v' = 1 - v), for maps painted upside down
 *                                ; against the mesh's UVs; applied through each map's
 *                                ; UV transform (offset + scale * uv)
 *
 * The loader checks the syntax and the key names; it does not open the
 * maps or the mesh, so one missing map fails only that map (the caller
 * reports it with the line that named it).  A bare mesh with an MTL file is
 * an asset with defaults: asset_from_mesh().
 */
#ifndef LT_ASSET_H
#define LT_ASSET_H

#include "core/error.h"
#include "core/map_role.h"
#include "core/mesh.h"

#define ASSET_NMAPS MAP_ROLE_COUNT	/* maps by enum map_role (core/map_role.h) */

enum material_role {
	MATERIAL_DEFAULT = 0,
	MATERIAL_FACE,
	MATERIAL_SKIN,
	MATERIAL_HAIR,
	MATERIAL_CLOTH
};
#define MATERIAL_ROLE_NONE ((enum material_role)-1)	/* no material role known */

#define ASSET_PATH_MAX 4096

struct asset_map {
	char path[ASSET_PATH_MAX];	/* resolved against the asset's folder; "" = none */
	int channel;			/* 0..3 for a packed map, -1 = all channels */
	char colorspace[64];		/* "" = not given */
	int line;			/* line of the key that named it (the MTL's, from a mesh) */
	int colorspace_line;		/* line of MAP.colorspace, 0 = not given */
	float scale[2], offset[2];	/* uv' = offset + scale * uv (an MTL's -s, -o); 1 1, 0 0 */
	struct map_packing packing;	/* a packed map's channels (orm.channels); 0 channels = the default */
	int packing_line;		/* line of MAP.channels, 0 = not given */
};

struct asset_param {			/* a model.* key, for render */
	char key[64];			/* without the "model." prefix */
	char value[256];
	int line;
};

struct asset_material {
	char name[MESH_NAME_MAX];
	enum material_role role;
	int role_given;			/* 0: no 'role' key (role is MATERIAL_DEFAULT) */
	char model[64];			/* "" = the role's default */
	int model_line;			/* line of the 'model' key, 0 = not given */
	struct asset_map maps[ASSET_NMAPS];
	float kd[3];			/* diffuse colour where there is no diffuse map (MTL Kd) */
	int has_kd;
	struct asset_param *params;
	int nparams;
	int uv_flip;			/* ASSET_FLIP_U | ASSET_FLIP_V, already in the maps' transforms */
	int uv_flip_line;		/* 0 = not given */
	int line;
};

/* uv_flip's bits (the same as check's layout readings: u is bit 0, v bit 1). */
#define ASSET_FLIP_U 1
#define ASSET_FLIP_V 2

struct asset {
	char path[ASSET_PATH_MAX];	/* the .asset file (or the mesh, for asset_from_mesh) */
	char named_in[ASSET_PATH_MAX];	/* the file the maps' lines are in: the .asset, or the mesh's MTL */
	char name[128];
	char mesh[ASSET_PATH_MAX];	/* resolved; "" = no mesh */
	int mesh_line;
	double units_per_mm;		/* mesh units per mm; 0 = not given (a bare mesh never gives one) */
	int units_per_mm_line;
	struct asset_material *materials;
	int nmaterials;
};

/* Errors name the file and line: "drake.asset:7: unknown key 'difuse'". */
int asset_load(const char *path, struct asset *a, struct error *err);
/*
 * One material per mesh material, role default, its maps and Kd from the
 * MTL (map_Kd, norm / map_Bump, map_Ks, map_d, map_Pm, map_Pr), resolved
 * against the mesh.
 */
int asset_from_mesh(const char *mesh_path, const struct mesh *m, struct asset *a,
		    struct error *err);
void asset_release(struct asset *a);	/* NULL-safe, idempotent */

const char *material_role_name(enum material_role r);	/* "face", ... */
int material_role_parse(const char *s, enum material_role *out);	/* 0, or -1 if unknown */
/* The material of that name, or NULL. */
const struct asset_material *asset_find_material(const struct asset *a, const char *name);

#endif
