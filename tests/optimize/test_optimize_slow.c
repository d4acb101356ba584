/* test_optimize_slow.c: the paper's Cases 1-3 (docs/model.md section 9) in full: 10 nodes per
 * control, both M = 0 and M33 = m. Too slow under the sanitizers (label nosanitize); the small
 * variants in test_optimize.c run there. */
#include "opt_common.h"
#include "test.h"

/* Each run must converge and meet its final conditions and path limits: a failure means
 * `microlift optimize paper-caseN` reports a manoeuvre that does not do what the goal asks. */
static void check_case(const char *name, int nodes, opt_case c[2]) {
  for (int i = 0; i < 2; i++) {
    ENSURE(opt_run_case(&c[i], name, (double)i, nodes, 0, NULL) == 0);
    ENSURE(c[i].res.converged);
    ENSURE(c[i].res.max_residual < 1e-4);
    ENSURE(c[i].res.path_excess <= 1e-4);
    /* the energy budget closes on the optimum */
    ENSURE_NEAR(c[i].ht_gain_budget, c[i].res.ht_gain_m, 1e-6);
  }
}

/* Case 1: the pull-up gains energy height with M != 0 only (docs/model.md section 6) and ends
 * higher. */
TEST(paper_case1) {
  opt_case c[2];
  check_case("paper-case1", 10, c);
  if (ml_test_failures) return;
  ENSURE(c[0].max_ht_rise <= 1e-9);
  ENSURE(c[1].max_ht_rise > 1e-3);
  ENSURE(c[1].res.gain_m > c[0].res.gain_m);
}

/* Cases 2 and 3 on both models: the optimum meets an updraft stronger than min_updraft_mps
 * and gains more than 5 m; with min_y_m not NaN, its track also reaches beyond y = min_y_m. */
static void check_gust_case(const char *name, int nodes, double min_updraft_mps, double min_y_m) {
  opt_case c[2];
  check_case(name, nodes, c);
  if (ml_test_failures) return;
  for (int i = 0; i < 2; i++) {
    if (!isnan(min_y_m)) ENSURE(c[i].max_y > min_y_m);
    ENSURE(c[i].max_updraft > min_updraft_mps);
    ENSURE(c[i].res.gain_m > 5.0);
  }
}

/* Case 2: the optimum turns onto the gust crest: it meets more than 4 of the 5 m/s and gains
 * altitude, which a glide that misses the gust (about -4 m) never does. */
TEST(paper_case2) { check_gust_case("paper-case2", 10, 4.0, NAN); }

/* Case 3: the local search from the trimmed glide stays outside the band (y < 0); the
 * seeded search must sidestep into it and gain altitude there. */
TEST(paper_case3) { check_gust_case("paper-case3", 10, 2.0, 10.0); }

/* Case 3 with 5 and with 8 nodes per control: the seeds that turn are fitted to the pilot's
 * controls over the whole flight, so a coarser or finer law starts from a turn it can fly.
 * A failure means the seeding again depends on the node count: with the pilot's controls
 * sampled at the nodes, both ended on the glide beside the band (about -4 m). */
TEST(paper_case3_5_and_8_nodes) {
  check_gust_case("paper-case3", 5, 2.0, 10.0);
  check_gust_case("paper-case3", 8, 2.0, 10.0);
}

/* Case 3, 5 nodes, M33 = m, asked from the seeds at starts a few rounding units of the flight
 * apart (h(0) moved by 1e-6, -1e-5 and 1e-4 m): each ends in the band with one gain. Searched
 * from its own seeds, the M run ended at +19.92, +19.26 and +1.38 m (beside the band) at these
 * starts; a failure means the optimum found rests again on the last bits of the flights. */
TEST(paper_case3_5_nodes_robust_to_its_start) {
  static const char *const starts[] = {"initial.h_m=1000.000001", "initial.h_m=999.99999",
                                       "initial.h_m=1000.0001"};
  double first = NAN;
  for (int i = 0; i < 3; i++) {
    opt_case c;
    ENSURE(opt_run_case(&c, "paper-case3", 1.0, 5, 0, &starts[i]) == 0);
    ENSURE(c.res.converged && c.res.max_residual < 1e-4 && c.res.path_excess <= 1e-4);
    ENSURE(c.max_y > 10.0);
    if (i == 0) first = c.res.gain_m;
    ENSURE_NEAR(c.res.gain_m, first, 1e-3);
  }
}

/* Case 2 in the translational model with M33 = m/2, continued from the M = 0 optimum as
 * `optimize` continues it: that single search met the conditions to 2e-6 and ran out of its
 * 400 evaluations creeping along an active path limit. The optimizer searches afresh from
 * such a stalled point; a failure means the run again ends "not converged" at its budget
 * (or it ended on another optimum than the seeded search finds). */
TEST(case2_translational_continuation_converges) {
  const char *sets[] = {"aircraft.apparent_mass_model=translational"};
  ml_model *m0 = opt_load_set("paper-case2", 0.0, sets),
           *m = opt_load_set("paper-case2", 0.5, sets);
  ENSURE(m0 && m);
  if (!m0 || !m) {
    free(m0);
    free(m);
    return;
  }
  ml_opt_options o;
  ml_opt_defaults(&o);
  ml_opt_result r0, r, seeded;
  ml_error err;
  ENSURE(ml_optimize(m0, &o, NULL, &r0, &err) == ML_OK);
  ENSURE(r0.converged);
  ENSURE(ml_optimize(m, &o, &r0, &r, &err) == ML_OK);
  fprintf(stderr, "continued: gain %.4f m, residual %.2e, code %d: %s\n", r.gain_m, r.max_residual,
          r.nlopt_code, r.message);
  ENSURE(r.converged);
  ENSURE(r.max_residual < 1e-4);
  ENSURE(r.path_excess <= 1e-4);
  ENSURE(r.nlopt_code != 5); /* NLOPT_MAXEVAL_REACHED */
  /* the other route to the same optimum: the seeded search without the continuation (it
   * converges there); the two must agree on the altitude gained to a millimetre */
  ENSURE(ml_optimize(m, &o, NULL, &seeded, &err) == ML_OK);
  ENSURE(seeded.converged);
  ENSURE_NEAR(r.gain_m, seeded.gain_m, 1e-3);
  free(m0);
  free(m);
}
