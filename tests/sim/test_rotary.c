/* test_rotary.c: the rotary derivatives of the geometry (src/sim/core/rotary.c, docs/model.md
 * section 4.4) against lifting-line and strip theory, the tail's closed forms, and their
 * continuity and dissipation over the whole envelope. */
#include "internal.h"
#include "sim_test.h"

/* A bare aircraft with a trapezoidal wing of aspect ratio AR, taper ratio and mean chord 1. */
static ml_aircraft wing_only(double AR, double taper) {
  ml_aircraft ac;
  memset(&ac, 0, sizeof ac);
  ac.span_m = AR;
  ac.area_m2 = AR;
  ac.chord_m = 1.0;
  ac.root_chord_m = 2.0 / (1.0 + taper);
  ac.tip_chord_m = taper * ac.root_chord_m;
  snprintf(ac.name, sizeof ac.name, "AR %g", AR);
  return ac;
}

static void wing_at(double AR, double taper, double CL, double d[ML_NRD], double *CLa) {
  ml_aircraft ac = wing_only(AR, taper);
  ml_error err;
  if (mli_rotary_wing(&ac, 0.0, CL, 0.0, d, CLa, &err) != ML_OK) {
    fprintf(stderr, "lattice: %s\n", err.msg);
    abort();
  }
}

/* Prandtl's lifting line for a rectangular wing of aspect ratio AR (chord 1, section slope
 * 2 pi), solved by Glauert's method with n odd and even terms at n stations: the roll
 * damping Clp = (pi AR / 4) A_2 for the antisymmetric wash alpha = -p^ cos(theta), p^ = 1. */
static double lifting_line_Clp(double AR) {
  enum { N = 40 };
  double A[N][N + 1];
  const double mu = 2.0 * M_PI * 1.0 / (4.0 * AR); /* a0 c / 4 b */
  for (int i = 0; i < N; i++) {
    double th = M_PI * (i + 1) / (N + 1), s = sin(th);
    for (int n = 1; n <= N; n++) A[i][n - 1] = sin(n * th) * (s + n * mu);
    A[i][N] = mu * (-cos(th)) * s;
  }
  for (int c = 0; c < N; c++) { /* Gaussian elimination with partial pivoting */
    int piv = c;
    for (int r = c + 1; r < N; r++)
      if (fabs(A[r][c]) > fabs(A[piv][c])) piv = r;
    for (int k = 0; k <= N; k++) {
      double t = A[c][k];
      A[c][k] = A[piv][k];
      A[piv][k] = t;
    }
    for (int r = 0; r < N; r++)
      if (r != c) {
        double f = A[r][c] / A[c][c];
        for (int k = c; k <= N; k++) A[r][k] -= f * A[c][k];
      }
  }
  double A2 = A[1][N] / A[1][1];
  return M_PI * AR / 4.0 * A2;
}

/* Clp of a rectangular wing from the lattice against the lifting line at AR 20 to 160: the
 * lifting line leaves out the chordwise extent of the wing, an error of order 1/AR, so their
 * difference halves at each doubling of AR (within 0.4 to 0.6) and is under 1 % at AR 160.
 * A failure means the roll's wash or the rolling moment of the strips is wrong (sign, the
 * factor 2V/b of p^, the strips' arms), or they converge to another limit. */
TEST(clp_against_lifting_line) {
  const double ARs[4] = {20.0, 40.0, 80.0, 160.0};
  double e[4];
  for (int i = 0; i < 4; i++) {
    double d[ML_NRD], CLa, ll = lifting_line_Clp(ARs[i]);
    wing_at(ARs[i], 1.0, 0.0, d, &CLa);
    e[i] = fabs(d[ML_RD_CLP] / ll - 1.0);
    fprintf(stderr, "AR %g: Clp lattice %.4f, lifting line %.4f (%.2f %%)\n", ARs[i], d[ML_RD_CLP],
            ll, 100.0 * e[i]);
    ENSURE(ll < 0.0 && d[ML_RD_CLP] < 0.0);
  }
  for (int i = 1; i < 4; i++) ENSURE(e[i] / e[i - 1] > 0.4 && e[i] / e[i - 1] < 0.6);
  ENSURE(e[3] < 0.01);
}

/* Clr and Cnp of an untapered wing approach the strip-theory limits C_L/3 and -C_L/6 (the
 * uniform loading's; an elliptic loading's are C_L/4 and -C_L/8) as the aspect ratio grows:
 * the error shrinks at every doubling and is small at AR 200. A tapered wing (0.4, near
 * elliptic loading) approaches strip theory's C_L (1 + 3 lambda) / (6 (1 + lambda)) and half
 * that for -Cnp. At alpha = 0 body and stability axes agree. A failure means the yaw's speed
 * change or the roll's tilt of the lift is wrong. */
TEST(clr_cnp_strip_theory_limits) {
  const double CL = 0.5, ARs[3] = {50.0, 100.0, 200.0};
  const double tapers[2] = {1.0, 0.4};
  for (int t = 0; t < 2; t++) {
    double lam = tapers[t], k = (1 + 3 * lam) / (6 * (1 + lam));
    double e_lr[3], e_np[3];
    for (int i = 0; i < 3; i++) {
      double d[ML_NRD];
      wing_at(ARs[i], lam, CL, d, NULL);
      e_lr[i] = fabs(d[ML_RD_CLR] / (k * CL) - 1.0);
      e_np[i] = fabs(d[ML_RD_CNP] / (-0.5 * k * CL) - 1.0);
      fprintf(stderr, "taper %g AR %g: Clr/C_L %.4f Cnp/C_L %.4f (strip %.4f, %.4f)\n", lam, ARs[i],
              d[ML_RD_CLR] / CL, d[ML_RD_CNP] / CL, k, -0.5 * k);
      ENSURE(d[ML_RD_CLR] > 0.0 && d[ML_RD_CNP] < 0.0);
    }
    ENSURE(e_lr[1] < e_lr[0] && e_lr[2] < e_lr[1]);
    ENSURE(e_np[1] < e_np[0] && e_np[2] < e_np[1]);
    ENSURE(e_lr[2] < 0.04);
    ENSURE(e_np[2] < 0.10);
  }
}

/* The built-in aircraft's table (source = geometry). */
static const ml_aircraft *builtin(void) {
  static ml_model m;
  model_from(&m, "[scenario]\nname = t\n[initial]\nh_m = 1000\nV_mps = 12\n");
  return &m.ac;
}

/* Helmbold's lift slope of a low-aspect-ratio surface, 2 pi A / (2 + sqrt(A^2 + 4)) per rad
 * (within a few per cent of lifting-surface results for straight wings). */
static double helmbold(double A) { return 2.0 * M_PI * A / (2.0 + sqrt(A * A + 4.0)); }

/* The tail's Cmq against -2 a_t V_H l_t / c with Helmbold's slope (6 %: the formula's own
 * accuracy for a tapered surface), and the same with the lattice's slope to rounding. A
 * failure means the tail's arm or volume enters wrongly. */
TEST(tail_cmq_closed_form) {
  const ml_aircraft *ac = builtin();
  const ml_tail *t = &ac->tail;
  ENSURE(ac->rotary.built && ac->damping_source == ML_DAMPING_GEOMETRY);
  double VH = t->ht_area_m2 * t->ht_arm_m / (ac->area_m2 * ac->chord_m);
  double lc = t->ht_arm_m / ac->chord_m;
  double Cmq = ac->rotary.tail[ML_RD_CMQ][0];
  fprintf(stderr, "V_H %.3f, l_t/c %.2f, a_t %.3f (Helmbold %.3f): Cmq %.2f\n", VH, lc,
          ac->rotary.ht_CL_alpha, helmbold(t->ht_aspect), Cmq);
  ENSURE_NEAR(Cmq / (-2.0 * helmbold(t->ht_aspect) * VH * lc), 1.0, 0.06);
  ENSURE_NEAR(Cmq, -2.0 * ac->rotary.ht_CL_alpha * VH * lc, 1e-12 * fabs(Cmq));
  /* the tail volume coefficients the aircraft file says it was sized for */
  ENSURE_NEAR(VH, 0.55, 0.01);
  ENSURE_NEAR(t->fin_area_m2 * t->fin_arm_m / (ac->area_m2 * ac->span_m), 0.022, 0.001);
  for (int i = 0; i < ML_RD_NA; i++) ENSURE(ac->rotary.wing[ML_RD_CMQ][i] == 0.0);
}

/* Continuity in alpha over the whole circle: sampled every 0.01 deg from -180 to 180 deg the
 * derivatives never jump by more than their largest slope allows over a sample (plus
 * rounding), including across the data's edges and at +-180 deg, where both sides fade into
 * the same zero-lift values. A failure means a jump in a damping moment as alpha crosses
 * the edge of the data. */
TEST(continuous_in_alpha) {
  const ml_aircraft *ac = builtin();
  double prev[ML_NRD], d[ML_NRD], worst = 0.0;
  const double h = 0.01;
  ml_rotary_eval(ac, -M_PI, prev);
  for (double a = -180.0 + h; a <= 180.0 + 1e-9; a += h) {
    ml_rotary_eval(ac, a * D2R, d);
    for (int k = 0; k < ML_NRD; k++) {
      double jump = fabs(d[k] - prev[k]) / fmax(1.0, fabs(d[k]));
      worst = fmax(worst, jump);
      prev[k] = d[k];
    }
  }
  fprintf(stderr, "largest relative change over 0.01 deg: %.3g\n", worst);
  ENSURE(worst < 1e-3);
  double lo[ML_NRD], hi[ML_NRD];
  ml_rotary_eval(ac, -M_PI, lo);
  ml_rotary_eval(ac, M_PI, hi);
  for (int k = 0; k < ML_NRD; k++) ENSURE(lo[k] == hi[k] && hi[k] == ac->rotary.zero_lift[k]);
  /* at the nodes the spline is the table */
  for (int i = 0; i < ML_RD_NA; i++) {
    ml_rotary_eval(ac, ac->rotary.alpha_deg[i] * D2R, d);
    for (int k = 0; k < ML_NRD; k++)
      ENSURE_NEAR(d[k], ac->rotary.total[k][i], 1e-12 * fmax(1.0, fabs(d[k])));
  }
}

/* The rotary moments alone dissipate: with the rates' power Q . omega a quadratic form in
 * (p, r) and q, its symmetric part is negative semi-definite at every alpha of the circle
 * (Clp <= 0, Cnr <= 0, 4 Clp Cnr >= (Clr + Cnp)^2; Cmq <= 0). A failure means a rotation
 * could feed itself from the damping: energy from nowhere. */
TEST(damping_dissipates_everywhere) {
  const ml_aircraft *ac = builtin();
  for (double a = -180.0; a <= 180.0; a += 0.25) {
    double d[ML_NRD];
    ml_rotary_eval(ac, a * D2R, d);
    double cross = d[ML_RD_CLR] + d[ML_RD_CNP];
    ENSURE(d[ML_RD_CLP] < 0.0 && d[ML_RD_CNR] < 0.0 && d[ML_RD_CMQ] < 0.0);
    ENSURE(4.0 * d[ML_RD_CLP] * d[ML_RD_CNR] >= cross * cross);
  }
}

/* The scenario's [aircraft] damping chooses: geometry, constants, on (the file's: geometry
 * here), off. A failure means --set aircraft.damping=constants does not fly today's model. */
TEST(scenario_chooses_the_source) {
  static const char *const words[] = {"geometry", "constants", "on", "off"};
  static const int src[] = {ML_DAMPING_GEOMETRY, ML_DAMPING_CONSTANTS, ML_DAMPING_GEOMETRY,
                            ML_DAMPING_GEOMETRY};
  static ml_model m;
  for (int i = 0; i < 4; i++) {
    char text[256];
    snprintf(text, sizeof text,
             "[scenario]\nname = t\n[aircraft]\ndamping = %s\n[initial]\n"
             "h_m = 1000\nV_mps = 12\n",
             words[i]);
    model_from(&m, text);
    ENSURE(m.ac.damping == (i != 3));
    ENSURE((int)m.ac.damping_source == src[i]);
  }
  double d[ML_NRD];
  ml_rotary_eval(&m.ac, 0.1, d); /* off keeps the source; the dynamics skip it */
  model_from(&m, "[scenario]\nname = t\n[aircraft]\ndamping = constants\n[initial]\nh_m = 1000\n"
                 "V_mps = 12\n");
  ml_rotary_eval(&m.ac, 0.1, d);
  ENSURE(d[ML_RD_CLP] == -0.80 && d[ML_RD_CLR] == 0.40 && d[ML_RD_CMQ] == -25.0);
  ENSURE(d[ML_RD_CYR] == 0.0);
}
