/*
 * obj.c - the OBJ reader (obj.h): one pass over the whole file in memory.
 *
 * Invariant: the file is read line by line as std::getline and OpenMesh's
 * OBJ reader saw it, so every statement, value and refusal is what the
 * OpenMesh path gave (tests/unit/test_mesh_obj.c holds its digests): lines
 * end at '\n' and are trimmed of " \t\r\n"; a line holding a NUL byte is
 * binary data.  Numbers are checked against the decimal grammar
 * [+-](digits[.digits]|.digits)([eE][+-]digits) and rounded to nearest as
 * strtof rounds them (the C++ stream extraction OpenMesh used converts a
 * float with strtof in libstdc++): short ones exactly by Clinger's fast
 * path, the others by strtof (core/number.h); "nan", "inf" and values that
 * round beyond FLT_MAX are non-finite.  A face keeps the first occurrence
 * of each vertex (as OpenMesh did); one with fewer than three distinct
 * vertices is counted in topo.skipped_faces.  Face indices are checked
 * after the pass, against the whole file: OpenMesh read every v, vt and vn
 * before any f.  Geometry (welding, triangles, topology) is io/mesh_build.c's.
 */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include "io/mesh_build.h"
#include "core/grow.h"
#include "core/number.h"
#include "io/mtl.h"
#include "io/obj.h"

#define OBJ_MATERIALS_MAX 65536

struct obj_scan {
	const char *path;
	struct error *err;
	float *v, *vt, *vn;		/* 3, 2, 3 per line */
	size_t nv, nvt, nvn, cap_v, cap_vt, cap_vn;
	int32_t *corner;		/* 3 per corner: v, vt, vn (1-based, resolved; 0 = none) */
	size_t ncorners, cap_corners;
	size_t *face_start;		/* nfaces + 1 */
	int32_t *face_material;
	int *face_line;
	size_t nfaces, cap_faces;
	char (*materials)[MESH_NAME_MAX];	/* usemtl names, in order of first use */
	int nmaterials, cap_materials;
	char **mtllibs;
	int nmtllibs, cap_mtllibs;
};

static int is_space(char c)
{
	return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

/* The token at p (up to white space): *start and *len; returns its end. */
static const char *next_token(const char *p, const char **start, size_t *len)
{
	while (*p && is_space(*p))
		p++;
	*start = p;
	while (*p && !is_space(*p))
		p++;
	*len = (size_t)(p - *start);
	return p;
}

static int line_error(const struct obj_scan *sc, int lineno, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));

static int line_error(const struct obj_scan *sc, int lineno, const char *fmt, ...)
{
	char msg[512];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(msg, sizeof(msg), fmt, ap);
	va_end(ap);
	return error_set(sc->err, ERR_FORMAT, "'%s' line %d: %s", sc->path, lineno, msg);
}

static int nomem(const struct obj_scan *sc)
{
	return error_set(sc->err, ERR_NOMEM, "'%s': out of memory", sc->path);
}

/* The first n numbers after the keyword of a v/vt/vn line into out. */
static int scan_numbers(const struct obj_scan *sc, const char *p, int n, int lineno,
			const char *what, float *out)
{
	for (int k = 0; k < n; k++) {
		const char *tok;
		size_t len;

		p = next_token(p, &tok, &len);
		switch (number_parse_float(tok, len, &out[k])) {
		case NUMBER_OK:
			break;
		case NUMBER_NONFINITE:
			return line_error(sc, lineno, "non-finite %s", what);
		case NUMBER_MISSING:
			return line_error(sc, lineno, "%s needs %d numbers", what, n);
		case NUMBER_MALFORMED:
			return line_error(sc, lineno, "malformed number '%.*s' in %s",
					  (int)(len < 32 ? len : 32), tok, what);
		}
	}
	return 0;
}

/* An index field: [+-]digits, no more, inside (-2147483647, 2147483647). */
static int parse_index(const char *s, size_t len, long *out)
{
	size_t i = 0;
	long v = 0;
	int negative = 0;

	if (!len || len >= 24)
		return 0;
	if (s[0] == '-' || s[0] == '+')
		negative = s[i++] == '-';
	if (i == len)
		return 0;
	for (; i < len; i++) {
		if (s[i] < '0' || s[i] > '9')
			return 0;
		if (v < 2147483647L)
			v = 10 * v + (s[i] - '0');
	}
	if (v >= 2147483647L)
		return 0;
	*out = negative ? -v : v;
	return 1;
}

/* One 'f' line: corners v[/vt[/vn]], negative indices resolved against the lines so far. */
static int scan_face(struct obj_scan *sc, const char *p, int lineno, int32_t material)
{
	size_t first = sc->ncorners, with_vt = 0;
	const size_t counts[3] = { sc->nv, sc->nvt, sc->nvn };

	for (;;) {
		const char *tok, *f;
		size_t len, field = 0;
		long idx[3] = { 0, 0, 0 };

		p = next_token(p, &tok, &len);
		if (!len || tok[0] == '#')
			break;
		for (f = tok;; field++) {
			const char *slash = memchr(f, '/', (size_t)(tok + len - f));
			size_t flen = slash ? (size_t)(slash - f) : (size_t)(tok + len - f);

			if (field >= 3 || (field == 0 && !flen) ||
			    (flen && !parse_index(f, flen, &idx[field])))
				return line_error(sc, lineno, "malformed face corner '%.*s'",
						  (int)(len < 32 ? len : 32), tok);
			if (!slash)
				break;
			f = slash + 1;
		}
		for (int k = 0; k < 3; k++) {
			long written = idx[k];

			if (idx[k] < 0)
				idx[k] += (long)counts[k] + 1;
			if (idx[k] < 0 || (k == 0 && idx[k] == 0))
				return line_error(sc, lineno, "%s index %ld out of range",
						  k == 0 ? "face" : k == 1 ? "texture coordinate" : "normal",
						  written);
		}
		if (array_grow((void **)&sc->corner, &sc->cap_corners, sc->ncorners + 1, 3 * sizeof(int32_t)))
			return nomem(sc);
		for (int k = 0; k < 3; k++)
			sc->corner[3 * sc->ncorners + k] = (int32_t)idx[k];
		sc->ncorners++;
		with_vt += idx[1] != 0;
	}
	size_t n = sc->ncorners - first;
	if (n < 3)
		return line_error(sc, lineno, "face with fewer than three corners");
	if (with_vt && with_vt != n)
		return line_error(sc, lineno, "face mixes corners with and without texture coordinates");
	size_t cs = sc->cap_faces, cm = sc->cap_faces, cl = sc->cap_faces;
	if (sc->nfaces + 2 > sc->cap_faces) {
		if (array_grow((void **)&sc->face_start, &cs, sc->nfaces + 2, sizeof(size_t)) ||
		    array_grow((void **)&sc->face_material, &cm, sc->nfaces + 2, sizeof(int32_t)) ||
		    array_grow((void **)&sc->face_line, &cl, sc->nfaces + 2, sizeof(int)))
			return nomem(sc);
		sc->cap_faces = cs;
	}
	sc->face_start[0] = 0;
	sc->face_material[sc->nfaces] = material;
	sc->face_line[sc->nfaces] = lineno;
	sc->face_start[++sc->nfaces] = sc->ncorners;
	return 0;
}

/* usemtl: the first word names the material (as OpenMesh read it); none = no material. */
static int scan_usemtl(struct obj_scan *sc, const char *rest, int lineno, int32_t *material)
{
	const char *name;
	size_t nlen;

	next_token(rest, &name, &nlen);
	if (!nlen) {
		*material = MESH_NO_MATERIAL;
		return 0;
	}
	if (nlen >= MESH_NAME_MAX)
		return line_error(sc, lineno, "material name longer than %d characters",
				  MESH_NAME_MAX - 1);
	/* the current one first: files switch back and forth among few names */
	if (*material != MESH_NO_MATERIAL && !strncmp(sc->materials[*material], name, nlen) &&
	    !sc->materials[*material][nlen])
		return 0;
	for (int i = 0; i < sc->nmaterials; i++)
		if (!strncmp(sc->materials[i], name, nlen) && !sc->materials[i][nlen]) {
			*material = i;
			return 0;
		}
	if (sc->nmaterials == OBJ_MATERIALS_MAX)
		return line_error(sc, lineno, "more than %d materials", OBJ_MATERIALS_MAX);
	if (sc->nmaterials == sc->cap_materials) {
		size_t cap = (size_t)sc->cap_materials;

		if (array_grow((void **)&sc->materials, &cap, cap + 1, sizeof(*sc->materials)))
			return nomem(sc);
		sc->cap_materials = (int)cap;
	}
	memcpy(sc->materials[sc->nmaterials], name, nlen);
	sc->materials[sc->nmaterials][nlen] = '\0';
	*material = sc->nmaterials++;
	return 0;
}

static int scan_mtllib(struct obj_scan *sc, const char *rest)
{
	while (*rest && is_space(*rest))
		rest++;
	if (sc->nmtllibs == sc->cap_mtllibs) {
		size_t cap = (size_t)sc->cap_mtllibs;

		if (array_grow((void **)&sc->mtllibs, &cap, cap + 1, sizeof(char *)))
			return nomem(sc);
		sc->cap_mtllibs = (int)cap;
	}
	sc->mtllibs[sc->nmtllibs] = strdup(rest);	/* the rest of the line: names may hold spaces */
	if (!sc->mtllibs[sc->nmtllibs])
		return nomem(sc);
	sc->nmtllibs++;
	return 0;
}

/* Appends n floats (one line's values) to *a. */
static int push_values(const struct obj_scan *sc, float **a, size_t *count, size_t *cap,
		       const float *val, int n)
{
	if (array_grow((void **)a, cap, *count + 1, (size_t)n * sizeof(float)))
		return nomem(sc);
	memcpy(*a + (size_t)n * *count, val, (size_t)n * sizeof(float));
	(*count)++;
	return 0;
}

/* One trimmed, NUL-terminated line. */
static int scan_line(struct obj_scan *sc, const char *line, int lineno, int32_t *material)
{
	const char *kw, *rest;
	size_t klen;
	float val[3];

	if (!line[0] || line[0] == '#')
		return 0;
	rest = next_token(line, &kw, &klen);
	if (klen == 1 && kw[0] == 'v')
		return scan_numbers(sc, rest, 3, lineno, "vertex position", val) ||
		       push_values(sc, &sc->v, &sc->nv, &sc->cap_v, val, 3);
	if (klen == 2 && kw[0] == 'v' && kw[1] == 't')
		return scan_numbers(sc, rest, 2, lineno, "texture coordinate", val) ||
		       push_values(sc, &sc->vt, &sc->nvt, &sc->cap_vt, val, 2);
	if (klen == 2 && kw[0] == 'v' && kw[1] == 'n')
		return scan_numbers(sc, rest, 3, lineno, "normal", val) ||
		       push_values(sc, &sc->vn, &sc->nvn, &sc->cap_vn, val, 3);
	if (klen == 1 && kw[0] == 'f')
		return scan_face(sc, rest, lineno, *material);
	if (klen == 6 && !memcmp(kw, "usemtl", 6))
		return scan_usemtl(sc, rest, lineno, material);
	if (klen == 6 && !memcmp(kw, "mtllib", 6))
		return scan_mtllib(sc, rest);
	return 0;
}

static int is_trim(char c)
{
	return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

/* Every line of text (size bytes, text[size] writable) in order. */
static int scan_text(struct obj_scan *sc, char *text, size_t size)
{
	int32_t material = MESH_NO_MATERIAL;
	size_t pos = 0;
	int lineno = 0;

	while (pos < size) {
		char *line = text + pos, *nl = memchr(line, '\n', size - pos);
		size_t len = nl ? (size_t)(nl - line) : size - pos;

		lineno++;
		pos += len + (nl != NULL);
		if (memchr(line, '\0', len))
			return line_error(sc, lineno, "binary data, not an OBJ file");
		while (len && is_trim(line[len - 1]))
			len--;
		line[len] = '\0';
		while (is_trim(*line))
			line++;
		if (scan_line(sc, line, lineno, &material))
			return -1;
	}
	return 0;
}

static int check_indices(const struct obj_scan *sc)
{
	for (size_t fi = 0; fi < sc->nfaces; fi++)
		for (size_t c = sc->face_start[fi]; c < sc->face_start[fi + 1]; c++) {
			const int32_t *idx = sc->corner + 3 * c;

			if ((size_t)idx[0] > sc->nv)
				return line_error(sc, sc->face_line[fi],
						  "face index %d out of range (%zu vertices)", idx[0], sc->nv);
			if ((size_t)idx[1] > sc->nvt)
				return line_error(sc, sc->face_line[fi],
						  "texture coordinate index %d out of range (%zu vt)",
						  idx[1], sc->nvt);
			if ((size_t)idx[2] > sc->nvn)
				return line_error(sc, sc->face_line[fi],
						  "normal index %d out of range (%zu vn)", idx[2], sc->nvn);
		}
	return 0;
}

/* The scanned faces as polygons: first occurrence of each vertex, values by index. */
static int make_polygons(const struct obj_scan *sc, struct mesh_polys *pl)
{
	if (mesh_polys_positions(pl, sc->v, sc->nv))
		return nomem(sc);
	pl->source_faces = sc->nfaces;
	for (size_t fi = 0; fi < sc->nfaces; fi++) {
		size_t b = sc->face_start[fi], n = sc->face_start[fi + 1] - b, kept = 0;

		for (size_t i = 0; i < n; i++) {
			const int32_t *idx = sc->corner + 3 * (b + i);
			int seen = 0;

			for (size_t j = 0; j < i && !seen; j++)
				seen = sc->corner[3 * (b + j)] == idx[0];
			kept += !seen;
		}
		if (kept < 3) {
			pl->skipped_faces++;
			continue;
		}
		for (size_t i = 0; i < n; i++) {
			const int32_t *idx = sc->corner + 3 * (b + i);
			int seen = 0;

			for (size_t j = 0; j < i && !seen; j++)
				seen = sc->corner[3 * (b + j)] == idx[0];
			if (seen)
				continue;
			if (mesh_polys_corner(pl, (uint32_t)(idx[0] - 1),
					      idx[1] ? sc->vt + 2 * (size_t)(idx[1] - 1) : NULL,
					      idx[2] ? sc->vn + 3 * (size_t)(idx[2] - 1) : NULL))
				return nomem(sc);
		}
		if (mesh_polys_end(pl, sc->face_material[fi]))
			return nomem(sc);
	}
	return 0;
}

/*
 * The usemtl names with what the MTL files say of them (io/mtl.c); a
 * later library's definition wins, as a later newmtl would.  An mtllib
 * that cannot be opened is recorded (m->mtl_missing), not fatal: the
 * caller decides (check names it as an error).
 */
static int build_materials(const struct obj_scan *sc, struct mesh *m)
{
	struct mtl_library *libs = calloc((size_t)sc->nmtllibs + 1, sizeof(*libs));
	const char *slash = strrchr(sc->path, '/');
	int dirlen = slash ? (int)(slash - sc->path + 1) : 0, nlibs = 0, rc = 0;

	if (!libs)
		return nomem(sc);
	for (int i = 0; i < sc->nmtllibs && !rc; i++) {
		struct error e = ERROR_INIT;
		char path[4096];

		snprintf(path, sizeof(path), "%.*s%s", dirlen, sc->path, sc->mtllibs[i]);
		if (!m->mtl_path[0]) {	/* truncated as before, when longer than the field */
			size_t n = strlen(path) < sizeof(m->mtl_path) ? strlen(path) : sizeof(m->mtl_path) - 1;

			memcpy(m->mtl_path, path, n);
			m->mtl_path[n] = '\0';
		}
		if (mtl_read(path, &libs[nlibs], &e)) {
			if (e.code != ERR_IO)
				rc = error_set(sc->err, e.code, "%s", e.msg);
			else
				m->mtl_missing = 1;
			continue;
		}
		nlibs++;
	}
	if (!rc && sc->nmaterials) {
		m->materials = calloc((size_t)sc->nmaterials, sizeof(*m->materials));
		if (!m->materials)
			rc = nomem(sc);
	}
	for (int i = 0; !rc && i < sc->nmaterials; i++) {
		const struct mesh_material *found = NULL;
		struct mesh_material *mm = &m->materials[i];

		for (int l = 0; l < nlibs; l++) {
			const struct mesh_material *f = mtl_find(&libs[l], sc->materials[i]);

			if (f)
				found = f;
		}
		if (found)
			*mm = *found;
		else
			for (int k = 0; k < MAP_ROLE_COUNT; k++) {
				mm->maps[k].scale[0] = mm->maps[k].scale[1] = 1.0f;
				mm->maps[k].bump_multiplier = 1.0f;
			}
		snprintf(mm->name, sizeof(mm->name), "%s", sc->materials[i]);
		mm->ntris = 0;
	}
	if (!rc) {
		m->nmaterials = sc->nmaterials;
		for (size_t t = 0; t < m->ntris; t++)
			if (m->tri_material[t] != MESH_NO_MATERIAL)
				m->materials[m->tri_material[t]].ntris++;
	}
	for (int l = 0; l < nlibs; l++)
		mtl_release(&libs[l]);
	free(libs);
	return rc;
}

static void scan_release(struct obj_scan *sc)
{
	free(sc->v);
	free(sc->vt);
	free(sc->vn);
	free(sc->corner);
	free(sc->face_start);
	free(sc->face_material);
	free(sc->face_line);
	free(sc->materials);
	for (int i = 0; i < sc->nmtllibs; i++)
		free(sc->mtllibs[i]);
	free(sc->mtllibs);
}

/* The whole file into a malloc'd buffer with one spare byte; NULL on failure (err set). */
static char *read_all(const char *path, FILE *f, size_t *size, struct error *err)
{
	struct stat sb;
	size_t cap = 1 << 16, n = 0;
	char *buf, *q;

	if (fstat(fileno(f), &sb) == 0 && sb.st_size > 0)
		cap = (size_t)sb.st_size + 1;
	buf = malloc(cap);
	if (!buf) {
		error_set(err, ERR_NOMEM, "'%s': out of memory for %zu bytes", path, cap);
		return NULL;
	}
	for (;;) {
		n += fread(buf + n, 1, cap - 1 - n, f);
		if (ferror(f)) {
			error_set(err, ERR_IO, "cannot read '%s': %s", path, strerror(errno));
			free(buf);
			return NULL;
		}
		if (n < cap - 1)
			break;
		q = realloc(buf, 2 * cap);	/* the file grew, or fstat knew no size */
		if (!q) {
			error_set(err, ERR_NOMEM, "'%s': out of memory for %zu bytes", path, 2 * cap);
			free(buf);
			return NULL;
		}
		buf = q;
		cap *= 2;
	}
	*size = n;
	return buf;
}

int obj_read(const char *path, FILE *f, struct mesh *m, struct error *err)
{
	struct obj_scan sc;
	struct mesh_polys pl;
	size_t size = 0;
	char *text = read_all(path, f, &size, err);
	int rc;

	if (!text)
		return -1;
	memset(&sc, 0, sizeof(sc));
	memset(&pl, 0, sizeof(pl));
	sc.path = path;
	sc.err = err;
	rc = scan_text(&sc, text, size);
	free(text);
	rc = rc || check_indices(&sc) || make_polygons(&sc, &pl) || mesh_build(&pl, path, m, err) ||
	     build_materials(&sc, m);
	mesh_polys_release(&pl);
	scan_release(&sc);
	return rc ? -1 : 0;
}
