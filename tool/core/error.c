/* error.c - first-error-wins error recording; never allocates. */
#include <stdio.h>
#include "error.h"

int error_setv(struct error *err, enum err_code code, const char *fmt, va_list ap)
{
	if (!err || err->code != ERR_OK)
		return -1;	/* keep the root cause */
	err->code = code;
	vsnprintf(err->msg, sizeof(err->msg), fmt, ap);
	return -1;
}

int error_set(struct error *err, enum err_code code, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	error_setv(err, code, fmt, ap);
	va_end(ap);
	return -1;
}

void error_clear(struct error *err)
{
	err->code = ERR_OK;
	err->msg[0] = '\0';
}
