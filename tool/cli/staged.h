/*
 * staged.h - what a commit is about to record, for 'check --staged' and the
 * pre-commit hook.
 *
 * staged_collect() lists the regular files added or modified in the git
 * index (the index git commit will write, so $GIT_INDEX_FILE is honoured)
 * and writes each one's staged content, not the working-tree copy, to a
 * private temporary directory.  The content goes through the path's git
 * filters (git cat-file --filters), so a Git LFS pointer becomes the image
 * it points to.  Inside that directory each file keeps its repository path,
 * so its name and extension (format detection, rule patterns) and its
 * position relative to other staged files (an .asset naming ../maps/x.png)
 * are those of the real file.  Symlinks and submodules are skipped.
 *
 * Git runs through posix_spawnp with an argument vector, never a shell, so
 * no file name can inject a command.
 *
 * While checking, the process works inside that directory (staged_enter):
 * at the mirror of the current directory, so every repository path reads
 * its staged content under the name git status shows, and every message
 * names it so; nothing is rewritten afterwards.  Files the staged ones
 * need but that are not staged (a committed asset, its mesh and MTL, the
 * repository's rules) come from the index too, on demand (staged_fetch).
 */
#ifndef LT_STAGED_H
#define LT_STAGED_H

#include <pthread.h>
#include <stddef.h>
#include <sys/types.h>
#include "core/error.h"

struct staged_entry {
	char path[4096];	/* the file as git status shows it: relative to the current directory */
	char temp[4096];	/* its staged content, a file of the same name under staged_list.dir */
	char top[4096];		/* its path from the repository's top, as git names it */
	char oid[41];		/* git's blob id of the staged content (hex) */
	long long size_hint;	/* the work tree's copy's size in bytes, -1 unknown: a guess at the work */
	int written;		/* the content is in temp (else temp is an empty placeholder) */
	dev_t dev;		/* temp's file, to find the entry by any spelling of its path */
	ino_t ino;
	pthread_mutex_t lock;	/* one writer at a time (staged_entry_write) */
};

struct staged_list {
	int n;			/* the added or modified files */
	struct staged_entry *entries;
	char dir[4096];		/* the private temporary directory, "" when none */
	char prefix[4096];	/* the current directory relative to the top ("" or "a/b/") */
	char cwd[4096];		/* the current directory, absolute, for git -C */
	char git_dir[4096];	/* the repository's common git directory, absolute (.git) */
	int entered;		/* inside the mirror (staged_enter) */
	int locks;		/* the entries' locks are initialised */
	int saved_cwd;		/* the way back while entered */
};

/*
 * Fills list (zeroed first).  Fails with ERR_INVALID outside a git work
 * tree, ERR_NOTFOUND when git is not installed, ERR_IO when a blob cannot
 * be read or written; a failure leaves nothing on disk.
 */
int staged_collect(struct staged_list *list, struct error *err);
/*
 * The same, keeping only the files for which want(path, ctx) (path as in
 * staged_entry.path) is not STAGED_SKIP, so unrelated files are never
 * written out.  STAGED_DEFER lists a file with an empty placeholder under
 * its name, its content written only by staged_entry_write(): a check can
 * then read each blob as it goes (and a cached result needs none).
 */
enum { STAGED_SKIP = 0, STAGED_WRITE = 1, STAGED_DEFER = 2 };
int staged_collect_matching(struct staged_list *list,
			    int (*want)(const char *path, void *ctx), void *ctx,
			    struct error *err);
/*
 * Writes entry i's content when it is not written yet; safe from many
 * threads at once (each entry has its own lock, git runs per blob).
 */
int staged_entry_write(struct staged_list *list, int i, struct error *err);
/* The entry whose file 'path' is (any spelling: compared by inode), or -1. */
int staged_find(const struct staged_list *list, const char *path);
/* staged_entry_write() of the entry 'path' is, if it is one; 0 for any other path. */
int staged_ready(struct staged_list *list, const char *path, struct error *err);
/*
 * Works inside the mirror: the current directory becomes its copy of the
 * current directory, so entries[i].path opens the staged content.
 * staged_leave() returns; staged_list_release() leaves too.
 */
int staged_enter(struct staged_list *list, struct error *err);
void staged_leave(struct staged_list *list);
/*
 * Inside the mirror: makes 'path' (relative to the current directory, as
 * a staged file's path is) readable, writing its index content when it is
 * not there yet; for a mesh (is_mesh) also the MTL files its mtllib lines
 * name.  A path outside the repository is read from the file system as it
 * is.  0, or -1 with err holding the reason only ("not in the git index").
 * The shape of struct input_source's fetch (io/inputs.h); ctx is the list.
 */
int staged_fetch(void *list, const char *path, int is_mesh, struct error *err);
/*
 * The index's files (staged or committed) that match a git pathspec
 * (":(top,icase)*.asset"), as paths relative to the current directory, in
 * git's order; *paths is malloc'd, each string too (staged_paths_free).
 */
int staged_index_files(const struct staged_list *list, const char *pathspec, char ***paths, int *n,
		       struct error *err);
void staged_paths_free(char **paths, int n);
/* Removes the temporary files and directory and frees the list; NULL-safe. */
void staged_list_release(struct staged_list *list);

/*
 * Runs git with argv (argv[0] is "git", NULL-terminated) and returns its
 * standard output in *out (malloc'd, NUL-terminated, *outlen bytes before
 * the NUL).  A non-zero exit is an error carrying git's own first line of
 * complaint.  'what' names the job in messages ("cannot list staged files").
 */
int git_capture(const char *const *argv, const char *what, char **out, size_t *outlen,
		struct error *err);

#endif
