/* test_step_time.c: the simulation's time is its step count, t = k dt (ml_time_at), never a
 * running sum: it does not drift, and a law's jump at a step's end falls on it exactly. */
#include <stdio.h>
#include <stdlib.h>

#include "microlift.h"
#include "test.h"

static ml_model g_m;

/* After k steps of 5 ms the time is the decimal k x 0.005 s as strtod reads it (the nearest
 * double), at every step of a 300 s flight. A failure means the time is summed step by step
 * (after 60000 steps such a sum is 2e-10 s short of 300 s), or rounded another way, and so
 * misses a round time a law, a lesson's window or a CSV's reader names. */
TEST(time_is_the_decimal_step_count) {
  ml_error err;
  ENSURE(ml_model_load(&g_m, "calm-glide", NULL, 0, &err) == ML_OK);
  ENSURE(g_m.step_s == 0.005);
  ml_state s;
  ENSURE(ml_state_init(&g_m, &s, &err) == ML_OK);
  for (long k = 1; k <= 60000; k++) {
    ml_step_result r = ml_step(&g_m, &s, NULL);
    char dec[32];
    snprintf(dec, sizeof dec, "%ld.%03ld", (5 * k) / 1000, (5 * k) % 1000);
    if (s.t != strtod(dec, NULL) || s.steps != k) {
      fprintf(stderr, "step %ld: t = %.17g, expected %s\n", k, s.t, dec);
      ENSURE(0);
    }
    if (r != ML_STEP_OK) break; /* a glide may reach the ground: the time so far is checked */
  }
}

/* A step that is not 1/n s (3 ms) still counts: t = k dt, the product, not a sum. */
TEST(time_of_an_odd_step_is_the_product) {
  const char *sets[] = {"scenario.step_s=0.003"};
  ml_error err;
  ENSURE(ml_model_load(&g_m, "calm-glide", sets, 1, &err) == ML_OK);
  ml_state s;
  ENSURE(ml_state_init(&g_m, &s, &err) == ML_OK);
  for (long k = 1; k <= 20000; k++) {
    ENSURE(ml_step(&g_m, &s, NULL) == ML_STEP_OK);
    ENSURE(s.t == (double)k * 0.003 && s.t == ml_time_at(&g_m, k));
  }
}

/* A table law's jump (two rows at 0.4 s) with 50 ms steps: eight steps summed give
 * 0.39999999999999997 s, short of the jump. The eighth step ends on the jump: its last stage
 * takes the value before it (0) and the controls held after it are the value after it
 * (4 deg), which the ninth step flies from its start. A failure means a jump on a step's end
 * is missed by a rounding unit (taken a step late), which a window around the jump used to
 * hide. */
TEST(a_jump_on_a_step_end_is_on_it) {
  const char *sets[] = {"scenario.step_s=0.05"};
  ml_error err;
  ENSURE(ml_model_load(&g_m, "calm-glide", sets, 1, &err) == ML_OK);
  ml_control_table tab;
  ENSURE(ml_control_table_parse(&tab,
                                "t_s,de_deg,da_deg,dr_deg\n0,0,0,0\n0.4,0,0,0\n0.4,4,0,0\n"
                                "10,4,0,0\n",
                                "jump.csv", &err) == ML_OK);
  ml_control_source src = ml_control_table_source(&tab);
  ml_state s;
  ENSURE(ml_state_init(&g_m, &s, &err) == ML_OK);
  double de[9];
  for (int k = 0; k < 9; k++) {
    ENSURE(ml_step(&g_m, &s, &src) == ML_STEP_OK);
    de[k] = s.ctl.de;
  }
  /* the law at the eighth step's end: right-continuous, its left limit the value before */
  double right = ml_control_table_at(&tab, ml_time_at(&g_m, 8)).de;
  double left = ml_control_table_left(&tab, ml_time_at(&g_m, 8)).de;
  ml_control_table_free(&tab);
  ENSURE(ml_time_at(&g_m, 8) == 0.4 && s.t == 0.45);
  for (int k = 0; k < 7; k++) ENSURE(de[k] == 0.0);
  ENSURE(de[7] == 4.0 && de[8] == 4.0);
  ENSURE(right == 4.0 && left == 0.0);
}
