/* test_envelope.c: the aerodynamics beyond Table 1 (docs/model.md section 4.5): identical inside
 * the data, continuous at its edge, dissipative everywhere in still air, restoring static moments;
 * and hands-off upsets that gain no energy. */
#include "microlift.h"
#include "sim_test.h"

/* A small deterministic generator (splitmix64): the same states every run. */
static uint64_t k_rng = 0x9e3779b97f4a7c15ull;
static double uniform(double lo, double hi) {
  uint64_t z = (k_rng += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  return lo + (hi - lo) * ((double)(z >> 11) / 9007199254740992.0);
}

static ml_controls random_controls(const ml_aircraft *ac) {
  ml_controls c = {uniform(-ac->de_max_deg, ac->de_max_deg),
                   uniform(-ac->da_max_deg, ac->da_max_deg),
                   uniform(-ac->dr_max_deg, ac->dr_max_deg)};
  return c;
}

/* Power of the static aerodynamic force per qbar S V: C . v^. */
static double power_coef(const double c[ML_NCOEF], double alpha, double beta) {
  double vh[3] = {cos(alpha) * cos(beta), sin(beta), sin(alpha) * cos(beta)};
  return c[ML_CX] * vh[0] + c[ML_CY] * vh[1] + c[ML_CZ] * vh[2];
}

/* Dissipation: 10^5 random attitudes to the relative wind over the whole envelope, random
 * controls, zero rates, still air: F_A . v_r <= 1e-9 qbar S V. A failure means the force
 * does work in still air somewhere: energy from nowhere (the held edge coefficients of the
 * old model did kilowatts of it at beta ~ 89 deg). The flight model's own force (through
 * ml_derive) is checked on a thousand of the states too. */
TEST(dissipative_everywhere) {
  static ml_model m;
  model_from(&m, "[scenario]\nname = t\n[aircraft]\nM33_kg = 0\n[initial]\nh_m = 1000\n"
                 "V_mps = 15\ntrim = none\n");
  double worst = -INFINITY;
  long outside = 0;
  for (int k = 0; k < 100000; k++) {
    double a = uniform(-M_PI, M_PI), b = uniform(-M_PI / 2, M_PI / 2);
    if (k < 4) a = (k % 2 ? 1 : -1) * M_PI, b = (k < 2 ? 1 : -1) * M_PI / 2; /* the ends */
    ml_controls c = random_controls(&m.ac);
    double coef[ML_NCOEF];
    outside += ml_aero_coefficients(&m.ac, a, b, c, coef);
    worst = fmax(worst, power_coef(coef, a, b));
    if (k % 100 == 0 && fabs(b) < M_PI / 2 - 1e-6) {
      ml_state s;
      double r[3] = {0, 0, -1000}, om[3] = {0, 0, 0};
      ml_state_set(&m, &s, r, 15.0, a, b, 0.1, 0.2, 0.3, om);
      s.ctl = ml_controls_clip(&m.ac, c);
      ml_derived d;
      ml_derive(&m, &s, &d);
      double p = mlu_dot(d.F_aero, d.v_r) / (d.qbar * m.ac.area_m2 * d.V);
      ENSURE(p <= 1e-9);
    }
  }
  fprintf(stderr, "largest C . v^ over 1e5 states: %.3g (%ld outside the data)\n", worst, outside);
  ENSURE(worst <= 1e-9);
  ENSURE(outside > 90000); /* the test covered the extension, not only the table */
}

/* Continuity: along every edge of the data (alpha = +-25 deg for |beta| <= 15, beta = +-15
 * deg for |alpha| <= 25, and the corners), just inside and just outside, the six
 * coefficients agree to 1e-9, with random controls. A failure means a jump in force or moment
 * as the aircraft leaves the data: an impulse the integrator cannot resolve. */
TEST(continuous_at_the_edge) {
  static ml_model m;
  model_from(&m, "[scenario]\nname = t\n[initial]\nh_m = 1000\nV_mps = 15\n");
  const double in = 1e-10, out = 3e-9; /* deg: inside, and beyond the edge's 1e-9 tolerance */
  double worst = 0;
  for (int k = 0; k < 4000; k++) {
    double a_deg, b_deg, na, nb; /* edge point and the outward normal */
    double u = uniform(-1, 1);
    switch (k % 4) {
    case 0:
      a_deg = 25, b_deg = 15 * u, na = 1, nb = 0;
      break;
    case 1:
      a_deg = -25, b_deg = 15 * u, na = -1, nb = 0;
      break;
    case 2:
      a_deg = 25 * u, b_deg = 15, na = 0, nb = 1;
      break;
    default:
      a_deg = 25 * u, b_deg = -15, na = 0, nb = -1;
      break;
    }
    if (k < 16) { /* corners, leaving along the diagonal */
      a_deg = (k & 1) ? 25 : -25, b_deg = (k & 2) ? 15 : -15;
      na = a_deg > 0 ? 1 : -1, nb = b_deg > 0 ? 1 : -1;
    }
    ml_controls c = k % 3 == 0 ? (ml_controls){0, 0, 0} : random_controls(&m.ac);
    double ci[ML_NCOEF], co[ML_NCOEF];
    int oi = ml_aero_coefficients(&m.ac, (a_deg - in * na) * D2R, (b_deg - in * nb) * D2R, c, ci);
    int oo = ml_aero_coefficients(&m.ac, (a_deg + out * na) * D2R, (b_deg + out * nb) * D2R, c, co);
    ENSURE(oi == 0);
    ENSURE(oo == 1);
    for (int j = 0; j < ML_NCOEF; j++) worst = fmax(worst, fabs(ci[j] - co[j]));
  }
  fprintf(stderr, "largest jump across the edge: %.3g\n", worst);
  ENSURE(worst <= 1e-9);
}

/* Inside the data the coefficients are the spline plus control increments that do not
 * depend on where in the data the flight is, checked by their properties rather than by
 * retyping Eq. 30: with the controls centred they are the table's to the bit; the same
 * controls add the same increments at two random points of the envelope; mirrored controls
 * (de, -da, -dr) give mirrored increments (side force, roll and yaw change sign, axial and
 * normal force and pitch do not), and the elevator pitches the nose down (dCm/dde < 0). A
 * failure means the extension leaks into the paper's envelope or a control acts with the
 * wrong symmetry. */
TEST(inside_the_data_unchanged) {
  static ml_model m;
  model_from(&m, "[scenario]\nname = t\n[initial]\nh_m = 1000\nV_mps = 15\n");
  static const int odd[ML_NCOEF] = {[ML_CY] = 1, [ML_CL] = 1, [ML_CN] = 1};
  for (int k = 0; k < 20000; k++) {
    double ar[2] = {uniform(-25, 25) * D2R, uniform(-25, 25) * D2R};
    double br[2] = {uniform(-15, 15) * D2R, uniform(-15, 15) * D2R};
    ml_controls c = random_controls(&m.ac), mirror = {c.de, -c.da, -c.dr}, centred = {0, 0, 0};
    double table[2][ML_NCOEF], got[2][ML_NCOEF], mir[ML_NCOEF];
    for (int p = 0; p < 2; p++) {
      int outside = 1;
      /* the flight model passes radians: compare at the degrees the spline then sees */
      ml_aero_eval(&m.ac.aero, ar[p] * (180.0 / M_PI), br[p] * (180.0 / M_PI), table[p], &outside);
      ENSURE(!outside);
      ENSURE(ml_aero_coefficients(&m.ac, ar[p], br[p], c, got[p]) == 0);
    }
    double plain[ML_NCOEF];
    ENSURE(ml_aero_coefficients(&m.ac, ar[0], br[0], centred, plain) == 0);
    ENSURE(memcmp(plain, table[0], sizeof plain) == 0);
    ENSURE(ml_aero_coefficients(&m.ac, ar[0], br[0], mirror, mir) == 0);
    for (int j = 0; j < ML_NCOEF; j++) {
      double inc = got[0][j] - table[0][j];
      ENSURE_NEAR(got[1][j] - table[1][j], inc, 1e-12);
      ENSURE_NEAR(mir[j] - table[0][j], odd[j] ? -inc : inc, 1e-12);
    }
    ml_controls pull = {c.de + 1.0, c.da, c.dr};
    double pitched[ML_NCOEF];
    ENSURE(ml_aero_coefficients(&m.ac, ar[0], br[0], pull, pitched) == 0);
    ENSURE(pitched[ML_CM] < got[0][ML_CM]);
  }
}

/* The paper's cases fly inside the data, so their flights are those of the model before the
 * extension, to the bit: each paper case flown 10 s under a fixed smooth law, the bits of
 * (t, v, omega, r, quat, G) hashed and pinned (values from the model before the extension and
 * before the apparent-mass models were separated; pinned again when the time became the step
 * count, which moves the law's stage times by rounding units, when alpha, beta and the
 * heading came from vmath.h's atan2, within two units of libm's, cases 1 and 3 when the
 * ISA density's power did, within one unit of libm's, and all three when the density came
 * from its cells, atan's polynomial was summed by Estrin's scheme and the spline cells'
 * coordinates became products: docs/model.md sections 2, 4.1 and 4.6 bound each). A failure
 * means the paper's envelope or the PAPER model's equations changed. */
static ml_controls pinned_law(const void *p, double t) {
  const double *de0 = p;
  ml_controls c = {*de0 - 1.0 * sin(0.9 * t), 3.0 * sin(0.63 * t + 0.3), 1.0 * sin(1.17 * t)};
  return c;
}
TEST(paper_cases_fly_as_before) {
  static ml_model m;
  static const struct {
    const char *name;
    uint64_t hash;
  } k_pinned[] = {{"paper-case1", 0x1af745bd057faa20ull},
                  {"paper-case2", 0x34b2730e5d0e5f4aull},
                  {"paper-case3", 0x8820446a05bed29aull}};
  for (int c = 0; c < 3; c++) {
    ml_error err;
    ENSURE(ml_model_load(&m, k_pinned[c].name, NULL, 0, &err) == ML_OK);
    ENSURE(m.ac.apparent_mass_model == ML_AMM_PAPER);
    ml_state s;
    ENSURE(ml_state_init(&m, &s, &err) == ML_OK);
    double de0 = s.ctl.de;
    ml_control_source src = {.at = pinned_law, .law = &de0};
    int outside = 0;
    for (int k = 0; k < 2000; k++) {
      ENSURE(ml_step(&m, &s, &src) == ML_STEP_OK);
      outside |= s.out_of_table;
    }
    ENSURE(!outside);
    uint64_t h = mlu_fnv1a(ML_FNV_START, &s.x, offsetof(ml_xvec, work));
    h = mlu_fnv1a(h, &s.t, sizeof s.t);
    if (h != k_pinned[c].hash)
      fprintf(stderr, "%s: hash %016llx, pinned %016llx\n", k_pinned[c].name, (unsigned long long)h,
              (unsigned long long)k_pinned[c].hash);
    ENSURE(h == k_pinned[c].hash);
  }
}

/* Restoring static moments beyond the data, zero controls, zero rates: nose down for alpha
 * beyond +25 deg and nose up beyond -35 deg (between -25 and -35 the data's own Cm at its
 * edge, -0.22, is still nose down and the plate takes over), yaw into the wind beyond 15 deg
 * of sideslip. A failure means a stalled or sideslipping glider is pushed further out: a
 * departure the model makes, not the air. */
TEST(static_moments_restore) {
  static ml_model m;
  model_from(&m, "[scenario]\nname = t\n[initial]\nh_m = 1000\nV_mps = 15\n");
  ml_controls z = {0, 0, 0};
  double c[ML_NCOEF];
  for (double a = 25.5; a < 179.5; a += 0.5) {
    ml_aero_coefficients(&m.ac, a * D2R, 0.0, z, c);
    ENSURE(c[ML_CM] < 0);
  }
  for (double a = -35; a > -179.5; a -= 0.5) {
    ml_aero_coefficients(&m.ac, a * D2R, 0.0, z, c);
    ENSURE(c[ML_CM] > 0);
  }
  for (double b = 15.5; b <= 90; b += 0.5)
    for (double a = -20; a <= 20; a += 5) {
      ml_aero_coefficients(&m.ac, a * D2R, b * D2R, z, c);
      ENSURE(c[ML_CN] > 0);
      ml_aero_coefficients(&m.ac, a * D2R, -b * D2R, z, c);
      ENSURE(c[ML_CN] < 0);
    }
}

/* Hands-off upsets in calm air with M = 0 (a 150 deg bank at 5 m/s, a 70 deg nose-up at
 * 6 m/s, a 60 deg sideslip, a spin entry with full pedal held): h_t never rises over any 1 s
 * window. With M = 0 in still air only the aerodynamic force and moments do work; the force
 * is dissipative, so a rise means energy from nowhere. A static moment can push a rotation for
 * an instant (omega . Q > 0 while the nose swings back): the largest rise between two steps is
 * printed and must stay far below a 1 s window's scale. */
TEST(hands_off_upsets_gain_no_energy) {
  static ml_model m;
  static const char *const upsets[] = {
      "V_mps = 5\nphi_deg = 150\nalpha_deg = 8\ntheta_deg = 0\n",
      "V_mps = 6\nalpha_deg = 10\ntheta_deg = 70\n",
      "V_mps = 12\nbeta_deg = 60\nalpha_deg = 5\ntheta_deg = 0\n",
      "V_mps = 9\nalpha_deg = 20\ntheta_deg = 10\nr_dps = 40\ndr_deg = -25\nda_deg = 20\n",
  };
  for (size_t u = 0; u < sizeof upsets / sizeof upsets[0]; u++) {
    char text[512];
    snprintf(text, sizeof text,
             "[scenario]\nname = t\n[aircraft]\nM33_kg = 0\n[initial]\nh_m = 1500\ntrim = none\n"
             "%s",
             upsets[u]);
    model_from(&m, text);
    ml_state s;
    ENSURE(ml_state_init(&m, &s, NULL) == ML_OK);
    ml_derived d;
    enum { N = 6000, W = 200 }; /* 30 s, 1 s windows at 5 ms */
    static double ht[N + 1];
    ml_derive(&m, &s, &d);
    ht[0] = d.ht;
    int left = 0;
    double step_rise = 0, window_rise = -INFINITY;
    for (int k = 1; k <= N; k++) {
      ENSURE(ml_step(&m, &s, NULL) == ML_STEP_OK);
      left |= s.out_of_table;
      ml_derive(&m, &s, &d);
      ht[k] = d.ht;
      step_rise = fmax(step_rise, ht[k] - ht[k - 1]);
      if (k >= W) window_rise = fmax(window_rise, ht[k] - ht[k - W]);
    }
    fprintf(stderr, "upset %zu: left the data %d, largest 1 s rise %.3g m, step rise %.3g m\n", u,
            left, window_rise, step_rise);
    ENSURE(left); /* the upset did take the glider beyond the data */
    ENSURE(window_rise <= 0.0);
    ENSURE(step_rise < 1e-3);
  }
}

/* The flight that exposed the old edge model: rudder held in a broadside slip, beta near
 * 89 deg, in still air. h_t must not rise over any 1 s window (it climbed 27 m in 6 s when
 * the edge's held force acted as a thrust), with the aircraft's apparent mass too. */
TEST(broadside_slip_gains_nothing) {
  static ml_model m;
  for (int am = 0; am < 2; am++) {
    model_from(&m, am ? "[scenario]\nname = t\n[initial]\nh_m = 800\nV_mps = 11\ntrim = none\n"
                        "alpha_deg = 3\nbeta_deg = 89\ntheta_deg = 2\ndr_deg = -25\nda_deg = 10\n"
                      : "[scenario]\nname = t\n[aircraft]\nM33_kg = 0\n[initial]\nh_m = 800\n"
                        "V_mps = 11\ntrim = none\nalpha_deg = 3\nbeta_deg = 89\ntheta_deg = 2\n"
                        "dr_deg = -25\nda_deg = 10\n");
    ml_state s;
    ENSURE(ml_state_init(&m, &s, NULL) == ML_OK);
    enum { N = 2000, W = 200 };
    static double ht[N + 1];
    ml_derived d;
    ml_derive(&m, &s, &d);
    ht[0] = d.ht;
    double window_rise = -INFINITY, P_aero_max = -INFINITY;
    for (int k = 1; k <= N; k++) {
      ENSURE(ml_step(&m, &s, NULL) == ML_STEP_OK);
      ml_derive(&m, &s, &d);
      ht[k] = d.ht;
      P_aero_max = fmax(P_aero_max, d.P_aero);
      if (k >= W) window_rise = fmax(window_rise, ht[k] - ht[k - W]);
    }
    fprintf(stderr, "broadside slip (M33 %g kg): largest 1 s rise %.3g m, max P_aero %.3g W\n",
            m.ac.apparent_mass[2][2], window_rise, P_aero_max);
    ENSURE(window_rise <= 0.0);
    ENSURE(P_aero_max <= 1e-9); /* still air: the aerodynamic force never does positive work */
  }
}
