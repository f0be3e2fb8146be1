/* dilate.c - ring-by-ring gutter fill (see dilate.h). */
#include <stdlib.h>
#include <string.h>
#include "bake/dilate.h"

enum { EMPTY = 0, FILLED = 1, QUEUED = 2 };

int dilate(float *data, int w, int h, int channels, uint8_t *filled, int margin,
	   struct error *err)
{
	size_t n = (size_t)w * h, ncur = 0, nnext, i;
	uint32_t *cur = NULL, *next = NULL;
	float *acc = NULL;
	int ring, c, ret = -1;

	if (margin == 0)
		return 0;
	cur = malloc(n * sizeof(*cur));
	next = malloc(n * sizeof(*next));
	acc = malloc((size_t)channels * sizeof(float));
	if (!cur || !next || !acc) {
		error_set(err, ERR_NOMEM, "out of memory for the gutter fill");
		goto cleanup;
	}
	/* First ring: empty texels touching a filled one. */
	for (i = 0; i < n; i++) {
		int x = (int)(i % (size_t)w), y = (int)(i / (size_t)w), dx, dy, hit = 0;
		if (filled[i] != EMPTY)
			continue;
		for (dy = -1; dy <= 1 && !hit; dy++)
			for (dx = -1; dx <= 1 && !hit; dx++) {
				int xx = x + dx, yy = y + dy;
				if (xx >= 0 && yy >= 0 && xx < w && yy < h &&
				    filled[(size_t)yy * w + xx] == FILLED)
					hit = 1;
			}
		if (hit) {
			cur[ncur++] = (uint32_t)i;
			filled[i] = QUEUED;
		}
	}
	for (ring = 1; ncur && (margin < 0 || ring <= margin); ring++) {
		/* Values from earlier rings only: QUEUED texels are not read. */
		for (i = 0; i < ncur; i++) {
			int x = (int)(cur[i] % (uint32_t)w), y = (int)(cur[i] / (uint32_t)w), dx, dy, count = 0;
			float *dst = data + (size_t)cur[i] * channels;
			memset(acc, 0, (size_t)channels * sizeof(float));
			for (dy = -1; dy <= 1; dy++)
				for (dx = -1; dx <= 1; dx++) {
					int xx = x + dx, yy = y + dy;
					size_t j;
					if (xx < 0 || yy < 0 || xx >= w || yy >= h)
						continue;
					j = (size_t)yy * w + xx;
					if (filled[j] != FILLED)
						continue;
					for (c = 0; c < channels; c++)
						acc[c] += data[j * channels + c];
					count++;
				}
			for (c = 0; c < channels; c++)
				dst[c] = acc[c] / (float)count;
		}
		/* Promote the ring, then queue the next one. */
		for (i = 0; i < ncur; i++)
			filled[cur[i]] = FILLED;
		nnext = 0;
		for (i = 0; i < ncur; i++) {
			int x = (int)(cur[i] % (uint32_t)w), y = (int)(cur[i] / (uint32_t)w), dx, dy;
			for (dy = -1; dy <= 1; dy++)
				for (dx = -1; dx <= 1; dx++) {
					int xx = x + dx, yy = y + dy;
					size_t j;
					if (xx < 0 || yy < 0 || xx >= w || yy >= h)
						continue;
					j = (size_t)yy * w + xx;
					if (filled[j] == EMPTY) {
						filled[j] = QUEUED;
						next[nnext++] = (uint32_t)j;
					}
				}
		}
		{
			uint32_t *t = cur;
			cur = next;
			next = t;
			ncur = nnext;
		}
	}
	for (i = 0; i < ncur; i++)	/* queued but beyond the margin */
		filled[cur[i]] = EMPTY;
	ret = 0;
cleanup:
	free(cur);
	free(next);
	free(acc);
	return ret;
}
