/* microlift/core/wind.h: wind fields (part of microlift.h). */
#ifndef MICROLIFT_CORE_WIND_H
#define MICROLIFT_CORE_WIND_H

#include "microlift/core/status.h"
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum ml_wind_kind {
  ML_WIND_CALM,
  ML_WIND_UNIFORM,  /* constant wind vector */
  ML_WIND_GRADIENT, /* w = grad (r - point), any 3x3 gradient */
  ML_WIND_SIN2,     /* updraft A sin^2(pi (s - start)/width) for start <= s <= start + width */
  ML_WIND_SHARP,    /* updraft A for s >= start: a step, entering G as an event */
  ML_WIND_THERMAL,  /* Gaussian column: U = core exp(-d^2 / radius^2) */
  ML_WIND_RANDOM,   /* sum of smooth cosine modes of updraft, reproducible from a seed */
} ml_wind_kind;

enum { ML_MAX_WINDS = 16, ML_MAX_MODES = 32 };

typedef struct ml_wind_field {
  ml_wind_kind kind;
  char name[48];
  double wind_ned[3];             /* UNIFORM: wind vector, m/s, NED */
  double grad[3][3];              /* GRADIENT: d w_i / d x_j, 1/s, NED */
  double point[3];                /* GRADIENT: where the wind is zero (NED, m) */
  double extent_m;                /* GRADIENT: 0 unbounded, else the field is windowed by
                                   * exp(-s^2 / (2 extent^2)), s the horizontal distance
                                   * from point along the updraft's gradient */
  int axis;                       /* SIN2, SHARP: 0 = across x (s = x), 1 = across y (s = y) */
  double amplitude_mps;           /* SIN2, SHARP: updraft A (positive up) */
  double start_m;                 /* SIN2, SHARP: s0 */
  double width_m;                 /* SIN2: H */
  double center_m[2];             /* THERMAL: (x, y) */
  double radius_m;                /* THERMAL: 1/e radius; RANDOM: smallest wavelength */
  double core_mps;                /* THERMAL: updraft at the centre; RANDOM: rms updraft */
  uint64_t seed;                  /* RANDOM */
  int n_modes;                    /* RANDOM */
  double mode_k[ML_MAX_MODES][2]; /* wavenumbers, rad/m */
  double mode_amp[ML_MAX_MODES];  /* m/s */
  double mode_phase[ML_MAX_MODES];
} ml_wind_field;

/* Fill the modes of a RANDOM field from its seed, n_modes, radius_m and core_mps; ML_ERUNTIME
 * when the generator cannot be allocated. */
ml_status ml_wind_random_build(ml_wind_field *f, ml_error *err);
/* Add this field's wind (NED, m/s) and gradient (d w_i/d x_j) at r (NED, m). A sharp-edged
 * gust adds its wind but no gradient: its Dirac gradient enters G through ml_step's event. */
void ml_wind_field_add(const ml_wind_field *f, const double r[3], double w[3], double grad[3][3]);

#ifdef __cplusplus
}
#endif

#endif
