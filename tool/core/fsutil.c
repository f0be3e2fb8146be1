/* fsutil.c - atomic outputs (temp sibling + rename) and data-file lookup. */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "fsutil.h"

int fs_temp_sibling(const char *path, char *tmp, size_t tmpsize, struct error *err)
{
	const char *slash = strrchr(path, '/');
	const char *base = slash ? slash + 1 : path;
	const char *dot = strrchr(base, '.');
	int dirlen = slash ? (int)(slash - path + 1) : 0;
	int suffixlen = dot ? (int)strlen(dot) : 0;
	int fd, n;

	if (!*base)
		return error_set(err, ERR_INVALID, "'%s' is a directory, not a file name", path);
	n = snprintf(tmp, tmpsize, "%.*s.%.*s.tmpXXXXXX%s", dirlen, path,
		     (int)(strlen(base) - (size_t)suffixlen), base, dot ? dot : "");
	if (n < 0 || (size_t)n >= tmpsize)
		return error_set(err, ERR_INVALID, "output path '%s' is too long", path);
	fd = mkstemps(tmp, suffixlen);
	if (fd < 0)
		return error_set(err, ERR_IO, "cannot write '%s': %s", path, strerror(errno));
	fchmod(fd, 0644);
	close(fd);
	return 0;
}

int fs_commit(const char *tmp, const char *path, struct error *err)
{
	if (rename(tmp, path) != 0) {
		int e = errno;
		unlink(tmp);
		return error_set(err, ERR_IO, "cannot write '%s': %s", path, strerror(e));
	}
	return 0;
}

FILE *fs_open_atomic(const char *path, char *tmp, size_t tmpsize, struct error *err)
{
	FILE *f;

	if (fs_temp_sibling(path, tmp, tmpsize, err))
		return NULL;
	f = fopen(tmp, "wb");
	if (!f) {
		error_set(err, ERR_IO, "cannot write '%s': %s", path, strerror(errno));
		unlink(tmp);
	}
	return f;
}

int fs_commit_file(FILE *f, const char *tmp, const char *path, struct error *err)
{
	int bad = ferror(f);

	if (fclose(f) != 0 || bad) {
		unlink(tmp);
		return error_set(err, ERR_IO, "cannot write '%s': %s", path,
				 strerror(errno ? errno : EIO));
	}
	return fs_commit(tmp, path, err);
}

void fs_abandon(FILE *f, const char *tmp)
{
	if (f)
		fclose(f);
	if (tmp && *tmp)
		unlink(tmp);
}

static int exists(const char *p)
{
	struct stat st;
	return stat(p, &st) == 0;
}

/*
 * Candidate roots, in lookup order; each may hold presets/ and rules/.
 * build/lightable and build/asan/lightable sit one and two levels below
 * the repository; an installed binary sits in PREFIX/bin.
 */
static int data_roots(char roots[4][PATH_MAX + 32])
{
	char exe[PATH_MAX];
	const char *env = getenv("LIGHTABLE_DATA");
	ssize_t n;
	int count = 0;
	char *slash;

	if (env && *env)
		snprintf(roots[count++], PATH_MAX + 32, "%s", env);
	n = readlink("/proc/self/exe", exe, sizeof(exe) - 1);
	if (n > 0) {
		exe[n] = '\0';
		slash = strrchr(exe, '/');
		if (slash)
			*slash = '\0';
		snprintf(roots[count++], PATH_MAX + 32, "%s/..", exe);
		snprintf(roots[count++], PATH_MAX + 32, "%s/../..", exe);
		snprintf(roots[count++], PATH_MAX + 32, "%s/../share/lightable", exe);
	}
	return count;
}

static int lookup(const char *sub, const char *relative, char *out, size_t outsize,
		  struct error *err)
{
	char roots[4][PATH_MAX + 32];
	int i, n = data_roots(roots);

	for (i = 0; i < n; i++) {
		int len = snprintf(out, outsize, "%s/%s%s%s", roots[i], sub,
				   relative ? "/" : "", relative ? relative : "");
		if (len > 0 && (size_t)len < outsize && exists(out)) {
			char clean[PATH_MAX];
			/* reports show the path: '/usr/share/lightable/rules', not 'bin/../share/...' */
			if (realpath(out, clean) && strlen(clean) < outsize)
				memcpy(out, clean, strlen(clean) + 1);
			return 0;
		}
	}
	return error_set(err, ERR_NOTFOUND,
			 "cannot find the tool's '%s/%s' (set LIGHTABLE_DATA to the install's share/lightable)",
			 sub, relative ? relative : "");
}

int paths_data_file(const char *relative, char *out, size_t outsize, struct error *err)
{
	return lookup("presets", relative, out, outsize, err);
}

int paths_rules_dir(char *out, size_t outsize, struct error *err)
{
	return lookup("rules", NULL, out, outsize, err);
}
