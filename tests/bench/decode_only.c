/*
 * decode_only.c - the baseline of the check benchmarks (docs/benchmarks.md):
 * decodes images with OpenImageIO and nothing else, an 8-bit file as
 * 8-bit (image_read_8bit_oiio(): OpenImageIO's UINT8 read, no conversion
 * to float), any other into floats; the fastest a reader of these files
 * can be through OpenImageIO.  With --png, the reader the tool itself
 * uses (image_read_8bit(): a PNG through libpng directly, io/image_png.c,
 * anything else through OpenImageIO), to show what the direct reader
 * saves.
 *
 *   decode_only [--png] FILE...
 *
 * Linked with the tool's objects, so the process starts up as lightable
 * does (the same OpenImageIO module to load, io/image_io_plugin.h);
 * 'lightable check FILE' against 'decode_only FILE' then isolates what the
 * check adds to reading the file.  Prints one line per file:
 *   decoded PATH WxHxC S s
 * with S the time of the read call alone (monotonic clock), and exits 1
 * when a file cannot be read.
 */
#include <stdio.h>
#include <string.h>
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
	int i = 1, status = 0, direct = 0;

	if (argc > 1 && !strcmp(argv[1], "--png")) {
		direct = 1;
		i++;
	}
	if (i >= argc) {
		fprintf(stderr, "usage: decode_only [--png] FILE...\n");
		return 2;
	}
	for (; i < argc; i++) {
		struct image img = { 0, 0, 0, NULL };
		struct image_u8 img8 = { 0, 0, 0, NULL };
		struct error err = ERROR_INIT;
		double t0 = now(), t1;

		int rc = direct ? image_read_8bit(argv[i], NULL, &img8, &img, NULL, &err) :
				  image_read_8bit_oiio(argv[i], NULL, &img8, &img, NULL, &err);

		if (rc) {
			fprintf(stderr, "decode_only: %s\n", err.msg);
			status = 1;
			continue;
		}
		t1 = now();
		if (img8.data)
			printf("decoded %s %dx%dx%d %.4f s\n", argv[i], img8.width, img8.height, img8.channels, t1 - t0);
		else
			printf("decoded %s %dx%dx%d %.4f s\n", argv[i], img.width, img.height, img.channels, t1 - t0);
		image_u8_release(&img8);
		image_release(&img);
	}
	return status;
}
