/* session.h: one flight of a scenario, as every front end flies it (fly, replay, sim,
 * lessons, the optimizer's result flight).
 *
 * An ml_session holds the model and the lesson (read from one parse of the scenario), the
 * state and its derived values, the control source, the ghost, the statistics, the end
 * policy and the lesson's measure. It is plain data apart from the model it may own and the
 * ghost's law: ml_session_step() never allocates. The stages of a flight:
 *   ml_session_open / ml_session_use   the model (owned, or the caller's) and the lesson
 *   ml_session_start                   the initial state, its derived values, statistics
 *   ml_session_step                    one fixed step of ml_step, then the statistics, the
 *                                      lesson's measure, the track, the ghost, the end policy
 *   ml_session_score, ml_session_verdict  what the flight earned
 * The front ends read the members; only the controls are theirs to write (ml_session_hold
 * between steps, or a law in src). */
#ifndef MICROLIFT_SESSION_H
#define MICROLIFT_SESSION_H

#include <stdint.h>

#include "microlift/core/aircraft.h"
#include "microlift/core/control_law.h"
#include "microlift/core/derived.h"
#include "microlift/core/model.h"
#include "microlift/core/state.h"
#include "microlift/core/status.h"
#include "microlift/io/control_table.h"
#include "microlift/io/lesson.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Why a flight ended (ML_END_NONE while it flies). */
typedef enum ml_end {
  ML_END_NONE = 0,
  ML_END_DURATION,  /* the scenario's duration is flown */
  ML_END_GROUND,    /* h <= 0 after a step */
  ML_END_NONFINITE, /* the state became non-finite: the session keeps the last finite one */
  ML_END_OVERSPEED, /* airspeed above the policy's v_max_mps: the airframe would not survive */
  ML_END_OUTSIDE,   /* longer than the policy's outside_max_s well outside the aero data */
  ML_END_STOPPED,   /* the front end stopped it (quit, restart, a key script used up) */
  ML_END_COUNT
} ml_end;

/* "flying", "end of scenario", "ground contact", "non-finite state", "airframe overspeed",
 * "too long outside the aerodynamic data", "stopped". */
const char *ml_end_name(ml_end e);
/* ML_ERUNTIME for the ends that are failures of the flight (non-finite, overspeed), whose
 * message is in the session's end_msg; ML_OK for the others. */
ml_status ml_end_status(ml_end e);

/* 1 where the angles (rad) are well outside the model's aerodynamic data: more than
 * ML_WELL_OUTSIDE_MARGIN_DEG beyond the table's alpha or beta edge. */
int ml_well_outside(const ml_model *m, double alpha, double beta);

/* Airspeed at which a flight ends as an airframe failure (a spiral dive left alone); the
 * reduced-gradient lag rate chi V / c also outruns the fixed RK4 step near 90 m/s. */
#define ML_V_BREAK_MPS 80.0
/* "Well outside" the aerodynamic data: this far beyond its edges (the aircraft file's
 * aero_alpha_max_deg and aero_beta_max_deg, 25 and 15 deg for the ASH 26 E), where the
 * envelope's extension rather than the table flies the glider, deg. */
#define ML_WELL_OUTSIDE_MARGIN_DEG 5.0
/* A lesson flight longer than this well outside the data does not pass, s. */
#define ML_LESSON_OUTSIDE_S 1.0
/* The default end of a flight that stays well outside the data this long at a stretch, s: a
 * stall break or a flick through the edge is over in a second or two, a spin's turn takes
 * three to six; ten seconds out is a spin, a tumble or a tail slide that the model (an
 * extension beyond the wind-tunnel data) cannot speak for, so the flight ends and says so. */
#define ML_OUTSIDE_MAX_S 10.0
/* Peak hold of the microlift vario and the C_Lm peak, s (a 0.1 s gust pulse stays readable). */
#define ML_PEAK_HOLD_S 2.0
/* A horizontal updraft gradient below this (1/s, about 3 % of a practice band's steepest
 * slope) has no direction: no crossing angle. */
#define ML_FLAT_GRADIENT_1PS 0.002

typedef struct ml_end_policy {
  double v_max_mps;     /* overspeed above this (default ML_V_BREAK_MPS) */
  double outside_max_s; /* > 0: end after this long at a stretch well outside the data
                         * (default ML_OUTSIDE_MAX_S); 0: never */
} ml_end_policy;

/* The ground track, sampled for drawing: every every_s of simulated time, thinned by two
 * when full. */
enum { ML_TRACK_MAX = 1200 };
typedef struct ml_track {
  int n;
  double every_s;                         /* sampling interval (doubles when thinned) */
  double next_t;                          /* next sample time */
  float x[ML_TRACK_MAX], y[ML_TRACK_MAX]; /* NED, m */
  float h[ML_TRACK_MAX], s[ML_TRACK_MAX]; /* altitude, distance flown over ground (m) */
  double dist, px, py;                    /* distance so far, last position */
} ml_track;

/* Running statistics of a flight (from the start, or the last finite state). */
typedef struct ml_flight_stats {
  double max_clm;        /* C_Lm of largest magnitude (signed) */
  double max_fm;         /* largest |F_m|, N */
  double ht_max;         /* largest h_t, m */
  double min_nz, max_nz; /* load factor range, g */
  int left_data;         /* the flight went outside the aerodynamic data at some time */
  double outside_s;      /* time well outside it, s */
  double outside_run_s;  /* the present stretch well outside it, s (0: inside) */
  /* peak holds over ML_PEAK_HOLD_S of simulated time */
  double ml_vario;                   /* P_microlift / (m g): microlift's share of the climb, m/s */
  double ml_vario_pk, ml_vario_pk_t; /* largest |.| in the hold, and when it was taken */
  double clm_pk, clm_pk_t;
} ml_flight_stats;

/* The lesson's measure over its window (ml_lesson's from_s .. to_s). */
typedef struct ml_lesson_run {
  int open;          /* the window has opened */
  double value;      /* the measure so far (NAN before the window opens) */
  double ml0, ht0;   /* h_t from microlift and h_t when the window opened, m */
  double wsum, csum; /* weights and weighted sums of the means */
  double outside_s;  /* time well outside the aerodynamic data inside the window, s: the
                      * verdict's rule counts only what the lesson measures */
  int side;          /* reversal_beta_deg: the side last banked beyond the mark (+1 right) */
  int reversals;     /* and the reversals flown */
} ml_lesson_run;

/* A control law flown alongside, on the same model, as a shadow flight. */
typedef struct ml_ghost {
  int loaded;
  int done; /* the ghost's flight ended (duration, ground, non-finite) */
  ml_control_table law;
  ml_control_source src;
  ml_state s;
  ml_derived d;
  double h0, ht0;
  ml_track track;
  char scenario[64]; /* the scenario the ghost belongs to: it flies only there */
  char law_for[64];  /* the scenario its file says it was optimized for ("" unknown) */
  char path[256];
} ml_ghost;

typedef struct ml_session {
  const ml_model *model; /* the model flown */
  ml_model *owned;       /* the same, when the session loaded it (ml_session_open), else NULL;
                            options may be changed here before ml_session_start */
  char scenario[256];    /* the name or path it was loaded from */
  ml_lesson lesson;      /* present = 0: no lesson */
  ml_end_policy policy;
  ml_control_source src; /* src.at NULL: s.ctl is held over each step (ml_session_hold) */
  ml_state s;
  ml_derived d;  /* of s */
  ml_derived d0; /* at the start */
  ml_flight_stats st;
  ml_lesson_run lr;
  ml_track track;
  ml_ghost ghost;
  ml_end ended;
  char end_msg[200];    /* why a failed flight failed, with its figures ("" for the others) */
  uint64_t text_hash;   /* FNV-1a (mlu_fnv1a) of the scenario's text as read, before --set */
  const char *practice; /* a lesson flown as practice, why (its verdict is shown, never
                         * recorded as a pass): --set, or a text other than the built-in
                         * lesson of its name; NULL for the built-in lesson as it is */
} ml_session;

/* The default policy: overspeed at ML_V_BREAK_MPS, ML_OUTSIDE_MAX_S at a stretch well outside
 * the data. */
ml_end_policy ml_end_policy_default(void);

/* Load a scenario (built-in name or .ini path, with --set overrides that apply to the model
 * and the lesson alike) with one parse: the session owns the model. Then ml_session_start. */
ml_status ml_session_open(ml_session *ss, const char *scenario, const char *const *sets, int n_sets,
                          ml_error *err);
/* A session on the caller's model (kept, not copied, not freed) and lesson (copied; NULL for
 * none). */
void ml_session_use(ml_session *ss, const ml_model *m, const ml_lesson *l);
/* Fly the control law in path as the ghost (read by ml_file_read: a built-in's name, such as
 * lesson-6-ghost-case2, or a path; assets/ghosts/... is the built-in where no file is there).
 * It flies while the session's model has the name it was loaded
 * under. */
ml_status ml_session_load_ghost(ml_session *ss, const char *path, ml_error *err);
/* The ghost is loaded and belongs to the model flown (so it flies). */
int ml_session_ghost_flies(const ml_session *ss);
/* Begin a flight: the initial state (controls from src at t = 0 when it has a law), its
 * derived values, the statistics, the lesson's window, the tracks, the ghost. An error
 * (ML_EINPUT or ML_ERUNTIME, as ml_state_init says) leaves the session ended. */
ml_status ml_session_start(ml_session *ss, ml_error *err);
/* Hold the controls c from now (keyboard input between steps). At the start (no step taken)
 * the start's derived values and statistics are taken again with them. */
void ml_session_hold(ml_session *ss, ml_controls c);
/* One fixed step (nothing once ended). Returns why the flight ended, ML_END_NONE while it
 * flies. On a non-finite state the session keeps the state before the step. */
ml_end ml_session_step(ml_session *ss);
/* End the flight from the front end (ML_END_STOPPED), unless it has ended. */
void ml_session_stop(ml_session *ss);
/* The flight's score so far (ml_flight_score from the start to now): the one place the
 * session's score is computed. */
void ml_session_score(const ml_session *ss, ml_score *out);
/* The lesson's verdict: 1 passed, 0 failed (also when the flight spent more than
 * ML_LESSON_OUTSIDE_S well outside the aerodynamic data, or an energy measure passes only with
 * the energy gained outside it), -1 no lesson or no value yet. */
int ml_session_verdict(const ml_session *ss);
/* The lesson's value as judged: NAN without one or when the flight is void (over
 * ML_LESSON_OUTSIDE_S of the window well outside the data); an energy measure less the energy
 * gained outside the data. The verdict passes this value. */
double ml_session_valid_value(const ml_session *ss);
/* The FNV-1a hash (mlu_fnv1a) of the built-in scenario name's text into *hash: 0, or -1 if
 * name is no built-in scenario. A session is practice unless its text hashes the same. */
int ml_builtin_scenario_hash(const char *name, uint64_t *hash);
/* Free what the session owns (the model it loaded, the ghost's law) and zero it. */
void ml_session_close(ml_session *ss);

/* The horizontal updraft gradient's size (1/s) and the angle (deg, 0..90, 90: square on) at
 * which the ground track of d crosses the lines of equal updraft; NAN where the gradient is
 * below ML_FLAT_GRADIENT_1PS or the aircraft hardly moves over the ground. */
double ml_crossing_deg(const ml_derived *d, double *grad_1ps);

/* Fly the model's initial state with a control source exactly as `microlift sim --controls`
 * does: an ml_session with the default end policy, calling each(s, ud) after the start and
 * after every step that leaves a finite state (each may be NULL). *end (if not NULL) says why
 * it ended. Returns ML_OK for a flight that ended at its duration or on the ground; the start's
 * error; or ML_ERUNTIME with the message in err for a non-finite state or an overspeed (s
 * then holds the last finite state). */
typedef void (*ml_fly_fn)(const ml_model *m, const ml_state *s, void *ud);
ml_status ml_fly(const ml_model *m, const ml_control_source *src, ml_state *s, ml_fly_fn each,
                 void *ud, ml_end *end, ml_error *err);

/* Flights together. Models fly alike when they differ at most in what a step does not read
 * (their names, duration, start and goal): flights of one aircraft in one air, from several
 * starts or for several durations. ml_model_flight_hash is the same for models that fly
 * alike (and, but for a collision, differs for models that do not). */
int ml_models_fly_alike(const ml_model *a, const ml_model *b);
uint64_t ml_model_flight_hash(const ml_model *m);
/* One step of each of n sessions whose models fly alike (their pilots' and ghosts' flights
 * advanced together by ml_step_batch, ML_BATCH_LANES sessions at a time), each session
 * exactly as ml_session_step steps it alone; why[i] what it returns for ss[i]. */
void ml_sessions_step(ml_session *const ss[], int n, ml_end why[]);
/* n flights as ml_fly flies each (no callback): model m[i], control source src[i] (src or
 * src[i] NULL: the start's controls held), the end state s[i], why it ended end[i], its
 * status st[i] (ML_OK, or the start's error or ML_ERUNTIME, with the message in err[i]).
 * The flights whose models fly alike m[0] are flown together (ml_sessions_step), the others
 * (and a lone flight) by ml_fly. Returns ML_OK, or ML_ERUNTIME when memory fails (nothing
 * flown). */
ml_status ml_fly_batch(int n, const ml_model *const m[], const ml_control_source *const src[],
                       ml_state s[], ml_end end[], ml_status st[], ml_error err[]);

#ifdef __cplusplus
}
#endif
#endif
