/* Linear modes of the glide: the linearization against closed-form kinematics,
 * the eigen-decomposition's bookkeeping, the predicted rates against the simulator, and the
 * spectrum's continuity in V, with M = 0 and M33 = m/2. */
#include <stdlib.h>

#include "microlift.h"
#include "test.h"

/* The calm-glide scenario (the aircraft in still air, step 5 ms) with M33 = ratio m and, if
 * amm is not NULL, that apparent-mass model (translational, paper, kirchhoff). */
static ml_model *modes_model(double ratio, const char *amm) {
  ml_model *m = malloc(sizeof *m);
  char set[64], set2[80];
  snprintf(set, sizeof set, "aircraft.M33_over_m=%g", ratio);
  snprintf(set2, sizeof set2, "aircraft.apparent_mass_model=%s", amm ? amm : "");
  const char *sets[2] = {set, set2};
  ml_error err;
  if (!m || ml_model_load(m, "calm-glide", sets, amm ? 2 : 1, &err) != ML_OK) {
    if (m) fprintf(stderr, "%s\n", err.msg);
    free(m);
    return NULL;
  }
  return m;
}

static ml_modes *modes_at(const ml_model *m, double V) {
  ml_modes *md = malloc(sizeof *md);
  ml_error err;
  if (!md || ml_modes_compute(m, V, 1000.0, md, &err) != ML_OK) {
    if (md) fprintf(stderr, "V = %g: %s\n", V, err.msg);
    free(md);
    return NULL;
  }
  return md;
}

/* What a test checks of one model's modes (im: 0 for M = 0, 1 for M33 = m/2). */
typedef void (*modes_check)(const ml_model *m, const ml_modes *md, int im);

/* check on calm-glide's modes at V_mps, first with M = 0, then with M33 = m/2. */
static void with_and_without_apparent_mass(double V_mps, modes_check check) {
  for (int im = 0; im < 2; im++) {
    ml_model *m = modes_model(im ? 0.5 : 0.0, NULL);
    ENSURE(m);
    ml_modes *md = modes_at(m, V_mps);
    ENSURE(md);
    check(m, md, im);
    free(md);
    free(m);
  }
}

/* The index of the slowest mode of a kind, or -1. */
static int find_mode(const ml_modes *md, ml_mode_kind k) {
  int best = -1;
  for (int i = 0; i < md->n; i++)
    if (md->mode[i].kind == k && (best < 0 || fabs(md->mode[i].re) < fabs(md->mode[best].re)))
      best = i;
  return best;
}

/* kinematic_rows_closed_form on one model (im: 0 for M = 0, 1 for M33 = m/2) */
static void kinematic_rows(const ml_model *m, const ml_modes *md, int im) {
  double th = md->trim.theta, u = md->x0.x.v[0], w = md->x0.x.v[2];
  const double(*A)[ML_LIN_N] = md->A;
  const double tol = 1e-8;
  ENSURE_NEAR(A[ML_LIN_PHI][ML_LIN_P], 1.0, tol);
  ENSURE_NEAR(A[ML_LIN_PHI][ML_LIN_R], tan(th), tol);
  ENSURE_SMALL(A[ML_LIN_PHI][ML_LIN_Q], tol);
  ENSURE_NEAR(A[ML_LIN_THETA][ML_LIN_Q], 1.0, tol);
  ENSURE_SMALL(A[ML_LIN_THETA][ML_LIN_R], tol);
  ENSURE_NEAR(A[ML_LIN_PSI][ML_LIN_R], 1.0 / cos(th), tol);
  ENSURE_SMALL(A[ML_LIN_PSI][ML_LIN_P], tol);
  ENSURE_NEAR(A[ML_LIN_H][ML_LIN_U], sin(th), tol);
  ENSURE_NEAR(A[ML_LIN_H][ML_LIN_W], -cos(th), tol);
  ENSURE_NEAR(A[ML_LIN_H][ML_LIN_THETA], u * cos(th) + w * sin(th), tol * u);
  ENSURE_NEAR(A[ML_LIN_H][ML_LIN_PHI], 0.0, tol * u); /* v = 0 at the trim */
  ENSURE_NEAR(A[ML_LIN_H][ML_LIN_V], 0.0, tol);
  for (int k = ML_LIN_PHI; k <= ML_LIN_PSI; k++)
    for (int j = ML_LIN_U; j <= ML_LIN_W; j++) ENSURE_SMALL(A[k][j], tol);
  double rate = m->chi * 12.0 / m->ac.chord_m, coupling = 0.0;
  ENSURE_NEAR(md->lag_rate, rate, 1e-12 * rate);
  for (int i = ML_LIN_G; i < ML_LIN_N; i++)
    for (int j = 0; j < ML_LIN_N; j++) ENSURE_NEAR(A[i][j], i == j ? -rate : 0.0, 1e-9 * rate);
  for (int i = 0; i < ML_LIN_G; i++)
    for (int j = ML_LIN_G; j < ML_LIN_N; j++) coupling = fmax(coupling, fabs(A[i][j]));
  if (im)
    ENSURE(coupling > 0.1);
  else
    ENSURE(coupling == 0.0);
}

/* The attitude and height rows of A are kinematics with closed forms at a wings-level point
 * (phi = 0): phi' = p + tan(theta) (q sin phi + r cos phi), theta' = q cos phi - r sin phi,
 * psi' = (q sin phi + r cos phi) / cos theta, h' = u sin theta - (v sin phi + w cos phi)
 * cos theta. The linearization takes them from the quaternion rate of the derivative, so a
 * mismatch means the Euler-quaternion conversion (or its rate) is wrong and every mode with
 * attitude in it is off. The G rows must be exactly -chi V / c on the diagonal and zero
 * elsewhere: otherwise the lag block does not decouple as it must in calm
 * air. With M = 0 the rigid-body rows must not depend on G at all (no apparent mass, no
 * microlift); with M33 = m/2 they must (F^_m = M L G L^T v). */
TEST(kinematic_rows_closed_form) { with_and_without_apparent_mass(12.0, kinematic_rows); }

/* eigen_decomposition_consistent on one model (im: 0 for M = 0, 1 for M33 = m/2) */
static void eigen_decomposition(const ml_model *m, const ml_modes *md, int im) {
  (void)m;
  (void)im;
  int roots = 0;
  for (int k = 0; k < md->n; k++) {
    const ml_mode *mo = &md->mode[k];
    roots += mo->im > 0.0 ? 2 : 1;
    double lam = hypot(mo->re, mo->im), res = 0.0, vn = 0.0;
    for (int i = 0; i < ML_LIN_N; i++) {
      double ar = 0.0, ai = 0.0;
      for (int j = 0; j < ML_LIN_N; j++) {
        ar += md->A[i][j] * mo->vec_re[j];
        ai += md->A[i][j] * mo->vec_im[j];
      }
      ar -= mo->re * mo->vec_re[i] - mo->im * mo->vec_im[i];
      ai -= mo->re * mo->vec_im[i] + mo->im * mo->vec_re[i];
      res = fmax(res, hypot(ar, ai));
      vn += mo->vec_re[i] * mo->vec_re[i] + mo->vec_im[i] * mo->vec_im[i];
    }
    ENSURE_NEAR(vn, 1.0, 1e-12);
    ENSURE(res <= 1e-8 * fmax(lam, 1.0) * 70.0); /* 70: the largest |A_ij| scale (lags) */
    for (int j = 0; j < md->n; j++) {
      /* w_j . v_k with complex arithmetic (w . v, no conjugate) */
      const ml_mode *mj = &md->mode[j];
      double dr = 0.0, di = 0.0;
      for (int i = 0; i < ML_LIN_N; i++) {
        dr += mj->left_re[i] * mo->vec_re[i] - mj->left_im[i] * mo->vec_im[i];
        di += mj->left_re[i] * mo->vec_im[i] + mj->left_im[i] * mo->vec_re[i];
      }
      ENSURE_NEAR(dr, j == k ? 1.0 : 0.0, 1e-7);
      ENSURE_NEAR(di, 0.0, 1e-7);
    }
  }
  ENSURE(roots == ML_LIN_N);
  ENSURE(md->residual < 1e-9);
}

/* A v = lambda v holds for every mode (unit v), w_j . v_k = 1 for j = k and 0 otherwise
 * (left and right vectors paired after the pairs were folded and the phases turned), every
 * root is counted once (19 with both members of each pair), and the trim is an equilibrium
 * of the derivative. A failure means the reported roots or the modal coordinates that the
 * rate tests rely on are not those of the linear system. */
TEST(eigen_decomposition_consistent) { with_and_without_apparent_mass(10.0, eigen_decomposition); }

/* Fly a small deviation y0 = 2 Re(a v) along mode k's eigenvector from the trim with ml_step
 * (controls held at trim, still air) for T seconds, beside a reference flight from the trim
 * itself: the glide is not an equilibrium in h (it descends, and the density with it), so
 * the deviation is the difference of the two flights, the variation the linearization
 * describes. Fits the growth rate and frequency of the mode's modal coordinate
 * z(t) = w . y(t) (least squares of ln|z| and of the unwrapped phase against t, 50 samples
 * or more), and returns the largest gap between the flown deviation and the linear
 * prediction 2 Re(a v e^(lambda t)), relative to the prediction's size at that time. */
static int fly_mode(const ml_model *m, const ml_modes *md, int k, double amplitude, double T,
                    double *rate, double *freq, double *shape_err) {
  const ml_mode *mo = &md->mode[k];
  /* scale so that the largest component in radians-equivalent (speeds over V) is amplitude */
  double big = 0.0;
  for (int i = 0; i < ML_LIN_G; i++) {
    double s = i <= ML_LIN_W ? 1.0 / md->V : i == ML_LIN_H ? ML_G0 / (md->V * md->V) : 1.0;
    if (i >= ML_LIN_P && i <= ML_LIN_R) continue;
    big = fmax(big, s * hypot(mo->vec_re[i], mo->vec_im[i]));
  }
  int pair = mo->im > 0.0;
  double a = amplitude / big * (pair ? 0.5 : 1.0), y[ML_LIN_N], y0[ML_LIN_N] = {0};
  for (int i = 0; i < ML_LIN_N; i++) y[i] = (pair ? 2.0 : 1.0) * a * mo->vec_re[i];
  ml_state s, ref;
  ml_modes_state(md, y, &s);
  ml_modes_state(md, y0, &ref);
  long n = lround(T / m->step_s), every = n / 50 > 1 ? n / 50 : 1;
  double st = 0, sl = 0, stt = 0, stl = 0, sp = 0, stp = 0, prev_phase = 0.0, unwrap = 0.0;
  int samples = 0;
  *shape_err = 0.0;
  for (long i = 0; i <= n; i++) {
    if (i > 0 && (ml_step(m, &s, NULL) != ML_STEP_OK || ml_step(m, &ref, NULL) != ML_STEP_OK))
      return -1;
    if (i % every) continue;
    double t = s.t, zr, zi, yr[ML_LIN_N];
    ml_modes_deviation(md, &s, y);
    ml_modes_deviation(md, &ref, yr);
    for (int j = 0; j < ML_LIN_N; j++) y[j] -= yr[j];
    ml_modes_coordinate(md, k, y, &zr, &zi);
    double l = log(hypot(zr, zi)), ph = atan2(zi, zr);
    if (samples > 0) {
      double d = ph - prev_phase;
      unwrap += d - 2.0 * M_PI * floor(d / (2.0 * M_PI) + 0.5);
    } else {
      unwrap = ph;
    }
    prev_phase = ph;
    st += t;
    stt += t * t;
    sl += l;
    stl += t * l;
    sp += unwrap;
    stp += t * unwrap;
    samples++;
    /* linear prediction of the whole deviation (speeds, angles, height) */
    double g = exp(mo->re * t), c = cos(mo->im * t), sn = sin(mo->im * t), num = 0, den = 0;
    for (int j = 0; j < ML_LIN_G; j++) {
      double sc = j <= ML_LIN_W ? 1.0 / md->V : j == ML_LIN_H ? ML_G0 / (md->V * md->V) : 1.0;
      if (j >= ML_LIN_P && j <= ML_LIN_R) continue;
      double pr = (pair ? 2.0 : 1.0) * a * g * (mo->vec_re[j] * c - mo->vec_im[j] * sn);
      num = fmax(num, sc * fabs(y[j] - pr));
      den = fmax(den, sc * fabs(pr));
    }
    if (t > 0.0) *shape_err = fmax(*shape_err, num / den);
  }
  double N = samples, det = N * stt - st * st;
  *rate = (N * stl - st * sl) / det;
  *freq = (N * stp - st * sp) / det;
  return 0;
}

/* phugoid_and_spiral_rates_match_simulation on one model (im: 0 for M = 0, 1 for M33 = m/2) */
static void phugoid_and_spiral_rates(const ml_model *m, const ml_modes *md, int im) {
  int ph = find_mode(md, ML_MODE_PHUGOID), sp = find_mode(md, ML_MODE_SPIRAL);
  ENSURE(ph >= 0 && sp >= 0);
  /* at 10 m/s this aircraft's phugoid and spiral both diverge (with M = 0 doubling in
   * about 14 s and 4.5 s) */
  ENSURE(md->mode[ph].im > 0.0 && md->mode[ph].re > 0.0);
  ENSURE(md->mode[sp].im == 0.0 && md->mode[sp].re > 0.0);
  double rate, freq, shape;
  ENSURE(fly_mode(m, md, ph, 1e-4, 30.0, &rate, &freq, &shape) == 0);
  fprintf(stderr,
          "M33/m = %.1f phugoid: lambda %.6f +- %.6f i, flown %.6f +- %.6f i, "
          "shape %.2e\n",
          im ? 0.5 : 0.0, md->mode[ph].re, md->mode[ph].im, rate, freq, shape);
  ENSURE_NEAR(rate, md->mode[ph].re, 0.02 * md->mode[ph].re);
  ENSURE_NEAR(freq, md->mode[ph].im, 0.02 * md->mode[ph].im);
  ENSURE(shape < 0.02);
  ENSURE(fly_mode(m, md, sp, 1e-4, 20.0, &rate, &freq, &shape) == 0);
  fprintf(stderr,
          "M33/m = %.1f spiral: lambda %.6f, flown %.6f (phase drift %.1e), "
          "shape %.2e\n",
          im ? 0.5 : 0.0, md->mode[sp].re, rate, freq, shape);
  ENSURE_NEAR(rate, md->mode[sp].re, 0.02 * md->mode[sp].re);
  ENSURE_SMALL(freq, 1e-3);
  ENSURE(shape < 0.02);
}

/* The phugoid and the spiral at 10 m/s, flown by the simulator from a small deviation along
 * their eigenvectors, grow at the predicted rate (and the phugoid swings at the predicted
 * frequency) to 2 %, with M = 0 and M33 = m/2: the numbers `microlift modes` prints are
 * then the simulator's own behaviour. A failure means the linearization is not that of the
 * integrated equations (a sign, a missing term, the wrong attitude rates), or the modes were
 * misnamed. The flown deviation also stays within 2 % of the linear prediction of its shape
 * over the run, so the mode is separated, not a mixture that happens to fit. */
TEST(phugoid_and_spiral_rates_match_simulation) {
  with_and_without_apparent_mass(10.0, phugoid_and_spiral_rates);
}

/* fast_modes_decay_as_predicted on one model (im: 0 for M = 0, 1 for M33 = m/2) */
static void fast_mode_rates(const ml_model *m, const ml_modes *md, int im) {
  int kinds[2] = {ML_MODE_SHORT_PERIOD, ML_MODE_ROLL};
  for (int q = 0; q < 2; q++) {
    int k = find_mode(md, (ml_mode_kind)kinds[q]);
    ENSURE(k >= 0);
    double rate, freq, shape;
    /* over three time constants (a factor 20 of decay) */
    double T = 3.0 / fabs(md->mode[k].re);
    ENSURE(fly_mode(m, md, k, 1e-4, T, &rate, &freq, &shape) == 0);
    fprintf(stderr, "M33/m = %.1f %s: lambda %.5f +- %.5f i, flown %.5f +- %.5f i\n",
            im ? 0.5 : 0.0, ml_mode_kind_name(md->mode[k].kind), md->mode[k].re, md->mode[k].im,
            rate, freq);
    ENSURE_NEAR(rate, md->mode[k].re, 0.02 * fabs(md->mode[k].re));
    ENSURE_NEAR(freq, md->mode[k].im, 0.02 * fabs(md->mode[k].im) + 1e-3);
  }
}

/* The short period and the roll subsidence, stable and fast, also decay at the predicted
 * rate when flown (2 %): the linearization is right away from the slow modes too, where
 * the rotary damping and the apparent mass's omega x (M v) dominate. */
TEST(fast_modes_decay_as_predicted) { with_and_without_apparent_mass(15.0, fast_mode_rates); }

/* Rigid-body roots (both members of a pair) of a kind at one speed. */
static int roots_of(const ml_modes *md, double re[], double im[], int kind[]) {
  int n = 0;
  for (int i = 0; i < md->n; i++) {
    const ml_mode *mo = &md->mode[i];
    if (mo->kind == ML_MODE_LAG) continue;
    for (int s = mo->im > 0.0 ? -1 : 1; s <= 1; s += 2) {
      re[n] = mo->re;
      im[n] = s * mo->im;
      kind[n] = mo->kind;
      n++;
    }
  }
  return n;
}

/* Each root of b matched to the nearest root of a: the largest of
 * |move| / (3 |lambda| (dV / V + d alpha) + 1e-3) (the roots of a quasi-steady model scale
 * about like V, and its derivatives follow the trim's alpha, in radians, which changes fast
 * near the stall; so a continuous spectrum stays below 1), the largest move, and how many matched
 * roots changed name. Roots close to another root (closer than 10 moves: two real roots about to
 * meet, or a pair about to split) sit near a branch point, where lambda = lambda_0 +- c sqrt(V -
 * V_0): the gap is 2 c sqrt(x) at a distance x from it and the move c dV / (2 sqrt(x)), so gap < 10
 * moves is x < 2.5 dV, where the square root's slope outgrows any fixed bound. They are left out of
 * the move bounds and of the name check (a nearest-root match cannot follow two crossing
 * roots). */
static double max_move(const ml_modes *a, const ml_modes *b, double *worst_ratio, int *renamed) {
  double ra[ML_LIN_N], ia[ML_LIN_N], rb[ML_LIN_N], ib[ML_LIN_N];
  int ka[ML_LIN_N], kb[ML_LIN_N];
  int na = roots_of(a, ra, ia, ka), nb = roots_of(b, rb, ib, kb);
  double worst = 0.0, dV = fabs(b->V - a->V), dalpha = fabs(b->trim.alpha - a->trim.alpha);
  *renamed = na != nb;
  for (int j = 0; j < nb; j++) {
    int best = -1;
    double d = INFINITY;
    for (int i = 0; i < na; i++) {
      double e = hypot(rb[j] - ra[i], ib[j] - ia[i]);
      if (e < d) {
        d = e;
        best = i;
      }
    }
    double gap = INFINITY;
    for (int i = 0; i < nb; i++)
      if (i != j) gap = fmin(gap, hypot(rb[j] - rb[i], ib[j] - ib[i]));
    /* two real roots crossing (the spiral's through the heading root's zero) are as close
     * to each other as to their own past: the nearest root cannot tell which is which */
    if (gap < 10.0 * d) continue;
    if (best < 0 || ka[best] != kb[j]) (*renamed)++;
    worst = fmax(worst, d);
    double allowed = 3.0 * hypot(rb[j], ib[j]) * (dV / b->V + dalpha) + 1e-3;
    *worst_ratio = fmax(*worst_ratio, d / allowed);
  }
  return worst;
}

/* How many real roots and pairs of each kind: a change between speeds is a split (a pair
 * becoming two real roots of the same name). */
static void signature(const ml_modes *md, int sig[ML_MODE_NKIND][2]) {
  memset(sig, 0, sizeof(int) * ML_MODE_NKIND * 2);
  for (int i = 0; i < md->n; i++) sig[md->mode[i].kind][md->mode[i].im > 0.0]++;
}

/* The spectrum moves continuously with V and the names stay on their roots: sweeping
 * 8..30 m/s in steps of 0.125 m/s, every rigid-body root has a neighbour at the next speeds
 * with the same name, no root moves by more than 3 |lambda| dV / V, and halving the step
 * halves the largest move (to within a factor 1.5, as a Lipschitz-continuous function does;
 * a jump between two sweep points would not shrink). A failure means a mode is misnamed
 * somewhere in the range (a name flipping between neighbouring speeds), or the trim jumped
 * to another branch. Across a split (a pair becoming two real roots: the short period at
 * high speed, the weakly damped lateral pair several times between 8 and 13 m/s) the roots
 * move like the square root of the distance to it, so those steps are left out. */
TEST(spectrum_continuous_in_V) {
  for (int run = 0; run < 4; run++) {
    int im = run & 1, geometry = run >> 1;
    ml_model *m = modes_model(im ? 0.5 : 0.0, NULL);
    ENSURE(m);
    if (!geometry) m->ac.damping_source = ML_DAMPING_CONSTANTS;
    /* the derivatives of the geometry from 11 m/s: below, their Dutch roll splits into two
     * real roots and forms again (9 to 10.6 m/s) with square-root stretches wider than the
     * 0.125 m/s grid resolves */
    const double V0 = geometry ? 11.0 : 8.0, dV = 0.125;
    const int n = (int)lround((30.0 - V0) / dV) + 1;
    ml_modes *md = malloc((size_t)n * sizeof *md);
    ENSURE(md);
    ml_error err;
    for (int j = 0; j < n; j++) {
      ml_status st = ml_modes_compute(m, V0 + j * dV, 1000.0, &md[j], &err);
      if (st != ML_OK) fprintf(stderr, "%s\n", err.msg);
      ENSURE(st == ML_OK);
    }
    double worst_coarse = 0.0, worst_fine = 0.0, ratio = 0.0;
    int splits = 0;
    for (int j = 0; j + 2 < n; j += 2) {
      int s0[ML_MODE_NKIND][2], s1[ML_MODE_NKIND][2], s2[ML_MODE_NKIND][2];
      signature(&md[j], s0);
      signature(&md[j + 1], s1);
      signature(&md[j + 2], s2);
      if (memcmp(s0, s1, sizeof s0) || memcmp(s1, s2, sizeof s0)) {
        splits++;
        continue;
      }
      int ren_c, ren_f1, ren_f2;
      double c = max_move(&md[j], &md[j + 2], &ratio, &ren_c);
      double f = fmax(max_move(&md[j], &md[j + 1], &ratio, &ren_f1),
                      max_move(&md[j + 1], &md[j + 2], &ratio, &ren_f2));
      if (ren_c || ren_f1 || ren_f2)
        fprintf(stderr, "M33/m = %.1f: names change between V = %g and %g m/s\n", im ? 0.5 : 0.0,
                md[j].V, md[j + 2].V);
      ENSURE(ren_c == 0 && ren_f1 == 0 && ren_f2 == 0);
      worst_coarse = fmax(worst_coarse, c);
      worst_fine = fmax(worst_fine, f);
    }
    fprintf(stderr,
            "%s, M33/m = %.1f: largest root move %.4f 1/s per %.3f m/s, %.4f per %.3f; "
            "worst move / (3 |lambda| dV / V) %.3f; %d intervals with a split\n",
            geometry ? "geometry" : "constants", im ? 0.5 : 0.0, worst_coarse, 2 * dV, worst_fine,
            dV, ratio, splits);
    ENSURE(ratio <= 1.0);
    ENSURE(worst_fine > 0.0);
    ENSURE(worst_coarse / worst_fine > 2.0 / 1.5 && worst_coarse / worst_fine < 2.0 * 1.5);
    free(md);
    free(m);
  }
}

/* M = 0 and M33 = m/2 give the same trim (apparent mass needs rotation or a gradient to act)
 * but different modes: the added mass in heave (and, with the paper model, omega x (M v))
 * change the short period and the phugoid. If the modes were equal, the linearization would not be
 * reaching the apparent-mass terms of the model at all. With M = 0 the lag eigenvectors are
 * pure G (the rigid body does not feel G), with M != 0 they carry a velocity part. */
TEST(apparent_mass_changes_the_modes) {
  ml_model *m0 = modes_model(0.0, NULL), *m1 = modes_model(0.5, NULL);
  ENSURE(m0 && m1);
  ml_modes *a = modes_at(m0, 10.0), *b = modes_at(m1, 10.0);
  ENSURE(a && b);
  ENSURE_NEAR(a->trim.alpha, b->trim.alpha, 1e-12);
  ENSURE_NEAR(a->trim.ctl.de, b->trim.ctl.de, 1e-9);
  int sa = find_mode(a, ML_MODE_SHORT_PERIOD), sb = find_mode(b, ML_MODE_SHORT_PERIOD);
  ENSURE(sa >= 0 && sb >= 0);
  ENSURE(fabs(a->mode[sa].re - b->mode[sb].re) > 0.05);
  for (int k = 0; k < a->n; k++) {
    if (a->mode[k].kind != ML_MODE_LAG) continue;
    for (int i = 0; i < ML_LIN_G; i++) ENSURE(a->mode[k].vec_re[i] == 0.0);
  }
  int lag_with_motion = 0;
  for (int k = 0; k < b->n; k++)
    if (b->mode[k].kind == ML_MODE_LAG && fabs(b->mode[k].vec_re[ML_LIN_W]) > 1e-6)
      lag_with_motion = 1;
  ENSURE(lag_with_motion);
  free(a);
  free(b);
  free(m0);
  free(m1);
}

/* The plain-words text at 10 m/s says what a pilot must know: the phugoid and the spiral
 * grow, with their doubling times as printed by the table, in lines that fit the TUI's help
 * box; a short buffer is cut, terminated, and the needed length still returned. A failure
 * means the help overlay or the README would tell a pilot something the numbers do not. */
TEST(plain_words_summary) {
  ml_model *m = modes_model(0.0, NULL);
  ENSURE(m);
  ml_modes *md = modes_at(m, 10.0);
  ENSURE(md);
  char text[2048];
  size_t len = ml_modes_describe(md, text, sizeof text);
  ENSURE(len == strlen(text));
  ENSURE(strstr(text, "Phugoid") && strstr(text, "Spiral"));
  char want[64];
  const ml_mode *ph = &md->mode[find_mode(md, ML_MODE_PHUGOID)];
  const ml_mode *sp = &md->mode[find_mode(md, ML_MODE_SPIRAL)];
  snprintf(want, sizeof want, "doubling in %.0f s", ph->t_double_s);
  ENSURE(strstr(text, want));
  snprintf(want, sizeof want, "doubling in %.1f s", sp->t_double_s);
  ENSURE(strstr(text, want));
  for (const char *line = text; *line;) {
    size_t l = strcspn(line, "\n");
    ENSURE(l <= ML_MODES_TEXT_COLS);
    line += l + (line[l] == '\n');
  }
  char small[40];
  ENSURE(ml_modes_describe(md, small, sizeof small) == len);
  ENSURE(strlen(small) == sizeof small - 1);
  ENSURE(strncmp(small, text, sizeof small - 1) == 0);
  free(md);
  free(m);
}

/* The linearization follows the scenario's apparent-mass model, term by term, at one trim
 * (10 m/s; M = diag(0, 0, M33), calm air, G = 0, so only M_T and omega x (M v) can act):
 * - translational: M_T v' = F - omega x (m v): the heave row is M = 0's times m / (m + M33),
 *   every other rigid-body entry is M = 0's;
 * - paper adds -omega x (M v) = (-q M33 w, p M33 w, 0): A_uq moves by -M33 w0 / m and A_vp
 *   by +M33 w0 / m, nothing else;
 * - kirchhoff's Munk moment pitches the glide (not trimmable by the elevator at 10 m/s with
 *   M33 = m/2); at 20 m/s its trim is an equilibrium of its own derivative.
 * A failure means `modes` analyses another model than the one the scenario flies. */
TEST(linearization_follows_the_apparent_mass_model) {
  const double ratio = 0.5;
  ml_model *m0 = modes_model(0.0, "translational");
  ml_model *mt = modes_model(ratio, "translational");
  ml_model *mp = modes_model(ratio, "paper");
  ml_model *mk = modes_model(ratio, "kirchhoff");
  ENSURE(m0 && mt && mp && mk);
  ml_modes *a0 = modes_at(m0, 10.0), *at = modes_at(mt, 10.0), *ap = modes_at(mp, 10.0);
  ENSURE(a0 && at && ap);
  double mass = m0->ac.mass_kg, M33 = ratio * mass, w0 = a0->x0.x.v[2];
  ENSURE(mt->ac.apparent_mass[2][2] == M33);
  for (int i = 0; i < ML_LIN_G; i++)
    for (int j = 0; j < ML_LIN_G; j++) {
      double ref = a0->A[i][j], tol = 1e-8 * (1.0 + fabs(ref));
      double want_t = i == ML_LIN_W ? ref * mass / (mass + M33) : ref;
      ENSURE_NEAR(at->A[i][j], want_t, tol);
      double want_p = want_t;
      if (i == ML_LIN_U && j == ML_LIN_Q) want_p -= M33 * w0 / mass;
      if (i == ML_LIN_V && j == ML_LIN_P) want_p += M33 * w0 / mass;
      ENSURE_NEAR(ap->A[i][j], want_p, tol);
    }
  /* lateral modes: the same with and without M in the translational model */
  int r0 = find_mode(a0, ML_MODE_SPIRAL), rt = find_mode(at, ML_MODE_SPIRAL);
  ENSURE(r0 >= 0 && rt >= 0);
  ENSURE_NEAR(at->mode[rt].re, a0->mode[r0].re, 1e-9);
  ml_modes *ak = malloc(sizeof *ak);
  ml_error err;
  ENSURE(ak);
  ENSURE(ml_modes_compute(mk, 10.0, 1000.0, ak, &err) == ML_ERUNTIME);
  ENSURE(strstr(err.msg, "beyond the limits"));
  ENSURE(ml_modes_compute(mk, 20.0, 1000.0, ak, &err) == ML_OK);
  ENSURE(ak->residual < 1e-9);
  free(ak);
  free(a0);
  free(at);
  free(ap);
  free(m0);
  free(mt);
  free(mp);
  free(mk);
}

/* The MIL-F-8785C levels (Class I, category B) at and beside their thresholds: spiral time
 * to double 20, 8, 4 s; Dutch roll zeta 0.08 / 0.02 / 0, zeta omega 0.15 / 0.05, omega 0.4;
 * roll time constant 1.4, 3, 10 s; phugoid zeta 0.04, 0, else doubling in 55 s. A failure
 * means a figure is graded against the wrong threshold or on the wrong side of it. */
TEST(handling_levels_at_the_thresholds) {
  ENSURE(ml_level_spiral(INFINITY) == 1 && ml_level_spiral(NAN) == 0);
  ENSURE(ml_level_spiral(20.0) == 1 && ml_level_spiral(19.99) == 2);
  ENSURE(ml_level_spiral(8.0) == 2 && ml_level_spiral(7.99) == 3);
  ENSURE(ml_level_spiral(4.0) == 3 && ml_level_spiral(3.99) == 4);
  ENSURE(ml_level_dutch_roll(0.08, 0.15 / 0.08) == 1);
  ENSURE(ml_level_dutch_roll(0.0799, 2.0) == 2);       /* zeta just short */
  ENSURE(ml_level_dutch_roll(0.2, 0.1499 / 0.2) == 2); /* zeta omega just short */
  ENSURE(ml_level_dutch_roll(0.5, 0.399) == 4);        /* too slow at every level */
  ENSURE(ml_level_dutch_roll(0.02, 0.05 / 0.02) == 2 && ml_level_dutch_roll(0.0199, 3.0) == 3);
  ENSURE(ml_level_dutch_roll(0.0, 1.0) == 3 && ml_level_dutch_roll(-0.01, 1.0) == 4);
  ENSURE(ml_level_dutch_roll(NAN, 1.0) == 0);
  ENSURE(ml_level_roll(1.4) == 1 && ml_level_roll(1.41) == 2);
  ENSURE(ml_level_roll(3.0) == 2 && ml_level_roll(3.01) == 3);
  ENSURE(ml_level_roll(10.0) == 3 && ml_level_roll(10.01) == 4 && ml_level_roll(NAN) == 0);
  ENSURE(ml_level_phugoid(0.04, INFINITY) == 1 && ml_level_phugoid(0.0399, INFINITY) == 2);
  ENSURE(ml_level_phugoid(0.0, INFINITY) == 2 && ml_level_phugoid(-0.01, 55.0) == 3);
  ENSURE(ml_level_phugoid(-0.01, 54.9) == 4);
}

/* The handling summary of the built-in aircraft: V_S from the table's C_L max (checked
 * against W = 1/2 rho V_S^2 S C_L,max), minimum sink at a speed of lower sink than 1.3 V_S and
 * 1.5 times the minimum-sink speed, each of the five figures with its level in the text at
 * both speeds. A failure means a figure or a speed of the summary is missing or wrong. */
TEST(handling_summary_present) {
  ml_model *m = modes_model(0.5, NULL);
  ENSURE(m);
  ml_handling hd;
  ml_error err;
  ENSURE(ml_handling_compute(m, 1000.0, 0.0, &hd, &err) == ML_OK);
  double W = 0.5 * ml_isa_density(1000.0) * hd.V_S * hd.V_S * m->ac.area_m2 * hd.CL_max;
  ENSURE_NEAR(W, m->ac.mass_kg * ML_G0, 1e-9 * W);
  ml_glide_trim a, b, c;
  ENSURE(ml_trim_glide(m, hd.V_min_sink, 1000.0, &a, &err) == ML_OK);
  ENSURE(ml_trim_glide(m, 1.3 * hd.V_S, 1000.0, &b, &err) == ML_OK);
  ENSURE(ml_trim_glide(m, 1.5 * hd.V_min_sink, 1000.0, &c, &err) == ML_OK);
  ENSURE(a.sink < b.sink && a.sink < c.sink);
  static char text[8192];
  size_t len = ml_handling_describe(m, &hd, text, sizeof text);
  fprintf(stderr, "%s", text);
  ENSURE(len > 0 && len < sizeof text);
  static const char *const words[] = {
      "At 1.3 V_S",          "At minimum sink", "spiral:",      "Dutch roll:",
      "roll: time constant", "phugoid:",        "Roll reversal"};
  for (size_t i = 0; i < sizeof words / sizeof words[0]; i++) ENSURE(strstr(text, words[i]));
  for (int p = 0; p < 2; p++)
    for (int k = 0; k < ML_HQ_N; k++) ENSURE(hd.at[p].level[k] >= 1 && hd.at[p].level[k] <= 4);
  free(m);
}

/* The phugoid's trace in the summary: its real part split over the wind-axes terms sums to
 * the real part (w A v = lambda with w v = 1: a failure means the left and right vectors or
 * the change of axes are wrong, and the shares printed explain nothing); with M = 0 the
 * speed damping X_V at constant alpha is the drag's -2 D / (m V) (the table has no speed
 * dependence of its own: a failure means the trace's axes or the drag's figure are wrong);
 * Lanchester's zeta C_D / (sqrt 2 C_L) is positive and the short period is the faster. */
TEST(phugoid_trace_sums_to_its_growth) {
  for (int k = 0; k < 2; k++) {
    ml_model *m = modes_model(k == 0 ? 0.0 : 0.5, NULL);
    ENSURE(m);
    ml_handling hd;
    ml_error err;
    ENSURE(ml_handling_compute(m, 1000.0, 0.0, &hd, &err) == ML_OK);
    for (int p = 0; p < 2; p++) {
      const ml_handling_point *h = &hd.at[p];
      double sum = 0;
      for (int i = 0; i < 5; i++)
        for (int j = 0; j < 5; j++) sum += h->phugoid_share[i][j];
      double re = -h->phugoid_zeta * h->phugoid_omega;
      fprintf(stderr, "M33/m %.1f %s: re %+.5f, shares %+.5f; X_V %+.4f, drag %+.4f\n", k * 0.5,
              h->label, re, sum, h->phugoid_X_V, h->phugoid_drag_X_V);
      ENSURE_NEAR(sum, re, 1e-6 + 1e-6 * fabs(re));
      if (k == 0)
        ENSURE_NEAR(h->phugoid_X_V, h->phugoid_drag_X_V, 2e-3 * fabs(h->phugoid_drag_X_V));
      ENSURE(h->lanchester_zeta > 0 && h->short_period_omega > h->phugoid_omega);
    }
    free(m);
  }
}

/* The roll reversal through ml_step: at 20 m/s a finite time, longer with an aileron that
 * moves at only 5 deg/s (it needs 8 s to go from stop to stop) and at least the time a steady
 * full-aileron roll needs for the 60 deg (p b/2V = |Cl_da da_max / Clp|: the roll cannot be
 * faster than its steady rate for long). A failure means the reversal is not flown through
 * the model or the aileron's rate does not reach it. */
TEST(roll_reversal_finite_and_slower_with_a_slow_aileron) {
  ml_model *m = modes_model(0.5, NULL);
  ENSURE(m);
  ml_error err;
  double fast, slow;
  ENSURE(ml_roll_reversal(m, 20.0, 1000.0, 0.0, &fast, &err) == ML_OK);
  ENSURE(ml_roll_reversal(m, 20.0, 1000.0, 5.0, &slow, &err) == ML_OK);
  double d[ML_NRD], c0[ML_NCOEF], c1[ML_NCOEF];
  ml_glide_trim t;
  ENSURE(ml_trim_glide(m, 20.0, 1000.0, &t, &err) == ML_OK);
  ml_rotary_eval(&m->ac, t.alpha, d);
  ml_aero_coefficients(&m->ac, t.alpha, 0.0, (ml_controls){0, 0, 0}, c0);
  ml_aero_coefficients(&m->ac, t.alpha, 0.0, (ml_controls){0, 1, 0}, c1);
  double p_max = fabs((c1[ML_CL] - c0[ML_CL]) * m->ac.da_max_deg / d[ML_RD_CLP]) * 2.0 * 20.0 /
                 m->ac.span_m * (180.0 / M_PI);
  fprintf(stderr, "reversal at 20 m/s: %.2f s, slow aileron %.2f s; steady roll %.1f deg/s\n", fast,
          slow, p_max);
  ENSURE(isfinite(fast) && isfinite(slow));
  ENSURE(slow > fast);
  ENSURE(fast >= 60.0 / p_max);
  free(m);
}
