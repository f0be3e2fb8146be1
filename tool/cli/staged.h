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
 */
#ifndef LT_STAGED_H
#define LT_STAGED_H

#include <stddef.h>
#include "core/error.h"

struct staged_entry {
	char path[4096];	/* the file as git status shows it: relative to the current directory */
	char temp[4096];	/* its staged content, a file of the same name under staged_list.dir */
};

struct staged_list {
	int n;
	struct staged_entry *entries;
	char dir[4096];		/* the private temporary directory, "" when none */
};

/*
 * Fills list (zeroed first).  Fails with ERR_INVALID outside a git work
 * tree, ERR_NOTFOUND when git is not installed, ERR_IO when a blob cannot
 * be read or written; a failure leaves nothing on disk.
 */
int staged_collect(struct staged_list *list, struct error *err);
/* The same, keeping only the files for which want(path, ctx) is non-zero
 * (path as in staged_entry.path), so unrelated files are never written out. */
int staged_collect_matching(struct staged_list *list,
			    int (*want)(const char *path, void *ctx), void *ctx,
			    struct error *err);
/*
 * Rewrites, in place, every staged file's temporary path in 'text' (an error
 * message from a reader that was handed entry.temp) as its entry.path, so
 * the artist reads "cannot read 'textures/x.png'", not the temp directory.
 * Truncates at 'size' bytes.
 */
void staged_rewrite_paths(const struct staged_list *list, char *text, size_t size);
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
