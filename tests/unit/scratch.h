/*
 * scratch.h - a private temporary folder for a unit test's input files:
 * scratch_open() makes it, scratch_file() and scratch_bytes() write a file
 * in it and return its path, scratch_close() removes it and everything in it.
 */
#ifndef LT_TEST_SCRATCH_H
#define LT_TEST_SCRATCH_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char scratch[256];

static inline void scratch_open(const char *name)
{
	snprintf(scratch, sizeof(scratch), "/tmp/%s.XXXXXX", name);
	if (!mkdtemp(scratch))
		perror("mkdtemp");
}

/* Writes n bytes to scratch/name; the path stays valid until the next call. */
static inline const char *scratch_bytes(const char *name, const void *buf, size_t n)
{
	static char path[512];
	FILE *f;

	snprintf(path, sizeof(path), "%s/%s", scratch, name);
	f = fopen(path, "wb");
	if (!f)
		return NULL;
	fwrite(buf, 1, n, f);
	fclose(f);
	return path;
}

/* Writes text to scratch/name (scratch_bytes without its terminator). */
static inline const char *scratch_file(const char *name, const char *text)
{
	return scratch_bytes(name, text, strlen(text));
}

static inline void scratch_close(void)
{
	char cmd[400];

	snprintf(cmd, sizeof(cmd), "rm -rf '%s'", scratch);
	if (system(cmd) != 0)
		fprintf(stderr, "cannot remove %s\n", scratch);
}

#endif
