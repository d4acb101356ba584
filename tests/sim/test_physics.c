/* test_physics.c: the equations of motion checked against physics (docs/model.md
 * sections 3, 6, 10). */
#include "internal.h"
#include "microlift.h"
#include "sim_test.h"

static const char k_calm[] = "[scenario]\nname = t\nduration_s = 10\n"
                             "[initial]\nh_m = 1000\nV_mps = 10\n";

/* A smooth manoeuvre: elevator, aileron and rudder sinusoids around the trim. */
typedef struct smooth_law {
  double de0, amp_e, amp_a, amp_r, w;
} smooth_law;
static ml_controls smooth_at(const void *p, double t) {
  const smooth_law *l = p;
  ml_controls c = {l->de0 + l->amp_e * sin(l->w * t), l->amp_a * sin(0.7 * l->w * t + 0.3),
                   l->amp_r * sin(1.3 * l->w * t)};
  return c;
}

/* m's initial state in s, and what is derived from it in d; ml_state_init's status. */
static ml_status start_state(const ml_model *m, ml_state *s, ml_derived *d) {
  ml_status st = ml_state_init(m, s, NULL);
  if (st == ML_OK) ml_derive(m, s, d);
  return st;
}

/* Fly a and b side by side for n steps, each with its control source, from the states in sa
 * and sb; da and db get the derived values at the end. */
static void fly_side_by_side(const ml_model *a, ml_state *sa, const ml_control_source *srca,
                             const ml_model *b, ml_state *sb, const ml_control_source *srcb, int n,
                             ml_derived *da, ml_derived *db) {
  for (int k = 0; k < n; k++) {
    ml_step(a, sa, srca);
    ml_step(b, sb, srcb);
  }
  ml_derive(a, sa, da);
  ml_derive(b, sb, db);
}

static double xdiff(const ml_xvec *a, const ml_xvec *b) {
  const double *p = (const double *)a, *q = (const double *)b;
  double d = 0;
  for (size_t i = 0; i < offsetof(ml_xvec, work) / sizeof(double); i++)
    d = fmax(d, fabs(p[i] - q[i]));
  return d;
}

/* With M = 0 the microlift and every apparent-mass term vanish and the translation equation
 * is the classical m (v' + omega x v) = F_A + m L g, computed here independently. A failure
 * means apparent-mass terms leak into a rigid body (docs/model.md section 5: M = 0 must reproduce
 * classical flight dynamics exactly). */
TEST(zero_apparent_mass_is_classical) {
  static ml_model m;
  model_from(&m, "[scenario]\nname = t\n[aircraft]\nM33_kg = 0\n"
                 "[initial]\nh_m = 800\nV_mps = 12\ntrim = none\nalpha_deg = 6\nbeta_deg = 4\n"
                 "theta_deg = 3\nphi_deg = 20\np_dps = 10\nq_dps = -5\nr_dps = 7\n"
                 "[wind g]\ntype = sin2\naxis = x\nstart_m = -30\nwidth_m = 60\n"
                 "amplitude_mps = 5\n");
  ENSURE(m.has_apparent_mass == 0);
  ml_state s;
  ENSURE(ml_state_init(&m, &s, NULL) == ML_OK);
  for (int k = 0; k < 200; k++) ml_step(&m, &s, NULL);
  ml_xvec dx;
  ml_derived d;
  ml_derivatives(&m, &s, s.ctl, &dx, &d);
  ENSURE(d.Fm_N == 0.0);
  ENSURE(d.P_apparent == 0.0);
  const double mass = m.ac.mass_kg;
  double om_v[3];
  mlu_cross(s.x.omega, s.x.v, om_v);
  for (int i = 0; i < 3; i++) {
    double f = d.F_aero[i] + mass * ML_G0 * d.L[i][2];
    ENSURE_NEAR(mass * (dx.v[i] + om_v[i]), f, 1e-9 * (1 + fabs(f)));
  }
}

/* In calm air with M = 0 the energy height h_t = h + V^2/2g + omega.J omega/2mg never rises
 * (docs/model.md section 6): only drag and the aerodynamic moments act, and the moments' power is
 * tiny. Checked at every step of a rolling, pitching manoeuvre. A rise means energy created. */
TEST(calm_ht_never_increases_without_apparent_mass) {
  static ml_model m;
  model_from(&m, "[scenario]\nname = t\n[aircraft]\nM33_kg = 0\n[initial]\nh_m = 1000\n"
                 "V_mps = 14\n");
  ml_state s;
  ml_derived d;
  ENSURE(start_state(&m, &s, &d) == ML_OK);
  smooth_law law = {s.ctl.de, 4.0, 8.0, 6.0, 1.2};
  ml_control_source src = {.at = smooth_at, .law = &law};
  double ht = d.ht;
  for (int k = 0; k < 2000; k++) {
    ml_step(&m, &s, &src);
    ml_derive(&m, &s, &d);
    ENSURE(d.ht <= ht + 1e-12);
    ENSURE(d.te_vario <= 0.0);
    ht = d.ht;
  }
}

/* Munk moment on, aerodynamic forces off, calm air, a full non-isotropic M: then
 * E = m g h + 1/2 v.M_T v + 1/2 omega.J omega is an invariant (docs/model.md section 3). Conserved
 * to 1e-9 relative over 10 s of tumbling flight (step 0.5 ms: the Munk moment spins the body up
 * to ~16 rad/s, and RK4's error at 2 ms is 3e-8, at 1 ms 8e-10). A drift means a wrong
 * apparent-mass term in the translation or rotation equation, or a wrong Munk moment sign. */
TEST(munk_moment_conserves_energy) {
  static ml_model m;
  model_from(&m, "[scenario]\nname = t\nstep_s = 0.0005\n[aircraft]\naero_forces = false\n"
                 "munk_moment = true\n[initial]\nh_m = 3000\nV_mps = 20\ntrim = none\n"
                 "alpha_deg = 10\nbeta_deg = 5\ntheta_deg = 5\nphi_deg = 10\np_dps = 30\n"
                 "q_dps = -20\nr_dps = 15\n");
  double M[3][3] = {{8, 1.5, -2}, {1.5, 15, 3}, {-2, 3, 60}};
  memcpy(m.ac.apparent_mass, M, sizeof M);
  ENSURE(ml_model_finish(&m, NULL) == ML_OK);
  ml_state s;
  ml_derived d;
  ENSURE(start_state(&m, &s, &d) == ML_OK);
  double E0 = d.E_conserved, worst = 0;
  for (int k = 0; k < 20000; k++) {
    ml_step(&m, &s, NULL);
    ml_derive(&m, &s, &d);
    worst = fmax(worst, fabs(d.E_conserved - E0) / fabs(E0));
  }
  ENSURE(worst < 1e-9);
  /* and the flight did rotate: the test would be empty without rates */
  ENSURE(mlu_norm(s.x.omega) > 0.1);
}

/* The energy budget identity of docs/model.md section 10: dE/dt = P_aero + P_microlift + P_apparent
 * + P_moment exactly, from the derivatives, in calm air and in a gust, M = 0 and M != 0, Munk
 * on and off; and the integrated powers close the budget over a flight to the integrator's
 * accuracy. A failure means a force that the budget does not see (a missing term). */
TEST(energy_budget_closes) {
  static ml_model m;
  static const char *const texts[] = {
      "[scenario]\nname = t\n[aircraft]\nM33_kg = 0\n[initial]\nh_m = 900\nV_mps = 12\n",
      "[scenario]\nname = t\n[aircraft]\nM33_over_m = 1\n[initial]\nh_m = 900\nV_mps = 12\n",
      "[scenario]\nname = t\n[aircraft]\nM33_over_m = 1\nmunk_moment = true\n[initial]\n"
      "h_m = 900\nV_mps = 12\n[wind g]\ntype = sin2\naxis = x\nstart_m = 10\nwidth_m = 60\n"
      "amplitude_mps = 5\n[wind t]\ntype = thermal\nx_m = 60\ny_m = 20\nradius_m = 40\n"
      "core_mps = 3\n",
      "[scenario]\nname = t\n[aircraft]\nM33_over_m = 0.5\n[initial]\nh_m = 900\n"
      "V_mps = 12\n[wind g]\ntype = sin2\naxis = y\nstart_m = -30\nwidth_m = 60\n"
      "amplitude_mps = 5\n[wind u]\ntype = uniform\nnorth_mps = 3\neast_mps = -2\n",
  };
  for (size_t c = 0; c < sizeof texts / sizeof texts[0]; c++) {
    model_from(&m, texts[c]);
    if (c == 2) {
      double M[3][3] = {{2, 0.5, 0}, {0.5, 4, 1}, {0, 1, 6.6}};
      memcpy(m.ac.apparent_mass, M, sizeof M);
      ENSURE(ml_model_finish(&m, NULL) == ML_OK);
    }
    ml_state s;
    ml_derived d;
    ENSURE(start_state(&m, &s, &d) == ML_OK);
    smooth_law law = {s.ctl.de, 3.0, 5.0, 2.0, 1.5};
    ml_control_source src = {.at = smooth_at, .law = &law};
    double E0 = d.E_total, scale = 0;
    for (int k = 0; k < 1200; k++) {
      ml_step(&m, &s, &src);
      /* inside the aerodynamic data: the held edge values are not smooth, and the integrated
       * budget would then close only to a kink's accuracy */
      ENSURE(!s.out_of_table);
      if (k % 97 == 0) {
        /* instantaneous identity from the derivative vector */
        ml_xvec dx;
        ml_derivatives(&m, &s, s.ctl, &dx, &d);
        double Jw[3], Jwd[3];
        mlu_mat_vec(m.ac.inertia, s.x.omega, Jw);
        mlu_mat_vec(m.ac.inertia, dx.omega, Jwd);
        double dE = -m.ac.mass_kg * ML_G0 * dx.r[2] + m.ac.mass_kg * mlu_dot(s.x.v, dx.v) +
                    mlu_dot(s.x.omega, Jwd);
        double P = d.P_aero + d.P_microlift + d.P_apparent + d.P_moment;
        double mag = fabs(d.P_aero) + fabs(d.P_microlift) + fabs(d.P_apparent) + fabs(d.P_moment);
        ENSURE_NEAR(dE, P, 1e-9 * mag);
      }
    }
    ml_derive(&m, &s, &d);
    double work = s.x.work[0] + s.x.work[1] + s.x.work[2] + s.x.work[3];
    for (int k = 0; k < 4; k++) scale += fabs(s.x.work[k]);
    ENSURE_NEAR(d.E_total - E0, work, 1e-7 * scale);
    if (c >= 2) ENSURE(fabs(s.x.work[1]) > 0.0); /* the gust cases do see microlift */
  }
}

/* Eq. 21: in steady level flight (L = I, wind zero at the c.g., G = the gradient) with
 * M = diag(0,0,M33), C_Lm = (2 M33 / (rho S V)) (dU/dx cos a cos b + dU/dy sin b), and
 * Eq. 22: C_Lm is largest at beta* = atan(dU/dy / (dU/dx cos a)). A failure means a wrong
 * microlift direction, projection or magnitude, or a wrong sign convention (updraft up). */
TEST(microlift_eq21_eq22) {
  static ml_model m;
  model_from(&m, k_calm);
  const double M33 = m.ac.apparent_mass[2][2];
  ENSURE(M33 > 50.0);
  const double cases[][4] = {{0.3, 0.0, 5, 0},
                             {0.1, 0.2, 8, 4},
                             {-0.2, 0.1, 11, -6},
                             {0.05, -0.3, 2, 9},
                             {0.25, 0.25, -3, 12}};
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    double dUdx = cases[c][0], dUdy = cases[c][1], a = cases[c][2] * D2R, b = cases[c][3] * D2R;
    ml_state s;
    memset(&s, 0, sizeof s);
    double r[3] = {0, 0, -1000}, V = 12;
    ml_state_set(&m, &s, r, V, a, b, 0, 0, 0, NULL);
    s.x.G[2][0] = -dUdx;
    s.x.G[2][1] = -dUdy;
    ml_derived d;
    ml_derive(&m, &s, &d);
    double rho = ml_isa_density(1000);
    double expect = 2 * M33 / (rho * m.ac.area_m2 * V) * (dUdx * cos(a) * cos(b) + dUdy * sin(b));
    ENSURE_NEAR(d.CLm, expect, 1e-12 * (1 + fabs(expect)));
    /* F_m is perpendicular to v_r and keeps |F^_m| */
    ENSURE_SMALL(mlu_dot(d.F_m, d.v_r), 1e-9);
    ENSURE_NEAR(d.Fm_N, mlu_norm(d.F_m_hat), 1e-9);
  }
  /* Eq. 22: scan beta for the largest C_Lm at fixed alpha and compare */
  double dUdx = 0.2, dUdy = 0.15, a = 9 * D2R;
  double best = -1e9, best_b = 0;
  for (double bd = -60; bd <= 60; bd += 0.01) {
    ml_state s;
    double r[3] = {0, 0, -1000};
    ml_state_set(&m, &s, r, 12, a, bd * D2R, 0, 0, 0, NULL);
    s.x.G[2][0] = -dUdx;
    s.x.G[2][1] = -dUdy;
    ml_derived d;
    ml_derive(&m, &s, &d);
    if (d.CLm > best) {
      best = d.CLm;
      best_b = bd;
    }
  }
  double beta_star = atan(dUdy / (dUdx * cos(a))) / D2R;
  ENSURE_NEAR(best_b, beta_star, 0.011);
}

/* Level flight into a strengthening updraft (dU/dx > 0, u > 0) gives F^_m pointing up
 * (negative z_B): the sign derived from Lagrange's equation in docs/model.md section 3. */
TEST(microlift_sign_into_updraft) {
  static ml_model m;
  model_from(&m, k_calm);
  ml_state s;
  double r[3] = {0, 0, -1000};
  ml_state_set(&m, &s, r, 10, 0, 0, 0, 0, 0, NULL);
  s.x.G[2][0] = -0.2; /* d w_z / dx < 0: updraft grows with x */
  ml_derived d;
  ml_derive(&m, &s, &d);
  ENSURE(d.F_m_hat[2] < 0.0);
  ENSURE(d.CLm > 0.0);
}

/* Eq. 1: |F_m| ~ M_A (dU/ds) V; for W = 900 N, S = 18 m^2, c = 1.8 m (M_A = rho pi/4 S c
 * ~ 32 kg at sea level), dU/ds = 0.2 1/s and V = 30 m/s, about 200 N. */
TEST(microlift_eq1_example) {
  static ml_model m;
  model_from(&m, k_calm);
  m.ac.span_m = 10.0;
  m.ac.area_m2 = 18.0;
  m.ac.mass_kg = 900.0 / ML_G0;
  m.ac.chord_m = 1.8;
  double MA = ml_apparent_mass_estimate(&m.ac, ml_isa_density(0));
  ENSURE(MA > 30 && MA < 33);
  memset(m.ac.apparent_mass, 0, sizeof m.ac.apparent_mass);
  m.ac.apparent_mass[2][2] = MA;
  ENSURE(ml_model_finish(&m, NULL) == ML_OK);
  ml_state s;
  double r[3] = {0, 0, -1.0};
  ml_state_set(&m, &s, r, 30, 0, 0, 0, 0, 0, NULL);
  s.x.G[2][0] = -0.2;
  ml_derived d;
  ml_derive(&m, &s, &d);
  ENSURE_NEAR(d.Fm_N, MA * 0.2 * 30, 1e-9);
  ENSURE(d.Fm_N > 170 && d.Fm_N < 230);
}

/* Sharp-edged gust (docs/model.md section 6): crossing the front of an updraft U straight at speed
 * V makes G_31 jump by -chi U / c, so Delta C_Lm = 2 M33 chi U / (rho S c V), which is
 * chi (pi/2) U / V with M33 = rho (pi/4) S c. The jump then decays with rate chi V / c.
 * A failure means the event is missed, applied twice, or with the wrong size or sign. */
TEST(sharp_gust_jump) {
  static ml_model m;
  model_from(&m, "[scenario]\nname = t\natmosphere = constant\n[aircraft]\n"
                 "apparent_mass = estimate\n[initial]\nh_m = 1000\nV_mps = 25\ntrim = none\n"
                 "alpha_deg = 0\ntheta_deg = 0\n[wind s]\ntype = sharp\naxis = x\n"
                 "start_m = 1.0\namplitude_mps = 0.1\n");
  ml_state s;
  ENSURE(ml_state_init(&m, &s, NULL) == ML_OK);
  const double U = 0.1, c = m.ac.chord_m, chi = m.chi;
  int k = 0;
  while (s.x.r[0] < 1.0 && k < 100) {
    ENSURE(s.x.G[2][0] == 0.0);
    ml_step(&m, &s, NULL);
    k++;
  }
  ENSURE(k < 100);
  /* after the step that crossed, the jump has decayed for the rest of that step */
  double V = 25, rate = chi * V / c;
  double after = (s.x.r[0] - 1.0) / V; /* time since the crossing */
  double G31 = s.x.G[2][0] * exp(rate * after);
  ENSURE_NEAR(G31, -chi * U / c, 0.01 * chi * U / c);
  /* and it does not jump again while inside */
  double prev = fabs(s.x.G[2][0]);
  ml_step(&m, &s, NULL);
  ENSURE(fabs(s.x.G[2][0]) < prev);
  /* Delta C_Lm at the crossing, from the model's F_m with the jumped G */
  ml_state at = s;
  at.x.G[2][0] = -chi * U / c;
  ml_derived d;
  ml_derive(&m, &at, &d);
  double MA = m.ac.apparent_mass[2][2];
  double closed = 2 * MA * chi * U / (d.rho * m.ac.area_m2 * c * d.V);
  ENSURE_NEAR(d.CLm, closed, 0.002 * closed); /* cos(theta) and V change of the gust */
  ENSURE_NEAR(closed, chi * (M_PI / 2) * U / d.V, 1e-9);
}

/* Galilean invariance (docs/model.md section 6): adding a uniform horizontal wind leaves the
 * air-relative history unchanged (in calm air, with apparent mass, so the F_0 terms with L w_g are
 * exercised). A failure means the apparent-mass wind terms are inconsistent. */
TEST(galilean_uniform_wind) {
  static ml_model a, b;
  const char *base = "[scenario]\nname = t\n[aircraft]\nM33_over_m = 1\n[initial]\nh_m = 900\n"
                     "V_mps = 12\n";
  model_from(&a, base);
  char text[512];
  snprintf(text, sizeof text, "%s[wind u]\ntype = uniform\nnorth_mps = 6\neast_mps = -4\n", base);
  model_from(&b, text);
  ml_state sa, sb;
  ENSURE(ml_state_init(&a, &sa, NULL) == ML_OK);
  ENSURE(ml_state_init(&b, &sb, NULL) == ML_OK);
  smooth_law law = {sa.ctl.de, 4.0, 8.0, 5.0, 1.1};
  ml_control_source src = {.at = smooth_at, .law = &law};
  ml_derived da, db;
  fly_side_by_side(&a, &sa, &src, &b, &sb, &src, 2000, &da, &db);
  ENSURE_NEAR(da.V, db.V, 1e-9);
  ENSURE_NEAR(da.alpha, db.alpha, 1e-10);
  ENSURE_NEAR(da.beta, db.beta, 1e-10);
  ENSURE_NEAR(da.phi, db.phi, 1e-10);
  ENSURE_NEAR(da.theta, db.theta, 1e-10);
  ENSURE_NEAR(da.psi, db.psi, 1e-10);
  ENSURE_NEAR(da.h, db.h, 1e-8);
  for (int i = 0; i < 3; i++) ENSURE_NEAR(sa.x.omega[i], sb.x.omega[i], 1e-10);
  /* the ground tracks do differ: the wind did act */
  ENSURE(fabs(sa.x.r[0] - sb.x.r[0]) > 50);
}

/* Mirror symmetry: mirrored field (y -> -y), mirrored start and mirrored controls (da, dr
 * negated) give the mirrored flight: y, phi, psi, beta, p, r change sign, the rest is equal.
 * A failure means a sign error in a lateral term (Cy, Cl, Cn parity, control signs, wind). */
TEST(mirror_symmetry) {
  static ml_model a, b;
  const char *fmt = "[scenario]\nname = t\n[aircraft]\nM33_over_m = 1\n[initial]\nh_m = 1000\n"
                    "V_mps = 10\ny_m = %g\n[wind g]\ntype = sin2\naxis = y\nstart_m = %g\n"
                    "width_m = 60\namplitude_mps = 5\n";
  char text[512];
  snprintf(text, sizeof text, fmt, -5.0, 0.0);
  model_from(&a, text);
  snprintf(text, sizeof text, fmt, 5.0, -60.0);
  model_from(&b, text);
  ml_state sa, sb;
  ENSURE(ml_state_init(&a, &sa, NULL) == ML_OK);
  ENSURE(ml_state_init(&b, &sb, NULL) == ML_OK);
  smooth_law la = {sa.ctl.de, 3.0, -10.0, 6.0, 1.0}, lb = la;
  lb.amp_a = -la.amp_a;
  lb.amp_r = -la.amp_r;
  ml_control_source srca = {.at = smooth_at, .law = &la}, srcb = {.at = smooth_at, .law = &lb};
  ml_derived da, db;
  fly_side_by_side(&a, &sa, &srca, &b, &sb, &srcb, 2000, &da, &db);
  ENSURE(fabs(da.phi) > 5 * D2R); /* it did bank */
  ENSURE_NEAR(da.V, db.V, 1e-9);
  ENSURE_NEAR(da.alpha, db.alpha, 1e-10);
  ENSURE_NEAR(da.theta, db.theta, 1e-10);
  ENSURE_NEAR(da.beta, -db.beta, 1e-10);
  ENSURE_NEAR(da.phi, -db.phi, 1e-10);
  ENSURE_NEAR(da.psi, -db.psi, 1e-10);
  ENSURE_NEAR(sa.x.r[0], sb.x.r[0], 1e-8);
  ENSURE_NEAR(sa.x.r[1], -sb.x.r[1], 1e-8);
  ENSURE_NEAR(sa.x.r[2], sb.x.r[2], 1e-8);
  ENSURE_NEAR(sa.x.omega[0], -sb.x.omega[0], 1e-10);
  ENSURE_NEAR(sa.x.omega[1], sb.x.omega[1], 1e-10);
  ENSURE_NEAR(sa.x.omega[2], -sb.x.omega[2], 1e-10);
}

/* RK4 converges with order 4: halving the step divides the error by ~16 (inside a sin^2
 * gust with smooth controls, so the right-hand side is smooth). A lower order means a
 * control or wind evaluated at the wrong stage time, or a non-smooth term. */
TEST(rk4_fourth_order) {
  static ml_model m;
  model_from(&m, "[scenario]\nname = t\n[aircraft]\nM33_over_m = 1\n[initial]\nx_m = 5\n"
                 "h_m = 1000\nV_mps = 10\n[wind g]\ntype = sin2\naxis = x\nstart_m = 0\n"
                 "width_m = 60\namplitude_mps = 5\n");
  const double T = 2.0, steps[] = {0.01, 0.005, 0.0025, 0.00125};
  ml_xvec end[4];
  for (int j = 0; j < 4; j++) {
    m.step_s = steps[j];
    ml_state s;
    ENSURE(ml_state_init(&m, &s, NULL) == ML_OK);
    smooth_law law = {s.ctl.de, 3.0, 5.0, 3.0, 2.0};
    ml_control_source src = {.at = smooth_at, .law = &law};
    long n = lround(T / steps[j]);
    for (long k = 0; k < n; k++) ml_step(&m, &s, &src);
    end[j] = s.x;
    ENSURE(s.x.r[0] < 55); /* stayed inside the band */
  }
  double e1 = xdiff(&end[0], &end[1]), e2 = xdiff(&end[1], &end[2]), e3 = xdiff(&end[2], &end[3]);
  double r1 = e1 / e2, r2 = e2 / e3;
  printf("rk4 error ratios %.2f %.2f\n", r1, r2);
  /* observed order log2(ratio) within half an order of 4 */
  ENSURE(log2(r1) > 3.5 && log2(r1) < 4.5);
  ENSURE(log2(r2) > 3.5 && log2(r2) < 4.5);
}

/* A trimmed calm glide at 10 m/s stays trimmed: V, alpha and gamma within 1e-6 after 10 s
 * (constant density: in the ISA the trim itself changes with altitude). A drift means the
 * trim is not an equilibrium of the integrated equations. */
TEST(trimmed_glide_stays_trimmed) {
  static ml_model m;
  model_from(&m, "[scenario]\nname = t\natmosphere = constant\n[initial]\nh_m = 1000\n"
                 "V_mps = 10\n");
  ml_state s;
  ml_derived d0, d;
  ENSURE(start_state(&m, &s, &d0) == ML_OK);
  for (int k = 0; k < 2000; k++) ml_step(&m, &s, NULL);
  ml_derive(&m, &s, &d);
  ENSURE_NEAR(d.V, d0.V, 1e-6);
  ENSURE_NEAR(d.alpha, d0.alpha, 1e-6);
  ENSURE_NEAR(d.theta - d.alpha, d0.theta - d0.alpha, 1e-6);
  /* the calm glide of docs/model.md section 4: alpha near 11 deg, L/D ~ 12 */
  ml_glide_trim g;
  ENSURE(ml_trim_glide(&m, 10, 1000, &g, NULL) == ML_OK);
  ENSURE(fabs(g.alpha / D2R - 11) < 0.5);
  ENSURE(g.LD > 11 && g.LD < 13);
  for (int i = 0; i < 3; i++) ENSURE_SMALL(g.residual[i], 1e-9);
}

/* In the ISA the glide follows the quasi-steady trim of its present altitude: descending into
 * denser air, the true airspeed falls as 1/sqrt(rho). A rise, or a change far from that
 * trend, means the density does not enter the forces as it should. */
TEST(isa_glide_follows_quasi_steady_trim) {
  static ml_model m;
  model_from(&m, k_calm);
  ml_state s;
  ENSURE(ml_state_init(&m, &s, NULL) == ML_OK);
  for (int k = 0; k < 2000; k++) ml_step(&m, &s, NULL);
  ml_derived d;
  ml_derive(&m, &s, &d);
  double expect = 10.0 * sqrt(ml_isa_density(1000) / ml_isa_density(d.h));
  /* the trend is the quasi-steady one; the lightly damped phugoid lags it (by ~20% here) */
  ENSURE(d.V < 10.0 - 1e-3);
  ENSURE_NEAR(d.V - 10.0, expect - 10.0, 0.3 * fabs(expect - 10.0));
}

/* A speed that cannot be trimmed within the limits is an error, not garbage. */
TEST(untrimmable_speed_is_an_error) {
  static ml_model m;
  model_from(&m, k_calm);
  ml_glide_trim g;
  ml_error err;
  ENSURE(ml_trim_glide(&m, 4.0, 1000, &g, &err) == ML_EINPUT);
  ENSURE(strstr(err.msg, "V = 4") != NULL);
  ENSURE(ml_trim_glide(&m, 120.0, 1000, &g, &err) == ML_EINPUT);
}

/* The quaternion attitude integrates the Euler-angle rates of docs/model.md section 2:
 * phi' = p + (q sF + r cF) tT, theta' = q cF - r sF, psi' = (q sF + r cF)/cT. */
TEST(euler_rates_match_quaternion) {
  static ml_model m;
  model_from(&m, k_calm);
  ml_state s;
  double r[3] = {0, 0, -1000}, om[3] = {0.3, -0.2, 0.25};
  double phi = 0.4, th = 0.3, psi = 1.0;
  ml_state_set(&m, &s, r, 10, 0.1, 0.05, phi, th, psi, om);
  ml_xvec dx;
  ml_derivatives(&m, &s, s.ctl, &dx, NULL);
  const double h = 1e-6;
  double q2[4];
  for (int i = 0; i < 4; i++) q2[i] = s.x.quat[i] + h * dx.quat[i];
  double L[3][3], p2, t2, s2;
  mlu_quat_to_dcm(q2, L);
  double n = q2[0] * q2[0] + q2[1] * q2[1] + q2[2] * q2[2] + q2[3] * q2[3];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) L[i][j] /= n;
  mlu_dcm_to_euler(L, &p2, &t2, &s2);
  double P = om[0], Q = om[1], R = om[2];
  ENSURE_NEAR((p2 - phi) / h, P + (Q * sin(phi) + R * cos(phi)) * tan(th), 1e-5);
  ENSURE_NEAR((t2 - th) / h, Q * cos(phi) - R * sin(phi), 1e-5);
  ENSURE_NEAR((s2 - psi) / h, (Q * sin(phi) + R * cos(phi)) / cos(th), 1e-5);
  /* and the quaternion's rotation matrix is the paper's L */
  double Le[3][3], Lq[3][3];
  mlu_euler_to_dcm(phi, th, psi, Le);
  mlu_quat_to_dcm(s.x.quat, Lq);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) ENSURE_NEAR(Le[i][j], Lq[i][j], 1e-15);
}

/* Two runs of the same scenario and controls give the same bits (state hash and CSV bytes):
 * replays and golden tests rely on it. */
TEST(bit_identical_runs) {
  static ml_model m;
  ml_error err;
  ENSURE(ml_model_load(&m, "gust-practice", NULL, 0, &err) == ML_OK);
  uint64_t hashes[2];
  char *bufs[2];
  size_t lens[2];
  for (int r = 0; r < 2; r++) {
    FILE *f = open_memstream(&bufs[r], &lens[r]);
    ml_state s;
    ENSURE(ml_state_init(&m, &s, NULL) == ML_OK);
    ml_csv_header(f, &m);
    ml_derived d;
    for (int k = 0; k < 4000; k++) {
      ml_step(&m, &s, NULL);
      if (k % 10 == 0) {
        ml_derive(&m, &s, &d);
        ml_csv_row(f, &m, &s, &d);
      }
    }
    fclose(f);
    hashes[r] = ml_state_hash(&s);
  }
  ENSURE(hashes[0] == hashes[1]);
  ENSURE(lens[0] == lens[1] && memcmp(bufs[0], bufs[1], lens[0]) == 0);
  free(bufs[0]);
  free(bufs[1]);
}

/* The G equation relaxes to the local gradient with rate chi V / c: in a constant gradient
 * G(t) = grad (1 - exp(-chi V t / c)) (V held nearly constant over 0.05 s). */
TEST(reduced_gradient_lag) {
  static ml_model m;
  model_from(&m, "[scenario]\nname = t\nstep_s = 0.001\n[initial]\nh_m = 1000\nV_mps = 10\n"
                 "[wind g]\ntype = gradient\ndUdy_1ps = 0.3\n");
  ml_state s;
  ENSURE(ml_state_init(&m, &s, NULL) == ML_OK);
  for (int k = 0; k < 50; k++) ml_step(&m, &s, NULL);
  ml_derived d;
  ml_derive(&m, &s, &d);
  double rate = m.chi * 10.0 / m.ac.chord_m;
  ENSURE_NEAR(s.x.G[2][1], -0.3 * (1 - exp(-rate * 0.05)), 2e-3 * 0.3);
}
