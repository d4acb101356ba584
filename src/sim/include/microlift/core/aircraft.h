/* microlift/core/aircraft.h: the aircraft: mass, geometry, apparent mass, rotary derivatives,
 * control limits (part of microlift.h). */
#ifndef MICROLIFT_CORE_AIRCRAFT_H
#define MICROLIFT_CORE_AIRCRAFT_H

#include "microlift/core/aero.h"
#include "microlift/core/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The control increments of the paper's Eq. 30 (deflections in degrees), aircraft file
 * section [controls]: dCx = Cx_de2 de^2 + Cx_dr2 dr^2 + Cx_da2 da^2, dCy = Cy_dr dr,
 * dCz = Cz_de de + Cz_dr2 dr^2 + Cz_da2 da^2, dCl = Cl_da da + Cl_dr dr,
 * dCm = Cm_de de + Cm_da2 da^2 + Cm_dr2 dr^2, dCn = Cn_da da + Cn_dr dr. */
typedef struct ml_control_derivs {
  double Cx_de2, Cx_dr2, Cx_da2, Cy_dr, Cz_de, Cz_dr2, Cz_da2;
  double Cl_da, Cl_dr, Cm_de, Cm_da2, Cm_dr2, Cn_da, Cn_dr;
} ml_control_derivs;

typedef struct ml_controls {
  double de; /* elevator, deg, + trailing edge down (nose down) */
  double da; /* aileron, deg, + rolls left */
  double dr; /* rudder, deg, + yaws left */
} ml_controls;

/* How the apparent mass enters the equations of motion (docs/model.md section 3.8):
 *   TRANSLATIONAL  the paper's translation equation without omega x (M v_r), no Munk moment:
 *                  energy-consistent, Galilean-invariant, equal to PAPER when omega = 0
 *                  (the aircraft's default);
 *   PAPER          the paper's equations exactly (its Eqs. 13, 16, 17): omega x (M_T v) kept,
 *                  no Munk moment; its term omega x (M v_r) does work no moment balances;
 *   KIRCHHOFF      PAPER plus the Munk moment -v_r x (M v_r): Kirchhoff's equations. */
typedef enum ml_apparent_mass_model {
  ML_AMM_TRANSLATIONAL = 0,
  ML_AMM_PAPER = 1,
  ML_AMM_KIRCHHOFF = 2,
} ml_apparent_mass_model;
/* "translational", "paper", "kirchhoff" */
const char *ml_apparent_mass_model_name(ml_apparent_mass_model a);
/* The names in enum order, NULL-terminated (for parsers). */
extern const char *const ml_apparent_mass_model_names[];

/* The aerodynamics beyond Table 1 (|alpha| > 25 or |beta| > 15 deg): the table's force at the
 * clamped angles, turned into the wind axes of the actual angles (its drag floored at CD0),
 * blended by a smoothstep over blend_deg beyond the edge into a flat plate whose force is
 * -qbar S [CD0 v^ + CN90 (v^.z)|v^.z| z_B + CY90 (v^.y)|v^.y| y_B] and whose static moments
 * Cm = -Cm90 (v^.z), Cn = Cn90 (v^.y) turn the aircraft back towards the data. */
typedef struct ml_envelope {
  double CD0;       /* drag coefficient floor and the plate's zero-lift drag */
  double CN90;      /* normal force of the wing broadside */
  double CY90;      /* side force of fuselage and fin broadside (as a share of S) */
  double Cm90;      /* pitching moment (on c) of the plate, per unit v^.z */
  double Cn90;      /* yawing moment (on b) of the plate, per unit v^.y */
  double blend_deg; /* width of the blend beyond the edge */
} ml_envelope;

/* The tail (aircraft file section [tail]): what the rotary derivatives of the geometry need
 * besides the wing. Arms are from the c.g. to the surface's quarter chord, positive aft; the
 * fin's height is that of its centre of pressure above the roll axis. */
typedef struct ml_tail {
  double ht_area_m2, ht_aspect, ht_taper, ht_arm_m;                /* horizontal tail */
  double fin_area_m2, fin_height_m, fin_taper, fin_arm_m, fin_z_m; /* fin */
} ml_tail;

/* The rotary derivatives, per p^ = p b/2V, q^ = q c/2V, r^ = r b/2V, body axes. */
enum { ML_RD_CLP, ML_RD_CLR, ML_RD_CNP, ML_RD_CNR, ML_RD_CMQ, ML_RD_CYP, ML_RD_CYR, ML_NRD };
/* Where they come from: the aircraft file's constants, or the geometry (rotary.c). */
typedef enum ml_damping_source { ML_DAMPING_CONSTANTS, ML_DAMPING_GEOMETRY } ml_damping_source;
extern const char *const ml_rotary_names[ML_NRD]; /* "Clp", "Clr", ... */

/* The derivatives of the geometry against alpha (rotary.c, docs/model.md section 4.4): the
 * wing's from the vortex lattice with the table's C_L, the tail's from the surfaces' lift
 * slopes and arms; in flight a cubic Hermite spline through the nodes (slopes from GSL's
 * natural cubic spline), held and faded beyond the data (ml_rotary_eval). */
enum { ML_RD_NA = 21 };
typedef struct ml_rotary {
  int built;                  /* the table below is filled */
  double alpha_deg[ML_RD_NA]; /* uniform grid over the table's alpha range */
  double inv_step;            /* 1 / (alpha_deg[1] - alpha_deg[0]), 1/deg */
  double CL[ML_RD_NA];        /* the table's C_L there (beta = 0) */
  double wing[ML_NRD][ML_RD_NA], tail[ML_NRD][ML_RD_NA];
  double total[ML_NRD][ML_RD_NA];   /* wing + tail */
  double slope[ML_NRD][ML_RD_NA];   /* d total / d alpha_deg at the nodes */
  double by_node[ML_RD_NA][2][8];   /* total and slope again, node by node (the rest 0): the
                                       lanes of the step's AVX-512 copy */
  double zero_lift[ML_NRD];         /* at C_L = 0: what the derivatives fade to beyond the data */
  double wing_CL_alpha;             /* the lattice's lift slope of the wing, per rad */
  double ht_CL_alpha, fin_CL_alpha; /* the surfaces' lift slopes, per rad */
} ml_rotary;

typedef struct ml_aircraft {
  char name[64];
  double span_m, area_m2, length_m, chord_m; /* chord = area / span */
  double root_chord_m, tip_chord_m;          /* trapezoidal planform (0: not given; see uvlm.h) */
  double chi;               /* > 0: the aircraft file's chi (else (2/pi) C_L_alpha of the
                               aero table) */
  double chi_uvlm_CL_alpha; /* > 0: chi = uvlm, (2/pi) times this vortex-lattice lift slope
                               of the planform */
  double mass_kg;
  double inertia[3][3];             /* J about the c.g., body axes, kg m^2 */
  double apparent_mass[3][3];       /* M, symmetric, body axes, kg */
  int damping;                      /* rotary damping derivatives on (1) or off (0) */
  ml_damping_source damping_source; /* [damping] source: constants or geometry */
  double Clp, Clr, Cmq, Cnp, Cnr;   /* the constants */
  int has_tail;                     /* [tail] given */
  ml_tail tail;
  ml_rotary rotary;                           /* built at load when the tail is given */
  double de_max_deg, da_max_deg, dr_max_deg;  /* |deflection| limits */
  ml_envelope envelope;                       /* aerodynamics outside the table */
  ml_control_derivs control;                  /* Eq. 30's increments */
  ml_apparent_mass_model apparent_mass_model; /* the aircraft's default; a scenario may change it */
  char aero_source[256];                      /* where the table came from (for messages) */
  ml_aero_table aero;
} ml_aircraft;

/* The rotary derivatives at alpha (radians) from the aircraft's source: the constants, or the
 * geometry's table (a spline inside the table's alpha range; beyond it the edge value fades
 * into the zero-lift value over the envelope's blend_deg, so they are continuous everywhere).
 * Allocation-free. */
void ml_rotary_eval(const ml_aircraft *ac, double alpha, double d[ML_NRD]);
/* Build ac->rotary from the planform, the tail and the aero table (done by the aircraft
 * loader when [tail] is given). */
ml_status ml_rotary_build(ml_aircraft *ac, ml_error *err);

/* Set the apparent mass to M = diag(0, 0, M33_kg): the one normal-to-the-wing term the
 * paper's cases use (the scenario keys M33_kg and M33_over_m, the commands' --M33 options). */
void ml_aircraft_set_M33(ml_aircraft *ac, double M33_kg);
/* Clip controls to the aircraft's limits. */
ml_controls ml_controls_clip(const ml_aircraft *ac, ml_controls c);
/* The static body-axis coefficients of the whole envelope at (alpha, beta) in radians,
 * alpha in (-pi, pi], beta in [-pi/2, pi/2], with control increments (paper Eq. 30, ctl in
 * degrees, not clipped here): inside Table 1 the spline plus the increments, bit for bit;
 * outside, the extension of ml_envelope (continuous at the edge, dissipative, restoring).
 * Rotary damping is not included. Returns 1 when outside the data, else 0. */
int ml_aero_coefficients(const ml_aircraft *ac, double alpha, double beta, ml_controls ctl,
                         double coef[ML_NCOEF]);

#ifdef __cplusplus
}
#endif

#endif
