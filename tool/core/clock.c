/* clock.c - the process's age (see clock.h). */
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include "core/clock.h"

/* The process's start in seconds since boot, or -1. */
static double start_since_boot(void)
{
	char buf[1024];
	unsigned long long start;
	const char *p;
	long ticks = sysconf(_SC_CLK_TCK);
	size_t n;
	FILE *f = fopen("/proc/self/stat", "r");
	int field;

	if (!f)
		return -1.0;
	n = fread(buf, 1, sizeof(buf) - 1, f);
	fclose(f);
	buf[n] = '\0';
	/* field 2, the command name, is in parentheses and may hold spaces: count from its end */
	p = strrchr(buf, ')');
	if (!p || ticks <= 0)
		return -1.0;
	for (field = 2; field < 22 && p; field++)
		p = strchr(p + 1, ' ');
	if (!p || sscanf(p + 1, "%llu", &start) != 1)
		return -1.0;
	return (double)start / (double)ticks;
}

double clock_age_seconds(void)
{
	static double first = -1.0;
	struct timespec ts;
	double start;

	if (first < 0.0)
		first = clock_wall_seconds();
	start = start_since_boot();
	if (start < 0.0 || clock_gettime(CLOCK_BOOTTIME, &ts) != 0)
		return clock_wall_seconds() - first;
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec - start;
}
