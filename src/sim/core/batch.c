/* batch.c: independent flights of one model advanced together (ml_step_batch).
 *
 * The flights of a group (ML_BATCH_LANES of them) are laid out as a structure of arrays in
 * GCC vector types, one lane per flight, and every product, sum, quotient and square root of
 * the equations of motion is done for the whole group at once, in the order and association
 * of dynamics.c, aero.c, rotary.c and step.c. These operations are correctly rounded whether a
 * lane or a lone double does them (and -ffp-contract=off keeps them unfused), so each flight
 * gets the bits ml_step gives it alone. Lane by lane too: the angles of attack and sideslip
 * and the heading (vmath.h's atan2, the single step's), the table spline's cell lookup, its
 * Hermite weights and sums (loaded once when all lanes are in one cell; else each lane's patch
 * rows summed in a register and transposed into the lanes in the AVX-512 and AVX2 copies, the
 * entries gathered per lane in the others), the control increments, the rotary damping and the
 * geometry's rotary derivatives, and the end of the step (the quaternion's renormalization,
 * the heading, the finiteness test), the ISA density (atmosphere_lanes.h, the single step's),
 * the wind bands' (their sines: vmath.h's, the single step's), fronts' and thermals' tests
 * and sums (the thermals' exponentials: vmath.h's, the single step's). What stays per
 * flight: the gradient and random fields (libm's, as ml_wind_field_add calls them), the control
 * laws, the envelope's extension beyond the data (ml_aero_coefficients, for a lane that leaves it,
 * the damping added lane-wise after it), and a step that crosses a sharp-edged gust front, which
 * ml_step flies again alone (it splits the step at the front). The AVX-512 copy moves the
 * flights' vectors into the lanes and back by 8 x 8 transposes, the AVX2 copy by 4 x 4 ones.
 *
 * tests/sim/test_batch.c checks the bits against ml_step over the scenarios, with and
 * without control laws, in each copy of this file. A change to the equations in dynamics.c,
 * aero.c, rotary.c or step.c must be made here too: that test fails until it is. */
#include <immintrin.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "gradient_flush.h"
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

/* The file is compiled four times, each copy with its entry point: ml_step_batch_base here
 * (eight lanes, the compiler's x86-64 baseline: four SSE2 registers a vector),
 * ml_step_batch_wide (batch_avx512.c: eight lanes in one AVX-512 register),
 * ml_step_batch_avx2 (batch_avx2.c: four lanes in one AVX2 register; eight, in two, spill
 * most of the stages' vectors to memory and are slower than the single flight) and
 * ml_step_batch_pair (batch_pair.c: two lanes, one SSE2 register, for groups of one or two
 * flights, where more lanes would mostly fly copies). ml_step_batch chooses among them. */
#ifdef MLB_WIDE
#define MLB_FN(name) name##_wide
#elif defined(MLB_AVX2)
#define MLB_FN(name) name##_avx2
#elif defined(MLB_PAIR)
#define MLB_FN(name) name##_pair
#else
#define MLB_FN(name) name##_base
#endif
#ifndef MLB_LANES
#define MLB_LANES ML_BATCH_LANES
#endif

/* the lanes' functions are this file's own: their vector arguments' ABI (which AVX-512
 * changes) concerns no caller outside it */
#pragma GCC diagnostic ignored "-Wpsabi"

enum { W = MLB_LANES };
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
  vm outside; /* the lanes beyond the data */
  vd F_A[3], Q[3];
  vd F_wind[3], F_hat[3], F_m[3], Mv[3], munk[3], P_artefact;
  int gyro_M;
  vd MTv[3], vdot[3], omdot[3], Jom[3];
} beval;

/* one stage's controls, clipped, lane-wise */
typedef struct bctl {
  vd de, da, dr;
} bctl;

/* a vector from W doubles (built in registers where the compiler can: writing lanes of a
 * vector in memory one by one and then reading it whole stalls the loads) */
static inline vd load_v(const double a[W]) {
  vd r;
  memcpy(&r, a, sizeof r);
  return r;
}

static inline vd splat(double a) {
  return a - (vd){0}; /* (a - 0 keeps a zero's sign; a broadcast, not W stores and a load) */
}

/* the elementary functions lane by lane, those of the single step (vmath.h) */
#define VM_D vd
#define VM_I vm
#include "vmath.h"

#include "atmosphere_lanes.h"

/* sqrt lane-wise by the processor's vector square root: correctly rounded as libm's sqrt is
 * (IEEE 754), so the bits of each lane are those of sqrt on its double */
static inline vd sqrt_v(vd a) {
#if defined(__AVX512F__)
  if (W == 8) {
    __m512d r = _mm512_sqrt_pd((__m512d)a);
    return (vd)r;
  }
#elif defined(__AVX__)
  if (W == 4) {
    double v[4];
    memcpy(v, &a, sizeof v);
    __m256d r = _mm256_sqrt_pd(_mm256_loadu_pd(v));
    memcpy(&a, &r, sizeof a);
    return a;
  }
#endif
  double r[W];
  memcpy(r, &a, sizeof r);
  for (int l = 0; l < W; l += 2) _mm_storeu_pd(r + l, _mm_sqrt_pd(_mm_loadu_pd(r + l)));
  return load_v(r);
}

/* mathu.c's helpers, lane-wise, the same operations in the same order */
static inline vd dot_v(const vd a[3], const vd b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline void cross_v(const vd a[3], const vd b[3], vd out[3]) { MLI_CROSS(vd, a, b, out); }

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

/* some lane of mask is set (one test of the register where the copy has it: the loop over
 * the lanes compiles to an extraction and an OR a lane) */
static inline int any_v(vm mask) {
#if defined(MLB_WIDE) && defined(__AVX512F__) /* eight lanes */
  return _mm512_test_epi64_mask((__m512i)mask, (__m512i)mask) != 0;
#elif defined(MLB_AVX2) /* four lanes */
  return !_mm256_testz_si256((__m256i)mask, (__m256i)mask);
#else
  int64_t a = 0;
  for (int l = 0; l < W; l++) a |= mask[l];
  return a != 0;
#endif
}

/* ml_wind_field_add of a sin^2 band for the lanes inside it (the others add nothing there) */
static void b_wind_sin2(const ml_wind_field *f, const bvec *x, beval *e) {
  const vd s = x->r[f->axis] - f->start_m;
  const double H = f->width_m;
  const vm in = (vm)(s >= 0.0) & (vm)(s <= H);
  if (!any_v(in)) return;
  const vd a = M_PI * s / H, sa = mlv_sin(a), s2a = mlv_sin(2.0 * a);
  e->w[2] = mlv_select(in, e->w[2] - f->amplitude_mps * sa * sa, e->w[2]);
  vd *g = &e->grad[2][f->axis];
  *g = mlv_select(in, *g - f->amplitude_mps * (M_PI / H) * s2a, *g);
}

/* ml_wind_field_add of a thermal for the lanes within six radii of it */
static void b_wind_thermal(const ml_wind_field *f, const bvec *x, beval *e) {
  const vd dx = x->r[0] - f->center_m[0], dy = x->r[1] - f->center_m[1];
  const double R2 = f->radius_m * f->radius_m;
  const vd d2 = dx * dx + dy * dy;
  const vm in = ~(vm)(d2 > 36.0 * R2); /* (a NaN too, as there) */
  if (!any_v(in)) return;
  /* (the lanes beyond take e^0, in the exponential's domain, and keep their sums) */
  const vd U = f->core_mps * mlv_exp(mlv_select(in, -d2 / R2, splat(0.0)));
  e->w[2] = mlv_select(in, e->w[2] - U, e->w[2]);
  vd *g = e->grad[2];
  g[0] = mlv_select(in, g[0] + U * 2.0 * dx / R2, g[0]);
  g[1] = mlv_select(in, g[1] + U * 2.0 * dy / R2, g[1]);
}

/* ml_wind_field_add itself, lane by lane */
static void b_wind_lanes(const ml_wind_field *f, const bvec *x, beval *e) {
  for (int l = 0; l < W; l++) {
    double r[3] = {x->r[0][l], x->r[1][l], x->r[2][l]}, w[3], g[3][3];
    for (int i = 0; i < 3; i++) {
      w[i] = e->w[i][l];
      for (int j = 0; j < 3; j++) g[i][j] = e->grad[i][j][l];
    }
    ml_wind_field_add(f, r, w, g);
    for (int i = 0; i < 3; i++) {
      e->w[i][l] = w[i];
      for (int j = 0; j < 3; j++) e->grad[i][j][l] = g[i][j];
    }
  }
}

/* ml_wind_at, the wind and its gradient at each flight's c.g.: from +0, the fields in the
 * model's order, each lane's sums those of ml_wind_field_add (wind.c) in its order; the bands,
 * fronts and thermals lane-wise, a field no lane is inside for one vector test */
static void b_wind(const ml_model *m, const bvec *x, beval *e) {
  zero3(e->w);
  for (int i = 0; i < 3; i++) zero3(e->grad[i]);
  for (int k = 0; k < m->n_wind; k++) {
    const ml_wind_field *f = &m->wind[k];
    switch (f->kind) {
    case ML_WIND_CALM:
      break;
    case ML_WIND_UNIFORM:
      for (int i = 0; i < 3; i++) e->w[i] += f->wind_ned[i];
      break;
    case ML_WIND_SIN2:
      b_wind_sin2(f, x, e);
      break;
    case ML_WIND_SHARP: {
      const vm in = (vm)(x->r[f->axis] >= f->start_m);
      e->w[2] = mlv_select(in, e->w[2] - f->amplitude_mps, e->w[2]);
      break;
    }
    case ML_WIND_THERMAL:
      b_wind_thermal(f, x, e);
      break;
    default:
      b_wind_lanes(f, x, e);
    }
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
  if (m->rho_fixed > 0.0) {
    e->rho = splat(m->rho_fixed);
  } else { /* ml_isa_density: the troposphere lane-wise, a lane above it alone */
    const vd h = -x->r[2];
    e->rho = mlv_isa_troposphere_density(h);
    const vm above = (vm)(h > MLI_ISA_H_TOP);
    if (any_v(above))
      for (int l = 0; l < W; l++)
        if (above[l]) e->rho[l] = ml_isa_density(h[l]);
  }
  e->qbar = 0.5 * e->rho * e->V * e->V;
}

/* ------------------------------------------------------------------ the coefficients */

/* locate of aero.c, lane-wise: the cell index (as a double) and local coordinate in [0, 1]
 * of x on the uniform grid x0 + h k (n nodes), clamped; out: x was beyond an edge */
static inline vd locate_v(vd x, double x0, double h, double inv_h, int n, vd *t, vm *out) {
  const double tol = 1e-9, lo = x0, hi = x0 + h * (n - 1);
  const vm below = ~(vm)(x >= lo), above = ~below & (vm)(x > hi);
  *out |= (below & ~(vm)(x >= lo - tol)) | (above & (vm)(x > hi + tol));
  x = mlv_select(below, splat(lo), mlv_select(above, splat(hi), x));
  const vd u = (x - x0) * inv_h; /* >= 0: the integer part is u rounded down */
  vd i = (u + 0x1.8p52) - 0x1.8p52;
  i = mlv_select((vm)(i > u), i - 1.0, i);
  i = mlv_select((vm)(i > n - 2), splat(n - 2), i);
  *t = u - i;
  return i;
}

/* the lanes of p[off[l] + k] */
static inline vd gather(const double *p, const int off[W], int k) {
  double r[W];
  for (int l = 0; l < W; l++) r[l] = p[off[l] + k];
  return load_v(r);
}

#if defined(__AVX512F__) && !defined(MLB_PAIR)
#define MLB_TRANSPOSE 1 /* the AVX-512 copy's moves between flights and lanes, below */

/* out[k][l] = a[l][k] for 8 x 8 doubles: three rounds of permutes (pairs, quads, halves) */
static inline void transpose8(const __m512d a[8], __m512d out[8]) {
  __m512d t[8], u[8];
  for (int l = 0; l < 8; l += 2) {
    t[l] = _mm512_unpacklo_pd(a[l], a[l + 1]);     /* columns 0 2 4 6 of rows l, l + 1 */
    t[l + 1] = _mm512_unpackhi_pd(a[l], a[l + 1]); /* 1 3 5 7 */
  }
  const __m512i lo2 = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0);
  const __m512i hi2 = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
  for (int g = 0; g < 8; g += 4) {
    u[g] = _mm512_permutex2var_pd(t[g], lo2, t[g + 2]);         /* columns 0 | 4 */
    u[g + 1] = _mm512_permutex2var_pd(t[g + 1], lo2, t[g + 3]); /* 1 | 5 */
    u[g + 2] = _mm512_permutex2var_pd(t[g], hi2, t[g + 2]);     /* 2 | 6 */
    u[g + 3] = _mm512_permutex2var_pd(t[g + 1], hi2, t[g + 3]); /* 3 | 7 */
  }
  const __m512i lo4 = _mm512_set_epi64(11, 10, 9, 8, 3, 2, 1, 0);
  const __m512i hi4 = _mm512_set_epi64(15, 14, 13, 12, 7, 6, 5, 4);
  for (int k = 0; k < 4; k++) {
    out[k] = _mm512_permutex2var_pd(u[k], lo4, u[4 + k]);
    out[4 + k] = _mm512_permutex2var_pd(u[k], hi4, u[4 + k]);
  }
}

/* The patch sums of lanes in different cells: for each lane its patch's rows (the ML_NCOEF
 * coefficients of an entry, one register) times the entry's weight, from 0 in aero.c's
 * order; then the lanes' sums transposed into each coefficient's lanes. Fewer loads than
 * gathering each coefficient's lanes for each entry. */
static void combine_by_lane(const double *base, const int off[W], const vd w[16],
                            vd coef[ML_NCOEF]) {
  _Static_assert((int)ML_NCOEF <= 8 && W == 8, "a patch row in a register");
  double wq[16][W];
  memcpy(wq, w, sizeof wq);
  __m512d a[W], c[W];
  for (int l = 0; l < W; l++) {
    const double *p = base + off[l];
    a[l] = _mm512_setzero_pd();
    for (int q = 0; q < 16; q++) {
      const __m512d row = _mm512_maskz_loadu_pd((1 << ML_NCOEF) - 1, p + q * ML_NCOEF);
      a[l] = _mm512_add_pd(a[l], _mm512_mul_pd(row, _mm512_set1_pd(wq[q][l])));
    }
  }
  transpose8(a, c);
  for (int k = 0; k < ML_NCOEF; k++) coef[k] = (vd)c[k];
}
#elif defined(__AVX2__) && !defined(MLB_PAIR)
#define MLB_BY_LANE 1

/* out[k][l] = a[l][k] for 4 x 4 doubles: pairs, then halves */
static inline void transpose4(const __m256d a[4], __m256d out[4]) {
  const __m256d t0 = _mm256_unpacklo_pd(a[0], a[1]); /* rows 0, 1 of columns 0 | 2 */
  const __m256d t1 = _mm256_unpackhi_pd(a[0], a[1]); /* 1 | 3 */
  const __m256d t2 = _mm256_unpacklo_pd(a[2], a[3]); /* rows 2, 3 of columns 0 | 2 */
  const __m256d t3 = _mm256_unpackhi_pd(a[2], a[3]); /* 1 | 3 */
  out[0] = _mm256_permute2f128_pd(t0, t2, 0x20);
  out[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
  out[2] = _mm256_permute2f128_pd(t0, t2, 0x31);
  out[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
}

/* combine_by_lane of the AVX-512 copy in four AVX2 lanes: each lane's patch rows (their
 * first four coefficients in one register, the other two in a half) times the entry's weight,
 * summed from 0 in aero.c's order, then a 4 x 4 transpose of the first four and the pairs of
 * the other two into the coefficients' lanes. A row is three loads where its six entries
 * gathered lane by lane were six loads and the inserts of each. */
static void combine_by_lane(const double *base, const int off[W], const vd w[16],
                            vd coef[ML_NCOEF]) {
  _Static_assert((int)ML_NCOEF == 6 && W == 4, "a patch row in a register and a half");
  const double(*wq)[W] = (const double(*)[W])w;
  __m256d lo[W];
  __m128d hi[W];
  for (int l = 0; l < W; l++) {
    const double *p = base + off[l];
    __m256d a = _mm256_setzero_pd();
    __m128d b = _mm_setzero_pd();
    for (int q = 0; q < 16; q++) {
      const __m256d wt = _mm256_broadcast_sd(&wq[q][l]);
      a = _mm256_add_pd(a, _mm256_mul_pd(_mm256_loadu_pd(p + q * ML_NCOEF), wt));
      b = _mm_add_pd(b, _mm_mul_pd(_mm_loadu_pd(p + q * ML_NCOEF + 4), _mm256_castpd256_pd128(wt)));
    }
    lo[l] = a;
    hi[l] = b;
  }
  __m256d c[4];
  transpose4(lo, c);
  for (int k = 0; k < 4; k++) coef[k] = (vd)c[k];
  coef[4] = (vd)_mm256_set_m128d(_mm_unpacklo_pd(hi[2], hi[3]), _mm_unpacklo_pd(hi[0], hi[1]));
  coef[5] = (vd)_mm256_set_m128d(_mm_unpackhi_pd(hi[2], hi[3]), _mm_unpackhi_pd(hi[0], hi[1]));
}
#endif

/* ml_aero_eval of aero.c for each lane: the cell's Hermite weights, then for each
 * coefficient the sum over the 16 patch entries in aero.c's order (from 0) */
static void b_aero_eval(const ml_aero_table *t, vd alpha_deg, vd beta_deg, vd coef[ML_NCOEF],
                        vm *outside) {
  vd ta, tb;
  vd i = locate_v(alpha_deg, t->alpha_deg[0], t->d_alpha, t->inv_d_alpha, ML_AERO_NA, &ta, outside);
  vd j = locate_v(beta_deg, t->beta_deg[0], t->d_beta, t->inv_d_beta, ML_AERO_NB, &tb, outside);
  vd a0[2], a1[2], b0[2], b1[2], w[16];
  const vd ta2 = ta * ta, ta3 = ta2 * ta, tb2 = tb * tb, tb3 = tb2 * tb;
  a0[0] = 2 * ta3 - 3 * ta2 + 1, a0[1] = -2 * ta3 + 3 * ta2;
  a1[0] = ta3 - 2 * ta2 + ta, a1[1] = ta3 - ta2;
  b0[0] = 2 * tb3 - 3 * tb2 + 1, b0[1] = -2 * tb3 + 3 * tb2;
  b1[0] = tb3 - 2 * tb2 + tb, b1[1] = tb3 - tb2;
  for (int c = 0; c < 4; c++) {
    int mm = c & 1, nn = c >> 1;
    w[c] = a0[mm] * b0[nn];
    w[4 + c] = a1[mm] * b0[nn];
    w[8 + c] = a0[mm] * b1[nn];
    w[12 + c] = a1[mm] * b1[nn];
  }
  const double *base = &t->patch[0][0][0][0];
  int off[W], same = 1;
  for (int l = 0; l < W; l++) {
    off[l] = ((int)i[l] * (ML_AERO_NB - 1) + (int)j[l]) * 16 * ML_NCOEF;
    same &= off[l] == off[0];
  }
  for (int k = 0; k < ML_NCOEF; k++) coef[k] = splat(0.0);
  if (same) { /* one cell for all lanes (flights near each other): no gathers */
    const double(*p)[ML_NCOEF] = t->patch[0][0] + off[0] / ML_NCOEF;
    for (int q = 0; q < 16; q++)
      for (int k = 0; k < ML_NCOEF; k++) coef[k] += p[q][k] * w[q];
    return;
  }
#if defined(MLB_TRANSPOSE) || defined(MLB_BY_LANE)
  combine_by_lane(base, off, w, coef);
#else
  for (int q = 0; q < 16; q++)
    for (int k = 0; k < ML_NCOEF; k++) coef[k] += gather(base, off, q * ML_NCOEF + k) * w[q];
#endif
}

/* spline_at and ml_rotary_eval of rotary.c lane-wise (the geometry's derivatives), d[k] */
static void b_rotary_eval(const ml_aircraft *ac, vd alpha, vd d[ML_NRD]) {
  const ml_rotary *rt = &ac->rotary;
  const double lo = rt->alpha_deg[0], hi = rt->alpha_deg[ML_RD_NA - 1];
  const vd a = alpha * (180.0 / M_PI);
  const vm inside = (vm)(a >= lo) & (vm)(a <= hi);
  const vd edge = mlv_select((vm)(a > hi), splat(hi), splat(lo));
  const vd at = mlv_select(inside, a, edge);
  const double h = rt->alpha_deg[1] - rt->alpha_deg[0];
  const vd u = (at - lo) * rt->inv_step; /* in [0, NA - 1] */
  vd i = (u + 0x1.8p52) - 0x1.8p52;
  i = mlv_select((vm)(i > u), i - 1.0, i);
  i = mlv_select((vm)(i > ML_RD_NA - 2), splat(ML_RD_NA - 2), i);
  const vd t = u - i, t2 = t * t, t3 = t2 * t;
  const vd h00 = 2 * t3 - 3 * t2 + 1, h01 = -2 * t3 + 3 * t2, h10 = t3 - 2 * t2 + t, h11 = t3 - t2;
  int off[W], same = 1;
  for (int l = 0; l < W; l++) {
    off[l] = (int)i[l];
    same &= off[l] == off[0];
  }
  /* beyond the data the edge's values fade into the zero-lift ones (no lane beyond: no fade
   * to work out, the select would take every lane's dk) */
  const int all_inside = !any_v(~inside);
  if (same && all_inside) { /* the flights' one cell, inside the data: the loop without tests */
    const int c0 = off[0];
    MLI_UNROLL
    for (int k = 0; k < ML_NRD; k++)
      d[k] = h00 * splat(rt->total[k][c0]) + h01 * splat(rt->total[k][c0 + 1]) +
             h * (h10 * splat(rt->slope[k][c0]) + h11 * splat(rt->slope[k][c0 + 1]));
    return;
  }
  vd sm = splat(0.0);
  if (!all_inside) {
    const double bw = ac->envelope.blend_deg;
    const vd dist = mlv_abs(a - edge);
    vd f = bw > 0.0 ? dist / bw : splat(1.0);
    f = mlv_select((vm)(f < 1.0), f, splat(1.0)); /* fmin(1, f), NaN too */
    sm = f * f * (3.0 - 2.0 * f);
  }
  for (int k = 0; k < ML_NRD; k++) {
    vd y0, y1, s0, s1;
    if (same) { /* one cell for all lanes: its nodes loaded once */
      y0 = splat(rt->total[k][off[0]]), y1 = splat(rt->total[k][off[0] + 1]);
      s0 = splat(rt->slope[k][off[0]]), s1 = splat(rt->slope[k][off[0] + 1]);
    } else {
      y0 = gather(rt->total[k], off, 0), y1 = gather(rt->total[k], off, 1);
      s0 = gather(rt->slope[k], off, 0), s1 = gather(rt->slope[k], off, 1);
    }
    const vd dk = h00 * y0 + h01 * y1 + h * (h10 * s0 + h11 * s1);
    d[k] = all_inside ? dk : mlv_select(inside, dk, (1.0 - sm) * dk + sm * rt->zero_lift[k]);
  }
}

/* add_rotary_damping of dynamics.c where V > 1e-3 (mask) */
static void b_rotary_damping(const ml_aircraft *ac, const vd om[3], vd V, vd alpha, vm mask,
                             vd coef[ML_NCOEF]) {
  const vd ph = om[0] * ac->span_m / (2 * V), qh = om[1] * ac->chord_m / (2 * V),
           rh = om[2] * ac->span_m / (2 * V);
  if (ac->damping_source == ML_DAMPING_CONSTANTS) {
    coef[ML_CL] = mlv_select(mask, coef[ML_CL] + (ac->Clp * ph + ac->Clr * rh), coef[ML_CL]);
    coef[ML_CM] = mlv_select(mask, coef[ML_CM] + ac->Cmq * qh, coef[ML_CM]);
    coef[ML_CN] = mlv_select(mask, coef[ML_CN] + (ac->Cnp * ph + ac->Cnr * rh), coef[ML_CN]);
    return;
  }
  vd d[ML_NRD];
  if (ac->rotary.built) {
    b_rotary_eval(ac, alpha, d);
  } else { /* ml_rotary_eval's constants */
    const double c[ML_NRD] = {ac->Clp, ac->Clr, ac->Cnp, ac->Cnr, ac->Cmq, 0.0, 0.0};
    for (int k = 0; k < ML_NRD; k++) d[k] = splat(c[k]);
  }
  const vd cl = coef[ML_CL] + (d[ML_RD_CLP] * ph + d[ML_RD_CLR] * rh);
  const vd cm = coef[ML_CM] + d[ML_RD_CMQ] * qh;
  const vd cn = coef[ML_CN] + (d[ML_RD_CNP] * ph + d[ML_RD_CNR] * rh);
  const vd cy = coef[ML_CY] + (d[ML_RD_CYP] * ph + d[ML_RD_CYR] * rh);
  coef[ML_CL] = mlv_select(mask, cl, coef[ML_CL]);
  coef[ML_CM] = mlv_select(mask, cm, coef[ML_CM]);
  coef[ML_CN] = mlv_select(mask, cn, coef[ML_CN]);
  coef[ML_CY] = mlv_select(mask, cy, coef[ML_CY]);
}

/* mli_coefficients of dynamics.c lane-wise: the table spline and the control increments of
 * aero.c, the rotary damping; a lane beyond the data takes the envelope's extension
 * (mli_envelope_extension, per flight: ml_aero_coefficients there) in place of the first two,
 * as coefficients of stages.h does, before the damping */
static void b_coefficients(const ml_model *m, const bvec *x, const bctl *ctl, beval *e) {
  const ml_aircraft *ac = &m->ac;
  vm out = {0};
  b_aero_eval(&ac->aero, e->alpha * (180.0 / M_PI), e->beta * (180.0 / M_PI), e->coef, &out);
  const vd vde = ctl->de, vda = ctl->da, vdr = ctl->dr;
  const ml_control_derivs *k = &ac->control;
  vd dC[ML_NCOEF];
  dC[ML_CX] = k->Cx_de2 * vde * vde + k->Cx_dr2 * vdr * vdr + k->Cx_da2 * vda * vda;
  dC[ML_CY] = k->Cy_dr * vdr;
  dC[ML_CZ] = k->Cz_de * vde + k->Cz_dr2 * vdr * vdr + k->Cz_da2 * vda * vda;
  dC[ML_CL] = k->Cl_da * vda + k->Cl_dr * vdr;
  dC[ML_CM] = k->Cm_de * vde + k->Cm_da2 * vda * vda + k->Cm_dr2 * vdr * vdr;
  dC[ML_CN] = k->Cn_da * vda + k->Cn_dr * vdr;
  for (int c = 0; c < ML_NCOEF; c++) e->coef[c] += dC[c];
  e->outside = out;
  for (int l = 0; l < W; l++) {
    if (!out[l]) continue;
    double cl[ML_NCOEF];
    const ml_controls cl_l = {ctl->de[l], ctl->da[l], ctl->dr[l]};
    mli_envelope_extension(ac, e->alpha[l], e->beta[l], cl_l, cl);
    for (int c = 0; c < ML_NCOEF; c++) e->coef[c][l] = cl[c];
  }
  if (ac->damping) b_rotary_damping(ac, x->om, e->V, e->alpha, (vm)(e->V > 1e-3), e->coef);
}

/* stage_aerodynamics: the coefficients, then the loads */
static void b_aerodynamics(const ml_model *m, const bvec *x, const bctl *ctl, beval *e) {
  const ml_aircraft *ac = &m->ac;
  b_coefficients(m, x, ctl, e);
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
  /* G exactly zero in every lane: F^_m is zero, F_m = +0 as zeroed above (b_microlift's) */
  vm g = {0};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) g |= (vm)x->G[i][j];
  if (any_v(g)) b_microlift(m, x, e);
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

/* stage_powers of stages.h for a stage x, e, into dx->work. The single step (step.c's rk4)
 * keeps a record of each stage (mli_power_in) and works out their powers after the last,
 * which shortens its chain of dependent operations; the batch, whose lanes are four such
 * chains, is held up by its operations' count instead, and works out each stage's powers at
 * once from the stage itself (the same operations). */
static void b_powers(const ml_model *m, const bvec *x, const beval *e, bvec *dx) {
  const vd *v = x->v, *om = x->om;
  vd *P = dx->work;
  P[ML_WORK_AERO] = dot_v(e->F_A, v);
  P[ML_WORK_MICROLIFT] = dot_v(e->F_m, v);
  vd P_app = splat(0.0);
  if (m->has_apparent_mass) {
    vd Mvdot[3], om_Mv[3], f[3];
    zero3(om_Mv);
    sym_vec_v(m->ac.apparent_mass, m->apparent_mass_diagonal, e->vdot, Mvdot);
    if (e->gyro_M) cross_v(om, e->Mv, om_Mv);
    for (int i = 0; i < 3; i++) f[i] = e->F_wind[i] - Mvdot[i] - om_Mv[i];
    P_app = dot_v(v, f);
  }
  P[ML_WORK_APPARENT] = P_app;
  vd Qt[3] = {e->Q[0] + e->munk[0], e->Q[1] + e->munk[1], e->Q[2] + e->munk[2]};
  P[ML_WORK_MOMENT] = dot_v(om, Qt);
  P[ML_WORK_ARTEFACT] = e->P_artefact;
  P[ML_WORK_AIR] = dot_v(e->F_A, e->Lw);
  vd dE = P[ML_WORK_AERO] + P[ML_WORK_MICROLIFT] + P_app + P[ML_WORK_MOMENT];
  P[ML_WORK_OUTSIDE] = mlv_select(e->outside, dE, splat(0.0));
}

/* mli_deriv (winds on, no readouts) for a group, its controls clipped; outside[l] |= lane l
 * left the data */
static void b_deriv(const ml_model *m, const bvec *x, const bctl *ctl, int g_rows, bvec *dx,
                    vm *outside) {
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
  for (int i = 0; i < 3; i++) {
    if (!(g_rows & (i < 2 ? MLI_G_ROWS_12 : MLI_G_ROW_3))) continue; /* (a row that stays) */
    for (int j = 0; j < 3; j++) dx->G[i][j] = rate * (e.grad[i][j] - x->G[i][j]);
  }
  *outside |= e.outside;
}

/* bvec's vectors: the first of G, of its third row, of the work integrals */
enum { BX_G = offsetof(bvec, G) / sizeof(vd), BX_G3 = BX_G + 6, BX_WORK = ML_NX - ML_NWORK };

/* out = x + a y but the work integrals (no stage reads them) and G's rows that stay */
static void axpy_v(bvec *out, const bvec *x, double a, const bvec *y, int g_rows) {
  const vd *xv = (const vd *)x, *yv = (const vd *)y;
  vd *o = (vd *)out;
  for (int i = 0; i < BX_G; i++) o[i] = xv[i] + a * yv[i];
  if (g_rows & MLI_G_ROWS_12)
    for (int i = BX_G; i < BX_G3; i++) o[i] = xv[i] + a * yv[i];
  if (g_rows & MLI_G_ROW_3)
    for (int i = BX_G3; i < BX_WORK; i++) o[i] = xv[i] + a * yv[i];
}

/* mli_gradient_rows of the group: the rows that move in some lane */
static int b_gradient_rows(const ml_model *m, const bvec *x) {
  vm b12 = {0}, b3 = {0};
  for (int j = 0; j < 3; j++) {
    b12 |= (vm)x->G[0][j] | (vm)x->G[1][j];
    b3 |= (vm)x->G[2][j];
  }
  return mli_gradient_rows_of_fields(m) | (any_v(b12) ? MLI_G_ROWS_12 : 0) |
         (any_v(b3) ? MLI_G_ROW_3 : 0);
}

/* The controls of the step's four stages (rk4 of step.c: the midpoints share one), clipped
 * (ml_controls_clip, as mli_deriv_step does), and those of the last stage as given. */
typedef struct stage_controls {
  bctl c1, mid, c4;
  ml_controls c4_given[W];
} stage_controls;

/* clip of dynamics.c lane-wise: x held to [-lim, lim] (a NaN kept) */
static inline vd clip_v(vd x, double lim) {
  return mlv_select((vm)(x > lim), splat(lim), mlv_select((vm)(x < -lim), splat(-lim), x));
}

/* ml_controls_clip of the lanes' controls c */
static void b_clip(const ml_aircraft *ac, const ml_controls c[W], bctl *ctl) {
  vd de, da, dr; /* (built in registers) */
  for (int l = 0; l < W; l++) de[l] = c[l].de, da[l] = c[l].da, dr[l] = c[l].dr;
  ctl->de = clip_v(de, ac->de_max_deg);
  ctl->da = clip_v(da, ac->da_max_deg);
  ctl->dr = clip_v(dr, ac->dr_max_deg);
}

/* rk4 of step.c over a whole step h for a group */
static void b_rk4(const ml_model *m, const bvec *x, double h, const stage_controls *sc, bvec *out,
                  vm *outside) {
  bvec y, k1, k2, k3, k4;
  /* G's rows that stay keep x's +0 in the stages' states and at the end (rk4 of step.c) */
  const int g = b_gradient_rows(m, x);
  if (g != MLI_G_ROWS_ALL) {
    memcpy(y.G, x->G, sizeof y.G);
    memcpy(out->G, x->G, sizeof out->G);
  }
  b_deriv(m, x, &sc->c1, g, &k1, outside);
  axpy_v(&y, x, 0.5 * h, &k1, g);
  b_deriv(m, &y, &sc->mid, g, &k2, outside);
  axpy_v(&y, x, 0.5 * h, &k2, g);
  b_deriv(m, &y, &sc->mid, g, &k3, outside);
  axpy_v(&y, x, h, &k3, g);
  b_deriv(m, &y, &sc->c4, g, &k4, outside);
  const vd *y0 = (const vd *)x, *a = (const vd *)&k1, *b = (const vd *)&k2, *c = (const vd *)&k3,
           *d = (const vd *)&k4;
  vd *o = (vd *)out;
#define RK4_SUM(from, to)                                                                          \
  for (int i = (from); i < (to); i++)                                                              \
    o[i] = y0[i] + (h / 6.0) * (a[i] + 2.0 * b[i] + 2.0 * c[i] + d[i]);
  RK4_SUM(0, BX_G)
  if (g & MLI_G_ROWS_12) RK4_SUM(BX_G, BX_G3)
  if (g & MLI_G_ROW_3) RK4_SUM(BX_G3, BX_WORK)
  RK4_SUM(BX_WORK, ML_NX)
#undef RK4_SUM
}

/* floor(x) lane-wise, exact (x itself where |x| >= 2^52, where every double is whole) */
static inline vd floor_v(vd x) {
  vd r = (x + 0x1.8p52) - 0x1.8p52;
  r = mlv_select((vm)(r > x), r - 1.0, r);
  return mlv_select((vm)(mlv_abs(x) < 0x1p52), r, x);
}

/* What mli_step_finish of step.c computes from the integrated vector, lane-wise: the
 * renormalized quaternion and G's flush (into x1: gradient_flush.h's, in the lanes whose G has
 * an entry other than +0), the continuous heading (psi_ref: the flights' headings before the
 * step) and whether the new vector is finite. */
static void b_finish(bvec *x1, const double psi_ref[W], double psi[W], int finite[W]) {
  vd *q = x1->q;
  const vd qn = sqrt_v(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  const vm pos = (vm)(qn > 0.0);
  for (int i = 0; i < 4; i++) q[i] = mlv_select(pos, q[i] / qn, q[i]);
  vm nonzero = {0};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) nonzero |= (vm)x1->G[i][j];
  nonzero = (vm)(nonzero != 0);
  if (any_v(nonzero))
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) {
        const vm tiny = nonzero & (vm)(mlv_abs(x1->G[i][j]) < ML_G_FLUSH_PER_S);
        x1->G[i][j] = mlv_select(tiny, splat(0.0), x1->G[i][j]);
      }
  const vd p = mlv_atan2(2 * (q[1] * q[2] + q[0] * q[3]),
                         q[0] * q[0] + q[1] * q[1] - q[2] * q[2] - q[3] * q[3]);
  const double two_pi = 2.0 * M_PI;
  const vd ref = load_v(psi_ref), cont = p + two_pi * floor_v((ref - p) / two_pi + 0.5);
  vm bad = {0};
  for (int k = 0; k < ML_NX; k++) {
    const vd y = ((const vd *)x1)[k];
    bad |= ~(vm)(mlv_abs(y) < __builtin_inf()); /* inf or NaN */
  }
  for (int l = 0; l < W; l++) psi[l] = cont[l], finite[l] = !bad[l];
}

/* The end of the step for flight s of lane l (mli_step_finish's, with b_finish's parts: its
 * new vector, G flushed, is in s->x already). */
static ml_step_result finish_flight(ml_state *s, const ml_control_source *src, double t_end,
                                    double psi, int finite, int outside, const ml_controls *c_end) {
  s->steps++;
  s->t = t_end;
  if (src && src->at) s->ctl = !src->left ? *c_end : src->at(src->law, s->t);
  s->out_of_table = outside;
  s->psi_cont = psi;
  if (!finite) return ML_STEP_NONFINITE;
  if (-s->x.r[2] <= 0.0) return ML_STEP_GROUND;
  return ML_STEP_OK;
}

/* The lanes whose step from x to x1 crosses a sharp-gust front (first_crossing of step.c) */
static vm lanes_crossing_fronts(const ml_model *m, const bvec *x, const bvec *x1) {
  vm cross = {0};
  for (int k = 0; k < m->n_wind; k++) {
    const ml_wind_field *f = &m->wind[k];
    if (f->kind != ML_WIND_SHARP) continue;
    const vd da = x->r[f->axis] - f->start_m, db = x1->r[f->axis] - f->start_m;
    cross |= (vm)(da < 0.0) ^ (vm)(db < 0.0);
  }
  return cross;
}

/* the lanes of x from the flights' vectors xs[l] */
static void lanes_from_flights(const double *const xs[W], bvec *x) {
#ifdef MLB_TRANSPOSE
  for (int k0 = 0; k0 < ML_NX; k0 += 8) { /* eight blocks of 8 x 8, transposed */
    const __mmask8 mk = (__mmask8)(ML_NX - k0 >= 8 ? 0xff : (1 << (ML_NX - k0)) - 1);
    __m512d a[8], c[8];
    for (int l = 0; l < 8; l++) a[l] = _mm512_maskz_loadu_pd(mk, xs[l] + k0);
    transpose8(a, c);
    for (int k = k0; k < ML_NX && k < k0 + 8; k++) ((vd *)x)[k] = (vd)c[k - k0];
  }
#else
  int k0 = 0;
#ifdef MLB_BY_LANE
  for (; k0 + 4 <= ML_NX; k0 += 4) { /* blocks of 4 x 4, transposed */
    __m256d a[4], c[4];
    for (int l = 0; l < 4; l++) a[l] = _mm256_loadu_pd(xs[l] + k0);
    transpose4(a, c);
    for (int j = 0; j < 4; j++) ((vd *)x)[k0 + j] = (vd)c[j];
  }
#endif
  for (int k = k0; k < ML_NX; k++) { /* each vector built whole, then stored */
    vd v;
    for (int l = 0; l < W; l++) v[l] = xs[l][k];
    ((vd *)x)[k] = v;
  }
#endif
}

/* each lane's vector of x into its flight's, dst[l][k] = x[k][l] (ML_NX doubles each) */
static void flights_from_lanes(const bvec *x, double *const dst[W]) {
#ifdef MLB_TRANSPOSE
  for (int k0 = 0; k0 < ML_NX; k0 += 8) {
    const __mmask8 mk = (__mmask8)(ML_NX - k0 >= 8 ? 0xff : (1 << (ML_NX - k0)) - 1);
    __m512d a[8], c[8];
    for (int j = 0; j < 8; j++)
      a[j] = k0 + j < ML_NX ? (__m512d)((const vd *)x)[k0 + j] : _mm512_setzero_pd();
    transpose8(a, c);
    for (int l = 0; l < 8; l++) _mm512_mask_storeu_pd(dst[l] + k0, mk, c[l]);
  }
#else
  int k0 = 0;
#ifdef MLB_BY_LANE
  for (; k0 + 4 <= ML_NX; k0 += 4) {
    __m256d a[4], c[4];
    for (int j = 0; j < 4; j++) a[j] = (__m256d)((const vd *)x)[k0 + j];
    transpose4(a, c);
    for (int l = 0; l < 4; l++) _mm256_storeu_pd(dst[l] + k0, c[l]);
  }
#endif
  for (int k = k0; k < ML_NX; k++)
    for (int l = 0; l < W; l++) dst[l][k] = ((const vd *)x)[k][l];
#endif
}

/* One group of n <= W flights (the lanes past n fly copies of the first). */
static void step_group(const ml_model *m, int n, ml_state *const s[],
                       const ml_control_source *const src[], ml_step_result res[]) {
  const double h = m->step_s;
  bvec x, x1;
  stage_controls sc;
  ml_controls c1[W], mid[W];
  double psi_ref[W], t_end[W];
  const double rate = 1.0 / m->step_s;
  const int whole_rate = rate == nearbyint(rate);
  int64_t k_prev = 0;
  int laws = 0;
  const double *xs[W];
  for (int l = 0; l < W; l++) {
    int i = l < n ? l : 0;
    const ml_state *si = s[i];
    const ml_control_source *ci = src ? src[i] : NULL;
    xs[l] = (const double *)&si->x;
    /* ml_time_at (step.c) of the step's end, its test of the rate once for the group */
    const int64_t k_end = si->steps + 1;
    if (l > 0 && k_end == k_prev) /* (lanes at one step count: one quotient) */
      t_end[l] = t_end[l - 1];
    else
      t_end[l] = whole_rate ? (double)k_end / rate : (double)k_end * m->step_s;
    k_prev = k_end;
    if (ci && ci->at) {
      laws = 1;
      c1[l] = mli_controls_at(si, ci, si->t);
      mid[l] = mli_controls_at(si, ci, si->t + 0.5 * h);
      sc.c4_given[l] = mli_controls_left(si, ci, t_end[l]);
    } else { /* the held controls (mli_controls_at's) */
      c1[l] = mid[l] = sc.c4_given[l] = si->ctl;
    }
    psi_ref[l] = si->psi_cont;
  }
  lanes_from_flights(xs, &x);
  b_clip(&m->ac, c1, &sc.c1);
  if (laws) {
    b_clip(&m->ac, mid, &sc.mid);
    b_clip(&m->ac, sc.c4_given, &sc.c4);
  } else { /* every lane's held controls: the same at each stage */
    sc.mid = sc.c4 = sc.c1;
  }
  vm outside = {0};
  b_rk4(m, &x, h, &sc, &x1, &outside);
  /* the crossings before b_finish renormalizes x1 (first_crossing looks at RK4's end) */
  const vm cross = lanes_crossing_fronts(m, &x, &x1);
  double psi[W];
  int finite[W];
  b_finish(&x1, psi_ref, psi, finite);
  /* each lane's new vector straight into its flight's state; a flight that crosses a front
   * keeps its own for ml_step, and the lanes past n have a row of their own */
  double spare[W][ML_NX], *dst[W];
  for (int l = 0; l < W; l++) dst[l] = l < n && !cross[l] ? (double *)&s[l]->x : spare[l];
  flights_from_lanes(&x1, dst);
  for (int l = 0; l < n; l++) {
    const ml_control_source *cl = src ? src[l] : NULL;
    if (cross[l])
      res[l] = ml_step(m, s[l], cl); /* alone: ml_step splits the step at the front */
    else
      res[l] =
          finish_flight(s[l], cl, t_end[l], psi[l], finite[l], outside[l] != 0, &sc.c4_given[l]);
  }
}

void MLB_FN(ml_step_batch)(const ml_model *m, int n, ml_state *const s[],
                           const ml_control_source *const src[], ml_step_result res[]) {
  for (int i = 0; i < n; i += W)
    step_group(m, n - i < W ? n - i : W, s + i, src ? src + i : NULL, res + i);
}

#if !defined(MLB_WIDE) && !defined(MLB_AVX2) && !defined(MLB_PAIR)
int ml_step_batch_lanes(void) {
#if ML_BATCH_AVX512
  if (mli_widest_copy() == MLI_COPY_AVX2) return 4;
#endif
  return ML_BATCH_LANES;
}

void ml_step_batch(const ml_model *m, int n, ml_state *const s[],
                   const ml_control_source *const src[], ml_step_result res[]) {
  if (n <= 2) {
    ml_step_batch_pair(m, n, s, src, res);
    return;
  }
#if ML_BATCH_AVX512
  /* the widest copy that was built and the processor runs */
  switch (mli_widest_copy()) {
  case MLI_COPY_AVX512:
    ml_step_batch_wide(m, n, s, src, res);
    return;
  case MLI_COPY_AVX2:
    ml_step_batch_avx2(m, n, s, src, res);
    return;
  case MLI_COPY_BASE:
    break;
  }
#endif
  ml_step_batch_base(m, n, s, src, res);
}
#endif
