/* flight.c: one flying session: the input path (keys -> actions -> stick and view flags)
 * and the fixed step (stick -> controls -> ml_step -> statistics, track, ghost, observers).
 * Nothing here knows of curses or of the wall clock. */
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "tui.h"

void tui_flight_say(tui_flight *f, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(f->message, sizeof f->message, fmt, ap);
  va_end(ap);
  f->message_t = f->ss.s.t;
}

/* A new flight of the present model: state, stick (centred on the start's elevator),
 * statistics, tracks, ghost. The start's error is the start's own (input or run-time). */
static void stick_begin(tui_flight *f) {
  tui_stick_reset(&f->stick, &f->ss.model->ac, f->ss.s.ctl.de);
  ml_session_hold(&f->ss, tui_stick_controls(&f->stick, &f->ss.model->ac));
  f->lesson_intro = f->ss.lesson.present;
  if (f->stick.assist) tui_flight_set_assist(f, 1); /* a lesson may not allow it */
}

static ml_status flight_reset(tui_flight *f, ml_error *err) {
  f->message[0] = '\0';
  f->stop_why = NULL;
  f->lesson_intro = 0;
  ml_status st = ml_session_start(&f->ss, err);
  if (st == ML_OK) stick_begin(f);
  return st;
}

ml_status tui_flight_open(tui_flight *f, const char *scenario, const char *const *sets, int n_sets,
                          ml_error *err) {
  memset(f, 0, sizeof *f);
  ml_status st = ml_session_open(&f->ss, scenario, sets, n_sets, err);
  if (st != ML_OK) return st;
  f->sets = sets;
  f->n_sets = n_sets;
  f->map_zoom = 0;
  f->flight_no = 1;
  f->ghost_visible = 1;
  st = flight_reset(f, err);
  if (st == ML_OK && f->ss.lesson.ghost[0]) st = tui_flight_load_ghost(f, f->ss.lesson.ghost, err);
  if (st != ML_OK) tui_flight_close(f); /* every failure frees what the open took */
  return st;
}

ml_status tui_flight_load_ghost(tui_flight *f, const char *path, ml_error *err) {
  ml_status st = ml_session_load_ghost(&f->ss, path, err);
  if (st == ML_OK) f->ghost_visible = 1;
  return st;
}

int tui_flight_observe(tui_flight *f, tui_observer obs) {
  if (f->n_obs == TUI_MAX_OBSERVERS) return -1;
  f->obs[f->n_obs++] = obs;
  return 0;
}

int tui_flight_begin(tui_flight *f) {
  f->finished = 0;
  for (int i = 0; i < f->n_obs; i++)
    if (f->obs[i].on_start) {
      int rc = f->obs[i].on_start(f->obs[i].ctx, f);
      if (rc && !f->obs_status) f->obs_status = rc;
    }
  return f->obs_status;
}

void tui_flight_finish(tui_flight *f) {
  if (f->finished) return;
  f->finished = 1;
  for (int i = 0; i < f->n_obs; i++)
    if (f->obs[i].on_end) f->obs[i].on_end(f->obs[i].ctx, f);
}

void tui_flight_close(tui_flight *f) {
  ml_session_close(&f->ss);
  memset(f, 0, sizeof *f);
}

int tui_flight_running(const tui_flight *f) {
  return !f->paused && !f->help && !f->chooser && !f->lesson_intro && f->ss.ended == ML_END_NONE;
}

double tui_flight_time_scale(const tui_flight *f) { return ldexp(1.0, f->scale_exp); }

int tui_flight_step(tui_flight *f) {
  if (f->ss.ended != ML_END_NONE) return 0;
  const ml_model *m = f->ss.model;
  /* the stick's position is set between steps and held over the step (docs/model.md section 3.6) */
  tui_stick_update(&f->stick, f->ss.s.t, m->step_s);
  tui_stick_assist(&f->stick, &m->ac, f->ss.d.beta, f->ss.s.x.omega[2], m->step_s);
  ml_session_hold(&f->ss, tui_stick_controls(&f->stick, &m->ac));
  ml_end why = ml_session_step(&f->ss);
  if (why == ML_END_NONFINITE)
    tui_flight_say(f, "the integration diverged at %.0f m/s (non-finite state)", f->ss.d.V);
  else if (why == ML_END_OUTSIDE)
    tui_flight_say(f, "ended: %s", ml_end_name(why));
  else if (f->ss.st.outside_run_s == m->step_s && f->ss.policy.outside_max_s > 0)
    /* the first step of a stretch well outside the data: what the pilot has to know */
    tui_flight_say(f, "well outside the aero data: recover, or the flight ends in %.0f s",
                   f->ss.policy.outside_max_s);
  for (int i = 0; i < f->n_obs; i++)
    if (f->obs[i].on_step) {
      int rc = f->obs[i].on_step(f->obs[i].ctx, f);
      if (rc && !f->obs_status) f->obs_status = rc;
    }
  if (why != ML_END_NONE) tui_flight_finish(f); /* the flight's end: its results kept now */
  return f->obs_status;
}

/* Begin a new flight after a restart or a scenario change. */
static int new_flight(tui_flight *f) {
  tui_flight_finish(f);
  f->scale_exp = 0; /* a new flight starts in real time */
  ml_error err;
  if (flight_reset(f, &err) != ML_OK) {
    tui_flight_say(f, "%.90s", err.msg);
    return TUI_HANDLED | TUI_REDRAW;
  }
  f->flight_no++;
  tui_flight_begin(f);
  return TUI_HANDLED | TUI_REDRAW | TUI_NEW_FLIGHT;
}

/* Say why a scenario could not be flown: a run-time failure (memory) its cause, the last
 * part of the message, first. */
static void say_not_loaded(tui_flight *f, const char *name, ml_status st, const ml_error *err) {
  const char *cause = strrchr(err->msg, ':');
  if (st == ML_ERUNTIME && cause)
    tui_flight_say(f, "%.30s not loaded:%.60s", name, cause + 1);
  else
    tui_flight_say(f, "%.90s", err->msg);
}

/* The next session, loaded and started with the present ghost (moved into it) before the
 * flight is switched: a failure leaves the present flight as it was. NULL after the message. */
static ml_session *next_session(tui_flight *f, const char *name) {
  ml_session *next = malloc(sizeof *next);
  ml_error err;
  if (!next) {
    tui_flight_say(f, "%.30s not loaded: out of memory", name);
    return NULL;
  }
  ml_status st = ml_session_open(next, name, NULL, 0, &err);
  if (st == ML_OK) {
    if (f->duration_s > 0) next->owned->duration_s = f->duration_s; /* --duration: every one */
    next->ghost = f->ss.ghost; /* a ghost goes along (it flies in its own scenario only) */
    st = ml_session_start(next, &err);
    if (st != ML_OK) {
      next->ghost.loaded = 0; /* back to the present flight, which still owns it */
      ml_session_close(next);
    }
  }
  if (st != ML_OK) {
    say_not_loaded(f, name, st, &err);
    free(next);
    return NULL;
  }
  f->ss.ghost.loaded = 0; /* the next session owns it now */
  return next;
}

static int choose_scenario(tui_flight *f) {
  const char *name = ml_builtin_scenario_names()[f->chooser_sel];
  ml_session *next = next_session(f, name);
  if (!next) return TUI_HANDLED | TUI_REDRAW;
  tui_flight_finish(f);
  ml_session_close(&f->ss);
  f->ss = *next;
  free(next);
  f->chooser = 0;
  f->message[0] = '\0';
  f->stop_why = NULL;
  stick_begin(f);
  f->flight_no++;
  ml_error err;
  const char *ghost = f->ss.lesson.ghost;
  ml_status st = ghost[0] ? tui_flight_load_ghost(f, ghost, &err) : ML_OK;
  if (st != ML_OK) say_not_loaded(f, ghost, st, &err);
  tui_flight_begin(f);
  if (f->ss.ghost.loaded && !ml_session_ghost_flies(&f->ss))
    tui_flight_say(f, "the ghost belongs to %s: hidden", f->ss.ghost.scenario);
  return TUI_HANDLED | TUI_REDRAW | TUI_NEW_FLIGHT;
}

static int n_scenarios(void) {
  int n = 0;
  for (const char *const *p = ml_builtin_scenario_names(); *p; p++) n++;
  return n;
}

/* Keys of the scenario chooser: Up/Down select, Enter flies, Esc or o closes. */
static int chooser_act(tui_flight *f, tui_action a) {
  int n = n_scenarios();
  switch (a) {
  case TUI_ACT_PUSH: /* Up */
    f->chooser_sel = (f->chooser_sel + n - 1) % n;
    return TUI_HANDLED | TUI_REDRAW;
  case TUI_ACT_PULL: /* Down */
    f->chooser_sel = (f->chooser_sel + 1) % n;
    return TUI_HANDLED | TUI_REDRAW;
  case TUI_ACT_SELECT:
    return choose_scenario(f);
  case TUI_ACT_BACK:
  case TUI_ACT_CHOOSER:
    f->chooser = 0;
    return TUI_HANDLED | TUI_REDRAW;
  case TUI_ACT_QUIT:
    return TUI_HANDLED | TUI_QUIT;
  default:
    return 0;
  }
}

/* A key while the help is open: the overlay holds the time; its own keys close it, the arrows
 * turn its pages (keys, symbols, the lesson), the others are left alone. */
static int help_act(tui_flight *f, tui_action a) {
  if (a == TUI_ACT_HELP || a == TUI_ACT_BACK) {
    f->help = 0;
    return TUI_HANDLED | TUI_REDRAW;
  }
  if (a == TUI_ACT_PULL || a == TUI_ACT_PUSH || a == TUI_ACT_ROLL_LEFT || a == TUI_ACT_ROLL_RIGHT) {
    int pages = f->ss.lesson.present ? 3 : 2;
    f->help = a == TUI_ACT_PUSH || a == TUI_ACT_ROLL_LEFT ? (f->help + pages - 2) % pages + 1
                                                          : f->help % pages + 1;
    return TUI_HANDLED | TUI_REDRAW;
  }
  return 0;
}

/* R: recording on or off, saying where it goes (the recorders' files or folders). */
static int record_act(tui_flight *f) {
  f->recording = !f->recording;
  /* name where it goes: the recorders' files or folders */
  char where[80] = "";
  for (int i = 0; i < f->n_obs; i++) {
    const char *t = f->obs[i].target ? f->obs[i].target(f->obs[i].ctx, f) : NULL;
    if (!t || !t[0]) continue;
    size_t n = strlen(where);
    snprintf(where + n, sizeof where - n, "%s%s", n ? ", " : ": ", t);
  }
  tui_flight_say(f, "recording %s%s", f->recording ? "on" : "off", where);
  return TUI_HANDLED | TUI_REDRAW;
}

/* o: the scenario chooser, on the scenario flown. */
static int open_chooser(tui_flight *f) {
  f->chooser = 1;
  const char *const *names = ml_builtin_scenario_names();
  f->chooser_sel = 0;
  for (int i = 0; names[i]; i++)
    if (strcmp(names[i], f->ss.model->name) == 0) f->chooser_sel = i;
  return TUI_HANDLED | TUI_REDRAW;
}

/* ------------------------------------------------------------------ actions in flight */

/* The actions of a flight in progress, one small function each (after htop's key table):
 * each returns the TUI_* flags, 0 when the key does nothing now. */
typedef int (*flight_action_fn)(tui_flight *f, tui_action a);

static int act_stick(tui_flight *f, tui_action a) {
  if (f->ss.ended) return 0;
  tui_stick_press(&f->stick, &f->ss.model->ac, a, f->ss.s.t);
  return TUI_HANDLED | TUI_REDRAW;
}

static int act_centre(tui_flight *f, tui_action a) {
  (void)a;
  tui_stick_centre(&f->stick);
  tui_flight_say(f, "controls centred");
  return TUI_HANDLED | TUI_REDRAW;
}

static int act_assist(tui_flight *f, tui_action a) {
  (void)a;
  tui_flight_set_assist(f, !f->stick.assist);
  return TUI_HANDLED | TUI_REDRAW;
}

static int act_trim(tui_flight *f, tui_action a) {
  (void)a;
  tui_stick_trim(&f->stick, &f->ss.model->ac);
  tui_flight_say(f, "trimmed: elevator %+.1f deg hands-off", f->stick.de_trim);
  return TUI_HANDLED | TUI_REDRAW;
}

static int act_pause(tui_flight *f, tui_action a) {
  (void)a;
  if (f->ss.ended) return 0;
  f->paused = !f->paused;
  return TUI_HANDLED | TUI_REDRAW;
}

static int act_step(tui_flight *f, tui_action a) {
  (void)a;
  if (!f->paused || f->ss.ended)
    tui_flight_say(f, "n steps while paused (Space pauses)");
  else
    tui_flight_step(f);
  return TUI_HANDLED | TUI_REDRAW;
}

static int act_time_scale(tui_flight *f, tui_action a) {
  f->scale_exp += a == TUI_ACT_FASTER ? 1 : -1;
  if (f->scale_exp > 3) f->scale_exp = 3;
  if (f->scale_exp < -2) f->scale_exp = -2;
  return TUI_HANDLED | TUI_REDRAW;
}

static int act_restart(tui_flight *f, tui_action a) {
  (void)a;
  return new_flight(f);
}

static int act_chooser(tui_flight *f, tui_action a) {
  (void)a;
  return open_chooser(f);
}

static int act_record(tui_flight *f, tui_action a) {
  (void)a;
  return record_act(f);
}

static int act_zoom(tui_flight *f, tui_action a) {
  f->map_zoom += a == TUI_ACT_ZOOM_OUT ? 1 : -1;
  if (f->map_zoom < -6) f->map_zoom = -6;
  if (f->map_zoom > 6) f->map_zoom = 6;
  return TUI_HANDLED | TUI_REDRAW;
}

static int act_ghost(tui_flight *f, tui_action a) {
  (void)a;
  if (!f->ss.ghost.loaded)
    tui_flight_say(f, "no ghost (fly --ghost FILE)");
  else
    f->ghost_visible = !f->ghost_visible;
  return TUI_HANDLED | TUI_REDRAW;
}

/* v and V: the loop draws the view (view.c) and says when it cannot */
static int act_view(tui_flight *f, tui_action a) {
  if (a == TUI_ACT_VIEW)
    f->view = (f->view + 1) % TUI_VIEW_MODES;
  else
    f->view_camera = !f->view_camera;
  tui_flight_say(f, "view %s, %s camera",
                 f->view == TUI_VIEW_OFF     ? "off"
                 : f->view == TUI_VIEW_PANEL ? "panel"
                                             : "full",
                 f->view_camera ? "chase" : "cockpit");
  return TUI_HANDLED | TUI_REDRAW;
}

static int act_help(tui_flight *f, tui_action a) {
  (void)a;
  f->help = 1;
  return TUI_HANDLED | TUI_REDRAW;
}

/* One row per action: its short name (tui_action_name, for messages) and what it does in
 * flight (NULL: nothing; Enter and Esc belong to the overlays, q ends the flight). */
static const struct {
  const char *name;
  flight_action_fn act;
} k_actions[TUI_ACT_COUNT] = {
    [TUI_ACT_NONE] = {"none", NULL},
    [TUI_ACT_PULL] = {"pull", act_stick},
    [TUI_ACT_PUSH] = {"push", act_stick},
    [TUI_ACT_ROLL_LEFT] = {"stick left", act_stick},
    [TUI_ACT_ROLL_RIGHT] = {"stick right", act_stick},
    [TUI_ACT_YAW_LEFT] = {"left pedal", act_stick},
    [TUI_ACT_YAW_RIGHT] = {"right pedal", act_stick},
    [TUI_ACT_CENTRE] = {"centre", act_centre},
    [TUI_ACT_ASSIST] = {"rudder assist", act_assist},
    [TUI_ACT_TRIM] = {"trim", act_trim},
    [TUI_ACT_PAUSE] = {"pause", act_pause},
    [TUI_ACT_STEP] = {"step", act_step},
    [TUI_ACT_FASTER] = {"faster", act_time_scale},
    [TUI_ACT_SLOWER] = {"slower", act_time_scale},
    [TUI_ACT_RESTART] = {"restart", act_restart},
    [TUI_ACT_CHOOSER] = {"scenarios", act_chooser},
    [TUI_ACT_RECORD] = {"record", act_record},
    [TUI_ACT_ZOOM_IN] = {"zoom in", act_zoom},
    [TUI_ACT_ZOOM_OUT] = {"zoom out", act_zoom},
    [TUI_ACT_GHOST] = {"ghost", act_ghost},
    [TUI_ACT_VIEW] = {"view", act_view},
    [TUI_ACT_VIEW_CAMERA] = {"view camera", act_view},
    [TUI_ACT_HELP] = {"help", act_help},
    [TUI_ACT_AUDIO] = {"audio", tui_tone_act},
    [TUI_ACT_AUDIO_SOURCE] = {"audio source", tui_tone_act},
    [TUI_ACT_SELECT] = {"select", NULL},
    [TUI_ACT_BACK] = {"back", NULL},
    [TUI_ACT_QUIT] = {"quit", NULL},
};

const char *tui_action_name(tui_action a) {
  return (a >= 0 && a < TUI_ACT_COUNT && k_actions[a].name) ? k_actions[a].name : "?";
}

int tui_flight_act(tui_flight *f, tui_action a) {
  if (a == TUI_ACT_QUIT) return TUI_HANDLED | TUI_QUIT;
  if (f->chooser) return chooser_act(f, a);
  if (f->lesson_intro) { /* the lesson's task holds the start: any key flies */
    f->lesson_intro = 0;
    return TUI_HANDLED | TUI_REDRAW;
  }
  if (f->help) return help_act(f, a);
  if (a <= TUI_ACT_NONE || a >= TUI_ACT_COUNT || !k_actions[a].act) return 0;
  return k_actions[a].act(f, a);
}

int tui_flight_set_assist(tui_flight *f, int on) {
  if (on && f->ss.lesson.present && !f->ss.lesson.assist_allowed) {
    f->stick.assist = 0;
    tui_flight_say(f, "this lesson flies without the rudder assist: your feet (z x)");
    return 0;
  }
  f->stick.assist = on;
  tui_flight_say(f, on ? "rudder assist on: it nulls the slip while the pedals are centred (c)"
                       : "rudder assist off: the pedals (z x) are yours");
  return on;
}

int tui_flight_mouse(tui_flight *f, tui_mouse_kind kind, int col, int row) {
  /* a release always lets go; a press or drag moves the stick only in flight */
  if (kind != TUI_MOUSE_RELEASE && (f->ss.ended || f->help || f->chooser)) return 0;
  if (kind != TUI_MOUSE_PRESS && !f->stick.grabbed) return 0;
  tui_stick_mouse(&f->stick, &f->ss.model->ac, kind, col, row, f->ss.s.t);
  return TUI_HANDLED | TUI_REDRAW;
}

int tui_flight_key(tui_flight *f, const char *key) {
  tui_action a = tui_key_action(key);
  return a == TUI_ACT_NONE ? 0 : tui_flight_act(f, a);
}

/* ------------------------------------------------------------------ replay */

/* The step the script's event i is due at (tui_key_step), converted once an event: again only
 * where a scenario of the chooser flies with another step. */
typedef struct due_step {
  int i;
  double step_s;
  int64_t k;
} due_step;

static int64_t due_at(due_step *d, const tui_keyscript *ks, int i, double step_s) {
  if (d->i != i || d->step_s != step_s)
    *d = (due_step){i, step_s, tui_key_step(ks->ev[i].t, step_s)};
  return d->k;
}

int tui_replay(tui_flight *f, const tui_keyscript *ks) {
  int rc = tui_flight_begin(f);
  int i = 0, quit = 0;
  due_step due = {-1, 0, 0};
  while (!rc && !quit) {
    /* the events due at this step (taken before it is flown), or the next event at once while
     * simulated time is stopped */
    while (i < ks->n && !quit &&
           (!tui_flight_running(f) || f->ss.s.steps >= due_at(&due, ks, i, f->ss.model->step_s))) {
      const tui_key_event *e = &ks->ev[i];
      if (e->mouse) tui_flight_mouse(f, e->mouse, e->col, e->row);
      for (int c = 0; !e->mouse && c < e->count && !quit; c++)
        if (tui_flight_key(f, e->key) & TUI_QUIT) quit = 1;
      if (quit) f->stop_why = "quit by the key script";
      i++;
      if ((rc = f->obs_status)) break;
    }
    if (rc || quit) break;
    if (!tui_flight_running(f)) { /* stopped, and the script is used up */
      if (f->ss.ended == ML_END_NONE)
        f->stop_why = f->paused ? "paused when the key script ended"
                                : "held (help, chooser or task) when the key script ended";
      break;
    }
    rc = tui_flight_step(f);
  }
  tui_flight_finish(f);
  return rc;
}
