/*
 * warm_up.c - see warm_up.h.  The OpenMP pool, once started, is kept by
 * libgomp for the command's parallel loops, so starting it here costs
 * nothing later.
 */
#include <omp.h>
#include "cli/warm_up.h"
#include "core/build_id.h"
#include "io/image_io.h"
#include "scene/rays.h"

void cli_warm_up(int threads, int flags)
{
	int i = 0;

	if (threads <= 0)
		threads = omp_get_num_procs();
	build_id();
	#pragma omp parallel num_threads(threads) reduction(+ : i)
	i++;	/* a region with a body: GCC drops an empty one */
	if (flags & CLI_WARM_RAYS)
		ray_warm_up(threads);	/* before the preload takes the loader's lock (scene/rays.h) */
	if (flags & CLI_WARM_IMAGES)
		image_io_preload();
}
