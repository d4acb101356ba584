/* test_optimize.c: the spline-node control law, its file form, and the optimizer on problems
 * small enough to run under the sanitizers (the full paper cases: test_optimize_slow.c). */
#include <stdint.h>
#include <unistd.h>

#include "internal.h"
#include "opt_common.h"
#include "test.h"

/* ------------------------------------------------------------------ analytic problem */

/* maximize -sum (x_i - a_i)^2 subject to sum x_i = s and x_0 <= x0_max. Without the
 * inequality the optimum is x = a + (s - sum a)/n, which has x_0 = 0.4 > x0_max = 0.25, so the
 * inequality is active: x_0 = 0.25 and the others share the rest equally:
 * x = (0.25, -0.25, 0.05, 0.25). */
static const double k_a[4] = {0.5, -0.2, 0.1, 0.3};

static int quadratic(void *ctx, int thread, const double *x, double *out) {
  (void)thread;
  int *calls = ctx;
  __atomic_fetch_add(calls, 1, __ATOMIC_RELAXED);
  double f = 0, sum = 0;
  for (int i = 0; i < 4; i++) {
    f -= (x[i] - k_a[i]) * (x[i] - k_a[i]);
    sum += x[i];
  }
  out[0] = f;
  out[1] = sum - 0.3;
  out[2] = x[0] - 0.25;
  return 0;
}

/* A failure means the solver (SLSQP with the parallel finite differences of optimize.c) does
 * not find a known constrained optimum: every manoeuvre it reports would be suspect. */
TEST(analytic_optimum) {
  static const double expect[4] = {0.25, -0.25, 0.05, 0.25};
  for (int variant = 0; variant < 3; variant++) {
    ml_opt_options o;
    ml_opt_defaults(&o);
    o.threads = variant == 0 ? 1 : 2;
    o.central = variant == 2;
    o.max_evals = 200;
    double x[4] = {0, 0, 0, 0}, out[3];
    int calls = 0;
    long evals = 0;
    int code = mli_opt_maximize(quadratic, &calls, 4, 1, 1, &o, x, out, &evals);
    ENSURE(code > 0);
    for (int i = 0; i < 4; i++) ENSURE_NEAR(x[i], expect[i], 1e-5);
    ENSURE_NEAR(out[1], 0.0, 1e-7);
    ENSURE(out[2] <= 1e-7);
    ENSURE(evals == calls); /* every evaluation is counted, from every thread */
  }
}

/* ------------------------------------------------------------------ the control law */

/* A failure means the control law is not the natural cubic spline through its nodes within
 * the limits, i.e. the manoeuvre flown is not the one the optimizer describes. */
TEST(spline_law_shape) {
  ml_spline_law law;
  double lim[3] = {25, 20, 25};
  ml_error err;
  ENSURE(ml_spline_law_init(&law, 6, 10.0, lim, &err) == ML_OK);
  static const double de[6] = {2, -5, 24, 25, -3, 7};
  for (int k = 0; k < 6; k++) {
    law.node[0][k] = de[k];
    law.node[1][k] = 0.5 * k;
    law.node[2][k] = -1.0;
  }
  ml_spline_law_update(&law);
  ENSURE_NEAR(law.t[5], 10.0, 0);
  for (int k = 0; k < 6; k++) {
    ml_controls c = ml_spline_law_at(&law, law.t[k]);
    ENSURE_NEAR(c.de, de[k], 1e-12);
    ENSURE_NEAR(c.da, 0.5 * k, 1e-12);
    ENSURE_NEAR(c.dr, -1.0, 1e-12);
  }
  /* between 24 and 25 deg the spline overshoots the limit: the law is clipped there */
  double top = -1e9;
  for (double t = law.t[2]; t <= law.t[4]; t += 0.001)
    top = fmax(top, ml_spline_law_at(&law, t).de);
  ENSURE_NEAR(top, 25.0, 1e-12);
  /* natural end conditions: zero second derivative at both ends */
  double h = 1e-3;
  for (int end = 0; end < 2; end++) {
    double t0 = end ? 10.0 - 2 * h : 0.0;
    double f0 = ml_spline_law_at(&law, t0).de, f1 = ml_spline_law_at(&law, t0 + h).de,
           f2 = ml_spline_law_at(&law, t0 + 2 * h).de;
    double slope = fabs(f1 - f0) / h;
    ENSURE(fabs((f2 - 2 * f1 + f0) / (h * h)) < 0.02 * fmax(1.0, slope));
  }
  /* held beyond the ends */
  ENSURE_NEAR(ml_spline_law_at(&law, -1.0).de, de[0], 1e-12);
  ENSURE_NEAR(ml_spline_law_at(&law, 10.0 + 1e-9).de, de[5], 1e-12);
  ml_spline_law_free(&law);
}

/* A failure means a controls file does not give back the law bit for bit, so `sim
 * --controls` would not fly the optimizer's manoeuvre. */
TEST(controls_file_round_trip_bits) {
  ml_model *m = opt_load("paper-case2", 0.0);
  ENSURE(m);
  ml_spline_law law;
  ml_error err;
  double lim[3] = {m->ac.de_max_deg, m->ac.da_max_deg, m->ac.dr_max_deg};
  ENSURE(ml_spline_law_init(&law, 10, m->duration_s, lim, &err) == ML_OK);
  uint64_t seed = 7;
  for (int c = 0; c < 3; c++)
    for (int k = 0; k < 10; k++) {
      seed = seed * 6364136223846793005ull + 1442695040888963407ull;
      law.node[c][k] = (double)(seed >> 11) / 9007199254740992.0 * 10.0 - 5.0 + (c == 0) * 2;
    }
  ml_spline_law_update(&law);
  char path[] = "/tmp/ml_controls_XXXXXX";
  int fd = mkstemp(path);
  ENSURE(fd >= 0);
  FILE *f = fdopen(fd, "w");
  ENSURE(f);
  ENSURE(ml_spline_law_write(f, &law, "a test law\nsecond comment line", 0.05) == 0);
  fclose(f);
  ml_control_table tab;
  ml_status st = ml_control_table_load(&tab, path, &err);
  remove(path);
  ENSURE(st == ML_OK);
  ENSURE(tab.spline != NULL);
  ENSURE(tab.n > 100); /* the sampled rows for readers of the table */
  for (double t = -0.5; t < 10.6; t += 0.0025) {
    ml_controls a = ml_spline_law_at(&law, t), b = ml_control_table_at(&tab, t);
    ENSURE(a.de == b.de && a.da == b.da && a.dr == b.dr);
  }
  ml_control_source sa = {.at = ml_spline_law_at, .law = &law},
                    sb = {.at = ml_control_table_at, .law = &tab};
  ml_state s1, s2;
  ml_end end;
  ENSURE(ml_fly(m, &sa, &s1, NULL, NULL, &end, &err) == ML_OK && end == ML_END_DURATION);
  ENSURE(ml_fly(m, &sb, &s2, NULL, NULL, &end, &err) == ML_OK && end == ML_END_DURATION);
  ENSURE(ml_state_hash(&s1) == ml_state_hash(&s2));
  ml_control_table_free(&tab);
  ml_spline_law_free(&law);
  free(m);
}

/* A failure means a malformed node file is accepted or rejected without naming the line. */
TEST(controls_file_errors) {
  ml_control_table tab;
  ml_error err;
  static const struct {
    const char *text, *source, *where, *what;
  } bad[] = {
      {"# law = spline-nodes\nt_s,de_deg,da_deg,dr_deg\n0,1,0,0\n1,2,0,0\n", "few.csv", "few.csv",
       "at least 3"},
      {"# law = spline-nodes\nt_s,de_deg,da_deg,dr_deg\n0,1,0,0\n2,2,0,0\n1,0,0,0\n", "order.csv",
       "order.csv:5", "increase"},
      {"# law = spline-nodes\nt_s,de_deg,da_deg,dr_deg\n0,1,0,0\n1,x,0,0\n2,0,0,0\n", "bad.csv",
       "bad.csv:4", "de_deg"},
  };
  for (size_t c = 0; c < sizeof bad / sizeof *bad; c++) {
    ENSURE(ml_control_table_parse(&tab, bad[c].text, bad[c].source, &err) == ML_EINPUT);
    if (!strstr(err.msg, bad[c].where) || !strstr(err.msg, bad[c].what))
      fprintf(stderr, "%s: '%s' lacks '%s' or '%s'\n", bad[c].source, err.msg, bad[c].where,
              bad[c].what);
    ENSURE(strstr(err.msg, bad[c].where) && strstr(err.msg, bad[c].what));
  }
  /* the plain table form still works alongside */
  const char *table = "t_s,de_deg,da_deg,dr_deg\n0,1,0,0\n1,3,0,0\n";
  ENSURE(ml_control_table_parse(&tab, table, "table.csv", &err) == ML_OK);
  ENSURE(tab.spline == NULL);
  ENSURE_NEAR(ml_control_table_at(&tab, 0.5).de, 2.0, 1e-15);
  ml_control_table_free(&tab);
}

/* ------------------------------------------------------------------ small optimal manoeuvres */

/* Case 1 (calm air, vertical plane) with 5 nodes. With M = 0, h_t = h + v^2/2g + ... can only
 * be spent (drag), at every instant; with M33 = m the optimum gains energy height at some
 * instant (the apparent-mass terms, docs/model.md section 6). A failure means the optimizer or the
 * energy accounting contradicts the paper's Case 1. */
TEST(case1_energy_height_small) {
  opt_case c[2];
  for (int i = 0; i < 2; i++) {
    ENSURE(opt_run_case(&c[i], "paper-case1", i == 0 ? 0.0 : 1.0, 5, 0, NULL) == 0);
    ENSURE(c[i].res.converged);
    ENSURE(c[i].res.max_residual < 1e-4);
    ENSURE(c[i].res.path_excess <= 1e-4);
  }
  ENSURE(c[0].max_ht_rise <= 1e-9);
  ENSURE(c[1].max_ht_rise > 1e-3);
  /* M = 0: the loss of h_t is the aerodynamic work (plus the rotational energy's change) */
  ENSURE_NEAR(c[0].ht_gain_budget, c[0].res.ht_gain_m, 1e-6);
  ENSURE_NEAR(c[1].ht_gain_budget, c[1].res.ht_gain_m, 1e-6);
  ENSURE(c[1].res.gain_m > c[0].res.gain_m);
}

/* An unreachable goal must end with converged = 0 and a message, and still give its best
 * attempt: a failure means a user is told of success, or gets nothing, when the goal cannot
 * be met. Final V = 120 m/s is unreachable: with |theta| <= 60 deg the airspeed grows at most
 * by g sin 60 deg = 8.5 m/s^2 (drag only slows), so V(10 s) < 95 m/s. (V = 50 m/s is not:
 * a 60-degree dive reaches it.) */
TEST(infeasible_goal) {
  const char *sets[] = {"goal.V_mps=120"};
  opt_case c;
  ENSURE(opt_run_case(&c, "paper-case1", 1.0, 4, 40, sets) == 0);
  ENSURE(!c.res.converged);
  ENSURE(c.res.max_residual > 10.0);
  ENSURE(strstr(c.res.message, "not converged") != NULL);
  ENSURE(c.res.n == 4 && isfinite(c.res.gain_m)); /* the best attempt is there */
}

/* A failure means optimize accepts a scenario without a goal or nonsense options silently. */
TEST(bad_input) {
  ml_model *m = opt_load("calm-glide", -1.0);
  ENSURE(m);
  ml_opt_options o;
  ml_opt_defaults(&o);
  ml_opt_result r;
  ml_error err;
  ENSURE(ml_optimize(m, &o, NULL, &r, &err) == ML_EINPUT);
  ENSURE(strstr(err.msg, "goal"));
  free(m);
  m = opt_load("paper-case1", 1.0);
  ENSURE(m);
  o.nodes = 2;
  ENSURE(ml_optimize(m, &o, NULL, &r, &err) == ML_EINPUT);
  ENSURE(strstr(err.msg, "nodes"));
  free(m);
}

/* A small case optimized, and its optimum a feasible, converged manoeuvre that gains more
 * than 5 m; fills c for the case's own checks. Returns 1 when all that holds. */
static int small_case_ok(opt_case *c, const char *name, double ratio, int nodes) {
  return opt_run_case(c, name, ratio, nodes, 0, NULL) == 0 && c->res.converged &&
         c->res.max_residual < 1e-4 && c->res.path_excess <= 1e-4 && c->res.gain_m > 5.0;
}

/* Cases 2 and 3 with 5 and 6 nodes per control (the full cases: test_optimize_slow.c). A
 * failure means the seeded search no longer finds a manoeuvre that uses the gust while
 * meeting the final conditions (a glide that misses the gust loses about 4 m). */
TEST(case2_small) {
  opt_case c;
  ENSURE(small_case_ok(&c, "paper-case2", 0.0, 5));
  ENSURE(c.max_updraft > 4.0);
}

/* 6 nodes: with 5 (and with 8) the local search from the seeds ends in a feasible optimum
 * that never reaches the band (+1.5 m), since trial flights beyond the aerodynamic data no
 * longer get sideslip for free; with 6 and with the paper's 10 it reaches it. */
TEST(case3_small) {
  opt_case c;
  ENSURE(small_case_ok(&c, "paper-case3", 1.0, 6));
  ENSURE(c.max_y > 10.0);
}

/* The finite differences are shared among threads, each on its own copy of the law: a
 * failure means the optimum depends on the number of threads (a race, or shared scratch). */
TEST(thread_count_independent) {
  ml_model *m = opt_load("paper-case1", 1.0);
  ENSURE(m);
  ml_opt_result r[2];
  ml_error err;
  for (int i = 0; i < 2; i++) {
    ml_opt_options o;
    ml_opt_defaults(&o);
    o.nodes = 5;
    o.threads = i + 1;
    ENSURE(ml_optimize(m, &o, NULL, &r[i], &err) == ML_OK);
  }
  ENSURE(memcmp(r[0].node, r[1].node, sizeof r[0].node) == 0);
  ENSURE(r[0].evaluations == r[1].evaluations);
  free(m);
}

/* ------------------------------------------------------------------ seeds flown together */

/* Paper Case 2's air with every other wind type added (a sharp-edged front, uniform wind, a
 * random field and a thermal), so the seeds' flights meet each. */
static ml_model *all_winds_case2(double ratio) {
  ml_model *m = opt_load("paper-case2", ratio);
  if (!m) return NULL;
  ml_wind_field *f = &m->wind[m->n_wind];
  memset(f, 0, 4 * sizeof *f);
  f[0].kind = ML_WIND_SHARP;
  f[0].axis = 1, f[0].start_m = 30.0, f[0].amplitude_mps = 1.0;
  f[1].kind = ML_WIND_UNIFORM;
  f[1].wind_ned[0] = 2.0, f[1].wind_ned[1] = -1.0;
  f[2].kind = ML_WIND_RANDOM;
  f[2].seed = 3, f[2].n_modes = 7, f[2].radius_m = 50.0, f[2].core_mps = 0.8;
  f[3].kind = ML_WIND_THERMAL;
  f[3].center_m[0] = 30.0, f[3].center_m[1] = 40.0, f[3].radius_m = 40.0, f[3].core_mps = 1.5;
  m->n_wind += 4;
  if (ml_wind_random_build(&f[2], NULL) != ML_OK || ml_model_finish(m, NULL) != ML_OK) {
    free(m);
    return NULL;
  }
  return m;
}

/* The seeds of a search and the values of their first flights, the pilots' flights and those
 * first flights flown together (as the search flies them) and each alone: the same bits. A
 * failure means a flight flown together in the batch is not the flight flown alone, so the
 * search from the seeds would no longer be the search of one flight at a time. */
TEST(seed_flights_together_bit_for_bit) {
  enum { NX = MLI_MAX_SEEDS * 3 * ML_LAW_MAX_NODES, NV = MLI_MAX_SEEDS * 2048 };
  static double x[2][NX], val[2][NV];
  ml_opt_options o;
  ml_opt_defaults(&o);
  const char *names[] = {"paper-case1", "paper-case2", "paper-case3", "all winds"};
  int turning = 0;
  for (int c = 0; c < 4; c++)
    for (int mzero = 0; mzero < 2; mzero++) {
      double ratio = mzero ? 0.0 : -1;
      ml_model *m = c < 3 ? opt_load(names[c], ratio) : all_winds_case2(ratio);
      ENSURE(m != NULL);
      int nv, n_out, ns[2];
      ENSURE(mli_opt_jacobian(m, &o, NULL, 0, NULL, NULL, &nv, &n_out) == 0);
      ENSURE(n_out <= 2048);
      for (int t = 0; t < 2; t++) ENSURE(mli_opt_seeds(m, &o, t, x[t], val[t], &ns[t]) == 0);
      free(m);
      turning += ns[0] > 1;
      if (ns[0] != ns[1] || memcmp(x[0], x[1], sizeof(double) * ns[0] * nv) != 0 ||
          memcmp(val[0], val[1], sizeof(double) * ns[0] * n_out) != 0)
        fprintf(stderr, "%s, M%s: the seeds flown together differ\n", names[c], mzero ? "0" : "");
      ENSURE(ns[0] == ns[1]);
      ENSURE(memcmp(x[0], x[1], sizeof(double) * ns[0] * nv) == 0);
      ENSURE(memcmp(val[0], val[1], sizeof(double) * ns[0] * n_out) == 0);
    }
  /* the cases that turn have the pilots' seeds (five in Case 2): those were compared */
  ENSURE(turning >= 4);
}

/* ------------------------------------------------------------------ differences flown together */

/* Where the optimizer takes finite differences (asked for: fd_only), a thread's flights are
 * flown together (ml_step_batch); the Jacobian, forward and central, against the one of the
 * same flights each flown alone: the same bits. A failure means the batched differences are
 * not the differences of the optimizer's own flights (a lane's law, start or sample mixed up,
 * or a flight of the batch that is not the flight alone). Paper Case 2's air with every wind
 * type (a sharp front among them, whose flights the batch steps alone at the crossing), and
 * Case 3 with the geometry's rotary damping, M = 0 and M, one node at its bound (the forward
 * difference steps inward there). */
TEST(fd_flights_together_bit_for_bit) {
  enum { NJ = 2048 * 3 * ML_LAW_MAX_NODES };
  static double jac[2][NJ], val[2][2048];
  const char *set[1] = {"aircraft.damping=geometry"};
  for (int c = 0; c < 2; c++)
    for (int mzero = 0; mzero < 2; mzero++) {
      double ratio = mzero ? 0.0 : -1;
      ml_model *m = c == 0 ? all_winds_case2(ratio) : opt_load_set("paper-case3", ratio, set);
      ENSURE(m != NULL);
      ml_opt_options o;
      ml_opt_defaults(&o);
      int nv, n_out;
      ENSURE(mli_opt_jacobian(m, &o, NULL, 0, NULL, NULL, &nv, &n_out) == 0);
      ENSURE(n_out <= 2048 && (size_t)n_out * nv <= NJ);
      double x[3 * ML_LAW_MAX_NODES];
      for (int j = 0; j < nv; j++) x[j] = j == 3 ? 1.0 : 0.3 * sin(1.0 + 7.0 * j + c); /* a bound */
      for (o.central = 0; o.central < 2; o.central++) {
        for (int t = 0; t < 2; t++)
          ENSURE(mli_opt_jacobian(m, &o, x, -t, val[t], jac[t], &nv, &n_out) == 0);
        ENSURE(memcmp(val[0], val[1], sizeof(double) * n_out) == 0);
        ENSURE(memcmp(jac[0], jac[1], sizeof(double) * n_out * nv) == 0);
      }
      free(m);
    }
}
