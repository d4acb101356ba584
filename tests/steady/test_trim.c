/* Trim in a body-axes updraft gradient (docs/model.md section 8, Fig. 5). */
#include <stdlib.h>
#include <string.h>

#include "microlift.h"
#include "test.h"

static const double k_d2r = M_PI / 180.0;

/* The built-in aircraft with M = diag(0, 0, ratio m), as the Fig. 5 trim uses (ratio 0.5). */
static ml_model *steady_model(double ratio) {
  ml_model *m = malloc(sizeof *m);
  ml_error err;
  if (!m || ml_aircraft_default(&m->ac, &err) != ML_OK) {
    free(m);
    return NULL;
  }
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) m->ac.apparent_mass[i][j] = 0.0;
  m->ac.apparent_mass[2][2] = ratio * m->ac.mass_kg;
  ml_model_defaults(m);
  if (ml_model_finish(m, &err) != ML_OK) {
    free(m);
    return NULL;
  }
  return m;
}

/* A sweep like Fig. 5 (beta -15..15 deg, dU/dy_B 0..0.5 1/s, with and without dU/dx_B), with
 * continuation: every point must converge with all six balances below 1e-9 of the weight
 * (moments of weight x span or chord). A larger residual means the reported trim is not an
 * equilibrium of the model, so its sink rate and efficiency would be wrong. */
TEST(trim_sweep_residuals) {
  ml_model *m = steady_model(0.5);
  ENSURE(m);
  double W = m->ac.mass_kg * ML_G0;
  const double dUdx[2] = {0.0, 0.2};
  for (int ix = 0; ix < 2; ix++)
    for (int g = 0; g <= 5; g++) {
      ml_trim prev;
      int have = 0;
      for (int b = -15; b <= 15; b += 3) {
        ml_trim t;
        ml_error err;
        ml_status st = ml_trim_steady(m, 10.0, 1000.0, b * k_d2r, dUdx[ix], 0.1 * g,
                                      have ? &prev : NULL, &t, &err);
        if (st != ML_OK) fprintf(stderr, "%s\n", err.msg);
        ENSURE(st == ML_OK);
        ENSURE(t.converged && t.within_limits);
        ENSURE(t.max_residual < 1e-9);
        for (int k = 0; k < 3; k++) ENSURE(fabs(t.residual[k]) < 1e-9 * W);
        for (int k = 3; k < 6; k++) ENSURE(fabs(t.residual[k]) < 1e-9 * W * m->ac.span_m);
        prev = t;
        have = 1;
      }
    }
  free(m);
}

/* With no gradient and no sideslip the six-equation trim must be the calm wings-level glide
 * of the core (ml_trim_glide): same alpha, theta, elevator and sink, with phi, da, dr zero.
 * A difference means the two trims do not solve the same equations of motion. */
TEST(zero_gradient_equals_glide_trim) {
  ml_model *m = steady_model(0.5);
  ENSURE(m);
  const double V[4] = {8.0, 10.0, 15.0, 25.0};
  for (int k = 0; k < 4; k++) {
    ml_trim t;
    ml_glide_trim g;
    ml_error err;
    ENSURE(ml_trim_steady(m, V[k], 1000.0, 0.0, 0.0, 0.0, NULL, &t, &err) == ML_OK);
    ENSURE(ml_trim_glide(m, V[k], 1000.0, &g, &err) == ML_OK);
    ENSURE_NEAR(t.alpha, g.alpha, 1e-9);
    ENSURE_NEAR(t.theta, g.theta, 1e-9);
    ENSURE_NEAR(t.ctl.de, g.de, 1e-7);
    ENSURE_NEAR(t.sink, g.sink, 1e-9);
    ENSURE_NEAR(t.efficiency, g.LD, 1e-8 * g.LD);
    ENSURE_SMALL(t.phi, 1e-9);
    ENSURE_SMALL(t.ctl.da, 1e-7);
    ENSURE_SMALL(t.ctl.dr, 1e-7);
  }
  free(m);
}

/* The glide every flight starts from is an equilibrium of the equations ml_step integrates,
 * for every apparent-mass model: at the trimmed state in calm air v' and omega' vanish. With
 * kirchhoff the Munk moment -v x M v is part of the pitch balance; a glide trim that left it
 * out (as the simulator's did when it had a solver of its own) starts kirchhoff flights
 * pitching, and omega_y' is then about M33 V^2 sin(alpha) cos(alpha) / J_yy, tens of
 * deg/s^2. Where the elevator cannot hold that moment there is no glide, and the trim says
 * so with the reason. */
TEST(glide_trim_is_an_equilibrium_of_every_model) {
  const struct { double ratio, V; } pt[3] = {{0.3, 12.0}, {1.0, 18.0}, {0.06, 10.0}};
  for (int a = ML_AMM_TRANSLATIONAL; a <= ML_AMM_KIRCHHOFF; a++)
    for (int k = 0; k < 3; k++) {
      ml_model *m = steady_model(pt[k].ratio);
      ENSURE(m);
      m->ac.apparent_mass_model = (ml_apparent_mass_model)a;
      ml_error err;
      ENSURE(ml_model_finish(m, &err) == ML_OK);
      ml_glide_trim g;
      ENSURE(ml_trim_glide(m, pt[k].V, 1000.0, &g, &err) == ML_OK);
      ml_state s;
      double r[3] = {0.0, 0.0, -1000.0};
      ml_state_set(m, &s, r, pt[k].V, g.alpha, 0.0, 0.0, g.theta, 0.0, NULL);
      ml_controls ctl = {g.de, 0.0, 0.0};
      ml_xvec dx;
      ml_derivatives(m, &s, ctl, &dx, NULL);
      for (int i = 0; i < 3; i++) {
        ENSURE_SMALL(dx.v[i], 1e-9 * ML_G0);
        ENSURE_SMALL(dx.omega[i], 1e-9);
      }
      free(m);
    }
  /* kirchhoff with M33 = m/2 at 12 m/s: the elevator's range is less than the Munk moment */
  ml_model *m = steady_model(0.5);
  ENSURE(m);
  m->ac.apparent_mass_model = ML_AMM_KIRCHHOFF;
  ml_error err;
  ENSURE(ml_model_finish(m, &err) == ML_OK);
  ml_glide_trim g;
  ENSURE(ml_trim_glide(m, 12.0, 1000.0, &g, &err) == ML_EINPUT);
  ENSURE(strstr(err.msg, "Munk moment") != NULL);
  free(m);
}

/* The aircraft is left-right symmetric: flipping the sideslip and the lateral gradient
 * together is the mirror image of the same flight, so alpha, elevator, sink and efficiency
 * are equal and phi, da, dr change sign. A mismatch means a sign error in the lateral
 * microlift, the mirrored table or the lateral control increments. */
TEST(mirror_beta_and_gradient) {
  ml_model *m = steady_model(0.5);
  ENSURE(m);
  const double cases[3][3] = {{7.0, 0.3, 0.0}, {12.0, 0.5, 0.1}, {-4.0, 0.2, -0.1}};
  for (int k = 0; k < 3; k++) {
    ml_trim a, b;
    ml_error err;
    double beta = cases[k][0] * k_d2r, dUdy = cases[k][1], dUdx = cases[k][2];
    ENSURE(ml_trim_steady(m, 10.0, 1000.0, beta, dUdx, dUdy, NULL, &a, &err) == ML_OK);
    ENSURE(ml_trim_steady(m, 10.0, 1000.0, -beta, dUdx, -dUdy, NULL, &b, &err) == ML_OK);
    ENSURE_NEAR(a.alpha, b.alpha, 1e-10);
    ENSURE_NEAR(a.theta, b.theta, 1e-10);
    ENSURE_NEAR(a.ctl.de, b.ctl.de, 1e-8);
    ENSURE_NEAR(a.sink, b.sink, 1e-10);
    ENSURE_NEAR(a.efficiency, b.efficiency, 1e-9);
    ENSURE_NEAR(a.CLm, b.CLm, 1e-12);
    ENSURE_NEAR(a.phi, -b.phi, 1e-10);
    ENSURE_NEAR(a.ctl.da, -b.ctl.da, 1e-8);
    ENSURE_NEAR(a.ctl.dr, -b.ctl.dr, 1e-8);
    /* and the lateral gradient does something: the mirrored pair differs from no gradient */
    ml_trim c;
    ENSURE(ml_trim_steady(m, 10.0, 1000.0, beta, dUdx, 0.0, NULL, &c, &err) == ML_OK);
    ENSURE(fabs(c.sink - a.sink) > 1e-3);
  }
  free(m);
}

/* The trim's signed microlift coefficient must be the paper's Eq. 21,
 * C_Lm = (2 M33 / (rho S V)) (dU/dx cos(alpha) cos(beta) + dU/dy sin(beta)), at the trimmed
 * alpha and beta: the projection keeps |F^_m| = M33 |(G_B v)_z| and points it to the lift side
 * when the bracket is positive. A mismatch means F^_m or its projection is wrong. */
TEST(trim_CLm_is_eq21) {
  ml_model *m = steady_model(0.5);
  ENSURE(m);
  const double cases[5][4] = {{10, 10, 0.0, 0.5},
                              {10, -6, 0.0, 0.3},
                              {15, 4, 0.3, 0.2},
                              {10, 0, 0.4, 0.0},
                              {12, -12, -0.2, 0.4}};
  for (int k = 0; k < 5; k++) {
    ml_trim t;
    ml_error err;
    double V = cases[k][0], beta = cases[k][1] * k_d2r;
    ENSURE(ml_trim_steady(m, V, 1000.0, beta, cases[k][2], cases[k][3], NULL, &t, &err) == ML_OK);
    double rho = ml_isa_density(1000.0), M33 = m->ac.apparent_mass[2][2];
    double eq21 = 2.0 * M33 / (rho * m->ac.area_m2 * V) *
                  (cases[k][2] * cos(t.alpha) * cos(beta) + cases[k][3] * sin(beta));
    ENSURE(fabs(eq21) > 1e-3);
    ENSURE_NEAR(t.CLm, eq21, 1e-12);
  }
  free(m);
}

/* In a steady glide the forces other than the weight balance it, and F_m is perpendicular to
 * v_r, so the efficiency |(F_A + F_m) perp| / D is the cotangent of the glide angle and the
 * sink rate is V sin(-gamma). A mismatch means the efficiency or sink is not computed from
 * the same forces that the balance uses. */
TEST(efficiency_is_cot_glide_angle) {
  ml_model *m = steady_model(0.5);
  ENSURE(m);
  for (int b = -12; b <= 12; b += 6) {
    ml_trim t;
    ml_error err;
    ENSURE(ml_trim_steady(m, 11.0, 500.0, b * k_d2r, 0.1, 0.4, NULL, &t, &err) == ML_OK);
    ENSURE(t.gamma < 0.0);
    ENSURE_NEAR(t.efficiency, -1.0 / tan(t.gamma), 1e-9 * t.efficiency);
    ENSURE_NEAR(t.sink, -t.V * sin(t.gamma), 1e-12);
  }
  free(m);
}

/* Run a trimmed point through ml_step (the simulator's only step) in calm air at constant
 * density, with chi = 0 so that the reduced gradient G keeps the trim's value: the flight must
 * stay put (airspeed, alpha, beta, attitude, rates) for 3 s. Drift means the trim is not an
 * equilibrium of the integrated equations. The glide's spiral and phugoid are unstable, so
 * the tolerance is what 1e-12 residuals grow to in 3 s, far below a mis-trim's drift. */
TEST(trimmed_point_stays_put_in_simulator) {
  ml_model *m = steady_model(0.5);
  ENSURE(m);
  m->rho_fixed = ml_isa_density(1000.0);
  m->chi = 0.0;
  const double cases[3][3] = {{0.0, 0.0, 10.0}, {8.0, 0.0, 12.0}, {10.0, 0.4, 10.0}};
  for (int k = 0; k < 3; k++) {
    ml_trim t;
    ml_error err;
    ENSURE(ml_trim_steady(m, cases[k][2], 1000.0, cases[k][0] * k_d2r, 0.0, cases[k][1], NULL, &t,
                          &err) == ML_OK);
    ml_state s;
    ml_trim_state(m, &t, &s);
    ml_derived d0, d;
    ml_derive(m, &s, &d0);
    ENSURE_NEAR(d0.alpha, t.alpha, 1e-12);
    ENSURE_NEAR(d0.beta, t.beta, 1e-12);
    ENSURE_NEAR(d0.CLm, t.CLm, 1e-12);
    ml_control_source hold = {.at = NULL, .law = NULL};
    for (int i = 0; i < 600; i++) ENSURE(ml_step(m, &s, &hold) == ML_STEP_OK);
    ml_derive(m, &s, &d);
    ENSURE_NEAR(d.V, t.V, 1e-7);
    ENSURE_NEAR(d.alpha, t.alpha, 1e-8);
    ENSURE_NEAR(d.beta, t.beta, 1e-8);
    ENSURE_NEAR(d.phi, t.phi, 1e-8);
    ENSURE_NEAR(d.theta, t.theta, 1e-8);
    for (int j = 0; j < 3; j++) ENSURE_SMALL(s.x.omega[j], 1e-8);
    ENSURE_NEAR(d.h, 1000.0 - 3.0 * t.sink, 1e-5);
  }
  free(m);
}

/* Conditions a trim cannot have are input errors; a trim that needs sideslip beyond the data
 * is reported (within_limits = 0, ML_ERUNTIME), never a silent number. */
TEST(trim_limits_and_bad_input) {
  ml_model *m = steady_model(0.5);
  ENSURE(m);
  ml_trim t;
  ml_error err;
  ENSURE(ml_trim_steady(m, -5.0, 1000.0, 0.0, 0.0, 0.0, NULL, &t, &err) == ML_EINPUT);
  ENSURE(ml_trim_steady(m, 0.0, 1000.0, 0.0, 0.0, 0.0, NULL, &t, &err) == ML_EINPUT);
  ENSURE(ml_trim_steady(m, 10.0, 1000.0, NAN, 0.0, 0.0, NULL, &t, &err) == ML_EINPUT);
  ENSURE(ml_trim_steady(m, 10.0, 1000.0, 20.0 * k_d2r, 0.0, 0.0, NULL, &t, &err) == ML_ERUNTIME);
  ENSURE(!t.within_limits);
  ENSURE(strstr(err.msg, "outside the aerodynamic data") != NULL);
  /* an elevator limit below what the glide needs: reported with the deflection it needs */
  ml_glide_trim g;
  ENSURE(ml_trim_glide(m, 10.0, 1000.0, &g, &err) == ML_OK);
  m->ac.de_max_deg = 0.5 * fabs(g.de);
  ENSURE(ml_trim_steady(m, 10.0, 1000.0, 0.0, 0.0, 0.0, NULL, &t, &err) == ML_ERUNTIME);
  ENSURE(t.converged && !t.within_limits);
  ENSURE(strstr(err.msg, "beyond the limits") != NULL);
  ENSURE_NEAR(t.ctl.de, g.de, 1e-7);
  free(m);
}
