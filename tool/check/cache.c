/*
 * cache.c - check results between runs (cache.h).
 *
 * Invariant: an entry is trusted only whole: its magic, key, length and
 * CRC-32 match and every count and size in it is in range, else it is a
 * miss; nothing from a rejected entry reaches the check_file.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <dirent.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <nettle/sha2.h>
#include <zlib.h>
#include "check/cache.h"
#include "core/fsutil.h"
#include "core/grow.h"

static const unsigned char entry_magic[8] = { 'L', 'T', 'C', 'H', 'E', 'C', 'K', 1 };
#define HEADER_BYTES (8 + 64 + 8)
#define PICTURE_SIDE_MAX 4096		/* thumbnails are at most 256 wide (checks.c); room to spare */
#define FINDINGS_MAX 100000

/* ---- keys ------------------------------------------------------------------ */

void check_cache_key_init(struct check_cache_key *k)
{
	memset(k, 0, sizeof(*k));
}

static void key_append(struct check_cache_key *k, const void *p, size_t n)
{
	if (k->failed || !n)
		return;
	if (k->len + n > k->cap) {
		size_t cap = k->cap ? k->cap : 4096;
		unsigned char *grown;

		while (cap < k->len + n)
			cap *= 2;
		grown = realloc(k->buf, cap);
		if (!grown) {
			k->failed = 1;
			return;
		}
		k->buf = grown;
		k->cap = cap;
	}
	memcpy(k->buf + k->len, p, n);
	k->len += n;
}

/* name NUL, then the length (8 bytes) or ~0 for absent, then the bytes: no two lists read alike */
void check_cache_key_add(struct check_cache_key *k, const char *name, const void *p, size_t n)
{
	uint64_t len = p ? (uint64_t)n : ~(uint64_t)0;

	key_append(k, name, strlen(name) + 1);
	key_append(k, &len, sizeof(len));
	if (p)
		key_append(k, p, n);
}

void check_cache_key_str(struct check_cache_key *k, const char *name, const char *s)
{
	check_cache_key_add(k, name, s, s ? strlen(s) : 0);
}

void check_cache_key_int(struct check_cache_key *k, const char *name, long long v)
{
	int64_t x = v;

	check_cache_key_add(k, name, &x, sizeof(x));
}

static void key_double(struct check_cache_key *k, const char *name, double v)
{
	check_cache_key_add(k, name, &v, sizeof(v));
}

static void key_packing(struct check_cache_key *k, const char *name, const struct map_packing *p)
{
	int ch;

	check_cache_key_int(k, name, p ? p->nchannels : -1);
	for (ch = 0; p && ch < 4; ch++)
		check_cache_key_int(k, "packing.channel", p->channel[ch]);
}

static void key_origin(struct check_cache_key *k, const struct rule_origin *o)
{
	check_cache_key_str(k, "origin.file", o->file);
	check_cache_key_int(k, "origin.line", o->line);
	check_cache_key_str(k, "origin.rule", o->rule);
}

/* The values and, since reports quote them, where each came from. */
static void key_rules(struct check_cache_key *k, const struct rule_values *v)
{
	int p;

	if (!v) {
		check_cache_key_add(k, "rules", NULL, 0);
		return;
	}
	for (p = 0; p < RULE_NPARAMS; p++) {
		check_cache_key_int(k, "rule.set", v->set[p]);
		if (!v->set[p])
			continue;
		key_double(k, "rule.value", v->value[p]);
		key_origin(k, &v->origin[p]);
	}
	check_cache_key_str(k, "rule.colorspace", v->colorspace);
	key_origin(k, &v->colorspace_origin);
}

static void key_companion(struct check_cache_key *k, const char *name, const struct check_companion *c)
{
	check_cache_key_str(k, name, c->path);
	if (!c->path)
		return;
	check_cache_key_str(k, "display", c->display);
	check_cache_key_int(k, "role", c->role);
	check_cache_key_int(k, "channel", c->channel);
	key_packing(k, "packing", c->packing);
	check_cache_key_str(k, "packing_from", c->packing_from);
	check_cache_key_str(k, "colorspace", c->colorspace);
	check_cache_key_str(k, "source", c->source);
}

void check_cache_key_input(struct check_cache_key *k, const struct check_input *in)
{
	check_cache_key_str(k, "display", in->display);
	check_cache_key_int(k, "role", in->role);
	check_cache_key_int(k, "material_role", in->material_role);
	key_packing(k, "packing", in->packing);
	check_cache_key_str(k, "packing_from", in->packing_from);
	check_cache_key_int(k, "nrules", in->nrules);
	check_cache_key_str(k, "note", in->note);
	key_rules(k, in->rules);
	check_cache_key_str(k, "colorspace", in->colorspace);
	check_cache_key_str(k, "colorspace_from", in->colorspace_from);
	check_cache_key_int(k, "channel", in->channel);
	check_cache_key_int(k, "max_pixels", in->max_pixels);
	check_cache_key_add(k, "uv_scale", in->uv_scale, sizeof(in->uv_scale));
	check_cache_key_int(k, "uv_flip", in->uv_flip);
	check_cache_key_int(k, "mesh", in->mesh != NULL);
	if (in->mesh)	/* the mesh's own content is the caller's (check_cache_mesh_digest) */
		check_cache_key_add(k, "tri_selected", in->tri_selected,
				    in->tri_selected ? in->mesh->ntris : 0);
	key_companion(k, "ao", &in->ao);
	key_companion(k, "metallic", &in->metallic);
	check_cache_key_int(k, "rig", in->rig != NULL);
	if (in->rig) {
		check_cache_key_add(k, "rig.sun_direction", in->rig->sun_direction, sizeof(in->rig->sun_direction));
		check_cache_key_add(k, "rig.sun_color", in->rig->sun_color, sizeof(in->rig->sun_color));
		key_double(k, "rig.sun_intensity", in->rig->sun_intensity);
		check_cache_key_add(k, "rig.ambient_color", in->rig->ambient_color, sizeof(in->rig->ambient_color));
		key_double(k, "rig.ambient_intensity", in->rig->ambient_intensity);
	}
}

static void to_hex(const unsigned char *d, size_t n, char *hex)
{
	static const char digits[] = "0123456789abcdef";
	size_t i;

	for (i = 0; i < n; i++) {
		hex[2 * i] = digits[d[i] >> 4];
		hex[2 * i + 1] = digits[d[i] & 15];
	}
	hex[2 * n] = '\0';
}

void check_cache_digest(const void *p, size_t n, unsigned char out[CHECK_CACHE_DIGEST])
{
	struct sha256_ctx ctx;

	sha256_init(&ctx);
	sha256_update(&ctx, n, p);
	sha256_digest(&ctx, CHECK_CACHE_DIGEST, out);
}

int check_cache_key_final(struct check_cache_key *k, char hex[CHECK_CACHE_KEY_HEX])
{
	unsigned char d[CHECK_CACHE_DIGEST];
	int rc = -1;

	if (!k->failed) {
		check_cache_digest(k->buf ? k->buf : (const unsigned char *)"", k->len, d);
		to_hex(d, sizeof(d), hex);
		rc = 0;
	}
	check_cache_key_release(k);
	return rc;
}

void check_cache_key_release(struct check_cache_key *k)
{
	if (!k)
		return;
	free(k->buf);
	memset(k, 0, sizeof(*k));
}

int check_cache_file_digest(const char *path, unsigned char out[CHECK_CACHE_DIGEST], struct error *err)
{
	struct sha256_ctx ctx;
	unsigned char buf[1 << 16];
	ssize_t got;
	int fd = open(path, O_RDONLY | O_CLOEXEC);

	if (fd < 0)
		return error_set(err, ERR_IO, "cannot open '%s': %s", path, strerror(errno));
	sha256_init(&ctx);
	while ((got = read(fd, buf, sizeof(buf))) != 0) {
		if (got < 0 && errno == EINTR)
			continue;
		if (got < 0) {
			error_set(err, ERR_IO, "cannot read '%s': %s", path, strerror(errno));
			close(fd);
			return -1;
		}
		sha256_update(&ctx, (size_t)got, buf);
	}
	close(fd);
	sha256_digest(&ctx, CHECK_CACHE_DIGEST, out);
	return 0;
}

static void sha_field(struct sha256_ctx *ctx, const void *p, size_t n)
{
	uint64_t len = p ? (uint64_t)n : ~(uint64_t)0;

	sha256_update(ctx, sizeof(len), (const uint8_t *)&len);
	if (p && n)
		sha256_update(ctx, n, p);
}

void check_cache_mesh_digest(const struct mesh *m, unsigned char out[CHECK_CACHE_DIGEST])
{
	struct sha256_ctx ctx;
	int i;

	sha256_init(&ctx);
	sha_field(&ctx, m->positions, 3 * m->nverts * sizeof(float));
	sha_field(&ctx, m->tri_verts, 3 * m->ntris * sizeof(uint32_t));
	sha_field(&ctx, m->corner_uvs, 6 * m->ntris * sizeof(float));
	sha_field(&ctx, m->corner_normals, 9 * m->ntris * sizeof(float));
	sha_field(&ctx, m->tri_material, m->ntris * sizeof(int32_t));
	for (i = 0; i < m->nmaterials; i++)
		sha_field(&ctx, m->materials[i].name, strlen(m->materials[i].name));
	sha256_digest(&ctx, CHECK_CACHE_DIGEST, out);
}

/* ---- entries ---------------------------------------------------------------- */

struct writer {
	unsigned char *buf;
	size_t len, cap;
	int failed;
};

static void put(struct writer *w, const void *p, size_t n)
{
	if (w->failed || !n)
		return;
	if (w->len + n > w->cap) {
		size_t cap = w->cap ? w->cap : 1 << 16;
		unsigned char *grown;

		while (cap < w->len + n)
			cap *= 2;
		grown = realloc(w->buf, cap);
		if (!grown) {
			w->failed = 1;
			return;
		}
		w->buf = grown;
		w->cap = cap;
	}
	memcpy(w->buf + w->len, p, n);
	w->len += n;
}

static void put_i32(struct writer *w, int v)
{
	int32_t x = v;

	put(w, &x, sizeof(x));
}

static void put_picture(struct writer *w, const struct image *img)
{
	int present = img->data != NULL;

	put_i32(w, present ? img->width : 0);
	put_i32(w, present ? img->height : 0);
	put_i32(w, present ? img->channels : 0);
	if (present)
		put(w, img->data, (size_t)img->width * (size_t)img->height * (size_t)img->channels * sizeof(float));
}

int check_cache_encode(const struct check_file *f, unsigned char **buf, size_t *len, struct error *err)
{
	struct writer w = { NULL, 0, 0, 0 };

	put_i32(&w, f->width);
	put_i32(&w, f->height);
	put_i32(&w, f->channels);
	put_i32(&w, f->bits);
	put(&w, f->colorspace, sizeof(f->colorspace));
	put(&w, f->role, sizeof(f->role));
	put(&w, f->material_role, sizeof(f->material_role));
	put_i32(&w, f->unchecked);
	put(&w, &f->m, sizeof(f->m));
	put_i32(&w, f->nfindings);
	put(&w, f->findings, (size_t)f->nfindings * sizeof(*f->findings));
	put_picture(&w, &f->thumbnail);
	put_picture(&w, &f->heatmap);
	if (w.failed) {
		free(w.buf);
		return error_set(err, ERR_NOMEM, "'%s': out of memory writing its cache entry", f->path);
	}
	*buf = w.buf;
	*len = w.len;
	return 0;
}

struct reader {
	const unsigned char *p, *end;
	const char *why;
};

static int take(struct reader *r, void *out, size_t n, const char *what)
{
	if (r->why)
		return -1;
	if ((size_t)(r->end - r->p) < n) {
		r->why = what;
		return -1;
	}
	memcpy(out, r->p, n);
	r->p += n;
	return 0;
}

static int take_i32(struct reader *r, int *v, int lo, int hi, const char *what)
{
	int32_t x;

	if (take(r, &x, sizeof(x), what))
		return -1;
	if (x < lo || x > hi) {
		r->why = what;
		return -1;
	}
	*v = x;
	return 0;
}

/* A char array from the entry must end inside itself. */
static int terminated(const char *s, size_t size)
{
	return memchr(s, '\0', size) != NULL;
}

static int take_picture(struct reader *r, struct image *img, int max_channels, const char *what)
{
	int w, h, c;
	size_t bytes;

	memset(img, 0, sizeof(*img));
	if (take_i32(r, &w, 0, PICTURE_SIDE_MAX, what) || take_i32(r, &h, 0, PICTURE_SIDE_MAX, what) ||
	    take_i32(r, &c, 0, max_channels, what))
		return -1;
	if (!w || !h || !c) {
		if (w || h || c)
			r->why = what;
		return r->why ? -1 : 0;
	}
	bytes = (size_t)w * (size_t)h * (size_t)c * sizeof(float);
	if ((size_t)(r->end - r->p) < bytes) {
		r->why = what;
		return -1;
	}
	img->data = malloc(bytes);
	if (!img->data) {
		r->why = "out of memory";
		return -1;
	}
	memcpy(img->data, r->p, bytes);
	r->p += bytes;
	img->width = w;
	img->height = h;
	img->channels = c;
	return 0;
}

static int findings_valid(const struct finding *fs, int n)
{
	int i;

	for (i = 0; i < n; i++) {
		const struct finding *f = &fs[i];

		if (f->severity < SEV_OFF || f->severity > SEV_ERROR || f->nregions < 0 || (f->not_measured & ~1) ||
		    f->nregions > FINDING_REGIONS_MAX || !terminated(f->check, sizeof(f->check)) ||
		    !terminated(f->message, sizeof(f->message)) || !terminated(f->rule, sizeof(f->rule)))
			return 0;
	}
	return 1;
}

static int measurements_valid(const struct check_measurements *m)
{
	return terminated(m->baked_ao_source, sizeof(m->baked_ao_source)) &&
	       terminated(m->baked_ao_why, sizeof(m->baked_ao_why)) &&
	       terminated(m->metal_source, sizeof(m->metal_source));
}

int check_cache_decode(const unsigned char *buf, size_t len, struct check_file *out, char *why,
		       size_t whysize)
{
	struct reader r = { buf, buf + len, NULL };
	struct check_file f;
	struct finding *findings = NULL;

	memset(&f, 0, sizeof(f));
	take_i32(&r, &f.width, 0, 1 << 30, "width");
	take_i32(&r, &f.height, 0, 1 << 30, "height");
	take_i32(&r, &f.channels, 0, 1 << 20, "channels");
	take_i32(&r, &f.bits, 0, 1 << 10, "bits");
	take(&r, f.colorspace, sizeof(f.colorspace), "colour space");
	take(&r, f.role, sizeof(f.role), "role");
	take(&r, f.material_role, sizeof(f.material_role), "material role");
	take_i32(&r, &f.unchecked, 0, 1, "unchecked");
	take(&r, &f.m, sizeof(f.m), "measurements");
	take_i32(&r, &f.nfindings, 0, FINDINGS_MAX, "finding count");
	if (!r.why && f.nfindings) {
		size_t bytes = (size_t)f.nfindings * sizeof(*findings);

		if ((size_t)(r.end - r.p) < bytes)
			r.why = "findings";
		else if (!(findings = malloc(bytes)))
			r.why = "out of memory";
		else if (take(&r, findings, bytes, "findings") == 0 && !findings_valid(findings, f.nfindings))
			r.why = "findings";
	}
	take_picture(&r, &f.thumbnail, 4, "thumbnail");
	take_picture(&r, &f.heatmap, 1, "heat map");
	if (!r.why && r.p != r.end)
		r.why = "trailing bytes";
	if (!r.why && (!terminated(f.colorspace, sizeof(f.colorspace)) || !terminated(f.role, sizeof(f.role)) ||
		       !terminated(f.material_role, sizeof(f.material_role)) || !measurements_valid(&f.m)))
		r.why = "an unterminated name";
	if (r.why) {
		if (why)
			snprintf(why, whysize, "%s", r.why);
		free(findings);
		image_release(&f.thumbnail);
		image_release(&f.heatmap);
		return -1;
	}
	out->width = f.width;
	out->height = f.height;
	out->channels = f.channels;
	out->bits = f.bits;
	memcpy(out->colorspace, f.colorspace, sizeof(f.colorspace));
	memcpy(out->role, f.role, sizeof(f.role));
	memcpy(out->material_role, f.material_role, sizeof(f.material_role));
	out->unchecked = f.unchecked;
	out->m = f.m;
	free(out->findings);
	out->findings = findings;
	out->nfindings = out->capfindings = f.nfindings;
	image_release(&out->thumbnail);
	image_release(&out->heatmap);
	out->thumbnail = f.thumbnail;
	out->heatmap = f.heatmap;
	return 0;
}

/* mkdir -p: the cache folder and the ones above it (.git/lightable/cache). */
static int mkdir_parents(const char *dir, struct error *err)
{
	char walk[4096], c;
	char *s;

	if (snprintf(walk, sizeof(walk), "%s", dir) >= (int)sizeof(walk))
		return error_set(err, ERR_LIMIT, "the cache folder's path '%s' is too long", dir);
	for (s = walk + 1;; s++) {
		if (*s != '/' && *s)
			continue;
		c = *s;
		*s = '\0';
		if (mkdir(walk, 0777) != 0 && errno != EEXIST)
			return error_set(err, ERR_IO, "cannot create the cache folder '%s': %s", walk, strerror(errno));
		*s = c;
		if (!c)
			return 0;
	}
}

static int entry_path(const char *dir, const char *key, char *out, size_t size)
{
	int n = snprintf(out, size, "%s/%s", dir, key);

	return n < 0 || (size_t)n >= size ? -1 : 0;
}

/* The whole file into memory; NULL when it cannot be read. */
static unsigned char *slurp(const char *path, size_t *len)
{
	struct stat st;
	unsigned char *buf;
	size_t got = 0;
	int fd = open(path, O_RDONLY | O_CLOEXEC);

	if (fd < 0)
		return NULL;
	if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size < HEADER_BYTES + 4 ||
	    !(buf = malloc((size_t)st.st_size))) {
		close(fd);
		return NULL;
	}
	while (got < (size_t)st.st_size) {
		ssize_t n = read(fd, buf + got, (size_t)st.st_size - got);

		if (n < 0 && errno == EINTR)
			continue;
		if (n <= 0)
			break;
		got += (size_t)n;
	}
	close(fd);
	if (got != (size_t)st.st_size) {
		free(buf);
		return NULL;
	}
	*len = got;
	return buf;
}

static uint32_t entry_crc(const unsigned char *p, size_t n)
{
	return (uint32_t)crc32(crc32(0L, Z_NULL, 0), p, (uInt)n);
}

int check_cache_load(const char *dir, const char *key, struct check_file *out, char *why, size_t whysize)
{
	char path[4096 + CHECK_CACHE_KEY_HEX];
	unsigned char *buf;
	size_t len = 0;
	uint64_t payload;
	uint32_t crc;
	const char *bad = NULL;
	int hit = 0;

	if (why && whysize)
		why[0] = '\0';
	if (entry_path(dir, key, path, sizeof(path)) || strlen(key) != 64)
		return 0;
	buf = slurp(path, &len);
	if (!buf) {
		if (why && access(path, F_OK) == 0)
			snprintf(why, whysize, "unreadable or too short");
		return 0;
	}
	memcpy(&payload, buf + 8 + 64, sizeof(payload));
	memcpy(&crc, buf + len - 4, sizeof(crc));
	if (memcmp(buf, entry_magic, sizeof(entry_magic)))
		bad = "not a lightable cache entry";
	else if (memcmp(buf + 8, key, 64))
		bad = "the entry is for another key";
	else if (payload != len - HEADER_BYTES - 4)
		bad = "its length is not the one it records";
	else if (entry_crc(buf, len - 4) != crc)
		bad = "its CRC-32 does not match";
	else	/* a payload that does not parse: decode says why */
		hit = check_cache_decode(buf + HEADER_BYTES, (size_t)payload, out, why, whysize) == 0;
	free(buf);
	if (hit)	/* used now: the last an LRU prune removes (a read-only folder only prunes worse) */
		utimensat(AT_FDCWD, path, NULL, 0);
	if (bad && why)
		snprintf(why, whysize, "%s", bad);
	return hit;
}

int check_cache_store(const char *dir, const char *key, const struct check_file *f, struct error *err)
{
	char path[4096 + CHECK_CACHE_KEY_HEX], tmp[4096 + CHECK_CACHE_KEY_HEX + 16];
	unsigned char *payload = NULL;
	struct writer w = { NULL, 0, 0, 0 };
	uint64_t plen;
	uint32_t crc;
	size_t done = 0;
	int fd, rc = -1;

	if (entry_path(dir, key, path, sizeof(path)) || strlen(key) != 64 ||
	    snprintf(tmp, sizeof(tmp), "%s.tmpXXXXXX", path) >= (int)sizeof(tmp))
		return error_set(err, ERR_LIMIT, "the cache folder's path '%s' is too long", dir);
	if (mkdir_parents(dir, err))
		return -1;
	if (check_cache_encode(f, &payload, &done, err))
		return -1;
	plen = done;
	put(&w, entry_magic, sizeof(entry_magic));
	put(&w, key, 64);
	put(&w, &plen, sizeof(plen));
	put(&w, payload, done);
	free(payload);
	crc = w.failed ? 0 : entry_crc(w.buf, w.len);
	put(&w, &crc, sizeof(crc));
	if (w.failed) {
		free(w.buf);
		return error_set(err, ERR_NOMEM, "'%s': out of memory writing its cache entry", f->path);
	}
	fd = mkstemp(tmp);
	if (fd < 0) {
		error_set(err, ERR_IO, "cannot write a cache entry in '%s': %s", dir, strerror(errno));
		free(w.buf);
		return -1;
	}
	for (done = 0; done < w.len;) {
		ssize_t n = write(fd, w.buf + done, w.len - done);

		if (n < 0 && errno == EINTR)
			continue;
		if (n <= 0)
			break;
		done += (size_t)n;
	}
	if (close(fd) != 0 || done != w.len)
		error_set(err, ERR_IO, "cannot write the cache entry '%s': %s", tmp, strerror(errno ? errno : EIO));
	else if (rename(tmp, path) != 0)
		error_set(err, ERR_IO, "cannot rename '%s' to '%s': %s", tmp, path, strerror(errno));
	else
		rc = 0;
	if (rc)
		unlink(tmp);
	free(w.buf);
	return rc;
}

/* ---- pruning ---------------------------------------------------------------- */

#define TEMP_AGE_MAX 3600		/* seconds: no entry takes an hour to write */

static int is_hex64(const char *name)
{
	int i;

	for (i = 0; i < 64; i++)
		if (!((name[i] >= '0' && name[i] <= '9') || (name[i] >= 'a' && name[i] <= 'f')))
			return 0;
	return 1;
}

struct pruned { char name[CHECK_CACHE_KEY_HEX]; struct timespec used; unsigned long long bytes; };

static int by_use(const void *a, const void *b)
{
	const struct pruned *x = a, *y = b;

	if (x->used.tv_sec != y->used.tv_sec)
		return x->used.tv_sec < y->used.tv_sec ? -1 : 1;
	if (x->used.tv_nsec != y->used.tv_nsec)
		return x->used.tv_nsec < y->used.tv_nsec ? -1 : 1;
	return strcmp(x->name, y->name);	/* a total order */
}

int check_cache_prune(const char *dir, unsigned long long max_bytes, time_t since, int *removed,
		      unsigned long long *kept_bytes, struct error *err)
{
	DIR *d = opendir(dir);
	struct dirent *e;
	struct pruned *list = NULL;
	size_t n = 0, cap = 0, i;
	unsigned long long total = 0;
	time_t now = time(NULL);
	int gone = 0;

	if (removed)
		*removed = 0;
	if (kept_bytes)
		*kept_bytes = 0;
	if (!d) {
		if (errno == ENOENT)
			return 0;
		return error_set(err, ERR_IO, "cannot read the cache folder '%s': %s", dir, strerror(errno));
	}
	while ((e = readdir(d))) {
		size_t len = strlen(e->d_name);
		struct stat st;

		if (len < 64 || !is_hex64(e->d_name) || (len != 64 && (len != 64 + 4 + 6 ||
		    strncmp(e->d_name + 64, ".tmp", 4))))
			continue;
		if (fstatat(dirfd(d), e->d_name, &st, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISREG(st.st_mode))
			continue;
		if (len != 64) {	/* a temporary: its writer's rename never came */
			if (st.st_mtime < now - TEMP_AGE_MAX && unlinkat(dirfd(d), e->d_name, 0) == 0)
				gone++;
			continue;
		}
		if (array_grow((void **)&list, &cap, n + 1, sizeof(*list))) {
			closedir(d);
			free(list);
			return error_set(err, ERR_NOMEM, "out of memory reading the cache folder '%s'", dir);
		}
		memcpy(list[n].name, e->d_name, 64);
		list[n].name[64] = '\0';
		list[n].used = st.st_mtim;
		list[n].bytes = (unsigned long long)st.st_size;
		total += list[n].bytes;
		n++;
	}
	if (total > max_bytes && n) {
		qsort(list, n, sizeof(*list), by_use);
		for (i = 0; i < n && total > max_bytes; i++) {
			if (list[i].used.tv_sec >= since)
				break;	/* sorted: the rest are this run's too */
			if (unlinkat(dirfd(d), list[i].name, 0) == 0 || errno == ENOENT) {
				total -= list[i].bytes;	/* ENOENT: a run at the same time pruned it */
				gone++;
			}
		}
	}
	closedir(d);
	free(list);
	if (removed)
		*removed = gone;
	if (kept_bytes)
		*kept_bytes = total;
	return 0;
}
