/* test_batch.c: flights stepped together (ml_step_batch) against the same flights stepped
 * alone (ml_step), bit for bit, over the built-in scenarios and every wind type, each
 * apparent-mass model, held controls and spline laws. A failure means the batched equations
 * of motion (src/sim/core/batch.c) no longer do the operations of dynamics.c and step.c in
 * their order: a change made to one and not to the other. */
#include <stdint.h>

#include "internal_core.h"
#include "microlift.h"
#include "sim_test.h"

/* eight lanes: a group and a short one; two lanes: five pairs and a single flight */
enum { N_FLIGHTS = 11, N_STEPS = 700 };

/* Fields the built-in scenarios do not have (uniform, random), with the others of
 * their kinds, the sharp front where the flights cross it. */
static const char k_all_winds[] = "[scenario]\nname = all-winds\nduration_s = 10\nstep_s = 0.005\n"
                                  "[aircraft]\nM33_over_m = 0.7\n"
                                  "[initial]\nh_m = 800\nV_mps = 18\npsi_deg = 20\ntrim = glide\n"
                                  "[wind a]\ntype = uniform\nnorth_mps = -3\neast_mps = 1.5\n"
                                  "updraft_mps = 0.4\n"
                                  "[wind b]\ntype = random\nseed = 7\nmodes = 9\n"
                                  "wavelength_m = 40\nrms_mps = 1.2\n"
                                  "[wind c]\ntype = sharp\naxis = x\nstart_m = 20\n"
                                  "amplitude_mps = 1.5\n"
                                  "[wind d]\ntype = sin2\naxis = y\nstart_m = -5\nwidth_m = 30\n"
                                  "amplitude_mps = 2\n"
                                  "[wind e]\ntype = thermal\nx_m = 40\ny_m = 10\nradius_m = 30\n"
                                  "core_mps = 2\n"
                                  "[wind f]\ntype = calm\n";

/* Flight i of a test: the model's initial state moved by i metres along x and y (so the
 * flights meet fronts on different steps), flown by law i (odd i: held controls). */
static void start_flight(const ml_model *m, int i, ml_state *s, ml_spline_law *law,
                         ml_control_source *src) {
  if (ml_state_init(m, s, NULL) != ML_OK) abort();
  s->x.r[0] += 3.0 * i;
  s->x.r[1] -= 1.5 * i;
  s->ctl.da = 0.4 * i;
  double lim[3] = {m->ac.de_max_deg, m->ac.da_max_deg, m->ac.dr_max_deg};
  if (ml_spline_law_init(law, 6, 4.0, lim, NULL) != ML_OK) abort();
  for (int c = 0; c < 3; c++)
    for (int k = 0; k < 6; k++)
      law->node[c][k] = c == 0 ? s->ctl.de + 1.5 * sin(k + i) : 12.0 * cos(2.0 * k + c + i);
  ml_spline_law_update(law);
  *src = (ml_control_source){.at = ml_spline_law_at, .law = law};
  if (i % 2 == 0) s->ctl = ml_spline_law_at(law, s->t);
}

/* Did the step from a to b cross the front of one of m's sharp gusts? */
static int crossed_front(const ml_model *m, const ml_state *a, const ml_state *b) {
  for (int k = 0; k < m->n_wind; k++) {
    const ml_wind_field *f = &m->wind[k];
    if (f->kind == ML_WIND_SHARP &&
        (a->x.r[f->axis] < f->start_m) != (b->x.r[f->axis] < f->start_m))
      return 1;
  }
  return 0;
}

/* Fly N_FLIGHTS flights of m batched (those still flying each step) and alone; returns the
 * first step where they differ (or -1); *fronts counts the steps that crossed a sharp front,
 * *outside those that left the aerodynamic data. */
static long compare_flights(const ml_model *m, mli_step_batch_fn *batch, int *fronts,
                            int *outside) {
  ml_state alone[N_FLIGHTS], together[N_FLIGHTS];
  ml_spline_law law[N_FLIGHTS];
  ml_control_source src[N_FLIGHTS];
  for (int i = 0; i < N_FLIGHTS; i++) {
    start_flight(m, i, &alone[i], &law[i], &src[i]);
    together[i] = alone[i];
  }
  long differ = -1;
  int done[N_FLIGHTS] = {0};
  for (long k = 0; k < N_STEPS && differ < 0; k++) {
    ml_state *ps[N_FLIGHTS];
    const ml_control_source *pc[N_FLIGHTS];
    int live[N_FLIGHTS], n = 0;
    for (int i = 0; i < N_FLIGHTS; i++)
      if (!done[i]) {
        live[n] = i;
        ps[n] = &together[i];
        pc[n] = i % 2 == 0 ? &src[i] : NULL;
        n++;
      }
    if (n == 0) break;
    ml_step_result rb[N_FLIGHTS];
    batch(m, n, ps, pc, rb);
    for (int j = 0; j < n; j++) {
      int i = live[j];
      ml_state before = alone[i];
      ml_step_result ra = ml_step(m, &alone[i], pc[j]);
      *fronts += crossed_front(m, &before, &alone[i]);
      *outside += alone[i].out_of_table;
      if (ra != rb[j] || ml_state_hash(&alone[i]) != ml_state_hash(&together[i]) ||
          alone[i].out_of_table != together[i].out_of_table || alone[i].steps != together[i].steps)
        differ = k;
      if (ra != ML_STEP_OK) done[i] = 1;
    }
  }
  for (int i = 0; i < N_FLIGHTS; i++) ml_spline_law_free(&law[i]);
  return differ;
}

/* Every model of the scenario: the three apparent-mass models (with its M, or M = 0). A
 * kirchhoff model may have no trimmed glide to start from (its Munk moment beyond the
 * elevator's range, docs/model.md 3.8): that model of that scenario is left out; every
 * other failure to start is a failure. The kirchhoff flights flown are counted. */
static void check_scenario(ml_model *m, const char *name, mli_step_batch_fn *batch, int *fronts,
                           int *outside, int *kirchhoff_flown) {
  for (int a = ML_AMM_TRANSLATIONAL; a <= ML_AMM_KIRCHHOFF; a++) {
    m->ac.apparent_mass_model = (ml_apparent_mass_model)a;
    if (ml_model_finish(m, NULL) != ML_OK) abort();
    ml_state s0;
    if (ml_state_init(m, &s0, NULL) != ML_OK) {
      ENSURE(a == ML_AMM_KIRCHHOFF);
      continue;
    }
    if (a == ML_AMM_KIRCHHOFF) (*kirchhoff_flown)++;
    long k = compare_flights(m, batch, fronts, outside);
    if (k >= 0)
      fprintf(stderr, "%s, %s model: batched flights differ at step %ld\n", name,
              ml_apparent_mass_model_name(m->ac.apparent_mass_model), k);
    ENSURE(k < 0);
  }
}

/* All scenarios and every wind type through one copy of the batch. */
static void check_copy(mli_step_batch_fn *batch, const char *copy) {
  static ml_model m;
  int fronts = 0, outside = 0, kirchhoff = 0;
  for (const char *const *name = ml_builtin_scenario_names(); *name; name++) {
    if (ml_model_load(&m, *name, NULL, 0, NULL) != ML_OK) abort();
    check_scenario(&m, *name, batch, &fronts, &outside, &kirchhoff);
    if (ml_test_failures) return;
  }
  model_from(&m, k_all_winds);
  int fronts_here = 0;
  int kirchhoff_here = 0;
  check_scenario(&m, "all-winds", batch, &fronts_here, &outside, &kirchhoff_here);
  /* the test flew through the sharp fronts (the flights stepped alone there), beyond the
   * data (the envelope's lanes), and the kirchhoff model in every wind type (all-winds) and
   * in some built-in scenarios */
  ENSURE(fronts_here > 0 && fronts > 0 && outside > 0);
  ENSURE(kirchhoff_here == 1 && kirchhoff > 0);
  fprintf(stderr, "%s: kirchhoff flown in %d built-in scenarios (the others have no glide trim)\n",
          copy, kirchhoff);
}

/* ml_step_batch as users call it (eight lanes, four, or two for one or two flights), and
 * each of its copies on its own: the compiler's baseline, the pairs, AVX2 and AVX-512 where
 * this processor has them. */
TEST(batch_matches_single_steps_bit_for_bit) {
  check_copy(ml_step_batch, "ml_step_batch");
  check_copy(ml_step_batch_base, "baseline, eight lanes");
  check_copy(ml_step_batch_pair, "two lanes");
#if defined(__x86_64__)
  if (__builtin_cpu_supports("avx2")) check_copy(ml_step_batch_avx2, "AVX2, four lanes");
  if (__builtin_cpu_supports("avx512f")) check_copy(ml_step_batch_wide, "AVX-512, eight lanes");
#endif
}

/* ml_step's baseline and AVX2 copies (step.c, step_avx2.c), flight by flight, in the shape of
 * a batch: on a processor with AVX2 or AVX-512 ml_step takes the widest copy, so this compares
 * the others with it over the same flights. A failure means the copies no longer do the same
 * operations in the same order (a compiler fusing or reordering in one of them, or code that
 * differs between them). */
static void baseline_steps(const ml_model *m, int n, ml_state *const s[],
                           const ml_control_source *const src[], ml_step_result res[]) {
  for (int i = 0; i < n; i++) res[i] = ml_step_base(m, s[i], src ? src[i] : NULL);
}

#if defined(__x86_64__)
static void avx2_steps(const ml_model *m, int n, ml_state *const s[],
                       const ml_control_source *const src[], ml_step_result res[]) {
  for (int i = 0; i < n; i++) res[i] = ml_step_avx2(m, s[i], src ? src[i] : NULL);
}
#endif

TEST(step_copies_match_bit_for_bit) {
#if defined(__x86_64__)
  if (!__builtin_cpu_supports("avx2")) {
    SKIP("this processor runs only the baseline copy of ml_step");
    return;
  }
  check_copy(baseline_steps, "ml_step's baseline copy");
  if (__builtin_cpu_supports("avx512f")) check_copy(avx2_steps, "ml_step's AVX2 copy");
#else
  SKIP("ml_step has one copy here");
#endif
}

/* The batch of one flight, and a batch whose flights are at different times, are the
 * flights themselves (the lanes past the group's end must not leak into it). */
TEST(batch_of_one_and_staggered_times) {
  static ml_model m;
  if (ml_model_load(&m, "gust-practice", NULL, 0, NULL) != ML_OK) abort();
  ml_state a, b[3], c[3];
  ml_spline_law law[3];
  ml_control_source src[3];
  for (int i = 0; i < 3; i++) {
    start_flight(&m, 2 * i, &b[i], &law[i], &src[i]);
    for (int k = 0; k < 37 * i; k++) ml_step(&m, &b[i], &src[i]);
    c[i] = b[i];
  }
  a = b[0];
  ml_state *pa = &a;
  ml_step_result r;
  const ml_control_source *pc = &src[0];
  ml_step_batch(&m, 1, &pa, &pc, &r);
  ml_step(&m, &c[0], &src[0]);
  ENSURE(r == ML_STEP_OK && ml_state_hash(&a) == ml_state_hash(&c[0]));
  c[0] = b[0];
  ml_state *pb[3] = {&b[0], &b[1], &b[2]};
  const ml_control_source *ps[3] = {&src[0], &src[1], &src[2]};
  ml_step_result rb[3];
  for (int k = 0; k < 50; k++) {
    ml_step_batch(&m, 3, pb, ps, rb);
    for (int i = 0; i < 3; i++) {
      ENSURE(ml_step(&m, &c[i], &src[i]) == rb[i]);
      ENSURE(ml_state_hash(&c[i]) == ml_state_hash(&b[i]));
    }
  }
  for (int i = 0; i < 3; i++) ml_spline_law_free(&law[i]);
}
