/* microlift/core/control_law.h: control sources and laws (part of microlift.h). */
#ifndef MICROLIFT_CORE_CONTROL_LAW_H
#define MICROLIFT_CORE_CONTROL_LAW_H

#include "microlift/core/aircraft.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A control law is a function of time evaluated at each RK4 stage time. */
typedef ml_controls (*ml_law_fn)(const void *law, double t_s);
/* Where a law jumps, a step sees it as a function on its own interval [t, t + dt]: stage 1
 * takes the right limit at t (at), stage 4 the left limit at t + dt (left, when the law has
 * jumps; NULL for a continuous law). A step table with its jumps on step boundaries then
 * integrates like key input, exactly; a jump strictly inside a step is right-continuous. */
typedef struct ml_control_source {
  ml_law_fn at; /* NULL: hold s->ctl over the step (keyboard input) */
  const void *law;
  ml_law_fn left; /* the left limit at t (NULL: the law is continuous, at serves) */
} ml_control_source;

#ifdef __cplusplus
}
#endif

#endif
