// shim.hh - C++-only helpers for the three adapter files; never included from C.
#ifndef LT_SHIM_HH
#define LT_SHIM_HH

#include <exception>
#include <new>
#include "../core/error.h"

// Runs 'body' (returning 0 / -1) so that no exception escapes into C.
template <class F>
int shim_guard(struct error *err, const char *what, F &&body) noexcept
{
	try {
		return body();
	} catch (const std::bad_alloc &) {
		return error_set(err, ERR_NOMEM, "%s: out of memory", what);
	} catch (const std::exception &e) {
		return error_set(err, ERR_INTERNAL, "%s: %s", what, e.what());
	} catch (...) {
		return error_set(err, ERR_INTERNAL, "%s: unknown C++ exception", what);
	}
}
#endif
