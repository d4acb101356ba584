/* microlift/core/model.h: the model (everything fixed during a flight) (part of microlift.h). */
#ifndef MICROLIFT_CORE_MODEL_H
#define MICROLIFT_CORE_MODEL_H

#include "microlift/core/aircraft.h"
#include "microlift/core/status.h"
#include "microlift/core/wind.h"
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ml_initial {
  double x_m, y_m, h_m;
  double V_mps;     /* airspeed */
  double V_over_VS; /* > 0: the airspeed is this many times the stall speed at h_m (V_mps is
                     * set from it by ml_model_finish) */
  double psi_deg;   /* heading */
  int trim_glide;   /* 1: start in the trimmed wings-level calm glide at V (alpha, theta, de) */
  double alpha_deg, theta_deg, phi_deg, beta_deg; /* used when trim_glide = 0 */
  double p_dps, q_dps, r_dps;
  ml_controls ctl; /* used when trim_glide = 0 */
} ml_initial;

/* Final conditions of a goal; each has a flag saying whether it is imposed. */
enum {
  ML_GOAL_V,
  ML_GOAL_BETA,
  ML_GOAL_PHI,
  ML_GOAL_PSI,
  ML_GOAL_THETA,
  ML_GOAL_P,
  ML_GOAL_Q,
  ML_GOAL_R,
  ML_GOAL_N
};
typedef struct ml_goal {
  int present;        /* a [goal] section was given */
  char objective[32]; /* "max_altitude" */
  int has[ML_GOAL_N];
  double value[ML_GOAL_N]; /* V in m/s, angles in deg, rates in deg/s */
  int vertical_plane;      /* optimize de only (da = dr = 0) */
} ml_goal;

/* The range of the fixed step (s): a scenario's step_s and sim --step are held to it. */
#define ML_STEP_MIN_S 1e-6
#define ML_STEP_MAX_S 0.05

typedef struct ml_model {
  char name[64];
  char description[512];
  char source[256]; /* file path or "builtin:NAME" */
  double duration_s;
  double step_s; /* fixed RK4 step, s, in [ML_STEP_MIN_S, ML_STEP_MAX_S] */
  ml_aircraft ac;
  double chi;               /* reduced-gradient lag factor: G' = (chi V/c)(grad w - G) */
  double chi_uvlm_CL_alpha; /* > 0: chi = uvlm, (2/pi) times this vortex-lattice lift slope */
  int aero_forces;          /* 0 turns aerodynamic forces and moments off (for tests) */
  double rho_fixed;         /* > 0: constant air density, kg/m^3, instead of the ISA */
  int n_wind;
  ml_wind_field wind[ML_MAX_WINDS];
  ml_initial init;
  ml_goal goal;
  /* derived by ml_model_finish(): */
  double mass_total_chol[3][3]; /* Cholesky factor of M_T = m I + M */
  double inertia_chol[3][3];
  double mass_total_inv[3][3]; /* M_T^-1 and J^-1, solved once from the Cholesky factors */
  double inertia_inv[3][3];
  int has_apparent_mass;      /* M != 0 */
  int apparent_mass_diagonal; /* M, J (and so M_T^-1, J^-1) diagonal: cheaper products */
  int inertia_diagonal;
  int polar_n; /* still-air polar: -sin(gamma) at EAS polar_V0 + i polar_dV */
  double polar_V0, polar_dV;
  double polar_sink_ratio[128];
} ml_model;
/* What to say when the aircraft's rotary damping is off (aircraft.damping = off): the aero
 * table's static moments then do net work in still air (+65.8 m of h_t in 60 s with stalls and
 * M33/m = 20), so the energy budget does not close. Commands print it at the start and
 * beside the budget; the terminal shows NO DAMPING on its status line. */
extern const char ml_damping_off_note[];

/* 0 if the symmetric apparent-mass tensor M is positive semi-definite (every principal minor
 * >= 0), else 1 with the offending terms in why (as "M33_kg = -118 < 0"). */
int ml_apparent_mass_check(const double M[3][3], char *why, size_t n);

/* Default options (step 5 ms, chi from the spline, Munk off, calm air) for an aircraft. */
void ml_model_defaults(ml_model *m);
/* Compute the derived members after the aircraft or options change; checks M_T and J. */
ml_status ml_model_finish(ml_model *m, ml_error *err);

#define ML_DEFAULT_SCENARIO "gust-practice"
/* The wind of all the model's fields at r (NED, m): w (NED, m/s) and its gradient
 * grad[i][j] = d w_i / d x_j (1/s), both set (not added to). What the aircraft flies through;
 * the front ends draw it from here. */
void ml_wind_at(const ml_model *m, const double r[3], double w[3], double grad[3][3]);

#ifdef __cplusplus
}
#endif

#endif
