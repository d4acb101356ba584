/* Polars and hodographs with a constant microlift coefficient (docs/model.md section 8, Fig. 4). */
#include "microlift.h"
#include "test.h"

static const double k_d2r = M_PI / 180.0;

static double table_AR(const ml_aircraft *ac) { return ac->span_m * ac->span_m / ac->area_m2; }

/* With AR_N = AR and C_Lm = 0 the correction vanishes, so at the table's nodes (beta = 0) the
 * polar must give the table's own wind-axis C_L = Cx sin a - Cz cos a and
 * C_D = -(Cx cos a + Cz sin a) from the raw node values. A mismatch means the polar does not
 * use the table (or its axes) as the simulator does. */
TEST(polar_reproduces_table_nodes) {
  ml_aircraft ac;
  ml_error err;
  ENSURE(ml_aircraft_default(&ac, &err) == ML_OK);
  ml_polar_spec p = {1000.0, 10.0, table_AR(&ac), 0.0, 1000.0};
  int jb = -1;
  for (int j = 0; j < ML_AERO_NB; j++)
    if (ac.aero.beta_deg[j] == 0.0) jb = j;
  ENSURE(jb >= 0);
  for (int i = 0; i < ML_AERO_NA; i++) {
    double a = ac.aero.alpha_deg[i] * k_d2r;
    double Cx = ac.aero.node[ML_CX][i][jb], Cz = ac.aero.node[ML_CZ][i][jb];
    ml_polar_point q;
    ml_polar_eval(&ac, &p, a, &q);
    ENSURE_NEAR(q.CL, Cx * sin(a) - Cz * cos(a), 1e-12);
    ENSURE_NEAR(q.CD, -(Cx * cos(a) + Cz * sin(a)), 1e-12);
  }
}

/* The Oswald factor is defined as dC_L^2/dC_D / (pi AR) at alpha = 0: a central difference of
 * the polar's own C_L and C_D (AR_N = AR) must give the same number. docs/model.md section 8 quotes
 * about 0.43 for this table; a different definition (per degree, body axes) lands far from it. */
TEST(polar_oswald_factor) {
  ml_aircraft ac;
  ml_error err;
  ENSURE(ml_aircraft_default(&ac, &err) == ML_OK);
  ml_polar_spec p = {1000.0, 10.0, table_AR(&ac), 0.0, 1000.0};
  double h = 1e-4;
  ml_polar_point qm, qp;
  ml_polar_eval(&ac, &p, -h, &qm);
  ml_polar_eval(&ac, &p, h, &qp);
  double e_fd = (qp.CL * qp.CL - qm.CL * qm.CL) / (qp.CD - qm.CD) / (M_PI * table_AR(&ac));
  double e = ml_polar_oswald(&ac);
  ENSURE_NEAR(e, e_fd, 1e-5);
  ENSURE(e > 0.3 && e < 0.6);
}

/* C_Lm adds to the lift and not to the drag: at the same alpha the drag is that of C_Lm = 0,
 * and the steady glide balances the weight, (C_L + C_Lm, C_D) qbar S = W (cos g, sin g).
 * The induced-drag correction scales as induced drag does, checked by its scaling rather than
 * by its formula: at one alpha the drag changes with 1/AR_N (AR_N 5 and 10 against 20: the
 * differences are in the ratio (1/5 - 1/20) / (1/10 - 1/20) = 3), and at one AR_N the change
 * goes with the circulation C_L squared, whatever C_Lm adds. */
TEST(polar_microlift_adds_lift_not_drag) {
  ml_aircraft ac;
  ml_error err;
  ENSURE(ml_aircraft_default(&ac, &err) == ML_OK);
  for (int ia = 0; ia <= 8; ia += 8) { /* the induced-drag scaling, where C_L is well off 0 */
    double a = ia * k_d2r, CD[3], CL[3];
    for (int k = 0; k < 3; k++) {
      ml_polar_spec p = {1000.0, 10.0, k == 2 ? 20.0 : 5.0 * (k + 1), 0.3, 1000.0};
      ml_polar_point q;
      ENSURE(ml_polar_eval(&ac, &p, a, &q) == 0);
      CD[k] = q.CD, CL[k] = q.CL;
    }
    ENSURE_NEAR(CL[0], CL[2], 1e-15); /* the circulation lift does not depend on AR_N */
    ENSURE_NEAR((CD[0] - CD[2]) / (CD[1] - CD[2]), 3.0, 1e-9);
    double a2 = (ia + 4) * k_d2r;
    ml_polar_spec p5 = {1000.0, 10.0, 5.0, 0.3, 1000.0}, p20 = p5;
    p20.AR_N = 20.0;
    ml_polar_point q5, q20;
    ENSURE(ml_polar_eval(&ac, &p5, a2, &q5) == 0 && ml_polar_eval(&ac, &p20, a2, &q20) == 0);
    ENSURE_NEAR((q5.CD - q20.CD) / (CD[0] - CD[2]), (q5.CL * q5.CL) / (CL[0] * CL[0]), 1e-9);
  }
  for (int k = 0; k < 3; k++) {
    double AR_N = 5.0 * (k + 1);
    ml_polar_spec p0 = {1000.0, 10.0, AR_N, 0.0, 1000.0}, p3 = p0;
    p3.CLm = 0.3;
    for (int ia = -4; ia <= 12; ia += 4) {
      double a = ia * k_d2r;
      ml_polar_point q0, q3;
      ENSURE(ml_polar_eval(&ac, &p0, a, &q0) == 0);
      ENSURE(ml_polar_eval(&ac, &p3, a, &q3) == 0);
      ENSURE_NEAR(q3.CD, q0.CD, 1e-15);
      ENSURE_NEAR(q3.CL, q0.CL, 1e-15);
      ENSURE_NEAR(q3.efficiency, (q3.CL + 0.3) / q3.CD, 1e-12);
      double qS = 0.5 * ml_isa_density(1000.0) * q3.V * q3.V * 10.0;
      ENSURE_NEAR(qS * hypot(q3.CL + 0.3, q3.CD), 1000.0, 1e-9);
      ENSURE_NEAR(q3.sink / q3.V_horiz, q3.CD / (q3.CL + 0.3), 1e-12);
    }
  }
}

/* The reported optima are the optima: no alpha on a fine grid over the table's range beats the
 * maximum efficiency or the minimum sink, and microlift raises the maximum efficiency. */
TEST(polar_best_points_are_optimal) {
  ml_aircraft ac;
  ml_error err;
  ENSURE(ml_aircraft_default(&ac, &err) == ML_OK);
  for (int k = 0; k < 3; k++)
    for (int c = 0; c <= 5; c += 5) {
      ml_polar_spec p = {1000.0, 10.0, 5.0 * (k + 1), 0.1 * c, 1000.0};
      ml_polar_best b;
      ENSURE(ml_polar_best_points(&ac, &p, &b, &err) == ML_OK);
      for (int i = 0; i <= 5000; i++) {
        ml_polar_point q;
        if (ml_polar_eval(&ac, &p, (-25.0 + 0.01 * i) * k_d2r, &q) != 0) continue;
        ENSURE(q.efficiency <= b.max_eff.efficiency * (1.0 + 1e-12));
        ENSURE(q.sink >= b.min_sink.sink * (1.0 - 1e-12));
      }
      if (c > 0) {
        ml_polar_spec p0 = p;
        p0.CLm = 0.0;
        ml_polar_best b0;
        ENSURE(ml_polar_best_points(&ac, &p0, &b0, &err) == ML_OK);
        ENSURE(b.max_eff.efficiency > b0.max_eff.efficiency);
        ENSURE(b.min_sink.sink < b0.min_sink.sink);
      }
    }
}
