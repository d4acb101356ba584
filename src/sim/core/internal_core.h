/* internal_core.h: what the core files (physics and stepping) share and the library's users do
 * not need. Reachable from src/sim/core and the layers above it only. */
#ifndef MICROLIFT_INTERNAL_CORE_H
#define MICROLIFT_INTERNAL_CORE_H

#include "microlift/core/aero.h"
#include "microlift/core/aircraft.h"
#include "microlift/core/control_law.h"
#include "microlift/core/derived.h"
#include "microlift/core/model.h"
#include "microlift/core/spline_law.h"
#include "microlift/core/state.h"
#include "microlift/core/status.h"
#include "microlift/core/step.h"
#include <stdint.h>

/* Two doubles in a vector (the SSE2 register every x86-64 has): the single step's lanes for
 * vmath.h's functions and for the table spline's sums. */
typedef double mli_v2d __attribute__((vector_size(16)));
typedef int64_t mli_v2i __attribute__((vector_size(16)));

/* Derivatives of x with controls ctl. winds = 0 evaluates in calm air whatever the model's
 * fields (for the glide trim). Returns 1 if the aerodynamic data was left. psi_ref (rad) is
 * the continuous heading to unwrap the reported psi against. */
int mli_deriv(const ml_model *m, const ml_xvec *x, ml_controls ctl, int winds, double psi_ref,
              ml_xvec *dx, ml_derived *d);

/* What the stages of one evaluation of the derivatives (dynamics.c) hand on to each other. */
typedef struct mli_eval {
  /* kinematics and wind */
  double L[3][3];          /* Earth-to-body rotation */
  double w[3], grad[3][3]; /* wind at the c.g. (NED) and its gradient */
  double Lw[3], v_r[3], v_earth[3];
  double V, h, rho, qbar, alpha, beta;
  /* aerodynamics */
  double coef[ML_NCOEF];
  int outside;
  double F_A[3], Q[3];
  /* apparent mass and microlift */
  double F_wind[3]; /* the wind terms of the apparent mass on the right-hand side */
  int gyro_M;       /* omega x (M v) is in the inertial term (PAPER, KIRCHHOFF) */
  double F_hat[3], F_m[3], Mv[3], munk[3];
  double P_artefact;
  /* accelerations */
  double MTv[3], vdot[3], omdot[3], Jom[3];
} mli_eval;

/* mli_deriv in the air of the model's winds, without readouts, keeping what its stages found
 * in e (for the tangent-linear flights of tangent.c): the same bits as mli_deriv. */
int mli_deriv_eval(const ml_model *m, const ml_xvec *x, ml_controls ctl, mli_eval *e, ml_xvec *dx);

/* The body-axis coefficients at (alpha, beta) with controls ctl (clipped) and the rotary
 * damping at rates om and airspeed V (the aerodynamic stage of mli_deriv); returns 1 outside
 * the data. */
int mli_coefficients(const ml_aircraft *ac, const double om[3], double V, double alpha, double beta,
                     ml_controls ctl, double coef[ML_NCOEF]);

/* ml_aero_coefficients beyond the data (aero.c), for a caller whose table spline already found
 * (alpha, beta) outside it: the envelope's extension, the control increments within it */
void mli_envelope_extension(const ml_aircraft *ac, double alpha, double beta, ml_controls ctl,
                            double coef[ML_NCOEF]);

/* The controls a step of s takes at time t from src (step.c): the law's value (its right
 * limit), or s->ctl held when there is no law; _left: the left limit at t (the last stage). */
ml_controls mli_controls_at(const ml_state *s, const ml_control_source *src, double t);
ml_controls mli_controls_left(const ml_state *s, const ml_control_source *src, double t);

/* The end of a step (step.c): x1, the integrated vector at t + dt, made the state of s (the
 * quaternion renormalized, time, held controls from src, continuous heading), and the
 * step's verdict; outside: a stage of the step left the aerodynamic data. c_end (or NULL):
 * the controls src gave the last stage at s->t + dt, which are the held controls there when
 * src has no left limit (a law is a function of t: no second evaluation). */
ml_step_result mli_step_finish(const ml_model *m, ml_state *s, const ml_control_source *src,
                               const ml_xvec *x1, int outside, const ml_controls *c_end);

/* The step's sharp-gust events (step.c), for the tangent flight that mirrors them: the first
 * front crossed between a and b (its index, *frac the fraction of the way), or -1 when there
 * is none or the step already had its most events; the jump of the reduced gradient at x,
 * just past front f. */
int mli_first_crossing(const ml_model *m, int events, const ml_xvec *a, const ml_xvec *b,
                       double *frac);
void mli_gust_jump(const ml_model *m, const ml_wind_field *f, ml_xvec *x);

/* The copies of ml_step (step.c), which it chooses among: for the compiler's baseline
 * (_base), for AVX2 (_avx2) and for AVX-512 (_wide); the last two built on x86-64 only, each
 * run where the processor has its instructions. */
ml_step_result ml_step_base(const ml_model *m, ml_state *s, const ml_control_source *src);
ml_step_result ml_step_avx2(const ml_model *m, ml_state *s, const ml_control_source *src);
ml_step_result ml_step_wide(const ml_model *m, ml_state *s, const ml_control_source *src);

/* The copies of ml_step_batch (batch.c), which it chooses among: eight lanes for the
 * compiler's baseline (_base) and for AVX-512 (_wide), four for AVX2 (_avx2), the last two
 * built on x86-64 only and run where the processor has their instructions; two lanes
 * (_pair). For the tests of each. */
typedef void mli_step_batch_fn(const ml_model *m, int n, ml_state *const s[],
                               const ml_control_source *const src[], ml_step_result res[]);
mli_step_batch_fn ml_step_batch_base, ml_step_batch_avx2, ml_step_batch_wide, ml_step_batch_pair;

/* Which of the x86-64 copies of the step, the batch and the tangent flights (built where
 * ML_STEP_AVX512, ML_BATCH_AVX512, ML_TANGENT_AVX512) this processor runs: the widest. */
typedef enum { MLI_COPY_BASE, MLI_COPY_AVX2, MLI_COPY_AVX512 } mli_copy;
static inline mli_copy mli_widest_copy(void) {
#if defined(__x86_64__)
  if (__builtin_cpu_supports("avx512f")) return MLI_COPY_AVX512;
  if (__builtin_cpu_supports("avx2")) return MLI_COPY_AVX2;
#endif
  return MLI_COPY_BASE;
}

/* fmax(lo, fmin(hi, v)) to the bit for lo < hi (NaN gives hi, as there), without the two
 * calls into libm: a tie returns a value equal to the bound, which is the bound's value. */
static inline double mli_clamp(double v, double lo, double hi) {
  return v > lo ? (v < hi ? v : hi) : (v != v ? hi : lo);
}

/* Before a loop over a few components (a 3-vector, a coefficient record): unrolled whole
 * before GCC's loop vectorizer sees it. Left a loop, a 3-trip loop becomes one two-lane
 * vector and a scalar remainder, whose loads and stores of mixed widths cost the step about a
 * sixth of its time (tried: bench_step); unrolled, the straight-line (SLP) vectorizer packs
 * what pays. The same operations in the same order: the same bits. */
#define MLI_UNROLL _Pragma("GCC unroll 8")

/* the step's inline parts (spline_eval.h, stages.h, wind_eval.h): inlined always, so the
 * stages run them without calls among their own operations */
#define MLI_INLINE static inline __attribute__((always_inline))

/* a x b into out (which may be a or b) for elements of type T with * and -: the one formula of
 * mlu_cross (doubles) and of the batch's cross_v (a vector of lanes), so a lane's bits are the
 * single step's. */
#define MLI_CROSS(T, a, b, out)                                                                    \
  do {                                                                                             \
    const T mli_cross_x_ = (a)[1] * (b)[2] - (a)[2] * (b)[1];                                      \
    const T mli_cross_y_ = (a)[2] * (b)[0] - (a)[0] * (b)[2];                                      \
    const T mli_cross_z_ = (a)[0] * (b)[1] - (a)[1] * (b)[0];                                      \
    (out)[0] = mli_cross_x_;                                                                       \
    (out)[1] = mli_cross_y_;                                                                       \
    (out)[2] = mli_cross_z_;                                                                       \
  } while (0)

/* The flight angles of s as ml_derive reports them, to the bit, without the other readouts
 * (for the optimizer's path samples and final values). */
typedef struct mli_angles {
  double V, alpha, beta, phi, theta, psi, h; /* m/s, rad (psi continuous), m */
} mli_angles;
void mli_flight_angles(const ml_model *m, const ml_state *s, mli_angles *a);
/* The same, and the kinematics and wind stage they come from into e (its kinematic and wind
 * fields only: L, w, grad, Lw, v_r, v_earth, V, h, alpha, beta), as mli_deriv_eval finds them. */
void mli_flight_angles_eval(const ml_model *m, const ml_state *s, mli_angles *a, mli_eval *e);

/* Tangent-linear flights (tangent.c): a flight flown as ml_step flies it (the same bits) that
 * carries the derivatives of its state with respect to MLT_W directions in the node values
 * of its spline-node law, lane by lane, for the optimizer's exact gradients. */
enum { MLT_W = 16 };
typedef double mlt_v __attribute__((vector_size(MLT_W * sizeof(double))));
typedef struct mlt_x { /* the tangent of an ml_xvec without its work integrals */
  mlt_v v[3], omega[3], r[3], quat[4], G[3][3];
} mlt_x;
/* The directions: lane j moves node node[j] of control ctl[j] (0 de, 1 da, 2 dr; -1: an
 * unused lane) by scale[j] deg per unit; and the law's spline basis: the node values'
 * weights c[i][k] in GSL's cspline coefficient c_i (half the second derivative at t_i). */
typedef struct mlt_dirs {
  int ctl[MLT_W], node[MLT_W];
  double scale[MLT_W];
  int n;
  double t[ML_LAW_MAX_NODES], c[ML_LAW_MAX_NODES][ML_LAW_MAX_NODES];
  /* on interval i, node k's linear and cubic coefficients b[i][k], dd[i][k] (GSL's b and d;
   * c[i][k] is its quadratic one), worked out once, not at every stage */
  double b[ML_LAW_MAX_NODES][ML_LAW_MAX_NODES], dd[ML_LAW_MAX_NODES][ML_LAW_MAX_NODES];
} mlt_dirs;
/* The basis of law's node times into D (ctl, node, scale untouched); 0 or -1 (memory). */
int mlt_dirs_basis(mlt_dirs *D, const ml_spline_law *law);
/* One step of s under law (ml_step's step, to the bit) and of its tangent ds. */
ml_step_result mlt_step(const ml_model *m, ml_state *s, const ml_spline_law *law, const mlt_dirs *D,
                        mlt_x *ds);
/* mlt_step's copies (tangent.c), which it chooses among as ml_step does: for the compiler's
 * baseline (_base), for AVX2 (_avx2) and for AVX-512 (_wide). For the tests of each. */
typedef ml_step_result mlt_step_fn(const ml_model *m, ml_state *s, const ml_spline_law *law,
                                   const mlt_dirs *D, mlt_x *ds);
mlt_step_fn mlt_step_base, mlt_step_avx2, mlt_step_wide;
/* The flight angles of s (mli_flight_angles' bits) and their tangents, rad, m/s, m. */
typedef struct mlt_angles {
  mlt_v V, alpha, beta, phi, theta, psi, h;
} mlt_angles;
void mlt_flight_angles(const ml_model *m, const ml_state *s, const mlt_x *ds, mli_angles *a,
                       mlt_angles *da);

/* Control laws as text (controls.c: tables; control_spline.c: spline nodes): a header row
 * naming the columns t_s, de_deg, da_deg, dr_deg (in any order, among others), then rows.
 * mli_law_header reads the header row's fields f[0 .. nf - 1] (the first max of them looked at)
 * into h; a missing column is an error at source:line. mli_law_values: the four numbers of a
 * row, t_s first, from the columns the header named. */
typedef struct mli_law_header {
  int seen;   /* the header row has been read */
  int ncols;  /* the fields it has */
  int col[4]; /* the field of t_s, de_deg, da_deg, dr_deg */
} mli_law_header;
ml_status mli_law_header_read(mli_law_header *h, char *const *f, int nf, int max,
                              const char *source, int line, ml_error *err);
ml_status mli_law_values(const mli_law_header *h, char *const *f, double v[4], const char *source,
                         int line, ml_error *err);

/* ML_OK where ac has its planform (root and tip chords), else ML_EINPUT with "NAME: WHAT needs
 * the wing's planform: give root_chord_m and tip_chord_m in the aircraft file". */
ml_status mli_need_planform(const ml_aircraft *ac, const char *what, ml_error *err);

/* The wing's part of the rotary derivatives (rotary.c) of ac's planform (span, root and tip
 * chords) at body alpha (rad) carrying CL, with profile drag coefficient cd0; the lattice's
 * lift slope in *CL_alpha (if not NULL). For tests against closed forms. */
ml_status mli_rotary_wing(const ml_aircraft *ac, double alpha, double CL, double cd0,
                          double out[ML_NRD], double *CL_alpha, ml_error *err);

#endif
