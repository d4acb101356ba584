/* microlift/flight/score.h: the score of a flight (part of microlift.h). */
#ifndef MICROLIFT_FLIGHT_SCORE_H
#define MICROLIFT_FLIGHT_SCORE_H

#include "microlift/core/derived.h"
#include "microlift/core/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Score of a flight that started at d0 (its derived quantities at t = 0) and is now at d
 * (derived from the state at t). */
void ml_flight_score(const ml_model *m, const ml_derived *d0, const ml_derived *d, double t_s,
                     ml_score *out);

#ifdef __cplusplus
}
#endif

#endif
