/*
 * build_id.c - the GNU build id of the running executable (build_id.h),
 * read from its NT_GNU_BUILD_ID note in memory (the ELF gABI note
 * layout: namesz, descsz, type, then the name and the descriptor, each
 * padded to 4 bytes), found through dl_iterate_phdr: no file is read.
 */
#define _GNU_SOURCE
#include <elf.h>
#include <link.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>
#include "core/build_id.h"

static char id_hex[2 * 64 + 1];
static pthread_once_t id_once = PTHREAD_ONCE_INIT;

#define ALIGN4(n) (((n) + 3u) & ~3u)

/* The first object dl_iterate_phdr lists is the executable itself. */
static int scan_executable(struct dl_phdr_info *info, size_t size, void *ctx)
{
	int i;

	(void)size;
	(void)ctx;
	for (i = 0; i < info->dlpi_phnum; i++) {
		const ElfW(Phdr) *ph = &info->dlpi_phdr[i];
		const unsigned char *p, *end;

		if (ph->p_type != PT_NOTE)
			continue;
		p = (const unsigned char *)(info->dlpi_addr + ph->p_vaddr);
		end = p + ph->p_memsz;
		while (p + sizeof(ElfW(Nhdr)) <= end) {
			const ElfW(Nhdr) *n = (const ElfW(Nhdr) *)p;
			const unsigned char *name = p + sizeof(*n), *desc = name + ALIGN4(n->n_namesz);

			if (desc + n->n_descsz > end)
				break;
			if (n->n_type == NT_GNU_BUILD_ID && n->n_namesz == 4 && !memcmp(name, "GNU", 4) &&
			    n->n_descsz <= 64) {
				unsigned k;

				for (k = 0; k < n->n_descsz; k++)
					snprintf(id_hex + 2 * k, 3, "%02x", desc[k]);
				return 1;
			}
			p = desc + ALIGN4(n->n_descsz);
		}
	}
	return 1;	/* only the executable */
}

static void find_id(void)
{
	dl_iterate_phdr(scan_executable, NULL);
}

const char *build_id(void)
{
	pthread_once(&id_once, find_id);
	return id_hex;
}
