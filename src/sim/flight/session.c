/* session.c: one flight of a scenario (session.h): the start, the fixed step with its
 * statistics, the lesson's measure, the tracks and the ghost, and the end policy that every
 * front end shares. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal_io.h"
#include "microlift/core/aircraft.h"
#include "microlift/core/control_law.h"
#include "microlift/core/derived.h"
#include "microlift/core/mathu.h"
#include "microlift/core/model.h"
#include "microlift/core/state.h"
#include "microlift/core/status.h"
#include "microlift/core/step.h"
#include "microlift/flight/score.h"
#include "microlift/flight/session.h"
#include "microlift/io/control_table.h"
#include "microlift/io/files.h"
#include "microlift/io/lesson.h"

#define R2D (180.0 / M_PI)

static const char *const k_end_names[ML_END_COUNT] = {
    "flying",           "end of scenario",    "ground contact",
    "non-finite state", "airframe overspeed", "too long outside the aerodynamic data",
    "stopped",
};

const char *ml_end_name(ml_end e) { return e >= 0 && e < ML_END_COUNT ? k_end_names[e] : "?"; }

ml_status ml_end_status(ml_end e) {
  return e == ML_END_NONFINITE || e == ML_END_OVERSPEED ? ML_ERUNTIME : ML_OK;
}

int ml_well_outside(const ml_model *m, double alpha, double beta) {
  const ml_aero_table *t = &m->ac.aero;
  return fabs(alpha) * R2D > ml_aero_alpha_max(t) + ML_WELL_OUTSIDE_MARGIN_DEG ||
         fabs(beta) * R2D > ml_aero_beta_max(t) + ML_WELL_OUTSIDE_MARGIN_DEG;
}

ml_end_policy ml_end_policy_default(void) {
  return (ml_end_policy){.v_max_mps = ML_V_BREAK_MPS, .outside_max_s = ML_OUTSIDE_MAX_S};
}

/* ------------------------------------------------------------------ set-up */

ml_status ml_session_open(ml_session *ss, const char *scenario, const char *const *sets, int n_sets,
                          ml_error *err) {
  memset(ss, 0, sizeof *ss);
  ss->owned = malloc(sizeof *ss->owned);
  if (!ss->owned) return ml_fail(err, ML_ERUNTIME, "out of memory");
  ml_file_text file;
  ml_status st = ml_file_read(&file, ML_FILE_SCENARIO, scenario, NULL, err);
  if (st == ML_OK) {
    ss->text_hash = mlu_fnv1a(ML_FNV_START, file.text, strlen(file.text));
    st = mli_scenario_parse(ss->owned, &ss->lesson, file.text, file.source, sets, n_sets, err);
  }
  ml_file_text_free(&file);
  if (st != ML_OK) {
    ml_session_close(ss);
    return st;
  }
  ss->model = ss->owned;
  ss->policy = ml_end_policy_default();
  snprintf(ss->scenario, sizeof ss->scenario, "%s", scenario);
  /* a pass counts only for the built-in lesson as it is: a copy with its mark moved, or
   * --set (the start, the air, the mark), flies as practice */
  uint64_t builtin;
  if (!ss->lesson.present)
    ss->practice = NULL;
  else if (n_sets > 0)
    ss->practice = "--set changed the lesson";
  else if (ml_builtin_scenario_hash(ss->model->name, &builtin) != 0 || builtin != ss->text_hash)
    ss->practice = "not the built-in lesson's text";
  return ML_OK;
}

int ml_builtin_scenario_hash(const char *name, uint64_t *hash) {
  ml_file_text file;
  if (!ml_file_is_name(ML_FILE_SCENARIO, name) ||
      ml_file_read(&file, ML_FILE_SCENARIO, name, NULL, NULL) != ML_OK) {
    ml_file_text_free(&file);
    return -1;
  }
  *hash = mlu_fnv1a(ML_FNV_START, file.text, strlen(file.text));
  ml_file_text_free(&file);
  return 0;
}

void ml_session_use(ml_session *ss, const ml_model *m, const ml_lesson *l) {
  memset(ss, 0, sizeof *ss);
  ss->model = m;
  if (l) ss->lesson = *l;
  ss->policy = ml_end_policy_default();
  snprintf(ss->scenario, sizeof ss->scenario, "%s", m->name);
  if (l && l->present) ss->practice = "a model given by the caller"; /* its text is unknown */
}

void ml_session_close(ml_session *ss) {
  if (ss->ghost.loaded) ml_control_table_free(&ss->ghost.law);
  free(ss->owned);
  memset(ss, 0, sizeof *ss);
}

/* ------------------------------------------------------------------ tracks */

static void track_reset(ml_track *tr, const ml_state *s) {
  tr->n = 0;
  tr->every_s = 0.25;
  tr->next_t = s->t;
  tr->dist = 0;
  tr->px = s->x.r[0];
  tr->py = s->x.r[1];
}

/* Sample the state into the track; thin the track by two when it is full. */
static void track_add(ml_track *tr, const ml_state *s) {
  double dx = s->x.r[0] - tr->px, dy = s->x.r[1] - tr->py;
  tr->dist += sqrt(dx * dx + dy * dy);
  tr->px = s->x.r[0];
  tr->py = s->x.r[1];
  if (s->t < tr->next_t) return; /* the step count's time: quarter seconds land exactly */
  if (tr->n == ML_TRACK_MAX) {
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

/* ------------------------------------------------------------------ statistics, lesson */

double ml_crossing_deg(const ml_derived *d, double *grad_1ps) {
  double g = hypot(d->dUdx, d->dUdy);
  if (grad_1ps) *grad_1ps = g;
  /* along the gradient the track crosses the iso-updraft lines square on (90); across it,
   * it runs along them (0) */
  double vn = d->v_earth[0], ve = d->v_earth[1];
  if (!(g >= ML_FLAT_GRADIENT_1PS) || hypot(vn, ve) < 0.1) return NAN;
  double grad_dir = atan2(d->dUdy, d->dUdx) * R2D;
  double a = fabs(mlu_wrap180_deg(atan2(ve, vn) * R2D - grad_dir)); /* 0..180 */
  return 90.0 - fmin(a, 180.0 - a);
}

static double ml_vario_of(const ml_session *ss) {
  return ss->d.P_microlift / (ss->model->ac.mass_kg * ML_G0);
}

/* hold the value of largest magnitude for ML_PEAK_HOLD_S */
static void peak_hold(double v, double t, double *pk, double *pk_t) {
  if (!(fabs(v) < fabs(*pk)) || t - *pk_t > ML_PEAK_HOLD_S) {
    *pk = v;
    *pk_t = t;
  }
}

/* The lesson's measure over its window, after each step (and at the start). */
static void lesson_measure(ml_session *ss) {
  const ml_lesson *l = &ss->lesson;
  if (!l->present) return;
  double t = ss->s.t, dt = ss->model->step_s;
  if (t < l->from_s || (l->to_s > 0 && t > l->to_s)) return; /* t: ml_time_at, exact */
  const ml_derived *d = &ss->d;
  ml_lesson_run *r = &ss->lr;
  int inside = !(d->out_of_table || ss->s.out_of_table);
  if (r->open && ml_well_outside(ss->model, d->alpha, d->beta))
    r->outside_s += dt; /* a step inside the window, after its first */
  if (!r->open) {
    r->open = 1;
    r->ml0 = d->ht_gain[ML_WORK_MICROLIFT];
    r->ht0 = d->ht;
    r->wsum = r->csum = 0;
    r->side = r->reversals = 0;
    r->outside_s = 0;
    r->value = l->measure == ML_LM_ML_VARIO_PK || l->measure == ML_LM_CLM_PEAK ? -INFINITY : 0.0;
  }
  switch (l->measure) {
  case ML_LM_MICROLIFT_M:
    r->value = d->ht_gain[ML_WORK_MICROLIFT] - r->ml0;
    break;
  case ML_LM_ML_VARIO_PK:
    if (inside) r->value = fmax(r->value, ss->st.ml_vario);
    break;
  case ML_LM_CLM_PEAK:
    if (inside) r->value = fmax(r->value, d->CLm);
    break;
  case ML_LM_CROSS_DEG: { /* weighted by the gradient's size and time */
    double g, cross = ml_crossing_deg(d, &g);
    if (isfinite(cross)) {
      r->wsum += g * dt;
      r->csum += g * dt * cross;
    }
    r->value = r->wsum > 0 ? r->csum / r->wsum : NAN;
    break;
  }
  case ML_LM_HT_GAIN_M:
    r->value = d->ht - r->ht0;
    break;
  case ML_LM_REVERSAL: { /* mean |beta| so far, once a reversal has been flown */
    double phi = d->phi * R2D;
    int side = phi > ML_REVERSAL_BANK_DEG ? 1 : phi < -ML_REVERSAL_BANK_DEG ? -1 : 0;
    if (side && r->side && side != r->side) r->reversals++;
    if (side) r->side = side;
    r->wsum += dt;
    r->csum += dt * fabs(d->beta) * R2D;
    r->value = r->reversals > 0 ? r->csum / r->wsum : NAN;
    break;
  }
  case ML_LM_CLM_MEAN: /* the time average over the window so far (outside the data: 0) */
    r->wsum += dt;
    r->csum += inside ? dt * d->CLm : 0.0;
    r->value = r->csum / r->wsum;
    break;
  case ML_LM_COUNT:
    break;
  }
}

static void stats_reset(ml_session *ss) {
  ml_flight_stats *st = &ss->st;
  st->max_clm = ss->d.CLm;
  st->max_fm = ss->d.Fm_N;
  st->ht_max = ss->d.ht;
  st->min_nz = st->max_nz = ss->d.nz;
  st->left_data = 0;
  st->outside_s = st->outside_run_s = 0;
  st->ml_vario = st->ml_vario_pk = ml_vario_of(ss);
  st->clm_pk = ss->d.CLm;
  st->ml_vario_pk_t = st->clm_pk_t = ss->s.t;
  ss->lr = (ml_lesson_run){.open = 0, .value = NAN};
  lesson_measure(ss);
}

/* The statistics of a finite state after a step. */
static void stats_add(ml_session *ss) {
  ml_flight_stats *st = &ss->st;
  const ml_derived *d = &ss->d;
  if (fabs(d->CLm) > fabs(st->max_clm)) st->max_clm = d->CLm;
  if (d->Fm_N > st->max_fm) st->max_fm = d->Fm_N;
  if (d->ht > st->ht_max) st->ht_max = d->ht;
  st->min_nz = fmin(st->min_nz, d->nz);
  st->max_nz = fmax(st->max_nz, d->nz);
  st->left_data |= d->out_of_table || ss->s.out_of_table;
  if (ml_well_outside(ss->model, d->alpha, d->beta)) {
    st->outside_s += ss->model->step_s;
    st->outside_run_s += ss->model->step_s;
  } else {
    st->outside_run_s = 0;
  }
  st->ml_vario = ml_vario_of(ss);
  peak_hold(st->ml_vario, ss->s.t, &st->ml_vario_pk, &st->ml_vario_pk_t);
  peak_hold(d->CLm, ss->s.t, &st->clm_pk, &st->clm_pk_t);
  lesson_measure(ss);
  track_add(&ss->track, &ss->s);
}

/* ------------------------------------------------------------------ the ghost */

static long flight_steps(const ml_model *m) { return lround(m->duration_s / m->step_s); }

int ml_session_ghost_flies(const ml_session *ss) {
  return ss->ghost.loaded && strcmp(ss->ghost.scenario, ss->model->name) == 0;
}

/* The ghost's start (the model's own): an error there (memory) is the session's. */
static ml_status ghost_reset(ml_session *ss, ml_error *err) {
  ml_ghost *g = &ss->ghost;
  if (!ml_session_ghost_flies(ss)) return ML_OK;
  ml_status st = ml_state_init(ss->model, &g->s, err);
  if (st != ML_OK) {
    g->done = 1;
    return st;
  }
  g->s.ctl = ml_control_table_at(&g->law, g->s.t);
  ml_derive(ss->model, &g->s, &g->d);
  g->h0 = g->d.h;
  g->ht0 = g->d.ht;
  g->done = 0;
  track_reset(&g->track, &g->s);
  track_add(&g->track, &g->s);
  return ML_OK;
}

/* Does the ghost take a step now (it flies, and has neither ended nor flown its duration)? */
static int ghost_due(const ml_session *ss) {
  const ml_ghost *g = &ss->ghost;
  return ml_session_ghost_flies(ss) && !g->done && g->s.steps < flight_steps(ss->model);
}

/* After the ghost's step r: its readouts and track, or its end. */
static void ghost_stepped(ml_session *ss, ml_step_result r) {
  ml_ghost *g = &ss->ghost;
  if (r == ML_STEP_NONFINITE) {
    g->done = 1;
    return;
  }
  ml_derive(ss->model, &g->s, &g->d);
  track_add(&g->track, &g->s);
  if (r == ML_STEP_GROUND) g->done = 1;
}

static void ghost_step(ml_session *ss) {
  if (ghost_due(ss)) ghost_stepped(ss, ml_step(ss->model, &ss->ghost.s, &ss->ghost.src));
}

/* The scenario a law file names in its first comment line, as microlift optimize writes it
 * ("# microlift optimize SCENARIO, run ..."); "" if it names none. */
static void law_scenario(const char *text, char *out, size_t n) {
  out[0] = '\0';
  static const char k_mark[] = "# microlift optimize ";
  if (strncmp(text, k_mark, sizeof k_mark - 1) != 0) return;
  const char *s = text + sizeof k_mark - 1;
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

ml_status ml_session_load_ghost(ml_session *ss, const char *path, ml_error *err) {
  ml_ghost *g = &ss->ghost;
  if (g->loaded) ml_control_table_free(&g->law);
  g->loaded = 0;
  ml_file_text file;
  ml_status st = ml_file_read(&file, ML_FILE_CONTROLS, path, NULL, err);
  if (st == ML_OK) st = ml_control_table_parse(&g->law, file.text, file.source, err);
  if (st == ML_OK) law_scenario(file.text, g->law_for, sizeof g->law_for);
  ml_file_text_free(&file);
  if (st != ML_OK) return st;
  if (g->law.n < 1) {
    ml_control_table_free(&g->law);
    return ml_fail(err, ML_EINPUT, "%s: no rows: expected t_s,de_deg,da_deg,dr_deg", path);
  }
  g->loaded = 1;
  g->src = ml_control_table_source(&g->law);
  snprintf(g->scenario, sizeof g->scenario, "%s", ss->model->name);
  snprintf(g->path, sizeof g->path, "%s", path);
  return ghost_reset(ss, err);
}

/* ------------------------------------------------------------------ the flight */

/* The start's derived values and statistics, with the controls now held. */
static void start_derived(ml_session *ss) {
  ml_derive(ss->model, &ss->s, &ss->d);
  ss->d0 = ss->d;
  stats_reset(ss);
  track_reset(&ss->track, &ss->s);
  track_add(&ss->track, &ss->s);
}

ml_status ml_session_start(ml_session *ss, ml_error *err) {
  ss->ended = ML_END_NONE;
  ss->end_msg[0] = '\0';
  ml_status st = ml_state_init(ss->model, &ss->s, err);
  if (st != ML_OK) {
    ss->ended = ML_END_STOPPED;
    return st;
  }
  if (ss->src.at) ss->s.ctl = ss->src.at(ss->src.law, ss->s.t);
  start_derived(ss);
  if ((st = ghost_reset(ss, err)) != ML_OK) ss->ended = ML_END_STOPPED;
  return st;
}

void ml_session_hold(ml_session *ss, ml_controls c) {
  ss->s.ctl = c;
  if (ss->s.steps == 0 && ss->ended == ML_END_NONE) start_derived(ss);
}

static void end_say(ml_session *ss, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void end_say(ml_session *ss, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(ss->end_msg, sizeof ss->end_msg, fmt, ap);
  va_end(ap);
}

/* The end policy after a step, in order of precedence; ML_END_NONE: fly on. */
static ml_end end_of(ml_session *ss, ml_step_result r, double V_before) {
  const ml_state *s = &ss->s;
  if (r == ML_STEP_NONFINITE) {
    end_say(ss,
            "the integration diverged: the state became non-finite at t = %.3f s (step %lld); "
            "the last finite one: "
            "V = %.4g m/s, omega = (%.3g, %.3g, %.3g) rad/s, h = %.1f m",
            s->t + ss->model->step_s, (long long)s->steps + 1, ss->d.V, s->x.omega[0],
            s->x.omega[1], s->x.omega[2], ss->d.h);
    return ML_END_NONFINITE;
  }
  if (ss->d.V > ss->policy.v_max_mps) {
    /* a speed gained at over 100 g within one step is RK4 running away, not a dive */
    double dt = ss->model->step_s;
    int jump = ss->d.V - V_before > 100.0 * ML_G0 * dt;
    end_say(ss, "airframe overspeed at t = %.3f s: V = %.4g m/s above the limit of %.0f m/s%s",
            s->t, ss->d.V, ss->policy.v_max_mps,
            jump ? " (reached in one step: the integration diverged)" : "");
    return ML_END_OVERSPEED;
  }
  if (ss->policy.outside_max_s > 0 && ss->st.outside_run_s > ss->policy.outside_max_s) {
    end_say(ss,
            "%.1f s at a stretch well outside the aerodynamic data (alpha %+.0f, beta %+.0f deg; "
            "the data end at %.0f and %.0f deg): the model cannot speak for this flight",
            ss->st.outside_run_s, ss->d.alpha * R2D, ss->d.beta * R2D,
            ml_aero_alpha_max(&ss->model->ac.aero), ml_aero_beta_max(&ss->model->ac.aero));
    return ML_END_OUTSIDE;
  }
  if (r == ML_STEP_GROUND) return ML_END_GROUND;
  if (s->steps >= flight_steps(ss->model)) return ML_END_DURATION;
  return ML_END_NONE;
}

/* The flight has ended: finish the ghost's flight so the result can compare with it. */
static void session_ended(ml_session *ss, ml_end why) {
  ss->ended = why;
  while (ml_session_ghost_flies(ss) && !ss->ghost.done &&
         ss->ghost.s.steps < flight_steps(ss->model))
    ghost_step(ss);
}

/* After a step of the session's flight (result r; before: the state and airspeed before it)
 * and of its ghost's (rg, when ghost): the state kept, the readouts, the statistics, the
 * ghost's readouts and the end policy. */
static ml_end session_stepped(ml_session *ss, const ml_state *before, double V_before,
                              ml_step_result r, int ghost, ml_step_result rg) {
  const ml_model *m = ss->model;
  if (r == ML_STEP_NONFINITE) ss->s = *before; /* keep the last finite state, not NaN */
  ml_derive(m, &ss->s, &ss->d);
  if (r != ML_STEP_NONFINITE) stats_add(ss);
  if (ghost) ghost_stepped(ss, rg);
  ml_end why = end_of(ss, r, V_before);
  if (why != ML_END_NONE) session_ended(ss, why);
  return why;
}

ml_end ml_session_step(ml_session *ss) {
  if (ss->ended != ML_END_NONE) return ss->ended;
  const ml_model *m = ss->model;
  ml_state before = ss->s;
  double V_before = ss->d.V;
  /* the pilot's flight and the ghost's, where it flies, in one batch (each the bits of
   * ml_step alone) */
  ml_step_result r, rr[2];
  const int ghost = ghost_due(ss);
  if (ghost) {
    ml_state *const fl[2] = {&ss->s, &ss->ghost.s};
    const ml_control_source *const src[2] = {&ss->src, &ss->ghost.src};
    ml_step_batch(m, 2, fl, src, rr);
    r = rr[0];
  } else {
    r = ml_step(m, &ss->s, &ss->src);
  }
  return session_stepped(ss, &before, V_before, r, ghost, rr[1]);
}

/* ------------------------------------------------------------------ flights together */

/* The byte ranges of ml_model a step reads: all but the names, the duration, the start and
 * the goal (ml_step, ml_step_batch and the wind read none of them; tests/sim/test_fly_batch.c
 * flies copies that differ in them together and alone). */
static void flight_ranges(size_t lo[2], size_t hi[2]) {
  lo[0] = offsetof(ml_model, step_s);
  hi[0] = offsetof(ml_model, init);
  lo[1] = offsetof(ml_model, goal) + sizeof(ml_goal);
  hi[1] = sizeof(ml_model);
}

int ml_models_fly_alike(const ml_model *a, const ml_model *b) {
  size_t lo[2], hi[2];
  flight_ranges(lo, hi);
  for (int k = 0; k < 2; k++)
    if (memcmp((const char *)a + lo[k], (const char *)b + lo[k], hi[k] - lo[k]) != 0) return 0;
  return 1;
}

uint64_t ml_model_flight_hash(const ml_model *m) {
  size_t lo[2], hi[2];
  flight_ranges(lo, hi);
  uint64_t h = ML_FNV_START;
  for (int k = 0; k < 2; k++) h = mlu_fnv1a(h, (const char *)m + lo[k], hi[k] - lo[k]);
  return h;
}

/* Up to ML_BATCH_LANES sessions, their pilots' and ghosts' flights in one batch. */
static void sessions_step_group(ml_session *const ss[], int n, ml_end why[]) {
  enum { N = ML_BATCH_LANES };
  ml_state before[N], *fl[2 * N];
  double V_before[N];
  const ml_control_source *src[2 * N];
  ml_step_result r[2 * N];
  int ghost[N], lane[N], nl = 0;
  for (int i = 0; i < n; i++) {
    if (ss[i]->ended != ML_END_NONE) continue;
    before[i] = ss[i]->s;
    V_before[i] = ss[i]->d.V;
    lane[i] = nl;
    fl[nl] = &ss[i]->s;
    src[nl++] = &ss[i]->src;
    if ((ghost[i] = ghost_due(ss[i]))) {
      fl[nl] = &ss[i]->ghost.s;
      src[nl++] = &ss[i]->ghost.src;
    }
  }
  if (nl > 0) ml_step_batch(ss[0]->model, nl, fl, src, r);
  for (int i = 0; i < n; i++) {
    if (ss[i]->ended != ML_END_NONE) {
      why[i] = ss[i]->ended;
      continue;
    }
    int l = lane[i];
    why[i] = session_stepped(ss[i], &before[i], V_before[i], r[l], ghost[i],
                             ghost[i] ? r[l + 1] : ML_STEP_OK);
  }
}

void ml_sessions_step(ml_session *const ss[], int n, ml_end why[]) {
  for (int i = 0; i < n; i += ML_BATCH_LANES)
    sessions_step_group(ss + i, n - i < ML_BATCH_LANES ? n - i : ML_BATCH_LANES, why + i);
}

void ml_session_stop(ml_session *ss) {
  if (ss->ended == ML_END_NONE) session_ended(ss, ML_END_STOPPED);
}

/* ------------------------------------------------------------------ results */

void ml_session_score(const ml_session *ss, ml_score *out) {
  ml_flight_score(ss->model, &ss->d0, &ss->d, ss->s.t, out);
}

double ml_session_valid_value(const ml_session *ss) {
  const ml_lesson_run *r = &ss->lr;
  if (!ss->lesson.present || !r->open || !isfinite(r->value)) return NAN;
  /* beyond the aerodynamic data the model extrapolates: the peaks and means count only steps
   * inside it (lesson_measure); a flight that spends over ML_LESSON_OUTSIDE_S of the lesson's
   * window well outside it (a stall, a slip 5 deg past the data's edge) is void (what it does after
   * the window is not judged), and an energy measure counts without the energy gained outside the
   * data (a follower of an optimum that rides the data's edge may stray over it, but not earn its
   * pass there) */
  if (r->outside_s > ML_LESSON_OUTSIDE_S) return NAN;
  ml_score sc;
  ml_session_score(ss, &sc);
  double v = r->value;
  if (ss->lesson.measure == ML_LM_HT_GAIN_M || ss->lesson.measure == ML_LM_MICROLIFT_M)
    v -= fmax(0.0, sc.outside);
  return v;
}

int ml_session_verdict(const ml_session *ss) {
  const ml_lesson_run *r = &ss->lr;
  if (!ss->lesson.present || !r->open || !isfinite(r->value)) return -1;
  return ml_lesson_passed(&ss->lesson, ml_session_valid_value(ss));
}

/* ------------------------------------------------------------------ a whole flight */

ml_status ml_fly(const ml_model *m, const ml_control_source *src, ml_state *s, ml_fly_fn each,
                 void *ud, ml_end *end, ml_error *err) {
  /* the session is large (tracks): from the heap, so threads with small stacks may fly */
  ml_session *ss = malloc(sizeof *ss);
  if (end) *end = ML_END_STOPPED;
  if (!ss) return ml_fail(err, ML_ERUNTIME, "out of memory");
  ml_session_use(ss, m, NULL);
  if (src) ss->src = *src;
  ml_status st = ml_session_start(ss, err);
  if (st == ML_OK) {
    if (each) each(m, &ss->s, ud);
    ml_end why = ML_END_NONE;
    while (why == ML_END_NONE) {
      why = ml_session_step(ss);
      if (each && why != ML_END_NONFINITE) each(m, &ss->s, ud);
    }
    st = ml_end_status(why);
    if (st != ML_OK) ml_fail(err, st, "%s: %s", m->source, ss->end_msg);
    if (end) *end = why;
  }
  *s = ss->s;
  free(ss);
  return st;
}

/* The flights of ml_fly_batch that fly alike the first (the others alone, by ml_fly), all
 * started; into ss[] the sessions, and their number. */
static int batch_start(int n, const ml_model *const m[], const ml_control_source *const src[],
                       ml_session *ss, ml_session **live, ml_status st[], ml_error err[]) {
  int nl = 0;
  for (int i = 0; i < n; i++) {
    ml_session_use(&ss[i], m[i], NULL);
    if (src && src[i]) ss[i].src = *src[i];
    ss[i].ended = ML_END_STOPPED;
    if (!ml_models_fly_alike(m[i], m[0])) continue;
    st[i] = ml_session_start(&ss[i], &err[i]);
    if (st[i] == ML_OK) live[nl++] = &ss[i];
  }
  return nl;
}

ml_status ml_fly_batch(int n, const ml_model *const m[], const ml_control_source *const src[],
                       ml_state s[], ml_end end[], ml_status st[], ml_error err[]) {
  ml_session *ss = n > 1 ? malloc(sizeof *ss * (size_t)n) : NULL;
  ml_session **live = n > 1 ? malloc(sizeof *live * (size_t)n) : NULL;
  ml_end *why = n > 1 ? malloc(sizeof *why * (size_t)n) : NULL;
  if (n > 1 && (!ss || !live || !why)) {
    free(ss), free(live), free(why);
    return ML_ERUNTIME;
  }
  int nl = n > 1 ? batch_start(n, m, src, ss, live, st, err) : 0;
  while (nl > 0) {
    ml_sessions_step(live, nl, why);
    int kept = 0;
    for (int j = 0; j < nl; j++)
      if (why[j] == ML_END_NONE) live[kept++] = live[j];
    nl = kept;
  }
  for (int i = 0; i < n; i++) {
    if (n == 1 || !ml_models_fly_alike(m[i], m[0])) {
      st[i] = ml_fly(m[i], src ? src[i] : NULL, &s[i], NULL, NULL, &end[i], &err[i]);
      continue;
    }
    s[i] = ss[i].s;
    end[i] = ss[i].ended;
    if (st[i] != ML_OK) continue; /* the start's error */
    st[i] = ml_end_status(end[i]);
    if (st[i] != ML_OK) ml_fail(&err[i], st[i], "%s: %s", m[i]->source, ss[i].end_msg);
  }
  free(ss), free(live), free(why);
  return ML_OK;
}
