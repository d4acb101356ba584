/* step.c: the one way a flight advances. Classic RK4 on a fixed step.
 *
 * Controls inside a step (docs/model.md section 3.6): a control law is evaluated at each stage
 * time (t, t + dt/2, t + dt/2, t + dt), the last one as the left limit at t + dt where the
 * law jumps there; without one, the held controls s->ctl apply to the whole step (keyboard
 * input changes them only between steps).
 *
 * Sharp-edged gusts: the updraft is a step, its gradient a Dirac impulse. Integrated over the
 * crossing, G' = (chi V / c)(grad w - G) makes G_3j jump by -(chi V / c) A n_j / |ds/dt|
 * (n the front's normal, s the coordinate across it), which is -chi A / c when crossing
 * straight at ground speed V (docs/model.md section 6). The step is split at the crossing, the jump
 * applied there, and the rest of the step integrated, so RK4 never straddles the wind step.
 *
 * The file is compiled three times: ml_step_base here, for the compiler's x86-64 baseline,
 * ml_step_avx2 (step_avx2.c) for AVX2 and ml_step_wide (step_avx512.c) for AVX-512, whose
 * wider registers and three-operand instructions carry the same operations in fewer
 * instructions (and the table spline's six sums in one or two registers: spline_eval.h);
 * ml_step takes the widest that was built and the processor runs. Each floating-point
 * operation is the same, in the same order, unfused (-ffp-contract=off, and no -mfma): the
 * same bits. */
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "gradient_flush.h"
#include "internal_core.h"
#include "microlift/core/aircraft.h"
#include "microlift/core/control_law.h"
#include "microlift/core/mathu.h"
#include "microlift/core/model.h"
#include "microlift/core/state.h"
#include "microlift/core/step.h"
#include "microlift/core/wind.h"

#include "stages.h"

/* this copy's name of the step: _wide (AVX-512), _avx2 or _base */
#ifdef MLS_WIDE
#define MLS_FN(name) name##_wide
#elif defined(MLS_AVX2)
#define MLS_FN(name) name##_avx2
#else
#define MLS_FN(name) name##_base
#endif

enum { ML_MAX_EVENTS_PER_STEP = 4 };

/* rk4 and the hash treat ml_xvec as ML_NX doubles in a row */
_Static_assert(sizeof(ml_xvec) == ML_NX * sizeof(double), "ml_xvec must be ML_NX doubles");
_Static_assert(offsetof(ml_xvec, work) == (ML_NX - ML_NWORK) * sizeof(double),
               "the work integrals must be ml_xvec's last ML_NWORK doubles");

/* ml_xvec's doubles: the first of G, of its third row, of the work integrals */
enum { X_G = offsetof(ml_xvec, G) / sizeof(double), X_G3 = X_G + 6, X_WORK = ML_NX - ML_NWORK };

/* out = x + a y but the work integrals (no stage reads them) and G's rows that stay (out has
 * them already: rk4 set them) */
static inline void axpy(ml_xvec *out, const ml_xvec *x, double a, const ml_xvec *y, int g_rows) {
  const double *xp = (const double *)x, *yp = (const double *)y;
  double *o = (double *)out;
  for (int i = 0; i < X_G; i++) o[i] = xp[i] + a * yp[i];
  if (g_rows & MLI_G_ROWS_12)
    for (int i = X_G; i < X_G3; i++) o[i] = xp[i] + a * yp[i];
  if (g_rows & MLI_G_ROW_3)
    for (int i = X_G3; i < X_WORK; i++) o[i] = xp[i] + a * yp[i];
}

/* mli_step_finish (internal_core.h says what it does). */
static inline ml_step_result step_finish(const ml_model *m, ml_state *s,
                                         const ml_control_source *src, const ml_xvec *x_end,
                                         int outside, const ml_controls *c_end) {
  ml_xvec x1 = *x_end;
  /* keep the quaternion a unit quaternion (a projection: RK4's order is kept) */
  double qn = sqrt(x1.quat[0] * x1.quat[0] + x1.quat[1] * x1.quat[1] + x1.quat[2] * x1.quat[2] +
                   x1.quat[3] * x1.quat[3]);
  if (qn > 0.0) {
    MLI_UNROLL
    for (int i = 0; i < 4; i++) x1.quat[i] /= qn;
  }
  s->x = x1;
  /* a gradient below 1e-100 1/s is zero (gradient_flush.h); flushed in s, not in x1, which
   * the compiler would then copy by pieces in every step */
  if (mli_gradient_nonzero(x_end->G)) mli_flush_gradient(s->x.G);
  s->steps++;
  s->t = ml_time_at(m, s->steps);
  if (src && src->at) s->ctl = c_end && !src->left ? *c_end : src->at(src->law, s->t);
  s->out_of_table = outside;
  /* continuous heading: psi = atan2(L_12, L_11) of the new attitude, unwrapped */
  const double *q = s->x.quat;
  double psi = mlv_atan2(mlv_splat(2 * (q[1] * q[2] + q[0] * q[3])),
                         mlv_splat(q[0] * q[0] + q[1] * q[1] - q[2] * q[2] - q[3] * q[3]))[0];
  s->psi_cont = mlu_unwrap(psi, s->psi_cont);

  const double *y = (const double *)&s->x;
  int finite = 1; /* (no early exit: one vector test of all) */
  for (int i = 0; i < ML_NX; i++) finite &= fabs(y[i]) <= DBL_MAX;
  if (!finite) return ML_STEP_NONFINITE;
  if (-s->x.r[2] <= 0.0) return ML_STEP_GROUND;
  return ML_STEP_OK;
}

/* One RK4 step of length h from (t, x); returns 1 if any stage left the aero table.
 * t_end (not NULL): the step ends at the end of ml_step's interval, at that time (the step
 * count's, not t + h), so its last stage takes the law's left limit there (a sub-step that
 * ends inside the interval takes the right limit at t + h). c_end (if not NULL): the last
 * stage's controls. */
static int rk4(const ml_model *m, const ml_state *s, const ml_control_source *src, double t,
               const ml_xvec *x, double h, const double *t_end, ml_xvec *out, ml_controls *c_end) {
  const ml_aircraft *ac = &m->ac;
  ml_xvec y, k1, k2, k3, k4;
  /* held controls are those of all four stages; a law's are its value at each stage time, the
   * two midpoint stages sharing one evaluation (a law is a function of t) */
  const int law = src && src->at;
  ml_controls c4 = s->ctl;
  mli_stage_ctl c1, c_mid, c_last;
  if (law) {
    c1 = mli_stage_controls(ac, ml_controls_clip(ac, src->at(src->law, t)));
    c_mid = mli_stage_controls(ac, ml_controls_clip(ac, src->at(src->law, t + 0.5 * h)));
    c4 = t_end ? mli_controls_left(s, src, *t_end) : src->at(src->law, t + h);
    c_last = mli_stage_controls(ac, ml_controls_clip(ac, c4));
  } else {
    c1 = mli_stage_controls(ac, ml_controls_clip(ac, c4));
    c_mid = c_last = c1;
  }
  /* G's rows that stay keep x's +0 in the stages' states and at the end, unworked */
  const int g = mli_gradient_rows(m, x->G);
  if (g != MLI_G_ROWS_ALL) {
    memcpy(y.G, x->G, sizeof y.G); /* (the rows that move are overwritten) */
    memcpy(out->G, x->G, sizeof out->G);
  }
  mli_power_in r1, r2, r3, r4;
  int outside = mli_deriv_step(m, x, &c1, g, &k1, &r1);
  axpy(&y, x, 0.5 * h, &k1, g);
  outside |= mli_deriv_step(m, &y, &c_mid, g, &k2, &r2);
  axpy(&y, x, 0.5 * h, &k2, g);
  outside |= mli_deriv_step(m, &y, &c_mid, g, &k3, &r3);
  axpy(&y, x, h, &k3, g);
  outside |= mli_deriv_step(m, &y, &c_last, g, &k4, &r4);
  if (c_end) *c_end = c4;
  /* the work integrals' derivatives, the stages' powers, once the stages are done */
  stage_powers(m, &r1, k1.work);
  stage_powers(m, &r2, k2.work);
  stage_powers(m, &r3, k3.work);
  stage_powers(m, &r4, k4.work);
  const double *y0 = (const double *)x, *a = (const double *)&k1, *b = (const double *)&k2,
               *c = (const double *)&k3, *d = (const double *)&k4;
  double *o = (double *)out;
#define RK4_SUM(from, to)                                                                          \
  for (int i = (from); i < (to); i++)                                                              \
    o[i] = y0[i] + (h / 6.0) * (a[i] + 2.0 * b[i] + 2.0 * c[i] + d[i]);
  RK4_SUM(0, X_G)
  if (g & MLI_G_ROWS_12) RK4_SUM(X_G, X_G3)
  if (g & MLI_G_ROW_3) RK4_SUM(X_G3, X_WORK)
  RK4_SUM(X_WORK, ML_NX)
#undef RK4_SUM
  return outside;
}

/* Signed distance of x past the front of sharp gust f (positive: inside the gust). */
static double past_front(const ml_wind_field *f, const ml_xvec *x) {
  return x->r[f->axis] - f->start_m;
}

/* The first sharp-gust front crossed between a and b, as a fraction of the step, or -1. */
static int first_crossing(const ml_model *m, const ml_xvec *a, const ml_xvec *b, double *frac) {
  int which = -1;
  double best = 2.0;
  for (int k = 0; k < m->n_wind; k++) {
    const ml_wind_field *f = &m->wind[k];
    if (f->kind != ML_WIND_SHARP) continue;
    double da = past_front(f, a), db = past_front(f, b);
    if ((da < 0.0) == (db < 0.0)) continue;
    double fr = da / (da - db);
    if (fr < best) {
      best = fr;
      which = k;
    }
  }
  *frac = best;
  return which;
}

static void apply_gust_jump(const ml_model *m, const ml_wind_field *f, ml_xvec *x) {
  double L[3][3], v_earth[3];
  mlu_quat_to_dcm(x->quat, L);
  mlu_mat_t_vec(L, x->v, v_earth);
  double w[3], grad[3][3], Lw[3], v_r[3];
  ml_wind_at(m, x->r, w, grad);
  mlu_mat_vec(L, w, Lw);
  for (int i = 0; i < 3; i++) v_r[i] = x->v[i] - Lw[i];
  double V = mlu_norm(v_r);
  /* a grazing crossing (|ds/dt| -> 0) would ask for an unbounded impulse; the front is then
   * crossed over a long stretch, so bound the speed across it below by 5% of V */
  double sdot = fmax(fabs(v_earth[f->axis]), 0.05 * V);
  if (sdot <= 0.0) return;
  x->G[2][f->axis] += -(m->chi * V / m->ac.chord_m) * f->amplitude_mps / sdot;
}

ml_step_result MLS_FN(ml_step)(const ml_model *m, ml_state *s, const ml_control_source *src) {
  const double dt = m->step_s;
  double t = s->t, remaining = dt;
  const double t_end = ml_time_at(m, s->steps + 1);
  ml_xvec x = s->x, x1;
  int outside = 0;
  int events = 0;
  ml_controls c_end;
  for (;;) {
    outside |= rk4(m, s, src, t, &x, remaining, &t_end, &x1, &c_end);
    double frac;
    int k = events < ML_MAX_EVENTS_PER_STEP ? first_crossing(m, &x, &x1, &frac) : -1;
    if (k < 0) break;
    /* locate the crossing: secant iterations on the sub-step length */
    const ml_wind_field *f = &m->wind[k];
    double d0 = past_front(f, &x);
    double h_lo = 0.0, d_lo = d0, h_hi = remaining, d_hi = past_front(f, &x1);
    double h = frac * remaining;
    ml_xvec xc;
    for (int it = 0; it < 3; it++) {
      outside |= rk4(m, s, src, t, &x, h, NULL, &xc, NULL);
      double dc = past_front(f, &xc);
      if ((dc < 0.0) == (d0 < 0.0)) {
        h_lo = h;
        d_lo = dc;
      } else {
        h_hi = h;
        d_hi = dc;
      }
      if (d_hi == d_lo) break;
      h = h_lo + (h_hi - h_lo) * d_lo / (d_lo - d_hi);
    }
    /* end the first part just past the front, so the event is not found again */
    h = h_hi;
    outside |= rk4(m, s, src, t, &x, h, NULL, &xc, NULL);
    apply_gust_jump(m, f, &xc);
    x = xc;
    t += h;
    remaining -= h;
    events++;
    if (remaining <= 0.0) {
      x1 = x;
      break;
    }
  }
  /* unsplit, the last stage's time t + dt is the step's end: its controls are the law there
   * when the law has no separate left limit */
  return step_finish(m, s, src, &x1, outside, events == 0 ? &c_end : NULL);
}

#if !defined(MLS_WIDE) && !defined(MLS_AVX2) /* compiled once */
ml_step_result mli_step_finish(const ml_model *m, ml_state *s, const ml_control_source *src,
                               const ml_xvec *x_end, int outside, const ml_controls *c_end) {
  return step_finish(m, s, src, x_end, outside, c_end);
}

int mli_first_crossing(const ml_model *m, int events, const ml_xvec *a, const ml_xvec *b,
                       double *frac) {
  return events < ML_MAX_EVENTS_PER_STEP ? first_crossing(m, a, b, frac) : -1;
}

void mli_gust_jump(const ml_model *m, const ml_wind_field *f, ml_xvec *x) {
  apply_gust_jump(m, f, x);
}

ml_step_result ml_step(const ml_model *m, ml_state *s, const ml_control_source *src) {
#if ML_STEP_AVX512
  /* the widest copy that was built and the processor runs */
  switch (mli_widest_copy()) {
  case MLI_COPY_AVX512:
    return ml_step_wide(m, s, src);
  case MLI_COPY_AVX2:
    return ml_step_avx2(m, s, src);
  case MLI_COPY_BASE:
    break;
  }
#endif
  return ml_step_base(m, s, src);
}

ml_controls mli_controls_at(const ml_state *s, const ml_control_source *src, double t) {
  if (src && src->at) return src->at(src->law, t);
  return s->ctl;
}

/* The law's left limit at t, for the last stage of a step that ends at t. */
ml_controls mli_controls_left(const ml_state *s, const ml_control_source *src, double t) {
  if (src && src->at && src->left) return src->left(src->law, t);
  return mli_controls_at(s, src, t);
}

double ml_time_at(const ml_model *m, int64_t k) {
  const double n = 1.0 / m->step_s; /* steps a second */
  return n == nearbyint(n) ? (double)k / n : (double)k * m->step_s;
}

uint64_t ml_state_hash(const ml_state *s) {
  /* FNV-1a over the bytes of the time, integrated vector, controls and heading */
  uint64_t h = mlu_fnv1a(ML_FNV_START, &s->t, sizeof s->t);
  h = mlu_fnv1a(h, &s->x, sizeof s->x);
  h = mlu_fnv1a(h, &s->ctl, sizeof s->ctl);
  return mlu_fnv1a(h, &s->psi_cont, sizeof s->psi_cont);
}
#endif
