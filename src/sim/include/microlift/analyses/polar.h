/* microlift/analyses/polar.h: polars and hodographs with microlift (part of microlift.h).
 */
#ifndef MICROLIFT_ANALYSES_POLAR_H
#define MICROLIFT_ANALYSES_POLAR_H

#include "microlift/core/aircraft.h"
#include "microlift/core/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* docs/model.md section 8 (the paper's Figs. 4 and 5): trim in a constant updraft gradient, and
 * drag polars and hodographs with a constant microlift coefficient (the trim itself, which
 * every flight starts from, is core: microlift/core/trim.h). */

/* Polar of docs/model.md section 8 (Fig. 4): a vehicle of weight W and wing area S with the
 * aircraft's table, its induced drag corrected to aspect ratio AR_N,
 *   C_D(AR_N) = C_D(AR) + (1/AR_N - 1/AR) C_L^2 / (pi e),  e = dC_L^2/dC_D / (pi AR) at
 * alpha = beta = 0, and a constant microlift coefficient C_Lm added to the lift (not to the
 * drag, nor to the correction). Table coefficients at beta = 0 without control increments. */
typedef struct ml_polar_spec {
  double W_N, S_m2; /* weight and wing area */
  double AR_N;      /* aspect ratio of the vehicle */
  double CLm;       /* microlift coefficient */
  double h_m;       /* altitude (density) */
} ml_polar_spec;

typedef struct ml_polar_point {
  double alpha;      /* rad */
  double CL, CD;     /* table C_L (without C_Lm) and corrected C_D */
  double efficiency; /* (C_L + C_Lm) / C_D */
  double V, sink;    /* steady glide: airspeed and sink rate, m/s */
  double V_horiz;    /* horizontal speed, m/s */
} ml_polar_point;

typedef struct ml_polar_best {
  ml_polar_point max_eff;  /* the point of maximum efficiency */
  ml_polar_point min_sink; /* the point of minimum sink rate */
} ml_polar_best;

/* Oswald factor e of the aircraft's table (dC_L^2/dC_D / (pi AR) at alpha = beta = 0). */
double ml_polar_oswald(const ml_aircraft *ac);
/* The polar point at alpha; returns 0, or -1 when there is no steady glide there
 * (C_L + C_Lm <= 0 or C_D <= 0; out then holds the coefficients and NAN speeds). */
int ml_polar_eval(const ml_aircraft *ac, const ml_polar_spec *p, double alpha_rad,
                  ml_polar_point *out);
/* Maximum efficiency and minimum sink over the table's alpha range (-25..25 deg). */
ml_status ml_polar_best_points(const ml_aircraft *ac, const ml_polar_spec *p, ml_polar_best *out,
                               ml_error *err);

#ifdef __cplusplus
}
#endif

#endif
