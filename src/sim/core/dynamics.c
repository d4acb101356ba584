/* dynamics.c: the equations of motion (docs/model.md section 3) and the
 * quantities they imply, as stages in the order they depend on each other:
 *   kinematics and wind => aerodynamics (whole envelope) => apparent mass and microlift =>
 *   accelerations => energy budget powers; the readouts (ml_derived) only on request.
 *
 * The paper's model (PAPER):
 *   M_T v' + omega x (M_T v) = F_0 + F_m + m L g_E
 *   J omega' + omega x (J omega) = Q
 *   F_0 = omega x (M L w_g) - M (omega x (L w_g)) + F_A
 * KIRCHHOFF adds the Munk moment -v_r x (M v_r) to Q; TRANSLATIONAL (the default) drops
 * omega x (M v_r) from the translation equation:
 *   M_T v' + omega x (m v) = -M (omega x (L w_g)) + F_A + F_m + m L g_E
 * and in all three
 *   G' = (chi V / c) (grad w_g(r) - G)
 *   r' = L^T v,   quat' = 1/2 quat (x) (0, omega)
 *   F^_m = M L G L^T v, F_m = |F^_m| unit(F^_m - (F^_m . v^) v^)
 *
 * Sign of F^_m (derived once): Lagrange's equation with T = 1/2 v_r . M v_r gives
 * -d/dt(M v_r) with d(L w_g)/dt = -omega x L w_g + L grad(w_g) L^T v, hence +M L grad L^T v.
 * Flying level (L = I, v = (u, 0, 0), u > 0) into a strengthening updraft dU/dx > 0: the
 * NED gradient entry is d w_z / dx = -dU/dx < 0, so F^_m_z = M33 (-dU/dx) u < 0: up. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "internal_core.h"
#include "microlift/core/aero.h"
#include "microlift/core/aircraft.h"
#include "microlift/core/atmosphere.h"
#include "microlift/core/control_law.h"
#include "microlift/core/derived.h"
#include "microlift/core/mathu.h"
#include "microlift/core/model.h"
#include "microlift/core/state.h"
#include "microlift/core/status.h"
#include "microlift/core/trim.h"
#include "stages.h"

static inline double clip(double x, double lim) { return x > lim ? lim : x < -lim ? -lim : x; }

ml_controls ml_controls_clip(const ml_aircraft *ac, ml_controls c) {
  c.de = clip(c.de, ac->de_max_deg);
  c.da = clip(c.da, ac->da_max_deg);
  c.dr = clip(c.dr, ac->dr_max_deg);
  return c;
}

const char *const ml_apparent_mass_model_names[] = {"translational", "paper", "kirchhoff", NULL};

const char *ml_apparent_mass_model_name(ml_apparent_mass_model a) {
  return a >= ML_AMM_TRANSLATIONAL && a <= ML_AMM_KIRCHHOFF ? ml_apparent_mass_model_names[a] : "?";
}

int mli_coefficients(const ml_aircraft *ac, const double om[3], double V, double alpha, double beta,
                     ml_controls ctl, double coef[ML_NCOEF]) {
  const mli_stage_ctl sc = mli_stage_controls(ac, ctl);
  return coefficients(ac, om, V, alpha, beta, &sc, coef);
}

/* The readouts (ml_derived) of an evaluation: what no step needs, computed only on request. */
/* (F_A, F_m, v_r; qS = qbar S) => C_L, C_D, C_Lm (signed along the lift), L/D: the
 * coefficients in wind axes; zero where there is no airspeed. */
static void wind_axis_coefficients(const mli_eval *e, double qS, ml_derived *d) {
  const double V = e->V;
  if (!(V > 0.0 && qS > 0.0)) return;
  double vh[3] = {e->v_r[0] / V, e->v_r[1] / V, e->v_r[2] / V};
  /* lift direction: perpendicular to v_r in the plane of v_r and z_B, away from +z_B */
  double lh[3] = {vh[2] * vh[0], vh[2] * vh[1], vh[2] * vh[2] - 1.0};
  double nl = mlu_norm(lh);
  if (nl > 0.0)
    for (int i = 0; i < 3; i++) lh[i] /= nl;
  d->CL = mlu_dot(e->F_A, lh) / qS;
  d->CD = -mlu_dot(e->F_A, vh) / qS;
  double sg = mlu_dot(e->F_m, lh) > 0.0 ? 1.0 : -1.0;
  d->CLm = d->Fm_N > 0.0 ? sg * d->Fm_N / qS : 0.0;
  d->LD = d->CD != 0.0 ? d->CL / d->CD : 0.0;
}

static void fill_derived(const ml_model *m, const ml_xvec *x, ml_controls ctl, double psi_ref,
                         const mli_eval *e, const double P[ML_NWORK], ml_derived *d) {
  const ml_aircraft *ac = &m->ac;
  const double mass = ac->mass_kg, *v = x->v, *om = x->omega, V = e->V;
  memset(d, 0, sizeof *d);
  d->V = V;
  d->alpha = e->alpha;
  d->beta = e->beta;
  double phi, theta, psi;
  mlu_dcm_to_euler(e->L, &phi, &theta, &psi);
  d->phi = phi;
  d->theta = theta;
  d->psi = mlu_unwrap(psi, psi_ref);
  d->h = e->h;
  memcpy(d->L, e->L, sizeof d->L);
  memcpy(d->v_r, e->v_r, sizeof d->v_r);
  memcpy(d->v_earth, e->v_earth, sizeof d->v_earth);
  d->updraft = -e->w[2];
  d->dUdx = -e->grad[2][0];
  d->dUdy = -e->grad[2][1];
  d->rho = e->rho;
  d->qbar = e->qbar;
  d->out_of_table = e->outside;
  memcpy(d->F_aero, e->F_A, sizeof d->F_aero);
  memcpy(d->Q_aero, e->Q, sizeof d->Q_aero);
  memcpy(d->Q_munk, e->munk, sizeof d->Q_munk);
  memcpy(d->F_m_hat, e->F_hat, sizeof d->F_m_hat);
  memcpy(d->F_m, e->F_m, sizeof d->F_m);
  d->Fm_N = mlu_norm(e->F_m);
  wind_axis_coefficients(e, e->qbar * ac->area_m2, d);
  double om_v[3];
  mlu_cross(om, v, om_v);
  d->nz = -((e->vdot[2] + om_v[2]) - ML_G0 * e->L[2][2]) / ML_G0;
  double omJom = mlu_dot(om, e->Jom);
  d->ht = e->h + mlu_dot(v, v) / (2 * ML_G0) + omJom / (2 * mass * ML_G0);
  d->sink = e->v_earth[2];
  d->vario = -e->v_earth[2];
  double Jomdot[3];
  sym_vec(ac->inertia, m->inertia_diagonal, e->omdot, Jomdot);
  d->te_vario = d->vario + (mlu_dot(v, e->vdot) + mlu_dot(om, Jomdot) / mass) / ML_G0;
  double still = ml_still_air_sink(m, V, e->h);
  d->netto = isfinite(still) ? d->te_vario + still : NAN;
  /* Eq. 22 with the updraft gradient in body-horizontal axes (heading psi) */
  double cp = cos(psi), sp = sin(psi);
  double gx = d->dUdx * cp + d->dUdy * sp, gy = -d->dUdx * sp + d->dUdy * cp;
  double den = gx * cos(e->alpha);
  if (den == 0.0)
    d->beta_star = gy == 0.0 ? 0.0 : copysign(M_PI / 2, gy);
  else
    d->beta_star = atan(gy / den);
  memcpy(d->vdot, e->vdot, sizeof d->vdot);
  memcpy(d->omegadot, e->omdot, sizeof d->omegadot);
  d->P_aero = P[ML_WORK_AERO];
  d->P_microlift = P[ML_WORK_MICROLIFT];
  d->P_apparent = P[ML_WORK_APPARENT];
  d->P_moment = P[ML_WORK_MOMENT];
  d->P_artefact = P[ML_WORK_ARTEFACT];
  d->P_air = P[ML_WORK_AIR];
  d->P_drag = mlu_dot(e->F_A, e->v_r);
  double Mvr[3] = {0, 0, 0};
  if (m->has_apparent_mass) sym_vec(ac->apparent_mass, m->apparent_mass_diagonal, e->v_r, Mvr);
  d->E_flow = 0.5 * mlu_dot(e->v_r, Mvr);
  double pe = -mass * ML_G0 * x->r[2];
  d->E_total = pe + 0.5 * mass * mlu_dot(v, v) + 0.5 * omJom;
  d->E_conserved = pe + 0.5 * mlu_dot(v, e->MTv) + 0.5 * omJom;
  for (int k = 0; k < ML_NWORK; k++) d->ht_gain[k] = x->work[k] / (mass * ML_G0);
  d->ctl = ctl;
}

int mli_deriv(const ml_model *m, const ml_xvec *x, ml_controls ctl, int winds, double psi_ref,
              ml_xvec *dx, ml_derived *d) {
  ctl = ml_controls_clip(&m->ac, ctl);
  mli_eval e;
  double P[ML_NWORK];
  const mli_stage_ctl sc = mli_stage_controls(&m->ac, ctl);
  deriv_stages(m, x, &sc, winds, &e, P, dx);
  if (d) fill_derived(m, x, ctl, psi_ref, &e, P, d);
  return e.outside;
}

int mli_deriv_eval(const ml_model *m, const ml_xvec *x, ml_controls ctl, mli_eval *e, ml_xvec *dx) {
  double P[ML_NWORK];
  const mli_stage_ctl sc = mli_stage_controls(&m->ac, ml_controls_clip(&m->ac, ctl));
  deriv_stages(m, x, &sc, 1, e, P, dx);
  return e->outside;
}

void mli_flight_angles_eval(const ml_model *m, const ml_state *s, mli_angles *a, mli_eval *e) {
  stage_kinematics(m, &s->x, 1, e);
  a->V = e->V;
  a->alpha = e->alpha;
  a->beta = e->beta;
  double psi;
  mlu_dcm_to_euler(e->L, &a->phi, &a->theta, &psi);
  a->psi = mlu_unwrap(psi, s->psi_cont);
  a->h = e->h;
}

void mli_flight_angles(const ml_model *m, const ml_state *s, mli_angles *a) {
  mli_eval e;
  mli_flight_angles_eval(m, s, a, &e);
}

void ml_derivatives(const ml_model *m, const ml_state *s, ml_controls ctl, ml_xvec *dx,
                    ml_derived *d) {
  mli_deriv(m, &s->x, ctl, 1, s->psi_cont, dx, d);
}

void ml_derive(const ml_model *m, const ml_state *s, ml_derived *d) {
  mli_deriv(m, &s->x, s->ctl, 1, s->psi_cont, NULL, d);
}

double ml_still_air_sink(const ml_model *m, double V_mps, double h_m) {
  if (m->polar_n < 2) return NAN;
  /* the polar was trimmed at h = 0: equivalent airspeed against that density */
  double rho = m->rho_fixed > 0.0 ? m->rho_fixed : ml_isa_density(h_m);
  double rho_ref = m->rho_fixed > 0.0 ? m->rho_fixed : ml_isa_density(0.0);
  double Ve = V_mps * sqrt(rho / rho_ref);
  double u = (Ve - m->polar_V0) / m->polar_dV;
  if (!(u >= 0.0) || u > m->polar_n - 1) return NAN;
  int i = (int)floor(u);
  if (i > m->polar_n - 2) i = m->polar_n - 2;
  double f = u - i;
  double ratio = (1 - f) * m->polar_sink_ratio[i] + f * m->polar_sink_ratio[i + 1];
  return isfinite(ratio) ? ratio * V_mps : NAN;
}

double ml_stall_speed(const ml_model *m, double h_m) {
  const ml_aircraft *ac = &m->ac;
  double CL_max = 0.0;
  for (int i = -250; i <= 250; i++) { /* the table's alpha range, 0.1 deg apart */
    double coef[ML_NCOEF], a = 0.1 * i * M_PI / 180.0;
    ml_aero_eval(&ac->aero, 0.1 * i, 0.0, coef, NULL);
    CL_max = fmax(CL_max, -coef[ML_CZ] * cos(a) + coef[ML_CX] * sin(a));
  }
  double rho = m->rho_fixed > 0.0 ? m->rho_fixed : ml_isa_density(h_m);
  return CL_max > 0.0 ? sqrt(2.0 * ac->mass_kg * ML_G0 / (rho * ac->area_m2 * CL_max)) : NAN;
}

double ml_min_sink(const ml_model *m, double h_m, double *V_mps) {
  /* the polar's sink over equivalent airspeed is ratio(Ve) Ve / sigma^1/2 at true airspeed
   * Ve / sigma^1/2: its minimum at Ve*, whatever the altitude. Between nodes ratio is linear,
   * so sink is a parabola in Ve: its vertex is searched too (a node's value would stand
   * above the true minimum and let a flight beat the reference) */
  double best = INFINITY, best_ve = NAN;
  for (int i = 0; i + 1 < m->polar_n; i++) {
    double r0 = m->polar_sink_ratio[i], r1 = m->polar_sink_ratio[i + 1];
    if (!isfinite(r0) || !isfinite(r1)) continue;
    double v0 = m->polar_V0 + i * m->polar_dV, k = (r1 - r0) / m->polar_dV;
    double cand[3] = {v0, v0 + m->polar_dV, k > 0 ? v0 - (r0 - k * v0) / (2 * k) : v0};
    for (int c = 0; c < 3; c++) {
      double ve = fmin(fmax(cand[c], v0), v0 + m->polar_dV);
      double sink = (r0 + k * (ve - v0)) * ve;
      if (sink < best) best = sink, best_ve = ve;
    }
  }
  if (!isfinite(best)) return NAN;
  double rho = m->rho_fixed > 0.0 ? m->rho_fixed : ml_isa_density(h_m);
  double rho_ref = m->rho_fixed > 0.0 ? m->rho_fixed : ml_isa_density(0.0);
  double root_sigma = sqrt(rho / rho_ref);
  if (V_mps) *V_mps = best_ve / root_sigma;
  return best / root_sigma;
}

/* The model's initial state: the trimmed wings-level glide, or the free state of [initial]. */
ml_status ml_state_init(const ml_model *m, ml_state *s, ml_error *err) {
  memset(s, 0, sizeof *s);
  const ml_initial *in = &m->init;
  double r[3] = {in->x_m, in->y_m, -in->h_m};
  double psi = in->psi_deg * M_PI / 180.0;
  const double d2r = M_PI / 180.0;
  if (in->trim_glide) {
    ml_glide_trim g;
    ml_status st = ml_trim_glide(m, in->V_mps, in->h_m, &g, err);
    if (st != ML_OK) {
      char msg[sizeof err->msg];
      snprintf(msg, sizeof msg, "%s", err ? err->msg : "");
      return ml_fail(err, st, "%s: [initial] trim = glide: %s", m->source, msg);
    }
    ml_state_set(m, s, r, in->V_mps, g.alpha, 0.0, 0.0, g.theta, psi, NULL);
    s->ctl.de = g.de;
  } else {
    double om[3] = {in->p_dps * d2r, in->q_dps * d2r, in->r_dps * d2r};
    ml_state_set(m, s, r, in->V_mps, in->alpha_deg * d2r, in->beta_deg * d2r, in->phi_deg * d2r,
                 in->theta_deg * d2r, psi, om);
    s->ctl = ml_controls_clip(&m->ac, in->ctl);
  }
  return ML_OK;
}

void ml_state_set(const ml_model *m, ml_state *s, const double r_ned[3], double V_mps, double alpha,
                  double beta, double phi, double theta, double psi, const double omega[3]) {
  memset(&s->x, 0, sizeof s->x);
  double L[3][3], w[3], grad[3][3], Lw[3];
  mlu_euler_to_dcm(phi, theta, psi, L);
  mlu_euler_to_quat(phi, theta, psi, s->x.quat);
  for (int i = 0; i < 3; i++) s->x.r[i] = r_ned[i];
  ml_wind_at(m, r_ned, w, grad);
  mlu_mat_vec(L, w, Lw);
  double vr[3] = {V_mps * cos(alpha) * cos(beta), V_mps * sin(beta),
                  V_mps * sin(alpha) * cos(beta)};
  for (int i = 0; i < 3; i++) {
    s->x.v[i] = vr[i] + Lw[i];
    s->x.omega[i] = omega ? omega[i] : 0.0;
  }
  s->psi_cont = psi;
  s->out_of_table = 0;
}
