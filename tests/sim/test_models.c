/* test_models.c: the three apparent-mass models (docs/model.md section 3.8), the
 * score from physical sources, and control-table jumps. */
#include "microlift.h"
#include "sim_test.h"

static void set_model(ml_model *m, ml_apparent_mass_model a) {
  m->ac.apparent_mass_model = a;
  if (ml_model_finish(m, NULL) != ML_OK) abort();
}

/* Calm air, aerodynamic forces off, M33 = m, a rotating start: fly 10 s at step h and return
 * the largest relative drift of E = m g h + 1/2 v.M_T v + 1/2 omega.J omega, the signed
 * drift at the end, and the PAPER model's integrated artefact work. */
static double energy_drift(ml_apparent_mass_model a, double h, double *end_drift,
                           double *artefact_J) {
  static ml_model m;
  char text[512];
  snprintf(text, sizeof text,
           "[scenario]\nname = t\nstep_s = %.17g\n[aircraft]\nM33_over_m = 1\n"
           "aero_forces = false\n[initial]\nh_m = 3000\nV_mps = 20\ntrim = none\n"
           "alpha_deg = 10\nbeta_deg = 5\ntheta_deg = 5\nphi_deg = 10\np_dps = 30\n"
           "q_dps = -20\nr_dps = 15\n",
           h);
  model_from(&m, text);
  set_model(&m, a);
  ml_state s;
  if (ml_state_init(&m, &s, NULL) != ML_OK) abort();
  ml_derived d;
  ml_derive(&m, &s, &d);
  double E0 = d.E_conserved, worst = 0;
  long n = lround(10.0 / h);
  for (long k = 0; k < n; k++) {
    ml_step(&m, &s, NULL);
    ml_derive(&m, &s, &d);
    worst = fmax(worst, fabs(d.E_conserved - E0) / fabs(E0));
  }
  *end_drift = d.E_conserved - E0;
  *artefact_J = s.x.work[ML_WORK_ARTEFACT];
  return worst;
}

/* KIRCHHOFF and TRANSLATIONAL conserve E to 1e-7 relative over 10 s of free rotation, and
 * converge at RK4's order (halving the step divides the drift by ~16). PAPER does not: its
 * drift is the work of its unbalanced omega x (M v), -v . (omega x M v), integrated as the
 * budget's artefact. A failure means an apparent-mass term with a wrong sign or a missing
 * partner (the model would make or destroy energy in rotation). */
TEST(energy_of_the_three_models) {
  const ml_apparent_mass_model cons[2] = {ML_AMM_KIRCHHOFF, ML_AMM_TRANSLATIONAL};
  for (int i = 0; i < 2; i++) {
    double e1, e2, art;
    double w1 = energy_drift(cons[i], 0.001, &e1, &art);
    double w2 = energy_drift(cons[i], 0.0005, &e2, &art);
    fprintf(stderr, "%s: drift %.3g at 1 ms, %.3g at 0.5 ms (ratio %.1f)\n",
            ml_apparent_mass_model_name(cons[i]), w1, w2, w1 / w2);
    ENSURE(w1 < 1e-7);
    ENSURE(w2 < 1e-7);
    if (w1 > 1e-13) ENSURE(w1 / w2 > 10.0); /* RK4: ~16 */
  }
  double e, art;
  double w = energy_drift(ML_AMM_PAPER, 0.002, &e, &art);
  fprintf(stderr, "paper: drift %.3g relative, %.6g J at 10 s; integrated artefact %.6g J\n", w, e,
          art);
  ENSURE(w > 1e-4);                             /* it does not conserve */
  ENSURE_NEAR(e, art, 1e-6 * fabs(art) + 1e-6); /* and the budget names the whole drift */
}

/* The largest difference in the air-relative history (V relative, angles in rad, rates in
 * rad/s, h over 1000 m) between a flight in calm air and the same flight in a uniform
 * horizontal wind, after 10 s at step dt, for apparent-mass model am. At 18 m/s: there every
 * model has a trimmed glide with M33 = m (kirchhoff's Munk moment has none at 12 m/s). */
static double galilean_diff(int am, double dt) {
  static ml_model a, b;
  char base[256], text[512];
  snprintf(base, sizeof base,
           "[scenario]\nname = t\nstep_s = %.17g\n[aircraft]\nM33_over_m = 1\n[initial]\n"
           "h_m = 900\nV_mps = 18\n",
           dt);
  snprintf(text, sizeof text, "%s[wind u]\ntype = uniform\nnorth_mps = 6\neast_mps = -4\n", base);
  model_from(&a, base);
  model_from(&b, text);
  set_model(&a, (ml_apparent_mass_model)am);
  set_model(&b, (ml_apparent_mass_model)am);
  ml_state sa, sb;
  if (ml_state_init(&a, &sa, NULL) != ML_OK || ml_state_init(&b, &sb, NULL) != ML_OK) abort();
  double de0 = sa.ctl.de, worst = 0;
  long n = lround(10.0 / dt);
  for (long k = 0; k < n; k++) {
    double t = sa.t;
    ml_controls c = {de0 - 2.0 * sin(1.1 * t), 4.0 * sin(0.8 * t + 0.3), 2.0 * sin(1.4 * t)};
    sa.ctl = sb.ctl = c;
    ml_step(&a, &sa, NULL);
    ml_step(&b, &sb, NULL);
    ml_derived da, db;
    ml_derive(&a, &sa, &da);
    ml_derive(&b, &sb, &db);
    double dd[] = {(da.V - db.V) / da.V,
                   da.alpha - db.alpha,
                   da.beta - db.beta,
                   da.phi - db.phi,
                   da.theta - db.theta,
                   da.psi - db.psi,
                   (da.h - db.h) / 1000,
                   sa.x.omega[0] - sb.x.omega[0],
                   sa.x.omega[1] - sb.x.omega[1],
                   sa.x.omega[2] - sb.x.omega[2]};
    for (size_t i = 0; i < sizeof dd / sizeof dd[0]; i++) worst = fmax(worst, fabs(dd[i]));
  }
  return worst;
}

/* Galilean invariance, all three models: a uniform horizontal wind leaves the air-relative
 * history (V, alpha, beta, attitude, rates, h) unchanged. The integrator works on the
 * inertial velocity, so the two discrete flights differ by RK4's truncation error (not
 * invariant under v = v_r + L w with L turning): the difference must be small and vanish at
 * RK4's order as the step halves. A failure (a difference that does not shrink) means a
 * model depends on the inertial velocity where physics depends on the air-relative one. */
TEST(galilean_all_models) {
  for (int am = 0; am < 3; am++) {
    double d1 = galilean_diff(am, 0.005), d2 = galilean_diff(am, 0.0025);
    fprintf(stderr, "%s: largest air-relative difference %.3g at 5 ms, %.3g at 2.5 ms\n",
            ml_apparent_mass_model_name((ml_apparent_mass_model)am), d1, d2);
    ENSURE(d2 < 1e-6); /* KIRCHHOFF with M33 = m tumbles: the largest, still converging */
    if (d1 > 1e-11) ENSURE(d1 / d2 > 8.0); /* above rounding, it shrinks at RK4's order */
  }
}

/* TRANSLATIONAL equals PAPER where omega = 0: every point of the Fig. 5 sweep (beta -15..15
 * by 1 deg, dU/dy_B 0..0.5 by 0.1 1/s, M33 = m/2, V = 10 m/s, h = 1000 m) trims to the same
 * bits with both. A failure means the default model moved the paper's steady answers. */
TEST(translational_trims_like_paper) {
  static ml_model mt, mp;
  const char *text = "[scenario]\nname = t\n[aircraft]\nM33_over_m = 0.5\n[initial]\n"
                     "h_m = 1000\nV_mps = 10\n";
  model_from(&mt, text);
  model_from(&mp, text);
  set_model(&mp, ML_AMM_PAPER);
  ENSURE(mt.ac.apparent_mass_model == ML_AMM_TRANSLATIONAL);
  int points = 0;
  for (int g = 0; g <= 5; g++) {
    ml_trim prev_t, prev_p;
    int have = 0;
    for (int b = -15; b <= 15; b++) {
      ml_trim tt, tp;
      ml_status st = ml_trim_steady(&mt, 10.0, 1000.0, b * D2R, 0.0, 0.1 * g, have ? &prev_t : NULL,
                                    &tt, NULL);
      ml_status sp = ml_trim_steady(&mp, 10.0, 1000.0, b * D2R, 0.0, 0.1 * g, have ? &prev_p : NULL,
                                    &tp, NULL);
      ENSURE(st == sp);
      ENSURE(tt.alpha == tp.alpha && tt.theta == tp.theta && tt.phi == tp.phi);
      ENSURE(tt.ctl.de == tp.ctl.de && tt.ctl.da == tp.ctl.da && tt.ctl.dr == tp.ctl.dr);
      ENSURE(tt.sink == tp.sink && tt.efficiency == tp.efficiency && tt.CLm == tp.CLm);
      if (st == ML_OK) {
        prev_t = tt, prev_p = tp, have = 1;
        points++;
      }
    }
  }
  ENSURE(points > 150);
}

/* The key: apparent_mass_model chooses, munk_moment = on means kirchhoff (off: paper),
 * --set overrides the file, the aircraft's default is translational, the paper cases are
 * paper, and both keys in one file is an error naming the line. A failure means a scenario
 * flies another model than it says. */
TEST(apparent_mass_model_key) {
  static ml_model m;
  ml_error err;
  ENSURE(ml_model_load(&m, "gust-practice", NULL, 0, &err) == ML_OK);
  ENSURE(m.ac.apparent_mass_model == ML_AMM_TRANSLATIONAL);
  for (int c = 1; c <= 3; c++) {
    char name[32];
    snprintf(name, sizeof name, "paper-case%d", c);
    ENSURE(ml_model_load(&m, name, NULL, 0, &err) == ML_OK);
    ENSURE(m.ac.apparent_mass_model == ML_AMM_PAPER);
  }
  const char *sets[] = {"aircraft.apparent_mass_model=kirchhoff"};
  ENSURE(ml_model_load(&m, "paper-case2", sets, 1, &err) == ML_OK);
  ENSURE(m.ac.apparent_mass_model == ML_AMM_KIRCHHOFF);
  const char *sets2[] = {"aircraft.munk_moment=on"};
  ENSURE(ml_model_load(&m, "paper-case2", sets2, 1, &err) == ML_OK);
  ENSURE(m.ac.apparent_mass_model == ML_AMM_KIRCHHOFF);
  model_from(&m, "[scenario]\nname = t\n[aircraft]\nmunk_moment = on\n[initial]\nh_m = 900\n");
  ENSURE(m.ac.apparent_mass_model == ML_AMM_KIRCHHOFF);
  model_from(&m, "[scenario]\nname = t\n[aircraft]\nmunk_moment = off\n[initial]\nh_m = 900\n");
  ENSURE(m.ac.apparent_mass_model == ML_AMM_PAPER);
  ENSURE(ml_model_parse(&m,
                        "[scenario]\nname = t\n[aircraft]\napparent_mass_model = paper\n"
                        "munk_moment = on\n[initial]\nh_m = 900\n",
                        "both.ini", NULL, 0, &err) == ML_EINPUT);
  ENSURE(strstr(err.msg, "both.ini:5") && strstr(err.msg, "not both"));
  ENSURE(ml_model_parse(&m,
                        "[scenario]\nname = t\n[aircraft]\napparent_mass_model = newton\n"
                        "[initial]\nh_m = 900\n",
                        "bad.ini", NULL, 0, &err) == ML_EINPUT);
  ENSURE(strstr(err.msg, "bad.ini:4") && strstr(err.msg, "translational, paper, kirchhoff"));
}

/* The score's parts close: h_t gained = air + microlift + drag + flow + artefact, and in calm
 * air the flow term is minus the change of the flow energy 1/2 v_r.M v_r (over m g), for the
 * PAPER and the TRANSLATIONAL model, in a pull-up and a turn. The PAPER model's artefact is
 * what it gains beyond that, and the score leaves it out. A failure means the score counts
 * energy no physical source supplied. */
TEST(score_from_physical_sources) {
  static ml_model m;
  for (int am = 0; am < 2; am++) {
    model_from(&m, "[scenario]\nname = t\n[aircraft]\nM33_over_m = 1\n[initial]\nh_m = 1000\n"
                   "V_mps = 14\n");
    set_model(&m, am ? ML_AMM_PAPER : ML_AMM_TRANSLATIONAL);
    ml_state s;
    ENSURE(ml_state_init(&m, &s, NULL) == ML_OK);
    ml_derived d0, d;
    ml_derive(&m, &s, &d0);
    double de0 = s.ctl.de;
    for (int k = 0; k < 1600; k++) {
      double t = s.t;
      s.ctl = (ml_controls){de0 - 6.0 * sin(0.8 * t), 6.0 * sin(0.5 * t), 0};
      ml_step(&m, &s, NULL);
    }
    ml_derive(&m, &s, &d);
    ml_score sc;
    ml_flight_score(&m, &d0, &d, s.t, &sc);
    double mg = m.ac.mass_kg * ML_G0;
    ENSURE_NEAR(sc.ht_gained, sc.air + sc.microlift + sc.drag + sc.flow + sc.artefact, 1e-6);
    ENSURE_NEAR(sc.flow, -(d.E_flow - d0.E_flow) / mg, 1e-6);
    ENSURE(sc.drag < 0);
    fprintf(stderr, "%s: h_t gained %+.3f m, artefact %+.3f m, flow %+.3f m, score %+.3f m\n",
            ml_apparent_mass_model_name(m.ac.apparent_mass_model), sc.ht_gained, sc.artefact,
            sc.flow, sc.score);
    if (am == 1) ENSURE(fabs(sc.artefact) > 1e-3); /* the manoeuvre exercised the paper's term */
  }
}

/* A doublet table (elevator steps on step boundaries) integrates like key input: theta at
 * 10 s at dt = 5 ms within 1e-5 deg of dt = 1 ms. With the next segment's value taken at
 * the last RK4 stage the error was O(dt) (4.1465 against 4.1543 deg). */
TEST(control_table_jumps_converge) {
  static ml_model m;
  const char *law = "t_s,de_deg,da_deg,dr_deg\n0,-1.27,0,0\n1.0,-1.27,0,0\n1.0,0.73,0,0\n"
                    "2.0,0.73,0,0\n2.0,-3.27,0,0\n3.0,-3.27,0,0\n3.0,-1.27,0,0\n10,-1.27,0,0\n";
  ml_control_table tab = {0};
  ml_error err;
  ENSURE(ml_control_table_parse(&tab, law, "doublet.csv", &err) == ML_OK);
  double theta[2];
  const double steps[2] = {0.005, 0.001};
  for (int i = 0; i < 2; i++) {
    char text[256];
    snprintf(text, sizeof text,
             "[scenario]\nname = t\nduration_s = 10\nstep_s = %g\n[initial]\nh_m = 1000\n"
             "V_mps = 10\n",
             steps[i]);
    model_from(&m, text);
    ml_control_source src = ml_control_table_source(&tab);
    ml_state s;
    ml_end end;
    ENSURE(ml_fly(&m, &src, &s, NULL, NULL, &end, &err) == ML_OK && end == ML_END_DURATION);
    ml_derived d;
    ml_derive(&m, &s, &d);
    theta[i] = d.theta / D2R;
  }
  fprintf(stderr, "theta(10 s): %.7f deg at 5 ms, %.7f deg at 1 ms\n", theta[0], theta[1]);
  ENSURE_NEAR(theta[0], theta[1], 1e-5);
  /* the left limit itself: at a jump the value before it, elsewhere the table */
  ENSURE(ml_control_table_left(&tab, 1.0).de == -1.27);
  ENSURE(ml_control_table_at(&tab, 1.0).de == 0.73);
  ENSURE(ml_control_table_left(&tab, 2.0).de == 0.73);
  ENSURE_NEAR(ml_control_table_left(&tab, 5.0).de, -1.27, 1e-15);
  ml_control_table_free(&tab);
}
