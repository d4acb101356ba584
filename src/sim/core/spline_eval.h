/* spline_eval.h: the evaluation of the aero table's bicubic Hermite patches (aero.c) and of the
 * geometry's rotary-derivative spline (rotary.c), inline, so that the step's stages
 * (dynamics.c) run them without calls among their own operations; aero.c and rotary.c call
 * the same functions. Internal to src/sim/core. */
#ifndef MICROLIFT_SPLINE_EVAL_H
#define MICROLIFT_SPLINE_EVAL_H

#include <string.h>
#if defined(__AVX512F__) || defined(__AVX2__)
#include <immintrin.h>
#endif

#include "internal_core.h"
#include "microlift/core/aero.h"
#include "microlift/core/aircraft.h"

/* Cell index and local coordinate in [0, 1] of x on a uniform grid of step h (inv_h its
 * reciprocal), clamped. The coordinate is (x - x0) times 1 / h, a product where a quotient
 * would stand in the chain of dependent operations from the angle to the forces; it may
 * differ from the quotient by a rounding unit, which the spline, smooth across cells, turns
 * into a rounding unit of the coefficients. */
MLI_INLINE int mli_locate(double x, double x0, double h, double inv_h, int n, double *t,
                          int *outside) {
  /* an angle within 1e-9 deg of the edge is on it: a trim or a state set at beta = 15 deg
   * exactly comes back from asin(v / V) a few rounding units beyond */
  const double tol = 1e-9;
  double lo = x0, hi = x0 + h * (n - 1);
  if (!(x >= lo)) { /* also catches NaN */
    if (!(x >= lo - tol)) *outside = 1;
    x = lo;
  } else if (x > hi) {
    if (x > hi + tol) *outside = 1;
    x = hi;
  }
  double u = (x - x0) * inv_h; /* >= 0 here, so the conversion truncates like floor */
  int i = (int)u;
  if (i > n - 2) i = n - 2;
  *t = u - i;
  return i;
}

MLI_INLINE void mli_hermite(double t, double h0[2], double h1[2]) {
  double t2 = t * t, t3 = t2 * t;
  h0[0] = 2 * t3 - 3 * t2 + 1;
  h0[1] = -2 * t3 + 3 * t2;
  h1[0] = t3 - 2 * t2 + t;
  h1[1] = t3 - t2;
}

/* The 16 weights of a patch's entries (value, d/da, d/db, d2/dadb at its four corners) from
 * the Hermite basis in alpha (a0, a1) and in beta (b0, b1). */
MLI_INLINE void mli_weights(const double a0[2], const double a1[2], const double b0[2],
                            const double b1[2], double w[16]) {
  for (int c = 0; c < 4; c++) {
    int m = c & 1, n = c >> 1;
    w[c] = a0[m] * b0[n];
    w[4 + c] = a1[m] * b0[n];
    w[8 + c] = a0[m] * b1[n];
    w[12 + c] = a1[m] * b1[n];
  }
}

/* out[k] = sum_w p[w][k] * wt[w] for the six coefficients at once, in vector lanes (GCC/clang
 * vector extensions): the same multiplies and adds, in the same order per coefficient, so the
 * bits are those of the scalar loop (the compiler did not vectorize that loop by itself). In
 * an AVX-512 copy (step_avx512.c) the six are the lanes of one register (loads masked to
 * them), in an AVX2 copy (step_avx2.c) of a four-lane and a two-lane one, else of three
 * two-lane ones. */
#ifdef __AVX512F__
MLI_INLINE void mli_combine(const double (*p)[ML_NCOEF], const double wt[16],
                            double out[ML_NCOEF]) {
  const __mmask8 six = (1 << ML_NCOEF) - 1;
  __m512d o = _mm512_setzero_pd();
  for (int w = 0; w < 16; w++)
    o = _mm512_add_pd(o, _mm512_mul_pd(_mm512_maskz_loadu_pd(six, p[w]), _mm512_set1_pd(wt[w])));
  _mm512_mask_storeu_pd(out, six, o);
}
#elif defined(__AVX2__)
MLI_INLINE void mli_combine(const double (*p)[ML_NCOEF], const double wt[16],
                            double out[ML_NCOEF]) {
  __m256d o0 = _mm256_setzero_pd();
  __m128d o1 = _mm_setzero_pd();
  for (int w = 0; w < 16; w++) {
    o0 = _mm256_add_pd(o0, _mm256_mul_pd(_mm256_loadu_pd(&p[w][0]), _mm256_set1_pd(wt[w])));
    o1 = _mm_add_pd(o1, _mm_mul_pd(_mm_loadu_pd(&p[w][4]), _mm_set1_pd(wt[w])));
  }
  _mm256_storeu_pd(&out[0], o0);
  _mm_storeu_pd(&out[4], o1);
}
#else
MLI_INLINE void mli_combine(const double (*p)[ML_NCOEF], const double wt[16],
                            double out[ML_NCOEF]) {
  mli_v2d o0 = {0, 0}, o1 = {0, 0}, o2 = {0, 0};
  for (int w = 0; w < 16; w++) {
    mli_v2d q0, q1, q2, c = {wt[w], wt[w]};
    memcpy(&q0, &p[w][0], sizeof q0);
    memcpy(&q1, &p[w][2], sizeof q1);
    memcpy(&q2, &p[w][4], sizeof q2);
    o0 += q0 * c;
    o1 += q1 * c;
    o2 += q2 * c;
  }
  memcpy(&out[0], &o0, sizeof o0);
  memcpy(&out[2], &o1, sizeof o1);
  memcpy(&out[4], &o2, sizeof o2);
}
#endif

/* ml_aero_eval: the table spline at (alpha, beta) in degrees, the edge held beyond it
 * (*outside set to 1 there, left alone inside). */
MLI_INLINE void mli_aero_eval(const ml_aero_table *t, double alpha_deg, double beta_deg,
                              double coef[ML_NCOEF], int *outside) {
  double ta, tb;
  int i =
      mli_locate(alpha_deg, t->alpha_deg[0], t->d_alpha, t->inv_d_alpha, ML_AERO_NA, &ta, outside);
  int j = mli_locate(beta_deg, t->beta_deg[0], t->d_beta, t->inv_d_beta, ML_AERO_NB, &tb, outside);
  double a0[2], a1[2], b0[2], b1[2], w[16];
  mli_hermite(ta, a0, a1);
  mli_hermite(tb, b0, b1);
  mli_weights(a0, a1, b0, b1, w);
  mli_combine(t->patch[i][j], w, coef);
}

/* The rotary table's cell of alpha_deg (the first or the last where alpha_deg is beyond them),
 * its local coordinate *t (a product by the spacing's reciprocal, as mli_locate's) and the
 * nodes' spacing *h, deg: the spline's (mli_rotary_spline) and its slope's (the tangent's
 * rotary_tangent) one lookup. */
MLI_INLINE int mli_rotary_cell(const ml_rotary *rt, double alpha_deg, double *t, double *h) {
  const double lo = rt->alpha_deg[0];
  *h = rt->alpha_deg[1] - lo;
  const double u = (alpha_deg - lo) * rt->inv_step;
  int i = (int)u;
  if (i < 0) i = 0;
  if (i > ML_RD_NA - 2) i = ML_RD_NA - 2;
  *t = u - i;
  return i;
}

/* The rotary table's spline at alpha_deg inside [alpha_deg[0], alpha_deg[NA - 1]] (cubic
 * Hermite with the natural spline's node slopes: the natural spline itself). */
MLI_INLINE void mli_rotary_spline(const ml_rotary *rt, double alpha_deg, double d[ML_NRD]) {
  double t, h;
  const int i = mli_rotary_cell(rt, alpha_deg, &t, &h);
  const double t2 = t * t, t3 = t2 * t;
  double h00 = 2 * t3 - 3 * t2 + 1, h01 = -2 * t3 + 3 * t2, h10 = t3 - 2 * t2 + t, h11 = t3 - t2;
#ifdef __AVX512F__ /* the seven in the lanes of one register, node by node */
  const __mmask8 seven = (1 << ML_NRD) - 1;
  const double(*n0)[8] = rt->by_node[i], (*n1)[8] = rt->by_node[i + 1];
  const __m512d y0 = _mm512_loadu_pd(n0[0]), y1 = _mm512_loadu_pd(n1[0]);
  const __m512d s0 = _mm512_loadu_pd(n0[1]), s1 = _mm512_loadu_pd(n1[1]);
  const __m512d sum =
      _mm512_add_pd(_mm512_mul_pd(_mm512_set1_pd(h10), s0), _mm512_mul_pd(_mm512_set1_pd(h11), s1));
  const __m512d dk = _mm512_add_pd(
      _mm512_add_pd(_mm512_mul_pd(_mm512_set1_pd(h00), y0), _mm512_mul_pd(_mm512_set1_pd(h01), y1)),
      _mm512_mul_pd(_mm512_set1_pd(h), sum));
  _mm512_mask_storeu_pd(d, seven, dk);
#elif defined(__AVX2__) /* the seven in the lanes of two registers, node by node */
  const double(*n0)[8] = rt->by_node[i], (*n1)[8] = rt->by_node[i + 1];
  double dk[8];
  for (int half = 0; half < 8; half += 4) {
    const __m256d y0 = _mm256_loadu_pd(n0[0] + half), y1 = _mm256_loadu_pd(n1[0] + half);
    const __m256d s0 = _mm256_loadu_pd(n0[1] + half), s1 = _mm256_loadu_pd(n1[1] + half);
    const __m256d sum = _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(h10), s0),
                                      _mm256_mul_pd(_mm256_set1_pd(h11), s1));
    _mm256_storeu_pd(dk + half, _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(h00), y0),
                                                            _mm256_mul_pd(_mm256_set1_pd(h01), y1)),
                                              _mm256_mul_pd(_mm256_set1_pd(h), sum)));
  }
  memcpy(d, dk, ML_NRD * sizeof *d);
#else
  for (int k = 0; k < ML_NRD; k++)
    d[k] = h00 * rt->total[k][i] + h01 * rt->total[k][i + 1] +
           h * (h10 * rt->slope[k][i] + h11 * rt->slope[k][i + 1]);
#endif
}

/* Control increments of the paper's Eq. 30 (deflections in degrees), the aircraft's
 * coefficients (the sums in the order first written: their defaults give its bits). */
MLI_INLINE void mli_control_increments(const ml_control_derivs *k, ml_controls c,
                                       double dC[ML_NCOEF]) {
  double de = c.de, da = c.da, dr = c.dr;
  dC[ML_CX] = k->Cx_de2 * de * de + k->Cx_dr2 * dr * dr + k->Cx_da2 * da * da;
  dC[ML_CY] = k->Cy_dr * dr;
  dC[ML_CZ] = k->Cz_de * de + k->Cz_dr2 * dr * dr + k->Cz_da2 * da * da;
  dC[ML_CL] = k->Cl_da * da + k->Cl_dr * dr;
  dC[ML_CM] = k->Cm_de * de + k->Cm_da2 * da * da + k->Cm_dr2 * dr * dr;
  dC[ML_CN] = k->Cn_da * da + k->Cn_dr * dr;
}

#endif
