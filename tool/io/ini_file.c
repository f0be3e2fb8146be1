/*
 * ini_file.c - inih with line numbers.
 *
 * inih r55 as Debian builds it passes the handler no line number, so the
 * file is fed through ini_parse_stream() with a reader that counts lines:
 * when the handler runs, the last line read is the one it is called for
 * (continuation lines included).  The reader also parses section headers,
 * which inih never reports alone, so an empty section is still seen.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "io/ini_file.h"

struct parse_ctx {
	const char *path;
	const struct ini_callbacks *cb;
	void *user;
	FILE *f;
	int line;
	char *buf;
	size_t bufsize;
	struct error *err;
};

static char *line_reader(char *str, int num, void *stream)
{
	struct parse_ctx *c = stream;
	ssize_t n = getline(&c->buf, &c->bufsize, c->f);
	const char *s, *close;

	if (n < 0 || c->err->code)
		return NULL;
	c->line++;
	/*
	 * A line whose text and newline reach num - 1 bytes (what an fgets
	 * into inih's num-byte buffer could cut) is refused, so num - 3
	 * characters of text pass: 197 with inih's 200 (docs/rules.md).  The
	 * message states that limit, not one past it.
	 */
	if (n >= num - 1) {
		error_set(c->err, ERR_FORMAT,
			  "%s:%d: line longer than %d characters (continue a long value on indented lines)",
			  c->path, c->line, num - 3);
		return NULL;
	}
	memcpy(str, c->buf, (size_t)n + 1);
	for (s = str; *s == ' ' || *s == '\t'; s++)
		;
	if (*s == '[' && !(close = strchr(s, ']'))) {
		error_set(c->err, ERR_FORMAT, "%s:%d: syntax error: section header without ']'",
			  c->path, c->line);
		return NULL;
	}
	if (*s == '[' && c->cb->section) {
		char inner[256];
		const char *a = s + 1, *b = close;

		while (a < b && (*a == ' ' || *a == '\t'))
			a++;
		while (b > a && (b[-1] == ' ' || b[-1] == '\t'))
			b--;
		snprintf(inner, sizeof(inner), "%.*s", (int)(b - a), a);
		if (c->cb->section(c->user, inner, c->line, c->err))
			return NULL;
	}
	return str;
}

static int handler(void *user, const char *section, const char *name, const char *value)
{
	struct parse_ctx *c = user;

	if (c->err->code)
		return 0;
	return c->cb->key(c->user, section, name, value, c->line, c->err) == 0;
}

int ini_file_parse(const char *path, const struct ini_callbacks *cb, void *user,
		   struct error *err)
{
	struct parse_ctx c;
	int rc;

	memset(&c, 0, sizeof(c));
	c.path = path;
	c.cb = cb;
	c.user = user;
	c.err = err;
	c.f = fopen(path, "r");
	if (!c.f)
		return error_set(err, ERR_IO, "cannot open '%s': %s", path, strerror(errno));
	rc = ini_parse_stream(line_reader, &c, handler, &c);
	if (!err->code && ferror(c.f))
		error_set(err, ERR_IO, "cannot read '%s': %s", path, strerror(errno));
	fclose(c.f);
	free(c.buf);
	if (!err->code && rc > 0)
		error_set(err, ERR_FORMAT, "%s:%d: syntax error (expected [section] or key = value)",
			  path, rc);
	else if (!err->code && rc < 0)
		error_set(err, ERR_NOMEM, "%s: out of memory", path);
	return err->code ? -1 : 0;
}

int ini_parse_numbers(const char *s, double *v, int n)
{
	char *end;
	int i;

	for (i = 0; i < n; i++) {
		errno = 0;
		v[i] = strtod(s, &end);
		if (end == s || errno || !isfinite(v[i]))
			return -1;
		s = end;
	}
	while (*s == ' ' || *s == '\t')
		s++;
	return *s ? -1 : 0;
}
