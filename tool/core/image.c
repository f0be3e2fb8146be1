/*
 * image.c - allocation of image buffers.
 *
 * A decoded map is tens to hundreds of MiB that is written once, front to
 * back, right after it is allocated, so with 4 KiB pages the kernel takes
 * a page fault (and zeroes a page) every 4 KiB: for the 50-map pre-commit
 * of docs/benchmarks.md that was most of the kernel's share of the run.
 * A buffer aligned to 2 MiB and marked MADV_HUGEPAGE is backed by 2 MiB
 * pages when the kernel has them (Documentation/admin-guide/mm/transhuge.rst:
 * with defrag = madvise, the Debian default, only madvised areas get
 * huge pages compacted for them on fault), 512 times fewer faults.  Where
 * the kernel has no transparent huge pages the advice is a no-op.
 * Measured on that pre-commit (`check --staged --no-cache`, this build
 * and one without the madvise, 3 runs each in turns, load average 9 on
 * 2 cores; GNU time, medians): 8.5 s CPU with it, 9.0 s without; system
 * time 1.3 s against 1.7 s; 222 thousand minor faults against 450.
 */
#define _GNU_SOURCE
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include "image.h"

#define HUGE_PAGE_BYTES ((size_t)2 << 20)

void *image_buffer_alloc(size_t bytes, int zeroed)
{
	void *p;

	if (bytes >= HUGE_PAGE_BYTES && bytes <= SIZE_MAX - HUGE_PAGE_BYTES) {
		size_t rounded = (bytes + HUGE_PAGE_BYTES - 1) & ~(HUGE_PAGE_BYTES - 1);

		p = aligned_alloc(HUGE_PAGE_BYTES, rounded);
		if (p)
			madvise(p, rounded, MADV_HUGEPAGE);
	} else {
		p = malloc(bytes ? bytes : 1);
	}
	if (p && zeroed)
		memset(p, 0, bytes);
	return p;
}

int image_alloc(struct image *img, int width, int height, int channels,
		struct error *err)
{
	size_t n;

	img->data = NULL;
	img->width = img->height = img->channels = 0;
	if (width <= 0 || height <= 0 || channels <= 0 || channels > 64)
		return error_set(err, ERR_INVALID, "invalid image size %dx%dx%d",
				 width, height, channels);
	n = (size_t)width * (size_t)height;
	if (n > SIZE_MAX / sizeof(float) / (size_t)channels)
		return error_set(err, ERR_LIMIT, "image %dx%d is too large", width, height);
	img->data = image_buffer_alloc(n * (size_t)channels * sizeof(float), 1);
	if (!img->data)
		return error_set(err, ERR_NOMEM, "out of memory for a %dx%d image",
				 width, height);
	img->width = width;
	img->height = height;
	img->channels = channels;
	return 0;
}

void image_release(struct image *img)
{
	if (!img)
		return;
	free(img->data);
	img->data = NULL;
	img->width = img->height = img->channels = 0;
}

const char *pixel_type_name(enum pixel_type t)
{
	switch (t) {
	case PIXEL_U8: return "uint8";
	case PIXEL_U16: return "uint16";
	case PIXEL_HALF: return "half";
	case PIXEL_FLOAT: return "float";
	case PIXEL_DEFAULT: break;
	}
	return "default";
}
