/* test_aero.c: the aerodynamic spline, the atmosphere and the wind fields. */
#include <gsl/gsl_interp2d.h>
#include <gsl/gsl_spline.h>
#include <gsl/gsl_spline2d.h>

#include "microlift.h"
#include "test.h"

static const ml_aircraft *aircraft(void) {
  static ml_aircraft ac;
  static int done = 0;
  if (!done) {
    ml_error err;
    if (ml_aircraft_default(&ac, &err) != ML_OK) {
      fprintf(stderr, "%s\n", err.msg);
      abort();
    }
    done = 1;
  }
  return &ac;
}

/* The spline passes through every node of the mirrored table exactly (to rounding): a miss
 * would mean the interpolant is not the table's, e.g. wrong mirroring or cell indexing. */
TEST(spline_reproduces_nodes) {
  const ml_aero_table *t = &aircraft()->aero;
  for (int i = 0; i < ML_AERO_NA; i++)
    for (int j = 0; j < ML_AERO_NB; j++) {
      double c[ML_NCOEF];
      int out;
      ml_aero_eval(t, t->alpha_deg[i], t->beta_deg[j], c, &out);
      ENSURE(out == 0);
      for (int k = 0; k < ML_NCOEF; k++) ENSURE_NEAR(c[k], t->node[k][i][j], 1e-14);
    }
}

/* The table file's values land in the nodes, mirrored with the parity of each coefficient:
 * Cx, Cz, Cm even in beta, Cy, Cl, Cn odd. A failure means a wrong sign convention for
 * sideslip, which would make the aircraft's lateral response mirror-wrong. */
TEST(beta_parity) {
  const ml_aero_table *t = &aircraft()->aero;
  /* row "10,5,0.1630,-0.0170,-1.7000,-0.00580,-0.0200,0.00270" of Table 1 */
  ENSURE_NEAR(t->node[ML_CY][7][4], -0.0170, 1e-15);
  ENSURE_NEAR(t->node[ML_CY][7][2], 0.0170, 1e-15);
  ENSURE_NEAR(t->node[ML_CZ][7][2], -1.7000, 1e-15);
  const double parity[ML_NCOEF] = {1, -1, 1, -1, 1, -1};
  for (double a = -24.0; a <= 24.0; a += 1.7)
    for (double b = 0.3; b <= 15.0; b += 1.1) {
      double cp[ML_NCOEF], cm[ML_NCOEF];
      ml_aero_eval(t, a, b, cp, NULL);
      ml_aero_eval(t, a, -b, cm, NULL);
      for (int k = 0; k < ML_NCOEF; k++) ENSURE_NEAR(cm[k], parity[k] * cp[k], 1e-13);
    }
}

/* Our Hermite-patch evaluation equals GSL's gsl_spline2d bicubic evaluation, and both equal
 * an independent tensor-product natural cubic spline (a spline along beta at every alpha
 * node, then a spline along alpha): the interpolant of docs/model.md section 4. A failure means the
 * fast path is not the documented interpolant. */
TEST(spline_matches_gsl_and_spline_of_splines) {
  const ml_aero_table *t = &aircraft()->aero;
  for (int k = 0; k < ML_NCOEF; k++) {
    double z[ML_AERO_NA * ML_AERO_NB];
    gsl_spline2d *sp = gsl_spline2d_alloc(gsl_interp2d_bicubic, ML_AERO_NA, ML_AERO_NB);
    for (int i = 0; i < ML_AERO_NA; i++)
      for (int j = 0; j < ML_AERO_NB; j++)
        gsl_spline2d_set(sp, z, (size_t)i, (size_t)j, t->node[k][i][j]);
    gsl_spline2d_init(sp, t->alpha_deg, t->beta_deg, z, ML_AERO_NA, ML_AERO_NB);
    for (double a = -25.0; a <= 25.0; a += 0.37)
      for (double b = -15.0; b <= 15.0; b += 0.53) {
        double c[ML_NCOEF];
        ml_aero_eval(t, a, b, c, NULL);
        double g = gsl_spline2d_eval(sp, a, b, NULL, NULL);
        /* spline of splines */
        double col[ML_AERO_NA];
        for (int i = 0; i < ML_AERO_NA; i++) {
          gsl_spline *s1 = gsl_spline_alloc(gsl_interp_cspline, ML_AERO_NB);
          gsl_spline_init(s1, t->beta_deg, t->node[k][i], ML_AERO_NB);
          col[i] = gsl_spline_eval(s1, b, NULL);
          gsl_spline_free(s1);
        }
        gsl_spline *s2 = gsl_spline_alloc(gsl_interp_cspline, ML_AERO_NA);
        gsl_spline_init(s2, t->alpha_deg, col, ML_AERO_NA);
        double ss = gsl_spline_eval(s2, a, NULL);
        gsl_spline_free(s2);
        ENSURE_NEAR(c[k], g, 1e-12);
        ENSURE_NEAR(c[k], ss, 1e-12);
      }
    gsl_spline2d_free(sp);
  }
}

/* The spline is C1 across cell boundaries: value and both slopes agree when approached
 * from either side of every interior node line. A jump in slope would put kinks in the
 * drag polar and make trim and optimization ill-conditioned. */
TEST(spline_is_c1_across_nodes) {
  const ml_aero_table *t = &aircraft()->aero;
  const double eps = 1e-9;
  for (int i = 1; i + 1 < ML_AERO_NA; i++)
    for (double b = -14.5; b <= 14.5; b += 1.3) {
      double a = t->alpha_deg[i];
      double c0[ML_NCOEF], da0[ML_NCOEF], db0[ML_NCOEF], c1[ML_NCOEF], da1[ML_NCOEF], db1[ML_NCOEF];
      ml_aero_eval_deriv(t, a - eps, b, c0, da0, db0);
      ml_aero_eval_deriv(t, a + eps, b, c1, da1, db1);
      for (int k = 0; k < ML_NCOEF; k++) {
        ENSURE_NEAR(c0[k], c1[k], 1e-8);
        ENSURE_NEAR(da0[k], da1[k], 1e-7);
        ENSURE_NEAR(db0[k], db1[k], 1e-7);
      }
    }
  for (int j = 1; j + 1 < ML_AERO_NB; j++)
    for (double a = -24.5; a <= 24.5; a += 1.3) {
      double b = t->beta_deg[j];
      double c0[ML_NCOEF], da0[ML_NCOEF], db0[ML_NCOEF], c1[ML_NCOEF], da1[ML_NCOEF], db1[ML_NCOEF];
      ml_aero_eval_deriv(t, a, b - eps, c0, da0, db0);
      ml_aero_eval_deriv(t, a, b + eps, c1, da1, db1);
      for (int k = 0; k < ML_NCOEF; k++) {
        ENSURE_NEAR(c0[k], c1[k], 1e-8);
        ENSURE_NEAR(da0[k], da1[k], 1e-7);
        ENSURE_NEAR(db0[k], db1[k], 1e-7);
      }
    }
}

/* The analytic derivatives of the patches agree with central differences of the values. */
TEST(spline_derivatives_match_differences) {
  const ml_aero_table *t = &aircraft()->aero;
  const double h = 1e-5;
  for (double a = -23.3; a <= 23.3; a += 2.9)
    for (double b = -13.1; b <= 13.1; b += 2.3) {
      double c[ML_NCOEF], da[ML_NCOEF], db[ML_NCOEF], p[ML_NCOEF], q[ML_NCOEF];
      ml_aero_eval_deriv(t, a, b, c, da, db);
      ml_aero_eval(t, a + h, b, p, NULL);
      ml_aero_eval(t, a - h, b, q, NULL);
      for (int k = 0; k < ML_NCOEF; k++) ENSURE_NEAR(da[k], (p[k] - q[k]) / (2 * h), 1e-7);
      ml_aero_eval(t, a, b + h, p, NULL);
      ml_aero_eval(t, a, b - h, q, NULL);
      for (int k = 0; k < ML_NCOEF; k++) ENSURE_NEAR(db[k], (p[k] - q[k]) / (2 * h), 1e-7);
    }
}

/* Outside the table the edge value is held and the flag raised (docs/model.md section 4). */
TEST(outside_table_holds_edge) {
  const ml_aero_table *t = &aircraft()->aero;
  double c[ML_NCOEF], e[ML_NCOEF];
  int out = 0;
  ml_aero_eval(t, 40.0, 20.0, c, &out);
  ENSURE(out == 1);
  ml_aero_eval(t, 25.0, 15.0, e, &out);
  ENSURE(out == 0);
  for (int k = 0; k < ML_NCOEF; k++) ENSURE_NEAR(c[k], e[k], 0.0);
  ml_aero_eval(t, NAN, 0.0, c, &out);
  ENSURE(out == 1);
}

/* The lift slope and chi of docs/model.md section 3: C_L_alpha = 6.313 per rad, chi = (2/pi)
 * C_L_alpha = 4.019; and max L/D about 55 near alpha = -1 deg with the cubic spline (bilinear would
 * give ~300 at -2.5 deg). A failure means the interpolant or the wind-axis lift is wrong. */
TEST(lift_slope_and_max_ld) {
  const ml_aero_table *t = &aircraft()->aero;
  ENSURE_NEAR(t->CL_alpha_per_rad, 6.313, 0.0015);
  ENSURE_NEAR((2 / M_PI) * t->CL_alpha_per_rad, 4.019, 0.001);
  double best = 0, best_a = 0;
  for (double a = -10; a <= 10; a += 0.01) {
    double c[ML_NCOEF];
    ml_aero_eval(t, a, 0, c, NULL);
    double ar = a * M_PI / 180;
    double CL = -c[ML_CZ] * cos(ar) + c[ML_CX] * sin(ar);
    double CD = -c[ML_CX] * cos(ar) - c[ML_CZ] * sin(ar);
    if (CD > 0 && CL / CD > best) {
      best = CL / CD;
      best_a = a;
    }
  }
  ENSURE(best > 50 && best < 60);
  ENSURE(best_a > -2.0 && best_a < 0.0);
}

/* ISA: rho(1000 m) = 1.11164 kg/m^3 and rho(0) = 1.225 (docs/model.md section 4). */
TEST(isa_density) {
  ENSURE_NEAR(ml_isa_density(1000.0), 1.11164, 5e-6);
  ENSURE_NEAR(ml_isa_density(0.0), 1.2250, 5e-5);
}

/* Above the troposphere: the ISA table's lower stratosphere (by geopotential altitude:
 * rho(11 km) = 0.36392, rho(15 km) = 0.19367, rho(20 km) = 0.08803 kg/m^3), and no height where the
 * density stops being positive and finite. A failure: the lapse formula used past 44.3 km, where
 * its temperature goes through zero (a NaN density in flight), or a jump at the tropopause. */
TEST(isa_density_above_the_troposphere) {
  ENSURE_NEAR(ml_isa_density(11000.0), 0.36392, 5e-5);
  ENSURE_NEAR(ml_isa_density(15000.0), 0.19367, 5e-5);
  ENSURE_NEAR(ml_isa_density(20000.0), 0.08803, 5e-5);
  double below = ml_isa_density(11000.0), above = ml_isa_density(nextafter(11000.0, 1e9));
  ENSURE(fabs(above - below) < 1e-12 && above <= below);
  double prev = ml_isa_density(0.0);
  for (double h = 1000.0; h <= 1e6; h *= 1.5) {
    double rho = ml_isa_density(h);
    ENSURE(isfinite(rho) && rho >= 0.0 && rho < prev);
    prev = rho;
  }
}

/* Every wind field's analytic gradient equals central differences of its wind: a wrong
 * gradient would give a wrong microlift while the wind itself looks right. */
TEST(wind_gradients_match_differences) {
  ml_wind_field f[7];
  memset(f, 0, sizeof f);
  f[0].kind = ML_WIND_SIN2;
  f[0].axis = 0;
  f[0].amplitude_mps = 5;
  f[0].start_m = -10;
  f[0].width_m = 60;
  f[1].kind = ML_WIND_SIN2;
  f[1].axis = 1;
  f[1].amplitude_mps = 3;
  f[1].start_m = -40;
  f[1].width_m = 90;
  f[2].kind = ML_WIND_THERMAL;
  f[2].center_m[0] = 10;
  f[2].center_m[1] = -7;
  f[2].radius_m = 40;
  f[2].core_mps = 3;
  f[3].kind = ML_WIND_RANDOM;
  f[3].seed = 42;
  f[3].n_modes = 12;
  f[3].radius_m = 50;
  f[3].core_mps = 1.5;
  ENSURE(ml_wind_random_build(&f[3], NULL) == ML_OK);
  f[4].kind = ML_WIND_GRADIENT;
  double g[3][3] = {{0.01, 0.02, 0.03}, {-0.04, 0.05, 0.06}, {0.07, -0.3, 0.2}};
  memcpy(f[4].grad, g, sizeof g);
  f[4].point[0] = 5;
  f[5].kind = ML_WIND_UNIFORM;
  f[5].wind_ned[0] = 4;
  f[5].wind_ned[1] = -2;
  f[6] = f[4]; /* the same gradient windowed across its updraft gradient */
  f[6].extent_m = 25;
  const double h = 1e-4;
  for (int k = 0; k < 7; k++)
    for (double x = -30; x <= 50; x += 7.3)
      for (double y = -30; y <= 40; y += 9.1) {
        double r[3] = {x, y, -500}, w[3] = {0}, G[3][3] = {{0}};
        ml_wind_field_add(&f[k], r, w, G);
        for (int j = 0; j < 3; j++) {
          double rp[3] = {x, y, -500}, rm[3] = {x, y, -500};
          rp[j] += h;
          rm[j] -= h;
          double wp[3] = {0}, wm[3] = {0}, Gp[3][3], Gm[3][3];
          ml_wind_field_add(&f[k], rp, wp, Gp);
          ml_wind_field_add(&f[k], rm, wm, Gm);
          for (int i = 0; i < 3; i++) ENSURE_NEAR(G[i][j], (wp[i] - wm[i]) / (2 * h), 1e-6);
        }
      }
}

/* A windowed gradient (extent W) is the constant gradient near its zero line and bounded
 * everywhere: the updraft across it is g s exp(-s^2 / 2W^2), largest, g W e^-1/2, at s = W,
 * and vanishing far off; along the zero line nothing changes. A window that failed would
 * let a flight climb without limit into ever stronger lift (the score's exploit). */
TEST(windowed_gradient_is_bounded) {
  ml_wind_field f;
  memset(&f, 0, sizeof f);
  f.kind = ML_WIND_GRADIENT;
  f.grad[2][1] = -0.2; /* dU/dy = 0.2 1/s */
  f.extent_m = 30;
  double top = 0, s_top = 0;
  for (double y = -300; y <= 300; y += 0.25) {
    double r[3] = {123.0, y, -800}, w[3] = {0}, G[3][3] = {{0}};
    ml_wind_field_add(&f, r, w, G);
    ENSURE_NEAR(-w[2], 0.2 * y * exp(-0.5 * y * y / 900.0), 1e-12);
    if (-w[2] > top) top = -w[2], s_top = y;
  }
  ENSURE_NEAR(top, 0.2 * 30 * exp(-0.5), 1e-9);
  ENSURE_NEAR(s_top, 30, 0.25);
  double far[3] = {0, 400, -800}, w[3] = {0}, G[3][3] = {{0}};
  ml_wind_field_add(&f, far, w, G);
  ENSURE(fabs(w[2]) < 1e-30 && fabs(G[2][1]) < 1e-30);
  double on[3] = {5000, 0, -800}, w0[3] = {0}, G0[3][3] = {{0}};
  ml_wind_field_add(&f, on, w0, G0);
  ENSURE(w0[2] == 0 && G0[2][1] == -0.2); /* on the zero line: the gradient itself */
}

/* The random field is reproducible from its seed and has the asked rms: a field that
 * changed between runs would break replays. */
TEST(random_field_reproducible) {
  ml_wind_field a, b;
  memset(&a, 0, sizeof a);
  a.kind = ML_WIND_RANDOM;
  a.seed = 7;
  a.n_modes = 16;
  a.radius_m = 40;
  a.core_mps = 2.0;
  b = a;
  ENSURE(ml_wind_random_build(&a, NULL) == ML_OK);
  ENSURE(ml_wind_random_build(&b, NULL) == ML_OK);
  ENSURE(memcmp(&a, &b, sizeof a) == 0);
  double sum2 = 0;
  int n = 0;
  for (double x = -2000; x <= 2000; x += 13.7)
    for (double y = -2000; y <= 2000; y += 17.3) {
      double r[3] = {x, y, 0}, w[3] = {0}, G[3][3] = {{0}};
      ml_wind_field_add(&a, r, w, G);
      sum2 += w[2] * w[2];
      n++;
    }
  ENSURE_NEAR(sqrt(sum2 / n), 2.0, 0.2);
}
