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

/* the elementary functions of the step on two lanes (vmath.h: the batch's, lane for lane) */
#define VM_D mli_v2d
#define VM_I mli_v2i
#include "vmath.h"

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

/* a x for a symmetric 3x3 a known to be diagonal or not (skipping the zero off-diagonal
 * products gives the same values) */
static inline void sym_vec(const double a[3][3], int diagonal, const double x[3], double out[3]) {
  if (diagonal) {
    out[0] = a[0][0] * x[0];
    out[1] = a[1][1] * x[1];
    out[2] = a[2][2] * x[2];
  } else {
    mlu_mat_vec(a, x, out);
  }
}

/* Stage 1: (quat, r, v; winds) => L, wind, v_r, V, h, alpha, beta. */
static void stage_kinematics(const ml_model *m, const ml_xvec *x, int winds, mli_eval *e) {
  /* L from the quaternion, divided by |q|^2 so a stage's unnormalised q is fine */
  mlu_quat_to_dcm(x->quat, e->L);
  double qn = x->quat[0] * x->quat[0] + x->quat[1] * x->quat[1] + x->quat[2] * x->quat[2] +
              x->quat[3] * x->quat[3];
  const double inv_qn = 1.0 / qn;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) e->L[i][j] *= inv_qn;
  if (winds) {
    ml_wind_at(m, x->r, e->w, e->grad); /* sets both */
  } else {
    memset(e->w, 0, sizeof e->w);
    memset(e->grad, 0, sizeof e->grad);
  }
  mlu_mat_vec(e->L, e->w, e->Lw);
  for (int i = 0; i < 3; i++) e->v_r[i] = x->v[i] - e->Lw[i];
  mlu_mat_t_vec(e->L, x->v, e->v_earth);
  e->V = mlu_norm(e->v_r);
  e->h = -x->r[2];
  /* alpha = atan2(w, u) and beta = asin(v / V) = atan2(v, (u^2 + w^2)^1/2) (no clamp, 0 at
   * V = 0), the two in the lanes of one call (vmath.h: the batch's bits) */
  const double *vr = e->v_r;
  mli_v2d ab =
      mlv_atan2((mli_v2d){vr[2], vr[1]}, (mli_v2d){vr[0], sqrt(vr[0] * vr[0] + vr[2] * vr[2])});
  e->alpha = ab[0];
  e->beta = ab[1];
}

/* Stage 1b: (h, V) => rho, qbar. */
static void stage_air(const ml_model *m, mli_eval *e) {
  e->rho = m->rho_fixed > 0.0 ? m->rho_fixed : ml_isa_density(e->h);
  e->qbar = 0.5 * e->rho * e->V * e->V;
}

/* Rotary damping (docs/model.md section 4.4): the aircraft file's constants (in the sums
 * as first written, so their flights keep their bits), or the geometry's derivatives at
 * alpha (rotary.c) with the fin's side force. */
static void add_rotary_damping(const ml_aircraft *ac, const double om[3], double V, double alpha,
                               double coef[ML_NCOEF]) {
  double ph = om[0] * ac->span_m / (2 * V), qh = om[1] * ac->chord_m / (2 * V),
         rh = om[2] * ac->span_m / (2 * V);
  if (ac->damping_source == ML_DAMPING_CONSTANTS) {
    coef[ML_CL] += ac->Clp * ph + ac->Clr * rh;
    coef[ML_CM] += ac->Cmq * qh;
    coef[ML_CN] += ac->Cnp * ph + ac->Cnr * rh;
    return;
  }
  double d[ML_NRD];
  ml_rotary_eval(ac, alpha, d);
  coef[ML_CL] += d[ML_RD_CLP] * ph + d[ML_RD_CLR] * rh;
  coef[ML_CM] += d[ML_RD_CMQ] * qh;
  coef[ML_CN] += d[ML_RD_CNP] * ph + d[ML_RD_CNR] * rh;
  coef[ML_CY] += d[ML_RD_CYP] * ph + d[ML_RD_CYR] * rh;
}

int mli_coefficients(const ml_aircraft *ac, const double om[3], double V, double alpha, double beta,
                     ml_controls ctl, double coef[ML_NCOEF]) {
  int outside = ml_aero_coefficients(ac, alpha, beta, ctl, coef);
  if (ac->damping && V > 1e-3) add_rotary_damping(ac, om, V, alpha, coef);
  return outside;
}

/* Stage 2: (alpha, beta, omega, V, qbar; ctl) => coef, outside, F_A, Q: the whole-envelope
 * coefficients with control increments, plus rotary damping. */
static void stage_aerodynamics(const ml_model *m, const ml_xvec *x, ml_controls ctl, mli_eval *e) {
  const ml_aircraft *ac = &m->ac;
  e->outside = mli_coefficients(ac, x->omega, e->V, e->alpha, e->beta, ctl, e->coef);
  memset(e->F_A, 0, sizeof e->F_A);
  memset(e->Q, 0, sizeof e->Q);
  if (m->aero_forces) {
    double qS = e->qbar * ac->area_m2;
    e->F_A[0] = qS * e->coef[ML_CX];
    e->F_A[1] = qS * e->coef[ML_CY];
    e->F_A[2] = qS * e->coef[ML_CZ];
    e->Q[0] = qS * ac->span_m * e->coef[ML_CL];
    e->Q[1] = qS * ac->chord_m * e->coef[ML_CM];
    e->Q[2] = qS * ac->span_m * e->coef[ML_CN];
  }
}

/* Stage 3: (v, omega, G, L w, v_r) => F_wind, gyro_M, F^_m, F_m, M v, Munk moment,
 * P_artefact. The apparent-mass forces other than the acceleration reaction -M v', by model:
 *   PAPER, KIRCHHOFF:  F_wind = omega x (M L w) - M (omega x L w), and -omega x (M v) in the
 *                      inertial term (together -M (omega x L w) - omega x (M v_r))
 *   TRANSLATIONAL:     F_wind = -M (omega x L w)
 * and the microlift F_m = |F^_m| unit(F^_m - (F^_m . v^) v^), F^_m = M L G L^T v. */
static void stage_apparent_mass(const ml_model *m, const ml_xvec *x, mli_eval *e) {
  memset(e->F_wind, 0, sizeof e->F_wind);
  e->gyro_M = 0;
  memset(e->F_hat, 0, sizeof e->F_hat);
  memset(e->F_m, 0, sizeof e->F_m);
  memset(e->Mv, 0, sizeof e->Mv);
  memset(e->munk, 0, sizeof e->munk);
  e->P_artefact = 0.0;
  if (!m->has_apparent_mass) return;
  const double(*M)[3] = m->ac.apparent_mass;
  const int mdiag = m->apparent_mass_diagonal;
  const ml_apparent_mass_model amm = m->ac.apparent_mass_model;
  const double *om = x->omega, *v = x->v;
  double om_Lw[3], M_om_Lw[3];
  mlu_cross(om, e->Lw, om_Lw);
  sym_vec(M, mdiag, om_Lw, M_om_Lw);
  sym_vec(M, mdiag, v, e->Mv);
  if (amm == ML_AMM_TRANSLATIONAL) {
    for (int i = 0; i < 3; i++) e->F_wind[i] = -M_om_Lw[i];
  } else {
    double MLw[3], om_MLw[3];
    sym_vec(M, mdiag, e->Lw, MLw);
    mlu_cross(om, MLw, om_MLw);
    for (int i = 0; i < 3; i++) e->F_wind[i] = om_MLw[i] - M_om_Lw[i];
    e->gyro_M = 1;
    double Mvr[3], om_Mvr[3];
    sym_vec(M, mdiag, e->v_r, Mvr);
    mlu_cross(om, Mvr, om_Mvr);
    if (amm == ML_AMM_PAPER) {
      /* the work the Munk moment would balance: -v_r . (omega x M v_r) */
      e->P_artefact = -mlu_dot(e->v_r, om_Mvr);
    } else {
      mlu_cross(e->v_r, Mvr, e->munk);
      for (int i = 0; i < 3; i++) e->munk[i] = -e->munk[i];
    }
  }
  double Gve[3], LGve[3];
  mlu_mat_vec(x->G, e->v_earth, Gve);
  mlu_mat_vec(e->L, Gve, LGve);
  sym_vec(M, mdiag, LGve, e->F_hat);
  double n_hat = mlu_norm(e->F_hat), V = e->V;
  if (V > 0.0 && n_hat > 0.0) {
    double vh[3] = {e->v_r[0] / V, e->v_r[1] / V, e->v_r[2] / V};
    double along = mlu_dot(e->F_hat, vh), perp[3];
    for (int i = 0; i < 3; i++) perp[i] = e->F_hat[i] - along * vh[i];
    double np = mlu_norm(perp);
    /* a part along v_r of relative size 1e-14 is rounding: no direction, no force */
    if (np > 1e-14 * n_hat)
      for (int i = 0; i < 3; i++) e->F_m[i] = n_hat * perp[i] / np;
  }
}

/* Stage 4: (forces, moments) => v', omega':
 *   M_T v' = F_A + F_wind + F_m + m L g_E - omega x (m v + [gyro_M] M v)
 *   J omega' = Q + Munk - omega x (J omega)
 * (the sums in this order: the PAPER model's flights are those of the paper's equations as
 * first written here, to the bit) */
static void stage_accelerations(const ml_model *m, const ml_xvec *x, mli_eval *e) {
  const ml_aircraft *ac = &m->ac;
  const double mass = ac->mass_kg, *om = x->omega, *v = x->v;
  double gyro[3], om_gyro[3], rhs[3];
  for (int i = 0; i < 3; i++) {
    e->MTv[i] = mass * v[i] + e->Mv[i];
    gyro[i] = e->gyro_M ? e->MTv[i] : mass * v[i];
  }
  mlu_cross(om, gyro, om_gyro);
  for (int i = 0; i < 3; i++) {
    double F0 = m->has_apparent_mass ? e->F_A[i] + e->F_wind[i] : e->F_A[i];
    rhs[i] = F0 + e->F_m[i] + mass * ML_G0 * e->L[i][2] - om_gyro[i];
  }
  sym_vec(m->mass_total_inv, m->apparent_mass_diagonal, rhs, e->vdot);
  double om_Jom[3], mrhs[3];
  sym_vec(ac->inertia, m->inertia_diagonal, om, e->Jom);
  mlu_cross(om, e->Jom, om_Jom);
  for (int i = 0; i < 3; i++) mrhs[i] = e->Q[i] + e->munk[i] - om_Jom[i];
  sym_vec(m->inertia_inv, m->inertia_diagonal, mrhs, e->omdot);
}

/* Stage 5: => the energy budget's powers (docs/model.md section 10). With
 * m (v' + omega x v) = F_A + F_m + m L g_E + F_app, E = m g h + 1/2 m |v|^2 +
 * 1/2 omega.J omega changes at P_aero + P_microlift + P_apparent + P_moment exactly, with
 * F_app = F_wind - M v' - [gyro_M] omega x (M v). */
static void stage_powers(const ml_model *m, const ml_xvec *x, const mli_eval *e,
                         double P[ML_NWORK]) {
  const double *v = x->v, *om = x->omega;
  P[ML_WORK_AERO] = mlu_dot(e->F_A, v);
  P[ML_WORK_MICROLIFT] = mlu_dot(e->F_m, v);
  double P_app = 0.0;
  if (m->has_apparent_mass) {
    double Mvdot[3], om_Mv[3] = {0, 0, 0}, f[3];
    sym_vec(m->ac.apparent_mass, m->apparent_mass_diagonal, e->vdot, Mvdot);
    if (e->gyro_M) mlu_cross(om, e->Mv, om_Mv);
    for (int i = 0; i < 3; i++) f[i] = e->F_wind[i] - Mvdot[i] - om_Mv[i];
    P_app = mlu_dot(v, f);
  }
  P[ML_WORK_APPARENT] = P_app;
  double Qt[3] = {e->Q[0] + e->munk[0], e->Q[1] + e->munk[1], e->Q[2] + e->munk[2]};
  P[ML_WORK_MOMENT] = mlu_dot(om, Qt);
  P[ML_WORK_ARTEFACT] = e->P_artefact;
  P[ML_WORK_AIR] = mlu_dot(e->F_A, e->Lw);
  double dE = P[ML_WORK_AERO] + P[ML_WORK_MICROLIFT] + P_app + P[ML_WORK_MOMENT];
  P[ML_WORK_OUTSIDE] = e->outside ? dE : 0.0;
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

/* The stages of one evaluation into e, the powers into P and (if dx) the derivatives. */
static void deriv_stages(const ml_model *m, const ml_xvec *x, ml_controls ctl, int winds,
                         mli_eval *e, double P[ML_NWORK], ml_xvec *dx) {
  stage_kinematics(m, x, winds, e);
  stage_air(m, e);
  stage_aerodynamics(m, x, ctl, e);
  stage_apparent_mass(m, x, e);
  stage_accelerations(m, x, e);
  stage_powers(m, x, e, P);
  if (!dx) return;
  const double *om = x->omega;
  for (int i = 0; i < 3; i++) {
    dx->v[i] = e->vdot[i];
    dx->omega[i] = e->omdot[i];
    dx->r[i] = e->v_earth[i];
  }
  const double *q = x->quat;
  dx->quat[0] = 0.5 * (-q[1] * om[0] - q[2] * om[1] - q[3] * om[2]);
  dx->quat[1] = 0.5 * (q[0] * om[0] + q[2] * om[2] - q[3] * om[1]);
  dx->quat[2] = 0.5 * (q[0] * om[1] + q[3] * om[0] - q[1] * om[2]);
  dx->quat[3] = 0.5 * (q[0] * om[2] + q[1] * om[1] - q[2] * om[0]);
  double rate = m->chi * e->V / m->ac.chord_m;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) dx->G[i][j] = rate * (e->grad[i][j] - x->G[i][j]);
  for (int k = 0; k < ML_NWORK; k++) dx->work[k] = P[k];
}

int mli_deriv(const ml_model *m, const ml_xvec *x, ml_controls ctl, int winds, double psi_ref,
              ml_xvec *dx, ml_derived *d) {
  ctl = ml_controls_clip(&m->ac, ctl);
  mli_eval e;
  double P[ML_NWORK];
  deriv_stages(m, x, ctl, winds, &e, P, dx);
  if (d) fill_derived(m, x, ctl, psi_ref, &e, P, d);
  return e.outside;
}

int mli_deriv_eval(const ml_model *m, const ml_xvec *x, ml_controls ctl, mli_eval *e, ml_xvec *dx) {
  double P[ML_NWORK];
  deriv_stages(m, x, ml_controls_clip(&m->ac, ctl), 1, e, P, dx);
  return e->outside;
}

void mli_flight_angles(const ml_model *m, const ml_state *s, mli_angles *a) {
  mli_eval e;
  stage_kinematics(m, &s->x, 1, &e);
  a->V = e.V;
  a->alpha = e.alpha;
  a->beta = e.beta;
  double psi;
  mlu_dcm_to_euler(e.L, &a->phi, &a->theta, &psi);
  a->psi = mlu_unwrap(psi, s->psi_cont);
  a->h = e.h;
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
