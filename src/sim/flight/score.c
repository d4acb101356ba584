/* score.c: the flight score from physical sources (docs/model.md section 12).
 *
 * h_t(t) - h_t(0) is the sum of the energy budget's works over m g. The score adds back what
 * the best still-air glide would have lost in the same time: the polar's minimum sink, at
 * the lower of the start's and the present altitude (denser air, less sink), so no steady
 * still-air flight, at any speed, scores above zero. The start's h_t holds its whole speed:
 * a start above the minimum-sink speed that zooms its excess into height gains nothing. It
 * leaves out the work of the PAPER model's omega x (M v_r), which no moment balances
 * (in a loop it supplies kilowatts that no air supplies). What remains is the air's work
 * (updrafts and gusts acting on the aerodynamic force), microlift, the exchange with the
 * flow energy 1/2 v_r.M v_r, and the losses to drag. */
#include <math.h>

#include "microlift/core/derived.h"
#include "microlift/core/model.h"
#include "microlift/core/state.h"
#include "microlift/flight/score.h"

void ml_flight_score(const ml_model *m, const ml_derived *d0, const ml_derived *d, double t_s,
                     ml_score *out) {
  const double *g = d->ht_gain, *g0 = d0->ht_gain;
  double delta[ML_NWORK];
  for (int k = 0; k < ML_NWORK; k++) delta[k] = g[k] - g0[k];
  out->ht_gained = d->ht - d0->ht;
  double sink_min = ml_min_sink(m, fmin(d0->h, d->h), NULL);
  out->reference = isfinite(sink_min) ? sink_min * t_s : NAN;
  out->artefact = delta[ML_WORK_ARTEFACT];
  out->score = out->ht_gained + out->reference - out->artefact;
  out->microlift = delta[ML_WORK_MICROLIFT];
  out->air = delta[ML_WORK_AIR];
  out->drag = delta[ML_WORK_AERO] - delta[ML_WORK_AIR] + delta[ML_WORK_MOMENT];
  out->flow = delta[ML_WORK_APPARENT] - delta[ML_WORK_ARTEFACT];
  out->outside = delta[ML_WORK_OUTSIDE];
}
