/* bench_clock.h: the benchmarks' clocks (monotonic wall seconds, thread CPU seconds). */
#ifndef MICROLIFT_BENCH_CLOCK_H
#define MICROLIFT_BENCH_CLOCK_H
#include <time.h>

static inline double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* CPU seconds of the calling thread: on a loaded machine the wall clock counts the time
 * other processes had the core, this does not */
static inline double thread_cpu_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
#endif
