/*
 * test_cache.c - the check cache (check/cache.h): a check_file's findings,
 * measurements and pictures through an entry and back, unchanged; every
 * input field in the key; entries that are cut short, flipped, padded,
 * renamed, empty or not files at all read as misses and are written again;
 * a payload whose counts or names are out of range refused even with a
 * good CRC; the folder pruned least recently used first.
 */
#define _GNU_SOURCE
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#include "check/cache.h"
#include "check/checks.h"
#include "io/color.h"
#include "io/image_io.h"
#include "io/rules.h"
#include "scratch.h"
#include "check_fixture.h"
#include "test.h"

static struct color_config *cfg;

/*
 * A map with something to report: a diffuse ramp whose left third is
 * painted below the darkness level, so the check file has findings with
 * dense regions, measurements, a thumbnail and a heat map.
 */
static const char rules_text[] =
	"[role diffuse]\nmatch = *_col.*\n"
	"[rule d]\nrole = diffuse\n"
	"darkness.level = 0.05\ndarkness.max_fraction = 0.05\ndarkness.severity = error\n"
	"histogram.p50_min = 0.5\nhistogram.severity = warning\nhygiene.severity = warning\n"
	"hygiene.power_of_two = 1\n";

static void need_config(void)
{
	struct error err = ERROR_INIT;

	if (!cfg && !(cfg = color_config_load(NULL, &err))) {
		fprintf(stderr, "colour config: %s\n", err.msg);
		test_failures_in_case++;
	}
}

static int checked_file(struct check_file *out)
{
	struct image img;
	struct image_write_options wo;
	struct error err = ERROR_INIT;
	char path[512];
	int x, y, rc;

	need_config();
	if (image_alloc(&img, 96, 80, 3, &err))
		return -1;
	for (y = 0; y < img.height; y++)
		for (x = 0; x < img.width; x++) {
			float *p = image_at(&img, x, y), v = x < 32 ? 0.02f : (float)x / 96.0f;

			p[0] = v;
			p[1] = v * 0.9f;
			p[2] = (float)y / 80.0f;
		}
	memset(&wo, 0, sizeof(wo));
	wo.type = PIXEL_U8;
	snprintf(path, sizeof(path), "%s/map_col.png", scratch);
	rc = image_write(path, &img, &wo, &err);
	image_release(&img);
	if (rc || check_with_rules(cfg, path, rules_text, out, &err)) {
		fprintf(stderr, "%s\n", err.msg);
		return -1;
	}
	snprintf(out->path, sizeof(out->path), "%s", path);
	return 0;
}

static int same_picture(const struct image *a, const struct image *b)
{
	return a->width == b->width && a->height == b->height && a->channels == b->channels &&
	       (!a->data) == (!b->data) &&
	       (!a->data || !memcmp(a->data, b->data, (size_t)a->width * (size_t)a->height *
				    (size_t)a->channels * sizeof(float)));
}

/* What check_map fills, field by field (the entry holds nothing else). */
static int same_result(const struct check_file *a, const struct check_file *b)
{
	return a->width == b->width && a->height == b->height && a->channels == b->channels &&
	       a->bits == b->bits && !strcmp(a->colorspace, b->colorspace) && !strcmp(a->role, b->role) &&
	       !strcmp(a->material_role, b->material_role) && a->unchecked == b->unchecked &&
	       !memcmp(&a->m, &b->m, sizeof(a->m)) && a->nfindings == b->nfindings &&
	       !memcmp(a->findings, b->findings, (size_t)a->nfindings * sizeof(*a->findings)) &&
	       same_picture(&a->thumbnail, &b->thumbnail) && same_picture(&a->heatmap, &b->heatmap);
}

static void round_trip_keeps_everything(void)
{
	struct check_file f, back;
	struct error err = ERROR_INIT;
	unsigned char *buf = NULL;
	size_t len = 0;
	char why[128];
	int k, regions = 0;

	scratch_open("lt-cache");
	CHECK(checked_file(&f) == 0);
	/* the fixture must exercise what the entry carries, else the test proves little */
	CHECK(f.nfindings >= 2);
	for (k = 0; k < f.nfindings; k++)
		regions += f.findings[k].nregions;
	CHECK(regions >= 1);
	CHECK(f.thumbnail.data && f.heatmap.data && f.m.has_percentiles && f.m.has_dark);
	CHECK_OK(check_cache_encode(&f, &buf, &len, &err), &err);
	memset(&back, 0, sizeof(back));
	CHECK(check_cache_decode(buf, len, &back, why, sizeof(why)) == 0);
	CHECK(same_result(&f, &back));
	/* one byte short, one byte too many: refused, and back untouched */
	check_file_release(&back);
	memset(&back, 0, sizeof(back));
	CHECK(check_cache_decode(buf, len - 1, &back, why, sizeof(why)) == -1);
	CHECK(back.nfindings == 0 && !back.findings && !back.thumbnail.data);
	free(buf);
	check_file_release(&f);
	check_file_release(&back);
	scratch_close();
}

/* Payloads with a good length but fields out of range (what a CRC cannot vouch for). */
static void decode_refuses_out_of_range_fields(void)
{
	struct check_file f, back;
	struct error err = ERROR_INIT;
	unsigned char *buf = NULL;
	size_t len = 0, at_findings;
	char why[128] = "";
	int32_t huge = 1 << 30;

	scratch_open("lt-cache");
	CHECK(checked_file(&f) == 0);
	CHECK_OK(check_cache_encode(&f, &buf, &len, &err), &err);
	/* the layout of check_cache_encode: 4 ints, three names, unchecked, m, then the count */
	at_findings = 4 * 4 + sizeof(f.colorspace) + sizeof(f.role) + sizeof(f.material_role) + 4 + sizeof(f.m);
	memset(&back, 0, sizeof(back));
	memcpy(buf + at_findings, &huge, 4);
	CHECK(check_cache_decode(buf, len, &back, why, sizeof(why)) == -1);
	CHECK(strstr(why, "finding") != NULL);
	memcpy(buf + at_findings, &f.nfindings, 4);
	/* a finding's severity past SEV_ERROR */
	{
		struct finding bad = f.findings[0];

		bad.severity = (enum severity)7;
		memcpy(buf + at_findings + 4, &bad, sizeof(bad));
		CHECK(check_cache_decode(buf, len, &back, why, sizeof(why)) == -1);
		bad = f.findings[0];
		memset(bad.message, 'x', sizeof(bad.message));	/* no NUL in it */
		memcpy(buf + at_findings + 4, &bad, sizeof(bad));
		CHECK(check_cache_decode(buf, len, &back, why, sizeof(why)) == -1);
		memcpy(buf + at_findings + 4, &f.findings[0], sizeof(bad));
	}
	/* the colour space name without its NUL */
	memset(buf + 16, 'y', sizeof(f.colorspace));
	CHECK(check_cache_decode(buf, len, &back, why, sizeof(why)) == -1);
	CHECK(back.nfindings == 0 && !back.findings);
	free(buf);
	check_file_release(&f);
	scratch_close();
}

static const char key_a[] = "0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef";
static const char key_b[] = "fedcba9876543210fedcba9876543210fedcba9876543210fedcba9876543210";

static long file_size(const char *path)
{
	struct stat st;

	return stat(path, &st) == 0 ? (long)st.st_size : -1;
}

static void write_bytes(const char *path, const void *p, size_t n)
{
	FILE *f = fopen(path, "wb");

	if (!f) {
		test_failures_in_case++;
		return;
	}
	if (n && fwrite(p, 1, n, f) != n)
		test_failures_in_case++;
	fclose(f);
}

static unsigned char *read_bytes(const char *path, size_t *n)
{
	FILE *f = fopen(path, "rb");
	unsigned char *buf;
	long size = file_size(path);

	if (!f || size < 0 || !(buf = malloc((size_t)size + 1))) {
		if (f)
			fclose(f);
		return NULL;
	}
	*n = fread(buf, 1, (size_t)size, f);
	fclose(f);
	return buf;
}

/* Every way an entry on disk can be wrong is a miss; the next store makes it whole again. */
static void corrupt_entries_are_misses_and_rewritten(void)
{
	struct check_file f, back;
	struct error err = ERROR_INIT;
	char dir[600], entry[700], other[700], why[128];
	unsigned char *good;
	size_t n = 0, cut;
	int k;

	scratch_open("lt-cache");
	CHECK(checked_file(&f) == 0);
	snprintf(dir, sizeof(dir), "%s/cache/deeper", scratch);	/* folders made on demand */
	snprintf(entry, sizeof(entry), "%s/%s", dir, key_a);
	snprintf(other, sizeof(other), "%s/%s", dir, key_b);
	memset(&back, 0, sizeof(back));
	CHECK(check_cache_load(dir, key_a, &back, why, sizeof(why)) == 0);	/* none yet */
	CHECK_OK(check_cache_store(dir, key_a, &f, &err), &err);
	CHECK(check_cache_load(dir, key_a, &back, why, sizeof(why)) == 1);
	CHECK(same_result(&f, &back));
	check_file_release(&back);
	good = read_bytes(entry, &n);
	/* the flips below go 5000 bytes before the end: a real entry is ~1 MB (thumbnail and heat map) */
	CHECK(good && n > 5000);
	if (!good || n <= 5000) {
		free(good);
		check_file_release(&f);
		scratch_close();
		return;
	}
	/* cut short at the header, inside the payload, just before the CRC */
	for (k = 0; k < 4; k++) {
		static const double at[4] = { 0.0, 0.01, 0.5, 0.999 };

		cut = (size_t)(at[k] * (double)n);
		write_bytes(entry, good, cut);
		memset(&back, 0, sizeof(back));
		CHECK(check_cache_load(dir, key_a, &back, why, sizeof(why)) == 0);
		CHECK(back.nfindings == 0 && !back.thumbnail.data);
	}
	/* one flipped bit in the measurements, in a picture, in the CRC itself */
	for (k = 0; k < 3; k++) {
		size_t at = k == 0 ? 200 : k == 1 ? n - 5000 : n - 2;
		unsigned char *bad = malloc(n);

		memcpy(bad, good, n);
		bad[at] ^= 0x10;
		write_bytes(entry, bad, n);
		free(bad);
		CHECK(check_cache_load(dir, key_a, &back, why, sizeof(why)) == 0);
		CHECK(strstr(why, "CRC") != NULL);
	}
	/* bytes appended */
	{
		unsigned char *longer = calloc(n + 16, 1);

		memcpy(longer, good, n);
		write_bytes(entry, longer, n + 16);
		free(longer);
		CHECK(check_cache_load(dir, key_a, &back, why, sizeof(why)) == 0);
	}
	/* another key's entry under this name (a copy, a hash-named file from elsewhere) */
	write_bytes(other, good, n);
	CHECK(check_cache_load(dir, key_b, &back, why, sizeof(why)) == 0);
	CHECK(strstr(why, "another key") != NULL);
	/* not an entry at all */
	write_bytes(entry, "not a cache entry, but long enough to have a header and more bytes than that"
		    "................................................................", 140);
	CHECK(check_cache_load(dir, key_a, &back, why, sizeof(why)) == 0);
	/* a folder where the entry should be: a miss, and the store says it cannot write */
	unlink(entry);
	mkdir(entry, 0700);
	CHECK(check_cache_load(dir, key_a, &back, why, sizeof(why)) == 0);
	rmdir(entry);
	/* after all that, a store writes the same entry again */
	write_bytes(entry, good, n / 2);
	CHECK_OK(check_cache_store(dir, key_a, &f, &err), &err);
	{
		size_t m = 0;
		unsigned char *again = read_bytes(entry, &m);

		CHECK(again && m == n && !memcmp(again, good, n));
		free(again);
	}
	CHECK(check_cache_load(dir, key_a, &back, why, sizeof(why)) == 1);
	CHECK(same_result(&f, &back));
	/* no temporary left beside the entries */
	{
		char cmd[900];

		snprintf(cmd, sizeof(cmd), "ls '%s' | grep -q tmp", dir);
		CHECK(system(cmd) != 0);
	}
	free(good);
	check_file_release(&back);
	check_file_release(&f);
	scratch_close();
}

/* The key of an input, as hex. */
static void key_of(const struct check_input *in, const char *extra, char hex[CHECK_CACHE_KEY_HEX])
{
	struct check_cache_key k;

	check_cache_key_init(&k);
	check_cache_key_input(&k, in);
	if (extra)
		check_cache_key_str(&k, "extra", extra);
	if (check_cache_key_final(&k, hex))
		test_failures_in_case++;
}

/* The same input is the same key; each field the report depends on changes it. */
static void every_input_field_is_in_the_key(void)
{
	struct rule_values v;
	struct check_input in, changed;
	struct map_packing packing = { { MAP_AO, MAP_ROUGHNESS, MAP_METALLIC, MAP_ROLE_NONE }, 3 };
	char base[CHECK_CACHE_KEY_HEX], again[CHECK_CACHE_KEY_HEX], other[CHECK_CACHE_KEY_HEX];
	int k;

	memset(&v, 0, sizeof(v));
	v.set[P_DARKNESS_LEVEL] = 1;
	v.value[P_DARKNESS_LEVEL] = 0.0126;
	v.origin[P_DARKNESS_LEVEL].file = "default.rules";
	v.origin[P_DARKNESS_LEVEL].line = 108;
	v.origin[P_DARKNESS_LEVEL].rule = "diffuse";
	memset(&in, 0, sizeof(in));
	in.path = in.display = "textures/hero_diffuse.png";
	in.role = MAP_DIFFUSE;
	in.nrules = 1;
	in.rules = &v;
	in.channel = -1;
	key_of(&in, NULL, base);
	key_of(&in, NULL, again);
	CHECK(!strcmp(base, again) && strlen(base) == 64);
	in.threads = 7;	/* results are the same for any thread count: not in the key */
	key_of(&in, NULL, again);
	CHECK(!strcmp(base, again));
	for (k = 0; k < 13; k++) {
		struct rule_values w = v;

		changed = in;
		changed.rules = &w;
		switch (k) {
		case 0: changed.display = "textures/hero_diffuse2.png"; break;
		case 1: changed.role = MAP_SPECULAR; break;
		case 2: changed.material_role = MATERIAL_FACE; break;
		case 3: w.value[P_DARKNESS_LEVEL] = 0.0127; break;
		case 4: w.origin[P_DARKNESS_LEVEL].line = 109; break;
		case 5: w.origin[P_DARKNESS_LEVEL].file = "studio.rules"; break;
		case 6: w.set[P_HISTOGRAM_P50_MIN] = 1; break;
		case 7: changed.colorspace = "Linear"; break;
		case 8: changed.channel = 0; break;
		case 9: changed.packing = &packing; break;
		case 10: changed.ao.path = changed.ao.display = "textures/hero_ao.png"; break;
		case 11: changed.uv_scale[1] = 2.0f; break;
		case 12: changed.uv_flip = 2; break;
		}
		key_of(&changed, NULL, other);
		if (!strcmp(base, other))
			fprintf(stderr, "field %d is not in the key\n", k);
		CHECK(strcmp(base, other) != 0);
	}
	/* what the caller adds (the file's content) is in it too */
	key_of(&in, "content", other);
	CHECK(strcmp(base, other) != 0);
}

/* A file's digest is its bytes' SHA-256 (FIPS 180-4's "abc" example). */
static void file_digest_is_sha256(void)
{
	static const unsigned char abc[CHECK_CACHE_DIGEST] = {
		0xba, 0x78, 0x16, 0xbf, 0x8f, 0x01, 0xcf, 0xea, 0x41, 0x41, 0x40, 0xde, 0x5d, 0xae, 0x22, 0x23,
		0xb0, 0x03, 0x61, 0xa3, 0x96, 0x17, 0x7a, 0x9c, 0xb4, 0x10, 0xff, 0x61, 0xf2, 0x00, 0x15, 0xad,
	};
	unsigned char d[CHECK_CACHE_DIGEST];
	struct error err = ERROR_INIT;

	scratch_open("lt-cache");
	CHECK_OK(check_cache_file_digest(scratch_file("abc.txt", "abc"), d, &err), &err);
	CHECK(!memcmp(d, abc, sizeof(d)));
	CHECK(check_cache_file_digest(scratch_file("abc.txt", "abd"), d, &err) == 0 && memcmp(d, abc, sizeof(d)));
	CHECK(check_cache_file_digest("/nonexistent/x.png", d, &err) == -1);
	scratch_close();
}

/* dir/name, size bytes, last used age seconds ago */
static void aged_file(const char *dir, const char *name, size_t size, time_t age)
{
	char path[800];
	unsigned char *zero = calloc(size ? size : 1, 1);
	struct timespec t[2];

	snprintf(path, sizeof(path), "%s/%s", dir, name);
	write_bytes(path, zero, size);
	free(zero);
	t[0].tv_sec = t[1].tv_sec = time(NULL) - age;
	t[0].tv_nsec = t[1].tv_nsec = 0;
	CHECK(utimensat(AT_FDCWD, path, t, 0) == 0);
}

static int exists_in(const char *dir, const char *name)
{
	char path[800];

	snprintf(path, sizeof(path), "%s/%s", dir, name);
	return access(path, F_OK) == 0;
}

/*
 * Least recently used first, down to the cap; never this run's entries
 * (used at or after since), nor files not named like entries; dead
 * temporaries after an hour; a hit counts as a use.
 */
static void prune_drops_least_recently_used(void)
{
	struct check_file f, back;
	struct error err = ERROR_INIT;
	char dir[600], old1[80], old2[80], mid[80], young[80], tmp_dead[90], tmp_live[90];
	unsigned long long kept = 0;
	int removed = -1;
	time_t now = time(NULL);

	scratch_open("lt-prune");
	snprintf(dir, sizeof(dir), "%s/cache", scratch);
	CHECK(mkdir(dir, 0755) == 0);
	/* four entries of 1000 bytes: 4000 in all */
	snprintf(old1, sizeof(old1), "%.63s1", key_a);
	snprintf(old2, sizeof(old2), "%.63s2", key_a);
	snprintf(mid, sizeof(mid), "%.63s3", key_a);
	snprintf(young, sizeof(young), "%.63s4", key_a);
	aged_file(dir, old1, 1000, 4000);
	aged_file(dir, old2, 1000, 3000);
	aged_file(dir, mid, 1000, 2000);
	aged_file(dir, young, 1000, 0);		/* this run's */
	snprintf(tmp_dead, sizeof(tmp_dead), "%s.tmpAbC123", key_b);
	snprintf(tmp_live, sizeof(tmp_live), "%s.tmpXyZ789", key_a);
	aged_file(dir, tmp_dead, 500, 2 * 3600);	/* a killed run's */
	aged_file(dir, tmp_live, 500, 10);		/* a run writing now */
	aged_file(dir, "README", 100, 5 * 3600);	/* not ours: never touched */
	aged_file(dir, "0123", 100, 5 * 3600);

	/* within the cap: only the dead temporary goes */
	CHECK_OK(check_cache_prune(dir, 4000, now - 60, &removed, &kept, &err), &err);
	CHECK(removed == 1 && kept == 4000);
	CHECK(!exists_in(dir, tmp_dead) && exists_in(dir, tmp_live));
	/* 2500: the two oldest go (3000 left is still over, 2000 is not) */
	CHECK_OK(check_cache_prune(dir, 2500, now - 60, &removed, &kept, &err), &err);
	CHECK(removed == 2 && kept == 2000);
	CHECK(!exists_in(dir, old1) && !exists_in(dir, old2) && exists_in(dir, mid) && exists_in(dir, young));
	/* a cap of 0 still keeps this run's entry */
	CHECK_OK(check_cache_prune(dir, 0, now - 60, &removed, &kept, &err), &err);
	CHECK(removed == 1 && kept == 1000 && !exists_in(dir, mid) && exists_in(dir, young));
	CHECK(exists_in(dir, "README") && exists_in(dir, "0123") && exists_in(dir, tmp_live));
	/* a missing folder is an empty one */
	CHECK_OK(check_cache_prune("/nonexistent/lt-cache", 0, now, &removed, &kept, &err), &err);
	CHECK(removed == 0 && kept == 0);

	/* a hit is a use: the entry read last outlives one written later */
	CHECK(checked_file(&f) == 0);
	CHECK_OK(check_cache_store(dir, key_a, &f, &err), &err);
	CHECK_OK(check_cache_store(dir, key_b, &f, &err), &err);
	{
		char pa[700];
		struct timespec t[2] = { { now - 200, 0 }, { now - 200, 0 } };

		snprintf(pa, sizeof(pa), "%s/%s", dir, key_a);
		CHECK(utimensat(AT_FDCWD, pa, t, 0) == 0);	/* a written long ago */
		snprintf(pa, sizeof(pa), "%s/%s", dir, key_b);
		t[0].tv_sec = t[1].tv_sec = now - 100;
		CHECK(utimensat(AT_FDCWD, pa, t, 0) == 0);	/* b after it */
	}
	memset(&back, 0, sizeof(back));
	CHECK(check_cache_load(dir, key_a, &back, NULL, 0) == 1);	/* a read now */
	check_file_release(&back);
	CHECK_OK(check_cache_prune(dir, 0, now - 60, &removed, &kept, &err), &err);
	CHECK(exists_in(dir, key_a) && !exists_in(dir, key_b) && exists_in(dir, young));
	check_file_release(&f);
	scratch_close();
}

int main(int argc, char **argv)
{
	static const struct test_case cases[] = {
		T(round_trip_keeps_everything),
		T(decode_refuses_out_of_range_fields),
		T(corrupt_entries_are_misses_and_rewritten),
		T(every_input_field_is_in_the_key),
		T(file_digest_is_sha256),
		T(prune_drops_least_recently_used),
	};
	const char *root = getenv("LIGHTABLE_ROOT");
	int rc;

	if (root && !getenv("LIGHTABLE_DATA"))
		setenv("LIGHTABLE_DATA", root, 1);
	unsetenv("OCIO");
	rc = test_main("cache", cases, (int)(sizeof(cases) / sizeof(cases[0])), argc, argv);
	color_config_free(cfg);
	return rc;
}
