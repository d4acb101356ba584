/* uvlm.h: an unsteady vortex-lattice solver for a flat trapezoidal wing (included by
 * microlift.h; docs/uvlm.md says how it works).
 *
 * The wing lies flat in its own frame: x aft from the leading edge of the root chord, y along
 * the span (right wing positive), z up (normal n = +z). Its quarter-chord line is straight and
 * unswept (x = c_r / 4 at every station), so a tapered wing has a swept-back leading edge and a
 * swept-forward trailing edge. The air comes at speed V from angle of attack alpha:
 * Q_inf = V (cos alpha, 0, sin alpha) in the wing frame.
 *
 * Ring vortices on nc x ns panels (leading segment at the panel's quarter chord, control point
 * at its three-quarter chord), the wake shed from the trailing edge every step and convected
 * with the free stream (a rigid, force-free sheet that never rolls up), the normal velocity
 * zero at every control point, and the unsteady Bernoulli equation for the pressure jump:
 *   dp_ij = rho [ V (Gamma_ij - Gamma_i-1,j) dy_j / A_ij + dGamma_ij/dt ]
 * (Kutta-Joukowski on each bound segment with the free stream, plus the time derivative of the
 * potential jump, which is the ring strength). Spanwise strips are cosine-spaced with the
 * control points on the interleaved cosine stations.
 *
 * An external air velocity field (a gust, any function of time and space) enters through its
 * component along n at the control points, given by a callback: positive wash is upwash and
 * adds lift like a larger angle of attack.
 *
 * The wing-on-wing influence matrix is LU-factored once with GSL. Because the wake is a rigid
 * sheet moving with the free stream, the wake row shed k steps ago always sits at the same
 * place relative to the wing: its influence on the control points is computed once per age k,
 * and the wake's wash at a step is a convolution of those kernels with the history of the
 * trailing-edge circulation (no Biot-Savart sums inside a step).
 */
#ifndef MICROLIFT_UVLM_H
#define MICROLIFT_UVLM_H

#include "microlift/core/aircraft.h"
#include "microlift/core/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A wing and its discretisation; fill with ml_uvlm_def_defaults() first. */
typedef struct ml_uvlm_def {
  double span_m;       /* b */
  double root_chord_m; /* c_r */
  double tip_chord_m;  /* c_t (taper ratio c_t / c_r) */
  double alpha_rad;    /* angle of attack of the flat wing */
  double V_mps;        /* flight speed (coefficients do not depend on it) */
  int nc, ns;          /* panels along the chord and along the span (ns even) */
  double step_s;       /* time step; <= 0: the time to travel c_mean / nc */
  int max_steps;       /* steps after the start that the wake is sized for */
} ml_uvlm_def;

/* The paper's wing (aspect ratio 27.59, taper 0.54, mean chord 1 m) at alpha = 0, V = 10 m/s,
 * with the default mesh (ML_UVLM_NC x ML_UVLM_NS) and step (a step flies c_mean / nc, one
 * chordwise panel of the mean chord: the wake's rows are then as long as the wing's). */
enum { ML_UVLM_NC = 12, ML_UVLM_NS = 24 };
void ml_uvlm_def_defaults(ml_uvlm_def *d);

/* The normal wash (m/s, along +z, upwash positive) of the external air velocity at time t_s at
 * the n control points x[k] (wing frame, m); ud is the caller's. */
typedef void (*ml_uvlm_wash_fn)(const void *ud, double t_s, int n, const double (*x)[3],
                                double *wash_mps);

/* Loads of the wing at one instant. */
typedef struct ml_uvlm_loads {
  double t_s;
  int step;        /* steps since the start */
  double CL;       /* lift coefficient (reference area b (c_r + c_t) / 2) */
  double CL_circ;  /* its circulatory part */
  double CL_added; /* its added-mass (non-circulatory) part, Theodorsen's split of the
                      dGamma/dt term (uvlm.c, loads_of) */
} ml_uvlm_loads;

typedef struct ml_uvlm ml_uvlm; /* geometry, factored matrices, wake kernels, state (opaque) */

/* Build the solver (allocates everything it will use). */
ml_status ml_uvlm_create(const ml_uvlm_def *d, ml_uvlm **out, ml_error *err);
void ml_uvlm_free(ml_uvlm *u);

/* Control points (n_panels of them, index r * ns + j: chordwise row r from the leading edge,
 * spanwise strip j from the left tip), panel areas, mean chord, wing area, step. */
int ml_uvlm_n_panels(const ml_uvlm *u);
const double (*ml_uvlm_control_points(const ml_uvlm *u))[3];
double ml_uvlm_area(const ml_uvlm *u);       /* m^2 */
double ml_uvlm_mean_chord(const ml_uvlm *u); /* S / b, m */
double ml_uvlm_step(const ml_uvlm *u);       /* s */
const ml_uvlm_def *ml_uvlm_definition(const ml_uvlm *u);
/* The spanwise strips: ns + 1 edges y (m, left tip first) and ns strip chords (m). A strip's
 * control station is the y of its control points; its bound circulation (the sum of its
 * rings' steps) is the strength of its trailing-edge ring. */
void ml_uvlm_strips(const ml_uvlm *u, const double **y_edge, const double **chord);

/* Start a flight at t = 0. steady = 0: impulsive start from rest (no wake yet, the first
 * solution sheds the starting vortex); steady = 1: the wing has flown forever in the wash of
 * t = 0 (the steady solution with its infinite wake). Fills loads (may be NULL) at t = 0. */
ml_status ml_uvlm_start(ml_uvlm *u, int steady, ml_uvlm_wash_fn wash, const void *ud,
                        ml_uvlm_loads *loads, ml_error *err);
/* One time step: shed the wake row, solve at t + dt, loads there. ML_EINPUT past max_steps. */
ml_status ml_uvlm_advance(ml_uvlm *u, ml_uvlm_wash_fn wash, const void *ud, ml_uvlm_loads *loads,
                          ml_error *err);
/* The steady solution for the wash of time t_s (infinite wake of the trailing-edge strength);
 * does not touch the unsteady flight. */
void ml_uvlm_steady(ml_uvlm *u, double t_s, ml_uvlm_wash_fn wash, const void *ud,
                    ml_uvlm_loads *loads);

/* The ring strengths of the last solution (ml_uvlm_start/advance, or ml_uvlm_steady if
 * steady_solution), m^2/s, n_panels values. */
const double *ml_uvlm_gamma(const ml_uvlm *u, int steady_solution);
/* The added-mass lift coefficient of strengths changing from gamma_prev to gamma in dt_s
 * (e.g. two steady solutions: the apparent-mass lift of a quasi-steady flow). */
double ml_uvlm_added_CL(const ml_uvlm *u, const double *gamma, const double *gamma_prev,
                        double dt_s);
/* Section lift coefficients of the last unsteady solution, ns values (left tip first). */
void ml_uvlm_section_cl(const ml_uvlm *u, double *cl);

/* Steady lift slope dC_L/dalpha (per rad) at alpha = 0 of a wing (d's mesh, its alpha and
 * step are ignored). */
ml_status ml_uvlm_lift_slope(const ml_uvlm_def *d, double *CL_alpha, ml_error *err);
/* chi = (2/pi) C_L_alpha of an aircraft's planform (span, root_chord_m, tip_chord_m) with the
 * default mesh. ML_EINPUT if the aircraft gives no chords. */
ml_status ml_uvlm_aircraft_chi(const ml_aircraft *ac, double *chi, double *CL_alpha, ml_error *err);

#ifdef __cplusplus
}
#endif
#endif
