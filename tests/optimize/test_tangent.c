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

/* What the flight of law x on m (scaled nodes, n per control) met: LEFT_DATA if it left the
 * aerodynamic data, LEFT_ROTARY if alpha at a step's end left the geometry's rotary table
 * (where its derivatives fade into the zero-lift ones), CROSSED if it crossed a sharp gust's
 * front, GRAZED if it crossed one at under 5 % of the airspeed across it (where the jump
 * takes that bound); -1 on error. */
enum { LEFT_DATA = 1, LEFT_ROTARY = 2, CROSSED = 4, GRAZED = 8 };
static int flight_meets(const ml_model *m, int n, int nctl, const double *x) {
  ml_spline_law law;
  double lim[3] = {m->ac.de_max_deg, m->ac.da_max_deg, m->ac.dr_max_deg};
  ml_error err;
  if (ml_spline_law_init(&law, n, m->duration_s, lim, &err) != ML_OK) return -1;
  for (int c = 0; c < nctl; c++)
    for (int k = 0; k < n; k++) law.node[c][k] = x[c * n + k] * lim[c];
  ml_spline_law_update(&law);
  ml_control_source src = {.at = ml_spline_law_at, .law = &law};
  const ml_rotary *rt = &m->ac.rotary;
  const ml_wind_field *front = NULL;
  for (int k = 0; k < m->n_wind; k++)
    if (m->wind[k].kind == ML_WIND_SHARP) front = &m->wind[k];
  ml_state s;
  int out = 0;
  if (ml_state_init(m, &s, &err) == ML_OK) {
    s.ctl = ml_spline_law_at(&law, 0.0);
    long steps = lround(m->duration_s / m->step_s);
    for (long k = 0; k < steps; k++) {
      double before = front ? s.x.r[front->axis] - front->start_m : 0.0;
      mli_angles a;
      mli_flight_angles(m, &s, &a);
      double L[3][3], ve[3];
      mlu_quat_to_dcm(s.x.quat, L);
      mlu_mat_t_vec(L, s.x.v, ve);
      if (ml_step(m, &s, &src) != ML_STEP_OK) break;
      if (front && (before < 0.0) != (s.x.r[front->axis] - front->start_m < 0.0))
        out |= fabs(ve[front->axis]) < 0.05 * a.V ? CROSSED | GRAZED : CROSSED;
      if (s.out_of_table) out |= LEFT_DATA;
      mli_flight_angles(m, &s, &a);
      double deg = a.alpha * (180.0 / M_PI);
      if (rt->built && (deg < rt->alpha_deg[0] || deg > rt->alpha_deg[ML_RD_NA - 1]))
        out |= LEFT_ROTARY;
    }
  }
  ml_spline_law_free(&law);
  return out;
}

/* The largest difference between the exact and the central-difference Jacobians of the
 * problem on m at a random x of amplitude amp, relative to each row's largest entry; *outside:
 * what the flight met (LEFT_*). Returns -1 on failure to evaluate.
 *
 * A central difference errs by its truncation (~h^2) and by the flight's rounding noise over
 * h; where a path maximum changes its sample, or a stage crosses the data's edge (or the
 * rotary table's), within the step h, by that kink. Which wins depends on the flight and on
 * the direction (each column is the difference of its own two flights: one direction's pair
 * crosses a kink where the others' do not; the Kirchhoff model's Munk moment is unstable:
 * its flights amplify rounding), so each entry is compared with the differences at four
 * steps, half a decade apart where truncation and noise meet, and the closest counts: a
 * wrong term of the tangent differs from all four. */
static double worst_row_error(const ml_model *m, uint64_t *rng, double amp, int *outside) {
  static const double steps[4] = {1e-4, 3e-5, 1e-5, 1e-6};
  ml_opt_options o;
  ml_opt_defaults(&o);
  o.central = 1;
  int nv, n_out;
  if (mli_opt_jacobian(m, &o, NULL, 1, NULL, NULL, &nv, &n_out)) return -1;
  double x[3 * ML_LAW_MAX_NODES];
  for (int i = 0; i < nv; i++) x[i] = amp * uniform(rng);
  const size_t nj = (size_t)(n_out * nv);
  double *v1 = malloc(sizeof(double) * (size_t)n_out), *v2 = malloc(sizeof(double) * (size_t)n_out);
  double *J1 = malloc(sizeof(double) * nj), *J2 = malloc(sizeof(double) * nj);
  double *diff = malloc(sizeof(double) * nj), *big = calloc((size_t)n_out, sizeof(double));
  double worst = -1;
  if (v1 && v2 && J1 && J2 && diff && big &&
      mli_opt_jacobian(m, &o, x, 1, v1, J1, &nv, &n_out) == 0) {
    for (size_t e = 0; e < nj; e++) diff[e] = INFINITY;
    for (int k = 0; k < 4; k++) {
      o.fd_step = steps[k];
      if (mli_opt_jacobian(m, &o, x, 0, v2, J2, &nv, &n_out)) break;
      for (int i = 0; i < n_out; i++)
        for (int j = 0; j < nv; j++) {
          size_t e = (size_t)(i * nv + j);
          big[i] = fmax(big[i], fmax(fabs(J1[e]), fabs(J2[e])));
          /* the same flight gives the values */
          diff[e] = v1[i] != v2[i] ? INFINITY : fmin(diff[e], fabs(J1[e] - J2[e]));
        }
      worst = 0;
    }
    for (int i = 0; i < n_out && worst >= 0; i++)
      for (int j = 0; j < nv; j++) {
        double d = diff[i * nv + j];
        worst = fmax(worst, big[i] > 0 ? d / big[i] : d > 0 ? INFINITY : 0.0);
      }
    *outside =
        flight_meets(m, nv / (m->goal.vertical_plane ? 1 : 3), m->goal.vertical_plane ? 1 : 3, x);
  }
  free(v1);
  free(v2);
  free(J1);
  free(J2);
  free(diff);
  free(big);
  return worst;
}

/* The cases (each a scenario's name, or its text) under each apparent-mass model, M = 0 and
 * M (M33 = m; Kirchhoff: m / 10), with extra (NULL or one more "--set" override), two random
 * node vectors each (amplitudes 0.1 and amp2 of the limits), all within 1e-6 of central
 * differences; returns the flags of what the flights met (flight_meets; -1: a check
 * failed). */
static int check_cases(const char *const *cases, int n_cases, const char *extra, double amp2,
                       uint64_t *rng) {
  static const char *const models[] = {"aircraft.apparent_mass_model=translational",
                                       "aircraft.apparent_mass_model=paper",
                                       "aircraft.apparent_mass_model=kirchhoff"};
  int met = 0;
  for (int c = 0; c < n_cases; c++)
    for (int k = 0; k < 4; k++) {
      const char *set[2] = {models[k == 0 ? 1 : k - 1], extra};
      /* the Kirchhoff model's Munk moment leaves no glide trim at M33 = m (the elevator
       * cannot hold it, docs/model.md 3.8): its flights start from one at M33 = m / 10 */
      double ratio = k == 0 ? 0.0 : k == 3 ? 0.1 : 1.0;
      ml_model *m = opt_load_sets(cases[c], ratio, set, extra ? 2 : 1);
      if (!m) return -1;
      for (int trial = 0; trial < 2; trial++) {
        int met1 = 0;
        double amp = trial == 0 ? 0.1 : amp2;
        double e = worst_row_error(m, rng, amp, &met1);
        printf("%s %s%s%s M33/m %.1f amplitude %.1f: worst row error %.2e%s%s%s\n", m->name, set[0],
               extra ? " " : "", extra ? extra : "", ratio, amp, e,
               met1 & LEFT_DATA ? " (left the data)" : "",
               met1 & LEFT_ROTARY ? " (left the rotary table)" : "",
               met1 & GRAZED    ? " (grazed the front)"
               : met1 & CROSSED ? " (crossed the front)"
                                : "");
        if (!(e >= 0 && e <= 1e-6) || met1 < 0) {
          free(m);
          return -1;
        }
        met |= met1;
      }
      free(m);
    }
  return met;
}

static const char *const paper_cases[] = {"paper-case1", "paper-case2", "paper-case3"};

/* A failure means the optimizer's gradients are not the derivatives of the flights it flies
 * (a term of the equations, the spline law, its clipping or the envelope's blend
 * differentiated wrongly): SLSQP would then converge slowly, or stop short of the optimum.
 * Each paper case, M = 0 and M under each apparent-mass model, at random node vectors, one
 * of them wild enough to leave the data (the envelope's blend). */
TEST(tangent_matches_central_differences) {
  uint64_t rng = 18;
  int met = check_cases(paper_cases, 3, NULL, 0.2, &rng);
  ENSURE(met >= 0);
  ENSURE(met & LEFT_DATA); /* the envelope's tangent was checked too */
}

/* A failure means the tangent of the geometry's rotary damping (the spline of the
 * derivatives in alpha, chained with the rates over V, and its fade beyond the table) is not
 * the derivative of the flights: the optimizer's gradients of the lessons' and the
 * gust-practice's aircraft would be wrong. The paper cases flown with the geometry's
 * derivatives instead of their constants, one node vector per flight wild enough that alpha
 * leaves the table (the fade). */
TEST(tangent_geometry_damping_matches_central_differences) {
  ml_model *m =
      opt_load_sets("paper-case2", -1, (const char *const[]){"aircraft.damping=geometry"}, 1);
  ENSURE(m != NULL);
  ENSURE(m->ac.rotary.built && m->ac.damping_source == ML_DAMPING_GEOMETRY);
  free(m);
  uint64_t rng = 19;
  int met = check_cases(paper_cases, 3, "aircraft.damping=geometry", 0.3, &rng);
  ENSURE(met >= 0);
  ENSURE(met & LEFT_ROTARY); /* the fade's tangent was checked too */
}

/* Two sharp-edged gusts with the paper cases' kind of goal, 4 s: a front 20 m ahead crossed
 * square on at 15 m/s, and one 0.3 m aside crossed at 2 deg, under the jump's bound on the
 * speed across the front (5 % of V); the aircraft's own (geometry) rotary damping. */
#define SHARP_CASE(NAME, PSI, START)                                                               \
  "[scenario]\nname = " NAME "\nduration_s = 4\nstep_s = 0.005\n[aircraft]\nmodel = ash26e\n"      \
  "[initial]\nx_m = 0\ny_m = 0\nh_m = 1000\nV_mps = 15\npsi_deg = " PSI "\ntrim = glide\n"         \
  "[wind step]\ntype = sharp\naxis = x\nstart_m = " START "\namplitude_mps = 2\n"                  \
  "[goal]\nobjective = max_altitude\nV_mps = 15\nbeta_deg = 0\nphi_deg = 0\npsi_deg = " PSI        \
  "\np_dps = 0\nq_dps = 0\nr_dps = 0\n"
static const char *const sharp_cases[] = {SHARP_CASE("sharp-square", "0", "20"),
                                          SHARP_CASE("sharp-grazing", "88", "0.3")};

/* A failure means the tangent of a step split at a sharp gust's front (rk4 over sub-steps
 * whose lengths the secant iterations set, each iterate's tangent through the flight's,
 * the controls' rate at the moving stage times, and the jump of the reduced gradient through
 * V and the speed across the front) is not the derivative of the flights ml_step flies. The
 * two fronts above under each apparent-mass model, M = 0 and M, at random node vectors; the
 * bound's branch is met too. */
TEST(tangent_sharp_gust_matches_central_differences) {
  uint64_t rng = 20;
  int met = check_cases(sharp_cases, 2, NULL, 0.2, &rng);
  ENSURE(met >= 0);
  ENSURE(met & CROSSED);
  ENSURE(met & GRAZED);
}

/* Fly m for 2000 steps (or to its end) with a random law by ml_step and by mlt_step; returns 1
 * if every step gave the same verdict and the same state bits, 0 if not, -1 on error; *split:
 * the steps that crossed a sharp gust's front. copy (or NULL): a copy of mlt_step flies
 * beside it too, and must give its state and tangents to the bit. */
static int same_flight(const ml_model *m, int *split, mlt_step_fn *copy) {
  ml_spline_law law;
  double lim[3] = {m->ac.de_max_deg, m->ac.da_max_deg, m->ac.dr_max_deg};
  ml_error err;
  if (ml_spline_law_init(&law, 10, m->duration_s, lim, &err) != ML_OK) return -1;
  uint64_t rng = 7;
  for (int c = 0; c < 3; c++)
    for (int k = 0; k < 10; k++) law.node[c][k] = 0.4 * lim[c] * uniform(&rng);
  ml_spline_law_update(&law);
  mlt_dirs *D = malloc(sizeof *D);
  ml_state a, b;
  int same = -1;
  if (D && mlt_dirs_basis(D, &law) == 0 && ml_state_init(m, &a, &err) == ML_OK) {
    for (int l = 0; l < MLT_W; l++) {
      D->ctl[l] = l < 10 ? 0 : -1;
      D->node[l] = l % 10;
      D->scale[l] = 1.0;
    }
    ml_control_source src = {.at = ml_spline_law_at, .law = &law};
    a.ctl = ml_spline_law_at(&law, 0.0);
    b = a;
    ml_state c = a;
    mlt_x ds, dc;
    memset(&ds, 0, sizeof ds);
    memset(&dc, 0, sizeof dc);
    same = 1;
    *split = 0;
    for (int k = 0; k < 2000 && same; k++) {
      double x0 = a.x.r[0];
      ml_step_result ra = ml_step(m, &a, &src), rb = mlt_step(m, &b, &law, D, &ds);
      same = ra == rb && ml_state_hash(&a) == ml_state_hash(&b);
      if (copy) {
        ml_step_result rc = copy(m, &c, &law, D, &dc);
        same &= rc == rb && ml_state_hash(&c) == ml_state_hash(&b) && !memcmp(&dc, &ds, sizeof ds);
      }
      for (int w = 0; w < m->n_wind; w++) {
        const ml_wind_field *f = &m->wind[w];
        if (f->kind == ML_WIND_SHARP && (x0 < f->start_m) != (a.x.r[0] < f->start_m)) ++*split;
      }
      if (ra != ML_STEP_OK) break;
    }
  }
  free(D);
  ml_spline_law_free(&law);
  return same;
}

/* A failure means a tangent flight does not fly the flight ml_step flies (its values and its
 * derivatives would belong to another flight), with and without steps split at a sharp
 * gust's front. */
TEST(tangent_flight_is_the_flight) {
  static const char *const names[] = {"paper-case2", "sharp-gust"};
  for (int i = 0; i < 2; i++) {
    ml_model *m = opt_load(names[i], -1);
    ENSURE(m != NULL);
    ENSURE(m->wind[0].kind == (i ? ML_WIND_SHARP : ML_WIND_SIN2) && m->wind[0].axis == 0);
    int split = -1, same = same_flight(m, &split, NULL);
    free(m);
    ENSURE(same == 1);
    ENSURE(split == i); /* sharp-gust's front is crossed once */
  }
}

/* mlt_step's copies (the compiler's baseline, AVX2, AVX-512: tangent.c) against the one it
 * takes on this processor, over the same flights. A failure means the copies no longer do
 * the same operations in the same order, so the optimizer's gradients and optima would
 * depend on the processor. */
TEST(tangent_copies_match_bit_for_bit) {
#if defined(__x86_64__)
  if (!__builtin_cpu_supports("avx2")) {
    SKIP("this processor runs only the baseline copy of mlt_step");
    return;
  }
  mlt_step_fn *copies[2] = {mlt_step_base,
                            __builtin_cpu_supports("avx512f") ? mlt_step_avx2 : NULL};
  static const char *const names[] = {"paper-case2", "sharp-gust"};
  for (int i = 0; i < 2; i++) {
    ml_model *m = opt_load(names[i], -1);
    ENSURE(m != NULL);
    for (int c = 0; c < 2 && m; c++) {
      if (!copies[c]) continue;
      int split = -1;
      ENSURE(same_flight(m, &split, copies[c]) == 1);
      ENSURE(split == i);
    }
    free(m);
  }
#else
  SKIP("mlt_step has one copy here");
#endif
}
