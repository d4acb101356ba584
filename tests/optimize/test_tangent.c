/* test_tangent.c: the optimizer's exact gradients (tangent.c) against central differences of
 * whole flights, and the tangent flight's own flight against ml_step's. */
#include <stdint.h>

#include "internal.h"
#include "opt_common.h"
#include "test.h"

static double uniform(uint64_t *s) {
  /* splitmix64 to [-1, 1): deterministic node vectors */
  uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return (double)(z >> 11) * (1.0 / 9007199254740992.0) * 2.0 - 1.0;
}

/* Did the flight of law x on m (scaled nodes, n per control) leave the aerodynamic data? */
static int leaves_data(const ml_model *m, int n, int nctl, const double *x) {
  ml_spline_law law;
  double lim[3] = {m->ac.de_max_deg, m->ac.da_max_deg, m->ac.dr_max_deg};
  ml_error err;
  if (ml_spline_law_init(&law, n, m->duration_s, lim, &err) != ML_OK) return -1;
  for (int c = 0; c < nctl; c++)
    for (int k = 0; k < n; k++) law.node[c][k] = x[c * n + k] * lim[c];
  ml_spline_law_update(&law);
  ml_control_source src = {.at = ml_spline_law_at, .law = &law};
  ml_state s;
  int out = 0;
  if (ml_state_init(m, &s, &err) == ML_OK) {
    s.ctl = ml_spline_law_at(&law, 0.0);
    long steps = lround(m->duration_s / m->step_s);
    for (long k = 0; k < steps && ml_step(m, &s, &src) == ML_STEP_OK; k++) out |= s.out_of_table;
  }
  ml_spline_law_free(&law);
  return out;
}

/* The largest difference between the exact and the central-difference Jacobians of the
 * problem on m at a random x of amplitude amp, relative to each row's largest entry; *outside:
 * the flight left the data. Returns -1 on failure to evaluate.
 *
 * A central difference errs by its truncation (~h^2) and by the flight's rounding noise over
 * h; where a path maximum changes its sample, or a stage crosses the data's edge, within the
 * step h, by that kink. Which wins depends on the flight (the Kirchhoff model's Munk moment is
 * unstable: its flights amplify rounding), so each row is compared with the differences at
 * three steps a decade apart and the closest counts: a wrong term of the tangent differs from
 * all three. */
static double worst_row_error(const ml_model *m, uint64_t *rng, double amp, int *outside) {
  static const double steps[3] = {1e-4, 1e-5, 1e-6};
  ml_opt_options o;
  ml_opt_defaults(&o);
  o.central = 1;
  int nv, n_out;
  if (mli_opt_jacobian(m, &o, NULL, 1, NULL, NULL, &nv, &n_out)) return -1;
  double x[3 * ML_LAW_MAX_NODES];
  for (int i = 0; i < nv; i++) x[i] = amp * uniform(rng);
  double *v1 = malloc(sizeof(double) * (size_t)n_out), *v2 = malloc(sizeof(double) * (size_t)n_out);
  double *J1 = malloc(sizeof(double) * (size_t)(n_out * nv));
  double *J2 = malloc(sizeof(double) * (size_t)(n_out * nv));
  double *row = calloc((size_t)n_out, sizeof(double));
  double worst = -1;
  if (v1 && v2 && J1 && J2 && row && mli_opt_jacobian(m, &o, x, 1, v1, J1, &nv, &n_out) == 0) {
    for (int i = 0; i < n_out; i++) row[i] = INFINITY;
    for (int k = 0; k < 3; k++) {
      o.fd_step = steps[k];
      if (mli_opt_jacobian(m, &o, x, 0, v2, J2, &nv, &n_out)) break;
      for (int i = 0; i < n_out; i++) {
        double big = 0, diff = 0;
        for (int j = 0; j < nv; j++) {
          big = fmax(big, fabs(J2[i * nv + j]));
          diff = fmax(diff, fabs(J1[i * nv + j] - J2[i * nv + j]));
        }
        if (v1[i] != v2[i]) diff = INFINITY; /* the same flight gives the values */
        row[i] = fmin(row[i], big > 0 ? diff / big : diff > 0 ? INFINITY : 0.0);
      }
      worst = 0;
    }
    for (int i = 0; i < n_out && worst >= 0; i++) worst = fmax(worst, row[i]);
    *outside =
        leaves_data(m, nv / (m->goal.vertical_plane ? 1 : 3), m->goal.vertical_plane ? 1 : 3, x);
  }
  free(v1);
  free(v2);
  free(J1);
  free(J2);
  free(row);
  return worst;
}

/* A failure means the optimizer's gradients are not the derivatives of the flights it flies
 * (a term of the equations, the spline law, its clipping or the envelope's blend
 * differentiated wrongly): SLSQP would then converge slowly, or stop short of the optimum.
 * Each paper case, M = 0 and M (M33 = m; Kirchhoff: m / 10) under each apparent-mass model, at
 * random node vectors, one of them wild enough to leave the data (the envelope's blend). */
TEST(tangent_matches_central_differences) {
  static const char *const cases[] = {"paper-case1", "paper-case2", "paper-case3"};
  static const char *const models[] = {"aircraft.apparent_mass_model=translational",
                                       "aircraft.apparent_mass_model=paper",
                                       "aircraft.apparent_mass_model=kirchhoff"};
  uint64_t rng = 18;
  int went_outside = 0;
  for (int c = 0; c < 3; c++)
    for (int k = 0; k < 4; k++) {
      const char *set[1] = {models[k == 0 ? 1 : k - 1]};
      /* the Kirchhoff model's Munk moment leaves no glide trim at M33 = m (the elevator
       * cannot hold it, docs/model.md 3.8): its flights start from one at M33 = m / 10 */
      double ratio = k == 0 ? 0.0 : k == 3 ? 0.1 : 1.0;
      ml_model *m = opt_load_set(cases[c], ratio, set);
      ENSURE(m != NULL);
      for (int trial = 0; trial < 2; trial++) {
        int outside = 0;
        double amp = trial == 0 ? 0.1 : 0.2;
        double e = worst_row_error(m, &rng, amp, &outside);
        printf("%s %s M33/m %.1f amplitude %.1f: worst row error %.2e%s\n", cases[c], set[0], ratio,
               amp, e, outside ? " (left the data)" : "");
        ENSURE(e >= 0 && e <= 1e-6);
        went_outside |= outside;
      }
      free(m);
    }
  ENSURE(went_outside); /* the envelope's tangent was checked too */
}

/* A failure means a tangent flight does not fly the flight ml_step flies (its values and its
 * derivatives would belong to another flight). */
TEST(tangent_flight_is_the_flight) {
  ml_model *m = opt_load("paper-case2", -1);
  ENSURE(m != NULL);
  ml_spline_law law;
  double lim[3] = {m->ac.de_max_deg, m->ac.da_max_deg, m->ac.dr_max_deg};
  ml_error err;
  ENSURE(ml_spline_law_init(&law, 10, m->duration_s, lim, &err) == ML_OK);
  uint64_t rng = 7;
  for (int c = 0; c < 3; c++)
    for (int k = 0; k < 10; k++) law.node[c][k] = 0.4 * lim[c] * uniform(&rng);
  ml_spline_law_update(&law);
  mlt_dirs *D = malloc(sizeof *D);
  ENSURE(D && mlt_dirs_basis(D, &law) == 0);
  for (int l = 0; l < MLT_W; l++) {
    D->ctl[l] = l < 10 ? 0 : -1;
    D->node[l] = l % 10;
    D->scale[l] = 1.0;
  }
  ml_control_source src = {.at = ml_spline_law_at, .law = &law};
  ml_state a, b;
  ENSURE(ml_state_init(m, &a, &err) == ML_OK);
  a.ctl = ml_spline_law_at(&law, 0.0);
  b = a;
  mlt_x ds;
  memset(&ds, 0, sizeof ds);
  for (int k = 0; k < 2000; k++) {
    ml_step_result ra = ml_step(m, &a, &src), rb = mlt_step(m, &b, &law, D, &ds);
    ENSURE(ra == rb);
    ENSURE(ml_state_hash(&a) == ml_state_hash(&b));
    if (ra != ML_STEP_OK) break;
  }
  ENSURE(mlt_unsupported(m) == NULL);
  free(D);
  ml_spline_law_free(&law);
  free(m);
  /* a sharp-edged gust splits steps: its flights fall back to finite differences */
  m = opt_load("sharp-gust", -1);
  ENSURE(m != NULL);
  ENSURE(mlt_unsupported(m) != NULL);
  free(m);
}
