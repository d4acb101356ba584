/* handling.c: the flying qualities of the glide, stated against MIL-F-8785C (Class I, flight
 * phase category B) at 1.3 V_S and at the minimum-sink speed (docs/model.md section 11).
 *
 *   table's C_L max => V_S;   glide trims => minimum-sink speed
 *   modes (modes.c) at each speed => spiral, Dutch roll, roll, phugoid figures => levels
 *   a roll reversal 30 => -30 deg at 1.4 V_S flown through ml_step with a coordinated law
 *   table's Cl_beta, Cn_beta and the rotary derivatives => the spiral's stability margin */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "microlift/analyses/handling.h"
#include "microlift/analyses/modes.h"
#include "microlift/core/aero.h"
#include "microlift/core/aircraft.h"
#include "microlift/core/atmosphere.h"
#include "microlift/core/control_law.h"
#include "microlift/core/derived.h"
#include "microlift/core/model.h"
#include "microlift/core/state.h"
#include "microlift/core/status.h"
#include "microlift/core/step.h"
#include "microlift/core/trim.h"

int ml_level_spiral(double t_double_s) {
  if (!(t_double_s < INFINITY)) return t_double_s == INFINITY ? 1 : 0; /* stable or none */
  return t_double_s >= 20.0 ? 1 : t_double_s >= 8.0 ? 2 : t_double_s >= 4.0 ? 3 : 4;
}

int ml_level_dutch_roll(double zeta, double omega_n) {
  if (!(zeta == zeta) || !(omega_n == omega_n)) return 0;
  double zw = zeta * omega_n;
  if (zeta >= 0.08 && zw >= 0.15 && omega_n >= 0.4) return 1;
  if (zeta >= 0.02 && zw >= 0.05 && omega_n >= 0.4) return 2;
  if (zeta >= 0.0 && omega_n >= 0.4) return 3;
  return 4;
}

int ml_level_roll(double tau_s) {
  if (!(tau_s > 0.0)) return 0;
  return tau_s <= 1.4 ? 1 : tau_s <= 3.0 ? 2 : tau_s <= 10.0 ? 3 : 4;
}

int ml_level_phugoid(double zeta, double t_double_s) {
  if (!(zeta == zeta)) return 0;
  if (zeta >= 0.04) return 1;
  if (zeta >= 0.0) return 2;
  return t_double_s >= 55.0 ? 3 : 4;
}

/* The table's largest C_L = -Cz cos a + Cx sin a over its alpha range at beta = 0. */
static double table_CL_max(const ml_aircraft *ac, double *alpha_deg) {
  const double lo = ac->aero.alpha_deg[0], hi = ac->aero.alpha_deg[ML_AERO_NA - 1];
  double best = -INFINITY;
  for (int i = 0; i <= 1000; i++) {
    double a = lo + (hi - lo) * i / 1000.0, c[ML_NCOEF], ar = a * (M_PI / 180.0);
    ml_aero_eval(&ac->aero, a, 0.0, c, NULL);
    double CL = -c[ML_CZ] * cos(ar) + c[ML_CX] * sin(ar);
    if (CL > best) {
      best = CL;
      *alpha_deg = a;
    }
  }
  return best;
}

/* The speed of least sink between V_lo and V_hi: a scan of glide trims every 0.25 m/s, then
 * golden sections on the bracket to 1e-3 m/s. */
static ml_status min_sink_speed(const ml_model *m, double h, double V_lo, double V_hi,
                                double *V_out, ml_error *err) {
  double best = INFINITY, Vb = NAN;
  for (double V = V_lo; V <= V_hi; V += 0.25) {
    ml_glide_trim t;
    if (ml_trim_glide(m, V, h, &t, NULL) == ML_OK && t.sink < best) best = t.sink, Vb = V;
  }
  if (!(best < INFINITY))
    return ml_fail(err, ML_ERUNTIME, "no glide trims between %g and %g m/s", V_lo, V_hi);
  double a = fmax(V_lo, Vb - 0.25), b = fmin(V_hi, Vb + 0.25), g = 0.5 * (sqrt(5.0) - 1.0);
  while (b - a > 1e-3) {
    double c = b - g * (b - a), d = a + g * (b - a);
    ml_glide_trim tc, td;
    int okc = ml_trim_glide(m, c, h, &tc, NULL) == ML_OK;
    int okd = ml_trim_glide(m, d, h, &td, NULL) == ML_OK;
    if (!okc || !okd) break;
    if (tc.sink < td.sink)
      b = d;
    else
      a = c;
  }
  *V_out = 0.5 * (a + b);
  return ML_OK;
}

static const ml_mode *find_mode(const ml_modes *md, ml_mode_kind k, int nth) {
  for (int i = 0; i < md->n; i++)
    if (md->mode[i].kind == k && nth-- == 0) return &md->mode[i];
  return NULL;
}

/* The five figures of the modes at one speed. */
static void mode_figures(const ml_modes *md, ml_handling_point *p) {
  const ml_mode *sp = find_mode(md, ML_MODE_SPIRAL, 0), *ro = find_mode(md, ML_MODE_ROLL, 0);
  const ml_mode *dr = find_mode(md, ML_MODE_DUTCH_ROLL, 0), *ph = find_mode(md, ML_MODE_PHUGOID, 0);
  p->spiral_t_double_s = !sp ? NAN : sp->re > 0.0 ? log(2.0) / sp->re : INFINITY;
  p->roll_tau_s = ro && ro->im == 0.0 && ro->re < 0.0 ? -1.0 / ro->re : NAN;
  if (dr) {
    p->dutch_omega = hypot(dr->re, dr->im);
    p->dutch_zeta = -dr->re / p->dutch_omega;
  } else {
    /* split into two real roots: overdamped, zeta = -(l1 + l2) / (2 sqrt(l1 l2)) >= 1 */
    const ml_mode *a = find_mode(md, ML_MODE_LATERAL_REAL, 0),
                  *b = find_mode(md, ML_MODE_LATERAL_REAL, 1);
    p->dutch_omega = a && b && a->re * b->re > 0.0 ? sqrt(a->re * b->re) : NAN;
    p->dutch_zeta = a && b ? -(a->re + b->re) / (2.0 * p->dutch_omega) : NAN;
  }
  p->phugoid_zeta = !ph ? NAN : ph->im > 0.0 ? ph->damping_ratio : 1.0;
  p->phugoid_t_double_s = ph && ph->re > 0.0 ? log(2.0) / ph->re : INFINITY;
  p->level[ML_HQ_SPIRAL] = ml_level_spiral(p->spiral_t_double_s);
  p->level[ML_HQ_DUTCH_ROLL] = ml_level_dutch_roll(p->dutch_zeta, p->dutch_omega);
  p->level[ML_HQ_ROLL] = ml_level_roll(p->roll_tau_s);
  p->level[ML_HQ_PHUGOID] = ml_level_phugoid(p->phugoid_zeta, p->phugoid_t_double_s);
}

/* Why the phugoid damps as it does: its eigenvalue's real part split over the longitudinal
 * terms in wind axes (V, alpha, q, theta), Re(w_i A_ij v_j) with the mode's right vector v
 * and left row w (they sum to the real part: w A v = lambda, w v = 1), and Lanchester's
 * phugoid (alpha held) beside it: omega = sqrt(2) g / V, zeta = C_D / (sqrt(2) C_L). */
static void phugoid_why(const ml_modes *md, ml_handling_point *p) {
  const ml_mode *ph = find_mode(md, ML_MODE_PHUGOID, 0);
  const ml_mode *sp = find_mode(md, ML_MODE_SHORT_PERIOD, 0);
  if (!ph || ph->im <= 0.0) return;
  enum { N = 5 }; /* V, alpha, q, theta, h: the longitudinal states of still air */
  static const int ix[N] = {ML_LIN_U, ML_LIN_W, ML_LIN_Q, ML_LIN_THETA, ML_LIN_H};
  double a = md->trim.alpha, V = md->V, ca = cos(a), sa = sin(a);
  /* body (u, w) = T (V, alpha): T = [ca, -V sa; sa, V ca], its inverse Ti */
  double T[N][N] = {{ca, -V * sa}, {sa, V * ca}, {0, 0, 1}, {0, 0, 0, 1}, {0, 0, 0, 0, 1}};
  double Ti[N][N] = {{ca, sa}, {-sa / V, ca / V}, {0, 0, 1}, {0, 0, 0, 1}, {0, 0, 0, 0, 1}};
  double vr[N] = {0}, vi[N] = {0}, wr[N] = {0}, wi[N] = {0}, Aw[N][N] = {{0}};
  for (int i = 0; i < N; i++)
    for (int k = 0; k < N; k++) {
      vr[i] += Ti[i][k] * ph->vec_re[ix[k]];
      vi[i] += Ti[i][k] * ph->vec_im[ix[k]];
      wr[i] += ph->left_re[ix[k]] * T[k][i];
      wi[i] += ph->left_im[ix[k]] * T[k][i];
      for (int l = 0; l < N; l++)
        for (int j = 0; j < N; j++) Aw[i][j] += Ti[i][k] * md->A[ix[k]][ix[l]] * T[l][j];
    }
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) /* Re(w_i A_ij v_j) */
      p->phugoid_share[i][j] = Aw[i][j] * (wr[i] * vr[j] - wi[i] * vi[j]);
  p->phugoid_X_V = Aw[0][0];
  p->phugoid_drag_X_V = 2.0 * ML_G0 * sin(md->trim.gamma) / V; /* -2 D / (m V), D = -m g sin */
  p->phugoid_omega = hypot(ph->re, ph->im);
  p->short_period_omega = sp ? hypot(sp->re, sp->im) : NAN;
  p->lanchester_omega = sqrt(2.0) * ML_G0 / V;
  p->lanchester_zeta = md->trim.CD / (sqrt(2.0) * md->trim.CL);
}

/* The spiral's stability margin at the trim: Cl_beta Cnr - Cn_beta Clr (per rad; > 0 is a
 * stable spiral), from the table's static slopes and the rotary derivatives flown. */
static void spiral_margin(const ml_model *m, double alpha, ml_handling_point *p) {
  double c[ML_NCOEF], da[ML_NCOEF], db[ML_NCOEF], d[ML_NRD];
  ml_aero_eval_deriv(&m->ac.aero, alpha * (180.0 / M_PI), 0.0, c, da, db);
  ml_rotary_eval(&m->ac, alpha, d);
  p->Cl_beta = db[ML_CL] * (180.0 / M_PI);
  p->Cn_beta = db[ML_CN] * (180.0 / M_PI);
  p->Clr = d[ML_RD_CLR];
  p->Cnr = d[ML_RD_CNR];
  p->spiral_margin = p->Cl_beta * p->Cnr - p->Cn_beta * p->Clr;
  p->tail_Cnr = m->ac.rotary.built ? m->ac.rotary.tail[ML_RD_CNR][0] : 0.0;
  p->tail_Clr = m->ac.rotary.built ? m->ac.rotary.tail[ML_RD_CLR][0] : 0.0;
}

static ml_status handling_point(const ml_model *m, double V, double h, const char *label,
                                ml_handling_point *p, ml_error *err) {
  memset(p, 0, sizeof *p);
  p->V = V;
  snprintf(p->label, sizeof p->label, "%s", label);
  ml_modes *md = malloc(sizeof *md);
  if (!md) return ml_fail(err, ML_ERUNTIME, "out of memory");
  ml_status st = ml_modes_compute(m, V, h, md, err);
  if (st == ML_OK) {
    p->alpha = md->trim.alpha;
    mode_figures(md, p);
    phugoid_why(md, p);
    spiral_margin(m, md->trim.alpha, p);
  }
  free(md);
  return st;
}

ml_status ml_handling_compute(const ml_model *m, double h, double da_rate_dps, ml_handling *out,
                              ml_error *err) {
  memset(out, 0, sizeof *out);
  out->h = h;
  double a_max = 0.0;
  out->CL_max = table_CL_max(&m->ac, &a_max);
  out->alpha_CL_max_deg = a_max;
  double rho = m->rho_fixed > 0.0 ? m->rho_fixed : ml_isa_density(h);
  out->V_S = sqrt(2.0 * m->ac.mass_kg * ML_G0 / (rho * m->ac.area_m2 * out->CL_max));
  ml_status st = min_sink_speed(m, h, 1.02 * out->V_S, 4.0 * out->V_S, &out->V_min_sink, err);
  if (st == ML_OK) st = handling_point(m, 1.3 * out->V_S, h, "1.3 V_S", &out->at[0], err);
  if (st == ML_OK) st = handling_point(m, out->V_min_sink, h, "minimum sink", &out->at[1], err);
  if (st == ML_OK) st = ml_roll_reversal(m, 1.4 * out->V_S, h, da_rate_dps, &out->reversal_s, err);
  return st;
}

/* ------------------------------------------------------------------ the roll reversal */

/* The coordinated law of a roll reversal: aileron on the bank error with roll-rate damping
 * (saturating at the stop: full aileron until near the target), slewed at da_rate_dps if that
 * is > 0; rudder on the sideslip (the yaw string); elevator on the angle of attack about the
 * trim's (a pilot holding the attitude that keeps the speed). */
typedef struct reversal_law {
  double phi_c, alpha_c, de_trim, da_rate_dps;
} reversal_law;

static ml_controls reversal_controls(const ml_model *m, const ml_state *s, const ml_derived *d,
                                     const reversal_law *law) {
  const double R2D = 180.0 / M_PI;
  ml_controls c = s->ctl;
  /* +da rolls left: a bank below the command (roll right) needs -da */
  double da = 2.0 * (d->phi - law->phi_c) * R2D + 0.3 * s->x.omega[0] * R2D;
  if (law->da_rate_dps > 0.0) {
    double step = law->da_rate_dps * m->step_s;
    da = fmax(c.da - step, fmin(c.da + step, da));
  }
  c.da = da;
  /* +dr yaws left: sideslip from the right (beta > 0) needs the nose right, -dr; a yaw rate
   * beyond the commanded turn's (g tan phi_c / V cos phi) needs +dr */
  double r_c = ML_G0 * tan(law->phi_c) / d->V * cos(d->phi);
  c.dr = -4.0 * d->beta * R2D + 1.0 * (s->x.omega[2] - r_c) * R2D;
  /* +de pitches down: too high an angle of attack, nose down */
  c.de = law->de_trim + 4.0 * (d->alpha - law->alpha_c) * R2D;
  return ml_controls_clip(&m->ac, c);
}

/* The turn's state: bank phi at the trim's alpha and theta, turning at g tan(phi) / V. */
static void turn_state(const ml_model *m, const ml_glide_trim *t, double h, double phi,
                       ml_state *s) {
  double psi_dot = ML_G0 * tan(phi) / t->V, th = t->theta;
  double om[3] = {-psi_dot * sin(th), psi_dot * sin(phi) * cos(th), psi_dot * cos(phi) * cos(th)};
  double r[3] = {0.0, 0.0, -h};
  memset(s, 0, sizeof *s);
  ml_state_set(m, s, r, t->V, t->alpha, 0.0, phi, th, 0.0, om);
  s->ctl.de = t->de;
}

ml_status ml_roll_reversal(const ml_model *m, double V, double h, double da_rate_dps, double *t_s,
                           ml_error *err) {
  *t_s = NAN;
  ml_model *c = malloc(sizeof *c);
  if (!c) return ml_fail(err, ML_ERUNTIME, "out of memory");
  *c = *m; /* still air: the scenario's winds left out, as for the modes */
  c->n_wind = 0;
  /* the turn's lift W / cos(phi) at V is the glide's C_L at V sqrt(cos phi): its alpha and
   * elevator, flown at V */
  const double bank = 30.0 * (M_PI / 180.0), settle_s = 6.0, limit_s = 30.0;
  ml_glide_trim t;
  ml_status st = ml_trim_glide(c, V * sqrt(cos(bank)), h, &t, err);
  if (st != ML_OK) {
    free(c);
    return st;
  }
  t.V = V;
  reversal_law law = {bank, t.alpha, t.de, da_rate_dps};
  ml_state s;
  turn_state(c, &t, h, bank, &s);
  const long n_settle = lround(settle_s / c->step_s), n_max = lround(limit_s / c->step_s);
  for (long k = 0; k < n_settle + n_max; k++) {
    ml_derived d;
    ml_derive(c, &s, &d);
    if (k == n_settle) law.phi_c = -bank; /* the reversal starts */
    if (k > n_settle && d.phi <= -bank) {
      *t_s = (double)(k - n_settle) * c->step_s;
      break;
    }
    s.ctl = reversal_controls(c, &s, &d, &law);
    if (ml_step(c, &s, NULL) != ML_STEP_OK) {
      st = ml_fail(err, ML_ERUNTIME, "roll reversal at %g m/s: the flight left the envelope", V);
      break;
    }
  }
  free(c);
  return st;
}

/* ------------------------------------------------------------------ in plain words */

typedef struct text_out {
  char *p;
  size_t n, len;
} text_out;

static void say(text_out *o, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void say(text_out *o, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  size_t room = o->len < o->n ? o->n - o->len : 0;
  int k = vsnprintf(room ? o->p + o->len : NULL, room, fmt, ap);
  va_end(ap);
  if (k > 0) o->len += (size_t)k;
}

static const char *level_name(int level) {
  static const char *const names[] = {"no level (mode not found)", "Level 1", "Level 2", "Level 3",
                                      "worse than Level 3"};
  return level >= 0 && level <= 4 ? names[level] : "?";
}

/* The full-aileron rolling moment |Cl_da| da_max against the overbanking moment Clr r^ of a
 * steady 30 deg turn at V (r^ = r b / 2V, r = g tan(phi) cos(phi) / V), both at alpha, and the
 * full-aileron steady roll rate p b/2V = |Cl_da da_max / Clp|. */
typedef struct roll_power {
  double Cl_da, aileron, Clr, r_hat, overbank, Clp, p_hat;
} roll_power;

static roll_power roll_figures(const ml_model *m, double alpha, double V) {
  roll_power rp;
  double c0[ML_NCOEF], c1[ML_NCOEF], d[ML_NRD], phi = 30.0 * (M_PI / 180.0);
  ml_controls z = {0, 0, 0}, one = {0, 1, 0};
  ml_aero_coefficients(&m->ac, alpha, 0.0, z, c0);
  ml_aero_coefficients(&m->ac, alpha, 0.0, one, c1);
  ml_rotary_eval(&m->ac, alpha, d);
  rp.Cl_da = c1[ML_CL] - c0[ML_CL];
  rp.aileron = fabs(rp.Cl_da) * m->ac.da_max_deg;
  rp.Clr = d[ML_RD_CLR];
  rp.r_hat = ML_G0 * tan(phi) * cos(phi) / V * m->ac.span_m / (2.0 * V);
  rp.overbank = rp.Clr * rp.r_hat;
  rp.Clp = d[ML_RD_CLP];
  rp.p_hat = rp.aileron / fabs(rp.Clp);
  return rp;
}

/* Why the phugoid misses Level 1, from phugoid_why's figures. */
static void describe_phugoid(text_out *o, const ml_handling_point *p) {
  const double(*c)[5] = p->phugoid_share; /* [V alpha q theta h] x [V alpha q theta h] */
  double rest = 0.0; /* the terms not named below (the h row and column among them) */
  for (int i = 0; i < 5; i++)
    for (int j = 0; j < 5; j++) rest += c[i][j];
  rest -= c[2][2] + c[2][1] + c[2][0] + c[0][0] + c[0][1] + c[1][0] + c[1][1] + c[0][3] + c[3][2];
  say(o,
      "  why the phugoid grows: with alpha held (Lanchester) it would swing at sqrt(2) g/V = "
      "%.2f rad/s, damped by the drag's rise with speed (zeta = C_D/(sqrt 2 C_L) = %.3f); "
      "but the pitch motion is only %.1f times faster (short period %.2f rad/s), so alpha "
      "moves with the swing, which slows to %.2f rad/s. Its growth rate %+.4f 1/s is the sum "
      "of: pitch damping (Cmq) %+.4f, pitch stiffness (Cm_alpha) %+.4f, the drag's rise with "
      "speed %+.4f (X_V %+.4f 1/s; the drag alone gives %+.4f), the drag's and gravity's "
      "change with alpha along the path %+.4f, the lift's change with speed and alpha "
      "%+.4f, gravity's pull along the path and theta' = q %+.4f, the rest %+.4f\n",
      p->lanchester_omega, p->lanchester_zeta, p->short_period_omega / p->lanchester_omega,
      p->short_period_omega, p->phugoid_omega, -p->phugoid_zeta * p->phugoid_omega, c[2][2],
      c[2][1] + c[2][0], c[0][0], p->phugoid_X_V, p->phugoid_drag_X_V, c[0][1], c[1][0] + c[1][1],
      c[0][3] + c[3][2], rest);
}

static void describe_point(text_out *o, const ml_handling_point *p) {
  /* (its figures, then why a figure short of Level 1 is, where the model says) */
  say(o, "At %s = %.2f m/s (alpha %.1f deg):\n", p->label, p->V, p->alpha * (180.0 / M_PI));
  if (p->spiral_t_double_s == INFINITY)
    say(o, "  spiral: stable: %s\n", level_name(p->level[ML_HQ_SPIRAL]));
  else
    say(o, "  spiral: doubles in %.1f s: %s%s\n", p->spiral_t_double_s,
        level_name(p->level[ML_HQ_SPIRAL]),
        p->level[ML_HQ_SPIRAL] > 1 ? " (Level 1: at least 20 s)" : "");
  say(o, "  Dutch roll: damping ratio %.3f, zeta omega %.3f 1/s, omega %.2f rad/s: %s%s\n",
      p->dutch_zeta, p->dutch_zeta * p->dutch_omega, p->dutch_omega,
      level_name(p->level[ML_HQ_DUTCH_ROLL]),
      p->level[ML_HQ_DUTCH_ROLL] > 1 ? " (Level 1: 0.08, 0.15 1/s, 0.4 rad/s)" : "");
  say(o, "  roll: time constant %.2f s: %s%s\n", p->roll_tau_s, level_name(p->level[ML_HQ_ROLL]),
      p->level[ML_HQ_ROLL] > 1 ? " (Level 1: at most 1.4 s)" : "");
  char grows[48] = "";
  if (p->phugoid_t_double_s < INFINITY)
    snprintf(grows, sizeof grows, " (doubles in %.1f s)", p->phugoid_t_double_s);
  say(o, "  phugoid: damping ratio %.3f%s: %s%s\n", p->phugoid_zeta, grows,
      level_name(p->level[ML_HQ_PHUGOID]),
      p->level[ML_HQ_PHUGOID] > 1 ? " (Level 1: at least 0.04; Level 2: at least 0)" : "");
  if (p->level[ML_HQ_PHUGOID] > 1) describe_phugoid(o, p);
  if (p->level[ML_HQ_SPIRAL] > 1)
    say(o,
        "  why the spiral diverges: Cl_beta Cnr - Cn_beta Clr = %.4f per rad, below 0 (the "
        "table's dihedral effect Cl_beta %.4f and weathercock Cn_beta %.4f per rad against "
        "the yaw damping Cnr %.4f and Clr %.3f); the tail gives Cnr %.4f of it and Clr %.4f, "
        "and a stable spiral needs Cl_beta below %.4f per rad: the table's static lateral data "
        "set the spiral, not the tail\n",
        p->spiral_margin, p->Cl_beta, p->Cn_beta, p->Cnr, p->Clr, p->tail_Cnr, p->tail_Clr,
        p->Cn_beta * p->Clr / p->Cnr);
}

size_t ml_handling_describe(const ml_model *m, const ml_handling *hd, char *out, size_t n) {
  text_out o = {out, n, 0};
  if (n) out[0] = '\0';
  say(&o,
      "Handling (MIL-F-8785C, Class I, category B) at h = %.0f m: V_S = %.2f m/s from the "
      "table's C_L max %.3f (alpha %.1f deg), minimum sink at %.2f m/s\n",
      hd->h, hd->V_S, hd->CL_max, hd->alpha_CL_max_deg, hd->V_min_sink);
  for (int i = 0; i < 2; i++) describe_point(&o, &hd->at[i]);
  double V = 1.4 * hd->V_S;
  if (hd->reversal_s == hd->reversal_s)
    say(&o,
        "Roll reversal from 30 deg to -30 deg of bank at 1.4 V_S = %.2f m/s, aileron and "
        "rudder coordinated: %.2f s (aim: at most 5 s)\n",
        V, hd->reversal_s);
  else
    say(&o, "Roll reversal at 1.4 V_S = %.2f m/s: -30 deg not reached within 30 s\n", V);
  if (!(hd->reversal_s <= 5.0)) {
    ml_glide_trim t;
    double alpha = ml_trim_glide(m, V, hd->h, &t, NULL) == ML_OK ? t.alpha : hd->at[0].alpha;
    roll_power rp = roll_figures(m, alpha, V);
    say(&o,
        "  why it is slow: in the 30 deg turn at %.1f m/s the outer wing's extra speed "
        "(r b/2V = %.3f) rolls the glider into the turn with Clr r^ = %.3f, against full "
        "aileron's %.3f (%.0f deg, Cl_da %.5f per deg, Eq. 30): the aileron barely holds the "
        "bank, let alone reverses it; rolling freely, full aileron against Clp %.3f gives p b/2V "
        "= %.3f. A light wing loading flies this slowly, where a turn's yaw rate is large on "
        "an 18 m span\n",
        V, rp.r_hat, rp.overbank, rp.aileron, m->ac.da_max_deg, rp.Cl_da, rp.Clp, rp.p_hat);
  }
  return o.len;
}
