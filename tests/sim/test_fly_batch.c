/* test_fly_batch.c: flights flown together (ml_fly_batch, ml_sessions_step) against the same
 * flights flown alone (ml_fly, ml_session_step), bit for bit: over the built-in scenarios and
 * every wind type, from several starts and for several durations of one model, held controls
 * and spline laws, flights that end on the ground, and lessons with their ghosts. A failure
 * means a batched flight is not the flight the session flies alone: the batch steps a field
 * of the model that differs among models said to fly alike, or the session's bookkeeping
 * after a step (statistics, lesson measure, ghost, end policy) is not the one ml_session_step
 * does. */
#include <stdint.h>

#include "microlift.h"
#include "sim_test.h"

enum { N_FLIGHTS = 11 };

/* The winds the built-in scenarios lack (uniform, random) added to the sharp-edged gust's
 * scenario, with a thermal and a sine-squared band across y: every wind type in one air. */
static void all_winds(ml_model *m) {
  if (ml_model_load(m, "sharp-gust", NULL, 0, NULL) != ML_OK) abort();
  ml_wind_field *f = &m->wind[m->n_wind];
  memset(f, 0, 4 * sizeof *f);
  f[0].kind = ML_WIND_UNIFORM;
  f[0].wind_ned[0] = -3.0, f[0].wind_ned[1] = 1.5, f[0].wind_ned[2] = -0.4;
  f[1].kind = ML_WIND_RANDOM;
  f[1].seed = 7, f[1].n_modes = 9, f[1].radius_m = 40.0, f[1].core_mps = 1.2;
  f[2].kind = ML_WIND_THERMAL;
  f[2].center_m[0] = 40.0, f[2].center_m[1] = 10.0, f[2].radius_m = 30.0, f[2].core_mps = 2.0;
  f[3].kind = ML_WIND_SIN2;
  f[3].axis = 1, f[3].start_m = -5.0, f[3].width_m = 30.0, f[3].amplitude_mps = 2.0;
  m->n_wind += 4;
  if (ml_wind_random_build(&f[1], NULL) != ML_OK || ml_model_finish(m, NULL) != ML_OK) abort();
}

/* Flight i's model: base from another start (moved, turned, faster; flight 3 from half a
 * metre up, nose down, so it lands) and for another duration, which fly alike; flight 9's aircraft
 * heavier in M33 (it does not fly alike: flown alone). Even flights (and 3) by a spline law, odd
 * ones held. */
static void flight_model(const ml_model *base, int i, ml_model *m, ml_spline_law *law,
                         ml_control_source *src) {
  *m = *base;
  m->init.x_m += 7.0 * i;
  m->init.y_m -= 3.0 * i;
  m->init.psi_deg += 11.0 * i;
  m->init.V_mps += 0.25 * i;
  if (i == 3) m->init.h_m = 0.5;
  m->duration_s = fmin(base->duration_s, 2.0 + 0.37 * i);
  if (i == 9) ml_aircraft_set_M33(&m->ac, 0.3 * m->ac.mass_kg);
  if (ml_model_finish(m, NULL) != ML_OK) abort();
  double lim[3] = {m->ac.de_max_deg, m->ac.da_max_deg, m->ac.dr_max_deg};
  if (ml_spline_law_init(law, 6, m->duration_s, lim, NULL) != ML_OK) abort();
  for (int c = 0; c < 3; c++)
    for (int k = 0; k < 6; k++)
      law->node[c][k] = c > 0 ? 8.0 * cos(2.0 * k + c + i) : i == 3 ? lim[0] : 1.5 * sin(k + i);
  ml_spline_law_update(law);
  *src = (ml_control_source){.at = i % 2 == 0 || i == 3 ? ml_spline_law_at : NULL, .law = law};
}

/* The flights of base together and alone: the same end states, ends, statuses and messages.
 * *landed counts the flights that ended on the ground. */
static void check_model(const ml_model *base, const char *name, int *landed) {
  static ml_model m[N_FLIGHTS];
  ml_spline_law law[N_FLIGHTS];
  ml_control_source src[N_FLIGHTS];
  const ml_model *pm[N_FLIGHTS];
  const ml_control_source *ps[N_FLIGHTS];
  for (int i = 0; i < N_FLIGHTS; i++) {
    flight_model(base, i, &m[i], &law[i], &src[i]);
    pm[i] = &m[i];
    ps[i] = &src[i];
  }
  ENSURE(ml_models_fly_alike(&m[0], &m[5]) && !ml_models_fly_alike(&m[0], &m[9]));
  ENSURE(ml_model_flight_hash(&m[0]) == ml_model_flight_hash(&m[5]));
  ml_state s[N_FLIGHTS], a;
  ml_end end[N_FLIGHTS], ea;
  ml_status st[N_FLIGHTS];
  ml_error err[N_FLIGHTS], erra;
  ENSURE(ml_fly_batch(N_FLIGHTS, pm, ps, s, end, st, err) == ML_OK);
  for (int i = 0; i < N_FLIGHTS; i++) {
    ml_status sa = ml_fly(&m[i], &src[i], &a, NULL, NULL, &ea, &erra);
    if (sa != st[i] || ea != end[i] || ml_state_hash(&a) != ml_state_hash(&s[i]))
      fprintf(stderr, "%s: flight %d: together %s at t = %.3f s, alone %s at t = %.3f s\n", name, i,
              ml_end_name(end[i]), s[i].t, ml_end_name(ea), a.t);
    ENSURE(sa == st[i] && ea == end[i] && ml_state_hash(&a) == ml_state_hash(&s[i]));
    ENSURE(sa == ML_OK || strcmp(erra.msg, err[i].msg) == 0);
    *landed += end[i] == ML_END_GROUND;
    ml_spline_law_free(&law[i]);
  }
}

TEST(fly_batch_matches_flights_alone) {
  static ml_model m;
  int landed = 0, models = 1;
  for (const char *const *name = ml_builtin_scenario_names(); *name; name++, models++) {
    if (ml_model_load(&m, *name, NULL, 0, NULL) != ML_OK) abort();
    check_model(&m, *name, &landed);
    if (ml_test_failures) return;
  }
  all_winds(&m);
  check_model(&m, "all-winds", &landed);
  /* the flight from half a metre up landed in every air: the ground's end was compared */
  ENSURE(landed == models);
}

/* Lessons with their ghosts: three sessions stepped together, each step's state, ghost,
 * lesson measure and end the same as the three stepped alone. */
TEST(sessions_step_with_ghosts) {
  enum { N = 3 };
  static ml_session one[N], many[N];
  ml_error err;
  for (int i = 0; i < N; i++) {
    ENSURE(ml_session_open(&one[i], "lesson-6-ghost-case2", NULL, 0, &err) == ML_OK);
    ENSURE(ml_session_load_ghost(&one[i], one[i].lesson.ghost, &err) == ML_OK);
    ENSURE(ml_session_ghost_flies(&one[i]));
    ENSURE(ml_session_start(&one[i], &err) == ML_OK);
    ml_controls c = one[i].s.ctl;
    c.da = 3.0 * i - 2.0;
    c.de += 0.5 * i;
    ml_session_hold(&one[i], c);
  }
  for (int i = 0; i < N; i++) {
    many[i] = one[i];
    many[i].owned = NULL; /* the model and the ghost's law are one's: many load their own */
    many[i].ghost.loaded = 0;
    ENSURE(ml_session_load_ghost(&many[i], one[i].lesson.ghost, &err) == ML_OK);
  }
  ml_session *pm[N] = {&many[0], &many[1], &many[2]};
  ml_end why[N];
  long steps = 0;
  for (int live = N; live > 0; steps++) {
    ml_sessions_step(pm, N, why);
    live = 0;
    for (int i = 0; i < N; i++) {
      ENSURE(ml_session_step(&one[i]) == why[i]);
      ENSURE(ml_state_hash(&one[i].s) == ml_state_hash(&many[i].s));
      ENSURE(ml_state_hash(&one[i].ghost.s) == ml_state_hash(&many[i].ghost.s));
      ENSURE(memcmp(&one[i].lr, &many[i].lr, sizeof one[i].lr) == 0);
      ENSURE(memcmp(&one[i].st, &many[i].st, sizeof one[i].st) == 0);
      live += why[i] == ML_END_NONE;
    }
  }
  ENSURE(steps > 100);
  for (int i = 0; i < N; i++) {
    if (many[i].ghost.loaded) ml_control_table_free(&many[i].ghost.law);
    ml_session_close(&one[i]);
  }
}
