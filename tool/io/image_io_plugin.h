/*
 * image_io_plugin.h - the OpenImageIO adapter as a loadable module.
 *
 * libOpenImageIO pulls in some 260 shared libraries (every format it was
 * built with, and theirs); loading and relocating them took 0.3 s of
 * every start of lightable, more than a cached pre-commit does in all
 * (docs/benchmarks.md, "Start-up").  So io/image_oiio.cpp is linked into
 * its own shared object, lightable-oiio.so, and the executable reaches it
 * through this table: io/image_io_load.c loads the module the first time
 * an image_*() call needs it, and a run that decodes no image, or only
 * PNG files (read by io/image_png.c without it), never loads OpenImageIO
 * at all.
 *
 * The module exports one symbol, IMAGE_IO_PLUGIN_ENTRY, returning the
 * table; its own calls bind inside it (-Bsymbolic), so they never reach
 * the executable's forwarding functions of the same names.
 */
#ifndef LT_IMAGE_IO_PLUGIN_H
#define LT_IMAGE_IO_PLUGIN_H

#include "image_io.h"

#ifdef __cplusplus
extern "C" {
#endif

#define IMAGE_IO_PLUGIN_ENTRY "lightable_image_io_table"
#define IMAGE_IO_PLUGIN_FILE "lightable-oiio.so"

struct image_io_table {
	size_t size;		/* sizeof(struct image_io_table) of the module's build */
	int (*read_info)(const char *, const struct image_read_options *, struct image_info *, struct error *);
	int (*read)(const char *, const struct image_read_options *, struct image *, struct image_info *,
		    struct error *);
	int (*read_8bit)(const char *, const struct image_read_options *, struct image_u8 *, struct image *,
			 struct image_info *, struct error *);
	int (*write)(const char *, const struct image *, const struct image_write_options *, struct error *);
	int (*write_into)(const char *, const char *, const struct image *, const struct image_write_options *,
			  struct error *);
	int (*write_layers)(const char *, const struct image_layer *, int, const struct image_write_options *,
			    struct error *);
	int (*write_layers_into)(const char *, const char *, const struct image_layer *, int,
				 const struct image_write_options *, struct error *);
	int (*read_layer)(const char *, const char *, struct image *, char *, size_t, struct error *);
	int (*encode_png)(const struct image *, const struct image_write_options *, const char *,
			  unsigned char **, size_t *, struct error *);
	int (*text_size)(const char *, int, int *, int *, struct error *);
	int (*draw_text)(struct image *, int, int, const char *, int, const float[3], struct error *);
	int (*read_meta)(const char *, const char *, char *, size_t, struct error *);
	int (*resize)(const struct image *, int, int, const char *, struct image *, struct error *);
	const char *(*version)(void);
};

typedef const struct image_io_table *(*image_io_plugin_entry)(void);

#ifdef __cplusplus
}
#endif
#endif
