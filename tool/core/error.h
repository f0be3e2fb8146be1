/*
 * error.h - the error value shared by the C core and the C++ adapters.
 *
 * Fallible functions return 0 on success and -1 on failure (or NULL for
 * constructors) and describe the failure in a caller-owned struct error,
 * passed last.  The error is untouched on success, so calls chain with ||;
 * once set, later error_set() calls do not overwrite it, so the root cause
 * survives.  Messages follow git's style: lowercase, no final period, the
 * subject quoted: "cannot open 'x.png': No such file or directory".
 *
 * Compiles as C11 and as C++17 (the adapters include it).
 */
#ifndef LT_ERROR_H
#define LT_ERROR_H

#include <stdarg.h>

#ifdef __cplusplus
#define LT_NOEXCEPT noexcept
extern "C" {
#else
#define LT_NOEXCEPT
#endif

enum err_code {
	ERR_OK = 0,
	ERR_NOMEM,	/* allocation failed */
	ERR_IO,		/* open, read, write or rename failed */
	ERR_FORMAT,	/* readable, but malformed or an unsupported layout */
	ERR_NOTFOUND,	/* a named item (colour space, material) is absent */
	ERR_INVALID,	/* bad argument or option value from the caller */
	ERR_LIMIT,	/* refused by a limit (--max-pixels, sizes) */
	ERR_INTERNAL	/* unexpected library failure or exception */
};

struct error {
	enum err_code code;
	char msg[1024];
};
#define ERROR_INIT { ERR_OK, "" }

/* Records the first error; always returns -1 so callers can 'return error_set(...)'. */
int error_set(struct error *err, enum err_code code, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));
int error_setv(struct error *err, enum err_code code, const char *fmt, va_list ap);
/* Clears an error so the value can be reused (e.g. per file in check). */
void error_clear(struct error *err);

#ifdef __cplusplus
}
#endif
#endif
