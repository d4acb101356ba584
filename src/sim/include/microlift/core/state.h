/* microlift/core/state.h: the state (part of microlift.h). */
#ifndef MICROLIFT_CORE_STATE_H
#define MICROLIFT_CORE_STATE_H

#include "microlift/core/aircraft.h"
#include "microlift/core/model.h"
#include "microlift/core/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The integrated vector (29 numbers): the model's 21 states with a unit quaternion for the
 * attitude (no Euler singularity; Euler angles are reported), plus the time integrals of the
 * energy budget's powers (docs/model.md section 10), integrated by the same RK4 so the
 * budget closes. */
typedef struct ml_xvec {
  double v[3];     /* inertial velocity, body axes, m/s */
  double omega[3]; /* p, q, r, rad/s */
  double r[3];     /* position, Earth axes (NED), m */
  double quat[4];  /* Earth-to-body attitude, scalar first */
  double G[3][3];  /* reduced wind gradient, Earth axes, 1/s */
  double work[7];  /* integrals (J) of ML_WORK_AERO .. ML_WORK_OUTSIDE */
} ml_xvec;
enum { ML_NX = 29 };
/* work[]: P_aero, P_microlift, P_apparent, P_moment (their sum is dE/dt); P_artefact (the part
 * of P_apparent that the PAPER model's unbalanced omega x (M v_r) does); P_air (the part of
 * P_aero that the moving air does, F_A . L w_g); and the energy gained while outside the
 * aerodynamic data (dE/dt integrated over the time spent there). */
enum {
  ML_WORK_AERO,
  ML_WORK_MICROLIFT,
  ML_WORK_APPARENT,
  ML_WORK_MOMENT,
  ML_WORK_ARTEFACT,
  ML_WORK_AIR,
  ML_WORK_OUTSIDE,
  ML_NWORK
};

typedef struct ml_state {
  double t; /* simulated time, s: ml_time_at(m, steps), never a running sum */
  ml_xvec x;
  ml_controls ctl;  /* the controls being held (deg) */
  double psi_cont;  /* continuous (unwrapped) heading, rad */
  int out_of_table; /* the last step left the aerodynamic data */
  int64_t steps;    /* steps taken */
} ml_state;

/* The initial state of the model (trimmed if the scenario says so). */
ml_status ml_state_init(const ml_model *m, ml_state *s, ml_error *err);
/* Set position, airspeed (calm-air sense: v = v_r + L w), attitude and rates directly. */
void ml_state_set(const ml_model *m, ml_state *s, const double r_ned[3], double V_mps, double alpha,
                  double beta, double phi, double theta, double psi, const double omega[3]);

#ifdef __cplusplus
}
#endif

#endif
