/*
 * test_mesh_obj.c - the C OBJ reader (io/obj.c, io/mesh_build.c,
 * scene/mesh_topology.c) gives exactly what the OpenMesh path gave.
 *
 * The digests below were recorded by this test against the OpenMesh
 * adapter (commit "tests: test_mesh_obj records what the OpenMesh OBJ path
 * gives"), before the switch: every array of struct mesh is hashed bit for
 * bit (FNV-1a 64 over its bytes), with the counts and topology facts, so a
 * single different float, index, material or edge count fails the case.
 * The inputs are the OBJs of test_mesh_io.c's features (fans, negative
 * indices, repeated corners, fins, welds, missing and zero normals,
 * materials) and the four real OBJs under $LIGHTABLE_TEST_DATA (skipped
 * without it).
 */
#include <inttypes.h>
#include <stdint.h>
#include <stdlib.h>
#include "io/mesh_io.h"
#include "test.h"
#include "scratch.h"
#include "test_data.h"


struct digest {
	const char *name;
	size_t nverts, ntris;
	uint64_t positions, tri_verts, uvs, normals, materials;
	size_t topo[7];	/* source, boundary, nonmanifold, seams, degenerate, skipped, unlinked */
};

static uint64_t fnv(uint64_t h, const void *data, size_t size)
{
	const unsigned char *p = data;

	for (size_t i = 0; i < size; i++)
		h = (h ^ p[i]) * 1099511628211ull;
	return h;
}

#define FNV0 1469598103934665603ull

static void digest_of(const struct mesh *m, const char *name, struct digest *d)
{
	uint64_t h = FNV0;

	d->name = name;
	d->nverts = m->nverts;
	d->ntris = m->ntris;
	d->positions = fnv(FNV0, m->positions, 3 * m->nverts * sizeof(float));
	d->tri_verts = fnv(FNV0, m->tri_verts, 3 * m->ntris * sizeof(uint32_t));
	d->uvs = m->corner_uvs ? fnv(FNV0, m->corner_uvs, 6 * m->ntris * sizeof(float)) : 0;
	d->normals = m->corner_normals ? fnv(FNV0, m->corner_normals, 9 * m->ntris * sizeof(float)) : 0;
	h = fnv(h, m->tri_material, m->ntris * sizeof(int32_t));
	for (int i = 0; i < m->nmaterials; i++) {
		const struct mesh_material *mm = &m->materials[i];

		h = fnv(h, mm->name, strlen(mm->name) + 1);
		h = fnv(h, &mm->ntris, sizeof(mm->ntris));
		h = fnv(h, &mm->has_kd, sizeof(mm->has_kd));
		if (mm->has_kd)
			h = fnv(h, mm->kd, sizeof(mm->kd));
		for (int k = 0; k < MAP_ROLE_COUNT; k++) {
			h = fnv(h, mm->maps[k].path, strlen(mm->maps[k].path) + 1);
			h = fnv(h, mm->maps[k].scale, sizeof(mm->maps[k].scale));
			h = fnv(h, mm->maps[k].offset, sizeof(mm->maps[k].offset));
		}
	}
	h = fnv(h, &m->mtl_missing, sizeof(m->mtl_missing));
	d->materials = h;
	d->topo[0] = m->topo.source_faces;
	d->topo[1] = m->topo.boundary_edges;
	d->topo[2] = m->topo.nonmanifold_edges;
	d->topo[3] = m->topo.uv_seam_edges;
	d->topo[4] = m->topo.degenerate_faces;
	d->topo[5] = m->topo.skipped_faces;
	d->topo[6] = m->topo.unlinked_faces;
}

static void print_digest(const struct digest *d)
{
	fprintf(stderr, "  got: { \"%s\", %zu, %zu, 0x%016" PRIx64 "ull, 0x%016" PRIx64 "ull,\n"
		"\t0x%016" PRIx64 "ull, 0x%016" PRIx64 "ull, 0x%016" PRIx64 "ull,\n"
		"\t{ %zu, %zu, %zu, %zu, %zu, %zu, %zu } },\n",
		d->name, d->nverts, d->ntris, d->positions, d->tri_verts, d->uvs, d->normals,
		d->materials, d->topo[0], d->topo[1], d->topo[2], d->topo[3], d->topo[4],
		d->topo[5], d->topo[6]);
}

/* Loads path and checks it against e, printing what it got on a mismatch. */
static void expect_digest(const char *path, const struct digest *e)
{
	struct mesh m;
	struct error err = ERROR_INIT;
	struct digest d;
	int same = 1;

	CHECK_OK(mesh_read(path, &m, &err), &err);
	if (err.code)
		return;
	digest_of(&m, e->name, &d);
	same &= d.nverts == e->nverts && d.ntris == e->ntris;
	same &= d.positions == e->positions && d.tri_verts == e->tri_verts;
	same &= d.uvs == e->uvs && d.normals == e->normals && d.materials == e->materials;
	same &= !memcmp(d.topo, e->topo, sizeof(d.topo));
	if (!same)
		print_digest(&d);
	CHECK(d.nverts == e->nverts && d.ntris == e->ntris);
	CHECK(d.positions == e->positions);
	CHECK(d.tri_verts == e->tri_verts);
	CHECK(d.uvs == e->uvs);
	CHECK(d.normals == e->normals);
	CHECK(d.materials == e->materials);
	CHECK(!memcmp(d.topo, e->topo, sizeof(d.topo)));
	mesh_release(&m);
}

/* The small OBJs: each line of test_mesh_io.c's features, several per file. */
static const struct { const char *name, *text; } small[] = {
	{ "fan.obj",
	  "# a quad and a pentagon, with UVs and normals\n"
	  "mtllib fan.mtl\n"
	  "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0.5 0\nv 1.5 1.5 0.25\n"
	  "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1 0\nvt 0.5 0.5\n"
	  "vn 0 0 2\nvn 0 0.6 0.8\n"
	  "usemtl red\n"
	  "f 1/1/1 2/2/1 3/3/1 4/4/1\n"
	  "usemtl blue\n"
	  "f 2/2/2 5/5/2 6/3/2 3/3/2 # a comment\n"
	  "usemtl red\n"
	  "f 4/4 3/3 6/5\n" },
	{ "neg.obj",
	  "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 0\n"
	  "f -3//1 -2//1 -1//1\n"
	  "v 1 1 0\n"
	  "f 2 4 3\n"
	  "f\t1  2\t 2 4\r\n" },
	{ "fin.obj",
	  "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\n"
	  "vt 0.1 0.1\nvt 0.2 0.2\nvt 0.3 0.3\nvt 0.4 0.4\nvt 0.5 0.5\nvt 0.6 0.6\n"
	  "vn 0 0 1\nvn 0 0 -1\nvn 0 1 0\n"
	  "f 1/1/1 2/2/1 3/3/1\n"
	  "f 2/2/2 1/1/2 4/4/2\n"
	  "f 1/5/3 2/6/3 5/1/3\n"
	  "f 1/1 2/2 3/3\n" },
	{ "weld.obj",
	  "o split\ng g1\ns off\n"
	  "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv -0 0 0\nv 5 5 5\n"
	  "vt 0 0\nvt 0.5 0\nvt 0 0.5\nvt 0.6 0\nvt 0 0.6\nvt 1 1\n"
	  "f 1/1 2/2 3/3\nf 4/4 6/6 5/5\nf 7/1 1/1 2/2\n"
	  "f 1/1 1/1 2/2\n"
	  "f 3/3 2/2 6/6 2/2\n" },
	{ "degen.obj",
	  "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 1 0 0\nv 1e-3 2.5E+1 -3.25e-2\nv +.5 -0. 7.\n"
	  "vn 1 0 0\n"
	  "f 1 2 3\nf 1 2 4\nf 1//1 5//1 6//1\nf 6 5 1\n" },
	{ "cube.obj",
	  "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
	  "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
	  "f 1/1 4/4 3/3 2/2\nf 5/1 6/2 7/3 8/4\nf 1/1 2/2 6/3 5/4\n"
	  "f 2/1 3/2 7/3 6/4\nf 3/1 4/2 8/3 7/4\nf 4/1 1/2 5/3 8/4\n" },
};

static void test_small(void)
{
	/* recorded against the OpenMesh adapter (see the top comment) */
	static const struct digest expect[] = {
#include "test_mesh_obj_small.inc"
	};
	scratch_open("lt_mesh_obj");
	scratch_file("fan.mtl", "newmtl red\nKd 1 0 0\nnewmtl blue\nmap_Kd -s 2 2 1 b.png\n");
	for (size_t i = 0; i < sizeof(small) / sizeof(small[0]); i++) {
		const char *path = scratch_file(small[i].name, small[i].text);

		CHECK(path != NULL && !strcmp(expect[i].name, small[i].name));
		if (path)
			expect_digest(path, &expect[i]);
	}
	scratch_close();
}

static void test_real(void)
{
	static const struct digest expect[] = {
#include "test_mesh_obj_real.inc"
	};
	char path[4096];
	int found = 0;

	for (size_t i = 0; i < sizeof(expect) / sizeof(expect[0]); i++) {
		if (!test_data_path(expect[i].name, path, sizeof(path)))
			continue;
		found++;
		expect_digest(path, &expect[i]);
	}
	if (!found)
		TEST_SKIP("no test data '%s' (set LIGHTABLE_TEST_DATA; expected in %s)",
			  expect[0].name, test_data_dir());
}

/*
 * io/obj.c converts short decimals itself (Clinger's fast path) and the
 * rest with strtof: every value must be strtof's, bit for bit.  Numbers of
 * 1 to 10 significant digits, the point anywhere (".5" and "5." too), exponents -14..14, with
 * signs, from a fixed LCG (Knuth's MMIX constants), are read as x of
 * distinct vertices (y numbers them) and compared with strtof.
 */
static void test_numbers_round_like_strtof(void)
{
	enum { N = 6000 };
	static char text[N * 64 + 64], num[N][40];
	uint64_t state = 12345;
	size_t at = 0, bad = 0;
	struct mesh m;
	struct error err = ERROR_INIT;

	for (int i = 0; i < N; i++) {
		char digits[16];
		int nd, point, e;

		state = state * 6364136223846793005ull + 1442695040888963407ull;
		nd = 1 + (int)(state >> 60) % 10;
		point = (int)(state >> 40) % (nd + 3);
		e = (int)((state >> 20) % 29) - 14;
		for (int k = 0; k < nd; k++)
			digits[k] = (char)('0' + (state >> (4 + 3 * k)) % 10);
		digits[nd] = '\0';
		if (point <= nd)
			snprintf(num[i], sizeof(num[i]), "%s%.*s.%s", (state >> 3) & 1 ? "-" : "",
				 point, digits, digits + point);
		else
			snprintf(num[i], sizeof(num[i]), "%s0.%0*d%s", (state >> 3) & 1 ? "-" : "",
				 point - nd, 0, digits);
		if ((state >> 2) & 1)
			snprintf(num[i] + strlen(num[i]), sizeof(num[i]) - strlen(num[i]), "e%d", e);
		at += (size_t)snprintf(text + at, sizeof(text) - at, "v %s %d 0\n", num[i], i);
	}
	for (int i = 0; i + 2 < N; i += 3)
		at += (size_t)snprintf(text + at, sizeof(text) - at, "f %d %d %d\n", i + 1, i + 2, i + 3);
	scratch_open("lt_mesh_obj");
	CHECK_OK(mesh_read(scratch_file("numbers.obj", text), &m, &err), &err);
	scratch_close();
	if (err.code)
		return;
	CHECK(m.nverts == N);
	for (size_t i = 0; i < m.nverts && i < N; i++) {
		float want = strtof(num[i], NULL);

		if (memcmp(&m.positions[3 * i], &want, sizeof(want))) {
			if (bad++ < 5)
				fprintf(stderr, "  '%s': read %.9g, strtof %.9g\n", num[i],
					m.positions[3 * i], want);
		}
	}
	CHECK(bad == 0);
	mesh_release(&m);
}

TEST_MAIN("mesh_obj",
	  T(test_numbers_round_like_strtof),
	  T(test_small),
	  T(test_real))
