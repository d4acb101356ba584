/* microlift/core/trim.h: the trim: the wings-level glide every flight starts from, and steady
 * flight in a constant updraft gradient (part of microlift.h). */
#ifndef MICROLIFT_CORE_TRIM_H
#define MICROLIFT_CORE_TRIM_H

#include "microlift/core/aircraft.h"
#include "microlift/core/model.h"
#include "microlift/core/state.h"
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
 * aircraft: ml_trim_steady's equations at beta = 0 without a gradient, solved for alpha,
 * theta and de (the apparent mass enters only through the Munk moment of the kirchhoff
 * model: no rotation, no gradient). */
ml_status ml_trim_glide(const ml_model *m, double V_mps, double h_m, ml_glide_trim *out,
                        ml_error *err);

/* A steady rectilinear glide at airspeed V, altitude h and sideslip beta in a constant
 * updraft gradient given in body axes (dU/dx_B, dU/dy_B; y_B along the span), wind zero at
 * the c.g., omega = 0: the reduced gradient is G_B with (G_B)_31 = -dU/dx_B,
 * (G_B)_32 = -dU/dy_B (NED sign), so F^_m = M G_B v, then the projection of
 * docs/model.md section 3. Unknowns alpha, theta, phi, de, da, dr (psi = 0); equations: the six
 * force and moment balances of the model's own equations of motion with v' = omega' = 0. */
typedef struct ml_trim {
  double V, h, beta;        /* conditions: m/s, m, rad */
  double dUdx_B, dUdy_B;    /* body-axes updraft gradient, 1/s */
  double alpha, theta, phi; /* solution, rad (psi = 0) */
  double gamma;             /* flight-path angle, rad (negative when descending) */
  ml_controls ctl;          /* deg */
  double sink;              /* -dh/dt, m/s */
  double efficiency;        /* |(F_A + F_m) perpendicular to v_r| / D, D = -F_A . v^ */
  double CL, CD, CLm;       /* circulation lift, drag and signed microlift coefficients */
  double residual[6];       /* body-axes force x, y, z (N) and moment l, m, n (N m) */
  double max_residual;      /* largest of |force| / W, |moment| / (W b) or / (W c) */
  int converged;            /* the solver reached max_residual <= 1e-10 */
  int within_limits;        /* alpha, beta inside the aerodynamic data, controls inside limits */
  int iterations;           /* solver iterations of the last attempt */
  char note[192];           /* why the point is not converged or not within limits */
} ml_trim;

/* Trim at (V, h, beta, dU/dx_B, dU/dy_B). guess (may be NULL) is a neighbouring solution to
 * start from (continuation along a sweep); without one, or if it fails, the solver walks from
 * the calm wings-level glide in small steps of beta and gradient. Returns ML_OK for a
 * converged point within the limits; ML_ERUNTIME (message in err, out filled as far as it
 * got) when it did not converge or needs alpha, beta or a control beyond the limits or the
 * data; ML_EINPUT for impossible conditions (V <= 0, ...). */
ml_status ml_trim_steady(const ml_model *m, double V_mps, double h_m, double beta_rad,
                         double dUdx_B, double dUdy_B, const ml_trim *guess, ml_trim *out,
                         ml_error *err);
/* The Earth-axes reduced gradient G = L^T G_B L of a trimmed point (its attitude, psi = 0). */
void ml_trim_gradient_earth(const ml_trim *t, double G[3][3]);
/* A state at the trimmed point: position (0, 0, -h), heading 0, the trim's velocity, attitude,
 * controls and reduced gradient G (in calm air G then decays at rate chi V / c; with chi = 0
 * it holds, and the state is an equilibrium of ml_step). */
void ml_trim_state(const ml_model *m, const ml_trim *t, ml_state *s);

#ifdef __cplusplus
}
#endif

#endif
