/*
 * staged.c - the staged files of a git repository, written out for checking.
 *
 * Invariant: git runs with an argument vector (posix_spawnp), never through
 * a shell; every path comes from git's NUL-separated (-z) output and goes
 * back to git behind ":0:", so no name is read as an option or a revision.
 * Everything written lives under one mkdtemp() directory, which
 * staged_list_release() (and any failure) removes whole.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include "cli/staged.h"

extern char **environ;

/* git's first line of complaint, without its "fatal: " or "error: " label. */
static void first_line(FILE *f, char *line, size_t size)
{
	char *nl;

	line[0] = '\0';
	rewind(f);
	if (!fgets(line, (int)size, f))
		return;
	nl = strchr(line, '\n');
	if (nl)
		*nl = '\0';
	if (!strncmp(line, "fatal: ", 7))
		memmove(line, line + 7, strlen(line + 7) + 1);
	else if (!strncmp(line, "error: ", 7))
		memmove(line, line + 7, strlen(line + 7) + 1);
}

static int read_all(int fd, char **out, size_t *outlen, struct error *err)
{
	size_t len = 0, cap = 4096;
	char *buf = malloc(cap);

	if (!buf)
		return error_set(err, ERR_NOMEM, "out of memory reading git's output");
	for (;;) {
		ssize_t n;

		if (cap - len < 2) {
			char *grown = realloc(buf, cap * 2);
			if (!grown) {
				free(buf);
				return error_set(err, ERR_NOMEM, "out of memory reading git's output");
			}
			buf = grown;
			cap *= 2;
		}
		n = read(fd, buf + len, cap - len - 1);
		if (n < 0 && errno == EINTR)
			continue;
		if (n < 0) {
			free(buf);
			return error_set(err, ERR_IO, "cannot read git's output: %s", strerror(errno));
		}
		if (n == 0)
			break;
		len += (size_t)n;
	}
	buf[len] = '\0';
	*out = buf;
	*outlen = len;
	return 0;
}

/*
 * Runs git; its stdout goes to out_fd when out_fd >= 0, else into *out.
 * stdin is /dev/null; stderr is kept for the error message.
 */
static int git_spawn(const char *const *argv, const char *what, int out_fd,
		     char **out, size_t *outlen, struct error *err)
{
	posix_spawn_file_actions_t actions;
	int pipefd[2] = { -1, -1 };
	FILE *errf = tmpfile();
	char line[900];
	int rc = -1, status, spawn_err;
	pid_t pid;

	if (!errf)
		return error_set(err, ERR_IO, "%s: cannot create a temporary file: %s",
				 what, strerror(errno));
	fcntl(fileno(errf), F_SETFD, FD_CLOEXEC);
	if (out_fd < 0 && pipe2(pipefd, O_CLOEXEC) != 0) {
		error_set(err, ERR_IO, "%s: cannot create a pipe: %s", what, strerror(errno));
		fclose(errf);
		return -1;
	}
	posix_spawn_file_actions_init(&actions);
	posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
	posix_spawn_file_actions_adddup2(&actions, out_fd >= 0 ? out_fd : pipefd[1], 1);
	posix_spawn_file_actions_adddup2(&actions, fileno(errf), 2);
	spawn_err = posix_spawnp(&pid, "git", &actions, NULL, (char *const *)argv, environ);
	posix_spawn_file_actions_destroy(&actions);
	if (pipefd[1] >= 0)
		close(pipefd[1]);
	if (spawn_err) {
		if (spawn_err == ENOENT)
			error_set(err, ERR_NOTFOUND, "%s: cannot run 'git': %s (is git installed and on PATH?)",
				  what, strerror(spawn_err));
		else
			error_set(err, ERR_INTERNAL, "%s: cannot run 'git': %s", what, strerror(spawn_err));
		goto cleanup;
	}
	if (out_fd < 0 && read_all(pipefd[0], out, outlen, err)) {
		while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
			;
		goto cleanup;
	}
	while (waitpid(pid, &status, 0) < 0) {
		if (errno != EINTR) {
			error_set(err, ERR_INTERNAL, "%s: cannot wait for git: %s", what, strerror(errno));
			goto free_out;
		}
	}
	if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
		first_line(errf, line, sizeof(line));
		if (!line[0])
			snprintf(line, sizeof(line), "'%s %s' failed (status %d)", argv[0], argv[1],
				 WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status));
		error_set(err, strstr(line, "not a git repository") ? ERR_INVALID : ERR_IO,
			  "%s: %s", what, line);
		goto free_out;
	}
	rc = 0;
	goto cleanup;
free_out:
	if (out_fd < 0) {
		free(*out);
		*out = NULL;
	}
cleanup:
	if (pipefd[0] >= 0)
		close(pipefd[0]);
	fclose(errf);
	return rc;
}

int git_capture(const char *const *argv, const char *what, char **out, size_t *outlen,
		struct error *err)
{
	*out = NULL;
	*outlen = 0;
	return git_spawn(argv, what, -1, out, outlen, err);
}

/*
 * The path of top-level-relative 'top' seen from the directory whose
 * top-level-relative prefix is 'prefix' ("" or "a/b/"), as git status
 * prints it: "a/b/x.png" from "a/" is "b/x.png", from "c/" "../a/b/x.png".
 */
static int relative_to_cwd(const char *top, const char *prefix, char *out, size_t size)
{
	size_t i, common = 0, used = 0;
	int up = 0, n;

	for (i = 0; prefix[i] && prefix[i] == top[i]; i++)
		if (prefix[i] == '/')
			common = i + 1;
	for (i = common; prefix[i]; i++)
		up += prefix[i] == '/';
	out[0] = '\0';
	while (up-- > 0) {
		if (used + 3 >= size)
			return -1;
		memcpy(out + used, "../", 4);
		used += 3;
	}
	n = snprintf(out + used, size - used, "%s", top + common);
	return n < 0 || (size_t)n >= size - used ? -1 : 0;
}

/* mkdir -p for the directories of 'file' below the existing 'root'. */
static int make_parents(const char *root, char *file, struct error *err)
{
	char *s;

	for (s = file + strlen(root) + 1; (s = strchr(s, '/')) != NULL; s++) {
		*s = '\0';
		if (mkdir(file, 0700) != 0 && errno != EEXIST) {
			error_set(err, ERR_IO, "cannot create '%s': %s", file, strerror(errno));
			*s = '/';
			return -1;
		}
		*s = '/';
	}
	return 0;
}

/* Writes the staged content of top-level-relative 'top' to e->temp. */
static int write_blob(const struct staged_list *list, const char *top, struct staged_entry *e,
		      struct error *err)
{
	char spec[4096 + 4], what[4200];
	const char *argv[] = { "git", "cat-file", "--filters", spec, NULL };
	int fd, rc;

	if (snprintf(e->temp, sizeof(e->temp), "%s/%s", list->dir, top) >= (int)sizeof(e->temp) ||
	    snprintf(spec, sizeof(spec), ":0:%s", top) >= (int)sizeof(spec))
		return error_set(err, ERR_LIMIT, "staged path '%s' is too long", top);
	if (make_parents(list->dir, e->temp, err))
		return -1;
	fd = open(e->temp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
	if (fd < 0)
		return error_set(err, ERR_IO, "cannot write '%s': %s", e->temp, strerror(errno));
	snprintf(what, sizeof(what), "cannot read the staged '%s'", e->path);
	rc = git_spawn(argv, what, fd, NULL, NULL, err);
	if (close(fd) != 0 && rc == 0)
		rc = error_set(err, ERR_IO, "cannot write '%s': %s", e->temp, strerror(errno));
	return rc;
}

static int add_entry(struct staged_list *list, int *cap, struct error *err)
{
	if (list->n == *cap) {
		int ncap = *cap ? *cap * 2 : 16;
		struct staged_entry *grown = realloc(list->entries, (size_t)ncap * sizeof(*grown));

		if (!grown)
			return error_set(err, ERR_NOMEM, "out of memory listing staged files");
		list->entries = grown;
		*cap = ncap;
	}
	memset(&list->entries[list->n], 0, sizeof(list->entries[0]));
	list->n++;
	return 0;
}

/*
 * git diff --raw -z records: ":OLDMODE NEWMODE OLDSHA NEWSHA STATUS\0PATH\0".
 * Only regular files (mode 100644 or 100755) have content to check.
 */
static int collect_from_raw(struct staged_list *list, char *raw, size_t rawlen, const char *prefix,
			    int (*want)(const char *path, void *ctx), void *ctx, struct error *err)
{
	char *p = raw, *end = raw + rawlen;
	int cap = 0;

	while (p < end && *p == ':') {
		char *meta = p, *top;
		char path[4096];
		int regular;

		p += strlen(p) + 1;
		if (p >= end)
			return error_set(err, ERR_INTERNAL, "unexpected output from 'git diff --raw'");
		top = p;
		p += strlen(p) + 1;
		regular = strlen(meta) >= 15 &&
			  (!strncmp(meta + 8, "100644 ", 7) || !strncmp(meta + 8, "100755 ", 7));
		if (!regular)
			continue;
		if (relative_to_cwd(top, prefix, path, sizeof(path)))
			return error_set(err, ERR_LIMIT, "staged path '%s' is too long", top);
		if (want && !want(path, ctx))
			continue;
		if (add_entry(list, &cap, err))
			return -1;
		snprintf(list->entries[list->n - 1].path, sizeof(list->entries[0].path), "%s", path);
		if (write_blob(list, top, &list->entries[list->n - 1], err))
			return -1;
	}
	return 0;
}

int staged_collect_matching(struct staged_list *list,
			    int (*want)(const char *path, void *ctx), void *ctx,
			    struct error *err)
{
	/* --no-renames: a renamed and edited map is "added" and gets checked;
	 * --no-relative: paths from the top even under diff.relative = true */
	const char *diff_argv[] = { "git", "diff", "--cached", "--raw", "-z", "--no-abbrev",
				    "--no-renames", "--no-relative", "--diff-filter=AM", NULL };
	const char *prefix_argv[] = { "git", "rev-parse", "--show-prefix", NULL };
	const char *what = "cannot list staged files";
	const char *tmpdir = getenv("TMPDIR");
	char *prefix = NULL, *raw = NULL, *nl;
	size_t len;
	int rc = -1;

	memset(list, 0, sizeof(*list));
	if (git_capture(prefix_argv, what, &prefix, &len, err))
		return -1;
	nl = strchr(prefix, '\n');
	if (nl)
		*nl = '\0';
	if (git_capture(diff_argv, what, &raw, &len, err))
		goto cleanup;
	if (!tmpdir || !*tmpdir)
		tmpdir = "/tmp";
	if (snprintf(list->dir, sizeof(list->dir), "%s/lightable-staged-XXXXXX", tmpdir) >= (int)sizeof(list->dir)) {
		list->dir[0] = '\0';
		error_set(err, ERR_INVALID, "TMPDIR '%s' is too long", tmpdir);
		goto cleanup;
	}
	if (!mkdtemp(list->dir)) {
		error_set(err, ERR_IO, "cannot create a temporary directory in '%s': %s",
			  tmpdir, strerror(errno));
		list->dir[0] = '\0';
		goto cleanup;
	}
	rc = collect_from_raw(list, raw, len, prefix, want, ctx, err);
cleanup:
	free(prefix);
	free(raw);
	if (rc)
		staged_list_release(list);
	return rc;
}

int staged_collect(struct staged_list *list, struct error *err)
{
	return staged_collect_matching(list, NULL, NULL, err);
}

static int continues_name(char c)
{
	return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
	       c == '.' || c == '_' || c == '-' || c == '/';
}

/* Replaces each whole-name occurrence of 'from' in text by 'to'. */
static void rewrite_one(char *text, size_t size, const char *from, const char *to)
{
	size_t flen = strlen(from), tlen = strlen(to);
	char *p = text;

	if (!flen)
		return;
	while ((p = strstr(p, from)) != NULL) {
		size_t len = strlen(text), at = (size_t)(p - text), tail = len - at - flen;

		if (continues_name(p[flen])) {	/* a longer name that starts the same */
			p += flen;
			continue;
		}
		if (at + tlen >= size) {	/* no room even for the replacement */
			text[at] = '\0';
			return;
		}
		if (at + tlen + tail >= size)
			tail = size - 1 - at - tlen;
		memmove(p + tlen, p + flen, tail);
		memcpy(p, to, tlen);
		text[at + tlen + tail] = '\0';
		p += tlen;
	}
}

void staged_rewrite_paths(const struct staged_list *list, char *text, size_t size)
{
	int i;

	if (!list || !text || !size)
		return;
	for (i = 0; i < list->n; i++)
		rewrite_one(text, size, list->entries[i].temp, list->entries[i].path);
}

static int remove_one(const char *path, const struct stat *st, int type, struct FTW *ftw)
{
	(void)st;
	(void)type;
	(void)ftw;
	remove(path);
	return 0;
}

void staged_list_release(struct staged_list *list)
{
	if (!list)
		return;
	if (list->dir[0])
		nftw(list->dir, remove_one, 16, FTW_DEPTH | FTW_PHYS);
	free(list->entries);
	memset(list, 0, sizeof(*list));
}
