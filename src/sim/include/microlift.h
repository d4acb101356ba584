/* microlift.h: the flight-dynamics library of microlift.
 *
 * The physics is docs/model.md (the microlift model of de Divitiis): a 6-DOF
 * sailplane with an apparent-mass tensor M, the microlift force F_m and the reduced wind
 * gradient G that lags the true gradient with rate chi V / c.
 *
 * Shape of the library (after MuJoCo's model/data split):
 *   ml_model   everything fixed during a flight: aircraft, aero spline, wind fields, options,
 *              initial conditions, goal. Built once by ml_model_load(), then const and
 *              shareable between threads.
 *   ml_state   the integrated state plus time and the controls being held. Plain data, no
 *              pointers: copy it by value to save, restore or compare a flight bit by bit.
 *   ml_derived what a state implies (airspeed, alpha, forces, C_Lm, energy budget), computed
 *              on demand by ml_derive(); readers (CSV, TUI, renderer) use it.
 *   ml_step()  the only function that advances a flight: fixed-step classic RK4.
 *
 * Units are SI, angles in radians inside the state and derived quantities, except control
 * deflections, which are in degrees as in the paper's control-increment formulas. Earth axes
 * are NED (z down), body axes x forward, y right wing, z down.
 *
 * Functions that can fail return ML_OK (0) or an ml_status, and fill an ml_error with a
 * message a person can act on ("file:line: key: what was expected"). The library prints
 * nothing and keeps no process-wide state; a program calls ml_init() once at start-up.
 */
#ifndef MICROLIFT_H
#define MICROLIFT_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

#define ML_VERSION "0.1.0"
#define ML_G0 9.80665 /* standard gravity, m/s^2 */

/* ------------------------------------------------------------------ status and errors */

typedef enum ml_status {
  ML_OK = 0,
  ML_ERUNTIME = 1, /* a runtime failure: non-finite state, solver failure, I/O mid-run */
  ML_EINPUT = 2,   /* bad input or usage: the message names file, line and field */
} ml_status;

typedef struct ml_error {
  char msg[1024];
  ml_status code; /* the status the message goes with (set by ml_fail) */
} ml_error;

/* Call once at program start, before any other ml_ function and before any thread: turns
 * GSL's error handler off (by default it aborts the process). The library checks the status
 * of every GSL call itself and reports failures as an ml_status with a message, so it
 * expects the handler off; it never changes it itself (process-wide state). */
void ml_init(void);

/* Fill err (if not NULL) with code and a printf-style message; returns code for chaining.
 * Control bytes and broken UTF-8 in the message are escaped (as ml_escape does). */
ml_status ml_fail(ml_error *err, ml_status code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* The first len bytes of in (up to a NUL) into out as printable text: control bytes and
 * bytes that are not valid UTF-8 become \xNN. Truncated to fit size. */
void ml_escape(char *out, size_t size, const char *in, size_t len);

/* ------------------------------------------------------------------ output files (ml_outfile) */

/* Every file the program writes goes through one writer: a regular file (or a new one) is
 * written under PATH.tmp.PID beside it and renamed over it when whole, so a failed or
 * interrupted run never leaves a half-written file; a symbolic link is followed and its
 * target replaced that way in its own folder; a device, FIFO or socket is written through; a
 * folder is bad input. "-" is standard output. SIGINT, SIGTERM and SIGHUP remove the
 * temporary files of the open outputs when they end the process; a later run removes the
 * ones of processes that died, in the folders it writes to. See outfile.c. */
typedef enum ml_out_kind {
  ML_OUT_REPLACE, /* temporary file, renamed into place */
  ML_OUT_THROUGH, /* a device or FIFO, written directly */
  ML_OUT_SOCKET,  /* a Unix socket, connected to and written directly */
  ML_OUT_STDOUT,
} ml_out_kind;
typedef struct ml_outfile {
  FILE *f; /* write here (NULL for ml_outfile_open_named) */
  ml_out_kind kind;
  char path[1024];       /* as given, for messages */
  char target[1024];     /* path with its symbolic links followed */
  char tmp[1100];        /* the temporary file, or "" when written through */
  int is_open, fd, slot; /* the library's own (a zeroed ml_outfile is not open) */
} ml_outfile;
/* Open path for writing into o->f. ML_OK; ML_EINPUT (a folder, a folder that does not exist
 * or cannot be written) or ML_ERUNTIME with the message. */
ml_status ml_outfile_open(ml_outfile *o, const char *path, ml_error *err);
/* For another program that writes by name (PLplot, ffmpeg): o->tmp names the file it is to
 * write (for a device or FIFO a staging file that commit copies through); o->f is NULL. */
ml_status ml_outfile_open_named(ml_outfile *o, const char *path, ml_error *err);
/* Close and put the file in place (rename, or copy through). ML_OK or ML_ERUNTIME (write or
 * rename failed; the temporary file is removed). */
ml_status ml_outfile_commit(ml_outfile *o, ml_error *err);
/* Close and remove the temporary file (what went through to a device stays sent). Nothing
 * for an ml_outfile not open (zeroed, failed to open, or committed). */
void ml_outfile_abort(ml_outfile *o);
/* Before a long run: could path be written? Refuses a folder or an unwritable folder (ML_EINPUT)
 * without touching a FIFO or device. "-" and NULL pass. */
ml_status ml_outfile_check(const char *path, ml_error *err);

/* ------------------------------------------------------------------ small math (mlu_) */

void mlu_cross(const double a[3], const double b[3], double out[3]);
double mlu_dot(const double a[3], const double b[3]);
double mlu_norm(const double a[3]);
void mlu_mat_vec(const double m[3][3], const double v[3], double out[3]);
void mlu_mat_t_vec(const double m[3][3], const double v[3], double out[3]);
/* Word wrap: the length of the first line of s in at most width bytes, broken at the last
 * space that fits (a word longer than width is cut at width; trailing spaces dropped); *next
 * is where the rest begins, its leading spaces skipped. The one wrapper of the help text and the
 * terminal's panels. */
size_t mlu_wrap_line(const char *s, size_t width, const char **next);
/* FNV-1a, 64 bits, of n bytes at p, continuing from h (ML_FNV_START for a new hash): the
 * one hash of the state (ml_state_hash) and of the tests' pinned results. */
#define ML_FNV_START 1469598103934665603ull
uint64_t mlu_fnv1a(uint64_t h, const void *p, size_t n);
/* Cholesky factor of a symmetric positive definite 3x3 matrix (lower triangle in l).
 * Returns 0, or -1 if the matrix is not positive definite. */
int mlu_chol3(const double a[3][3], double l[3][3]);
/* Solve (l l^T) x = b for x, with l from mlu_chol3. */
void mlu_chol3_solve(const double l[3][3], const double b[3], double x[3]);
/* Earth-to-body rotation L of docs/model.md section 2 from 3-2-1 Euler angles (rad). */
void mlu_euler_to_dcm(double phi, double theta, double psi, double L[3][3]);
/* Unit quaternion (scalar first) of the same attitude, and back. */
void mlu_euler_to_quat(double phi, double theta, double psi, double q[4]);
void mlu_quat_to_dcm(const double q[4], double L[3][3]);
void mlu_dcm_to_euler(const double L[3][3], double *phi, double *theta, double *psi);
/* The angle equal to a modulo 2 pi that is nearest to ref. */
double mlu_unwrap(double a, double ref);

/* ------------------------------------------------------------------ atmosphere */

/* ISA density (kg/m^3) at geopotential altitude h (m); rho(1000) = 1.11164. The troposphere
 * to 11 km, the isothermal 216.65 K layer above it (positive and finite at any height). */
double ml_isa_density(double h_m);

/* ------------------------------------------------------------------ aerodynamic table */

enum { ML_AERO_NA = 11, ML_AERO_NB = 7 }; /* nodes after mirroring in beta */
enum { ML_CX, ML_CY, ML_CZ, ML_CL, ML_CM, ML_CN, ML_NCOEF };

/* Tensor-product natural cubic spline of the six body-axis coefficients over
 * alpha = -25..25 deg (step 5) and beta = -15..15 deg (step 5, mirrored from beta >= 0).
 * Built once with GSL's gsl_spline2d (bicubic); evaluation uses the same interpolant stored
 * as Hermite patches per cell, so the hot path is a few dozen multiplies (tested equal to
 * gsl_spline2d_eval). */
typedef struct ml_aero_table {
  double alpha_deg[ML_AERO_NA];
  double beta_deg[ML_AERO_NB];
  double node[ML_NCOEF][ML_AERO_NA][ML_AERO_NB]; /* mirrored table values */
  /* patch[i][j][w][k]: Hermite data of cell (i, j) for coefficient k: w = 0..3 corner values
   * f, 4..7 f_a * da, 8..11 f_b * db, 12..15 f_ab * da * db (corner c = (i + c%2, j + c/2));
   * the six coefficients innermost so one set of weights serves all six */
  double patch[ML_AERO_NA - 1][ML_AERO_NB - 1][16][ML_NCOEF];
  double CL_alpha_per_rad; /* slope of C_L = -Cz cos a + Cx sin a at alpha = beta = 0 */
  double d_alpha, d_beta;  /* grid steps, deg: the data's edges over 5 and 3 steps */
} ml_aero_table;

/* The data's edges, deg: |alpha| <= alpha_deg[NA - 1], |beta| <= beta_deg[NB - 1]. */
static inline double ml_aero_alpha_max(const ml_aero_table *t) {
  return t->alpha_deg[ML_AERO_NA - 1];
}
static inline double ml_aero_beta_max(const ml_aero_table *t) {
  return t->beta_deg[ML_AERO_NB - 1];
}

/* Parse the Table 1 CSV text (source names it in messages) and build the spline, on the
 * paper's grid (edges 25 and 15 deg). */
ml_status ml_aero_table_build(ml_aero_table *t, const char *csv_text, const char *source,
                              ml_error *err);
/* The same on a grid of the given edges: alpha = -alpha_max..alpha_max in 10 steps, beta =
 * 0..beta_max in 3 (the aircraft file's aero_alpha_max_deg, aero_beta_max_deg). */
ml_status ml_aero_table_build_grid(ml_aero_table *t, const char *csv_text, const char *source,
                                   double alpha_max_deg, double beta_max_deg, ml_error *err);
/* The table's spline at (alpha, beta) in degrees; outside the table the edge value is held
 * (the raw interpolant: the flight model uses ml_aero_coefficients, which extends the data to
 * the whole envelope) and *outside (if not NULL) is set to 1, else 0. */
void ml_aero_eval(const ml_aero_table *t, double alpha_deg, double beta_deg, double coef[ML_NCOEF],
                  int *outside);
/* Same, with the partial derivatives d/dalpha and d/dbeta (per degree). */
void ml_aero_eval_deriv(const ml_aero_table *t, double alpha_deg, double beta_deg,
                        double coef[ML_NCOEF], double d_alpha[ML_NCOEF], double d_beta[ML_NCOEF]);

/* ------------------------------------------------------------------ aircraft */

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
  double CL[ML_RD_NA];        /* the table's C_L there (beta = 0) */
  double wing[ML_NRD][ML_RD_NA], tail[ML_NRD][ML_RD_NA];
  double total[ML_NRD][ML_RD_NA];   /* wing + tail */
  double slope[ML_NRD][ML_RD_NA];   /* d total / d alpha_deg at the nodes */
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

/* The built-in ASH-26E-like aircraft (assets/aircraft/ash26e.ini, compiled in). */
ml_status ml_aircraft_default(ml_aircraft *ac, ml_error *err);
/* The text of an aircraft file named source (its aero_table is read relative to source). */
ml_status ml_aircraft_parse(ml_aircraft *ac, const char *text, const char *source, ml_error *err);
/* An aircraft file (INI) or a built-in name ("ash26e"). */
ml_status ml_aircraft_load(ml_aircraft *ac, const char *name_or_path, ml_error *err);
/* Set the apparent mass to M = diag(0, 0, M33_kg): the one normal-to-the-wing term the
 * paper's cases use (the scenario keys M33_kg and M33_over_m, the commands' --M33 options). */
void ml_aircraft_set_M33(ml_aircraft *ac, double M33_kg);
/* Geometric estimate of M33 (paper Eq. 2): rho (pi/4) S c, at density rho. */
double ml_apparent_mass_estimate(const ml_aircraft *ac, double rho);
/* Clip controls to the aircraft's limits. */
ml_controls ml_controls_clip(const ml_aircraft *ac, ml_controls c);
/* The static body-axis coefficients of the whole envelope at (alpha, beta) in radians,
 * alpha in (-pi, pi], beta in [-pi/2, pi/2], with control increments (paper Eq. 30, ctl in
 * degrees, not clipped here): inside Table 1 the spline plus the increments, bit for bit;
 * outside, the extension of ml_envelope (continuous at the edge, dissipative, restoring).
 * Rotary damping is not included. Returns 1 when outside the data, else 0. */
int ml_aero_coefficients(const ml_aircraft *ac, double alpha, double beta, ml_controls ctl,
                         double coef[ML_NCOEF]);

/* ------------------------------------------------------------------ wind fields */

typedef enum ml_wind_kind {
  ML_WIND_CALM,
  ML_WIND_UNIFORM,  /* constant wind vector */
  ML_WIND_GRADIENT, /* w = grad (r - point), any 3x3 gradient */
  ML_WIND_SIN2,     /* updraft A sin^2(pi (s - start)/width) for start <= s <= start + width */
  ML_WIND_SHARP,    /* updraft A for s >= start: a step, entering G as an event */
  ML_WIND_THERMAL,  /* Gaussian column: U = core exp(-d^2 / radius^2) */
  ML_WIND_RANDOM,   /* sum of smooth cosine modes of updraft, reproducible from a seed */
} ml_wind_kind;

enum { ML_MAX_WINDS = 16, ML_MAX_MODES = 32 };

typedef struct ml_wind_field {
  ml_wind_kind kind;
  char name[48];
  double wind_ned[3];             /* UNIFORM: wind vector, m/s, NED */
  double grad[3][3];              /* GRADIENT: d w_i / d x_j, 1/s, NED */
  double point[3];                /* GRADIENT: where the wind is zero (NED, m) */
  double extent_m;                /* GRADIENT: 0 unbounded, else the field is windowed by
                                   * exp(-s^2 / (2 extent^2)), s the horizontal distance
                                   * from point along the updraft's gradient */
  int axis;                       /* SIN2, SHARP: 0 = across x (s = x), 1 = across y (s = y) */
  double amplitude_mps;           /* SIN2, SHARP: updraft A (positive up) */
  double start_m;                 /* SIN2, SHARP: s0 */
  double width_m;                 /* SIN2: H */
  double center_m[2];             /* THERMAL: (x, y) */
  double radius_m;                /* THERMAL: 1/e radius; RANDOM: smallest wavelength */
  double core_mps;                /* THERMAL: updraft at the centre; RANDOM: rms updraft */
  uint64_t seed;                  /* RANDOM */
  int n_modes;                    /* RANDOM */
  double mode_k[ML_MAX_MODES][2]; /* wavenumbers, rad/m */
  double mode_amp[ML_MAX_MODES];  /* m/s */
  double mode_phase[ML_MAX_MODES];
} ml_wind_field;

/* Fill the modes of a RANDOM field from its seed, n_modes, radius_m and core_mps; ML_ERUNTIME
 * when the generator cannot be allocated. */
ml_status ml_wind_random_build(ml_wind_field *f, ml_error *err);
/* Add this field's wind (NED, m/s) and gradient (d w_i/d x_j) at r (NED, m). A sharp-edged
 * gust adds its wind but no gradient: its Dirac gradient enters G through ml_step's event. */
void ml_wind_field_add(const ml_wind_field *f, const double r[3], double w[3], double grad[3][3]);

/* ------------------------------------------------------------------ the model */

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

typedef struct ml_model {
  char name[64];
  char description[512];
  char source[256]; /* file path or "builtin:NAME" */
  double duration_s;
  double step_s; /* fixed RK4 step */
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

/* A scenario: a built-in name (see ml_builtin_scenario_names) or a path to an INI file.
 * sets[] are "section.key=value" overrides applied after the file and checked like it. */
ml_status ml_model_load(ml_model *m, const char *name_or_path, const char *const *sets, int n_sets,
                        ml_error *err);
/* Parse scenario text; source names it in messages. */
ml_status ml_model_parse(ml_model *m, const char *text, const char *source, const char *const *sets,
                         int n_sets, ml_error *err);
/* NULL-terminated list of built-in scenario names; the default is the first. */
const char *const *ml_builtin_scenario_names(void);
/* The text of a built-in scenario (or aircraft "aircraft/ash26e"), or NULL. */
const char *ml_builtin_text(const char *name);
/* The text of a compiled-in file by its path in the repository ("assets/ghosts/...",
 * "scenarios/..."), or NULL. */
const char *ml_builtin_file(const char *path);
#define ML_DEFAULT_SCENARIO "gust-practice"
/* The wind of all the model's fields at r (NED, m): w (NED, m/s) and its gradient
 * grad[i][j] = d w_i / d x_j (1/s), both set (not added to). What the aircraft flies through;
 * the front ends draw it from here. */
void ml_wind_at(const ml_model *m, const double r[3], double w[3], double grad[3][3]);
/* Read a whole text file into a malloc'd, NUL-terminated string (the caller frees it);
 * NULL with err filled (ML_EINPUT: cannot open or read, larger than 64 MiB, a NUL byte;
 * ML_ERUNTIME: out of memory). */
char *ml_read_file(const char *path, ml_error *err);

/* ------------------------------------------------------------------ state */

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
  double t; /* simulated time, s */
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

/* ------------------------------------------------------------------ derived quantities */

typedef struct ml_derived {
  double V;               /* airspeed |v_r|, m/s */
  double alpha, beta;     /* rad */
  double phi, theta, psi; /* rad; psi continuous (unwrapped) */
  double h;               /* altitude, m */
  double L[3][3];         /* Earth-to-body rotation */
  double v_r[3];          /* air-relative velocity, body axes */
  double v_earth[3];      /* inertial velocity, Earth axes */
  double wind[3];         /* w_g at the c.g., NED */
  double wind_grad[3][3];
  double updraft;    /* U = -w_z, m/s, positive up */
  double dUdx, dUdy; /* updraft gradient, 1/s */
  double rho, qbar;
  double coef[ML_NCOEF]; /* total body-axis coefficients (table + controls + damping) */
  int out_of_table;
  double F_aero[3];   /* F_A, body, N */
  double Q_aero[3];   /* aerodynamic moment, body, N m */
  double Q_munk[3];   /* Munk moment (0 when off) */
  double F_m_hat[3];  /* M L G L^T v */
  double F_m[3];      /* microlift, body, N */
  double Fm_N;        /* |F_m| */
  double CL, CD, CLm; /* circulation lift, drag, signed microlift coefficients */
  double LD;          /* CL / CD */
  double nz;          /* load factor along -z_B (accelerometer), g */
  double ht;          /* energy height h + |v|^2/2g + omega.J omega / 2mg, m */
  double sink;        /* -dh/dt, m/s */
  double vario;       /* dh/dt, m/s */
  double te_vario;    /* d h_t / dt, m/s */
  double netto;       /* air mass vertical speed estimate: te_vario + still-air sink */
  double beta_star;   /* Eq. 22 sideslip for maximum microlift, rad */
  double vdot[3], omegadot[3];
  double P_aero, P_microlift, P_apparent, P_moment; /* W */
  double P_artefact;        /* part of P_apparent from the PAPER model's omega x (M v_r), W */
  double P_air, P_drag;     /* P_aero = P_air + P_drag: F_A . L w_g and F_A . v_r, W */
  double E_flow;            /* 1/2 v_r . M v_r, J */
  double E_total;           /* m g h + 1/2 m |v|^2 + 1/2 omega.J omega, J */
  double E_conserved;       /* m g h + 1/2 v.M_T v + 1/2 omega.J omega, J */
  double ht_gain[ML_NWORK]; /* work[] / (m g): metres of h_t (index ML_WORK_*) */
  ml_controls ctl;
} ml_derived;

/* Derivatives of the integrated vector at state s with controls ctl; fills d (if not NULL). */
void ml_derivatives(const ml_model *m, const ml_state *s, ml_controls ctl, ml_xvec *dx,
                    ml_derived *d);
/* Derived quantities of s with its held controls. */
void ml_derive(const ml_model *m, const ml_state *s, ml_derived *d);
/* Still-air sink rate (m/s) of the trimmed calm glide at true airspeed V and altitude h, from
 * the polar that ml_model_finish() builds (for the netto variometer). The trim depends on
 * qbar only, so the polar is kept against equivalent airspeed and holds at any altitude.
 * NAN outside the trimmable range. */
double ml_still_air_sink(const ml_model *m, double V_mps, double h_m);
/* The 1 g stall speed (true airspeed, m/s) at altitude h: the speed at which the weight needs
 * the largest lift coefficient of the aerodynamic data (beta = 0, no controls). */
double ml_stall_speed(const ml_model *m, double h_m);
/* The same polar's minimum sink rate (m/s) at altitude h, and the true airspeed it is flown
 * at (V_mps may be NULL). NAN when the model has no polar. */
double ml_min_sink(const ml_model *m, double h_m, double *V_mps);

/* The flight score (docs/model.md section 12): the energy height gained against the best
 * still-air glide over the same time (the polar's minimum sink), counting physical sources only.
 * The h_t that the PAPER model's unbalanced apparent-mass term supplied is reported beside it,
 * never in it; the h_t gained while outside the aerodynamic data is reported so a reader can flag
 * it. Every figure in metres of h_t. */
typedef struct ml_score {
  double ht_gained; /* h_t(t) - h_t(0) */
  double reference; /* what the minimum-sink glide loses in t, at the lower of the start's
                     * and the present altitude (> 0) */
  double score;     /* ht_gained + reference - artefact (NAN when no reference glide) */
  double artefact;  /* from the PAPER model's omega x (M v_r): not physics, not scored */
  double microlift; /* from the microlift force */
  double air;       /* the moving air's work on the aerodynamic force (updrafts, gusts) */
  double drag;      /* the aerodynamic force's work in the air's frame (never positive in
                       still air), with the moments' work */
  double flow;      /* the apparent mass's exchange with the flow, artefact excluded */
  double outside;   /* net gain while outside the aerodynamic data (flag it when > 0.05) */
} ml_score;
/* Score of a flight that started at d0 (its derived quantities at t = 0) and is now at d
 * (derived from the state at t). */
void ml_flight_score(const ml_model *m, const ml_derived *d0, const ml_derived *d, double t_s,
                     ml_score *out);

/* ------------------------------------------------------------------ control laws */

/* A control law is a function of time evaluated at each RK4 stage time. */
typedef ml_controls (*ml_law_fn)(const void *law, double t_s);
/* Where a law jumps, a step sees it as a function on its own interval [t, t + dt]: stage 1
 * takes the right limit at t (at), stage 4 the left limit at t + dt (left, when the law has
 * jumps; NULL for a continuous law). A step table with its jumps on step boundaries then
 * integrates like key input, exactly; a jump strictly inside a step is right-continuous. */
typedef struct ml_control_source {
  ml_law_fn at; /* NULL: hold s->ctl over the step (keyboard input) */
  const void *law;
  ml_law_fn left; /* the left limit at t (NULL: the law is continuous, at serves) */
} ml_control_source;

/* A table of absolute deflections, linear in time, right-continuous where two rows share a
 * time, held beyond its ends. Loaded from CSV t_s,de_deg,da_deg,dr_deg. */
typedef struct ml_control_table {
  int n;
  double *t, *de, *da, *dr;
  struct ml_spline_law *spline; /* node form (see ml_spline_law): evaluated as that spline;
                                   t..dr then hold it sampled every 0.01 s, for readers */
} ml_control_table;
ml_status ml_control_table_load(ml_control_table *tab, const char *path, ml_error *err);
ml_status ml_control_table_parse(ml_control_table *tab, const char *text, const char *source,
                                 ml_error *err);
void ml_control_table_free(ml_control_table *tab);
ml_controls ml_control_table_at(const void *tab, double t_s);
/* The table's left limit at t (the value just before a jump at t). */
ml_controls ml_control_table_left(const void *tab, double t_s);
/* The control source that flies a table (right limits at stage 1, left at stage 4). */
ml_control_source ml_control_table_source(const ml_control_table *tab);

/* ------------------------------------------------------------------ stepping */

typedef enum ml_step_result {
  ML_STEP_OK = 0,
  ML_STEP_GROUND = 1,    /* h <= 0 after the step */
  ML_STEP_NONFINITE = 2, /* the state is no longer finite */
} ml_step_result;

/* Advance s by one fixed step m->step_s with classic RK4. Controls: from src at each stage
 * time if src and src->at are set (and s->ctl is set to the law at the step's end), else
 * s->ctl held over the step. Sharp-edged gusts crossed during the step split it at the
 * crossing and apply their jump to G there. Never allocates. */
ml_step_result ml_step(const ml_model *m, ml_state *s, const ml_control_source *src);

/* Flights advanced together: ML_BATCH_LANES of them per group, in vector lanes (two: the
 * SSE2 registers every x86-64 has; four lanes, done in halves or with AVX2, measured slower
 * on these equations, whose table lookups and libm calls are per flight anyway). */
enum { ML_BATCH_LANES = 2 };
/* Advance n independent flights of m by one step each: s[i] with control source src[i]
 * (src NULL, or src[i] NULL: s[i]'s held controls), res[i] what ml_step returns for it.
 * Each flight's new state is, to the bit, the one ml_step gives it alone; the flights may
 * be at different times. Never allocates. */
void ml_step_batch(const ml_model *m, int n, ml_state *const s[],
                   const ml_control_source *const src[], ml_step_result res[]);

/* ------------------------------------------------------------------ glide trim */

typedef struct ml_glide_trim {
  double V, h;
  double alpha, theta, gamma; /* rad; gamma = theta - alpha (negative in a glide) */
  double de;                  /* deg */
  double sink, LD;
  double residual[3]; /* x force, z force (N) and pitching moment (N m) */
  int iterations;
} ml_glide_trim;

/* Wings-level steady glide in calm air at airspeed V and altitude h, with the model's
 * aircraft (apparent mass does not enter: no rotation, no gradient). */
ml_status ml_trim_glide(const ml_model *m, double V_mps, double h_m, ml_glide_trim *out,
                        ml_error *err);

/* ------------------------------------------------------------------ steady analyses */
/* docs/model.md section 8 (the paper's Figs. 4 and 5): trim in a constant updraft gradient, and
 * drag polars and hodographs with a constant microlift coefficient. */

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

/* ------------------------------------------------------------------ linear modes */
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
/* The state at trim + y (Euler angles converted to the quaternion; the trim's controls), at
 * (0, 0, -h - y_h) in still air: with a wind there, v is taken as the air-relative velocity. */
void ml_modes_state(const ml_modes *md, const double y[ML_LIN_N], ml_state *s);
/* The deviation y of a state from the trim (Euler angles from the quaternion, psi continuous). */
void ml_modes_deviation(const ml_modes *md, const ml_state *s, double y[ML_LIN_N]);
/* The modal coordinate z = w . y of mode k (complex: re, im). */
void ml_modes_coordinate(const ml_modes *md, int k, const double y[ML_LIN_N], double *z_re,
                         double *z_im);

/* ------------------------------------------------------------------ handling (handling.c) */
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

/* ------------------------------------------------------------------ trajectory CSV */

/* The trajectory CSV: a comment line (# microlift trajectory: scenario, apparent-mass model,
 * M33, step), the header row, and one row per call of ml_csv_row. */
void ml_csv_header(FILE *f, const ml_model *m);
void ml_csv_row(FILE *f, const ml_model *m, const ml_state *s, const ml_derived *d);

/* The one number parser of the library and the commands (files, options, key scripts):
 * text is one finite number, blanks around it allowed, in any form strtod reads (not inf or
 * nan). A value below the smallest normal double is the subnormal or zero strtod gives (the
 * writers print such values with %.10g); one beyond the largest is an error. Returns 0, or -1
 * with *out unchanged. */
int ml_parse_number(const char *text, double *out);
/* The one CSV line reader: split line in place at its commas into field[0 .. max-1], each
 * trimmed of blanks (spaces, tabs, a trailing carriage return); returns the number of fields
 * on the line, which may be more than max (those are not stored). No quoting: our files have
 * none. */
int ml_csv_split(char *line, char **field, int max);
/* The next line of a text: the characters at *text up to its '\n' (or the end of the text),
 * without the '\n', copied into buf (size bytes) with a terminating NUL, and *text moved past
 * the line. Returns the line's length; a length >= size means it does not fit, and then buf
 * and *text are left as they were. */
size_t ml_text_line(const char **text, char *buf, size_t size);

/* FNV-1a hash of a state's bits (for determinism tests). */
uint64_t ml_state_hash(const ml_state *s);

/* ------------------------------------------------------------------ optimal manoeuvres */
/* docs/model.md section 9: maximize the final altitude over control laws given as node values
 * joined by a natural cubic spline, subject to final conditions (the scenario's [goal]) and path
 * constraints. */

enum { ML_LAW_MAX_NODES = 64 };
/* What a control-law file may ask for: node times within the longest flight (a scenario's
 * duration_s is at most a day), at most this many table rows, and a spline law's rows for
 * readers (ml_control_table) at most this many samples (every 0.01 s, or sparser for a long
 * law), so that a file of a few bytes cannot ask for gigabytes. */
#define ML_LAW_MAX_TIME_S 86400.0
enum { ML_TABLE_MAX_ROWS = 2000000, ML_LAW_MAX_SAMPLES = 100000 };

/* Spline-node control law: for each control (de, da, dr) the values at n nodes t_0 < ... <
 * t_{n-1} (the optimizer uses n equally spaced nodes over [0, T], both ends included), joined
 * by a natural cubic spline (GSL cspline), clipped to +-limit, held beyond the end nodes.
 * Evaluated at RK4 stage times through ml_control_source (at = ml_spline_law_at). Evaluation
 * changes nothing, so one law may be shared between threads. */
typedef struct ml_spline_law {
  int n;                            /* nodes per control, 3..ML_LAW_MAX_NODES */
  double t[ML_LAW_MAX_NODES];       /* node times, s, increasing */
  double node[3][ML_LAW_MAX_NODES]; /* de, da, dr at the nodes, deg */
  double limit[3];                  /* |de|, |da|, |dr| clip, deg */
  void *spline[3];                  /* GSL gsl_spline per control, owned */
  int zero[3];                      /* the control's nodes are all +0 (set by update) */
} ml_spline_law;

/* Allocate a law of n nodes over [0, T] (t_k = k T / (n - 1)) with all node values 0. */
ml_status ml_spline_law_init(ml_spline_law *law, int n, double T_s, const double limit_deg[3],
                             ml_error *err);
/* Rebuild the splines after law->node (or law->t) changed. */
void ml_spline_law_update(ml_spline_law *law);
void ml_spline_law_free(ml_spline_law *law);
ml_controls ml_spline_law_at(const void *law, double t_s);

/* The control-law file in node form (what `optimize` writes; ml_control_table_load reads it):
 *   # law = spline-nodes
 *   # limits_deg = DE,DA,DR          (optional: the clip; default none)
 *   t_s,de_deg,da_deg,dr_deg
 *   one row per node (numbers written with 17 digits, so the law is read back bit for bit)
 *   # law = sampled                  (optional: the law sampled for people and plots; ignored
 *   t_s,de_deg,da_deg,dr_deg          when reading)
 *   rows ...
 * comment lines (#) anywhere. */
int ml_spline_law_is_node_file(const char *text);
ml_status ml_spline_law_parse(ml_spline_law *law, const char *text, const char *source,
                              ml_error *err);
/* Write the node form; comment (may be NULL, may hold several lines) goes first as # lines;
 * sample_s > 0 adds the sampled section at that interval. Returns 0, or -1 on a write error. */
int ml_spline_law_write(FILE *f, const ml_spline_law *law, const char *comment, double sample_s);

typedef struct ml_opt_options {
  int nodes;       /* nodes per control (default 10) */
  int threads;     /* finite-difference workers (default 2) */
  int restarts;    /* extra local searches from perturbed seeds (default 0) */
  uint64_t seed;   /* of the restarts' perturbations (deterministic) */
  int max_evals;   /* objective evaluations per local search (default 400) */
  int central;     /* central differences (default forward) */
  int fd_only;     /* 1: finite differences even where exact gradients are written (0) */
  int search;      /* 1: seed with turns and S-turns and keep the best (default); 0: start
                      from the warm start or the trimmed controls only */
  double fd_step;  /* finite-difference step on node values scaled by their limit (1e-6) */
  double tol;      /* feasibility asked of the solver, scaled units (1e-7) */
  int coarse;      /* search on a step this many times the scenario's, then refine the
                      optimum on the scenario's step (1: off; default 0: automatic, 4 in
                      calm air, else as large as keeps G's RK4 accurate up to 20 m/s) */
  double accept;   /* converged only if every final residual <= accept (1e-4) */
  double sample_s; /* path-constraint sampling interval, s (0.05) */
  double window_s; /* path constraints: max over windows of this length, s (0.5) */
  double alpha_max_deg, beta_max_deg, theta_max_deg, phi_max_deg; /* 25, 15, 60, 60 */
  /* progress (may be NULL: silent): called from the calling thread after each stage of the
   * search with a one-line report (no newline), ctx passed back */
  void (*progress)(void *ctx, const char *line);
  void *progress_ctx;
} ml_opt_options;
void ml_opt_defaults(ml_opt_options *o);

/* A local or global optimum found, with what its flight achieves. */
typedef struct ml_opt_result {
  int n;                            /* nodes per control */
  double node[3][ML_LAW_MAX_NODES]; /* de, da, dr node values, deg */
  double h0_m, hT_m, gain_m;        /* h(0), h(T), h(T) - h(0) */
  double ht_gain_m;                 /* h_t(T) - h_t(0) */
  double residual[ML_GOAL_N];       /* final value - goal, m/s, deg, deg/s (0 if not imposed) */
  double max_residual;              /* max |residual| */
  double path_excess;               /* worst excess over a path limit, deg (<= 0: inside) */
  int converged;                    /* solver stopped at a tolerance, feasible within accept */
  int nlopt_code;                   /* the last local search's nlopt_result */
  long evaluations;                 /* simulated flights (a tangent flight counts as one) */
  long tangent_flights;             /* of which tangent-linear flights (exact gradients) */
  long gradients;                   /* Jacobians evaluated (values and constraints) */
  char gradient_method[128];        /* "exact (...)" or "finite differences (why)" */
  double wall_s;
  char message[256];
} ml_opt_result;

/* Optimize the model's [goal] (objective max_altitude) over spline-node laws. warm (NULL for
 * none) is a starting law, e.g. the optimum of a related problem (continuation); with search
 * on, seeds are tried too and the best feasible optimum is kept. Returns ML_OK with
 * res->converged telling whether it succeeded (the best attempt is in res either way), or an
 * error for bad input (no goal, bad options). */
ml_status ml_optimize(const ml_model *m, const ml_opt_options *o, const ml_opt_result *warm,
                      ml_opt_result *res, ml_error *err);

/* The law of a result (over [0, duration] of m, clipped to m's limits). */
ml_status ml_opt_law(const ml_model *m, const ml_opt_result *r, ml_spline_law *law, ml_error *err);

#ifdef __cplusplus
}
#endif

#include "uvlm.h" /* the unsteady vortex-lattice solver that validates the model */
#endif
