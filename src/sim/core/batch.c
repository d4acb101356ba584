/* batch.c: independent flights of one model advanced together (ml_step_batch).
 *
 * The flights of a group (ML_BATCH_LANES of them) are laid out as a structure of arrays in
 * GCC vector types, one lane per flight, and every product, sum, quotient and square root of
 * the equations of motion is done for the whole group at once, in the order and association
 * of dynamics.c and step.c. These operations are correctly rounded whether a lane or a lone
 * double does them (and -ffp-contract=off keeps them unfused), so each flight gets the bits
 * ml_step gives it alone. The angles of attack and sideslip come from vmath.h's atan2, the
 * single step's, lane by lane. What is a library call or a table lookup stays per flight: the
 * wind fields, the density's pow, the coefficients (mli_coefficients, the function the single
 * step calls), the control laws, and the end of the step (mli_step_finish, the single step's
 * own). A flight that crosses a sharp-edged gust front during the step is
 * stepped again alone by ml_step, which splits the step at the front.
 *
 * tests/sim/test_batch.c checks the bits against ml_step over the scenarios, with and
 * without control laws. A change to the equations in dynamics.c must be made here too: that
 * test fails until it is. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "internal_core.h"
#include "microlift/core/aero.h"
#include "microlift/core/aircraft.h"
#include "microlift/core/atmosphere.h"
#include "microlift/core/control_law.h"
#include "microlift/core/model.h"
#include "microlift/core/state.h"
#include "microlift/core/status.h"
#include "microlift/core/step.h"
#include "microlift/core/wind.h"

enum { W = ML_BATCH_LANES };
typedef double vd __attribute__((vector_size(W * sizeof(double))));
typedef int64_t vm __attribute__((vector_size(W * sizeof(double))));

/* ml_xvec with a lane per flight */
typedef struct bvec {
  vd v[3], om[3], r[3], q[4], G[3][3], work[ML_NWORK];
} bvec;
_Static_assert(sizeof(bvec) == ML_NX * sizeof(vd), "bvec must be ML_NX vectors");
_Static_assert(sizeof(ml_xvec) == ML_NX * sizeof(double), "ml_xvec must be ML_NX doubles");

/* What the stages of one evaluation hand on (mli_eval of dynamics.c, lane-wise). */
typedef struct beval {
  vd L[3][3], w[3], grad[3][3], Lw[3], v_r[3], v_earth[3];
  vd V, rho, qbar, alpha, beta;
  vd coef[ML_NCOEF];
  int outside[W];
  vd F_A[3], Q[3];
  vd F_wind[3], F_hat[3], F_m[3], Mv[3], munk[3], P_artefact;
  int gyro_M;
  vd MTv[3], vdot[3], omdot[3], Jom[3];
} beval;

/* a vector from W doubles (built in registers where the compiler can: writing lanes of a
 * vector in memory one by one and then reading it whole stalls the loads) */
static inline vd load_v(const double a[W]) {
  vd r;
  memcpy(&r, a, sizeof r);
  return r;
}

static inline vd splat(double a) {
  double r[W];
  for (int l = 0; l < W; l++) r[l] = a;
  return load_v(r);
}

/* the elementary functions lane by lane, those of the single step (vmath.h) */
#define VM_D vd
#define VM_I vm
#include "vmath.h"

static inline vd sqrt_v(vd a) {
  double r[W];
  for (int l = 0; l < W; l++) r[l] = sqrt(a[l]);
  return load_v(r);
}

/* mathu.c's helpers, lane-wise, the same operations in the same order */
static inline vd dot_v(const vd a[3], const vd b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline void cross_v(const vd a[3], const vd b[3], vd out[3]) {
  vd x = a[1] * b[2] - a[2] * b[1];
  vd y = a[2] * b[0] - a[0] * b[2];
  vd z = a[0] * b[1] - a[1] * b[0];
  out[0] = x;
  out[1] = y;
  out[2] = z;
}

static inline void mat_vec_v(const vd m[3][3], const vd v[3], vd out[3]) {
  vd r[3];
  for (int i = 0; i < 3; i++) r[i] = dot_v(m[i], v);
  for (int i = 0; i < 3; i++) out[i] = r[i];
}

static inline void mat_t_vec_v(const vd m[3][3], const vd v[3], vd out[3]) {
  vd r[3];
  for (int i = 0; i < 3; i++) r[i] = m[0][i] * v[0] + m[1][i] * v[1] + m[2][i] * v[2];
  for (int i = 0; i < 3; i++) out[i] = r[i];
}

/* sym_vec of dynamics.c: a constant matrix of the model times lane vectors */
static inline void sym_vec_v(const double a[3][3], int diagonal, const vd x[3], vd out[3]) {
  vd r[3];
  if (diagonal) {
    for (int i = 0; i < 3; i++) r[i] = a[i][i] * x[i];
  } else {
    for (int i = 0; i < 3; i++) r[i] = a[i][0] * x[0] + a[i][1] * x[1] + a[i][2] * x[2];
  }
  for (int i = 0; i < 3; i++) out[i] = r[i];
}

static void zero3(vd a[3]) {
  for (int i = 0; i < 3; i++) a[i] = splat(0.0);
}

/* the wind and its gradient at each flight's c.g. (ml_wind_at: +0 without fields) */
static void b_wind(const ml_model *m, const bvec *x, beval *e) {
  if (m->n_wind == 0) {
    zero3(e->w);
    for (int i = 0; i < 3; i++) zero3(e->grad[i]);
    return;
  }
  double w[3][W], g[3][3][W];
  for (int l = 0; l < W; l++) {
    double r[3] = {x->r[0][l], x->r[1][l], x->r[2][l]}, wl[3], gl[3][3];
    ml_wind_at(m, r, wl, gl);
    for (int i = 0; i < 3; i++) {
      w[i][l] = wl[i];
      for (int j = 0; j < 3; j++) g[i][j][l] = gl[i][j];
    }
  }
  for (int i = 0; i < 3; i++) {
    e->w[i] = load_v(w[i]);
    for (int j = 0; j < 3; j++) e->grad[i][j] = load_v(g[i][j]);
  }
}

/* stage_kinematics and stage_air of dynamics.c */
static void b_kinematics(const ml_model *m, const bvec *x, beval *e) {
  const vd a = x->q[0], b = x->q[1], c = x->q[2], d = x->q[3];
  e->L[0][0] = a * a + b * b - c * c - d * d;
  e->L[0][1] = 2 * (b * c + a * d);
  e->L[0][2] = 2 * (b * d - a * c);
  e->L[1][0] = 2 * (b * c - a * d);
  e->L[1][1] = a * a - b * b + c * c - d * d;
  e->L[1][2] = 2 * (c * d + a * b);
  e->L[2][0] = 2 * (b * d + a * c);
  e->L[2][1] = 2 * (c * d - a * b);
  e->L[2][2] = a * a - b * b - c * c + d * d;
  vd qn = a * a + b * b + c * c + d * d;
  const vd inv_qn = 1.0 / qn;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) e->L[i][j] *= inv_qn;
  b_wind(m, x, e);
  mat_vec_v(e->L, e->w, e->Lw);
  for (int i = 0; i < 3; i++) e->v_r[i] = x->v[i] - e->Lw[i];
  mat_t_vec_v(e->L, x->v, e->v_earth);
  e->V = sqrt_v(dot_v(e->v_r, e->v_r));
  const vd *vr = e->v_r;
  e->alpha = mlv_atan2(vr[2], vr[0]);
  e->beta = mlv_atan2(vr[1], sqrt_v(vr[0] * vr[0] + vr[2] * vr[2]));
  double rho[W];
  for (int l = 0; l < W; l++)
    rho[l] = m->rho_fixed > 0.0 ? m->rho_fixed : ml_isa_density(-x->r[2][l]);
  e->rho = load_v(rho);
  e->qbar = 0.5 * e->rho * e->V * e->V;
}

/* stage_aerodynamics: the coefficients flight by flight, the loads lane-wise */
static void b_aerodynamics(const ml_model *m, const bvec *x, const ml_controls ctl[W], beval *e) {
  const ml_aircraft *ac = &m->ac;
  double coef[ML_NCOEF][W];
  for (int l = 0; l < W; l++) {
    double om[3] = {x->om[0][l], x->om[1][l], x->om[2][l]}, cl[ML_NCOEF];
    e->outside[l] = mli_coefficients(ac, om, e->V[l], e->alpha[l], e->beta[l], ctl[l], cl);
    for (int k = 0; k < ML_NCOEF; k++) coef[k][l] = cl[k];
  }
  for (int k = 0; k < ML_NCOEF; k++) e->coef[k] = load_v(coef[k]);
  zero3(e->F_A);
  zero3(e->Q);
  if (m->aero_forces) {
    vd qS = e->qbar * ac->area_m2;
    e->F_A[0] = qS * e->coef[ML_CX];
    e->F_A[1] = qS * e->coef[ML_CY];
    e->F_A[2] = qS * e->coef[ML_CZ];
    e->Q[0] = qS * ac->span_m * e->coef[ML_CL];
    e->Q[1] = qS * ac->chord_m * e->coef[ML_CM];
    e->Q[2] = qS * ac->span_m * e->coef[ML_CN];
  }
}

/* the microlift F_m = |F^_m| unit(F^_m - (F^_m . v^) v^) where it has a direction, else 0 */
static void b_microlift(const ml_model *m, const bvec *x, beval *e) {
  vd Gve[3], LGve[3];
  mat_vec_v(x->G, e->v_earth, Gve);
  mat_vec_v(e->L, Gve, LGve);
  sym_vec_v(m->ac.apparent_mass, m->apparent_mass_diagonal, LGve, e->F_hat);
  vd n_hat = sqrt_v(dot_v(e->F_hat, e->F_hat)), V = e->V;
  vd vh[3] = {e->v_r[0] / V, e->v_r[1] / V, e->v_r[2] / V};
  vd along = dot_v(e->F_hat, vh), perp[3];
  for (int i = 0; i < 3; i++) perp[i] = e->F_hat[i] - along * vh[i];
  vd np = sqrt_v(dot_v(perp, perp));
  vm has = (vm)(V > 0.0) & (vm)(n_hat > 0.0) & (vm)(np > 1e-14 * n_hat);
  for (int i = 0; i < 3; i++) e->F_m[i] = mlv_select(has, n_hat * perp[i] / np, splat(0.0));
}

/* stage_apparent_mass */
static void b_apparent_mass(const ml_model *m, const bvec *x, beval *e) {
  zero3(e->F_wind);
  e->gyro_M = 0;
  zero3(e->F_hat);
  zero3(e->F_m);
  zero3(e->Mv);
  zero3(e->munk);
  e->P_artefact = splat(0.0);
  if (!m->has_apparent_mass) return;
  const double(*M)[3] = m->ac.apparent_mass;
  const int mdiag = m->apparent_mass_diagonal;
  const ml_apparent_mass_model amm = m->ac.apparent_mass_model;
  vd om_Lw[3], M_om_Lw[3];
  cross_v(x->om, e->Lw, om_Lw);
  sym_vec_v(M, mdiag, om_Lw, M_om_Lw);
  sym_vec_v(M, mdiag, x->v, e->Mv);
  if (amm == ML_AMM_TRANSLATIONAL) {
    for (int i = 0; i < 3; i++) e->F_wind[i] = -M_om_Lw[i];
  } else {
    vd MLw[3], om_MLw[3];
    sym_vec_v(M, mdiag, e->Lw, MLw);
    cross_v(x->om, MLw, om_MLw);
    for (int i = 0; i < 3; i++) e->F_wind[i] = om_MLw[i] - M_om_Lw[i];
    e->gyro_M = 1;
    vd Mvr[3], om_Mvr[3];
    sym_vec_v(M, mdiag, e->v_r, Mvr);
    cross_v(x->om, Mvr, om_Mvr);
    if (amm == ML_AMM_PAPER) {
      e->P_artefact = -dot_v(e->v_r, om_Mvr);
    } else {
      cross_v(e->v_r, Mvr, e->munk);
      for (int i = 0; i < 3; i++) e->munk[i] = -e->munk[i];
    }
  }
  b_microlift(m, x, e);
}

/* stage_accelerations */
static void b_accelerations(const ml_model *m, const bvec *x, beval *e) {
  const ml_aircraft *ac = &m->ac;
  const double mass = ac->mass_kg;
  vd gyro[3], om_gyro[3], rhs[3];
  for (int i = 0; i < 3; i++) {
    e->MTv[i] = mass * x->v[i] + e->Mv[i];
    gyro[i] = e->gyro_M ? e->MTv[i] : mass * x->v[i];
  }
  cross_v(x->om, gyro, om_gyro);
  for (int i = 0; i < 3; i++) {
    vd F0 = m->has_apparent_mass ? e->F_A[i] + e->F_wind[i] : e->F_A[i];
    rhs[i] = F0 + e->F_m[i] + mass * ML_G0 * e->L[i][2] - om_gyro[i];
  }
  sym_vec_v(m->mass_total_inv, m->apparent_mass_diagonal, rhs, e->vdot);
  vd om_Jom[3], mrhs[3];
  sym_vec_v(ac->inertia, m->inertia_diagonal, x->om, e->Jom);
  cross_v(x->om, e->Jom, om_Jom);
  for (int i = 0; i < 3; i++) mrhs[i] = e->Q[i] + e->munk[i] - om_Jom[i];
  sym_vec_v(m->inertia_inv, m->inertia_diagonal, mrhs, e->omdot);
}

/* stage_powers, into dx->work */
static void b_powers(const ml_model *m, const bvec *x, const beval *e, bvec *dx) {
  vd *P = dx->work;
  P[ML_WORK_AERO] = dot_v(e->F_A, x->v);
  P[ML_WORK_MICROLIFT] = dot_v(e->F_m, x->v);
  vd P_app = splat(0.0);
  if (m->has_apparent_mass) {
    vd Mvdot[3], om_Mv[3], f[3];
    zero3(om_Mv);
    sym_vec_v(m->ac.apparent_mass, m->apparent_mass_diagonal, e->vdot, Mvdot);
    if (e->gyro_M) cross_v(x->om, e->Mv, om_Mv);
    for (int i = 0; i < 3; i++) f[i] = e->F_wind[i] - Mvdot[i] - om_Mv[i];
    P_app = dot_v(x->v, f);
  }
  P[ML_WORK_APPARENT] = P_app;
  vd Qt[3] = {e->Q[0] + e->munk[0], e->Q[1] + e->munk[1], e->Q[2] + e->munk[2]};
  P[ML_WORK_MOMENT] = dot_v(x->om, Qt);
  P[ML_WORK_ARTEFACT] = e->P_artefact;
  P[ML_WORK_AIR] = dot_v(e->F_A, e->Lw);
  vd dE = P[ML_WORK_AERO] + P[ML_WORK_MICROLIFT] + P_app + P[ML_WORK_MOMENT];
  double out[W];
  for (int l = 0; l < W; l++) out[l] = e->outside[l] ? dE[l] : 0.0;
  P[ML_WORK_OUTSIDE] = load_v(out);
}

/* mli_deriv (winds on, no readouts) for a group; outside[l] |= lane l left the data */
static void b_deriv(const ml_model *m, const bvec *x, const ml_controls ctl_in[W], bvec *dx,
                    int outside[W]) {
  ml_controls ctl[W];
  for (int l = 0; l < W; l++) ctl[l] = ml_controls_clip(&m->ac, ctl_in[l]);
  beval e;
  b_kinematics(m, x, &e);
  b_aerodynamics(m, x, ctl, &e);
  b_apparent_mass(m, x, &e);
  b_accelerations(m, x, &e);
  b_powers(m, x, &e, dx);
  const vd *q = x->q, *om = x->om;
  for (int i = 0; i < 3; i++) {
    dx->v[i] = e.vdot[i];
    dx->om[i] = e.omdot[i];
    dx->r[i] = e.v_earth[i];
  }
  dx->q[0] = 0.5 * (-q[1] * om[0] - q[2] * om[1] - q[3] * om[2]);
  dx->q[1] = 0.5 * (q[0] * om[0] + q[2] * om[2] - q[3] * om[1]);
  dx->q[2] = 0.5 * (q[0] * om[1] + q[3] * om[0] - q[1] * om[2]);
  dx->q[3] = 0.5 * (q[0] * om[2] + q[1] * om[1] - q[2] * om[0]);
  vd rate = m->chi * e.V / m->ac.chord_m;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) dx->G[i][j] = rate * (e.grad[i][j] - x->G[i][j]);
  for (int l = 0; l < W; l++) outside[l] |= e.outside[l];
}

static void axpy_v(bvec *out, const bvec *x, double a, const bvec *y) {
  const vd *xv = (const vd *)x, *yv = (const vd *)y;
  vd *o = (vd *)out;
  for (int i = 0; i < ML_NX; i++) o[i] = xv[i] + a * yv[i];
}

/* The controls of the step's four stages (rk4 of step.c: the midpoints share one). */
typedef struct stage_controls {
  ml_controls c1[W], mid[W], c4[W];
} stage_controls;

/* rk4 of step.c over a whole step h for a group */
static void b_rk4(const ml_model *m, const bvec *x, double h, const stage_controls *sc, bvec *out,
                  int outside[W]) {
  bvec y, k1, k2, k3, k4;
  b_deriv(m, x, sc->c1, &k1, outside);
  axpy_v(&y, x, 0.5 * h, &k1);
  b_deriv(m, &y, sc->mid, &k2, outside);
  axpy_v(&y, x, 0.5 * h, &k2);
  b_deriv(m, &y, sc->mid, &k3, outside);
  axpy_v(&y, x, h, &k3);
  b_deriv(m, &y, sc->c4, &k4, outside);
  const vd *y0 = (const vd *)x, *a = (const vd *)&k1, *b = (const vd *)&k2, *c = (const vd *)&k3,
           *d = (const vd *)&k4;
  vd *o = (vd *)out;
  for (int i = 0; i < ML_NX; i++)
    o[i] = y0[i] + (h / 6.0) * (a[i] + 2.0 * b[i] + 2.0 * c[i] + d[i]);
}

/* Does the straight step from a to b cross a sharp-gust front (first_crossing of step.c)? */
static int crosses_front(const ml_model *m, const ml_xvec *a, const ml_xvec *b) {
  for (int k = 0; k < m->n_wind; k++) {
    const ml_wind_field *f = &m->wind[k];
    if (f->kind != ML_WIND_SHARP) continue;
    double da = a->r[f->axis] - f->start_m, db = b->r[f->axis] - f->start_m;
    if ((da < 0.0) != (db < 0.0)) return 1;
  }
  return 0;
}

/* One group of n <= W flights (the lanes past n fly copies of the first). */
static void step_group(const ml_model *m, int n, ml_state *const s[],
                       const ml_control_source *const src[], ml_step_result res[]) {
  const double h = m->step_s;
  bvec x, x1;
  stage_controls sc;
  for (int l = 0; l < W; l++) {
    int i = l < n ? l : 0;
    const ml_state *si = s[i];
    const ml_control_source *ci = src ? src[i] : NULL;
    const double *xs = (const double *)&si->x;
    for (int k = 0; k < ML_NX; k++) ((vd *)&x)[k][l] = xs[k];
    sc.c1[l] = mli_controls_at(si, ci, si->t);
    sc.mid[l] = mli_controls_at(si, ci, si->t + 0.5 * h);
    sc.c4[l] = mli_controls_left(si, ci, ml_time_at(m, si->steps + 1));
  }
  int outside[W] = {0};
  b_rk4(m, &x, h, &sc, &x1, outside);
  for (int l = 0; l < n; l++) {
    ml_xvec a, b;
    for (int k = 0; k < ML_NX; k++) {
      ((double *)&a)[k] = ((const vd *)&x)[k][l];
      ((double *)&b)[k] = ((const vd *)&x1)[k][l];
    }
    const ml_control_source *cl = src ? src[l] : NULL;
    if (crosses_front(m, &a, &b))
      res[l] = ml_step(m, s[l], cl); /* alone: ml_step splits the step at the front */
    else
      res[l] = mli_step_finish(m, s[l], cl, &b, outside[l], &sc.c4[l]);
  }
}

void ml_step_batch(const ml_model *m, int n, ml_state *const s[],
                   const ml_control_source *const src[], ml_step_result res[]) {
  for (int i = 0; i < n; i += W)
    step_group(m, n - i < W ? n - i : W, s + i, src ? src + i : NULL, res + i);
}
