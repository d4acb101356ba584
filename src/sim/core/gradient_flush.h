/* gradient_flush.h: the reduced gradient's flush to zero (docs/model.md section 3.4).
 *
 * Out of a gust band, G' = (chi V / c)(grad w - G) lets G decay by a factor e every
 * c / (chi V), 6-17 ms: in a few seconds it would pass DBL_MIN, and then RK4's increment of a
 * subnormal G rounds to zero, so G stays at the smallest subnormal (4.9e-324) until the next
 * band; long before that the squares in the microlift's norms (of F^_m = M L G L^T v) fall
 * below DBL_MIN. Arithmetic on subnormal numbers takes the processor's slow path (on x86-64 a
 * microcode assist on each operation): such steps took a third longer than steps with G = 0.
 *
 * **Decision:** at the end of every step an entry of G below ML_G_FLUSH_PER_S = 1e-100 1/s in
 * magnitude is set to zero. No flight can feel such a gradient: its microlift is at most
 * |M| G V < 1e-94 N (even 10 t of apparent mass, at the airframe's 80 m/s), against forces of
 * the order of the weight whose rounding unit is about 1e-16 N, and its share of G' is below
 * the rounding of any gradient above 1e-84 1/s. It is also far enough above
 * sqrt(DBL_MIN) = 1.5e-154 that the microlift's squares stay normal numbers for any |M| V
 * above 1e-50. The scenarios' flights keep every other bit of their states (the test
 * gradient_flush_identical_flight checks it); G after a band reaches zero exactly instead of
 * the smallest subnormal. The step's floating-point environment is left
 * as it is (no flush-to-zero mode of the processor): the arithmetic stays IEEE 754's, the same
 * on every processor, and a control law called inside a step computes as it does outside.
 *
 * ml_step (step.c, for the tangent flights too) calls mli_flush_gradient on the step's end
 * state, and ml_step_batch (batch.c) makes the same test and flush in its lanes (b_finish), so
 * the three keep the same bits; the tangent flights flush their derivative of G by the same
 * bound (mlt_step, tangent.c). */
#ifndef MICROLIFT_GRADIENT_FLUSH_H
#define MICROLIFT_GRADIENT_FLUSH_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "microlift/core/model.h"
#include "microlift/core/wind.h"

#define ML_G_FLUSH_PER_S 1e-100

/* 1 if G has an entry other than +0: G is exactly zero in most steps (in calm air, before
 * the first gust, after the flush), which this test of its bits tells in a few instructions */
static inline int mli_gradient_nonzero(const double G[3][3]) {
  uint64_t bits = 0;
  for (int k = 0; k < 9; k++) {
    uint64_t b;
    memcpy(&b, &G[0][0] + k, sizeof b);
    bits |= b;
  }
  return bits != 0;
}

/* each entry of G with |G_ij| < ML_G_FLUSH_PER_S set to +0 (stored only where flushed) */
/* The rows of G that can move in an RK4 step from G (a bit each, MLI_G_ROWS_12 for the first
 * two together, MLI_G_ROW_3 for the third). A row whose entries are +0 at the step's start and
 * that no field's gradient has stays +0 through the step: its entries' derivatives are
 * (chi V / c)(+0 - +0), zeros, and +0 plus any zero is +0 (round to nearest), at each stage and
 * at the end. Bands and thermals have gradients in the third row alone (grad w_3, the updraft's);
 * a sharp-edged front has none (its G jumps between the step's parts, mli_gust_jump, and the
 * next part sees the row's bits); gradient and random fields may have any. The step's stages
 * skip the rows that stay (the same bits, where the step's speeds are finite: an overflowing
 * V would have given those rows NaN, in a step that fails anyway). */
enum { MLI_G_ROWS_12 = 1, MLI_G_ROW_3 = 2, MLI_G_ROWS_ALL = 3 };

/* the rows the model's fields give gradients */
static inline int mli_gradient_rows_of_fields(const ml_model *m) {
  int rows = 0;
  for (int k = 0; k < m->n_wind; k++) {
    switch (m->wind[k].kind) {
    case ML_WIND_CALM:
    case ML_WIND_UNIFORM:
    case ML_WIND_SHARP:
      break;
    case ML_WIND_SIN2:
    case ML_WIND_THERMAL:
      rows |= MLI_G_ROW_3;
      break;
    default:
      return MLI_G_ROWS_ALL;
    }
  }
  return rows;
}

static inline int mli_gradient_rows(const ml_model *m, const double G[3][3]) {
  uint64_t b12 = 0, b3 = 0;
  for (int k = 0; k < 6; k++) {
    uint64_t b;
    memcpy(&b, &G[0][0] + k, sizeof b);
    b12 |= b;
  }
  for (int k = 6; k < 9; k++) {
    uint64_t b;
    memcpy(&b, &G[0][0] + k, sizeof b);
    b3 |= b;
  }
  return mli_gradient_rows_of_fields(m) | (b12 ? MLI_G_ROWS_12 : 0) | (b3 ? MLI_G_ROW_3 : 0);
}

static inline void mli_flush_gradient(double G[3][3]) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      if (fabs(G[i][j]) < ML_G_FLUSH_PER_S) G[i][j] = 0.0;
}

#endif
