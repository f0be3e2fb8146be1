/*
 * clock.h - the clocks the stages' timings and the benchmarks read: wall
 * time (monotonic, a vDSO call), and the CPU time of the process or of
 * the calling thread (system calls, about 40 times dearer: read them
 * around a whole pass, not per item).  clock_age_seconds() is the wall
 * time since this process started, dynamic linking included, so a command
 * can report what the user waited for, not just its own work.
 */
#ifndef LT_CLOCK_H
#define LT_CLOCK_H

#include <time.h>

static inline double clock_seconds_of(clockid_t id)
{
	struct timespec ts;

	clock_gettime(id, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static inline double clock_wall_seconds(void) { return clock_seconds_of(CLOCK_MONOTONIC); }
static inline double clock_process_seconds(void) { return clock_seconds_of(CLOCK_PROCESS_CPUTIME_ID); }
static inline double clock_thread_seconds(void) { return clock_seconds_of(CLOCK_THREAD_CPUTIME_ID); }

/*
 * Seconds since the process started, from its start time in /proc/self/stat
 * (clock ticks since boot, proc(5)) against CLOCK_BOOTTIME, the clock that
 * start time counts on; where /proc is unreadable, since the first call.
 */
double clock_age_seconds(void);

#endif
