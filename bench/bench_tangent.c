/* bench_tangent.c: the cost of the optimizer's exact gradients on one core.
 *   CPU seconds per step of a tangent-linear flight (the flight and its derivatives in
 *   MLT_W node directions, tangent.c) against those of the same flight stepped by ml_step,
 *   and what a Jacobian of nv unknowns costs either way, in flights: finite differences fly
 *   nv flights (and the value flight), the tangent ceil(nv / MLT_W) tangent flights (the
 *   first of which gives the values: the optimizer flies no value flight of its own).
 * usage: bench_tangent [SCENARIO] [FLIGHTS]   (defaults paper-case2, 20 flights of its T) */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_clock.h"
#include "bench_model.h"
#include "internal.h"

/* The flight of law from the model's initial state, by ml_step (D NULL) or as a tangent
 * flight; its CPU seconds. */
static double fly(const ml_model *m, const ml_spline_law *law, const mlt_dirs *D, long *steps) {
  ml_state s;
  ml_error err;
  if (ml_state_init(m, &s, &err) != ML_OK) {
    fprintf(stderr, "%s\n", err.msg);
    exit(1);
  }
  s.ctl = ml_spline_law_at(law, 0.0);
  ml_control_source src = {.at = ml_spline_law_at, .law = law};
  static mlt_x ds;
  memset(&ds, 0, sizeof ds);
  long n = lround(m->duration_s / m->step_s), k = 0;
  double c0 = thread_cpu_s();
  for (; k < n; k++) {
    ml_step_result r = D ? mlt_step(m, &s, law, D, &ds) : ml_step(m, &s, &src);
    if (r != ML_STEP_OK) break;
  }
  *steps += k;
  return thread_cpu_s() - c0;
}

int main(int argc, char **argv) {
  ml_init();
  const char *name = argc > 1 ? argv[1] : "paper-case2";
  int flights = argc > 2 ? atoi(argv[2]) : 20;
  static ml_model m;
  bench_model(&m, name);
  ml_error err;
  ml_spline_law law;
  double lim[3] = {m.ac.de_max_deg, m.ac.da_max_deg, m.ac.dr_max_deg};
  if (ml_spline_law_init(&law, 10, m.duration_s, lim, &err) != ML_OK) return 1;
  /* a gentle law near the trimmed glide: the flight stays inside the data */
  ml_state s0;
  if (ml_state_init(&m, &s0, &err) != ML_OK) return 1;
  for (int k = 0; k < 10; k++) {
    law.node[0][k] = s0.ctl.de + 0.5 * sin(k);
    law.node[1][k] = 1.0 * cos(0.7 * k);
    law.node[2][k] = 0.5 * sin(1.3 * k);
  }
  ml_spline_law_update(&law);
  static mlt_dirs D;
  if (mlt_dirs_basis(&D, &law)) return 1;
  for (int l = 0; l < MLT_W; l++) {
    D.ctl[l] = (l / 10) % 3;
    D.node[l] = l % 10;
    D.scale[l] = lim[D.ctl[l]];
  }
  long n_plain = 0, n_tan = 0;
  double c_plain = 0, c_tan = 0;
  for (int r = 0; r < 2 * flights; r++) { /* alternating, so both see the same load */
    if (r % 2)
      c_tan += fly(&m, &law, &D, &n_tan);
    else
      c_plain += fly(&m, &law, NULL, &n_plain);
  }
  double us_plain = 1e6 * c_plain / (double)n_plain, us_tan = 1e6 * c_tan / (double)n_tan;
  double ratio = us_tan / us_plain;
  printf("scenario %s, %d + %d flights of %ld steps, alternating\n", name, flights, flights,
         n_plain / flights);
  printf("ml_step:        %.3f us per step (per CPU second: %.3f M steps)\n", us_plain,
         1.0 / us_plain);
  printf("tangent flight: %.3f us per step, %d directions: %.2f flights' cost, %.2f directions "
         "per flight's cost\n",
         us_tan, (int)MLT_W, ratio, MLT_W / ratio);
  static const int nvs[2] = {10, 30};
  for (int i = 0; i < 2; i++) {
    int nb = (nvs[i] + MLT_W - 1) / MLT_W;
    printf("Jacobian and values at %d unknowns: finite differences %d + 1 flights, tangent %d "
           "(cost of %.1f)\n",
           nvs[i], nvs[i], nb, nb * ratio);
  }
  ml_spline_law_free(&law);
  return 0;
}
