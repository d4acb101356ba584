/* bench_optimize.c: wall time of the optimal manoeuvres of the paper (docs/model.md section 9), as
 * `microlift optimize paper-caseN` computes them: the M = 0 run with the seeded search, then
 * the M33 = m run continued from its optimum; 10 nodes per control, 2 threads.
 * Target: Case 2 (both runs) at most 1.5 s of CPU, Cases 1-3 together at most 4 s, on a 2-core
 * machine; final residuals below 1e-4.
 * usage: bench_optimize [CASE...]   (default: paper-case1 paper-case2 paper-case3) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_clock.h"
#include "microlift.h"

static int bench_case(const char *name) {
  ml_model *m[2] = {malloc(sizeof(ml_model)), malloc(sizeof(ml_model))};
  ml_error err;
  int rc = 1;
  if (!m[0] || !m[1]) goto done;
  if (ml_model_load(m[1], name, NULL, 0, &err) != ML_OK) {
    fprintf(stderr, "%s\n", err.msg);
    goto done;
  }
  *m[0] = *m[1];
  memset(m[0]->ac.apparent_mass, 0, sizeof m[0]->ac.apparent_mass);
  if (ml_model_finish(m[0], &err) != ML_OK) goto done;
  ml_opt_options o;
  ml_opt_defaults(&o);
  ml_opt_result r[2];
  double t0 = now_s();
  clock_t c0 = clock();
  for (int i = 0; i < 2; i++)
    if (ml_optimize(m[i], &o, i ? &r[0] : NULL, &r[i], &err) != ML_OK) {
      fprintf(stderr, "%s\n", err.msg);
      goto done;
    }
  double wall = now_s() - t0;
  double cpu = (double)(clock() - c0) / CLOCKS_PER_SEC;
  for (int i = 0; i < 2; i++)
    printf("%-12s %-3s gain %+9.4f m  max residual %.2e  converged %d  %6ld flights  %6.2f s\n",
           name, i ? "M" : "M0", r[i].gain_m, r[i].max_residual, r[i].converged, r[i].evaluations,
           r[i].wall_s);
  /* cpu: all threads' processor time; on a loaded machine wall time says little */
  printf("%-12s both runs: %.2f s wall, %.2f s cpu, %.0f flights/s, improvement %+.2f %%\n", name,
         wall, cpu, (double)(r[0].evaluations + r[1].evaluations) / wall,
         100.0 * (r[1].gain_m - r[0].gain_m) / fabs(r[0].gain_m));
  rc = r[0].converged && r[1].converged ? 0 : 1;
done:
  free(m[0]);
  free(m[1]);
  return rc;
}

int main(int argc, char **argv) {
  ml_init();
  static const char *const k_default[] = {"paper-case1", "paper-case2", "paper-case3"};
  int rc = 0;
  if (argc > 1)
    for (int i = 1; i < argc; i++) rc |= bench_case(argv[i]);
  else
    for (int i = 0; i < 3; i++) rc |= bench_case(k_default[i]);
  return rc;
}
