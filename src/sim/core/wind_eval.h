/* wind_eval.h: the wind fields at a point (ml_wind_field_add, ml_wind_at: wind.c), inline, so
 * that the step's stages (stages.h) evaluate them without a call in the middle of their own
 * operations: a call there made the compiler save and restore every vector register the stage
 * held (the x86-64 calling convention keeps none across a call), about a tenth of a
 * gust-practice step. The gradient window's and the random modes' libm functions stay in
 * wind.c. The same operations in the same order: the same bits. Include after vmath.h on
 * mli_v2d lanes. Internal to src/sim/core. */
#ifndef MICROLIFT_WIND_EVAL_H
#define MICROLIFT_WIND_EVAL_H

#include <math.h>
#include <string.h>

#include "internal_core.h"
#include "microlift/core/model.h"
#include "microlift/core/wind.h"

/* a gradient field, windowed (wind.c) */
void mli_wind_add_gradient(const ml_wind_field *f, const double r[3], double w[3],
                           double grad[3][3]);
/* a random field's modes (wind.c) */
void mli_wind_add_random(const ml_wind_field *f, const double r[3], double w[3], double grad[3][3]);

/* ml_wind_field_add: field f's wind and gradient added into w and grad */
MLI_INLINE void mli_wind_field_add(const ml_wind_field *f, const double r[3], double w[3],
                                   double grad[3][3]) {
  switch (f->kind) {
  case ML_WIND_CALM:
    break;
  case ML_WIND_UNIFORM:
    MLI_UNROLL
    for (int i = 0; i < 3; i++) w[i] += f->wind_ned[i];
    break;
  case ML_WIND_GRADIENT:
    mli_wind_add_gradient(f, r, w, grad);
    break;
  case ML_WIND_SIN2: {
    double s = r[f->axis] - f->start_m, H = f->width_m;
    if (s >= 0.0 && s <= H) {
      /* sin a and sin 2a in one call of vmath.h's sine, the batch's lane for lane */
      double a = M_PI * s / H;
      const mli_v2d sn = mlv_sin((mli_v2d){a, 2.0 * a});
      w[2] -= f->amplitude_mps * sn[0] * sn[0];
      grad[2][f->axis] -= f->amplitude_mps * (M_PI / H) * sn[1];
    }
    break;
  }
  case ML_WIND_SHARP:
    if (r[f->axis] >= f->start_m) w[2] -= f->amplitude_mps;
    break;
  case ML_WIND_THERMAL: {
    double dx = r[0] - f->center_m[0], dy = r[1] - f->center_m[1];
    double R2 = f->radius_m * f->radius_m, d2 = dx * dx + dy * dy;
    /* beyond 6 radii the column is below a rounding unit of its core (exp(-36) = 2e-16):
     * zero there, which spares the exponential on most of a flight */
    if (d2 > 36.0 * R2) break;
    double U = f->core_mps * mlv_exp(mlv_splat(-d2 / R2))[0]; /* (vmath.h's: the batch's) */
    w[2] -= U;
    grad[2][0] += U * 2.0 * dx / R2; /* d(-U)/dx */
    grad[2][1] += U * 2.0 * dy / R2;
    break;
  }
  case ML_WIND_RANDOM:
    mli_wind_add_random(f, r, w, grad);
    break;
  }
}

/* ml_wind_at: the fields' sum from +0, in the model's order */
MLI_INLINE void mli_wind_at(const ml_model *m, const double r[3], double w[3], double grad[3][3]) {
  memset(w, 0, 3 * sizeof w[0]);
  memset(grad, 0, 9 * sizeof grad[0][0]);
  for (int k = 0; k < m->n_wind; k++) mli_wind_field_add(&m->wind[k], r, w, grad);
}

#endif
