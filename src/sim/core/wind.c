/* wind.c: steady wind fields with analytic gradients (docs/model.md section 7). Fields add up. */
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "internal_core.h"
#include "microlift/core/model.h"
#include "microlift/core/status.h"
#include "microlift/core/wind.h"

/* the bands' sine and the thermals' exponential on two lanes (vmath.h: the batch's, lane for
 * lane) */
#define VM_D mli_v2d
#define VM_I mli_v2i
#include "vmath.h"

#include "wind_eval.h"

ml_status ml_wind_random_build(ml_wind_field *f, ml_error *err) {
  /* GSL's MT19937 is specified bit for bit, so a seed gives the same field everywhere. */
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  if (!rng) /* not calm air in its place: the scenario asked for this field */
    return ml_fail(err, ML_ERUNTIME, "[wind %s]: out of memory for its random generator", f->name);
  gsl_rng_set(rng, (unsigned long)f->seed);
  int n = f->n_modes;
  if (n > ML_MAX_MODES) n = ML_MAX_MODES;
  if (n < 1) n = 1;
  f->n_modes = n;
  double lambda_min = f->radius_m > 0 ? f->radius_m : 60.0;
  for (int k = 0; k < n; k++) {
    /* wavelengths log-uniform in [lambda_min, 8 lambda_min], directions uniform */
    double lambda = lambda_min * pow(8.0, gsl_rng_uniform(rng));
    double dir = 2.0 * M_PI * gsl_rng_uniform(rng);
    double kk = 2.0 * M_PI / lambda;
    f->mode_k[k][0] = kk * cos(dir);
    f->mode_k[k][1] = kk * sin(dir);
    f->mode_phase[k] = 2.0 * M_PI * gsl_rng_uniform(rng);
    /* a sum of n cosines of amplitude a has rms a sqrt(n/2) */
    f->mode_amp[k] = f->core_mps * sqrt(2.0 / n);
  }
  gsl_rng_free(rng);
  return ML_OK;
}

void ml_wind_at(const ml_model *m, const double r[3], double w[3], double grad[3][3]) {
  mli_wind_at(m, r, w, grad);
}

/* A constant gradient, zero wind at the point; with an extent, windowed across the updraft's
 * horizontal gradient by win(s) = exp(-s^2 / (2 W^2)): the wind is lin(r) win(s) and its
 * gradient grad win + lin (d win / ds) n^T. The window bounds the wind (|U| <= |dU/ds| W
 * e^-1/2 at s = +-W), so no flight can climb for ever into stronger lift, and keeps the
 * field smooth, as a shear line of finite width is. */
void mli_wind_add_gradient(const ml_wind_field *f, const double r[3], double w[3],
                           double grad[3][3]) {
  double lin[3] = {0, 0, 0}, n[3] = {0, 0, 0}, win = 1.0, dwin = 0.0;
  MLI_UNROLL
  for (int i = 0; i < 3; i++) {
    MLI_UNROLL
    for (int j = 0; j < 3; j++) lin[i] += f->grad[i][j] * (r[j] - f->point[j]);
  }
  double gh = hypot(f->grad[2][0], f->grad[2][1]);
  if (f->extent_m > 0.0 && gh > 0.0) {
    n[0] = -f->grad[2][0] / gh; /* along the updraft's (-w_z's) gradient */
    n[1] = -f->grad[2][1] / gh;
    double s = n[0] * (r[0] - f->point[0]) + n[1] * (r[1] - f->point[1]);
    double W2 = f->extent_m * f->extent_m;
    win = exp(-0.5 * s * s / W2);
    dwin = -s / W2 * win;
  }
  MLI_UNROLL
  for (int i = 0; i < 3; i++) {
    w[i] += lin[i] * win;
    MLI_UNROLL
    for (int j = 0; j < 3; j++) grad[i][j] += f->grad[i][j] * win + lin[i] * dwin * n[j];
  }
}

void mli_wind_add_random(const ml_wind_field *f, const double r[3], double w[3],
                         double grad[3][3]) {
  for (int k = 0; k < f->n_modes; k++) {
    double arg = f->mode_k[k][0] * r[0] + f->mode_k[k][1] * r[1] + f->mode_phase[k];
    double a = f->mode_amp[k];
    w[2] -= a * cos(arg);
    double s = a * sin(arg); /* d(-a cos)/dx = a sin kx */
    grad[2][0] += s * f->mode_k[k][0];
    grad[2][1] += s * f->mode_k[k][1];
  }
}

void ml_wind_field_add(const ml_wind_field *f, const double r[3], double w[3], double grad[3][3]) {
  mli_wind_field_add(f, r, w, grad);
}
