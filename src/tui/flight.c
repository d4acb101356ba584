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
  f->message_t = f->s.t;
}

static void track_reset(tui_track *tr, const ml_state *s) {
  tr->n = 0;
  tr->every_s = 0.25;
  tr->next_t = s->t;
  tr->dist = 0;
  tr->px = s->x.r[0];
  tr->py = s->x.r[1];
}

/* Sample the state into the track; thin the track by two when it is full. */
static void track_add(tui_track *tr, const ml_state *s) {
  double dx = s->x.r[0] - tr->px, dy = s->x.r[1] - tr->py;
  tr->dist += sqrt(dx * dx + dy * dy);
  tr->px = s->x.r[0];
  tr->py = s->x.r[1];
  if (s->t + 1e-9 < tr->next_t) return;
  if (tr->n == TUI_TRACK_MAX) {
    int k = 0;
    for (int i = 0; i < tr->n; i += 2, k++) {
      tr->x[k] = tr->x[i];
      tr->y[k] = tr->y[i];
      tr->h[k] = tr->h[i];
      tr->s[k] = tr->s[i];
    }
    tr->n = k;
    tr->every_s *= 2;
  }
  tr->x[tr->n] = (float)s->x.r[0];
  tr->y[tr->n] = (float)s->x.r[1];
  tr->h[tr->n] = (float)-s->x.r[2];
  tr->s[tr->n] = (float)tr->dist;
  tr->n++;
  tr->next_t += tr->every_s;
}

static double ml_vario_of(const tui_flight *f) {
  return f->d.P_microlift / (f->model->ac.mass_kg * ML_G0);
}

/* hold the value of largest magnitude for TUI_PEAK_HOLD_S */
static void peak_hold(double v, double t, double *pk, double *pk_t) {
  if (!(fabs(v) < fabs(*pk)) || t - *pk_t > TUI_PEAK_HOLD_S) {
    *pk = v;
    *pk_t = t;
  }
}

/* The lesson's measure over its window, after each step (and at the start). */
static void lesson_measure(tui_flight *f) {
  const ml_lesson *l = &f->lesson;
  if (!l->present) return;
  double t = f->s.t;
  if (t < l->from_s - 1e-9 || (l->to_s > 0 && t > l->to_s + 1e-9)) return;
  const ml_derived *d = &f->d;
  int inside = !(d->out_of_table || f->s.out_of_table);
  if (!f->lm_open) {
    f->lm_open = 1;
    f->lm_ml0 = d->ht_gain[ML_WORK_MICROLIFT];
    f->lm_ht0 = d->ht;
    f->lm_wsum = f->lm_csum = 0;
    f->lesson_value =
        l->measure == ML_LM_ML_VARIO_PK || l->measure == ML_LM_CLM_PEAK ? -INFINITY : 0.0;
  }
  switch (l->measure) {
  case ML_LM_MICROLIFT_M:
    f->lesson_value = d->ht_gain[ML_WORK_MICROLIFT] - f->lm_ml0;
    break;
  case ML_LM_ML_VARIO_PK:
    if (inside) f->lesson_value = fmax(f->lesson_value, f->ml_vario);
    break;
  case ML_LM_CLM_PEAK:
    if (inside) f->lesson_value = fmax(f->lesson_value, d->CLm);
    break;
  case ML_LM_CROSS_DEG: {
    tui_coach c;
    tui_coach_of(f, &c);
    if (!c.flat && isfinite(c.cross_deg)) {
      f->lm_wsum += c.grad_1ps * f->model->step_s;
      f->lm_csum += c.grad_1ps * f->model->step_s * c.cross_deg;
    }
    f->lesson_value = f->lm_wsum > 0 ? f->lm_csum / f->lm_wsum : NAN;
    break;
  }
  case ML_LM_HT_GAIN_M:
    f->lesson_value = d->ht - f->lm_ht0;
    break;
  case ML_LM_CLM_MEAN: /* the time average over the window so far (outside the data: 0) */
    f->lm_wsum += f->model->step_s;
    f->lm_csum += inside ? f->model->step_s * d->CLm : 0.0;
    f->lesson_value = f->lm_csum / f->lm_wsum;
    break;
  case ML_LM_COUNT:
    break;
  }
}

int tui_lesson_passed(const tui_flight *f) {
  if (!f->lesson.present || !f->lm_open || !isfinite(f->lesson_value)) return -1;
  /* beyond the aerodynamic data the model extrapolates: the peaks and means count only steps
   * inside it (lesson_measure); a flight that spends over TUI_LESSON_OUTSIDE_S well outside
   * it (5 deg beyond its edges: a stall, a slip past 20 deg) does not pass, and an energy
   * measure must pass without the energy gained outside the data (a follower of an optimum
   * that rides the data's edge may stray over it, but not earn its pass there) */
  ml_score sc;
  ml_flight_score(f->model, &f->d0, &f->d, f->s.t, &sc);
  double v = f->lesson_value;
  if (f->lesson.measure == ML_LM_HT_GAIN_M || f->lesson.measure == ML_LM_MICROLIFT_M)
    v -= fmax(0.0, sc.outside);
  return f->outside_s <= TUI_LESSON_OUTSIDE_S && ml_lesson_passed(&f->lesson, v);
}

static void stats_reset(tui_flight *f) {
  f->max_clm = f->d.CLm;
  f->max_fm = f->d.Fm_N;
  f->ht_max = f->d.ht;
  f->left_data = 0;
  f->outside_s = 0;
  f->ml_vario = f->ml_vario_pk = ml_vario_of(f);
  f->clm_pk = f->d.CLm;
  f->ml_vario_pk_t = f->clm_pk_t = f->s.t;
  f->lm_open = 0;
  f->lesson_value = NAN;
  f->lesson_intro = f->lesson.present;
  lesson_measure(f);
}

static int ghost_active(const tui_flight *f) {
  return f->ghost.loaded && strcmp(f->ghost.scenario, f->model->name) == 0;
}

static void ghost_reset(tui_flight *f) {
  tui_ghost *g = &f->ghost;
  if (!ghost_active(f)) return;
  ml_error err;
  if (ml_state_init(f->model, &g->s, &err) != ML_OK) {
    g->done = 1;
    return;
  }
  g->s.ctl = ml_control_table_at(&g->law, g->s.t);
  ml_derive(f->model, &g->s, &g->d);
  g->h0 = g->d.h;
  g->ht0 = g->d.ht;
  g->done = 0;
  track_reset(&g->track, &g->s);
  track_add(&g->track, &g->s);
}

static long flight_steps(const ml_model *m) { return lround(m->duration_s / m->step_s); }

static void ghost_step(tui_flight *f) {
  tui_ghost *g = &f->ghost;
  if (!ghost_active(f) || g->done || g->s.steps >= flight_steps(f->model)) return;
  ml_step_result r = ml_step(f->model, &g->s, &g->src);
  if (r == ML_STEP_NONFINITE) {
    g->done = 1;
    return;
  }
  ml_derive(f->model, &g->s, &g->d);
  track_add(&g->track, &g->s);
  if (r == ML_STEP_GROUND) g->done = 1;
}

/* A new flight of the present model: state, stick, statistics, track, ghost. */
static ml_status flight_reset(tui_flight *f, ml_error *err) {
  if (ml_state_init(f->model, &f->s, err) != ML_OK) return ML_EINPUT;
  tui_stick_reset(&f->stick, &f->model->ac, f->s.ctl.de);
  f->s.ctl = tui_stick_controls(&f->stick, &f->model->ac);
  ml_derive(f->model, &f->s, &f->d);
  f->d0 = f->d;
  f->ended = TUI_END_NONE;
  stats_reset(f);
  track_reset(&f->track, &f->s);
  track_add(&f->track, &f->s);
  ghost_reset(f);
  f->message[0] = '\0';
  return ML_OK;
}

ml_status tui_flight_open(tui_flight *f, const char *scenario, const char *const *sets, int n_sets,
                          ml_error *err) {
  memset(f, 0, sizeof *f);
  f->model = malloc(sizeof *f->model);
  if (!f->model) return ml_fail(err, ML_ERUNTIME, "out of memory");
  ml_status st = ml_model_load(f->model, scenario, sets, n_sets, err);
  if (st != ML_OK) {
    free(f->model);
    f->model = NULL;
    return st;
  }
  snprintf(f->scenario, sizeof f->scenario, "%s", scenario);
  f->sets = sets;
  f->n_sets = n_sets;
  f->map_zoom = 0;
  f->flight_no = 1;
  f->ghost.visible = 1;
  if (ml_lesson_load(&f->lesson, scenario, err) != ML_OK) {
    free(f->model);
    f->model = NULL;
    return ML_EINPUT;
  }
  if (flight_reset(f, err) != ML_OK) return ML_EINPUT;
  if (f->lesson.ghost[0]) return tui_flight_load_ghost(f, f->lesson.ghost, err);
  return ML_OK;
}

/* The scenario a law file names in its first comment line, as microlift optimize writes it
 * ("# microlift optimize SCENARIO, run ..."); "" if it names none. */
static void law_scenario(const char *path, char *out, size_t n) {
  out[0] = '\0';
  FILE *fp = fopen(path, "r");
  if (!fp) return;
  char line[512];
  static const char k_mark[] = "# microlift optimize ";
  if (fgets(line, sizeof line, fp) && strncmp(line, k_mark, sizeof k_mark - 1) == 0) {
    const char *s = line + sizeof k_mark - 1;
    size_t len = strcspn(s, ", \r\n");
    /* a path names its file: the scenario's name is its base name without .ini */
    for (size_t k = len; k > 0; k--)
      if (s[k - 1] == '/') {
        s += k;
        len -= k;
        break;
      }
    if (len > 4 && strncmp(s + len - 4, ".ini", 4) == 0) len -= 4;
    snprintf(out, n, "%.*s", (int)len, s);
  }
  fclose(fp);
}

ml_status tui_flight_load_ghost(tui_flight *f, const char *path, ml_error *err) {
  tui_ghost *g = &f->ghost;
  if (g->loaded) ml_control_table_free(&g->law);
  g->loaded = 0;
  const char *builtin = ml_builtin_file(path);
  if (builtin ? ml_control_table_parse(&g->law, builtin, path, err) != ML_OK
              : ml_control_table_load(&g->law, path, err) != ML_OK)
    return ML_EINPUT;
  if (g->law.n < 1) {
    ml_control_table_free(&g->law);
    return ml_fail(err, ML_EINPUT, "%s: no rows: expected t_s,de_deg,da_deg,dr_deg", path);
  }
  g->loaded = 1;
  g->visible = 1;
  if (!builtin)
    law_scenario(path, g->law_for, sizeof g->law_for);
  else
    g->law_for[0] = '\0';
  g->src = ml_control_table_source(&g->law);
  snprintf(g->scenario, sizeof g->scenario, "%s", f->model->name);
  snprintf(g->path, sizeof g->path, "%s", path);
  ghost_reset(f);
  return ML_OK;
}

int tui_flight_observe(tui_flight *f, tui_observer obs) {
  if (f->n_obs == TUI_MAX_OBSERVERS) return -1;
  f->obs[f->n_obs++] = obs;
  return 0;
}

int tui_flight_begin(tui_flight *f) {
  for (int i = 0; i < f->n_obs; i++)
    if (f->obs[i].on_start) {
      int rc = f->obs[i].on_start(f->obs[i].ctx, f);
      if (rc && !f->obs_status) f->obs_status = rc;
    }
  return f->obs_status;
}

void tui_flight_finish(tui_flight *f) {
  for (int i = 0; i < f->n_obs; i++)
    if (f->obs[i].on_end) f->obs[i].on_end(f->obs[i].ctx, f);
}

void tui_flight_close(tui_flight *f) {
  if (f->ghost.loaded) ml_control_table_free(&f->ghost.law);
  free(f->model);
  memset(f, 0, sizeof *f);
}

int tui_flight_running(const tui_flight *f) {
  return !f->paused && !f->help && !f->chooser && !f->lesson_intro && f->ended == TUI_END_NONE;
}

double tui_flight_time_scale(const tui_flight *f) { return ldexp(1.0, f->scale_exp); }

/* The flight has ended: finish the ghost's flight so the result can compare with it. */
static void flight_ended(tui_flight *f, tui_end why) {
  f->ended = why;
  while (ghost_active(f) && !f->ghost.done && f->ghost.s.steps < flight_steps(f->model))
    ghost_step(f);
}

int tui_flight_step(tui_flight *f) {
  if (f->ended != TUI_END_NONE) return 0;
  const ml_model *m = f->model;
  /* the stick's position is set between steps and held over the step (docs/model.md section 3.6) */
  tui_stick_update(&f->stick, f->s.t, m->step_s);
  f->s.ctl = tui_stick_controls(&f->stick, &m->ac);
  ml_state before = f->s;
  ml_step_result r = ml_step(m, &f->s, NULL);
  if (r == ML_STEP_NONFINITE) f->s = before; /* show the last finite state, not NaN */
  ml_derive(m, &f->s, &f->d);
  if (r != ML_STEP_NONFINITE) {
    if (fabs(f->d.CLm) > fabs(f->max_clm)) f->max_clm = f->d.CLm;
    if (f->d.Fm_N > f->max_fm) f->max_fm = f->d.Fm_N;
    if (f->d.ht > f->ht_max) f->ht_max = f->d.ht;
    f->left_data |= f->d.out_of_table || f->s.out_of_table;
    /* well outside: 5 deg beyond the data's edges (|alpha| 25, |beta| 15 deg), where the
     * envelope's extension rather than the table flies the glider */
    if (fabs(f->d.alpha) > 30.0 * M_PI / 180 || fabs(f->d.beta) > 20.0 * M_PI / 180)
      f->outside_s += m->step_s;
    f->ml_vario = ml_vario_of(f);
    peak_hold(f->ml_vario, f->s.t, &f->ml_vario_pk, &f->ml_vario_pk_t);
    peak_hold(f->d.CLm, f->s.t, &f->clm_pk, &f->clm_pk_t);
    lesson_measure(f);
    track_add(&f->track, &f->s);
  }
  ghost_step(f);
  if (r == ML_STEP_NONFINITE) {
    flight_ended(f, TUI_END_NONFINITE);
    tui_flight_say(f, "the integration diverged at %.0f m/s (non-finite state)", f->d.V);
  } else if (f->d.V > TUI_V_BREAK_MPS) {
    flight_ended(f, TUI_END_OVERSPEED);
  } else if (r == ML_STEP_GROUND) {
    flight_ended(f, TUI_END_GROUND);
  } else if (f->s.steps >= flight_steps(m)) {
    flight_ended(f, TUI_END_DURATION);
  }
  for (int i = 0; i < f->n_obs; i++)
    if (f->obs[i].on_step) {
      int rc = f->obs[i].on_step(f->obs[i].ctx, f);
      if (rc && !f->obs_status) f->obs_status = rc;
    }
  return f->obs_status;
}

/* Begin a new flight after a restart or a scenario change. */
static int new_flight(tui_flight *f) {
  tui_flight_finish(f);
  ml_error err;
  if (flight_reset(f, &err) != ML_OK) {
    tui_flight_say(f, "%.90s", err.msg);
    return TUI_HANDLED | TUI_REDRAW;
  }
  f->flight_no++;
  tui_flight_begin(f);
  return TUI_HANDLED | TUI_REDRAW | TUI_NEW_FLIGHT;
}

static int choose_scenario(tui_flight *f) {
  const char *const *names = ml_builtin_scenario_names();
  const char *name = names[f->chooser_sel];
  ml_model *m = malloc(sizeof *m);
  ml_error err;
  if (!m) return TUI_HANDLED;
  if (ml_model_load(m, name, NULL, 0, &err) != ML_OK) {
    tui_flight_say(f, "%.90s", err.msg);
    free(m);
    return TUI_HANDLED | TUI_REDRAW;
  }
  ml_lesson lesson;
  if (ml_lesson_load(&lesson, name, &err) != ML_OK) {
    tui_flight_say(f, "%.90s", err.msg);
    free(m);
    return TUI_HANDLED | TUI_REDRAW;
  }
  tui_flight_finish(f);
  free(f->model);
  f->model = m;
  f->lesson = lesson;
  snprintf(f->scenario, sizeof f->scenario, "%s", name);
  f->chooser = 0;
  if (f->duration_s > 0) m->duration_s = f->duration_s; /* --duration holds for every one */
  if (flight_reset(f, &err) != ML_OK) tui_flight_say(f, "%.90s", err.msg);
  f->flight_no++;
  if (lesson.ghost[0] && tui_flight_load_ghost(f, lesson.ghost, &err) != ML_OK)
    tui_flight_say(f, "%.90s", err.msg);
  tui_flight_begin(f);
  if (f->ghost.loaded && !ghost_active(f))
    tui_flight_say(f, "the ghost belongs to %s: hidden", f->ghost.scenario);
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
    int pages = f->lesson.present ? 3 : 2;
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
    if (strcmp(names[i], f->model->name) == 0) f->chooser_sel = i;
  return TUI_HANDLED | TUI_REDRAW;
}

int tui_flight_act(tui_flight *f, tui_action a) {
  const ml_aircraft *ac = &f->model->ac;
  if (a == TUI_ACT_QUIT) return TUI_HANDLED | TUI_QUIT;
  if (f->chooser) return chooser_act(f, a);
  if (f->lesson_intro) { /* the lesson's task holds the start: any key flies */
    f->lesson_intro = 0;
    return TUI_HANDLED | TUI_REDRAW;
  }
  if (f->help) return help_act(f, a);
  switch (a) {
  case TUI_ACT_PULL:
  case TUI_ACT_PUSH:
  case TUI_ACT_ROLL_LEFT:
  case TUI_ACT_ROLL_RIGHT:
  case TUI_ACT_YAW_LEFT:
  case TUI_ACT_YAW_RIGHT:
    if (f->ended) return 0;
    tui_stick_press(&f->stick, ac, a, f->s.t);
    return TUI_HANDLED | TUI_REDRAW;
  case TUI_ACT_CENTRE:
    tui_stick_centre(&f->stick);
    tui_flight_say(f, "controls centred");
    return TUI_HANDLED | TUI_REDRAW;
  case TUI_ACT_TRIM:
    tui_stick_trim(&f->stick, ac);
    tui_flight_say(f, "trimmed: elevator %+.1f deg hands-off", f->stick.de_trim);
    return TUI_HANDLED | TUI_REDRAW;
  case TUI_ACT_PAUSE:
    if (f->ended) return 0;
    f->paused = !f->paused;
    return TUI_HANDLED | TUI_REDRAW;
  case TUI_ACT_STEP:
    if (!f->paused || f->ended) {
      tui_flight_say(f, "n steps while paused (Space pauses)");
      return TUI_HANDLED | TUI_REDRAW;
    }
    tui_flight_step(f);
    return TUI_HANDLED | TUI_REDRAW;
  case TUI_ACT_FASTER:
  case TUI_ACT_SLOWER:
    f->scale_exp += a == TUI_ACT_FASTER ? 1 : -1;
    if (f->scale_exp > 3) f->scale_exp = 3;
    if (f->scale_exp < -2) f->scale_exp = -2;
    return TUI_HANDLED | TUI_REDRAW;
  case TUI_ACT_RESTART:
    return new_flight(f);
  case TUI_ACT_CHOOSER:
    return open_chooser(f);
  case TUI_ACT_RECORD:
    return record_act(f);
  case TUI_ACT_ZOOM_IN:
  case TUI_ACT_ZOOM_OUT:
    f->map_zoom += a == TUI_ACT_ZOOM_OUT ? 1 : -1;
    if (f->map_zoom < -6) f->map_zoom = -6;
    if (f->map_zoom > 6) f->map_zoom = 6;
    return TUI_HANDLED | TUI_REDRAW;
  case TUI_ACT_GHOST:
    if (!f->ghost.loaded) {
      tui_flight_say(f, "no ghost (fly --ghost FILE)");
    } else {
      f->ghost.visible = !f->ghost.visible;
    }
    return TUI_HANDLED | TUI_REDRAW;
  case TUI_ACT_VIEW:
  case TUI_ACT_VIEW_CAMERA: /* the loop draws it (view.c) and says when it cannot */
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
  case TUI_ACT_HELP:
    f->help = 1;
    return TUI_HANDLED | TUI_REDRAW;
  case TUI_ACT_AUDIO:
  case TUI_ACT_AUDIO_SOURCE:
    return tui_tone_act(f, a);
  case TUI_ACT_SELECT:
  case TUI_ACT_BACK:
  case TUI_ACT_NONE:
  case TUI_ACT_QUIT:
  case TUI_ACT_COUNT:
    break;
  }
  return 0;
}

int tui_flight_mouse(tui_flight *f, tui_mouse_kind kind, int col, int row) {
  /* a release always lets go; a press or drag moves the stick only in flight */
  if (kind != TUI_MOUSE_RELEASE && (f->ended || f->help || f->chooser)) return 0;
  if (kind != TUI_MOUSE_PRESS && !f->stick.grabbed) return 0;
  tui_stick_mouse(&f->stick, &f->model->ac, kind, col, row, f->s.t);
  return TUI_HANDLED | TUI_REDRAW;
}

int tui_flight_key(tui_flight *f, const char *key) {
  tui_action a = tui_key_action(key);
  return a == TUI_ACT_NONE ? 0 : tui_flight_act(f, a);
}

/* ------------------------------------------------------------------ replay */

int tui_replay(tui_flight *f, const tui_keyscript *ks) {
  int rc = tui_flight_begin(f);
  int i = 0, quit = 0;
  while (!rc && !quit) {
    /* events due before this step (the step starting within half a step of their time),
     * or the next event at once while simulated time is stopped */
    while (i < ks->n && !quit &&
           (!tui_flight_running(f) || ks->ev[i].t <= f->s.t + 0.5 * f->model->step_s)) {
      const tui_key_event *e = &ks->ev[i];
      if (e->mouse) tui_flight_mouse(f, e->mouse, e->col, e->row);
      for (int c = 0; !e->mouse && c < e->count && !quit; c++)
        if (tui_flight_key(f, e->key) & TUI_QUIT) quit = 1;
      i++;
      if ((rc = f->obs_status)) break;
    }
    if (rc || quit) break;
    if (!tui_flight_running(f)) break; /* stopped, and the script is used up */
    rc = tui_flight_step(f);
  }
  tui_flight_finish(f);
  return rc;
}
