/* microlift/analyses/handling.h: handling qualities (MIL-F-8785C levels, roll reversal) (part of
 * microlift.h). */
#ifndef MICROLIFT_ANALYSES_HANDLING_H
#define MICROLIFT_ANALYSES_HANDLING_H

#include "microlift/analyses/modes.h"
#include "microlift/core/model.h"
#include "microlift/core/status.h"
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The flying qualities of the glide against MIL-F-8785C, Class I, flight phase category B. */

/* The level (1, 2, 3; 4: worse than Level 3; 0: no such mode) of a spiral doubling in
 * t_double_s (INFINITY: stable; Level 1 >= 20 s, 2 >= 8 s, 3 >= 4 s), a Dutch roll (Level 1:
 * zeta >= 0.08, zeta omega_n >= 0.15 1/s, omega_n >= 0.4 rad/s; 2: 0.02, 0.05, 0.4; 3: 0,
 * 0.4), a roll mode of time constant tau_s (<= 1.4, 3, 10 s), a phugoid (zeta >= 0.04; >= 0;
 * else doubling in at least 55 s). */
int ml_level_spiral(double t_double_s);
int ml_level_dutch_roll(double zeta, double omega_n);
int ml_level_roll(double tau_s);
int ml_level_phugoid(double zeta, double t_double_s);

enum { ML_HQ_SPIRAL, ML_HQ_DUTCH_ROLL, ML_HQ_ROLL, ML_HQ_PHUGOID, ML_HQ_N };

typedef struct ml_handling_point {
  char label[32]; /* "1.3 V_S", "minimum sink" */
  double V, alpha;
  double spiral_t_double_s;       /* INFINITY: stable; NAN: no spiral root */
  double dutch_zeta, dutch_omega; /* damping ratio, natural frequency (rad/s) */
  double roll_tau_s;              /* roll subsidence time constant */
  double phugoid_zeta, phugoid_t_double_s;
  int level[ML_HQ_N];
  double Cl_beta, Cn_beta, Clr, Cnr; /* at the trim, per rad */
  double spiral_margin;              /* Cl_beta Cnr - Cn_beta Clr: > 0 is a stable spiral */
  double tail_Cnr, tail_Clr;         /* the tail's part of Cnr, Clr (geometry; else 0) */
  /* why the phugoid damps as it does: its real part (1/s) split over the wind-axes terms
   * (rows and columns V, alpha, q, theta, h: share[i][j] = Re(w_i A_ij v_j)); the speed damping
   * X_V (dV'/dV, 1/s) against the drag's -2 D / (m V); the frequencies (rad/s) of the
   * phugoid, the short period and Lanchester's phugoid sqrt(2) g / V, and Lanchester's
   * zeta = C_D / (sqrt(2) C_L) (alpha held) */
  double phugoid_share[5][5];
  double phugoid_X_V, phugoid_drag_X_V;
  double phugoid_omega, short_period_omega, lanchester_omega, lanchester_zeta;
} ml_handling_point;

typedef struct ml_handling {
  double h;
  double CL_max, alpha_CL_max_deg, V_S; /* the table's C_L max and the stall speed from it */
  double V_min_sink;
  ml_handling_point at[2]; /* 1.3 V_S, minimum sink */
  double reversal_s;       /* roll reversal 30 => -30 deg at 1.4 V_S (NAN: not reached) */
} ml_handling;

/* The handling summary at altitude h, in still air (the scenario's winds left out);
 * da_rate_dps > 0 limits the aileron's rate in the roll reversal (0: as fast as the law). */
ml_status ml_handling_compute(const ml_model *m, double h, double da_rate_dps, ml_handling *out,
                              ml_error *err);
/* The roll reversal alone: from a steady 30 deg turn at V, the coordinated law (aileron on the
 * bank error, rudder on the sideslip, elevator on the speed) commands -30 deg; *t_s is the
 * time to reach it through ml_step (NAN if not within 30 s). */
ml_status ml_roll_reversal(const ml_model *m, double V, double h, double da_rate_dps, double *t_s,
                           ml_error *err);
/* The summary in plain words (snprintf semantics: returns the length it needs). */
size_t ml_handling_describe(const ml_model *m, const ml_handling *hd, char *out, size_t n);

/* What the modes mean for a pilot, in plain words: a heading line and one short paragraph per
 * rigid-body mode (the slowest root of a kind where it has several), word-wrapped to
 * ML_MODES_TEXT_COLS columns, each line ending in '\n'. Writes at most n bytes (always
 * terminated); returns the length it needed, as snprintf does. */
#define ML_MODES_TEXT_COLS 74
size_t ml_modes_describe(const ml_modes *md, char *out, size_t n);

#ifdef __cplusplus
}
#endif

#endif
