/* microlift/core/glide_trim.h: the still-air glide trim (part of microlift.h). */
#ifndef MICROLIFT_CORE_GLIDE_TRIM_H
#define MICROLIFT_CORE_GLIDE_TRIM_H

#include "microlift/core/model.h"
#include "microlift/core/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ml_glide_trim {
  double V, h;
  double alpha, theta, gamma; /* rad; gamma = theta - alpha (negative in a glide) */
  double de;                  /* deg */
  double sink, LD;
  double residual[3]; /* x force, z force (N) and pitching moment (N m) */
  int iterations;
} ml_glide_trim;

/* Wings-level steady glide in calm air at airspeed V and altitude h, with the model's
 * aircraft (apparent mass does not enter: no rotation, no gradient). */
ml_status ml_trim_glide(const ml_model *m, double V_mps, double h_m, ml_glide_trim *out,
                        ml_error *err);

#ifdef __cplusplus
}
#endif

#endif
