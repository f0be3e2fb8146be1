/*
 * mesh_openmesh.cpp - PLY, OFF, STL and OM through OpenMesh 9 (contract:
 * mesh_openmesh.h; OBJ is io/obj.c's).
 *
 * Invariant: this file only turns what OpenMesh's readers hand over into
 * struct mesh_polys (file vertices, polygons with per-vertex UVs and
 * normals); welding, triangles and topology are io/mesh_build.c's and
 * core/mesh_topology.c's.  No OpenMesh type or exception leaves this file,
 * and nothing is printed: OpenMesh's omerr/omlog/omout streams are
 * captured, and the first captured line explains a failed read.
 *
 * Why a recording importer instead of read_mesh() into a mesh (found in
 * OpenMesh 9.0's ImporterT.hh, and measured here): a face ImporterT cannot
 * add to its half-edge mesh (three faces on one edge, two faces running an
 * edge the same way) is re-added on fresh copies of its vertices.  The
 * recorder keeps the vertex handles of each face in file order and builds
 * no faces, so every face keeps its own corners.  OM files restore
 * connectivity directly, so they are read into a PolyMesh and walked
 * (per-vertex UVs and normals only: OpenMesh does not report whether an OM
 * file had halfedge texcoords).
 *
 * OpenMesh silently skips or misreads some bad input, so the files are
 * checked first: STL for non-finite vertices (OpenMesh's STL vertex map
 * compares with a tolerance, and NaN compares equal to every vertex there),
 * ASCII PLY for "nan"/"inf" words (they fail the stream and zero every
 * later value).  Faces with fewer than three distinct vertices (OpenMesh
 * drops them) are counted in topo.skipped_faces; repeated vertices in a
 * bigger face are removed as OpenMesh does (first occurrence kept).  STL
 * facet normals are not corner normals and are ignored.
 */
/*
 * OpenMesh's VectorT leaves its default-constructed elements uninitialised
 * by design; GCC then flags property containers inside OpenMesh's headers.
 */
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/ImporterT.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/config.h>
#include <OpenMesh/Core/System/omstream.hh>
#pragma GCC diagnostic pop

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <sys/stat.h>

#include "../core/number.h"
#include "mesh_build.h"
#include "mesh_openmesh.h"
#include "shim.hh"

namespace {

typedef OpenMesh::PolyMesh_ArrayKernelT<> poly_mesh;
typedef OpenMesh::IO::BaseImporter::VHandles vhandles;

enum mesh_format { FORMAT_PLY, FORMAT_OFF, FORMAT_STL, FORMAT_OM };

/* ---- OpenMesh's message streams --------------------------------------- */

/*
 * OpenMesh writes to three process-wide streams (omerr, omlog, omout, which
 * go to std::cerr, std::clog and std::cout).  While a mesh is read their
 * buffers are swapped for one string buffer, and swapped back afterwards.
 * Its readers, IOManager and streams are global and not reentrant
 * (OBJReader keeps the file's directory and materials in members), so a
 * capture also holds read_lock.
 */
std::mutex read_lock;

class om_capture {
public:
	om_capture() : hold_(read_lock)
	{
		saved_[0] = ::omerr().rdbuf(&buffer_);
		saved_[1] = ::omlog().rdbuf(&buffer_);
		saved_[2] = ::omout().rdbuf(&buffer_);
	}
	~om_capture()
	{
		::omerr().rdbuf(saved_[0]);
		::omlog().rdbuf(saved_[1]);
		::omout().rdbuf(saved_[2]);
	}
	om_capture(const om_capture &) = delete;
	om_capture &operator=(const om_capture &) = delete;

	void clear() { buffer_.str(""); }
	std::string first_line() const
	{
		std::string s = buffer_.str();
		size_t end = s.find('\n');

		if (end != std::string::npos)
			s.resize(end);
		while (!s.empty() && (s.back() == ' ' || s.back() == '\r'))
			s.pop_back();
		return s;
	}

private:
	std::lock_guard<std::mutex> hold_;
	std::stringbuf buffer_;
	std::streambuf *saved_[3];
};

/* ---- the recording importer ------------------------------------------- */

/*
 * Records faces instead of adding them (see the top comment).  Vertices and
 * their per-vertex attributes still go into the PolyMesh through ImporterT.
 * In OM mode it behaves exactly as ImporterT.
 */
class recorder : public OpenMesh::IO::ImporterT<poly_mesh> {
public:
	typedef OpenMesh::IO::ImporterT<poly_mesh> base;

	recorder(poly_mesh &m, bool record_faces) : base(m), mesh_(m), record_faces_(record_faces)
	{
		face_start.push_back(0);
	}

	using base::add_face;

	OpenMesh::FaceHandle add_face(const vhandles &idx) override
	{
		if (!record_faces_)
			return base::add_face(idx);
		for (const OpenMesh::VertexHandle &vh : idx)
			face_verts.push_back(vh.idx());
		face_start.push_back(face_verts.size());
		return OpenMesh::FaceHandle(int(face_start.size() - 2));
	}

	size_t n_faces() const override
	{
		return record_faces_ ? face_start.size() - 1 : mesh_.n_faces();
	}

	size_t nrecorded() const { return face_start.size() - 1; }

	/* face f: face_verts[face_start[f] .. face_start[f + 1]) */
	std::vector<int> face_verts;
	std::vector<size_t> face_start;

private:
	poly_mesh &mesh_;
	bool record_faces_;
};

const char *const format_name[] = { "PLY", "OFF", "STL", "OM" };

/* What a load collects: the polygons mesh_build() takes, and whom to blame. */
struct load_state {
	load_state() { memset(&polys, 0, sizeof(polys)); }
	~load_state() { mesh_polys_release(&polys); }
	load_state(const load_state &) = delete;
	load_state &operator=(const load_state &) = delete;

	const char *path = NULL;
	mesh_format format = FORMAT_PLY;
	struct error *err = NULL;
	struct mesh_polys polys;
};

int out_of_memory(const load_state &st)
{
	return error_set(st.err, ERR_NOMEM, "'%s': out of memory", st.path);
}

/* Keeps the first occurrence of each vertex, as OpenMesh's readers do. */
void first_occurrences(const int *v, size_t n, std::vector<size_t> &keep)
{
	keep.clear();
	for (size_t i = 0; i < n; i++) {
		bool seen = false;

		for (size_t j : keep)
			if (v[j] == v[i])
				seen = true;
		if (!seen)
			keep.push_back(i);
	}
}

/* ---- text helpers ------------------------------------------------------ */

bool is_space(char c)
{
	return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

const char *skip_space(const char *p)
{
	while (*p && is_space(*p))
		p++;
	return p;
}

/* Copies the token at p (up to white space) and returns the end. */
const char *next_token(const char *p, const char **start, size_t *len)
{
	p = skip_space(p);
	*start = p;
	while (*p && !is_space(*p))
		p++;
	*len = size_t(p - *start);
	return p;
}

/* Strips leading and trailing " \t\r\n" in place, as OpenMesh's trimString. */
char *trim(char *s, size_t *len)
{
	size_t n = *len;

	while (n && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r' || s[n - 1] == '\n'))
		n--;
	s[n] = '\0';
	while (*s == ' ' || *s == '\t' || *s == '\r' || *s == '\n') {
		s++;
		n--;
	}
	*len = n;
	return s;
}

/*
 * Text lines as OpenMesh's readers see them (std::getline, then trimmed of
 * " \t\r\n").  A line holding a NUL byte ends the text and sets binary.
 */
class line_reader {
public:
	explicit line_reader(FILE *f) : f_(f) {}
	~line_reader() { free(buf_); }
	line_reader(const line_reader &) = delete;
	line_reader &operator=(const line_reader &) = delete;

	/* The next trimmed line, or NULL at the end and at binary data. */
	char *next()
	{
		ssize_t got = getline(&buf_, &cap_, f_);
		size_t len;

		if (got < 0)
			return NULL;
		lineno++;
		len = size_t(got);
		if (memchr(buf_, '\0', len)) {
			binary = true;
			return NULL;
		}
		return trim(buf_, &len);
	}

	int lineno = 0;
	bool binary = false;

private:
	FILE *f_;
	char *buf_ = NULL;
	size_t cap_ = 0;
};

bool token_is(const char *tok, size_t len, const char *word)
{
	return len == strlen(word) && !memcmp(tok, word, len);
}

/* A number token's status (core/number.h, the grammar io/obj.c reads by); OpenMesh reads the value. */
number_status check_float(const char *tok, size_t len)
{
	float ignored;

	return number_parse_float(tok, len, &ignored);
}

int line_error(const load_state &st, int lineno, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));

int line_error(const load_state &st, int lineno, const char *fmt, ...)
{
	char msg[512];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(msg, sizeof(msg), fmt, ap);
	va_end(ap);
	return error_set(st.err, ERR_FORMAT, "'%s' line %d: %s", st.path, lineno, msg);
}

/* Checks the first n numbers after the keyword of a v/vt/vn line. */
int scan_numbers(const load_state &st, const char *p, int n, int lineno, const char *what)
{
	for (int k = 0; k < n; k++) {
		const char *tok;
		size_t len;

		p = next_token(p, &tok, &len);
		switch (check_float(tok, len)) {
		case NUMBER_OK:
			break;
		case NUMBER_NONFINITE:
			return line_error(st, lineno, "non-finite %s", what);
		case NUMBER_MISSING:
			return line_error(st, lineno, "%s needs %d numbers", what, n);
		case NUMBER_MALFORMED:
			return line_error(st, lineno, "malformed number '%.*s' in %s",
					  int(len < 32 ? len : 32), tok, what);
		}
	}
	return 0;
}
/* ---- the STL check ------------------------------------------------------ */

uint32_t le32(const unsigned char *p)
{
	return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

/*
 * Counts the facets and refuses non-finite vertices.  Binary or ASCII is
 * decided as OpenMesh decides: binary when the size is 84 + 50 * count.
 */
int scan_stl(load_state &st, FILE *f, off_t size)
{
	unsigned char head[84];
	bool binary = false;
	uint32_t n = 0;

	if (size >= 84 && fread(head, 1, 84, f) == 84) {
		n = le32(head + 80);
		binary = off_t(84) + off_t(50) * off_t(n) == size;
	}
	if (binary) {
		unsigned char rec[50];

		for (uint32_t i = 0; i < n; i++) {
			if (fread(rec, 1, 50, f) != 50)
				return error_set(st.err, ERR_IO, "cannot read '%s': %s", st.path,
						 ferror(f) ? strerror(errno) : "unexpected end of file");
			for (int k = 3; k < 12; k++) {
				uint32_t bits = le32(rec + 4 * k);
				float v;

				memcpy(&v, &bits, sizeof(v));
				if (!std::isfinite(v))
					return error_set(st.err, ERR_FORMAT,
							 "'%s': non-finite vertex in facet %u",
							 st.path, i + 1);
			}
		}
		st.polys.source_faces = n;
		return 0;
	}
	rewind(f);
	line_reader in(f);
	int rc = 0;

	while (char *line = rc ? NULL : in.next()) {
		const char *kw, *rest;
		size_t klen;

		rest = next_token(line, &kw, &klen);
		/* OpenMesh takes any line containing "outer" as a facet's start */
		if (strstr(line, "outer") || strstr(line, "OUTER"))
			st.polys.source_faces++;
		else if (token_is(kw, klen, "vertex"))
			rc = scan_numbers(st, rest, 3, in.lineno, "vertex position");
	}
	if (!rc && in.binary)
		rc = line_error(st, in.lineno, "binary data, not an STL file");
	return rc;
}

/* ---- the PLY check ------------------------------------------------------ */

/*
 * An ASCII PLY value OpenMesh's stream cannot read ("nan", "inf") fails the
 * stream, and every later value reads as 0; so such words are refused here,
 * with their line.  Binary PLY is checked after the read.
 */
int scan_ply(load_state &st, FILE *f)
{
	line_reader in(f);
	int rc = 0;
	bool in_header = true, ascii = false;

	/* binary data, in the header or in an ASCII body, is OpenMesh's to refuse */
	while (char *line = rc ? NULL : in.next()) {
		const char *p, *tok;
		size_t tlen;

		if (in_header) {
			if (!strncmp(line, "format ascii", 12))
				ascii = true;
			else if (!strcmp(line, "end_header"))
				in_header = false;
			continue;
		}
		if (!ascii)
			break;
		for (p = next_token(line, &tok, &tlen); tlen; p = next_token(p, &tok, &tlen)) {
			if (check_float(tok, tlen) == NUMBER_NONFINITE)
				rc = line_error(st, in.lineno, "non-finite number '%.*s'",
						int(tlen < 32 ? tlen : 32), tok);
		}
	}
	return rc;
}

/* ---- reading through OpenMesh ------------------------------------------ */

int openmesh_read(load_state &st, om_capture &messages, recorder &rec,
		  OpenMesh::IO::Options &opt)
{
	messages.clear();
	if (!OpenMesh::IO::IOManager().read(st.path, rec, opt)) {
		std::string why = messages.first_line();

		if (why.empty())
			return error_set(st.err, ERR_FORMAT, "cannot read mesh '%s': not a valid %s file",
					 st.path, format_name[st.format]);
		return error_set(st.err, ERR_FORMAT, "cannot read mesh '%s': OpenMesh: %s", st.path,
				 why.c_str());
	}
	return 0;
}

int copy_positions(load_state &st, const poly_mesh &pm)
{
	for (size_t i = 0; i < pm.n_vertices(); i++) {
		const OpenMesh::Vec3f &p = pm.point(OpenMesh::VertexHandle(int(i)));

		if (mesh_polys_positions(&st.polys, p.data(), 1))
			return out_of_memory(st);
	}
	return 0;
}

/* Per-vertex attributes of a corner, when the file has them. */
int vertex_corner(load_state &st, const poly_mesh &pm, const OpenMesh::IO::Options &opt, int v)
{
	OpenMesh::VertexHandle vh(v);
	float t[2], n[3];
	bool has_t = opt.vertex_has_texcoord() && pm.has_vertex_texcoords2D();
	bool has_n = opt.vertex_has_normal() && pm.has_vertex_normals();

	if (has_t) {
		t[0] = pm.texcoord2D(vh)[0];
		t[1] = pm.texcoord2D(vh)[1];
	}
	if (has_n)
		for (int k = 0; k < 3; k++)
			n[k] = pm.normal(vh)[k];
	if (mesh_polys_corner(&st.polys, uint32_t(v), has_t ? t : NULL, has_n ? n : NULL))
		return out_of_memory(st);
	return 0;
}

/* PLY, OFF, STL: recorded faces over per-vertex attributes. */
int collect_records(load_state &st, const poly_mesh &pm, const recorder &rec,
		    const OpenMesh::IO::Options &opt, mesh_format fmt)
{
	std::vector<size_t> keep;
	long nv = long(pm.n_vertices());

	if (copy_positions(st, pm))
		return -1;
	if (fmt != FORMAT_STL)
		st.polys.source_faces = rec.nrecorded();
	/* STL facets whose corners OpenMesh merged never reach the importer */
	st.polys.skipped_faces = st.polys.source_faces - rec.nrecorded();
	for (size_t r = 0; r < rec.nrecorded(); r++) {
		const int *v = &rec.face_verts[rec.face_start[r]];
		size_t n = rec.face_start[r + 1] - rec.face_start[r];

		for (size_t c = 0; c < n; c++)
			if (v[c] < 0 || v[c] >= nv)
				return error_set(st.err, ERR_FORMAT,
						 "'%s': face %zu: face index %d out of range (%ld vertices)",
						 st.path, r + 1, v[c], nv);
		first_occurrences(v, n, keep);
		if (keep.size() < 3) {
			st.polys.skipped_faces++;
			continue;
		}
		for (size_t k : keep)
			if (vertex_corner(st, pm, opt, v[k]))
				return -1;
		if (mesh_polys_end(&st.polys, MESH_NO_MATERIAL))
			return out_of_memory(st);
	}
	return 0;
}

/*
 * OM: OpenMesh restored the connectivity; walk its faces.  Only per-vertex
 * UVs and normals: OpenMesh 9.0 restores halfedge texcoords of an OM file
 * as a custom property but does not report whether the file had them.
 */
int collect_om(load_state &st, const poly_mesh &pm, const OpenMesh::IO::Options &opt)
{
	if (copy_positions(st, pm))
		return -1;
	for (poly_mesh::FaceHandle fh : pm.faces()) {
		st.polys.source_faces++;
		for (poly_mesh::HalfedgeHandle h : pm.fh_range(fh))
			if (vertex_corner(st, pm, opt, pm.to_vertex_handle(h).idx()))
				return -1;
		if (mesh_polys_end(&st.polys, MESH_NO_MATERIAL))
			return out_of_memory(st);
	}
	return 0;
}

/* ---- the entry ---------------------------------------------------------- */

bool extension_is(const char *path, const char *ext)
{
	const char *dot = strrchr(path, '.');
	const char *slash = strrchr(path, '/');

	return dot && (!slash || dot > slash) && !strcasecmp(dot + 1, ext);
}

int format_of(const char *path, mesh_format *fmt, struct error *err)
{
	if (extension_is(path, "ply"))
		*fmt = FORMAT_PLY;
	else if (extension_is(path, "off"))
		*fmt = FORMAT_OFF;
	else if (extension_is(path, "stl") || extension_is(path, "stla") || extension_is(path, "stlb"))
		*fmt = FORMAT_STL;
	else if (extension_is(path, "om"))
		*fmt = FORMAT_OM;
	else
		return error_set(err, ERR_FORMAT,
				 "cannot read mesh '%s': unknown format (OBJ, PLY, OFF, STL or OM)",
				 path);
	return 0;
}

int read_mesh_captured(const char *path, mesh_format fmt, FILE *f, off_t size, struct mesh *m,
		       om_capture &messages, struct error *err)
{
	load_state st;
	poly_mesh pm;
	OpenMesh::IO::Options opt;

	st.path = path;
	st.format = fmt;
	st.err = err;
	if (fmt == FORMAT_STL && scan_stl(st, f, size))
		return -1;
	if (fmt == FORMAT_PLY && scan_ply(st, f))
		return -1;
	pm.request_vertex_texcoords2D();
	pm.request_vertex_normals();
	opt += OpenMesh::IO::Options::VertexTexCoord;
	opt += OpenMesh::IO::Options::VertexNormal;
	recorder rec(pm, fmt != FORMAT_OM);
	if (openmesh_read(st, messages, rec, opt))
		return -1;
	messages.clear();
	int rc;
	if (fmt == FORMAT_OM)
		rc = collect_om(st, pm, opt);
	else
		rc = collect_records(st, pm, rec, opt, fmt);
	return rc ? -1 : mesh_build(&st.polys, path, m, err);
}

}	// namespace

extern "C" int mesh_openmesh_read(const char *path, FILE *f, struct mesh *m,
				  struct error *err) noexcept
{
	mesh_format fmt = FORMAT_PLY;
	struct stat sb;

	if (format_of(path, &fmt, err))
		return -1;
	if (fstat(fileno(f), &sb))
		sb.st_size = 0;
	return shim_guard(err, path, [&] {
		om_capture messages;

		return read_mesh_captured(path, fmt, f, sb.st_size, m, messages, err);
	});
}

extern "C" const char *mesh_io_version(void) noexcept
{
	static const std::string version = "OpenMesh " + std::to_string(OM_GET_VER) + "." +
					   std::to_string(OM_GET_MAJ);

	return version.c_str();
}
