/* tangent.c: tangent-linear flights, the optimizer's exact gradients (docs/model.md section 9).
 *
 * A tangent flight is the flight ml_step flies (the primal stages are dynamics.c's own, so
 * the bits are the same) together with the derivatives of its state with respect to MLT_W
 * directions in the law's node values, one direction per lane of a GCC vector: RK4's stages
 * differentiated as they are computed (forward mode, by hand), through the spline law and its
 * clipping, the kinematics, the wind fields' gradients and second derivatives, the air
 * density, the table spline, the control increments, the rotary damping (the constants, or
 * the geometry's spline in alpha and its fade beyond the data), the apparent-mass terms of
 * each model, the microlift, the envelope beyond the data and its blend, the quaternion's
 * renormalization, and the steps a sharp gust's front splits: the derivative of ml_step's
 * discrete algorithm, forward through its secant iterations on the sub-step's length (rk4
 * of a moving length from a moving time, each branch as the values took it) and the jump of
 * the reduced gradient at the front.
 * tests/optimize/test_tangent.c checks the tangents against central differences.
 *
 * The lanes' arithmetic is most of a tangent flight's time, and a vector of 16 doubles fits
 * two AVX-512 registers, four AVX2 ones, but eight SSE2 ones: on x86-64 the file is compiled
 * again for AVX-512 (tangent_avx512.c defines MLT_WIDE) and for AVX2 (tangent_avx2.c,
 * MLT_AVX2), and mlt_step and mlt_flight_angles take the widest copy the processor runs. The
 * operations are the same, each in its order (no contraction into FMA, -ffp-contract=off), so all
 * copies give the same bits. */
#include <gsl/gsl_spline.h>
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "gradient_flush.h"
#include "internal_core.h"
#include "microlift/core/aero.h"
#include "microlift/core/aircraft.h"
#include "microlift/core/mathu.h"
#include "microlift/core/model.h"
#include "microlift/core/spline_law.h"
#include "microlift/core/state.h"
#include "microlift/core/step.h"
#include "microlift/core/wind.h"
#include "spline_eval.h"

/* this copy's names of the entry points: _wide (AVX-512), _avx2 or _base */
#ifdef MLT_WIDE
#define MLT_FN(name) name##_wide
#elif defined(MLT_AVX2)
#define MLT_FN(name) name##_avx2
#else
#define MLT_FN(name) name##_base
#endif
void mlt_flight_angles_wide(const ml_model *m, const ml_state *s, const mlt_x *ds, mli_angles *a,
                            mlt_angles *da);
void mlt_flight_angles_avx2(const ml_model *m, const ml_state *s, const mlt_x *ds, mli_angles *a,
                            mlt_angles *da);
void mlt_flight_angles_base(const ml_model *m, const ml_state *s, const mlt_x *ds, mli_angles *a,
                            mlt_angles *da);

typedef mlt_v tv3[3];

/* ------------------------------------------------------------------ the law */

#if !defined(MLT_WIDE) && !defined(MLT_AVX2) /* compiled once */
int mlt_dirs_basis(mlt_dirs *D, const ml_spline_law *law) {
  /* node k's basis spline (1 at t_k, 0 at the other nodes): its second derivatives at the
   * nodes from GSL itself, so the weights are those of the law GSL evaluates */
  int n = law->n;
  D->n = n;
  memcpy(D->t, law->t, sizeof D->t);
  gsl_spline *sp = gsl_spline_alloc(gsl_interp_cspline, (size_t)n);
  if (!sp) return -1;
  double y[ML_LAW_MAX_NODES];
  for (int k = 0; k < n; k++) {
    for (int i = 0; i < n; i++) y[i] = i == k;
    gsl_spline_init(sp, law->t, y, (size_t)n);
    for (int i = 0; i < n; i++)
      D->c[i][k] = i == 0 || i == n - 1 ? 0.0 : 0.5 * gsl_spline_eval_deriv2(sp, law->t[i], NULL);
  }
  gsl_spline_free(sp);
  for (int i = 0; i + 1 < n; i++) /* GSL's cspline coefficients of node k's basis on i */
    for (int k = 0; k < n; k++) {
      const double h = D->t[i + 1] - D->t[i], ci = D->c[i][k], ci1 = D->c[i + 1][k];
      const double dy = (k == i + 1) - (k == i);
      D->b[i][k] = dy / h - h * (ci1 + 2.0 * ci) / 3.0;
      D->dd[i][k] = (ci1 - ci) / (3.0 * h);
    }
  return 0;
}
#endif

/* The tangents du of the controls u the law gave at t: its value is sum_k b_k(t) node_k
 * (GSL's y_i + d (b + d (c + d dd)) written per node), held beyond the ends; a clipped
 * control does not move. dt (or NULL): the tangent of t. */
static void controls_tangent(const ml_model *m, const mlt_dirs *D, const ml_spline_law *law,
                             double t, const mlt_v *dt, ml_controls u, mlt_v du[3]) {
  const int n = D->n;
  double tc = t > D->t[0] ? (t < D->t[n - 1] ? t : D->t[n - 1]) : D->t[0];
  int i = 0;
  while (i < n - 2 && tc >= D->t[i + 1]) i++;
  const double d = tc - D->t[i];
  const double uc[3] = {u.de, u.da, u.dr};
  const double lim[3] = {fmin(law->limit[0], m->ac.de_max_deg),
                         fmin(law->limit[1], m->ac.da_max_deg),
                         fmin(law->limit[2], m->ac.dr_max_deg)};
  for (int c = 0; c < 3; c++) du[c] = (mlt_v){0};
  for (int j = 0; j < MLT_W; j++) {
    int c = D->ctl[j], k = D->node[j];
    if (c < 0 || fabs(uc[c]) >= lim[c]) continue;
    du[c][j] = D->scale[j] * ((k == i) + d * (D->b[i][k] + d * (D->c[i][k] + d * D->dd[i][k])));
  }
  /* a stage time that moves (dt, where a sharp gust's front splits the step) moves the
   * controls by the law's slope there */
  if (!dt || !(t > D->t[0] && t < D->t[n - 1])) return;
  for (int c = 0; c < 3; c++) {
    if (law->zero[c] || fabs(uc[c]) >= lim[c]) continue;
    double rate = gsl_spline_eval_deriv(law->spline[c], t, NULL);
    for (int l = 0; l < MLT_W; l++) du[c][l] += rate * (*dt)[l];
  }
}

/* ------------------------------------------------------------------ small algebra */

/* a v, lane by lane: GCC broadcasts a in a register for each use, where a * v with a splat
 * that several uses share (or that a loop hoists) is written to memory lane by lane and read
 * back as two vectors, a stall each time (tangent_avx512.c's options say more) */
static inline mlt_v tscale(double a, mlt_v v) {
  mlt_v r;
  for (int l = 0; l < MLT_W; l++) r[l] = a * v[l];
  return r;
}

/* v / a, lane by lane (tscale says why) */
static inline mlt_v tdivs(mlt_v v, double a) {
  mlt_v r;
  for (int l = 0; l < MLT_W; l++) r[l] = v[l] / a;
  return r;
}

static inline mlt_v tdot(const double a[3], const mlt_v b[3]) {
  return tscale(a[0], b[0]) + tscale(a[1], b[1]) + tscale(a[2], b[2]);
}

/* d(a x b) = da x b + a x db */
static void tcross(const double a[3], const mlt_v da[3], const double b[3], const mlt_v db[3],
                   mlt_v out[3]) {
  out[0] = da[1] * b[2] - da[2] * b[1] + a[1] * db[2] - a[2] * db[1];
  out[1] = da[2] * b[0] - da[0] * b[2] + a[2] * db[0] - a[0] * db[2];
  out[2] = da[0] * b[1] - da[1] * b[0] + a[0] * db[1] - a[1] * db[0];
}

/* A x for a constant A, skipping its zero entries (the diagonal mass and inertia matrices,
 * the apparent mass of M33 alone, the wind gradient's few entries): the tangents' products
 * are the same but for the sign of zeros. */
static void tmat_vec(const double a[3][3], const mlt_v x[3], mlt_v out[3]) {
  for (int i = 0; i < 3; i++) {
    out[i] = (mlt_v){0};
    for (int j = 0; j < 3; j++)
      if (a[i][j] != 0.0) out[i] += a[i][j] * x[j];
  }
}

/* d(A x) with A and x both moving: dA x + A dx (trans: A^T) */
static void tmat_vec2(const double a[3][3], const mlt_v da[3][3], const double x[3],
                      const mlt_v dx[3], int trans, mlt_v out[3]) {
  for (int i = 0; i < 3; i++) {
    out[i] = (mlt_v){0};
    for (int j = 0; j < 3; j++)
      out[i] += trans ? da[j][i] * x[j] + a[j][i] * dx[j] : da[i][j] * x[j] + a[i][j] * dx[j];
  }
}

/* ------------------------------------------------------------------ the wind */

/* Second derivatives H[i][j][l] = d grad[i][j] / d r_l of field f at r (ml_wind_field_add's
 * fields; the sharp gust's step is not here). */
static void field_hessian(const ml_wind_field *f, const double r[3], double H[3][3][3]) {
  switch (f->kind) {
  case ML_WIND_GRADIENT: {
    double gh = hypot(f->grad[2][0], f->grad[2][1]);
    if (!(f->extent_m > 0.0 && gh > 0.0)) break; /* linear: no curvature */
    double lin[3] = {0, 0, 0}, n[3] = {-f->grad[2][0] / gh, -f->grad[2][1] / gh, 0.0};
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) lin[i] += f->grad[i][j] * (r[j] - f->point[j]);
    double s = n[0] * (r[0] - f->point[0]) + n[1] * (r[1] - f->point[1]);
    double W2 = f->extent_m * f->extent_m, win = exp(-0.5 * s * s / W2), dwin = -s / W2 * win;
    double d2win = -win / W2 - s / W2 * dwin;
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++)
        for (int l = 0; l < 3; l++)
          H[i][j][l] += f->grad[i][j] * dwin * n[l] + f->grad[i][l] * dwin * n[j] +
                        lin[i] * d2win * n[j] * n[l];
    break;
  }
  case ML_WIND_SIN2: {
    double s = r[f->axis] - f->start_m, H_ = f->width_m;
    if (s >= 0.0 && s <= H_) {
      double k = M_PI / H_;
      H[2][f->axis][f->axis] -= f->amplitude_mps * k * k * 2.0 * cos(2.0 * k * s);
    }
    break;
  }
  case ML_WIND_THERMAL: {
    double d[2] = {r[0] - f->center_m[0], r[1] - f->center_m[1]};
    double R2 = f->radius_m * f->radius_m, d2 = d[0] * d[0] + d[1] * d[1];
    if (d2 > 36.0 * R2) break;
    double U = f->core_mps * exp(-d2 / R2);
    for (int j = 0; j < 2; j++)
      for (int l = 0; l < 2; l++)
        H[2][j][l] += -U * 2.0 * d[l] / R2 * 2.0 * d[j] / R2 + (j == l ? U * 2.0 / R2 : 0.0);
    break;
  }
  case ML_WIND_RANDOM:
    for (int k = 0; k < f->n_modes; k++) {
      double arg = f->mode_k[k][0] * r[0] + f->mode_k[k][1] * r[1] + f->mode_phase[k];
      double a = f->mode_amp[k] * cos(arg);
      for (int j = 0; j < 2; j++)
        for (int l = 0; l < 2; l++) H[2][j][l] += a * f->mode_k[k][j] * f->mode_k[k][l];
    }
    break;
  default: /* calm, uniform: no gradient; sharp: not supported */
    break;
  }
}

/* The vectors of mlt_x a step's tangent carries, their indices as mlt_v in order: the 13 before
 * G, and the entries of G that can move in the step.
 *   - Without apparent mass G moves nothing: the microlift and the other terms that read it
 *     have M as a factor, and G is no output of a tangent flight (the optimizer's values are
 *     the path's angles and the final state's position, speed and attitude). Its tangent is
 *     not carried: ds->G stays as the caller set it (zero, the tangent at the start).
 *   - With it, an entry whose value and tangent are +0 at the step's start and that no wind
 *     field's gradient has (a band or a front across axis a has G_3a alone, a thermal G_31 and
 *     G_32) stays +0 through the step, value and tangent: G_ij' = (chi V / c)(grad_ij - G_ij),
 *     its tangent the same of the Hessian's zero row and of itself. Most of G's nine are such
 *     (a paper case moves one).
 * The others are what RK4 would give them: +0 (the same bits). */
enum {
  MLT_NV = (int)(sizeof(mlt_x) / sizeof(mlt_v)),       /* 22 */
  MLT_NV_G = (int)(offsetof(mlt_x, G) / sizeof(mlt_v)) /* 13, the first of G */
};
typedef struct mlt_carry {
  int n, v[MLT_NV];
} mlt_carry;

static inline int carries_G(const ml_model *m) { return m->has_apparent_mass; }

static int nonzero_bits(const void *p, size_t size) {
  const unsigned char *b = p;
  unsigned char any = 0;
  for (size_t i = 0; i < size; i++) any |= b[i];
  return any != 0;
}

static void carry_set(const ml_model *m, const ml_xvec *x, const mlt_x *ds, mlt_carry *cs) {
  cs->n = 0;
  for (int v = 0; v < MLT_NV_G; v++) cs->v[cs->n++] = v;
  if (!carries_G(m)) return;
  int on[9] = {0};
  for (int k = 0; k < m->n_wind; k++) {
    const ml_wind_field *f = &m->wind[k];
    switch (f->kind) {
    case ML_WIND_CALM:
    case ML_WIND_UNIFORM:
      break;
    case ML_WIND_SIN2:
    case ML_WIND_SHARP:
      on[6 + f->axis] = 1;
      break;
    case ML_WIND_THERMAL:
      on[6] = on[7] = 1;
      break;
    default: /* a gradient field (its window's slopes too), random modes: any entry */
      for (int e = 0; e < 9; e++) on[e] = 1;
    }
  }
  for (int e = 0; e < 9; e++) {
    const int i = e / 3, j = e % 3;
    if (on[e] || nonzero_bits(&x->G[i][j], sizeof x->G[i][j]) ||
        nonzero_bits(&ds->G[i][j], sizeof ds->G[i][j]))
      cs->v[cs->n++] = MLT_NV_G + e;
  }
}

/* dw = grad dr (grad is the exact gradient of w), dgrad = H dr (dgrad NULL: not wanted). */
static void wind_tangent(const ml_model *m, const double r[3], const double grad[3][3],
                         const mlt_v dr[3], mlt_v dw[3], mlt_v dgrad[3][3]) {
  tmat_vec(grad, dr, dw);
  if (!dgrad) return;
  double H[3][3][3] = {{{0}}};
  for (int k = 0; k < m->n_wind; k++) field_hessian(&m->wind[k], r, H);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      dgrad[i][j] = (mlt_v){0};
      for (int l = 0; l < 3; l++)
        if (H[i][j][l] != 0.0) dgrad[i][j] += H[i][j][l] * dr[l];
    }
}

/* d rho / dh of the ISA (atmosphere.c): rho ~ T^(g / (lapse R) - 1) below the tropopause,
 * exp(-g h / (R T)) above it. */
static double isa_drho_dh(double h, double rho) {
  const double T0 = 288.15, lapse = 0.0065, R = 287.05287, h_top = 11000.0;
  if (!(h > h_top)) return -rho * (ML_G0 / (lapse * R) - 1.0) * lapse / (T0 - lapse * h);
  return -rho * ML_G0 / (R * (T0 - lapse * h_top));
}

/* ------------------------------------------------------------------ the derivative */

/* The tangents of what the stages of mli_eval found. */
typedef struct mlt_eval {
  mlt_v L[3][3], w[3], grad[3][3], Lw[3], v_r[3], v_earth[3];
  mlt_v V, h, alpha, beta, rho, qbar;
  mlt_v coef[ML_NCOEF], F_A[3], Q[3];
  mlt_v F_wind[3], F_m[3], Mv[3], munk[3];
  mlt_v vdot[3], omdot[3];
} mlt_eval;

/* The partial derivatives P[3 i + j][k] = dR_ij / dq_k of mlu_quat_to_dcm's R(q). */
static void dcm_partials(const double q[4], double P[9][4]) {
  const double a = q[0], b = q[1], c = q[2], d = q[3];
  static const int k_sign[9][4] = {{1, 1, -1, -1}, {0, 0, 0, 0},   {0, 0, 0, 0},
                                   {0, 0, 0, 0},   {1, -1, 1, -1}, {0, 0, 0, 0},
                                   {0, 0, 0, 0},   {0, 0, 0, 0},   {1, -1, -1, 1}};
  /* dR_ij/dq_k: the diagonal 2 sign q_k; the rest from 2 (b c + a d) and its kin */
  const double off[9][4] = {{0},
                            {2 * d, 2 * c, 2 * b, 2 * a},
                            {-2 * c, 2 * d, -2 * a, 2 * b},
                            {-2 * d, 2 * c, 2 * b, -2 * a},
                            {0},
                            {2 * b, 2 * a, 2 * d, 2 * c},
                            {2 * c, 2 * d, 2 * a, 2 * b},
                            {-2 * b, -2 * a, 2 * d, 2 * c},
                            {0}};
  for (int ij = 0; ij < 9; ij++)
    for (int k = 0; k < 4; k++) P[ij][k] = ij % 4 == 0 ? 2.0 * k_sign[ij][k] * q[k] : off[ij][k];
}

/* (t->grad, the wind gradient's tangent, only where want_grad: G's tangent reads it, the
 * flight angles do not) */
static void tan_kinematics(const ml_model *m, const ml_xvec *x, const mli_eval *e, const mlt_x *dx,
                           int want_grad, mlt_eval *t) {
  /* L = R(q) / |q|^2 (mlu_quat_to_dcm's R): dL_ij = sum_k (dR_ij/dq_k - L_ij 2 q_k) dq_k / |q|^2,
   * the coefficients in scalars first */
  const double *q = x->quat;
  double P[9][4];
  dcm_partials(q, P);
  const double qn = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  for (int ij = 0; ij < 9; ij++) {
    int i = ij / 3, j = ij % 3;
    mlt_v sum = (mlt_v){0};
    for (int k = 0; k < 4; k++) sum += ((P[ij][k] - e->L[i][j] * 2.0 * q[k]) / qn) * dx->quat[k];
    t->L[i][j] = sum;
  }
  wind_tangent(m, x->r, e->grad, dx->r, t->w, want_grad ? t->grad : NULL);
  tmat_vec2(e->L, t->L, e->w, t->w, 0, t->Lw);
  for (int i = 0; i < 3; i++) t->v_r[i] = dx->v[i] - t->Lw[i];
  tmat_vec2(e->L, t->L, x->v, dx->v, 1, t->v_earth);
  const double V = e->V, *vr = e->v_r;
  t->V = V > 0.0 ? tdot(vr, t->v_r) / V : (mlt_v){0};
  t->h = -dx->r[2];
  t->alpha = (vr[0] * t->v_r[2] - vr[2] * t->v_r[0]) / (vr[0] * vr[0] + vr[2] * vr[2]);
  t->beta = (mlt_v){0};
  if (V > 0.0) {
    double s = vr[1] / V;
    if (fabs(s) < 1.0) t->beta = (t->v_r[1] - s * t->V) / (V * sqrt(1.0 - s * s));
  }
}

static void tan_air(const ml_model *m, const mli_eval *e, mlt_eval *t) {
  t->rho = m->rho_fixed > 0.0 ? (mlt_v){0} : isa_drho_dh(e->h, e->rho) * t->h;
  t->qbar = 0.5 * e->V * e->V * t->rho + e->rho * e->V * t->V;
}

/* The data's coefficients at (alpha, beta) (rad) moving by (dal, dbe): the table spline and
 * the control increments (aero.c's Eq. 30); their values in c. */
static void tan_data(const ml_aircraft *ac, double alpha, double beta, const mlt_v dal,
                     const mlt_v dbe, ml_controls ctl, const mlt_v du[3], double c[ML_NCOEF],
                     mlt_v dc[ML_NCOEF]) {
  double ca[ML_NCOEF], cb[ML_NCOEF];
  ml_aero_eval_deriv(&ac->aero, alpha * (180.0 / M_PI), beta * (180.0 / M_PI), c, ca, cb);
  for (int k = 0; k < ML_NCOEF; k++)
    dc[k] = ca[k] * (180.0 / M_PI) * dal + cb[k] * (180.0 / M_PI) * dbe;
  const ml_control_derivs *K = &ac->control;
  const double de = ctl.de, da = ctl.da, dr = ctl.dr;
  const mlt_v dde = du[0], dda = du[1], ddr = du[2];
  dc[ML_CX] += 2.0 * (K->Cx_de2 * de * dde + K->Cx_dr2 * dr * ddr + K->Cx_da2 * da * dda);
  dc[ML_CY] += K->Cy_dr * ddr;
  dc[ML_CZ] += K->Cz_de * dde + 2.0 * (K->Cz_dr2 * dr * ddr + K->Cz_da2 * da * dda);
  dc[ML_CL] += K->Cl_da * dda + K->Cl_dr * ddr;
  dc[ML_CM] += K->Cm_de * dde + 2.0 * (K->Cm_da2 * da * dda + K->Cm_dr2 * dr * ddr);
  dc[ML_CN] += K->Cn_da * dda + K->Cn_dr * ddr;
  c[ML_CX] += K->Cx_de2 * de * de + K->Cx_dr2 * dr * dr + K->Cx_da2 * da * da;
  c[ML_CY] += K->Cy_dr * dr;
  c[ML_CZ] += K->Cz_de * de + K->Cz_dr2 * dr * dr + K->Cz_da2 * da * da;
  c[ML_CL] += K->Cl_da * da + K->Cl_dr * dr;
  c[ML_CM] += K->Cm_de * de + K->Cm_da2 * da * da + K->Cm_dr2 * dr * dr;
  c[ML_CN] += K->Cn_da * da + K->Cn_dr * dr;
}

/* aero.c's wind axes v^, y_w, l^ of (alpha, beta) and their tangents */
static void tan_wind_axes(double al, double be, const mlt_v dal, const mlt_v dbe, double v[3],
                          double y[3], double l[3], mlt_v dv[3], mlt_v dy[3], mlt_v dl[3]) {
  double ca = cos(al), sa = sin(al), cb = cos(be), sb = sin(be);
  v[0] = ca * cb, v[1] = sb, v[2] = sa * cb;
  y[0] = -ca * sb, y[1] = cb, y[2] = -sa * sb;
  l[0] = sa, l[1] = 0.0, l[2] = -ca;
  dv[0] = -sa * cb * dal - ca * sb * dbe, dv[1] = cb * dbe, dv[2] = ca * cb * dal - sa * sb * dbe;
  dy[0] = sa * sb * dal - ca * cb * dbe, dy[1] = -sb * dbe, dy[2] = -ca * sb * dal - sa * cb * dbe;
  dl[0] = ca * dal, dl[1] = (mlt_v){0}, dl[2] = sa * dal;
}

/* The tangent of aero.c's envelope_extension (beyond the data): the data at the clamped
 * point rebuilt in the actual wind axes, blended into the plate by a smoothstep. */
static void tan_envelope(const ml_aircraft *ac, double alpha, double beta, const mlt_v dal,
                         const mlt_v dbe, ml_controls ctl, const mlt_v du[3], mlt_v dcoef[6]) {
  const ml_envelope *en = &ac->envelope;
  const double a_lim = ml_aero_alpha_max(&ac->aero) * (M_PI / 180.0),
               b_lim = ml_aero_beta_max(&ac->aero) * (M_PI / 180.0);
  const mlt_v z = {0};
  double ac_ = fmax(-a_lim, fmin(a_lim, alpha)), bc = fmax(-b_lim, fmin(b_lim, beta));
  mlt_v dac = fabs(alpha) < a_lim ? dal : z, dbc = fabs(beta) < b_lim ? dbe : z;
  double cc[ML_NCOEF];
  mlt_v dcc[ML_NCOEF];
  tan_data(ac, ac_, bc, dac, dbc, ctl, du, cc, dcc);
  double ea = fabs(alpha) - a_lim, eb = fabs(beta) - b_lim;
  double dist = fmax(ea, eb) * (180.0 / M_PI);
  mlt_v ddist = (180.0 / M_PI) * (ea >= eb ? (alpha < 0 ? -dal : dal) : (beta < 0 ? -dbe : dbe));
  double u = en->blend_deg > 0.0 ? fmin(1.0, fmax(0.0, dist / en->blend_deg)) : 1.0;
  mlt_v du_ = en->blend_deg > 0.0 && u > 0.0 && u < 1.0 ? ddist / en->blend_deg : z;
  double s = u * u * (3.0 - 2.0 * u);
  mlt_v ds = 6.0 * u * (1.0 - u) * du_;
  double vc[3], yc[3], lc[3], vh[3], yw[3], lw[3];
  mlt_v dvc[3], dyc[3], dlc[3], dvh[3], dyw[3], dlw[3];
  tan_wind_axes(ac_, bc, dac, dbc, vc, yc, lc, dvc, dyc, dlc);
  tan_wind_axes(alpha, beta, dal, dbe, vh, yw, lw, dvh, dyw, dlw);
  const double F[3] = {cc[ML_CX], cc[ML_CY], cc[ML_CZ]};
  const mlt_v dF[3] = {dcc[ML_CX], dcc[ML_CY], dcc[ML_CZ]};
  double D = -mlu_dot(F, vc), Y = mlu_dot(F, yc), Lf = mlu_dot(F, lc);
  mlt_v dD = -(tdot(vc, dF) + tdot(F, dvc)), dY = tdot(yc, dF) + tdot(F, dyc),
        dLf = tdot(lc, dF) + tdot(F, dlc);
  if (!(D >= s * en->CD0)) {
    D = s * en->CD0;
    dD = en->CD0 * ds;
  }
  double ext[3], plate[3];
  mlt_v dext[3], dplate[3];
  for (int i = 0; i < 3; i++) {
    ext[i] = -D * vh[i] + Y * yw[i] + Lf * lw[i];
    dext[i] = -vh[i] * dD - D * dvh[i] + yw[i] * dY + Y * dyw[i] + lw[i] * dLf + Lf * dlw[i];
    plate[i] = -en->CD0 * vh[i];
    dplate[i] = tscale(-en->CD0, dvh[i]);
  }
  const double vy = vh[1], vz = vh[2];
  plate[1] -= en->CY90 * vy * fabs(vy);
  plate[2] -= en->CN90 * vz * fabs(vz);
  dplate[1] -= en->CY90 * 2.0 * fabs(vy) * dvh[1];
  dplate[2] -= en->CN90 * 2.0 * fabs(vz) * dvh[2];
  for (int i = 0; i < 3; i++)
    dcoef[i] = tscale(plate[i] - ext[i], ds) + tscale(1.0 - s, dext[i]) + tscale(s, dplate[i]);
  dcoef[ML_CL] = -cc[ML_CL] * ds + (1.0 - s) * dcc[ML_CL];
  dcoef[ML_CM] = (-en->Cm90 * vz - cc[ML_CM]) * ds + (1.0 - s) * dcc[ML_CM] - s * en->Cm90 * dvh[2];
  dcoef[ML_CN] = (en->Cn90 * vy - cc[ML_CN]) * ds + (1.0 - s) * dcc[ML_CN] + s * en->Cn90 * dvh[1];
}

/* The geometry's rotary derivatives d at alpha (rad) and their derivatives dd in alpha (per
 * rad), as stages.h's add_rotary_damping takes them: inside the table's range its cubic
 * Hermite (mli_rotary_spline), beyond it ml_rotary_eval's fade of the edge's values into the
 * zero-lift ones (a smoothstep in the distance past the edge); without a table, the
 * constants, which do not move. */
static void rotary_tangent(const ml_aircraft *ac, double alpha, double d[ML_NRD],
                           double dd[ML_NRD]) {
  const ml_rotary *rt = &ac->rotary;
  ml_rotary_eval(ac, alpha, d);
  for (int k = 0; k < ML_NRD; k++) dd[k] = 0.0;
  if (!rt->built) return;
  const double a = alpha * (180.0 / M_PI), lo = rt->alpha_deg[0], hi = rt->alpha_deg[ML_RD_NA - 1];
  if (a >= lo && a <= hi) {
    double t, h;
    const int i = mli_rotary_cell(rt, a, &t, &h);
    const double t2 = t * t; /* the Hermite basis' derivatives in t */
    double g00 = 6 * t2 - 6 * t, g01 = -g00, g10 = 3 * t2 - 4 * t + 1, g11 = 3 * t2 - 2 * t;
    for (int k = 0; k < ML_NRD; k++)
      dd[k] = (g00 * rt->total[k][i] + g01 * rt->total[k][i + 1]) / h + g10 * rt->slope[k][i] +
              g11 * rt->slope[k][i + 1];
  } else {
    double edge = a > hi ? hi : lo, dist = fabs(a - edge), bw = ac->envelope.blend_deg;
    double u = bw > 0.0 ? fmin(1.0, dist / bw) : 1.0;
    if (!(u < 1.0)) return; /* faded out: the zero-lift values */
    double de[ML_NRD], ds = 6.0 * u * (1.0 - u) * (a > hi ? 1.0 : -1.0) / bw;
    mli_rotary_spline(rt, edge, de);
    for (int k = 0; k < ML_NRD; k++) dd[k] = ds * (rt->zero_lift[k] - de[k]);
  }
  for (int k = 0; k < ML_NRD; k++) dd[k] *= 180.0 / M_PI;
}

/* The coefficients' tangents: the data (or beyond it the envelope) and the rotary damping,
 * the constants' or the geometry's (add_rotary_damping). */
static void tan_coefficients(const ml_aircraft *ac, const ml_xvec *x, const mlt_x *dx,
                             ml_controls ctl, const mlt_v du[3], const mli_eval *e, mlt_eval *t) {
  double c[ML_NCOEF];
  if (e->outside)
    tan_envelope(ac, e->alpha, e->beta, t->alpha, t->beta, ctl, du, t->coef);
  else
    tan_data(ac, e->alpha, e->beta, t->alpha, t->beta, ctl, du, c, t->coef);
  const double V = e->V, *om = x->omega;
  if (!(ac->damping && V > 1e-3)) return;
  /* p^ = p b / (2 V) and its kin */
  const double len[3] = {ac->span_m, ac->chord_m, ac->span_m};
  mlt_v dh[3];
  for (int i = 0; i < 3; i++) dh[i] = len[i] / 2.0 * (dx->omega[i] / V - om[i] / (V * V) * t->V);
  if (ac->damping_source == ML_DAMPING_CONSTANTS) {
    t->coef[ML_CL] += ac->Clp * dh[0] + ac->Clr * dh[2];
    t->coef[ML_CM] += ac->Cmq * dh[1];
    t->coef[ML_CN] += ac->Cnp * dh[0] + ac->Cnr * dh[2];
    return;
  }
  double d[ML_NRD], dd[ML_NRD], hat[3];
  rotary_tangent(ac, e->alpha, d, dd);
  for (int i = 0; i < 3; i++) hat[i] = om[i] * len[i] / (2 * V);
  const mlt_v da = t->alpha;
  /* d(D(alpha) h) = D dh + h D' dalpha for each product of a derivative and a rate */
#define ROT(k, i) (d[k] * dh[i] + (hat[i] * dd[k]) * da)
  t->coef[ML_CL] += ROT(ML_RD_CLP, 0) + ROT(ML_RD_CLR, 2);
  t->coef[ML_CM] += ROT(ML_RD_CMQ, 1);
  t->coef[ML_CN] += ROT(ML_RD_CNP, 0) + ROT(ML_RD_CNR, 2);
  t->coef[ML_CY] += ROT(ML_RD_CYP, 0) + ROT(ML_RD_CYR, 2);
#undef ROT
}

static void tan_forces(const ml_model *m, const mli_eval *e, mlt_eval *t) {
  const ml_aircraft *ac = &m->ac;
  for (int i = 0; i < 3; i++) t->F_A[i] = t->Q[i] = (mlt_v){0};
  if (!m->aero_forces) return;
  const double qS = e->qbar * ac->area_m2;
  const mlt_v dqS = t->qbar * ac->area_m2;
  const int fk[3] = {ML_CX, ML_CY, ML_CZ}, mk[3] = {ML_CL, ML_CM, ML_CN};
  const double len[3] = {ac->span_m, ac->chord_m, ac->span_m};
  for (int i = 0; i < 3; i++) {
    t->F_A[i] = tscale(e->coef[fk[i]], dqS) + tscale(qS, t->coef[fk[i]]);
    t->Q[i] = len[i] * (dqS * e->coef[mk[i]] + qS * t->coef[mk[i]]);
  }
}

/* F_m = |F^| unit(F^ - (F^ . v^) v^), F^ = M L G L^T v */
static void tan_microlift(const ml_model *m, const ml_xvec *x, const mlt_x *dx, const mli_eval *e,
                          mlt_eval *t) {
  const double(*M)[3] = m->ac.apparent_mass;
  for (int i = 0; i < 3; i++) t->F_m[i] = (mlt_v){0};
  /* no force (G = 0: calm air, or before the gust): none moves, as the primal's test says */
  const double *F = e->F_hat, V = e->V, n_hat = mlu_norm(F);
  if (!(V > 0.0 && n_hat > 0.0)) return;
  double Gve[3], LGve[3];
  mlu_mat_vec(x->G, e->v_earth, Gve);
  mlu_mat_vec(e->L, Gve, LGve);
  mlt_v dGve[3], dLGve[3], dF[3];
  tmat_vec2(x->G, dx->G, e->v_earth, t->v_earth, 0, dGve);
  tmat_vec2(e->L, t->L, Gve, dGve, 0, dLGve);
  tmat_vec(M, dLGve, dF);
  double vh[3] = {e->v_r[0] / V, e->v_r[1] / V, e->v_r[2] / V};
  double along = mlu_dot(F, vh), perp[3];
  for (int i = 0; i < 3; i++) perp[i] = F[i] - along * vh[i];
  double np = mlu_norm(perp);
  if (!(np > 1e-14 * n_hat)) return;
  mlt_v dvh[3], dperp[3];
  for (int i = 0; i < 3; i++) dvh[i] = (t->v_r[i] - vh[i] * t->V) / V;
  mlt_v dn_hat = tdivs(tdot(F, dF), n_hat), dalong = tdot(vh, dF) + tdot(F, dvh);
  for (int i = 0; i < 3; i++) dperp[i] = dF[i] - vh[i] * dalong - along * dvh[i];
  mlt_v dnp = tdivs(tdot(perp, dperp), np);
  for (int i = 0; i < 3; i++)
    t->F_m[i] = (perp[i] * dn_hat + n_hat * dperp[i] - n_hat * perp[i] / np * dnp) / np;
}

/* F_wind, M v, the Munk moment (stage_apparent_mass) and the microlift */
static void tan_apparent_mass(const ml_model *m, const ml_xvec *x, const mlt_x *dx,
                              const mli_eval *e, mlt_eval *t) {
  for (int i = 0; i < 3; i++) t->F_wind[i] = t->Mv[i] = t->munk[i] = t->F_m[i] = (mlt_v){0};
  if (!m->has_apparent_mass) return;
  const double(*M)[3] = m->ac.apparent_mass;
  const double *om = x->omega;
  double om_Lw[3];
  mlu_cross(om, e->Lw, om_Lw);
  mlt_v d_om_Lw[3], d_M_om_Lw[3];
  tcross(om, dx->omega, e->Lw, t->Lw, d_om_Lw);
  tmat_vec(M, d_om_Lw, d_M_om_Lw);
  tmat_vec(M, dx->v, t->Mv);
  const ml_apparent_mass_model amm = m->ac.apparent_mass_model;
  if (amm == ML_AMM_TRANSLATIONAL) {
    for (int i = 0; i < 3; i++) t->F_wind[i] = -d_M_om_Lw[i];
  } else {
    double MLw[3];
    mlu_mat_vec(M, e->Lw, MLw);
    mlt_v dMLw[3], d_om_MLw[3];
    tmat_vec(M, t->Lw, dMLw);
    tcross(om, dx->omega, MLw, dMLw, d_om_MLw);
    for (int i = 0; i < 3; i++) t->F_wind[i] = d_om_MLw[i] - d_M_om_Lw[i];
    if (amm == ML_AMM_KIRCHHOFF) {
      double Mvr[3];
      mlu_mat_vec(M, e->v_r, Mvr);
      mlt_v dMvr[3];
      tmat_vec(M, t->v_r, dMvr);
      tcross(e->v_r, t->v_r, Mvr, dMvr, t->munk);
      for (int i = 0; i < 3; i++) t->munk[i] = -t->munk[i];
    }
  }
  tan_microlift(m, x, dx, e, t);
}

/* stage_accelerations: M_T v' = rhs, J omega' = Q + Munk - omega x (J omega) */
static void tan_accelerations(const ml_model *m, const ml_xvec *x, const mlt_x *dx,
                              const mli_eval *e, mlt_eval *t) {
  const ml_aircraft *ac = &m->ac;
  const double mass = ac->mass_kg, *om = x->omega, *v = x->v;
  double gyro[3];
  mlt_v dgyro[3], d_om_gyro[3], rhs[3];
  for (int i = 0; i < 3; i++) {
    gyro[i] = e->gyro_M ? e->MTv[i] : mass * v[i];
    dgyro[i] = mass * dx->v[i] + (e->gyro_M ? t->Mv[i] : (mlt_v){0});
  }
  tcross(om, dx->omega, gyro, dgyro, d_om_gyro);
  for (int i = 0; i < 3; i++) {
    mlt_v F0 = m->has_apparent_mass ? t->F_A[i] + t->F_wind[i] : t->F_A[i];
    rhs[i] = F0 + t->F_m[i] + tscale(mass * ML_G0, t->L[i][2]) - d_om_gyro[i];
  }
  tmat_vec(m->mass_total_inv, rhs, t->vdot);
  mlt_v dJom[3], d_om_Jom[3], mrhs[3];
  tmat_vec(ac->inertia, dx->omega, dJom);
  tcross(om, dx->omega, e->Jom, dJom, d_om_Jom);
  for (int i = 0; i < 3; i++) mrhs[i] = t->Q[i] + t->munk[i] - d_om_Jom[i];
  tmat_vec(m->inertia_inv, mrhs, t->omdot);
}

/* The tangent df of mli_deriv's derivatives at x (e: its stages there, inside the data) for
 * the state's tangent dx and the controls' du; ctl: the clipped controls. */
static void deriv_tangent(const ml_model *m, const ml_xvec *x, ml_controls ctl, const mli_eval *e,
                          const mlt_x *dx, const mlt_v du[3], const mlt_carry *cs, mlt_x *df) {
  mlt_eval t;
  tan_kinematics(m, x, e, dx, carries_G(m), &t);
  tan_air(m, e, &t);
  tan_coefficients(&m->ac, x, dx, ctl, du, e, &t);
  tan_forces(m, e, &t);
  tan_apparent_mass(m, x, dx, e, &t);
  tan_accelerations(m, x, dx, e, &t);
  const double *q = x->quat, *om = x->omega;
  const mlt_v *dq = dx->quat, *dom = dx->omega;
  for (int i = 0; i < 3; i++) {
    df->v[i] = t.vdot[i];
    df->omega[i] = t.omdot[i];
    df->r[i] = t.v_earth[i];
  }
  df->quat[0] = 0.5 * (-(dq[1] * om[0] + q[1] * dom[0]) - (dq[2] * om[1] + q[2] * dom[1]) -
                       (dq[3] * om[2] + q[3] * dom[2]));
  df->quat[1] = 0.5 * ((dq[0] * om[0] + q[0] * dom[0]) + (dq[2] * om[2] + q[2] * dom[2]) -
                       (dq[3] * om[1] + q[3] * dom[1]));
  df->quat[2] = 0.5 * ((dq[0] * om[1] + q[0] * dom[1]) + (dq[3] * om[0] + q[3] * dom[0]) -
                       (dq[1] * om[2] + q[1] * dom[2]));
  df->quat[3] = 0.5 * ((dq[0] * om[2] + q[0] * dom[2]) + (dq[1] * om[1] + q[1] * dom[1]) -
                       (dq[2] * om[0] + q[2] * dom[0]));
  const double rate = m->chi * e->V / m->ac.chord_m;
  const mlt_v drate = m->chi / m->ac.chord_m * t.V;
  for (int c = MLT_NV_G; c < cs->n; c++) { /* the entries of G the step carries */
    const int i = (cs->v[c] - MLT_NV_G) / 3, j = (cs->v[c] - MLT_NV_G) % 3;
    double gap = e->grad[i][j] - x->G[i][j];
    mlt_v d = t.grad[i][j] - dx->G[i][j];
    df->G[i][j] = gap != 0.0 ? tscale(gap, drate) + tscale(rate, d) : tscale(rate, d);
  }
}

/* ------------------------------------------------------------------ the step */

#if !defined(MLT_WIDE) && !defined(MLT_AVX2)
ml_step_result mlt_step(const ml_model *m, ml_state *s, const ml_spline_law *law, const mlt_dirs *D,
                        mlt_x *ds) {
#if ML_TANGENT_AVX512
  switch (mli_widest_copy()) {
  case MLI_COPY_AVX512:
    return mlt_step_wide(m, s, law, D, ds);
  case MLI_COPY_AVX2:
    return mlt_step_avx2(m, s, law, D, ds);
  case MLI_COPY_BASE:
    break;
  }
#endif
  return mlt_step_base(m, s, law, D, ds);
}

void mlt_flight_angles(const ml_model *m, const ml_state *s, const mlt_x *ds, mli_angles *a,
                       mlt_angles *da) {
#if ML_TANGENT_AVX512
  switch (mli_widest_copy()) {
  case MLI_COPY_AVX512:
    mlt_flight_angles_wide(m, s, ds, a, da);
    return;
  case MLI_COPY_AVX2:
    mlt_flight_angles_avx2(m, s, ds, a, da);
    return;
  case MLI_COPY_BASE:
    break;
  }
#endif
  mlt_flight_angles_base(m, s, ds, a, da);
}
#endif

/* y = x + a k and its tangent (step.c's axpy over the integrated vector) in the vectors cs
 * carries; da (NULL: 0) the tangent of a, where a sharp gust's front sets the sub-step's
 * length */
static void stage_point(const ml_xvec *x, double a, const mlt_v *da, const ml_xvec *k,
                        const mlt_x *dx, const mlt_x *dk, const mlt_carry *cs, ml_xvec *y,
                        mlt_x *dy) {
  const double *xp = (const double *)x, *kp = (const double *)k;
  double *yp = (double *)y;
  for (int i = 0; i < ML_NX; i++) yp[i] = xp[i] + a * kp[i];
  /* lane by lane as doubles: a splat of a across 16 lanes, hoisted out of a loop over mlt_v,
   * would be written to memory lane by lane and read back (tangent_avx512.c's options) */
  const double *dxp = (const double *)dx, *dkp = (const double *)dk;
  double *dyp = (double *)dy;
  for (int c = 0; c < cs->n; c++)
    for (int i = cs->v[c] * MLT_W; i < (cs->v[c] + 1) * MLT_W; i++) dyp[i] = dxp[i] + a * dkp[i];
  if (!da) return;
  mlt_v *dyv = (mlt_v *)dy; /* mlt_x is the first components of ml_xvec, as vectors */
  for (int c = 0; c < cs->n; c++) dyv[cs->v[c]] += tscale(kp[cs->v[c]], *da);
}

/* One stage: the derivatives k at y (clipped controls cc, which mli_deriv_eval's clip leaves
 * as they are, and their tangents du) and their tangent dk. */
static int stage(const ml_model *m, ml_controls cc, const mlt_v du[3], const ml_xvec *y,
                 const mlt_x *dy, const mlt_carry *cs, ml_xvec *k, mlt_x *dk) {
  mli_eval e;
  int outside = mli_deriv_eval(m, y, cc, &e, k);
  deriv_tangent(m, y, cc, &e, dy, du, cs, dk);
  return outside;
}

/* step.c's rk4 of length h from (t, x) into out, and its tangent from dx into dout in the
 * vectors cs carries (the others of dout as dx's): dt and dh (NULL: 0) are the tangents of
 * the start time and of the length where a sharp gust's front splits the step; t_end (or
 * NULL) and c_end as rk4's. Returns 1 if a stage left the data. */
static int rk4_tangent(const ml_model *m, const ml_spline_law *law, const mlt_dirs *D,
                       const mlt_carry *cs, double t, const mlt_v *dt, const ml_xvec *x,
                       const mlt_x *dx, double h, const mlt_v *dh, const double *t_end,
                       ml_xvec *out, mlt_x *dout, ml_controls *c_end) {
  ml_xvec y, k[4];
  mlt_x dy, dk[4];
  memcpy(dy.G, dx->G, sizeof dy.G); /* (what cs leaves out is +0, or not read) */
  if (dout != dx) memcpy(dout->G, dx->G, sizeof dout->G);
  /* the stages' times t + h / 2 and t + h (or t_end, fixed) and their tangents */
  mlt_v dh2 = {0}, dt2 = {0}, dt4 = {0};
  if (dh) {
    dh2 = tscale(0.5, *dh);
    dt2 = (dt ? *dt : dt2) + dh2;
    dt4 = (dt ? *dt : dt4) + *dh;
  }
  const mlt_v *pdh2 = dh ? &dh2 : NULL, *pdt2 = dh ? &dt2 : dt, *pdt4 = dh ? &dt4 : dt;
  const double t4 = t_end ? *t_end : t + h;
  const ml_controls c1 = ml_spline_law_at(law, t), cm = ml_spline_law_at(law, t + 0.5 * h);
  const ml_controls c4 = ml_spline_law_at(law, t4);
  /* the clipped controls and their tangents at the three stage times, once each (the middle
   * two stages share theirs) */
  const ml_controls cc1 = ml_controls_clip(&m->ac, c1), ccm = ml_controls_clip(&m->ac, cm);
  const ml_controls cc4 = ml_controls_clip(&m->ac, c4);
  mlt_v du1[3], dum[3], du4[3];
  controls_tangent(m, D, law, t, dt, cc1, du1);
  controls_tangent(m, D, law, t + 0.5 * h, pdt2, ccm, dum);
  controls_tangent(m, D, law, t4, t_end ? NULL : pdt4, cc4, du4);
  int outside = stage(m, cc1, du1, x, dx, cs, &k[0], &dk[0]);
  stage_point(x, 0.5 * h, pdh2, &k[0], dx, &dk[0], cs, &y, &dy);
  outside |= stage(m, ccm, dum, &y, &dy, cs, &k[1], &dk[1]);
  stage_point(x, 0.5 * h, pdh2, &k[1], dx, &dk[1], cs, &y, &dy);
  outside |= stage(m, ccm, dum, &y, &dy, cs, &k[2], &dk[2]);
  stage_point(x, h, dh, &k[2], dx, &dk[2], cs, &y, &dy);
  outside |= stage(m, cc4, du4, &y, &dy, cs, &k[3], &dk[3]);
  if (c_end) *c_end = c4;
  const double *y0 = (const double *)x, *k1 = (const double *)&k[0], *k2 = (const double *)&k[1],
               *k3 = (const double *)&k[2], *k4 = (const double *)&k[3];
  double *o = (double *)out;
  for (int i = 0; i < ML_NX; i++)
    o[i] = y0[i] + (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  const double *d0 = (const double *)dx, *d1 = (const double *)&dk[0], *d2 = (const double *)&dk[1],
               *d3 = (const double *)&dk[2], *d4 = (const double *)&dk[3];
  double *d = (double *)dout; /* as doubles, as in stage_point */
  for (int c = 0; c < cs->n; c++)
    for (int i = cs->v[c] * MLT_W; i < (cs->v[c] + 1) * MLT_W; i++)
      d[i] = d0[i] + (h / 6.0) * (d1[i] + 2.0 * d2[i] + 2.0 * d3[i] + d4[i]);
  if (dh) {
    mlt_v *dv = (mlt_v *)dout;
    for (int c = 0; c < cs->n; c++) {
      const int i = cs->v[c];
      dv[i] += tscale((k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) / 6.0, *dh);
    }
  }
  return outside;
}

/* ml_step's secant iterations on the length of the sub-step from (t, x) to front f, which rk4
 * over rem (to x1) crosses at fraction frac, and their tangents, each branch as the values
 * took it: *h the sub-step's length (the last iterate past the front), *dh its tangent.
 * Returns 1 if a stage left the data. */
static int locate_front(const ml_model *m, const ml_spline_law *law, const mlt_dirs *D,
                        const mlt_carry *cs, const ml_wind_field *f, double t, const mlt_v *dt,
                        const ml_xvec *x, const mlt_x *dx, double rem, mlt_v drem,
                        const ml_xvec *x1, const mlt_x *dx1, double frac, double *h, mlt_v *dh) {
  const int ax = f->axis;
  const double d0 = x->r[ax] - f->start_m; /* past_front */
  double lo = 0.0, d_lo = d0, hi = rem, d_hi = x1->r[ax] - f->start_m;
  mlt_v dlo = {0}, dd_lo = dx->r[ax], dhi = drem, dd_hi = dx1->r[ax];
  /* first_crossing's frac = d0 / (d0 - d_hi) */
  mlt_v dfrac = (dd_lo - tscale(frac, dd_lo - dd_hi)) / (d0 - d_hi);
  double hh = frac * rem;
  mlt_v dhh = tscale(rem, dfrac) + tscale(frac, drem);
  int outside = 0;
  for (int it = 0; it < 3; it++) {
    ml_xvec xc;
    mlt_x dxc;
    outside |= rk4_tangent(m, law, D, cs, t, dt, x, dx, hh, &dhh, NULL, &xc, &dxc, NULL);
    const double dc = xc.r[ax] - f->start_m;
    const int before = (dc < 0.0) == (d0 < 0.0);
    *(before ? &lo : &hi) = hh;
    *(before ? &d_lo : &d_hi) = dc;
    *(before ? &dlo : &dhi) = dhh;
    *(before ? &dd_lo : &dd_hi) = dxc.r[ax];
    if (d_hi == d_lo) break;
    /* hh = lo + (hi - lo) q, q = d_lo / (d_lo - d_hi) */
    const double q = d_lo / (d_lo - d_hi);
    const mlt_v dq = (dd_lo - tscale(q, dd_lo - dd_hi)) / (d_lo - d_hi);
    hh = lo + (hi - lo) * d_lo / (d_lo - d_hi);
    dhh = dlo + tscale(q, dhi - dlo) + tscale(hi - lo, dq);
  }
  *h = hi;
  *dh = dhi;
  return outside;
}

/* ml_step's jump of G_3a at x, just past front f (mli_gust_jump: -(chi V / c) A / sdot,
 * sdot = max(|v_earth_a|, 0.05 V)), and its tangent: through V = |v - R w| and
 * v_earth = R^T v, with R = mlu_quat_to_dcm's R(q) as the jump takes it, and w's gradient at
 * x (the front's own step is behind it). */
static void jump_tangent(const ml_model *m, const ml_wind_field *f, ml_xvec *x, mlt_x *dx) {
  double R[3][3], ve[3], w[3], grad[3][3], Rw[3], vr[3], P[9][4];
  mlu_quat_to_dcm(x->quat, R);
  mlu_mat_t_vec(R, x->v, ve);
  ml_wind_at(m, x->r, w, grad);
  mlu_mat_vec(R, w, Rw);
  for (int i = 0; i < 3; i++) vr[i] = x->v[i] - Rw[i];
  const int ax = f->axis;
  const double V = mlu_norm(vr), sdot = fmax(fabs(ve[ax]), 0.05 * V);
  dcm_partials(x->quat, P);
  mli_gust_jump(m, f, x);
  if (!carries_G(m)) return;
  if (!(sdot > 0.0 && V > 0.0)) return; /* no jump, or none that moves */
  mlt_v dR[3][3], dve[3], dw[3], dRw[3], dvr[3];
  for (int ij = 0; ij < 9; ij++) {
    mlt_v sum = {0};
    for (int k = 0; k < 4; k++) sum += tscale(P[ij][k], dx->quat[k]);
    dR[ij / 3][ij % 3] = sum;
  }
  tmat_vec2(R, dR, x->v, dx->v, 1, dve);
  tmat_vec(grad, dx->r, dw);
  tmat_vec2(R, dR, w, dw, 0, dRw);
  for (int i = 0; i < 3; i++) dvr[i] = dx->v[i] - dRw[i];
  const mlt_v dV = tdivs(tdot(vr, dvr), V);
  const mlt_v dsdot = fabs(ve[ax]) >= 0.05 * V ? (ve[ax] < 0.0 ? -dve[ax] : dve[ax]) : 0.05 * dV;
  const double k = m->chi * f->amplitude_mps / m->ac.chord_m;
  dx->G[2][ax] -= tscale(k, tdivs(dV, sdot) - tscale(V / (sdot * sdot), dsdot));
}

ml_step_result MLT_FN(mlt_step)(const ml_model *m, ml_state *s, const ml_spline_law *law,
                                const mlt_dirs *D, mlt_x *ds) {
  /* ml_step: rk4 over what remains of the step, split where it crosses a sharp gust's front
   * (the sub-step's length found by secant iterations, then the jump); the split's times and
   * lengths carry tangents */
  const double t_end = ml_time_at(m, s->steps + 1); /* ml_step's last stage's time */
  double t = s->t, rem = m->step_s;
  mlt_v dt = {0}, drem = {0};
  ml_xvec x = s->x, x1;
  mlt_x dx1;
  int out = 0, events = 0, fronts = 0;
  for (int k = 0; k < m->n_wind; k++) fronts |= m->wind[k].kind == ML_WIND_SHARP;
  mlt_carry cs;
  carry_set(m, &s->x, ds, &cs);
  ml_controls c_end;
  for (;;) {
    /* (without a front to cross, the step's tangent is written in place) */
    const mlt_v *pdt = events ? &dt : NULL, *pdrem = events ? &drem : NULL;
    out |= rk4_tangent(m, law, D, &cs, t, pdt, &x, ds, rem, pdrem, &t_end, &x1, fronts ? &dx1 : ds,
                       &c_end);
    double frac, h;
    mlt_v dh;
    int k = fronts ? mli_first_crossing(m, events, &x, &x1, &frac) : -1;
    if (k < 0) {
      if (fronts) *ds = dx1;
      break;
    }
    const ml_wind_field *f = &m->wind[k];
    out |= locate_front(m, law, D, &cs, f, t, pdt, &x, ds, rem, drem, &x1, &dx1, frac, &h, &dh);
    out |= rk4_tangent(m, law, D, &cs, t, pdt, &x, ds, h, &dh, NULL, &x1, &dx1, NULL);
    jump_tangent(m, f, &x1, &dx1);
    x = x1;
    *ds = dx1;
    t += h;
    dt += dh;
    rem -= h;
    drem -= dh;
    events++;
    if (rem <= 0.0) break;
  }
  /* mli_step_finish divides the quaternion by its norm */
  const double *q = x1.quat;
  double qn = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (qn > 0.0) {
    double u[4] = {q[0] / qn, q[1] / qn, q[2] / qn, q[3] / qn};
    mlt_v along = u[0] * ds->quat[0] + u[1] * ds->quat[1] + u[2] * ds->quat[2] + u[3] * ds->quat[3];
    for (int i = 0; i < 4; i++) ds->quat[i] = (ds->quat[i] - u[i] * along) / qn;
  }
  /* mli_step_finish flushes G below ML_G_FLUSH_PER_S to zero; its derivatives are flushed by
   * the same bound on their own values, lane by lane (each lane a direction in node values of
   * order one), not where G is flushed: G can be zero by symmetry while its derivative is not */
  typedef int64_t mlt_vi __attribute__((vector_size(sizeof(mlt_v))));
  for (int i = 0; i < 3 && carries_G(m); i++)
    for (int j = 0; j < 3; j++) {
      const mlt_v d = ds->G[i][j];
      const mlt_vi tiny = (d < ML_G_FLUSH_PER_S) & (d > -ML_G_FLUSH_PER_S); /* (NaN is not) */
      ds->G[i][j] = (mlt_v)((mlt_vi)d & ~tiny);
    }
  ml_control_source src = {.at = ml_spline_law_at, .law = law};
  return mli_step_finish(m, s, &src, &x1, out, events == 0 ? &c_end : NULL);
}

void MLT_FN(mlt_flight_angles)(const ml_model *m, const ml_state *s, const mlt_x *ds, mli_angles *a,
                               mlt_angles *da) {
  mli_eval e; /* the kinematics are all tan_kinematics takes of the stages */
  mli_flight_angles_eval(m, s, a, &e);
  mlt_eval t;
  tan_kinematics(m, &s->x, &e, ds, 0, &t);
  da->V = t.V;
  da->alpha = t.alpha;
  da->beta = t.beta;
  da->h = t.h;
  const double(*L)[3] = e.L;
  /* theta = asin(-L_02), phi = atan2(L_12, L_22), psi = atan2(L_01, L_00) (mlu_dcm_to_euler) */
  double s02 = L[0][2];
  da->theta = fabs(s02) < 1.0 ? -t.L[0][2] / sqrt(1.0 - s02 * s02) : (mlt_v){0};
  da->phi = (L[2][2] * t.L[1][2] - L[1][2] * t.L[2][2]) / (L[1][2] * L[1][2] + L[2][2] * L[2][2]);
  da->psi = (L[0][0] * t.L[0][1] - L[0][1] * t.L[0][0]) / (L[0][1] * L[0][1] + L[0][0] * L[0][0]);
}
