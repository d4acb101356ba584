/* tui.h: the terminal front end of microlift (library mltui).
 *
 * Pieces, in the order data flows through them:
 *   keymap     key names -> actions (tui_key_action); one table, used by the keyboard and by
 *              key scripts, so a replay presses exactly the keys a pilot presses.
 *   stick      the pilot's stick and pedals for a terminal without key-up events: each press
 *              moves a control by a step and it stays there (or, with the spring stick,
 *              recentres slowly once no press has come for a while); a mouse drag in the
 *              CONTROLS box moves stick and ailerons continuously; a key centres all, a trim
 *              key makes the present elevator the hands-off one.
 *   flight     one session (tui_flight): the model, the state, the stick, the view flags
 *              (pause, time scale, help, chooser, recording), the track, the ghost, the
 *              result. tui_flight_key() is the ONE input path; tui_flight_step() advances
 *              the simulation by one fixed step with ml_step(), nothing else does.
 *   keyscript  `TIME KEY [xCOUNT]` files for replays, parsed with file:line errors.
 *   screen     a character grid with attributes (tui_screen); tui_draw() lays out the
 *              instruments into it; both the curses backend and the text dump render it.
 *   term       the curses backend (curses.c is the only file that includes curses).
 *   loop       the real-time loop: fixed-step accumulator against the wall clock.
 *
 * The TUI reads the flight state and writes only the controls (through the stick, on the
 * step boundary). Every timer of the input path runs on simulated time, so the same
 * scenario and the same key script give the same flight, to the bit.
 */
#ifndef MICROLIFT_TUI_H
#define MICROLIFT_TUI_H

#include <stdint.h>
#include <stdio.h>

#include "microlift.h"
#include "mlaudio.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------ actions and keymap */

typedef enum tui_action {
  TUI_ACT_NONE = 0,
  TUI_ACT_PULL,       /* stick back: nose up (de more negative) */
  TUI_ACT_PUSH,       /* stick forward: nose down */
  TUI_ACT_ROLL_LEFT,  /* stick left: roll left (da more positive) */
  TUI_ACT_ROLL_RIGHT, /* stick right: roll right (da more negative) */
  TUI_ACT_YAW_LEFT,   /* left pedal: yaw left (dr more positive) */
  TUI_ACT_YAW_RIGHT,  /* right pedal: yaw right (dr more negative) */
  TUI_ACT_CENTRE,     /* stick and pedals to centre (elevator to the trim position) */
  TUI_ACT_ASSIST,     /* rudder assist on / off (where the lesson allows it) */
  TUI_ACT_TRIM,       /* trim: the present elevator becomes the hands-off position */
  TUI_ACT_PAUSE,      /* pause / resume */
  TUI_ACT_STEP,       /* while paused: advance one fixed simulation step */
  TUI_ACT_FASTER,     /* time scale x2 (up to 8x) */
  TUI_ACT_SLOWER,     /* time scale /2 (down to 1/4x) */
  TUI_ACT_RESTART,    /* restart the scenario */
  TUI_ACT_CHOOSER,    /* open / close the scenario chooser */
  TUI_ACT_RECORD,     /* recording on / off (observers read tui_flight.recording) */
  TUI_ACT_ZOOM_IN,    /* map scale: fewer metres per character */
  TUI_ACT_ZOOM_OUT,
  TUI_ACT_GHOST,        /* show / hide the ghost */
  TUI_ACT_VIEW,         /* out-the-window view: off, panel, full screen */
  TUI_ACT_VIEW_CAMERA,  /* view camera: cockpit, chase */
  TUI_ACT_HELP,         /* help overlay on / off */
  TUI_ACT_AUDIO,        /* the audio vario: sound on / off */
  TUI_ACT_AUDIO_SOURCE, /* the audio vario follows: total energy, netto, microlift */
  TUI_ACT_SELECT,       /* Enter: in the chooser, fly the selected scenario */
  TUI_ACT_BACK,         /* Esc: close the overlay or chooser */
  TUI_ACT_QUIT,
  TUI_ACT_COUNT
} tui_action;

/* Flags an action returns (after htop's HANDLED | REDRAW | QUIT). */
enum {
  TUI_HANDLED = 1,
  TUI_REDRAW = 2,
  TUI_QUIT = 4,
  TUI_NEW_FLIGHT = 8, /* the flight restarted (or a new scenario): observers see on_start */
};

typedef struct tui_keybinding {
  const char *key; /* key name as key scripts spell it: "Up", "Space", "q", "+" */
  tui_action action;
  const char *help; /* one line for the help overlay and the README */
} tui_keybinding;

/* The keymap: a const table ending with {NULL, 0, NULL}. */
const tui_keybinding *tui_keymap(void);
/* The action of a key name (case-sensitive, as in the table), or TUI_ACT_NONE. */
tui_action tui_key_action(const char *key);

/* ------------------------------------------------------------------ stick */

typedef enum tui_stick_mode {
  TUI_STICK_STAY = 0, /* a control stays where the last press or drag left it (default) */
  TUI_STICK_SPRING,   /* a control returns slowly to centre hold_s after the last press */
} tui_stick_mode;

typedef struct tui_stick_params {
  tui_stick_mode mode;
  double de_step_deg, da_step_deg, dr_step_deg;       /* one press */
  double hold_s;                                      /* spring: a press holds this long */
  double de_return_dps, da_return_dps, dr_return_dps; /* spring: recentring rate after that */
  double mouse_de_deg_row, mouse_da_deg_col;          /* a drag: deflection per cell moved */
} tui_stick_params;

/* Pilot's positions (deg of surface deflection, pilot's sense): pull > 0 is nose up,
 * right > 0 rolls right, pedal > 0 yaws right. Surface deflections follow docs/model.md section 4:
 * de = de_trim - pull, da = -right, dr = -pedal, clipped to the aircraft's limits. */
typedef struct tui_stick {
  tui_stick_params par;
  double de_trim;            /* hands-off elevator, deg */
  double pull, right, pedal; /* deg */
  double held_until[3];      /* simulated time until which each axis is held */
  /* the mouse: a press in the CONTROLS box grabs the stick; drags move it by the cells
   * moved since the press; a release lets it go (where it is) */
  int grabbed;
  int grab_col, grab_row;       /* cell of the press */
  int last_row;                 /* cell row of the latest mouse event */
  double grab_pull, grab_right; /* stick at the press, deg */
  /* the rudder assist: while on and the pedals are centred (no pedal key pressed since the
   * last centring, or the spring stick has brought them back), the rudder follows to null
   * the sideslip; a press of a pedal key hands the rudder back to the feet */
  int assist;
  int assist_flying; /* the assist moved the rudder in the last step */
  double assist_dr;  /* its rudder, deg of surface (dr) */
  double assist_int; /* its integral part, deg */
} tui_stick;

tui_stick_params tui_stick_default_params(void);
/* A centred stick at elevator de_trim; the mode is kept (stay for a zeroed stick). */
void tui_stick_reset(tui_stick *st, const ml_aircraft *ac, double de_trim);
/* A press of one of the six stick actions at simulated time t. */
void tui_stick_press(tui_stick *st, const ml_aircraft *ac, tui_action a, double t);
void tui_stick_centre(tui_stick *st);
/* Trim: the present elevator becomes de_trim and the pull goes to zero. */
void tui_stick_trim(tui_stick *st, const ml_aircraft *ac);
/* Mouse events on the stick: col, row are cells (any origin; only the motion since the
 * press counts): right is stick right, down is pull (the stick comes towards the pilot). */
typedef enum tui_mouse_kind {
  TUI_MOUSE_PRESS = 1,
  TUI_MOUSE_DRAG,
  TUI_MOUSE_RELEASE
} tui_mouse_kind;
void tui_stick_mouse(tui_stick *st, const ml_aircraft *ac, tui_mouse_kind kind, int col, int row,
                     double t);
/* Spring stick: recentre the axes no longer held, over dt ending at simulated time t (the
 * stay stick does not move). */
void tui_stick_update(tui_stick *st, double t, double dt);
ml_controls tui_stick_controls(const tui_stick *st, const ml_aircraft *ac);
/* The rudder assist over a step of dt: with st->assist on and the pedals centred, the rudder
 * follows the sideslip beta (rad) and the yaw rate r (rad/s, body) to null the slip, as a
 * pilot's feet keep the yaw string centred: proportional and integral in beta, a little
 * yaw damping, at most the rudder's travel. Otherwise the assist lets go (and starts from
 * zero when it takes over again). */
void tui_stick_assist(tui_stick *st, const ml_aircraft *ac, double beta, double r, double dt);

/* ------------------------------------------------------------------ key scripts */

typedef struct tui_key_event {
  double t;             /* simulated time, s */
  char key[16];         /* key name as in the keymap ("" for a mouse event) */
  int count;            /* presses at that time (xCOUNT, default 1) */
  int line;             /* line in the script, for messages */
  tui_mouse_kind mouse; /* 0: a key; else a mouse event at cell (col, row) */
  int col, row;         /* cells from the CONTROLS box's top-left corner (0 0) */
} tui_key_event;

typedef struct tui_keyscript {
  int n;
  tui_key_event *ev;
} tui_keyscript;

/* Parse `TIME KEY [xCOUNT]` lines (# comments, blank lines): times non-decreasing and >= 0,
 * key names in the keymap, 1 <= COUNT <= 1000; and mouse lines `TIME mouse press|drag|release
 * COL ROW`, cells counted from the CONTROLS box's top-left corner (0 0; a press is meant to be
 * inside the box, drags may leave it), |COL|, |ROW| <= 1000. A UTF-8 byte-order mark at the
 * start is skipped. Errors: "source:line: field: expected, found '...'" with unprintable
 * bytes written as \xHH. */
ml_status tui_keyscript_parse(tui_keyscript *ks, const char *text, const char *source,
                              ml_error *err);
ml_status tui_keyscript_load(tui_keyscript *ks, const char *path, ml_error *err);
void tui_keyscript_free(tui_keyscript *ks);
/* The step an event at t seconds is taken at with steps of step_s seconds: the index k of the
 * step time nearest to t (the replay takes the event before the step from k to k + 1), a time
 * halfway between two step times going to the earlier one ((k + 1/2) dt gives k): the rule of
 * the half-step window t_event <= t_k + dt/2 it replaces, whose rounded sum took one decimal
 * halfway time in six a step late. INT64_MAX past 2^62 steps. */
int64_t tui_key_step(double t, double step_s);
/* s (at most max_chars bytes of it) for a message: printable ASCII as it is, other bytes as
 * \xHH, so an invisible byte (a byte-order mark, a control character) shows. */
void tui_printable(char *out, size_t n, const char *s, size_t max_chars);

/* ------------------------------------------------------------------ flight session */

typedef struct tui_flight tui_flight;

/* Observers follow a flight without changing it: a CSV recorder, a frame recorder (the
 * renderer), a test probe. Every member may be NULL. on_start is called when a flight
 * begins (at the start, after a restart, after a new scenario), on_step after every fixed
 * step (f->s and f->d are that step's state), on_end when it ends (the scenario's end,
 * ground contact, quit, restart). A non-zero return from on_start or on_step stops the
 * run with that exit status (1 runtime, 2 input), after restoring the terminal.
 * f->recording tells whether the pilot has recording on (key R); an observer that records
 * (CSV now, PNG frames once the renderer plugs in) writes only while it is set. */
typedef struct tui_observer {
  void *ctx;
  int (*on_start)(void *ctx, const tui_flight *f);
  int (*on_step)(void *ctx, const tui_flight *f);
  void (*on_end)(void *ctx, const tui_flight *f);
  /* where a recording of this flight goes (file or folder), for the R message; NULL
   * member or "" for an observer that records nothing */
  const char *(*target)(void *ctx, const tui_flight *f);
} tui_observer;

enum { TUI_MAX_OBSERVERS = 4 };

/* The terminal's side of a flight: the session (model, lesson, state, statistics, ghost,
 * tracks, end; the library's ml_session) and what only the terminal has: the stick, the
 * view, the chooser, help, messages and observers. */
struct tui_flight {
  ml_session ss;           /* the flight (its model reloaded by the scenario chooser) */
  const char *const *sets; /* --set overrides, applied to the first scenario only */
  int n_sets;
  tui_stick stick;
  /* view and session */
  int paused;
  int scale_exp; /* time scale 2^scale_exp, -2..3 */
  int help;      /* help overlay: 0 off, 1 keys, 2 symbols (arrows flip) */
  int chooser, chooser_sel;
  int recording;
  int map_zoom;    /* zoom steps (x2 each, > 0 out) from the start zoom (tui_map_start_zoom) */
  int view;        /* out-the-window view: a tui_view_mode */
  int view_camera; /* 0 cockpit, 1 chase */
  int view_output; /* a tui_view_output (fly --view) */
  int flight_no;   /* 1, 2, ... (restarts and new scenarios) */
  int ghost_visible;
  const char *stop_why; /* ss.ended == ML_END_STOPPED: what stopped it ("quit", ...) */
  int signalled;        /* the signal (SIGHUP, SIGTERM, SIGINT) that stopped the run, or 0 */
  char message[96];     /* last message (status line) */
  double message_t;     /* simulated time it was set */
  tui_observer obs[TUI_MAX_OBSERVERS];
  int n_obs;
  int obs_status;    /* first non-zero status an observer returned */
  int finished;      /* the observers' on_end has been called for this flight */
  double duration_s; /* > 0: the simulated time of every scenario flown (--duration) */
  /* the lesson's task is shown at the start: lesson_intro holds the time until a key */
  int lesson_intro;
  /* the audio vario (tui_tone observers read these): audio is set when a tone is attached
   * (fly --audio, replay --audio, a video with sound) */
  int audio, audio_muted;
  mla_source audio_source;
};

/* Make a flight of a scenario (built-in name or path) with --set overrides. */
ml_status tui_flight_open(tui_flight *f, const char *scenario, const char *const *sets, int n_sets,
                          ml_error *err);
/* Fly the control law in path as a ghost (a shadow state stepped alongside), read as
 * ml_session_load_ghost reads it. */
ml_status tui_flight_load_ghost(tui_flight *f, const char *path, ml_error *err);
/* Add an observer (before the first tui_flight_begin). Returns 0, or -1 if full. */
int tui_flight_observe(tui_flight *f, tui_observer obs);
/* Start the flight: calls the observers' on_start. Returns 0 or an observer's status. */
int tui_flight_begin(tui_flight *f);
/* End it: calls on_end, once per flight (the step that ends the flight calls it at once, so
 * a lesson's result is kept whatever comes after). */
void tui_flight_finish(tui_flight *f);
void tui_flight_close(tui_flight *f);

/* THE input path: a key name (keyboard or script) at the present simulated time.
 * Returns TUI_* flags; unknown keys return 0. */
int tui_flight_key(tui_flight *f, const char *key);
/* The same, by action. */
int tui_flight_act(tui_flight *f, tui_action a);
/* A short name of an action ("pull", "trim", ...), for messages (flight.c's table of the
 * actions). */
const char *tui_action_name(tui_action a);
/* The rudder assist on or off (key y, fly --assist rudder): a lesson that does not allow it
 * keeps it off and says so. Returns whether it is on. */
int tui_flight_set_assist(tui_flight *f, int on);
/* A mouse event on the stick (see tui_stick_mouse): a press grabs it, drags move it, a
 * release lets go. The terminal sends presses that land in the CONTROLS box only. */
int tui_flight_mouse(tui_flight *f, tui_mouse_kind kind, int col, int row);
/* Simulated time runs (not paused, no overlay holding it, not ended). */
int tui_flight_running(const tui_flight *f);
/* One fixed step: stick -> controls, ml_step, derive, statistics, track, ghost, observers.
 * Returns 0, or an observer's non-zero status. */
int tui_flight_step(tui_flight *f);
double tui_flight_time_scale(const tui_flight *f);
/* Set the status-line message. */
void tui_flight_say(tui_flight *f, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* ------------------------------------------------------------------ coach cues */

/* What the flight's present state says about the microlift technique, from the model's
 * derived quantities: where the updraft grows seen from the nose, how square the track
 * crosses the lines of equal updraft, the sideslip for most microlift (Eq. 22) within the
 * aerodynamic data, microlift's share of the climb rate, and the energy budget. */
typedef struct tui_coach {
  double grad_1ps;      /* |horizontal updraft gradient|, 1/s */
  int flat;             /* gradient below TUI_COACH_FLAT_1PS: direction and beta* undefined */
  double grad_rel_deg;  /* bearing of the gradient from the nose, -180..180 (> 0 right) */
  double cross_deg;     /* angle of the ground track across the iso-updraft lines, 0..90
                         * (90: square on) */
  double beta_star_deg; /* Eq. 22, clipped to +-TUI_COACH_BETA_MAX_DEG */
  int beta_star_clipped;
  const char *slip;                     /* "slip left", "slip right", "no slip", "any slip" */
  double ml_vario_mps, ml_vario_pk_mps; /* P_microlift / (m g), present and 2 s peak */
  double clm_pk;                        /* C_Lm's 2 s peak */
  double ml_m;                          /* h_t from microlift so far, m (ml_flight_score's parts) */
  double air_m, drag_m; /* h_t from the air's work (updraft) and lost to drag so far, m */
  double flow_m;        /* exchanged with the flow energy (the apparent mass), m */
  double artefact_m;    /* the paper model's unbalanced term, not scored, m */
  int paper;            /* the paper model flies (the artefact is there) */
} tui_coach;

#define TUI_COACH_FLAT_1PS ML_FLAT_GRADIENT_1PS /* 1/s (session.h) */
#define TUI_COACH_BETA_MAX_DEG 15.0             /* the aerodynamic data's sideslip range */

void tui_coach_of(const tui_flight *f, tui_coach *c);
/* Advice in plain words from the cues: up to n sentences into out[n][len]; returns how many. */
int tui_coach_advice(const tui_flight *f, const tui_coach *c, char out[][96], int n);

/* ------------------------------------------------------------------ the audio vario */

/* An observer of the flight's vario readings: it sets the tone's reading after each step
 * (total energy, netto, the microlift vario P_microlift / (m g)) and hands the samples up to
 * that step's time to sink (a live player, a WAV file); f->audio_muted and f->audio_source
 * (keys a, A) act on the tone. The samples of a flight are those of its readings over
 * simulated time only: the live tone and a file of the same flight hold the same samples. */
typedef struct tui_tone {
  mla_synth synth;
  /* 0, or an exit status that stops the run (after on_start or on_step); NULL: no output */
  int (*sink)(void *ctx, const tui_flight *f, const int16_t *x, size_t n);
  void *ctx;
  int quiet; /* set by the owner: the tone ramps to silence as if muted (the live tone at a
                time scale other than 1) */
  int16_t buf[4096];
} tui_tone;

void tui_tone_init(tui_tone *t, const mla_params *p,
                   int (*sink)(void *ctx, const tui_flight *f, const int16_t *x, size_t n),
                   void *ctx);
/* The readings of the flight's present state. */
mla_reading tui_tone_reading(const tui_flight *f);
/* A flight begins: the tone restarts at its time. */
void tui_tone_start(tui_tone *t, const tui_flight *f);
/* After a step: the samples up to f's time go to the sink when out is set, else are
 * dropped (a recording paused); returns the sink's status. */
int tui_tone_step(tui_tone *t, const tui_flight *f, int out);
/* The observer calling those (every sample to the sink). */
tui_observer tui_tone_observer(tui_tone *t);
/* Keys a (sound on/off) and A (the next source), from tui_flight_act. */
int tui_tone_act(tui_flight *f, tui_action a);

/* ------------------------------------------------------------------ CSV recorder */

/* An observer that writes the trajectory CSV (ml_csv_row) every every_steps steps while
 * f->recording is set. The first flight goes to path (written under a temporary name and
 * renamed when the flight ends); later flights (restart, new scenario) to path with -2, -3
 * before the extension; path "-" is standard output (all flights in one stream). With path
 * NULL, files are named microlift-SCENARIO-N.csv in dir (the first N not in use) and opened
 * when recording is first switched on. */
typedef struct tui_recorder {
  const char *path;
  const char *dir;
  long every_steps;
  ml_outfile out; /* the open file ("-": standard output) */
  char final[1024];
  long rows;
  int failed; /* a write failed: message in err */
  ml_error err;
  char last_written[1024]; /* the last file committed */
  char next[1024];         /* the file recording would go to now (tui_observer.target) */
} tui_recorder;

/* Where flight f->flight_no of a recording goes (the CSV, the frames' folder, the video, the
 * WAV): path for the first flight, then path with -N before its extension (a folder: at its
 * end); with path NULL, the first DIR/microlift-SCENARIO-K SUFFIX, K = 1, 2, ..., that does not
 * exist (dir NULL: the working folder). */
void tui_flight_output(const tui_flight *f, const char *path, int folder, const char *dir,
                       const char *suffix, char *out, size_t size);
void tui_recorder_init(tui_recorder *r, const char *path, const char *dir, long every_steps);
tui_observer tui_recorder_observer(tui_recorder *r);
/* Commit any open file; returns 0 or 1 (message in r->err). */
int tui_recorder_close(tui_recorder *r);

/* ------------------------------------------------------------------ screen model */

enum { TUI_MAX_W = 320, TUI_MAX_H = 120, TUI_MIN_W = 80, TUI_MIN_H = 24 };

/* Attributes: a colour role in the low bits, TUI_BOLD on top. */
typedef enum tui_role {
  TUI_R_NORMAL = 0,
  TUI_R_LABEL, /* names of values */
  TUI_R_VALUE, /* the numbers */
  TUI_R_UNIT,
  TUI_R_TITLE, /* panel titles */
  TUI_R_FRAME,
  TUI_R_GOOD, /* climbing, gain */
  TUI_R_BAD,  /* sinking, loss */
  TUI_R_WARN,
  TUI_R_ALERT,
  TUI_R_SKY,
  TUI_R_GROUND,
  TUI_R_AIRCRAFT,
  TUI_R_TRACK,
  TUI_R_GHOST,
  TUI_R_LIFT1, /* updraft shading, weak to strong */
  TUI_R_LIFT2,
  TUI_R_LIFT3,
  TUI_R_SINK1,
  TUI_R_HILITE, /* inverse: selection, status bar */
  TUI_R_COUNT
} tui_role;
enum { TUI_BOLD = 0x80, TUI_ROLE_MASK = 0x3f };

typedef struct tui_cell {
  char ch;      /* printable ASCII */
  uint8_t attr; /* tui_role | TUI_BOLD */
} tui_cell;

/* The map's shading of the (steady) wind field, kept between frames and recomputed only when
 * the map moves by a cell, zooms, resizes, the altitude band or the flight changes. */
typedef struct tui_map_cache {
  int zoom_flight_no, zoom_w, zoom_h, start_zoom; /* the start zoom, for this flight and size */
  const void *zoom_model;
  int valid;
  int flight_no, w, h;
  double x0, y0, mpr, h_band;
  const void *model;
  tui_cell cell[TUI_MAX_H][TUI_MAX_W];
} tui_map_cache;

/* Allocate zeroed (calloc): the map cache starts invalid. */
typedef struct tui_screen {
  int w, h;
  int view_x, view_y, view_w, view_h; /* cells left for the out-the-window view (w 0: none) */
  tui_cell cell[TUI_MAX_H][TUI_MAX_W];
  tui_map_cache map;
} tui_screen;

/* Clear to w x h (clamped to TUI_MAX_*) blanks. */
void tui_screen_clear(tui_screen *sc, int w, int h);
void tui_screen_put(tui_screen *sc, int x, int y, char ch, uint8_t attr);
/* Text at (x, y), clipped to the screen and to max_w characters (max_w < 0: no limit).
 * Returns the number of characters written. */
int tui_screen_text(tui_screen *sc, int x, int y, int max_w, uint8_t attr, const char *s);
int tui_screen_printf(tui_screen *sc, int x, int y, int max_w, uint8_t attr, const char *fmt, ...)
    __attribute__((format(printf, 6, 7)));
void tui_screen_fill(tui_screen *sc, int x, int y, int w, int h, char ch, uint8_t attr);
/* A box with a title in its top edge. */
void tui_screen_box(tui_screen *sc, int x, int y, int w, int h, const char *title);
/* The text of the screen: rows with trailing blanks removed, each ended by '\n'. */
void tui_screen_dump(const tui_screen *sc, FILE *out);
/* Find text on the screen (for tests): 1 if present. */
int tui_screen_contains(const tui_screen *sc, const char *text);

/* The map's start zoom z (10 * 2^z metres a row, 0..3) for a map of w x h inner cells: the
 * smallest (from 1, the default) at which the nearest updraft feature (|U| >= 0.5 m/s
 * within 1 km of the start) shows with half its distance again beyond it. */
int tui_map_start_zoom(const tui_flight *f, int w, int h);

/* The CONTROLS box of the layout at w x h: where a mouse press grabs the stick. */
void tui_controls_box(int w, int h, int *x, int *y, int *bw, int *bh);

/* Lay out and draw the whole screen for flight f into sc (size w x h; below 80x24 the
 * too-small message). */
void tui_draw(const tui_flight *f, tui_screen *sc, int w, int h);

/* ------------------------------------------------------------------ out-the-window view */

typedef enum tui_view_mode {
  TUI_VIEW_OFF,
  TUI_VIEW_PANEL,
  TUI_VIEW_FULL,
  TUI_VIEW_MODES
} tui_view_mode;
typedef enum tui_view_output {
  TUI_OUT_AUTO,    /* symbols inside tmux or screen, else sixel or kitty if the terminal has it */
  TUI_OUT_SYMBOLS, /* character cells (block symbols where the locale is UTF-8) in colour */
  TUI_OUT_SIXEL,
  TUI_OUT_KITTY
} tui_view_output;
/* "auto", "symbols", "sixel", "kitty"; -1 for anything else */
int tui_view_output_parse(const char *name);

/* Lay out the view (hud.c): in panel mode a box in place of the map and side view, in full
 * screen the status line, the view and a one-line HUD (V, h, vario, microlift vario, C_Lm);
 * sets sc->view_*. Called by tui_draw when f->view is on and no overlay is up. */
void tui_view_layout(const tui_flight *f, tui_screen *sc, int px, int py, int pw, int ph);

/* One character cell of the view: a symbol (Unicode) and its colours, each a packed RGB
 * (0xRRGGBB) in truecolor, else a palette index. */
typedef struct tui_otw_cell {
  uint32_t ch;
  int32_t fg, bg;
} tui_otw_cell;

/* The view's renderer (view.c): the off-screen scene drawn into an RGBA buffer (OSMesa,
 * loaded when first asked for) and turned into half-block cells, or into terminal graphics
 * by libchafa. */
typedef struct tui_otw tui_otw;
/* colours: 8, 16, 256 or 1 << 24 (truecolor), as the terminal gives them; utf8: block
 * symbols may be used; output: symbols, sixel or kitty (auto resolved by the caller). */
tui_otw *tui_otw_new(int colours, int utf8, tui_view_output output);
void tui_otw_free(tui_otw *o);
/* Follow the flight after every step (the ribbon of the track); cheap. */
void tui_otw_follow(tui_otw *o, const tui_flight *f);
/* Draw the view of f for cols x rows cells of cell_w x cell_h pixels (graphics output).
 * ML_OK, or a message (OSMesa missing: what to install). */
ml_status tui_otw_render(tui_otw *o, const tui_flight *f, int cols, int rows, int cell_w,
                         int cell_h, ml_error *err);
/* The result: cells (symbols), or the graphics bytes (sixel, kitty; else NULL). */
const tui_otw_cell *tui_otw_cells(const tui_otw *o);
const char *tui_otw_graphics(const tui_otw *o, size_t *len);
/* The number of the picture the cells or graphics hold (it grows by one with each new
 * picture; 0 before the first): the terminal sends a graphics picture again only when this
 * changes (a sixel frame is some 100 kB). */
unsigned long tui_otw_picture(const tui_otw *o);
/* The output in use after tui_otw_new (auto resolved). */
tui_view_output tui_otw_output(const tui_otw *o);
/* Symbols through libchafa's symbol fitter (on) rather than view.c's half blocks (off, the
 * default): the same picture at many times the cost, for the test that compares the two
 * and for bench_view. */
void tui_otw_fit_with_chafa(tui_otw *o, int on);

/* ------------------------------------------------------------------ terminal and loop */

typedef struct tui_term tui_term;
/* Take the terminal (curses), install the restoring signal handlers and atexit hook.
 * Returns NULL (err filled) when standard input/output is not a terminal. */
tui_term *tui_term_open(ml_error *err);
/* Restore the terminal (idempotent: safe to call on every path). */
void tui_term_close(tui_term *t);
void tui_term_size(tui_term *t, int *w, int *h);
/* Wait up to timeout_ms for a key (0: only take one already there); fills name (a keymap
 * name, or "" for keys the keymap does not know) and returns 1, or 0 on timeout. Returns
 * -1 when a terminating signal (SIGINT, SIGTERM, SIGHUP) arrived or the terminal went away
 * (its input hung up: tui_term_signal then says SIGHUP). */
int tui_term_key(tui_term *t, int timeout_ms, char name[16]);
void tui_term_present(tui_term *t, const tui_screen *sc);
/* The same with the out-the-window view in sc->view_* (o NULL or sc->view_w 0: none): cells
 * through curses's extended colour pairs, or graphics written after the refresh. */
void tui_term_present_view(tui_term *t, const tui_screen *sc, const tui_otw *o);
/* What the terminal offers the view: colours (8, 16, 256, 1 << 24), a UTF-8 locale, the
 * pixel size of a cell (0 when the terminal does not say), running inside tmux/screen. */
void tui_term_view_caps(tui_term *t, int *colours, int *utf8, int *cell_w, int *cell_h,
                        int *multiplexer);
/* After tui_term_key returned 1 with name "": 1 if that was a mouse event of the first
 * button (kind, screen cell x, y), else 0. */
int tui_term_mouse(const tui_term *t, tui_mouse_kind *kind, int *x, int *y);
/* The terminating signal that arrived (0 if none; SIGHUP when the terminal went away). */
int tui_term_signal(const tui_term *t);
/* The body of an xterm SGR mouse report after its "ESC [ <": "B;X;YM" (press or drag) or
 * "B;X;Ym" (release), X and Y 1-based. For the first button (B's low bits 0, 32 added for
 * a drag) fills kind and the 0-based cell and returns 1; other buttons and the wheel give 0,
 * a malformed body -1. Curses decodes these reports only where the terminfo entry names
 * them (kmous = \E[<); tmux-256color and screen name the older X10 format. */
int tui_sgr_mouse_decode(const char *body, tui_mouse_kind *kind, int *x, int *y);

/* Fly f interactively: the real-time loop at frame_hz. Returns the exit status. */
int tui_run(tui_flight *f, tui_term *term, double frame_hz);

/* Replay f from a key script on simulated time, no terminal. Events at time T are applied
 * before the first step that starts at T or later; while simulated time is stopped (pause,
 * help, chooser, the result screen) the next event is taken at once. Ends when the flight
 * has ended and the script is used up, or the script is used up while time is stopped, or
 * a quit key. Returns 0 or an observer's status. */
int tui_replay(tui_flight *f, const tui_keyscript *ks);

#ifdef __cplusplus
}
#endif
#endif
