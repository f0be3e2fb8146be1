/*
 * grow.h - a growable array's one growth rule, for the readers and builders
 * that append without knowing the final count (io/obj.c, io/mesh_build.c,
 * samples/make_samples.c).
 *
 * array_grow(&p, &cap, need, size) makes *p hold at least need elements of
 * size bytes: capacity doubles from 1024, so n appends cost O(n) copies.
 * Returns -1, leaving *p and *cap as they were, when the memory is not
 * there or the byte count would overflow size_t.
 */
#ifndef LT_GROW_H
#define LT_GROW_H

#include <stdint.h>
#include <stdlib.h>

static inline int array_grow(void **p, size_t *cap, size_t need, size_t size)
{
	size_t n = *cap ? *cap : 1024;
	void *q;

	if (need <= *cap)
		return 0;
	while (n < need) {
		if (n > SIZE_MAX / 2)
			return -1;
		n *= 2;
	}
	if (size && n > SIZE_MAX / size)
		return -1;
	q = realloc(*p, n * size);
	if (!q)
		return -1;
	*p = q;
	*cap = n;
	return 0;
}

#endif
