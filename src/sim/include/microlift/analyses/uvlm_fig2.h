/* microlift/analyses/uvlm_fig2.h: the paper's Fig. 2 flown with the vortex lattice (part of
 * microlift.h). */
#ifndef MICROLIFT_ANALYSES_UVLM_FIG2_H
#define MICROLIFT_ANALYSES_UVLM_FIG2_H

#include "microlift/core/status.h"
#include "microlift/core/uvlm.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A wing flying at constant speed out of calm air into a vertical wind whose updraft grows
 * linearly along the flight path, U = G (X - X_0) for X >= X_0 (X_0: the wing's foremost
 * point at t = 0), G = gradient * V / c_mean. Cases:
 *   (a) unsteady, every control point in the wind at its own place (gradient in the boundary
 *       condition, unsteady Bernoulli): C_L of the real wing;
 *   (b) steady solutions in the wind at the c.g. only: the quasi-steady C_L of a flight model;
 *   (q) steady solutions in the wind of (a), over the whole wing: (a) without its unsteadiness.
 * C_Lm = C_L(a) - C_L(b) is the microlift of the solver, split exactly into
 *   chordwise    = C_L(q) - C_L(b)         (steady lift of the gradient across the chord)
 *   added mass   = the added-mass lift of the quasi-steady circulation of (q) as it changes
 *                  (von Karman and Sears's apparent-mass term)
 *   wake lag     = C_L(a) - C_L(q) - added (the circulation trailing the growing wind)
 * The model (docs/model.md sections 3, 6): G_m' = (chi V / c)(G H(X_G - X_0) - G_m), G_m(0) = 0,
 * with chi = (2/pi) C_L_alpha of this solver and M33 = rho (pi/4) S c, so C_Lm,model = (pi/2) (c /
 * V) G_m cos(alpha). */
typedef struct ml_uvlm_fig2_spec {
  double AR, taper;      /* aspect ratio b^2 / S and c_t / c_r */
  double gradient;       /* (dU/dx)(c / V) */
  double chords;         /* distance flown, mean chords */
  double step_chords;    /* time step, mean chords flown (<= 0: 1 / nc) */
  double xcg;            /* c.g. as a fraction of the mean aerodynamic chord (0.25) */
  double alpha_rad;      /* angle of attack (the (a)-(b) difference is linear in the wind) */
  double chord_m, V_mps; /* scale of the time axis: mean chord and speed */
  int nc, ns;
} ml_uvlm_fig2_spec;
void ml_uvlm_fig2_defaults(ml_uvlm_fig2_spec *s);

typedef struct ml_uvlm_fig2 {
  int n; /* samples: the start and every step */
  double *s_chords, *t_s;
  double *CL_a, *CL_b, *CL_q;      /* the three cases */
  double *added, *chordwise, *lag; /* the parts of CLm_uvlm */
  double *CLm_uvlm, *CLm_model;
  double CL_alpha, chi;    /* of this wing, from the steady solution */
  double mac_m, x_cg_m;    /* mean aerodynamic chord; c.g. aft of the root LE */
  double s_cg_entry;       /* chords flown when the c.g. enters the gradient */
  double CLm_model_steady; /* (pi/2) gradient cos(alpha) */
  double CLm_uvlm_end, CLm_model_end;
  double max_rel_diff; /* max |CLm_uvlm - CLm_model| / |CLm_model| for s >= 1 */
  double s_max_rel_diff;
  double max_rel_diff_added; /* the same for the added-mass part alone */
} ml_uvlm_fig2;

ml_status ml_uvlm_fig2_run(const ml_uvlm_fig2_spec *spec, ml_uvlm_fig2 *out, ml_error *err);
void ml_uvlm_fig2_free(ml_uvlm_fig2 *r);

#ifdef __cplusplus
}
#endif

#endif
