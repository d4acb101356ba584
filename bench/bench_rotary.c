/* bench_rotary.c: what the rotary derivatives of the geometry cost.
 *   load time of the built-in aircraft with [damping] source = geometry (the lattice solves
 *   and the spline, ml_rotary_build) against the same aircraft with constants, each the best
 *   of several loads; and the cost of one ml_rotary_eval in flight.
 * usage: bench_rotary */
#include <math.h>
#include <stdio.h>

#include "bench_clock.h"
#include "microlift.h"

static ml_model g_model;

static double best_load(const char *damping) {
  const char *sets[1] = {damping};
  double best = INFINITY;
  for (int k = 0; k < 7; k++) {
    ml_error err;
    double t0 = now_s();
    if (ml_model_load(&g_model, "calm-glide", sets, 1, &err) != ML_OK) {
      fprintf(stderr, "%s\n", err.msg);
      return NAN;
    }
    best = fmin(best, now_s() - t0);
  }
  return best;
}

int main(void) {
  double tc = best_load("aircraft.damping=constants");
  /* the table is built whatever the scenario flies: time the build alone too */
  double tb = INFINITY;
  for (int k = 0; k < 7; k++) {
    ml_error err;
    double t0 = now_s();
    if (ml_rotary_build(&g_model.ac, &err) != ML_OK) return 1;
    tb = fmin(tb, now_s() - t0);
  }
  double tg = best_load("aircraft.damping=geometry");
  const int n = 2000000;
  double d[ML_NRD], sum = 0.0, t0 = now_s();
  for (int i = 0; i < n; i++) {
    ml_rotary_eval(&g_model.ac, -0.5 + 1.0 * i / n, d);
    sum += d[ML_RD_CLR];
  }
  double te = (now_s() - t0) / n;
  printf("scenario load (calm-glide, best of 7): %.1f ms; of it ml_rotary_build %.1f ms\n",
         1e3 * tg, 1e3 * tb);
  printf("  (the same load with damping = constants: %.1f ms; the table is built either way)\n",
         1e3 * tc);
  printf("ml_rotary_eval: %.1f ns per call (checksum %.6f)\n", 1e9 * te, sum / n);
  return 0;
}
