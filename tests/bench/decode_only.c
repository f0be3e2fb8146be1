/*
 * decode_only.c - the baseline of the check benchmarks (docs/benchmarks.md):
 * decodes images with OpenImageIO through image_read() and nothing else.
 *
 *   decode_only FILE...
 *
 * Linked with the tool's objects, so the process starts up as lightable
 * does (the same shared libraries to load and relocate); 'lightable check
 * FILE' against 'decode_only FILE' then isolates what the check adds to
 * reading the file.  Prints one line per file:
 *   decoded PATH WxHxC S s
 * with S the time of the image_read() call alone (monotonic clock), and
 * exits 1 when a file cannot be read.
 */
#include <stdio.h>
#include <time.h>
#include "io/image_io.h"

static double now(void)
{
	struct timespec t;

	clock_gettime(CLOCK_MONOTONIC, &t);
	return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
	int i, status = 0;

	if (argc < 2) {
		fprintf(stderr, "usage: decode_only FILE...\n");
		return 2;
	}
	for (i = 1; i < argc; i++) {
		struct image img = { 0, 0, 0, NULL };
		struct error err = ERROR_INIT;
		double t0 = now(), t1;

		if (image_read(argv[i], NULL, &img, NULL, &err)) {
			fprintf(stderr, "decode_only: %s\n", err.msg);
			status = 1;
			continue;
		}
		t1 = now();
		printf("decoded %s %dx%dx%d %.4f s\n", argv[i], img.width, img.height, img.channels, t1 - t0);
		image_release(&img);
	}
	return status;
}
