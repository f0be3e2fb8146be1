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
 * command's --threads (0 = all cores).  FLAGS: CLI_WARM_RAYS starts
 * Embree's workers (ray_warm_up), for a command that traces;
 * CLI_WARM_IMAGES starts loading OpenImageIO (a command that writes .tif
 * or draws text, or reads other formats than PNG: io/image_png.c reads
 * PNG and io/image_native.h writes PNG, EXR and TGA without it; a
 * command that does not know yet calls image_io_preload() itself once it
 * does).  The threads and the build id come first because they take the
 * dynamic loader's lock (thread-local storage, dl_iterate_phdr), which
 * the preload holds while it loads.
 */
#define CLI_WARM_RAYS 1
#define CLI_WARM_IMAGES 2
void cli_warm_up(int threads, int flags);

#endif
