/* stages.h: the stages of one evaluation of the equations of motion (docs/model.md section 3),
 * inline, in the order they depend on each other:
 *   kinematics and wind => aerodynamics (whole envelope) => apparent mass and microlift =>
 *   accelerations => energy budget powers => the derivatives.
 * The sign conventions and the equations are in dynamics.c's header. dynamics.c (the
 * derivatives with readouts, the tangent's record) and step.c (the step's stages, in both of
 * its copies: step_avx512.c) include this one source. Internal to src/sim/core. */
#ifndef MICROLIFT_STAGES_H
#define MICROLIFT_STAGES_H

#include <math.h>
#include <string.h>

#include "internal_core.h"
#include "microlift/core/aero.h"
#include "microlift/core/aircraft.h"
#include "microlift/core/atmosphere.h"
#include "microlift/core/mathu.h"
#include "microlift/core/model.h"
#include "microlift/core/state.h"
#include "spline_eval.h"

/* the elementary functions of the step on two lanes (vmath.h: the batch's, lane for lane) */
#define VM_D mli_v2d
#define VM_I mli_v2i
#include "vmath.h"

#include "atmosphere_lanes.h"
#include "gradient_flush.h"
#include "wind_eval.h"

/* a x for a symmetric 3x3 a known to be diagonal or not (skipping the zero off-diagonal
 * products gives the same values) */
MLI_INLINE void sym_vec(const double a[3][3], int diagonal, const double x[3], double out[3]) {
  if (diagonal) {
    out[0] = a[0][0] * x[0];
    out[1] = a[1][1] * x[1];
    out[2] = a[2][2] * x[2];
  } else {
    mlu_mat_vec(a, x, out);
  }
}

/* Stage 1: (quat, r, v; winds) => L, wind, v_r, V, h, alpha, beta. */
MLI_INLINE void stage_kinematics(const ml_model *m, const ml_xvec *x, int winds, mli_eval *e) {
  /* L from the quaternion, divided by |q|^2 so a stage's unnormalised q is fine */
  const double a = x->quat[0], b = x->quat[1], c = x->quat[2], d = x->quat[3];
  const double qn = a * a + b * b + c * c + d * d;
  const double inv_qn = 1.0 / qn;
  const double num[3][3] = {
      {a * a + b * b - c * c - d * d, 2 * (b * c + a * d), 2 * (b * d - a * c)},
      {2 * (b * c - a * d), a * a - b * b + c * c - d * d, 2 * (c * d + a * b)},
      {2 * (b * d + a * c), 2 * (c * d - a * b), a * a - b * b - c * c + d * d}};
  double(*L)[3] = e->L;
  MLI_UNROLL
  for (int i = 0; i < 3; i++) {
    MLI_UNROLL
    for (int j = 0; j < 3; j++) L[i][j] = num[i][j] * inv_qn;
  }
  const double *v = x->v;
  if (winds && m->n_wind > 0) {
    double w[3], grad[3][3]; /* (the caller's e stays in registers) */
    mli_wind_at(m, x->r, w, grad);
    memcpy(e->w, w, sizeof w);
    memcpy(e->grad, grad, sizeof grad);
    MLI_UNROLL
    for (int i = 0; i < 3; i++) e->Lw[i] = L[i][0] * w[0] + L[i][1] * w[1] + L[i][2] * w[2];
  } else {
    memset(e->w, 0, sizeof e->w);
    memset(e->grad, 0, sizeof e->grad);
    /* L w with w = +0 is a sum of zeros whose signs are L's; where 1 / |q|^2 is positive and
     * finite they are the numerators' signs, so the same zeros come without waiting for the
     * quotient, which then leaves the chain from v to v_r, alpha and the forces */
    const int plain = qn >= 0x1p-1000 && qn <= 0x1p1000;
    MLI_UNROLL
    for (int i = 0; i < 3; i++) {
      const double *r = plain ? num[i] : L[i];
      e->Lw[i] = r[0] * 0.0 + r[1] * 0.0 + r[2] * 0.0;
    }
  }
  MLI_UNROLL
  for (int i = 0; i < 3; i++) {
    e->v_r[i] = v[i] - e->Lw[i];
    e->v_earth[i] = L[0][i] * v[0] + L[1][i] * v[1] + L[2][i] * v[2];
  }
  const double *vr = e->v_r;
  e->V = sqrt(vr[0] * vr[0] + vr[1] * vr[1] + vr[2] * vr[2]);
  e->h = -x->r[2];
  /* alpha = atan2(w, u) and beta = asin(v / V) = atan2(v, (u^2 + w^2)^1/2) (no clamp, 0 at
   * V = 0), the two in the lanes of one call (vmath.h: the batch's bits) */
  mli_v2d ab =
      mlv_atan2((mli_v2d){vr[2], vr[1]}, (mli_v2d){vr[0], sqrt(vr[0] * vr[0] + vr[2] * vr[2])});
  e->alpha = ab[0];
  e->beta = ab[1];
}

/* Stage 1b: (h, V) => rho, qbar. */
MLI_INLINE void stage_air(const ml_model *m, mli_eval *e) {
  if (m->rho_fixed > 0.0)
    e->rho = m->rho_fixed;
  else if (!(e->h > MLI_ISA_H_TOP)) /* ml_isa_density of the troposphere, inline */
    e->rho = mlv_isa_troposphere_density(mlv_splat(e->h))[0];
  else
    e->rho = ml_isa_density(e->h);
  e->qbar = 0.5 * e->rho * e->V * e->V;
}

/* Rotary damping (docs/model.md section 4.4): the aircraft file's constants (in the sums
 * as first written, so their flights keep their bits), or the geometry's derivatives at
 * alpha (rotary.c) with the fin's side force. */
MLI_INLINE void add_rotary_damping(const ml_aircraft *ac, const double om[3], double V,
                                   double alpha, double coef[ML_NCOEF]) {
  double ph = om[0] * ac->span_m / (2 * V), qh = om[1] * ac->chord_m / (2 * V),
         rh = om[2] * ac->span_m / (2 * V);
  if (ac->damping_source == ML_DAMPING_CONSTANTS) {
    coef[ML_CL] += ac->Clp * ph + ac->Clr * rh;
    coef[ML_CM] += ac->Cmq * qh;
    coef[ML_CN] += ac->Cnp * ph + ac->Cnr * rh;
    return;
  }
  double d[ML_NRD];
  const ml_rotary *rt = &ac->rotary;
  const double a = alpha * (180.0 / M_PI);
  if (rt->built && a >= rt->alpha_deg[0] && a <= rt->alpha_deg[ML_RD_NA - 1])
    mli_rotary_spline(rt, a, d); /* ml_rotary_eval inside the data */
  else
    ml_rotary_eval(ac, alpha, d);
  coef[ML_CL] += d[ML_RD_CLP] * ph + d[ML_RD_CLR] * rh;
  coef[ML_CM] += d[ML_RD_CMQ] * qh;
  coef[ML_CN] += d[ML_RD_CNP] * ph + d[ML_RD_CNR] * rh;
  coef[ML_CY] += d[ML_RD_CYP] * ph + d[ML_RD_CYR] * rh;
}

/* A stage's controls with their increments to the coefficients (mli_control_increments): the
 * step's stages that share their controls (the held controls at all four, a law's value at
 * the two midpoint stages) share this record, so the increments are worked out once for them
 * (the same values: a function of the controls alone). */
typedef struct {
  ml_controls c;
  double dC[ML_NCOEF];
} mli_stage_ctl;

MLI_INLINE mli_stage_ctl mli_stage_controls(const ml_aircraft *ac, ml_controls c) {
  mli_stage_ctl sc = {.c = c};
  mli_control_increments(&ac->control, c, sc.dC);
  return sc;
}

/* ml_aero_coefficients (aero.c) with the rotary damping: inside the data the table spline
 * and the control increments, beyond it the envelope's extension. */
MLI_INLINE int coefficients(const ml_aircraft *ac, const double om[3], double V, double alpha,
                            double beta, const mli_stage_ctl *sc, double coef[ML_NCOEF]) {
  int outside = 0;
  double c[ML_NCOEF]; /* (what leaves for the calls below is this, not the caller's record) */
  mli_aero_eval(&ac->aero, alpha * (180.0 / M_PI), beta * (180.0 / M_PI), c, &outside);
  if (outside) { /* ml_aero_coefficients there, without its second look at the table */
    mli_envelope_extension(ac, alpha, beta, sc->c, c);
  } else {
    MLI_UNROLL
    for (int k = 0; k < ML_NCOEF; k++) c[k] += sc->dC[k];
  }
  if (ac->damping && V > 1e-3) add_rotary_damping(ac, om, V, alpha, c);
  MLI_UNROLL
  for (int k = 0; k < ML_NCOEF; k++) coef[k] = c[k];
  return outside;
}

/* Stage 2: (alpha, beta, omega, V, qbar; ctl) => coef, outside, F_A, Q: the whole-envelope
 * coefficients with control increments, plus rotary damping. */
MLI_INLINE void stage_aerodynamics(const ml_model *m, const ml_xvec *x, const mli_stage_ctl *ctl,
                                   mli_eval *e) {
  const ml_aircraft *ac = &m->ac;
  e->outside = coefficients(ac, x->omega, e->V, e->alpha, e->beta, ctl, e->coef);
  if (m->aero_forces) {
    double qS = e->qbar * ac->area_m2;
    e->F_A[0] = qS * e->coef[ML_CX];
    e->F_A[1] = qS * e->coef[ML_CY];
    e->F_A[2] = qS * e->coef[ML_CZ];
    e->Q[0] = qS * ac->span_m * e->coef[ML_CL];
    e->Q[1] = qS * ac->chord_m * e->coef[ML_CM];
    e->Q[2] = qS * ac->span_m * e->coef[ML_CN];
  } else {
    memset(e->F_A, 0, sizeof e->F_A);
    memset(e->Q, 0, sizeof e->Q);
  }
}

/* The microlift F_m = |F^_m| unit(F^_m - (F^_m . v^) v^), F^_m = M L G L^T v (zero where
 * G is: calm air, and before the first gust). */
MLI_INLINE void microlift(const ml_model *m, const ml_xvec *x, mli_eval *e) {
  const double(*M)[3] = m->ac.apparent_mass;
  const int mdiag = m->apparent_mass_diagonal;
  double Gve[3], LGve[3];
  mlu_mat_vec(x->G, e->v_earth, Gve);
  mlu_mat_vec(e->L, Gve, LGve);
  sym_vec(M, mdiag, LGve, e->F_hat);
  memset(e->F_m, 0, sizeof e->F_m);
  double n_hat = mlu_norm(e->F_hat), V = e->V;
  if (V > 0.0 && n_hat > 0.0) {
    double vh[3] = {e->v_r[0] / V, e->v_r[1] / V, e->v_r[2] / V};
    double along = mlu_dot(e->F_hat, vh), perp[3];
    MLI_UNROLL
    for (int i = 0; i < 3; i++) perp[i] = e->F_hat[i] - along * vh[i];
    double np = mlu_norm(perp);
    /* a part along v_r of relative size 1e-14 is rounding: no direction, no force */
    if (np > 1e-14 * n_hat) {
      MLI_UNROLL
      for (int i = 0; i < 3; i++) e->F_m[i] = n_hat * perp[i] / np;
    }
  }
}

/* Stage 3: (v, omega, G, L w, v_r) => F_wind, gyro_M, F^_m, F_m, M v, Munk moment,
 * P_artefact. The apparent-mass forces other than the acceleration reaction -M v', by model:
 *   PAPER, KIRCHHOFF:  F_wind = omega x (M L w) - M (omega x L w), and -omega x (M v) in the
 *                      inertial term (together -M (omega x L w) - omega x (M v_r))
 *   TRANSLATIONAL:     F_wind = -M (omega x L w)
 * and the microlift F_m = |F^_m| unit(F^_m - (F^_m . v^) v^), F^_m = M L G L^T v.
 * Where G is exactly zero (calm air, before the first gust, after the flush), F^_m is a zero
 * vector and F_m = 0 (microlift's test of |F^_m|). A step's stage (no readouts: F^_m unread)
 * sets both to +0 without the products: F_m's bits are the same (F^_m's zeros could have had
 * a sign). */
MLI_INLINE void stage_apparent_mass(const ml_model *m, const ml_xvec *x, int readouts,
                                    mli_eval *e) {
  e->gyro_M = 0;
  memset(e->munk, 0, sizeof e->munk);
  e->P_artefact = 0.0;
  if (!m->has_apparent_mass) {
    memset(e->F_wind, 0, sizeof e->F_wind);
    memset(e->F_hat, 0, sizeof e->F_hat);
    memset(e->F_m, 0, sizeof e->F_m);
    memset(e->Mv, 0, sizeof e->Mv);
    return;
  }
  const double(*M)[3] = m->ac.apparent_mass;
  const int mdiag = m->apparent_mass_diagonal;
  const ml_apparent_mass_model amm = m->ac.apparent_mass_model;
  const double *om = x->omega, *v = x->v;
  double om_Lw[3], M_om_Lw[3];
  mlu_cross(om, e->Lw, om_Lw);
  sym_vec(M, mdiag, om_Lw, M_om_Lw);
  sym_vec(M, mdiag, v, e->Mv);
  if (amm == ML_AMM_TRANSLATIONAL) {
    MLI_UNROLL
    for (int i = 0; i < 3; i++) e->F_wind[i] = -M_om_Lw[i];
  } else {
    double MLw[3], om_MLw[3];
    sym_vec(M, mdiag, e->Lw, MLw);
    mlu_cross(om, MLw, om_MLw);
    MLI_UNROLL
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
      MLI_UNROLL
      for (int i = 0; i < 3; i++) e->munk[i] = -e->munk[i];
    }
  }
  if (readouts || mli_gradient_nonzero(x->G)) {
    microlift(m, x, e);
  } else {
    memset(e->F_hat, 0, sizeof e->F_hat);
    memset(e->F_m, 0, sizeof e->F_m);
  }
}

/* Stage 4: (forces, moments) => v', omega':
 *   M_T v' = F_A + F_wind + F_m + m L g_E - omega x (m v + [gyro_M] M v)
 *   J omega' = Q + Munk - omega x (J omega)
 * (the sums in this order: the PAPER model's flights are those of the paper's equations as
 * first written here, to the bit) */
MLI_INLINE void stage_accelerations(const ml_model *m, const ml_xvec *x, mli_eval *e) {
  const ml_aircraft *ac = &m->ac;
  const double mass = ac->mass_kg, *om = x->omega, *v = x->v;
  double gyro[3], om_gyro[3], rhs[3];
  MLI_UNROLL
  for (int i = 0; i < 3; i++) {
    e->MTv[i] = mass * v[i] + e->Mv[i];
    gyro[i] = e->gyro_M ? e->MTv[i] : mass * v[i];
  }
  mlu_cross(om, gyro, om_gyro);
  MLI_UNROLL
  for (int i = 0; i < 3; i++) {
    double F0 = m->has_apparent_mass ? e->F_A[i] + e->F_wind[i] : e->F_A[i];
    rhs[i] = F0 + e->F_m[i] + mass * ML_G0 * e->L[i][2] - om_gyro[i];
  }
  sym_vec(m->mass_total_inv, m->apparent_mass_diagonal, rhs, e->vdot);
  double om_Jom[3], mrhs[3];
  sym_vec(ac->inertia, m->inertia_diagonal, om, e->Jom);
  mlu_cross(om, e->Jom, om_Jom);
  MLI_UNROLL
  for (int i = 0; i < 3; i++) mrhs[i] = e->Q[i] + e->munk[i] - om_Jom[i];
  sym_vec(m->inertia_inv, m->inertia_diagonal, mrhs, e->omdot);
}

/* What the energy budget's powers (stage_powers) read of a stage's state and evaluation. None
 * of it feeds the next stage: the step (step.c) keeps this record of each of its four stages
 * and works out their powers after the last, which leaves the chain of dependent operations
 * from stage to stage shorter (the same operations, so the same bits). */
typedef struct {
  double v[3], om[3], F_A[3], F_m[3], F_wind[3], vdot[3], Mv[3], Q[3], munk[3], Lw[3];
  double P_artefact;
  int gyro_M, outside;
} mli_power_in;

MLI_INLINE void mli_power_record(const ml_xvec *x, const mli_eval *e, mli_power_in *r) {
  MLI_UNROLL
  for (int i = 0; i < 3; i++) {
    r->v[i] = x->v[i];
    r->om[i] = x->omega[i];
    r->F_A[i] = e->F_A[i];
    r->F_m[i] = e->F_m[i];
    r->F_wind[i] = e->F_wind[i];
    r->vdot[i] = e->vdot[i];
    r->Mv[i] = e->Mv[i];
    r->Q[i] = e->Q[i];
    r->munk[i] = e->munk[i];
    r->Lw[i] = e->Lw[i];
  }
  r->P_artefact = e->P_artefact;
  r->gyro_M = e->gyro_M;
  r->outside = e->outside;
}

/* Stage 5: => the energy budget's powers (docs/model.md section 10). With
 * m (v' + omega x v) = F_A + F_m + m L g_E + F_app, E = m g h + 1/2 m |v|^2 +
 * 1/2 omega.J omega changes at P_aero + P_microlift + P_apparent + P_moment exactly, with
 * F_app = F_wind - M v' - [gyro_M] omega x (M v). */
MLI_INLINE void stage_powers(const ml_model *m, const mli_power_in *e, double P[ML_NWORK]) {
  const double *v = e->v, *om = e->om;
  P[ML_WORK_AERO] = mlu_dot(e->F_A, v);
  P[ML_WORK_MICROLIFT] = mlu_dot(e->F_m, v);
  double P_app = 0.0;
  if (m->has_apparent_mass) {
    double Mvdot[3], om_Mv[3] = {0, 0, 0}, f[3];
    sym_vec(m->ac.apparent_mass, m->apparent_mass_diagonal, e->vdot, Mvdot);
    if (e->gyro_M) mlu_cross(om, e->Mv, om_Mv);
    MLI_UNROLL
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

/* The stages up to the accelerations into e (readouts: F^_m too where G is zero). */
MLI_INLINE void deriv_forces(const ml_model *m, const ml_xvec *x, const mli_stage_ctl *ctl,
                             int winds, int readouts, mli_eval *e) {
  stage_kinematics(m, x, winds, e);
  stage_air(m, e);
  stage_aerodynamics(m, x, ctl, e);
  stage_apparent_mass(m, x, readouts, e);
  stage_accelerations(m, x, e);
}

/* The derivatives of x but its work integrals, from its stages e, those of G in the rows
 * g_rows says can move (mli_gradient_rows; the others are left alone). */
MLI_INLINE void deriv_out(const ml_model *m, const ml_xvec *x, const mli_eval *e, int g_rows,
                          ml_xvec *dx) {
  const double *om = x->omega;
  MLI_UNROLL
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
  MLI_UNROLL
  for (int i = 0; i < 3; i++) {
    if (!(g_rows & (i < 2 ? MLI_G_ROWS_12 : MLI_G_ROW_3))) continue;
    MLI_UNROLL
    for (int j = 0; j < 3; j++) dx->G[i][j] = rate * (e->grad[i][j] - x->G[i][j]);
  }
}

/* The stages of one evaluation into e, the powers into P and (if dx) the derivatives. */
MLI_INLINE void deriv_stages(const ml_model *m, const ml_xvec *x, const mli_stage_ctl *ctl,
                             int winds, mli_eval *e, double P[ML_NWORK], ml_xvec *dx) {
  deriv_forces(m, x, ctl, winds, 1, e);
  mli_power_in r;
  mli_power_record(x, e, &r);
  stage_powers(m, &r, P);
  if (!dx) return;
  deriv_out(m, x, e, MLI_G_ROWS_ALL, dx);
  MLI_UNROLL
  for (int k = 0; k < ML_NWORK; k++) dx->work[k] = P[k];
}

/* The derivatives at x for one of the step's stages but its work integrals' (dx->work is left
 * alone) and G's rows that stay (g_rows: mli_gradient_rows), and in rec what their powers need
 * (stage_powers): mli_deriv with the model's winds and without readouts (the same bits), the
 * controls clipped and their increments in ctl. */
MLI_INLINE int mli_deriv_step(const ml_model *restrict m, const ml_xvec *restrict x,
                              const mli_stage_ctl *restrict ctl, int g_rows, ml_xvec *restrict dx,
                              mli_power_in *restrict rec) {
  mli_eval e; /* never leaves this function: its members can live in registers */
  deriv_forces(m, x, ctl, 1, 0, &e);
  deriv_out(m, x, &e, g_rows, dx);
  mli_power_record(x, &e, rec);
  return e.outside;
}

#endif
