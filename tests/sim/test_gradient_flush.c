/* test_gradient_flush.c: the reduced gradient's flush to zero (src/sim/core/gradient_flush.h,
 * docs/model.md section 3.4). Out of a gust, G decays exponentially; left alone it would pass
 * into the subnormal numbers (and stay at the smallest one). The step sets an entry below
 * ML_G_FLUSH_PER_S to zero, in the single step, the batch and the tangent flights alike. */
#include <float.h>
#include <stdint.h>

#include "gradient_flush.h"
#include "internal_core.h"
#include "microlift.h"
#include "sim_test.h"

/* 1 if some double of s's integrated vector is subnormal */
static int has_subnormal(const ml_state *s) {
  const double *y = (const double *)&s->x;
  for (int i = 0; i < ML_NX; i++)
    if (fpclassify(y[i]) == FP_SUBNORMAL) return 1;
  return 0;
}

/* 1 if every entry of G (every lane of dG if dG) is zero or at least the flush's bound */
static int flushed_or_above(const double G[3][3], const mlt_v dG[3][3]) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      if (G[i][j] != 0.0 && !(fabs(G[i][j]) >= ML_G_FLUSH_PER_S)) return 0;
      for (int l = 0; dG && l < MLT_W; l++)
        if (dG[i][j][l] != 0.0 && !(fabs(dG[i][j][l]) >= ML_G_FLUSH_PER_S)) return 0;
    }
  return 1;
}

static double max_abs_g(const double G[3][3]) {
  double g = 0.0;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) g = fmax(g, fabs(G[i][j]));
  return g;
}

/* RK4's factor for one step of y' = -rate y: 1 - z + z^2/2 - z^3/6 + z^4/24, z = rate dt */
static double rk4_decay(double z) {
  return 1.0 - z + z * z / 2.0 - z * z * z / 6.0 + z * z * z * z / 24.0;
}

/* sharp-gust (a 2 m/s step in the updraft at x = 50 m, uniform on either side) flown by an
 * elevator law for 16 s: G_31 jumps at the front, then decays with nothing to follow. A
 * failure means one of: the single step, the batch (its eight-lane and its two-lane copy)
 * and the tangent flight no longer give one flight the same bits through the decay (one of
 * them flushes differently, or not at all); G decayed into the subnormal numbers or left
 * an entry between zero and the bound (the flush is gone or misplaced); G was zeroed while
 * RK4's decay from the jump (the closed form below, at the flight's own airspeed) still put
 * it above the bound, or it was not zero once that decay put it below (the bound is not
 * the one gradient_flush.h states); the tangent's dG kept subnormal lanes. */
TEST(gradient_decays_to_zero_in_every_path) {
  ml_model m;
  ml_error err;
  ENSURE(ml_model_load(&m, "sharp-gust", NULL, 0, &err) == ML_OK);
  ENSURE(m.n_wind == 1 && m.wind[0].kind == ML_WIND_SHARP && m.wind[0].axis == 0);
  ml_state a;
  ENSURE(ml_state_init(&m, &a, &err) == ML_OK);
  double lim[3] = {m.ac.de_max_deg, m.ac.da_max_deg, m.ac.dr_max_deg};
  ml_spline_law law;
  ENSURE(ml_spline_law_init(&law, 8, 16.0, lim, &err) == ML_OK);
  for (int k = 0; k < 8; k++) law.node[0][k] = a.ctl.de + 0.3 * sin(1.7 * k);
  ml_spline_law_update(&law);
  a.ctl = ml_spline_law_at(&law, 0.0);
  static mlt_dirs D;
  ENSURE(mlt_dirs_basis(&D, &law) == 0);
  for (int l = 0; l < MLT_W; l++) {
    D.ctl[l] = l < 8 ? 0 : -1;
    D.node[l] = l % 8;
    D.scale[l] = 1.0;
  }
  mlt_x ds;
  memset(&ds, 0, sizeof ds);
  const ml_control_source src = {.at = ml_spline_law_at, .law = &law};
  const ml_control_source *srcs[3] = {&src, &src, &src};
  ml_state b[3] = {a, a, a}, one = a, tan = a;
  ml_state *pb[3] = {&b[0], &b[1], &b[2]}, *pone = &one;
  const double T = ML_G_FLUSH_PER_S, c = m.ac.chord_m;
  double ln_pred = 0.0; /* RK4's decay of ln |G_31| from the jump, 0 before it */
  int jumped = 0, zero_seen = 0, below_seen = 0;
  for (long k = 0; k < 3200; k++) {
    const double x0 = a.x.r[0];
    ml_step_result rb[3], r1, ra = ml_step(&m, &a, &src), rt = mlt_step(&m, &tan, &law, &D, &ds);
    ml_step_batch(&m, 3, pb, srcs, rb);
    ml_step_batch(&m, 1, &pone, srcs, &r1);
    ENSURE(ra == ML_STEP_OK && rt == ra && r1 == ra);
    const uint64_t h = ml_state_hash(&a);
    ENSURE(ml_state_hash(&tan) == h && ml_state_hash(&one) == h);
    for (int i = 0; i < 3; i++) ENSURE(rb[i] == ra && ml_state_hash(&b[i]) == h);
    ENSURE(!has_subnormal(&a) && flushed_or_above(a.x.G, ds.G));
    if (!jumped && x0 < 50.0 && a.x.r[0] >= 50.0) { /* the step that crossed the front */
      jumped = 1;
      ENSURE(fabs(a.x.G[2][0]) > 1.0); /* chi U / c, decayed over part of a step */
      ln_pred = log(fabs(a.x.G[2][0]));
      continue;
    }
    if (!jumped) continue;
    mli_angles ang;
    mli_flight_angles(&m, &a, &ang);
    ln_pred += log(rk4_decay(m.chi * ang.V / c * m.step_s));
    if (ln_pred > log(T) + 1.0) ENSURE(a.x.G[2][0] != 0.0);
    if (ln_pred < log(T) - 1.0) {
      ENSURE(max_abs_g(a.x.G) == 0.0); /* all of G, and it stays zero */
      zero_seen = 1;
    }
    below_seen |= ln_pred < log(DBL_MIN) - 10.0; /* where unflushed G would be subnormal */
  }
  ENSURE(jumped && zero_seen && below_seen);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      for (int l = 0; l < MLT_W; l++) ENSURE(ds.G[i][j][l] == 0.0); /* dG decayed too */
  ml_spline_law_free(&law);
}

/* Fly scenario name alone until G is first between the flush's bound and 1e10 times it (a
 * decay out of a gust), then on with a copy whose G is zeroed by hand, 2000 steps or to the
 * end; 1 if both keep every bit but G's (time, steps, v, omega, r, quat, work integrals,
 * controls, heading, verdict), 0 if not, -1 if G never came so low. */
static int tiny_g_changes_nothing(const char *name) {
  ml_model m;
  ml_error err;
  ml_state a, b;
  if (ml_model_load(&m, name, NULL, 0, &err) != ML_OK || ml_state_init(&m, &a, &err) != ML_OK)
    return -1;
  const double T = ML_G_FLUSH_PER_S;
  long k = 0;
  for (; k < 200000; k++) {
    double g = max_abs_g(a.x.G);
    if (g >= T && g < 1e10 * T) break;
    if (ml_step(&m, &a, NULL) != ML_STEP_OK) return -1;
  }
  if (k == 200000) return -1;
  b = a;
  memset(b.x.G, 0, sizeof b.x.G);
  for (int n = 0; n < 2000; n++) {
    ml_step_result ra = ml_step(&m, &a, NULL), rb = ml_step(&m, &b, NULL);
    memcpy(b.x.G, a.x.G, sizeof b.x.G); /* (G's bits aside) */
    if (ra != rb || memcmp(&a, &b, sizeof a) != 0) return 0;
    memset(b.x.G, 0, sizeof b.x.G); /* b flies on with its own G: zero, until a next gust */
    if (max_abs_g(a.x.G) >= 1e10 * T) break;
    if (ra != ML_STEP_OK) break;
  }
  return 1;
}

/* The premise of the flush: a reduced gradient below 1e10 times the bound moves no bit of a
 * flight but its own, so flushing G below the bound changes nothing else, on the scenarios
 * whose gusts G decays from (a sharp edge, bands, a thermal). A failure means a gradient that
 * small still reaches the flight's state through the microlift or the gradient's own
 * equation: for this airframe and speed the bound is too high and the flush changes flights. */
TEST(gradient_flush_identical_flight) {
  static const char *const names[] = {"sharp-gust", "gust-practice", "thermal",
                                      "lesson-5-sharp-edge"};
  for (int i = 0; i < 4; i++) {
    int r = tiny_g_changes_nothing(names[i]);
    if (r != 1) fprintf(stderr, "%s: %d\n", names[i], r);
    ENSURE(r == 1);
  }
}

/* The step skips G's rows that stay +0 (mli_gradient_rows): a row that no field's gradient
 * has but that is not +0 must still be stepped. In calm-glide (no fields: every row skippable
 * by its fields) and in gust-practice short of its bands (fields with third-row gradients
 * only), one entry of G at a time is set and the flight stepped once, alone and in a
 * batch. A failure means one of: a row with a nonzero entry was skipped (the entry kept its
 * value instead of RK4's decay toward the zero gradient, the closed form rk4_decay at the
 * flight's airspeed, which changes by far less than the 1e-3 allowed within a step); an entry
 * that was +0 left +0 (a skipped or stepped row got another's value); the batch and the single
 * step no longer give the flight the same bits. */
TEST(rows_of_g_that_move_are_stepped) {
  const char *names[2] = {"calm-glide", "gust-practice"};
  for (int n = 0; n < 2; n++) {
    ml_model m;
    ml_error err;
    ENSURE(ml_model_load(&m, names[n], NULL, 0, &err) == ML_OK);
    ml_state s0;
    ENSURE(ml_state_init(&m, &s0, &err) == ML_OK);
    for (int e = 0; e < 9; e++) {
      const int i = e / 3, j = e % 3;
      ml_state a = s0;
      a.x.G[i][j] = 0.25 * (1 + e) * (e % 2 ? -1.0 : 1.0);
      ml_state b = a, *pb = &b;
      mli_angles ang;
      mli_flight_angles(&m, &a, &ang);
      const double decay = rk4_decay(m.chi * ang.V / m.ac.chord_m * m.step_s);
      ml_step_result rb;
      ENSURE(ml_step(&m, &a, NULL) == ML_STEP_OK);
      ml_step_batch(&m, 1, &pb, NULL, &rb);
      ENSURE(rb == ML_STEP_OK && ml_state_hash(&b) == ml_state_hash(&a));
      const double g0 = 0.25 * (1 + e) * (e % 2 ? -1.0 : 1.0);
      ENSURE(fabs(a.x.G[i][j] / g0 - decay) < 1e-3 && decay < 0.99);
      for (int k = 0; k < 9; k++)
        if (k != e) ENSURE(a.x.G[k / 3][k % 3] == 0.0); /* (no gradient here: none moves) */
    }
  }
}
