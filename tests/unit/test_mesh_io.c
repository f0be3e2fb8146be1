/*
 * test_mesh_io.c - mesh loading (io/mesh_io.h): per-corner
 * UVs and normals, welding, fan triangulation, materials by usemtl name,
 * topology facts, every refused input, and the real meshes in ../shared.
 * Small inputs are written into a private folder under /tmp (scratch.h),
 * removed when the test exits.
 */
#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include "io/mesh_io.h"
#include "test.h"
#include "test_data.h"
#include "scratch.h"

/* The scratch folder, made on first use and removed at exit. */
static const char *dir(void)
{
	if (!scratch[0]) {
		scratch_open("lt_mesh_io");
		atexit(scratch_close);
	}
	return scratch;
}

static void write_file(const char *name, const void *data, size_t size)
{
	char path[512];
	FILE *f;

	snprintf(path, sizeof(path), "%s/%s", dir(), name);
	f = fopen(path, "wb");
	if (!f) {
		fprintf(stderr, "cannot write '%s': %s\n", path, strerror(errno));
		exit(2);
	}
	fwrite(data, 1, size, f);
	fclose(f);
}

static void write_text(const char *name, const char *text)
{
	write_file(name, text, strlen(text));
}

/* Loads dir()/name; returns mesh_read's status. */
static int load(const char *name, struct mesh *m, struct error *err)
{
	char path[512];

	snprintf(path, sizeof(path), "%s/%s", dir(), name);
	error_clear(err);
	return mesh_read(path, m, err);
}

/* Expects the load to fail with code and a message containing both words. */
static void expect_refused(const char *name, enum err_code code, const char *word)
{
	struct mesh m;
	struct error err = ERROR_INIT;
	int rc = load(name, &m, &err);

	CHECK(rc == -1);
	CHECK(err.code == code);
	CHECK(strstr(err.msg, name) != NULL);
	if (!strstr(err.msg, word)) {
		fprintf(stderr, "  '%s': message '%s' lacks '%s'\n", name, err.msg, word);
		CHECK(strstr(err.msg, word) != NULL);
	}
	CHECK(m.positions == NULL && m.ntris == 0);
	mesh_release(&m);
}

static const float *uv_of(const struct mesh *m, size_t t, int c)
{
	return m->corner_uvs + 6 * t + 2 * c;
}

static void test_version(void)
{
	CHECK(!strcmp(mesh_io_version(), "OpenMesh 9.0"));
}

static void test_quad_with_uvs(void)
{
	struct mesh m;
	struct error err = ERROR_INIT;

	write_text("quad.obj",
		   "# a unit quad, one polygon\n"
		   "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
		   "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
		   "f 1/1 2/2 3/3 4/4\n");
	CHECK_OK(load("quad.obj", &m, &err), &err);
	CHECK(m.nverts == 4);
	CHECK(m.ntris == 2);
	CHECK(m.corner_uvs != NULL);
	CHECK(m.corner_normals == NULL);
	if (m.ntris == 2 && m.corner_uvs) {
		/* fan from the first corner: (1 2 3), (1 3 4) */
		CHECK(m.tri_verts[0] == 0 && m.tri_verts[1] == 1 && m.tri_verts[2] == 2);
		CHECK(m.tri_verts[3] == 0 && m.tri_verts[4] == 2 && m.tri_verts[5] == 3);
		CHECK(uv_of(&m, 0, 1)[0] == 1.0f && uv_of(&m, 0, 1)[1] == 0.0f);
		CHECK(uv_of(&m, 1, 2)[0] == 0.0f && uv_of(&m, 1, 2)[1] == 1.0f);
		CHECK(m.tri_material[0] == MESH_NO_MATERIAL && m.tri_material[1] == MESH_NO_MATERIAL);
	}
	CHECK(m.nmaterials == 0);
	CHECK(m.topo.source_faces == 1);
	CHECK(m.topo.boundary_edges == 4);
	CHECK(m.topo.uv_seam_edges == 0);
	CHECK(m.topo.nonmanifold_edges == 0);
	CHECK(m.topo.degenerate_faces == 0);
	CHECK(m.topo.skipped_faces == 0);
	mesh_release(&m);
	mesh_release(&m);	/* idempotent */
}

/*
 * A unit cube unfolded as a cross into a 3 x 4 grid: bottom in the middle,
 * the four sides around it, the top beyond +Y.  Five cube edges are shared
 * inside the net; the other seven are UV seams.  Each corner gets its own
 * vt line, so the seam test must compare values, not vt indices.
 */
static void cube_uv(int face, const float p[3], float uv[2])
{
	float x = p[0], y = p[1], z = p[2], u = 0, v = 0;

	switch (face) {
	case 0: u = 1 + x; v = 1 + y; break;	/* bottom, z = 0 */
	case 1: u = 1 + x; v = 4 - y; break;	/* top, z = 1 */
	case 2: u = 1 + x; v = 1 - z; break;	/* -Y */
	case 3: u = 1 + x; v = 2 + z; break;	/* +Y */
	case 4: u = 1 - z; v = 1 + y; break;	/* -X */
	case 5: u = 2 + z; v = 1 + y; break;	/* +X */
	}
	uv[0] = u / 3;
	uv[1] = v / 4;
}

static void test_cube_uv_seams(void)
{
	static const float pos[8][3] = {
		{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
		{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1},
	};
	/* outward-facing quads, 1-based */
	static const int quads[6][4] = {
		{1, 4, 3, 2}, {5, 6, 7, 8}, {1, 2, 6, 5}, {4, 8, 7, 3}, {1, 5, 8, 4}, {2, 3, 7, 6},
	};
	static const float normal[6][3] = {
		{0, 0, -1}, {0, 0, 1}, {0, -1, 0}, {0, 1, 0}, {-1, 0, 0}, {1, 0, 0},
	};
	char text[4096];
	size_t n = 0;
	struct mesh m;
	struct error err = ERROR_INIT;
	int f, c;

	for (c = 0; c < 8; c++)
		n += snprintf(text + n, sizeof(text) - n, "v %g %g %g\n", pos[c][0], pos[c][1], pos[c][2]);
	for (f = 0; f < 6; f++)
		for (c = 0; c < 4; c++) {
			float uv[2];

			cube_uv(f, pos[quads[f][c] - 1], uv);
			n += snprintf(text + n, sizeof(text) - n, "vt %.9g %.9g\n", uv[0], uv[1]);
		}
	for (f = 0; f < 6; f++)
		n += snprintf(text + n, sizeof(text) - n, "vn %g %g %g\n",
			      normal[f][0], normal[f][1], normal[f][2]);
	for (f = 0; f < 6; f++) {
		n += snprintf(text + n, sizeof(text) - n, "f");
		for (c = 0; c < 4; c++)
			n += snprintf(text + n, sizeof(text) - n, " %d/%d/%d", quads[f][c],
				      4 * f + c + 1, f + 1);
		n += snprintf(text + n, sizeof(text) - n, "\n");
	}
	write_text("cube.obj", text);
	CHECK_OK(load("cube.obj", &m, &err), &err);
	CHECK(m.nverts == 8);
	CHECK(m.ntris == 12);
	CHECK(m.topo.source_faces == 6);
	CHECK(m.topo.boundary_edges == 0);
	CHECK(m.topo.nonmanifold_edges == 0);
	CHECK(m.topo.uv_seam_edges == 7);
	CHECK(m.topo.unlinked_faces == 0);
	CHECK(m.corner_normals != NULL);
	if (m.corner_normals && m.ntris == 12) {
		/* triangles 2 and 3 come from the top quad */
		CHECK(m.corner_normals[9 * 2 + 2] == 1.0f && m.corner_normals[9 * 3 + 8] == 1.0f);
		CHECK(m.corner_normals[9 * 10 + 0] == 1.0f);	/* +X quad */
	}
	mesh_release(&m);
}

static void test_two_materials(void)
{
	struct mesh m;
	struct error err = ERROR_INIT;
	static const int32_t expect[] = { MESH_NO_MATERIAL, 0, 1, 1, 0, 2 };
	size_t t;

	write_text("two.mtl",
		   "newmtl skin\nKd 1 1 1\nmap_Kd -s 2 2 1 -bm 0.5 textures/skin diffuse.png\n\n"
		   "newmtl cloth\nKd 0.5 0.5 0.5\n");
	write_text("two.obj",
		   "mtllib two.mtl\n"
		   "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
		   "f 1 2 3\n"
		   "usemtl skin\nf 1 3 4\n"
		   "usemtl cloth\nf 2 5 6 3\n"
		   "f 1 2 2\n"			/* two distinct vertices: skipped */
		   "usemtl skin\nf 4 3 6\n"
		   "usemtl unknown_in_mtl\nf 1 5 2\n");
	CHECK_OK(load("two.obj", &m, &err), &err);
	CHECK(m.ntris == 6);
	CHECK(m.topo.source_faces == 6);
	CHECK(m.topo.skipped_faces == 1);
	CHECK(m.nmaterials == 3);
	for (t = 0; t < m.ntris && t < 6; t++)
		CHECK(m.tri_material[t] == expect[t]);
	if (m.nmaterials == 3) {
		CHECK(!strcmp(m.materials[0].name, "skin"));
		CHECK(!strcmp(m.materials[1].name, "cloth"));
		CHECK(!strcmp(m.materials[2].name, "unknown_in_mtl"));
		CHECK(!strcmp(m.materials[0].maps[MAP_DIFFUSE].path, "textures/skin diffuse.png"));
		CHECK(!strcmp(m.materials[1].maps[MAP_DIFFUSE].path, ""));
		CHECK(!strcmp(m.materials[2].maps[MAP_DIFFUSE].path, ""));
		CHECK(m.materials[0].ntris == 2);
		CHECK(m.materials[1].ntris == 2);
		CHECK(m.materials[2].ntris == 1);
	}
	CHECK(mesh_find_material(&m, "cloth") == 1);
	CHECK(mesh_find_material(&m, "Cloth") == -1);
	/* the cloth quad's two triangles are 2 5 6 and 2 6 3 */
	if (m.ntris == 6) {
		CHECK(m.tri_verts[6] == 1 && m.tri_verts[7] == 4 && m.tri_verts[8] == 5);
		CHECK(m.tri_verts[9] == 1 && m.tri_verts[10] == 5 && m.tri_verts[11] == 2);
	}
	mesh_release(&m);
}

static void test_polygons_triangulated(void)
{
	struct mesh m;
	struct error err = ERROR_INIT;
	size_t t;

	/* a pentagon and a hexagon, UVs equal to xy / 4, normals +Z */
	write_text("poly.obj",
		   "v 0 0 0\nv 2 0 0\nv 3 1 0\nv 1 3 0\nv -1 1 0\n"
		   "v 4 0 0\nv 5 0 0\nv 6 1 0\nv 5 2 0\nv 4 2 0\nv 3 1 0\n"
		   "vt 0 0\nvt 0.5 0\nvt 0.75 0.25\nvt 0.25 0.75\nvt -0.25 0.25\n"
		   "vt 1 0\nvt 1.25 0\nvt 1.5 0.25\nvt 1.25 0.5\nvt 1 0.5\nvt 0.75 0.25\n"
		   "vn 0 0 2\n"
		   "f 1/1/1 2/2/1 3/3/1 4/4/1 5/5/1\n"
		   "f 6/6/1 7/7/1 8/8/1 9/9/1 10/10/1 11/11/1\n");
	CHECK_OK(load("poly.obj", &m, &err), &err);
	CHECK(m.ntris == 3 + 4);
	CHECK(m.topo.source_faces == 2);
	/* vertex 11 sits on vertex 3: welded */
	CHECK(m.nverts == 10);
	for (t = 0; t < m.ntris && m.corner_uvs; t++) {
		int c;

		for (c = 0; c < 3; c++) {
			const float *p = m.positions + 3 * m.tri_verts[3 * t + c];

			CHECK(uv_of(&m, t, c)[0] == p[0] / 4 && uv_of(&m, t, c)[1] == p[1] / 4);
			/* the file's normal, normalised */
			CHECK(m.corner_normals && m.corner_normals[9 * t + 3 * c + 2] == 1.0f);
		}
		/* every fan triangle starts at its polygon's first corner */
		CHECK(m.tri_verts[3 * t] == (t < 3 ? 0u : 5u));
	}
	mesh_release(&m);
}

static void test_corner_uvs_differ_at_shared_vertex(void)
{
	struct mesh m;
	struct error err = ERROR_INIT;

	/* two triangles on edge 2-3; vertex 3 has vt 3 on one side, vt 5 on the other */
	write_text("split.obj",
		   "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 2 1 0\n"
		   "vt 0 0\nvt 0.5 0\nvt 0.5 0.5\nvt 1 0.5\nvt 0.6 0.5\n"
		   "f 1/1 2/2 3/3\n"
		   "f 2/2 4/4 3/5\n");
	CHECK_OK(load("split.obj", &m, &err), &err);
	CHECK(m.nverts == 4 && m.ntris == 2);
	if (m.ntris == 2) {
		CHECK(m.tri_verts[2] == 2 && m.tri_verts[5] == 2);
		CHECK(uv_of(&m, 0, 2)[0] == 0.5f);
		CHECK(uv_of(&m, 1, 2)[0] == 0.6f);
	}
	CHECK(m.topo.uv_seam_edges == 1);
	CHECK(m.topo.boundary_edges == 4);
	mesh_release(&m);

	/* the same with vt 3 on both sides: no seam */
	write_text("noseam.obj",
		   "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 2 1 0\n"
		   "vt 0 0\nvt 0.5 0\nvt 0.5 0.5\nvt 1 0.5\n"
		   "f 1/1 2/2 3/3\nf 2/2 4/4 3/3\n");
	CHECK_OK(load("noseam.obj", &m, &err), &err);
	CHECK(m.topo.uv_seam_edges == 0);
	mesh_release(&m);
}

/* Split vertices (as glTF exports write them) weld; the seam shows. */
static void test_weld_split_vertices(void)
{
	struct mesh m;
	struct error err = ERROR_INIT;

	write_text("weld.obj",
		   "v 0 0 0\nv 1 0 0\nv 1 1 0\n"
		   "v 1 0 0\nv 2 1 0\nv 1 1 -0\n"	/* -0 welds with 0 */
		   "vt 0 0\nvt 0.5 0\nvt 0.5 0.5\nvt 0.7 0\nvt 1 0.5\nvt 0.7 0.5\n"
		   "f 1/1 2/2 3/3\nf 4/4 5/5 6/6\n");
	CHECK_OK(load("weld.obj", &m, &err), &err);
	CHECK(m.nverts == 4);
	CHECK(m.topo.boundary_edges == 4);
	CHECK(m.topo.uv_seam_edges == 1);
	mesh_release(&m);
}

/*
 * Three triangles on edge 1-2 (a fin).  OpenMesh cannot link the third;
 * it stays, with its own corner UVs and normals (ImporterT would have
 * rotated its texcoords and dropped its normals).
 */
static void test_nonmanifold_fin(void)
{
	struct mesh m;
	struct error err = ERROR_INIT;

	write_text("fin.obj",
		   "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\n"
		   "vt 0.1 0.1\nvt 0.2 0.2\nvt 0.3 0.3\nvt 0.4 0.4\nvt 0.5 0.5\nvt 0.6 0.6\n"
		   "vn 0 0 1\nvn 0 0 -1\nvn 0 1 0\n"
		   "f 1/1/1 2/2/1 3/3/1\n"
		   "f 2/2/2 1/1/2 4/4/2\n"
		   "f 1/5/3 2/6/3 5/1/3\n");
	CHECK_OK(load("fin.obj", &m, &err), &err);
	CHECK(m.ntris == 3);
	CHECK(m.nverts == 5);
	CHECK(m.topo.nonmanifold_edges == 1);
	CHECK(m.topo.unlinked_faces == 1);
	CHECK(m.topo.boundary_edges == 6);
	if (m.ntris == 3 && m.corner_uvs && m.corner_normals) {
		CHECK(m.tri_verts[6] == 0 && m.tri_verts[7] == 1 && m.tri_verts[8] == 4);
		CHECK(uv_of(&m, 2, 0)[0] == 0.5f);
		CHECK(uv_of(&m, 2, 1)[0] == 0.6f);
		CHECK(uv_of(&m, 2, 2)[0] == 0.1f);
		CHECK(m.corner_normals[9 * 2 + 1] == 1.0f && m.corner_normals[9 * 2 + 7] == 1.0f);
		CHECK(m.corner_normals[9 * 1 + 2] == -1.0f);
	}
	mesh_release(&m);

	/* two faces running edge 1-2 the same way */
	write_text("flip.obj",
		   "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\n"
		   "f 1 2 3\nf 1 2 4\n");
	CHECK_OK(load("flip.obj", &m, &err), &err);
	CHECK(m.ntris == 2);
	CHECK(m.topo.nonmanifold_edges == 1);
	CHECK(m.topo.unlinked_faces == 1);
	CHECK(m.topo.boundary_edges == 4);
	mesh_release(&m);
}

static void test_negative_indices_and_missing_normals(void)
{
	struct mesh m;
	struct error err = ERROR_INIT;

	write_text("neg.obj",
		   "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 0\n"
		   "f -3//1 -2//1 -1//1\n"
		   "v 1 1 0\n"
		   "f 2 4 3\n");
	CHECK_OK(load("neg.obj", &m, &err), &err);
	CHECK(m.ntris == 2);
	CHECK(m.corner_uvs == NULL);
	CHECK(m.corner_normals != NULL);
	if (m.ntris == 2 && m.corner_normals) {
		CHECK(m.tri_verts[0] == 0 && m.tri_verts[1] == 1 && m.tri_verts[2] == 2);
		/* a zero normal and a missing one both become the geometric normal */
		CHECK(m.corner_normals[2] == 1.0f);
		CHECK(m.corner_normals[9 + 5] == 1.0f);
	}
	mesh_release(&m);
}

static void test_no_uvs_loads(void)
{
	struct mesh m;
	struct error err = ERROR_INIT;

	write_text("bare.obj", "o bare\ng g1\ns off\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\r\n");
	CHECK_OK(load("bare.obj", &m, &err), &err);
	CHECK(m.ntris == 1);
	CHECK(m.corner_uvs == NULL);
	CHECK(m.corner_normals == NULL);
	CHECK(m.tri_material != NULL && m.tri_material[0] == MESH_NO_MATERIAL);
	mesh_release(&m);
}

static void test_all_degenerate_loads(void)
{
	struct mesh m;
	struct error err = ERROR_INIT;

	/* collinear, and two distinct vertices on one spot */
	write_text("degen.obj",
		   "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 1 0 0\n"
		   "f 1 2 3\nf 1 2 4\n");
	CHECK_OK(load("degen.obj", &m, &err), &err);
	CHECK(m.ntris == 2);
	CHECK(m.topo.degenerate_faces == 2);
	CHECK(m.topo.skipped_faces == 0);
	mesh_release(&m);
}

static void test_missing_file(void)
{
	struct mesh m;
	struct error err = ERROR_INIT;

	CHECK(mesh_read("no-such-dir/x.obj", &m, &err) == -1);
	CHECK(err.code == ERR_IO);
	CHECK(!strcmp(err.msg, "cannot open 'no-such-dir/x.obj': No such file or directory"));
	error_clear(&err);
	CHECK(mesh_read(dir(), &m, &err) == -1);
	CHECK(err.code == ERR_IO);
}

static void test_garbage(void)
{
	unsigned char junk[4096];
	uint32_t s = 12345;
	size_t i;

	for (i = 0; i < sizeof(junk); i++) {
		s = s * 1664525u + 1013904223u;	/* Numerical Recipes LCG */
		junk[i] = (unsigned char)(s >> 24);
	}
	write_file("junk.obj", junk, sizeof(junk));
	expect_refused("junk.obj", ERR_FORMAT, "not an OBJ");
	write_file("junk.ply", junk, sizeof(junk));
	expect_refused("junk.ply", ERR_FORMAT, "not a valid PLY file");
	write_file("junk.off", junk, sizeof(junk));
	expect_refused("junk.off", ERR_FORMAT, "junk.off");
	write_file("junk.stl", junk, sizeof(junk));
	expect_refused("junk.stl", ERR_FORMAT, "junk.stl");
	write_text("prose.obj", "Dear artist,\nthis is a letter, not a mesh.\n\nRegards\n");
	expect_refused("prose.obj", ERR_FORMAT, "has no faces");
	write_text("prose2.obj", "verbose text\nfoo bar\nf is for face\n");
	expect_refused("prose2.obj", ERR_FORMAT, "malformed face corner 'is'");
	write_text("empty.obj", "");
	expect_refused("empty.obj", ERR_FORMAT, "has no faces");
	write_text("mesh.fbx", "v 0 0 0\n");
	expect_refused("mesh.fbx", ERR_FORMAT, "unknown format");
}

static void test_truncated(void)
{
	static const char full[] =
		"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
		"vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
		"f 1/1 2/2 3/3 4/4\n"
		"f 2/2 5/1 6/4 3/3\n";
	char cut[sizeof(full)];
	const char *second = strstr(full, "f 2/2");

	/* the vertex list cut short, the faces kept */
	snprintf(cut, sizeof(cut), "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n%s",
		 strstr(full, "vt 0 0"));
	write_text("cutverts.obj", cut);
	expect_refused("cutverts.obj", ERR_FORMAT, "line 10: face index 5 out of range (4 vertices)");
	/* cut inside the last face line */
	memcpy(cut, full, (size_t)(second - full) + 9);
	cut[(second - full) + 9] = '\0';	/* "f 2/2 5/1" */
	write_text("cutface.obj", cut);
	expect_refused("cutface.obj", ERR_FORMAT, "line 12: face with fewer than three corners");
	memcpy(cut, full, (size_t)(second - full) + 11);
	cut[(second - full) + 11] = '\0';	/* "f 2/2 5/1 6" */
	write_text("cutface2.obj", cut);
	expect_refused("cutface2.obj", ERR_FORMAT, "mixes corners");
	/* cut inside the vertex list: "v 1 " */
	memcpy(cut, full, 20);
	cut[20] = '\0';
	write_text("cuthead.obj", cut);
	expect_refused("cuthead.obj", ERR_FORMAT, "line 3: vertex position needs 3 numbers");
	/* cut after a vertex line: no faces */
	memcpy(cut, full, 16);
	cut[16] = '\0';
	write_text("cuthead2.obj", cut);
	expect_refused("cuthead2.obj", ERR_FORMAT, "has no faces");
	/* a cut at a line end loads what is there */
	{
		struct mesh m;
		struct error err = ERROR_INIT;

		memcpy(cut, full, (size_t)(second - full));
		cut[second - full] = '\0';
		write_text("cutline.obj", cut);
		CHECK_OK(load("cutline.obj", &m, &err), &err);
		CHECK(m.ntris == 2);
		mesh_release(&m);
	}
}

static void test_bad_numbers(void)
{
	const char *tri = "vt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n";
	char text[512];

	snprintf(text, sizeof(text), "v 0 0 0\nv nan 0 0\nv 0 1 0\n%s", tri);
	write_text("nanpos.obj", text);
	expect_refused("nanpos.obj", ERR_FORMAT, "line 2: non-finite vertex position");
	snprintf(text, sizeof(text), "v 0 0 0\nv 1 0 0\nv 0 1 -inf\n%s", tri);
	write_text("infpos.obj", text);
	expect_refused("infpos.obj", ERR_FORMAT, "line 3: non-finite vertex position");
	snprintf(text, sizeof(text), "v 0 0 0\nv 1e39 0 0\nv 0 1 0\n%s", tri);
	write_text("bigpos.obj", text);
	expect_refused("bigpos.obj", ERR_FORMAT, "line 2: non-finite");
	/* at the edge of float range (FLT_MAX = 3.40282347e38): 2^128 and 4e38 round to infinity */
	snprintf(text, sizeof(text), "v 0 0 0\nv 340282366920938463463374607431768211456 0 0\nv 0 1 0\n%s", tri);
	write_text("pow128.obj", text);
	expect_refused("pow128.obj", ERR_FORMAT, "line 2: non-finite");
	snprintf(text, sizeof(text), "v 0 0 0\nv 1 0 0\nv 0 00040e37 0\n%s", tri);
	write_text("lead0.obj", text);
	expect_refused("lead0.obj", ERR_FORMAT, "line 3: non-finite");
	{
		struct mesh m;
		struct error err = ERROR_INIT;

		/* ... while 3.4e38, 0.3e39, 0.0001e42 and 1e-50 (an underflow, 0) are finite */
		snprintf(text, sizeof(text), "v 0 0 0\nv 3.4e38 0.3e39 0\nv 0 0.0001e42 1e-50\n%s", tri);
		write_text("edge.obj", text);
		memset(&m, 0, sizeof(m));
		CHECK_OK(load("edge.obj", &m, &err), &err);
		mesh_release(&m);
	}
	write_text("nanuv.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt NaN 0\nvt 0 1\nf 1/1 2/2 3/3\n");
	expect_refused("nanuv.obj", ERR_FORMAT, "line 5: non-finite texture coordinate");
	write_text("nann.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 nan\nf 1//1 2//1 3//1\n");
	expect_refused("nann.obj", ERR_FORMAT, "line 4: non-finite normal");
	write_text("shortv.obj", "v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n");
	expect_refused("shortv.obj", ERR_FORMAT, "line 2: vertex position needs 3 numbers");
	write_text("comma.obj", "v 0 0 0\nv 1,5 0 0\nv 0 1 0\nf 1 2 3\n");
	expect_refused("comma.obj", ERR_FORMAT, "line 2: malformed number '1,5'");
	write_text("badvt.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n");
	expect_refused("badvt.obj", ERR_FORMAT, "texture coordinate index 2 out of range");
	write_text("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
	expect_refused("zero.obj", ERR_FORMAT, "line 4: face index 0 out of range");
	write_text("negfar.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n");
	expect_refused("negfar.obj", ERR_FORMAT, "line 4: face index -4 out of range");
	write_text("noface.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\n");
	expect_refused("noface.obj", ERR_FORMAT, "has no faces");
	write_text("onlyrep.obj", "v 0 0 0\nv 1 0 0\nf 1 2 2\nf 1 1 1\n");
	expect_refused("onlyrep.obj", ERR_FORMAT, "fewer than three distinct");
}

static void test_other_formats(void)
{
	struct mesh m;
	struct error err = ERROR_INIT;

	write_text("quad.ply",
		   "ply\nformat ascii 1.0\n"
		   "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
		   "property float u\nproperty float v\n"
		   "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
		   "0 0 0 0 0\n1 0 0 0.5 0\n1 1 0 0.5 0.5\n0 1 0 0 0.5\n"
		   "4 0 1 2 3\n");
	CHECK_OK(load("quad.ply", &m, &err), &err);
	CHECK(m.ntris == 2 && m.nverts == 4);
	CHECK(m.corner_uvs != NULL);
	if (m.corner_uvs && m.ntris == 2)
		CHECK(uv_of(&m, 1, 1)[0] == 0.5f && uv_of(&m, 1, 1)[1] == 0.5f);
	CHECK(m.topo.boundary_edges == 4);
	mesh_release(&m);

	write_text("badidx.ply",
		   "ply\nformat ascii 1.0\n"
		   "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
		   "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
		   "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
	expect_refused("badidx.ply", ERR_FORMAT, "face index 7 out of range (3 vertices)");

	write_text("nan.ply",
		   "ply\nformat ascii 1.0\n"
		   "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
		   "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
		   "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n");
	expect_refused("nan.ply", ERR_FORMAT, "line 11: non-finite number 'nan'");

	/* a tetrahedron: closed */
	write_text("tet.off", "OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
		   "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
	CHECK_OK(load("tet.off", &m, &err), &err);
	CHECK(m.ntris == 4 && m.nverts == 4);
	CHECK(m.topo.boundary_edges == 0 && m.topo.nonmanifold_edges == 0);
	CHECK(m.corner_uvs == NULL && m.corner_normals == NULL);
	mesh_release(&m);

	write_text("tri.stl",
		   "solid t\n facet normal 0 0 1\n  outer loop\n"
		   "   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n  endloop\n endfacet\n"
		   " facet normal 0 0 1\n  outer loop\n"
		   "   vertex 1 0 0\n   vertex 1 1 0\n   vertex 0 1 0\n  endloop\n endfacet\n"
		   "endsolid t\n");
	CHECK_OK(load("tri.stl", &m, &err), &err);
	CHECK(m.ntris == 2 && m.nverts == 4);
	CHECK(m.topo.source_faces == 2);
	CHECK(m.topo.boundary_edges == 4);
	mesh_release(&m);

	write_text("nan.stl",
		   "solid t\n facet normal 0 0 1\n  outer loop\n"
		   "   vertex 0 0 0\n   vertex nan 0 0\n   vertex 0 1 0\n  endloop\n endfacet\n"
		   "endsolid t\n");
	expect_refused("nan.stl", ERR_FORMAT, "line 5: non-finite vertex position");

	/* binary STL: a valid triangle, a collapsed one, then one with a NaN */
	{
		unsigned char bin[84 + 3 * 50];
		float tri[3][12] = {
			{ 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0 },
			{ 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 1, 0 },
			{ 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0 },
		};
		uint32_t n = 2;
		int k;

		memset(bin, 0, sizeof(bin));
		memcpy(bin + 80, &n, 4);	/* little-endian host */
		for (k = 0; k < 2; k++)
			memcpy(bin + 84 + 50 * k, tri[k], 48);
		write_file("two.stl", bin, 84 + 2 * 50);
		CHECK_OK(load("two.stl", &m, &err), &err);
		CHECK(m.ntris == 1);
		CHECK(m.topo.source_faces == 2);
		CHECK(m.topo.skipped_faces == 1);
		mesh_release(&m);

		n = 3;
		tri[2][7] = NAN;
		memcpy(bin + 80, &n, 4);
		memcpy(bin + 84 + 100, tri[2], 48);
		write_file("nanbin.stl", bin, sizeof(bin));
		expect_refused("nanbin.stl", ERR_FORMAT, "non-finite vertex in facet 3");
	}
}

/* ---- the real meshes ---------------------------------------------------- */

/*
 * Expected counts: triangles and materials from each MANIFEST.json; the
 * welded vertex and edge counts were checked against an independent
 * brute-force count (positions welded by exact value, edges counted by
 * vertex pair, sides compared by UV value).
 */
struct real_mesh {
	const char *rel;	/* below the test data folder (test_data.h) */
	size_t ntris, nverts, boundary, nonmanifold, seams;
	int nmaterials;
};

/* Loads a shared mesh and checks its counts and sanity; 0 when loaded, 1 when the data is missing. */
static int load_real(const struct real_mesh *e, struct mesh *m)
{
	struct error err = ERROR_INIT;
	char path[4096];
	size_t i, bad = 0;

	if (!test_data_path(e->rel, path, sizeof(path)))
		return 1;
	CHECK_OK(mesh_read(path, m, &err), &err);
	if (err.code)
		return -1;
	CHECK(m->ntris == e->ntris);
	CHECK(m->nverts == e->nverts);
	CHECK(m->topo.boundary_edges == e->boundary);
	CHECK(m->topo.nonmanifold_edges == e->nonmanifold);
	CHECK(m->topo.uv_seam_edges == e->seams);
	CHECK(m->topo.skipped_faces == 0);
	CHECK(m->nmaterials == e->nmaterials);
	CHECK(m->corner_uvs != NULL && m->corner_normals != NULL);
	/* indices in range, UVs finite, normals unit length */
	for (i = 0; i < 3 * m->ntris; i++)
		bad += m->tri_verts[i] >= m->nverts;
	for (i = 0; m->corner_uvs && i < 6 * m->ntris; i++)
		bad += !isfinite(m->corner_uvs[i]);
	for (i = 0; m->corner_normals && i < 3 * m->ntris; i++) {
		const float *n = m->corner_normals + 3 * i;

		bad += fabs(sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) - 1.0) > 1e-5;
	}
	CHECK(bad == 0);
	return 0;
}

static void test_lee_perry_smith(void)
{
	/* 9279 file vertices, split at UV seams; a closed head */
	static const struct real_mesh e = {
		"lee-perry-smith-head/obj/LeePerrySmith.obj", 17684, 8844, 0, 0, 375, 1
	};
	struct mesh m;

	switch (load_real(&e, &m)) {
	case 1:
		TEST_SKIP("no test data '%s' (set LIGHTABLE_TEST_DATA; expected in %s)", e.rel, test_data_dir());
	case -1:
		return;
	}
	if (m.nmaterials == 1) {
		CHECK(!strcmp(m.materials[0].name, "Material.002"));
		CHECK(!strcmp(m.materials[0].maps[MAP_DIFFUSE].path, "../original/Map-COL.jpg"));
		CHECK(m.materials[0].ntris == 17684);
	}
	mesh_release(&m);
}

static void test_water_bottle(void)
{
	static const struct real_mesh e = {
		"water-bottle/obj/WaterBottle.obj", 4510, 2385, 264, 0, 119, 1
	};
	struct mesh m;

	switch (load_real(&e, &m)) {
	case 1:
		TEST_SKIP("no test data '%s' (set LIGHTABLE_TEST_DATA; expected in %s)", e.rel, test_data_dir());
	case -1:
		return;
	}
	CHECK(mesh_find_material(&m, "M_WaterBottle_MR") == 0);
	mesh_release(&m);
}

static void test_sergei(void)
{
	/* parts joined at tags: some faces meet three or more to an edge */
	static const struct real_mesh e = {
		"openarena-sergei/obj/sergei.obj", 2552, 1615, 549, 25, 360, 3
	};
	static const struct { const char *name, *map; size_t ntris; } expect[] = {
		{ "skin", "../original/skin.tga", 2014 },
		{ "face", "../original/face.tga", 316 },
		{ "hairs", "../original/hairs.tga", 222 },
	};
	struct mesh m;
	int i;

	switch (load_real(&e, &m)) {
	case 1:
		TEST_SKIP("no test data '%s' (set LIGHTABLE_TEST_DATA; expected in %s)", e.rel, test_data_dir());
	case -1:
		return;
	}
	for (i = 0; i < 3; i++) {
		int k = mesh_find_material(&m, expect[i].name);

		CHECK(k == i);	/* in order of first use */
		if (k < 0)
			continue;
		CHECK(!strcmp(m.materials[k].maps[MAP_DIFFUSE].path, expect[i].map));
		CHECK(m.materials[k].ntris == expect[i].ntris);
	}
	CHECK(m.topo.unlinked_faces == 49);
	mesh_release(&m);
}

static void test_sheen_cloth(void)
{
	static const struct real_mesh e = {
		"sheen-cloth/obj/SheenCloth.obj", 115200, 58081, 960, 0, 0, 1
	};
	struct mesh m;

	switch (load_real(&e, &m)) {
	case 1:
		TEST_SKIP("no test data '%s' (set LIGHTABLE_TEST_DATA; expected in %s)", e.rel, test_data_dir());
	case -1:
		return;
	}
	CHECK(mesh_find_material(&m, "SheenClothMat") == 0);
	if (m.nmaterials == 1)	/* the MTL's "-s 30 30 1" is not part of the file name */
		CHECK(!strcmp(m.materials[0].maps[MAP_DIFFUSE].path,
			      "../original/technicalFabricSmall_basecolor_256.png"));
	mesh_release(&m);
}

TEST_MAIN("mesh_io",
	  T(test_version),
	  T(test_quad_with_uvs),
	  T(test_cube_uv_seams),
	  T(test_two_materials),
	  T(test_polygons_triangulated),
	  T(test_corner_uvs_differ_at_shared_vertex),
	  T(test_weld_split_vertices),
	  T(test_nonmanifold_fin),
	  T(test_negative_indices_and_missing_normals),
	  T(test_no_uvs_loads),
	  T(test_all_degenerate_loads),
	  T(test_missing_file),
	  T(test_garbage),
	  T(test_truncated),
	  T(test_bad_numbers),
	  T(test_other_formats),
	  T(test_lee_perry_smith),
	  T(test_water_bottle),
	  T(test_sergei),
	  T(test_sheen_cloth))
