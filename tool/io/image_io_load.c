/*
 * image_io_load.c - the image_*() functions of image_io.h, forwarded to
 * the OpenImageIO module loaded on first use (image_io_plugin.h).
 *
 * Invariant: the module is looked for only beside the executable that
 * runs (never on a search path, so no other file of that name is
 * loaded): <exe dir>/lightable-oiio.so (the build tree), <exe dir>/../
 * (tests and benches one folder down), <exe dir>/../lib/lightable/ (an
 * installed tree).  It is loaded at most once (pthread_once); a failure
 * is remembered and every call returns it as ERR_INTERNAL.
 *
 * Reads of a file that starts with the PNG signature go to io/image_png.c
 * instead (libpng, the same results): a check of PNG maps never loads
 * the module.  Writes of .png, .exr and .tga go to io/image_native.h
 * (libpng, OpenEXRCore, our TGA writer; the same files): a bake never
 * loads it either.  Everything else goes to the module.
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <limits.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "io/image_io.h"
#include "io/image_io_plugin.h"
#include "io/image_native.h"
#include "io/image_png.h"

static const struct image_io_table *table;
static char load_error[1000];
static pthread_once_t load_once = PTHREAD_ONCE_INIT;
static volatile int preload_running;	/* set before the thread starts, cleared when it is done */

static void load_module(void)
{
	static const char *const places[] = { "", "../", "../lib/lightable/" };
	char exe[PATH_MAX], path[PATH_MAX + 64], tried[900] = "";
	ssize_t n = readlink("/proc/self/exe", exe, sizeof(exe) - 1);
	char *slash;
	size_t i, used = 0;

	if (n <= 0) {
		snprintf(load_error, sizeof(load_error), "cannot find the running executable (/proc/self/exe)");
		return;
	}
	exe[n] = '\0';
	slash = strrchr(exe, '/');
	if (slash)
		slash[1] = '\0';
	for (i = 0; i < sizeof(places) / sizeof(places[0]); i++) {
		void *h;
		image_io_plugin_entry entry;

		snprintf(path, sizeof(path), "%s%s%s", exe, places[i], IMAGE_IO_PLUGIN_FILE);
		if (access(path, R_OK) != 0) {
			used += (size_t)snprintf(tried + used, used < sizeof(tried) ? sizeof(tried) - used : 0,
						 "%s'%s'", used ? ", " : "", path);
			continue;
		}
		h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
		if (!h) {
			snprintf(load_error, sizeof(load_error), "cannot load '%.500s': %.400s", path, dlerror());
			return;
		}
		*(void **)&entry = dlsym(h, IMAGE_IO_PLUGIN_ENTRY);
		if (!entry || entry()->size != sizeof(struct image_io_table)) {
			snprintf(load_error, sizeof(load_error), "'%.900s' is not this build's OpenImageIO module", path);
			return;
		}
		table = entry();
		return;
	}
	snprintf(load_error, sizeof(load_error), "cannot find the OpenImageIO module (tried %s): reinstall lightable",
		 tried);
}

/* A caller that comes while the preload thread loads waits in pthread_once for it. */
static const struct image_io_table *module(struct error *err)
{
	pthread_once(&load_once, load_module);
	if (!table)
		error_set(err, ERR_INTERNAL, "%s", load_error);
	return table;
}

static void *preload(void *unused)
{
	(void)unused;
	pthread_once(&load_once, load_module);
	__atomic_store_n(&preload_running, 0, __ATOMIC_RELEASE);
	return NULL;
}

int image_io_loading(void)
{
	return __atomic_load_n(&preload_running, __ATOMIC_ACQUIRE);
}

static void start_preload(void)
{
	pthread_attr_t attr;
	pthread_t t;

	if (pthread_attr_init(&attr))
		return;
	pthread_attr_setdetachstate(&attr, PTHREAD_CREATE_DETACHED);
	preload_running = 1;
	if (pthread_create(&t, &attr, preload, NULL))	/* no thread: the first call loads it */
		preload_running = 0;
	pthread_attr_destroy(&attr);
}

void image_io_preload(void)
{
	static pthread_once_t started = PTHREAD_ONCE_INIT;

	pthread_once(&started, start_preload);
}

int image_io_load(struct error *err)
{
	return module(err) ? 0 : -1;
}

#define FORWARD(call) do { const struct image_io_table *t = module(err); return t ? t->call : -1; } while (0)

int image_read_info(const char *path, const struct image_read_options *opt, struct image_info *info,
		    struct error *err)
{
	if (image_png_is(path))
		return image_png_read_info(path, opt, info, err);
	FORWARD(read_info(path, opt, info, err));
}

int image_read(const char *path, const struct image_read_options *opt, struct image *img,
	       struct image_info *info, struct error *err)
{
	if (img)
		memset(img, 0, sizeof(*img));
	if (image_png_is(path))
		return image_png_read(path, opt, img, info, err);
	FORWARD(read(path, opt, img, info, err));
}

int image_read_8bit(const char *path, const struct image_read_options *opt, struct image_u8 *img8,
		    struct image *img, struct image_info *info, struct error *err)
{
	if (img)
		memset(img, 0, sizeof(*img));
	if (img8)
		memset(img8, 0, sizeof(*img8));
	if (image_png_is(path))
		return image_png_read_8bit(path, opt, img8, img, info, err);
	FORWARD(read_8bit(path, opt, img8, img, info, err));
}

int image_read_8bit_oiio(const char *path, const struct image_read_options *opt, struct image_u8 *img8,
			 struct image *img, struct image_info *info, struct error *err)
{
	if (img)
		memset(img, 0, sizeof(*img));
	if (img8)
		memset(img8, 0, sizeof(*img8));
	FORWARD(read_8bit(path, opt, img8, img, info, err));
}

int image_read_info_oiio(const char *path, const struct image_read_options *opt, struct image_info *info,
			 struct error *err)
{
	FORWARD(read_info(path, opt, info, err));
}

void image_u8_release(struct image_u8 *img)
{
	if (!img)
		return;
	free(img->data);
	memset(img, 0, sizeof(*img));
}

int image_write(const char *path, const struct image *img, const struct image_write_options *opt,
		struct error *err)
{
	if (image_native_format(path))
		return image_native_write(NULL, path, img, opt, err);
	FORWARD(write(path, img, opt, err));
}

int image_write_into(const char *tmp, const char *path, const struct image *img,
		     const struct image_write_options *opt, struct error *err)
{
	if (image_native_format(path))
		return image_native_write(tmp, path, img, opt, err);
	FORWARD(write_into(tmp, path, img, opt, err));
}

int image_write_layers(const char *path, const struct image_layer *layers, int nlayers,
		       const struct image_write_options *opt, struct error *err)
{
	if (image_native_format(path))
		return image_native_write_layers(NULL, path, layers, nlayers, opt, err);
	FORWARD(write_layers(path, layers, nlayers, opt, err));
}

int image_write_layers_into(const char *tmp, const char *path, const struct image_layer *layers,
			    int nlayers, const struct image_write_options *opt, struct error *err)
{
	if (image_native_format(path))
		return image_native_write_layers(tmp, path, layers, nlayers, opt, err);
	FORWARD(write_layers_into(tmp, path, layers, nlayers, opt, err));
}

int image_write_oiio(const char *path, const struct image *img, const struct image_write_options *opt,
		     struct error *err)
{
	FORWARD(write(path, img, opt, err));
}

int image_write_layers_oiio(const char *path, const struct image_layer *layers, int nlayers,
			    const struct image_write_options *opt, struct error *err)
{
	FORWARD(write_layers(path, layers, nlayers, opt, err));
}

int image_write_native(const char *path)
{
	return image_native_format(path);
}

int image_read_layer(const char *path, const char *layer, struct image *img, char *letters,
		     size_t letters_size, struct error *err)
{
	if (img)
		memset(img, 0, sizeof(*img));
	FORWARD(read_layer(path, layer, img, letters, letters_size, err));
}

int image_encode_png(const struct image *img, const struct image_write_options *opt, const char *name,
		     unsigned char **buf, size_t *len, struct error *err)
{
	if (buf)
		*buf = NULL;
	FORWARD(encode_png(img, opt, name, buf, len, err));
}

int image_text_size(const char *text, int size_px, int *width, int *height, struct error *err)
{
	FORWARD(text_size(text, size_px, width, height, err));
}

int image_draw_text(struct image *img, int x, int y, const char *text, int size_px, const float rgb[3],
		    struct error *err)
{
	FORWARD(draw_text(img, x, y, text, size_px, rgb, err));
}

int image_read_meta(const char *path, const char *name, char *out, size_t outsize, struct error *err)
{
	FORWARD(read_meta(path, name, out, outsize, err));
}

int image_resize(const struct image *src, int width, int height, const char *filter, struct image *dst,
		 struct error *err)
{
	if (dst)
		memset(dst, 0, sizeof(*dst));
	FORWARD(resize(src, width, height, filter, dst, err));
}

/* The version built against (LIGHTABLE_OIIO_VERSION from pkg-config): --version loads nothing. */
const char *image_io_version(void)
{
	return "OpenImageIO " LIGHTABLE_OIIO_VERSION;
}
