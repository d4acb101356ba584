/* bench_fly.c: whole flights of one model from several starts, as a sim study flies its points
 * (microlift study, command = sim): each alone (ml_fly) against eight at a time together
 * (ml_fly_batch, the lanes of ml_step_batch), in flights and steps per CPU second of this
 * thread (the wall clock of a loaded machine counts other processes' time). The starts are
 * the scenario's initial heading turned by 10 deg a flight, so the flights part as they go.
 * Every flight flown together is checked against the same flight alone (state hash).
 * usage: bench_fly [SCENARIO [FLIGHTS [ROUNDS]]]   (default paper-case2 40 3) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "bench_clock.h"
#include "microlift.h"

enum { MAX_FLIGHTS = 512 };

/* all flights alone, then together; CPU seconds of each into t[2]; 0, or 1 if a flight flown
 * together differs from it flown alone */
static int round_trip(int n, const ml_model *const *pm, ml_state *alone, ml_state *together,
                      double t[2]) {
  static ml_end end[MAX_FLIGHTS];
  static ml_status st[MAX_FLIGHTS];
  static ml_error err[MAX_FLIGHTS];
  double c0 = thread_cpu_s();
  for (int i = 0; i < n; i++) ml_fly(pm[i], NULL, &alone[i], NULL, NULL, NULL, &err[i]);
  double c1 = thread_cpu_s();
  for (int i = 0; i < n; i += ML_BATCH_LANES) {
    int k = n - i < ML_BATCH_LANES ? n - i : ML_BATCH_LANES;
    if (ml_fly_batch(k, pm + i, NULL, together + i, end + i, st + i, err + i) != ML_OK) return 1;
  }
  double c2 = thread_cpu_s();
  t[0] = c1 - c0;
  t[1] = c2 - c1;
  for (int i = 0; i < n; i++)
    if (ml_state_hash(&alone[i]) != ml_state_hash(&together[i])) return 1;
  return 0;
}

int main(int argc, char **argv) {
  ml_init();
  const char *name = argc > 1 ? argv[1] : "paper-case2";
  int n = argc > 2 ? atoi(argv[2]) : 40, rounds = argc > 3 ? atoi(argv[3]) : 3;
  if (n < 1 || n > MAX_FLIGHTS || rounds < 1) {
    fprintf(stderr, "usage: bench_fly [SCENARIO [FLIGHTS (1-%d) [ROUNDS]]]\n", MAX_FLIGHTS);
    return 2;
  }
  static ml_model m[MAX_FLIGHTS];
  static ml_state alone[MAX_FLIGHTS], together[MAX_FLIGHTS];
  const ml_model *pm[MAX_FLIGHTS];
  ml_error err;
  if (ml_model_load(&m[0], name, NULL, 0, &err) != ML_OK) {
    fprintf(stderr, "%s\n", err.msg);
    return 2;
  }
  for (int i = 0; i < n; i++) {
    m[i] = m[0];
    m[i].init.psi_deg += 10.0 * i;
    pm[i] = &m[i];
  }
  long steps = lround(m[0].duration_s / m[0].step_s);
  printf("%s: %d flights of %.3g s (%ld steps) from %d starts, alone then %d together\n", name, n,
         m[0].duration_s, steps, n, ML_BATCH_LANES);
  for (int r = 0; r < rounds; r++) {
    double t[2];
    if (round_trip(n, pm, alone, together, t)) {
      fprintf(stderr, "a flight flown together differs from it flown alone\n");
      return 1;
    }
    printf("round %d: alone %6.1f flights/cpu-s (%.2f M steps/s), together %6.1f flights/cpu-s "
           "(%.2f M steps/s): %.2fx\n",
           r + 1, n / t[0], 1e-6 * (double)steps * n / t[0], n / t[1],
           1e-6 * (double)steps * n / t[1], t[0] / t[1]);
  }
  return 0;
}
