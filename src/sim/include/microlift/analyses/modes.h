/* microlift/analyses/modes.h: linear modes (part of microlift.h). */
#ifndef MICROLIFT_ANALYSES_MODES_H
#define MICROLIFT_ANALYSES_MODES_H

#include "microlift/core/model.h"
#include "microlift/core/state.h"
#include "microlift/core/status.h"
#include "microlift/core/trim.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Flying qualities: the wings-level calm glide at (V, h), trimmed with
 * ml_trim_steady (so the Munk moment is balanced when the model has it), linearized by
 * central differences of the model's own derivative (the function ml_step integrates, in calm
 * air), and its eigenvalues and eigenvectors (GSL gsl_eigen_nonsymmv).
 *
 * Linear state y (ML_LIN_N = 19), deviations from the trim: u, v, w (m/s, body axes), p, q, r
 * (rad/s), phi, theta, psi (rad, 3-2-1 Euler angles), h (m), and the nine entries of the
 * reduced gradient G (1/s, row-major). x and y drop out (nothing depends on them in calm
 * air). The simulator integrates the attitude as a unit quaternion: the linearization
 * perturbs the Euler angles and converts them to the quaternion, and takes the Euler-angle
 * rates from the derivative's quaternion rate (exactly, through the rate of L), so the
 * attitude rows are the model's own kinematics in Euler coordinates. */
enum {
  ML_LIN_U,
  ML_LIN_V,
  ML_LIN_W,
  ML_LIN_P,
  ML_LIN_Q,
  ML_LIN_R,
  ML_LIN_PHI,
  ML_LIN_THETA,
  ML_LIN_PSI,
  ML_LIN_H,
  ML_LIN_G, /* G_11 .. G_33 follow */
  ML_LIN_N = ML_LIN_G + 9
};

typedef enum ml_mode_kind {
  ML_MODE_SHORT_PERIOD, /* the fast pitch oscillation (or its two real roots) */
  ML_MODE_PHUGOID,      /* the slow speed-height exchange (or its two real roots) */
  ML_MODE_ROLL,         /* roll subsidence */
  ML_MODE_SPIRAL,       /* the slow bank-and-turn root */
  ML_MODE_DUTCH_ROLL,   /* the yaw-sideslip-roll oscillation */
  ML_MODE_LATERAL_REAL, /* where that lateral pair is real: its two real roots */
  ML_MODE_LAG,          /* the reduced-gradient lag (G), -chi V / c in calm air */
  ML_MODE_ZERO,         /* heading and height: neutral (or nearly) */
  ML_MODE_NKIND
} ml_mode_kind;

/* "short_period", "phugoid", "roll", "spiral", "dutch_roll", "lateral_real", "lag", "zero". */
const char *ml_mode_kind_name(ml_mode_kind k);

/* One real eigenvalue, or one complex pair (the member with im > 0). */
typedef struct ml_mode {
  ml_mode_kind kind;
  double re, im;        /* lambda, 1/s; im > 0 for a pair, 0 for a real root */
  double period_s;      /* 2 pi / im; NAN for a real root */
  double damping_ratio; /* -re / |lambda| of a pair; NAN for a real root */
  double t_half_s;      /* ln 2 / -re when re < 0 (decays); else NAN */
  double t_double_s;    /* ln 2 / re when re > 0 (grows); else NAN */
  /* right eigenvector v (unit length) and the matching row w of the inverse of the
   * eigenvector matrix: a deviation y holds z = w . y of this mode, and for a pair the mode's
   * share of y is 2 Re(z v) */
  double vec_re[ML_LIN_N], vec_im[ML_LIN_N];
  double left_re[ML_LIN_N], left_im[ML_LIN_N];
} ml_mode;

/* Zero roots: |re| below this (1/s, a doubling or halving time of over 80 days) is neutral. */
#define ML_MODE_NEUTRAL 1e-7

typedef struct ml_modes {
  double V, h;                  /* airspeed m/s, altitude m */
  ml_trim trim;                 /* the trimmed glide linearized about */
  ml_state x0;                  /* its state (psi = 0, at (0, 0, -h)) */
  double lag_rate;              /* chi V / c, 1/s */
  double residual;              /* largest |u', v', w'| (m/s^2) or |p', q', r'| (rad/s^2) at
                                   the trim: how close it is to an equilibrium */
  double A[ML_LIN_N][ML_LIN_N]; /* y' = A y */
  int n;                        /* entries in mode[], sorted: by kind, then by |lambda| */
  ml_mode mode[ML_LIN_N];
} ml_modes;

/* Trim, linearize, decompose and name the modes at airspeed V and altitude h. Returns ML_OK,
 * ML_EINPUT for impossible conditions, or ML_ERUNTIME (message in err) when the glide cannot
 * be trimmed inside the data and limits or the eigensolver fails. */
ml_status ml_modes_compute(const ml_model *m, double V_mps, double h_m, ml_modes *out,
                           ml_error *err);
/* The slowest root of kind k (smallest |re|: the longest time to halve or double), or NULL. */
const ml_mode *ml_modes_slowest(const ml_modes *md, ml_mode_kind k);
/* The state at trim + y (Euler angles converted to the quaternion; the trim's controls), at
 * (0, 0, -h - y_h) in still air: with a wind there, v is taken as the air-relative velocity. */
void ml_modes_state(const ml_modes *md, const double y[ML_LIN_N], ml_state *s);
/* The deviation y of a state from the trim (Euler angles from the quaternion, psi continuous). */
void ml_modes_deviation(const ml_modes *md, const ml_state *s, double y[ML_LIN_N]);
/* The modal coordinate z = w . y of mode k (complex: re, im). */
void ml_modes_coordinate(const ml_modes *md, int k, const double y[ML_LIN_N], double *z_re,
                         double *z_im);

#ifdef __cplusplus
}
#endif

#endif
