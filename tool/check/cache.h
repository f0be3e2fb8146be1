/*
 * cache.h - check results kept between runs, keyed by everything a check
 * reads, so committing again after fixing one map re-checks only that map.
 *
 * A key is the SHA-256 of a list of named fields: the tool's identity
 * (its version and build id, the libraries' versions), every field of the
 * struct check_input (rules' effective values and where each came from,
 * roles, packing, forced colour space, the companions' names, the rig),
 * and the content of every file the check opens: the map (git's blob id
 * in a staged commit, else a SHA-256 of its bytes), its AO and metalness
 * maps, its mesh (the triangles, UVs, normals and materials it was read
 * into, and the faces selected), the colour config.  So a change to any
 * of them is a different key; an entry is never updated, only replaced.
 *
 * An entry is one file named by its key: a header (magic, key, payload
 * length), the payload (what check_map() fills in a struct check_file:
 * size, colour space, measurements, findings, thumbnail, heat map), and a
 * CRC-32 of all of that.  It is read strictly: a short, long, corrupt or
 * foreign file, or one whose fields are out of range, is a miss and the
 * check runs and writes it again.  The payload holds the structs' bytes
 * as this build lays them out; the key includes the build id, so only the
 * build that wrote an entry ever reads it.  Writes go to a temporary file
 * in the same folder, then rename(2): a reader sees a whole entry or
 * none, and runs at the same time cannot mix theirs.  The folder is kept
 * within a size by dropping the least recently used entries
 * (check_cache_prune), as every key a rebuilt tool makes is new.
 *
 * Where the folder is (.git/lightable/cache, $XDG_CACHE_HOME/lightable)
 * is the command's choice (cli/cmd_check.c); this file only reads and
 * writes entries in the folder it is given.
 */
#ifndef LT_CHECK_CACHE_H
#define LT_CHECK_CACHE_H

#include <stddef.h>
#include <time.h>
#include "check/checks.h"
#include "core/error.h"
#include "core/mesh.h"

#define CHECK_CACHE_DIGEST 32		/* SHA-256 */
#define CHECK_CACHE_KEY_HEX (2 * CHECK_CACHE_DIGEST + 1)

/* A key being built: its fields, hashed when final. */
struct check_cache_key {
	unsigned char *buf;
	size_t len, cap;
	int failed;		/* out of memory while adding: the key is unusable */
};

void check_cache_key_init(struct check_cache_key *k);
/* Adds a named field (bytes); a NULL p with n == 0 differs from an empty one. */
void check_cache_key_add(struct check_cache_key *k, const char *name, const void *p, size_t n);
void check_cache_key_str(struct check_cache_key *k, const char *name, const char *s);
void check_cache_key_int(struct check_cache_key *k, const char *name, long long v);
/* Every field of the check's input but the files' contents (the caller adds those). */
void check_cache_key_input(struct check_cache_key *k, const struct check_input *in);
/* The key's hex; -1 when it failed.  Frees the fields either way. */
int check_cache_key_final(struct check_cache_key *k, char hex[CHECK_CACHE_KEY_HEX]);
void check_cache_key_release(struct check_cache_key *k);	/* NULL-safe */

/* SHA-256 of bytes, of a file's content, of what a mesh was read into. */
void check_cache_digest(const void *p, size_t n, unsigned char out[CHECK_CACHE_DIGEST]);
int check_cache_file_digest(const char *path, unsigned char out[CHECK_CACHE_DIGEST], struct error *err);
void check_cache_mesh_digest(const struct mesh *m, unsigned char out[CHECK_CACHE_DIGEST]);

/*
 * What check_map() filled in f, as an entry's payload (*buf malloc'd),
 * and back: decode fills those fields of out (findings and pictures
 * allocated; the rest of out untouched) or returns -1, with why, and
 * leaves out as it was.
 */
int check_cache_encode(const struct check_file *f, unsigned char **buf, size_t *len, struct error *err);
int check_cache_decode(const unsigned char *buf, size_t len, struct check_file *out, char *why,
		       size_t whysize);

/*
 * 1 and out filled when dir holds a valid entry for key; 0 when it holds
 * none, or one that fails validation (why says what, when given).
 */
int check_cache_load(const char *dir, const char *key, struct check_file *out, char *why, size_t whysize);
/* Writes the entry for key atomically; dir is created when missing. */
int check_cache_store(const char *dir, const char *key, const struct check_file *f, struct error *err);

/*
 * Keeps dir within max_bytes, least recently used first: an entry's
 * mtime is when it was written or last read (check_cache_load touches a
 * hit), and none used at or after since (the running check's own) is
 * removed, so a cap smaller than one run's entries only empties the
 * older ones.  Temporaries a killed run left (an entry's name and
 * ".tmp" and six characters) go once they are an hour old.  Only files
 * named like entries or their temporaries are ever removed.  What is
 * left, into *kept_bytes, and how many were removed, into *removed (both
 * optional).  A missing dir is empty.
 */
int check_cache_prune(const char *dir, unsigned long long max_bytes, time_t since, int *removed,
		      unsigned long long *kept_bytes, struct error *err);

#endif
