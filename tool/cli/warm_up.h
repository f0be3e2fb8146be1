/*
 * warm_up.h - start a command's slow one-time work early: the OpenMP
 * and Embree worker threads, the build id, and then OpenImageIO's 259 libraries on
 * another thread (image_io_preload) when the command needs them, so that
 * they load while the command parses its inputs (docs/benchmarks.md, "start-up").
 */
#ifndef LT_CLI_WARM_UP_H
#define LT_CLI_WARM_UP_H

/*
 * For a command that will read or write an image.  THREADS is the
 * command's --threads (0 = all cores).  IMAGES: also start loading
 * OpenImageIO (a command that writes images, or reads other formats than
 * PNG, which io/image_png.c reads without it; a command that does not
 * know yet calls image_io_preload() itself once it does); with it,
 * Embree's workers (ray_warm_up).  The threads and the build id come
 * first because they take the dynamic loader's lock (thread-local
 * storage, dl_iterate_phdr), which the preload holds while it loads.
 */
void cli_warm_up(int threads, int images);

#endif
