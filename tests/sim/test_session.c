/* test_session.c: the flight session (session.h): one parse of a scenario, the end policy
 * every front end shares, and ml_fly's statuses. */
#include <stdlib.h>
#include <string.h>

#include "sim_test.h"

/* The square rudder doublets of the blow-up report: +-20 deg, one second each, for 40 s. */
static void square_rudder(ml_control_table *tab) {
  char text[4096] = "t_s,de_deg,da_deg,dr_deg\n0,0,0,20\n";
  for (int k = 1; k <= 40; k++) {
    size_t n = strlen(text);
    snprintf(text + n, sizeof text - n, "%d,0,0,%d\n%d,0,0,%d\n", k, k % 2 ? 20 : -20, k,
             k % 2 ? -20 : 20);
  }
  ml_error err;
  if (ml_control_table_parse(tab, text, "square.csv", &err) != ML_OK) {
    fprintf(stderr, "square rudder: %s\n", err.msg);
    abort();
  }
}

/* The reported blow-up (M33 = 5000 kg with the paper model and square rudder inputs ran to
 * V = 2.7e107 m/s and exit 0): the flight ends as an airframe overspeed at the first step
 * whose airspeed passes the limit, each earlier step below it, with a run-time status. A
 * failure: a flight that no airframe survives goes on, or ends a step late or early. */
TEST(session_ends_a_blow_up_at_the_airframe_limit) {
  ml_session *ss = malloc(sizeof *ss);
  ml_error err;
  /* the constant rotary derivatives the report flew (the geometry's damp this flight) */
  const char *sets[] = {"aircraft.M33_kg=5000", "aircraft.apparent_mass_model=paper",
                        "aircraft.damping=constants", "scenario.duration_s=60"};
  ENSURE(ml_session_open(ss, "calm-glide", sets, 4, &err) == ML_OK);
  ml_control_table tab;
  square_rudder(&tab);
  ss->src = ml_control_table_source(&tab);
  ENSURE(ml_session_start(ss, &err) == ML_OK);
  double v_max = 0;
  ml_end why;
  while ((why = ml_session_step(ss)) == ML_END_NONE) v_max = fmax(v_max, ss->d.V);
  fprintf(stderr, "ended: %s at t = %.3f s, V = %.2f m/s (before: at most %.2f)\n",
          ml_end_name(why), ss->s.t, ss->d.V, v_max);
  ENSURE(why == ML_END_OVERSPEED && ss->ended == why);
  ENSURE(ss->d.V > ML_V_BREAK_MPS && v_max <= ML_V_BREAK_MPS);
  ENSURE(ss->s.t < 60.0 && ml_end_status(why) == ML_ERUNTIME && strstr(ss->end_msg, "overspeed"));
  ENSURE(ml_session_step(ss) == why); /* an ended flight stays ended */
  /* ml_fly (sim, optimize's flights) ends it at the same step, with the message */
  ml_state s;
  ml_end end;
  ml_control_source src = ml_control_table_source(&tab);
  ENSURE(ml_fly(ss->model, &src, &s, NULL, NULL, &end, &err) == ML_ERUNTIME);
  ENSURE(end == ML_END_OVERSPEED && ml_state_hash(&s) == ml_state_hash(&ss->s));
  ENSURE(strstr(err.msg, "airframe overspeed"));
  ml_control_table_free(&tab);
  ml_session_close(ss);
  free(ss);
}

/* A step whose state becomes non-finite ends the flight there and keeps the state before it
 * (the air's density made absurd: the forces overflow). A failure: NaN shown or flown on. */
TEST(session_keeps_the_last_finite_state) {
  static ml_model m;
  model_from(&m, "[scenario]\nname = t\n[initial]\nh_m = 1000\nV_mps = 20\n");
  ml_session *ss = malloc(sizeof *ss);
  ml_session_use(ss, &m, NULL);
  ml_error err;
  ENSURE(ml_session_start(ss, &err) == ML_OK);
  m.rho_fixed = 1e306; /* after the trimmed start */
  ml_state start = ss->s;
  ENSURE(ml_session_step(ss) == ML_END_NONFINITE);
  ENSURE(ml_state_hash(&ss->s) == ml_state_hash(&start) && isfinite(ss->d.V));
  ENSURE(ml_end_status(ss->ended) == ML_ERUNTIME && strstr(ss->end_msg, "non-finite"));
  ml_session_close(ss);
  free(ss);
}

/* A start that fails is reported as the start's error (here the input's: no trimmed glide
 * at 1 m/s), not as a non-finite flight, and nothing is flown. */
TEST(fly_reports_a_failed_start_as_its_error) {
  static ml_model m;
  model_from(&m, "[scenario]\nname = t\n[initial]\nh_m = 1000\nV_mps = 1\n");
  ml_state s;
  ml_end end = ML_END_NONE;
  ml_error err;
  int calls = 0;
  ml_status st = ml_fly(&m, NULL, &s, NULL, &calls, &end, &err);
  fprintf(stderr, "start: %d, %s: %s\n", (int)st, ml_end_name(end), err.msg);
  ENSURE(st == ML_EINPUT && end == ML_END_STOPPED && strstr(err.msg, "trim"));
}

/* The policy's limit outside the data: a start at 40 deg of angle of attack (well outside)
 * ends once it has been there longer than the limit, within a step. */
TEST(session_ends_too_long_outside_the_data) {
  static ml_model m;
  model_from(&m, "[scenario]\nname = t\n[initial]\nh_m = 1000\nV_mps = 20\ntrim = none\n"
                 "alpha_deg = 40\ntheta_deg = 40\n");
  ml_session *ss = malloc(sizeof *ss);
  ml_session_use(ss, &m, NULL);
  ss->policy.outside_max_s = 0.05;
  ml_error err;
  ENSURE(ml_session_start(ss, &err) == ML_OK);
  ml_end why;
  while ((why = ml_session_step(ss)) == ML_END_NONE) {
  }
  fprintf(stderr, "%s after %.3f s outside, t = %.3f s\n", ml_end_name(why), ss->st.outside_s,
          ss->s.t);
  ENSURE(why == ML_END_OUTSIDE && ml_end_status(why) == ML_OK);
  ENSURE(ss->st.outside_s > 0.05 && ss->st.outside_s <= 0.05 + m.step_s + 1e-12);
  ml_session_close(ss);
  free(ss);
}

/* One parse gives the model and the lesson that the two readers give apart, for every
 * built-in scenario; and a --set reaches the lesson too (a bad one is an input error naming
 * it, where the lesson's own reader never saw it). */
TEST(session_reads_model_and_lesson_in_one_parse) {
  ml_session *ss = malloc(sizeof *ss);
  static ml_model m;
  ml_lesson l;
  ml_error err;
  for (const char *const *p = ml_builtin_scenario_names(); *p; p++) {
    ENSURE(ml_session_open(ss, *p, NULL, 0, &err) == ML_OK);
    ENSURE(ml_model_load(&m, *p, NULL, 0, &err) == ML_OK);
    ENSURE(ml_lesson_load(&l, *p, &err) == ML_OK);
    ENSURE(memcmp(ss->model, &m, sizeof m) == 0 && memcmp(&ss->lesson, &l, sizeof l) == 0);
    ml_session_close(ss);
  }
  const char *good[] = {"lesson.pass=>= 0.5"}, *bad[] = {"lesson.pass=banana"};
  ENSURE(ml_session_open(ss, "lesson-3-square", good, 1, &err) == ML_OK);
  ENSURE(ss->lesson.threshold == 0.5 && ss->lesson.at_least);
  ml_session_close(ss);
  ENSURE(ml_session_open(ss, "lesson-3-square", bad, 1, &err) == ML_EINPUT);
  fprintf(stderr, "%s\n", err.msg);
  ENSURE(strstr(err.msg, "pass") && strstr(err.msg, "banana"));
  ENSURE(ss->owned == NULL); /* a failed open holds nothing */
  free(ss);
}

/* Fly calm-glide through the session with its default end policy under the control table
 * text law; *longest: the longest stretch of steps well outside the data, s, counted here
 * from alpha and beta (not from the session's statistics); *total: all the time out, s. */
static ml_end fly_default_policy(ml_session *ss, ml_model *m, const char *law, double *longest,
                                 double *total) {
  ml_error err;
  ml_control_table tab;
  *longest = *total = 0;
  if (ml_model_load(m, "calm-glide", NULL, 0, &err) != ML_OK ||
      ml_control_table_parse(&tab, law, "law.csv", &err) != ML_OK)
    return ML_END_STOPPED;
  ml_session_use(ss, m, NULL);
  ss->src = ml_control_table_source(&tab);
  ml_end why = ML_END_STOPPED;
  double run = 0;
  if (ml_session_start(ss, &err) == ML_OK)
    for (;;) {
      why = ml_session_step(ss);
      int out = fabs(ss->d.alpha) * 180 / M_PI >
                    ml_aero_alpha_max(&ss->model->ac.aero) + ML_WELL_OUTSIDE_MARGIN_DEG ||
                fabs(ss->d.beta) * 180 / M_PI >
                    ml_aero_beta_max(&ss->model->ac.aero) + ML_WELL_OUTSIDE_MARGIN_DEG;
      run = out ? run + m->step_s : 0;
      *total += out ? m->step_s : 0;
      *longest = fmax(*longest, run);
      if (why != ML_END_NONE) break;
    }
  ml_control_table_free(&tab);
  return why;
}

/* The default end outside the data: a pro-spin input held (full back stick and rudder) spins
 * the glider far beyond the wind-tunnel data, where the model speaks for nothing; the flight
 * ends once it has been there ML_OUTSIDE_MAX_S at a stretch, within a step, saying so. The
 * same inputs given in bursts of 4 s with 8 s to recover leave the data as often, for longer
 * in all, and fly to the scenario's end: an excursion the pilot recovers from is flown. A
 * failure means a spin flies on in extrapolated aerodynamics (a score and a lesson from
 * nowhere) or a recovered stall ends a flight. */
TEST(default_policy_ends_a_held_spin_not_a_recovered_one) {
  static ml_model m;
  ml_session *ss = malloc(sizeof *ss);
  ENSURE(ss);
  double longest, total;
  ml_end why = fly_default_policy(ss, &m, "t_s,de_deg,da_deg,dr_deg\n0,-30,0,30\n300,-30,0,30\n",
                                  &longest, &total);
  fprintf(stderr, "held: %s at t = %.2f s, longest stretch out %.3f s: %s\n", ml_end_name(why),
          ss->s.t, longest, ss->end_msg);
  ENSURE(ml_end_policy_default().outside_max_s == ML_OUTSIDE_MAX_S);
  ENSURE(why == ML_END_OUTSIDE && ml_end_status(why) == ML_OK);
  ENSURE(longest > ML_OUTSIDE_MAX_S && longest <= ML_OUTSIDE_MAX_S + m.step_s + 1e-9);
  ENSURE(strstr(ss->end_msg, "well outside the aerodynamic data"));
  ml_session_close(ss);

  char law[4096] = "t_s,de_deg,da_deg,dr_deg\n";
  for (int k = 0; k < 25; k++) {
    size_t n = strlen(law);
    snprintf(law + n, sizeof law - n, "%d,-30,0,30\n%d,-30,0,30\n%d,0,0,0\n%d,0,0,0\n", 12 * k,
             12 * k + 4, 12 * k + 4, 12 * k + 12);
  }
  why = fly_default_policy(ss, &m, law, &longest, &total);
  fprintf(stderr, "bursts: %s at t = %.2f s, longest stretch out %.3f s, in all %.3f s\n",
          ml_end_name(why), ss->s.t, longest, total);
  ENSURE(why == ML_END_DURATION || why == ML_END_GROUND);
  ENSURE(total > ML_OUTSIDE_MAX_S && longest > 0.5 && longest <= ML_OUTSIDE_MAX_S);
  ml_session_close(ss);
  free(ss);
}

/* The pilot's flight and the ghost's are stepped together (ml_step_batch): each must be, step
 * by step, the flight ml_step gives it alone, the pilot under its law and the ghost under its
 * own, until the ghost ends. A failure: the batch changed a flight, or the session stepped
 * the ghost when it should not (or missed a step). */
TEST(session_pilot_and_ghost_as_flown_alone) {
  ml_session *ss = malloc(sizeof *ss);
  ml_error err;
  ENSURE(ml_session_open(ss, "gust-practice", NULL, 0, &err) == ML_OK);
  ml_control_table tab;
  square_rudder(&tab);
  ss->src = ml_control_table_source(&tab);
  ENSURE(ml_session_start(ss, &err) == ML_OK);
  ENSURE(ml_session_load_ghost(ss, "tests/tui/golden/ghost-law.csv", &err) == ML_OK);
  ENSURE(ml_session_ghost_flies(ss));
  ml_state pilot = ss->s, ghost = ss->ghost.s;
  const ml_control_source ghost_src = ml_control_table_source(&ss->ghost.law);
  long ghost_steps = 0;
  while (ss->s.steps < 4000 && ml_session_step(ss) == ML_END_NONE) {
    ml_step(ss->model, &pilot, &ss->src);
    ENSURE(ml_state_hash(&pilot) == ml_state_hash(&ss->s));
    if (ghost.steps < ss->ghost.s.steps) {
      ml_step(ss->model, &ghost, &ghost_src);
      ghost_steps++;
    }
    ENSURE(ml_state_hash(&ghost) == ml_state_hash(&ss->ghost.s));
  }
  fprintf(stderr, "%lld pilot steps, %ld ghost steps compared\n", (long long)ss->s.steps,
          ghost_steps);
  ENSURE(ghost_steps > 1000);
  ml_control_table_free(&tab);
  ml_session_close(ss);
  free(ss);
}
