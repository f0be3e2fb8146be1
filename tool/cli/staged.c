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
#include <limits.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include "cli/staged.h"
#include "core/fsutil.h"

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

/*
 * Writes the staged content of top-level-relative 'top' to e->temp, or,
 * with placeholder set, only creates e->temp empty; over_placeholder
 * writes into the placeholder made before (same file, same inode).
 */
static int write_blob_as(const struct staged_list *list, const char *top, struct staged_entry *e,
			 int placeholder, int over_placeholder, struct error *err)
{
	char spec[4096 + 4], what[4200];
	const char *argv[] = { "git", "-C", list->cwd, "cat-file", "--filters", spec, NULL };
	struct stat st;
	int fd, rc;

	if (snprintf(e->temp, sizeof(e->temp), "%s/%s", list->dir, top) >= (int)sizeof(e->temp) ||
	    snprintf(spec, sizeof(spec), ":0:%s", top) >= (int)sizeof(spec))
		return error_set(err, ERR_LIMIT, "staged path '%s' is too long", top);
	if (!over_placeholder && make_parents(list->dir, e->temp, err))
		return -1;
	fd = open(e->temp, over_placeholder ? O_WRONLY | O_TRUNC | O_CLOEXEC :
			   O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
	if (fd >= 0 && placeholder) {
		if (fstat(fd, &st) == 0) {
			e->dev = st.st_dev;
			e->ino = st.st_ino;
		}
		close(fd);
		return 0;
	}
	if (fd < 0)
		return error_set(err, ERR_IO, "cannot write the staged copy of '%s': %s", e->path, strerror(errno));
	snprintf(what, sizeof(what), "cannot read the staged '%s'", e->path);
	rc = git_spawn(argv, what, fd, NULL, NULL, err);
	if (close(fd) != 0 && rc == 0)
		rc = error_set(err, ERR_IO, "cannot write the staged copy of '%s': %s", e->path, strerror(errno));
	if (rc && !over_placeholder)
		unlink(e->temp);
	return rc;
}

static int write_blob(const struct staged_list *list, const char *top, struct staged_entry *e,
		      struct error *err)
{
	return write_blob_as(list, top, e, 0, 0, err);
}

int staged_entry_write(struct staged_list *list, int i, struct error *err)
{
	struct staged_entry *e = &list->entries[i];
	int rc = 0;

	pthread_mutex_lock(&e->lock);
	if (!e->written) {
		rc = write_blob_as(list, e->top, e, 0, 1, err);
		e->written = rc == 0;
	}
	pthread_mutex_unlock(&e->lock);
	return rc;
}

int staged_find(const struct staged_list *list, const char *path)
{
	struct stat st;
	int i;

	if (stat(path, &st) != 0)
		return -1;
	for (i = 0; i < list->n; i++)
		if (list->entries[i].ino == st.st_ino && list->entries[i].dev == st.st_dev)
			return i;
	return -1;
}

int staged_ready(struct staged_list *list, const char *path, struct error *err)
{
	int i = path && *path ? staged_find(list, path) : -1;

	return i < 0 ? 0 : staged_entry_write(list, i, err);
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
		int regular, how = STAGED_WRITE;
		struct staged_entry *e;
		struct stat st;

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
		if (want && (how = want(path, ctx)) == STAGED_SKIP)
			continue;
		if (add_entry(list, &cap, err))
			return -1;
		e = &list->entries[list->n - 1];
		snprintf(e->path, sizeof(e->path), "%s", path);
		snprintf(e->top, sizeof(e->top), "%s", top);
		/* ":100644 100644 <old> <new> M": the new blob id is the 4th field */
		if (strlen(meta) >= 15 + 41 + 41 && meta[15 + 41 + 40] == ' ')
			snprintf(e->oid, sizeof(e->oid), "%.40s", meta + 15 + 41);
		e->size_hint = stat(path, &st) == 0 ? (long long)st.st_size : -1;
		if (write_blob_as(list, top, e, how == STAGED_DEFER, 0, err))
			return -1;
		e->written = how != STAGED_DEFER;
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
	const char *prefix_argv[] = { "git", "rev-parse", "--show-prefix", "--git-common-dir", NULL };
	const char *what = "cannot list staged files";
	const char *tmpdir = getenv("TMPDIR");
	char *prefix = NULL, *raw = NULL, *nl;
	size_t len;
	int rc = -1;

	memset(list, 0, sizeof(*list));
	if (!getcwd(list->cwd, sizeof(list->cwd)))
		return error_set(err, ERR_IO, "cannot tell the current directory: %s", strerror(errno));
	if (git_capture(prefix_argv, what, &prefix, &len, err))
		return -1;
	nl = strchr(prefix, '\n');
	if (nl) {
		char *gd = nl + 1, *gend = strchr(gd, '\n');

		*nl = '\0';
		if (gend)
			*gend = '\0';
		/* relative to the current directory unless absolute */
		if (gd[0] == '/')
			snprintf(list->git_dir, sizeof(list->git_dir), "%s", gd);
		else if (gd[0] && snprintf(list->git_dir, sizeof(list->git_dir), "%s/%s", list->cwd, gd) >=
				  (int)sizeof(list->git_dir))
			list->git_dir[0] = '\0';	/* no cache rather than a wrong folder */
	}
	snprintf(list->prefix, sizeof(list->prefix), "%s", prefix);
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
	if (list->dir[0] != '/') {	/* a relative TMPDIR: the checks run from inside the mirror */
		char abs[PATH_MAX];

		if (realpath(list->dir, abs) && strlen(abs) < sizeof(list->dir))
			snprintf(list->dir, sizeof(list->dir), "%s", abs);
	}
	rc = collect_from_raw(list, raw, len, prefix, want, ctx, err);
	if (!rc) {
		int i;

		for (i = 0; i < list->n; i++)	/* the array is final: no lock moves after this */
			pthread_mutex_init(&list->entries[i].lock, NULL);
		list->locks = 1;
	}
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
	int i;

	if (!list)
		return;
	staged_leave(list);
	if (list->dir[0])
		nftw(list->dir, remove_one, 16, FTW_DEPTH | FTW_PHYS);
	for (i = 0; list->locks && i < list->n; i++)
		pthread_mutex_destroy(&list->entries[i].lock);
	free(list->entries);
	memset(list, 0, sizeof(*list));
}

/* mkdir -p of the mirror's copy of the current directory, and chdir there. */
int staged_enter(struct staged_list *list, struct error *err)
{
	char here[4096 + 4100];

	if (list->entered)
		return 0;
	if (snprintf(here, sizeof(here), "%s/%s.", list->dir, list->prefix) >= (int)sizeof(here))
		return error_set(err, ERR_LIMIT, "the current directory's path is too long");
	if (make_parents(list->dir, here, err))
		return -1;
	list->saved_cwd = open(".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
	if (list->saved_cwd < 0)
		return error_set(err, ERR_IO, "cannot open the current directory: %s", strerror(errno));
	if (chdir(here) != 0) {
		error_set(err, ERR_IO, "cannot enter the staged files' directory: %s", strerror(errno));
		close(list->saved_cwd);
		return -1;
	}
	list->entered = 1;
	return 0;
}

void staged_leave(struct staged_list *list)
{
	if (!list || !list->entered)
		return;
	if (fchdir(list->saved_cwd) != 0)
		perror("lightable: cannot return to the current directory");
	close(list->saved_cwd);
	list->entered = 0;
}

/* The top-level-relative path of a path relative to the current directory; -1 outside the repository. */
static int top_relative(const struct staged_list *list, const char *path, char *out, size_t size)
{
	char joined[8300];

	if (snprintf(joined, sizeof(joined), "%s%s", list->prefix, path) >= (int)sizeof(joined) ||
	    path_normalize(joined, out, size))
		return -1;
	return strcmp(out, "..") && strncmp(out, "../", 3) && strcmp(out, ".") ? 0 : -1;
}

/*
 * "chars/../textures/x.png" opens only if the mirror has a 'chars' folder:
 * creates the folders a relative path walks through, as long as they stay
 * inside the repository's mirror.
 */
static void make_literal_parents(const struct staged_list *list, const char *path)
{
	char walk[4096];
	const char *p;
	int depth = 0;

	for (p = list->prefix; *p; p++)
		depth += *p == '/';
	snprintf(walk, sizeof(walk), "%s", path);
	for (p = walk; (p = strchr(p, '/')) != NULL; p++) {
		size_t at = (size_t)(p - walk);
		const char *seg = memrchr(walk, '/', at) ? (const char *)memrchr(walk, '/', at) + 1 : walk;

		if ((size_t)(p - seg) == 2 && !strncmp(seg, "..", 2)) {
			if (--depth < 0)
				return;
			continue;
		}
		if (!((size_t)(p - seg) == 1 && seg[0] == '.'))
			depth++;
		walk[at] = '\0';
		if (mkdir(walk, 0700) != 0 && errno != EEXIST)
			return;
		walk[at] = '/';
	}
}

/* The mtllib files an OBJ names (the first words of its "mtllib" lines), fetched beside it. */
static void fetch_mtllibs(struct staged_list *list, const char *obj)
{
	FILE *f = fopen(obj, "rb");
	char line[4096];
	const char *slash = strrchr(obj, '/');
	int dirlen = slash ? (int)(slash - obj + 1) : 0;

	if (!f)
		return;
	while (fgets(line, sizeof(line), f)) {
		char *p = line, *name, mtl[8300];
		struct error ignored = ERROR_INIT;

		while (*p == ' ' || *p == '\t')
			p++;
		if (strncmp(p, "mtllib", 6) || (p[6] != ' ' && p[6] != '\t'))
			continue;
		name = p + 6;
		while (*name == ' ' || *name == '\t')
			name++;
		name[strcspn(name, "\r\n")] = '\0';
		if (!*name)
			continue;
		snprintf(mtl, sizeof(mtl), "%.*s%s", dirlen, obj, name);
		/* a missing MTL is the mesh reader's to report */
		staged_fetch(list, mtl, 0, &ignored);
	}
	fclose(f);
}

int staged_fetch(void *ctx, const char *path, int is_mesh, struct error *err)
{
	struct staged_list *list = ctx;
	struct staged_entry e;
	struct stat st;
	char top[4096];
	size_t dlen = strlen(list->dir);

	if (path[0] == '/' && strncmp(path, list->dir, dlen)) {	/* outside the repository */
		if (stat(path, &st) != 0)
			return error_set(err, ERR_IO, "%s", strerror(errno));
		return 0;
	}
	if (stat(path, &st) == 0)
		return 0;
	if (path[0] == '/' ? path_normalize(path + dlen + 1, top, sizeof(top)) : top_relative(list, path, top, sizeof(top)))
		return error_set(err, ERR_IO, "%s (outside the repository)", strerror(ENOENT));
	memset(&e, 0, sizeof(e));
	snprintf(e.path, sizeof(e.path), "%s", path);
	{
		struct error why = ERROR_INIT;

		if (write_blob(list, top, &e, &why))
			return error_set(err, ERR_IO, "%s (not in the git index)", strerror(ENOENT));
	}
	if (path[0] != '/' && stat(path, &st) != 0)
		make_literal_parents(list, path);
	if (is_mesh)
		fetch_mtllibs(list, e.temp);
	return 0;
}

int staged_index_files(const struct staged_list *list, const char *pathspec, char ***paths, int *n,
		       struct error *err)
{
	const char *argv[] = { "git", "-C", list->cwd, "ls-files", "-z", "--cached", "--full-name",
			       "--", pathspec, NULL };
	char *raw = NULL, *p;
	size_t len;
	int cap = 0;

	*paths = NULL;
	*n = 0;
	if (git_capture(argv, "cannot list the index", &raw, &len, err))
		return -1;
	for (p = raw; p < raw + len; p += strlen(p) + 1) {
		char rel[4096];

		if (!*p)
			continue;
		if (relative_to_cwd(p, list->prefix, rel, sizeof(rel)))
			continue;
		if (*n == cap) {
			char **grown = realloc(*paths, (size_t)(cap ? 2 * cap : 16) * sizeof(*grown));

			if (!grown)
				goto nomem;
			*paths = grown;
			cap = cap ? 2 * cap : 16;
		}
		if (!((*paths)[*n] = strdup(rel)))
			goto nomem;
		(*n)++;
	}
	free(raw);
	return 0;
nomem:
	free(raw);
	staged_paths_free(*paths, *n);
	*paths = NULL;
	*n = 0;
	return error_set(err, ERR_NOMEM, "out of memory listing the index");
}

void staged_paths_free(char **paths, int n)
{
	int i;

	for (i = 0; i < n; i++)
		free(paths[i]);
	free(paths);
}
