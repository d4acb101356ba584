/* stick.c: stick and pedals for a terminal, which sends key presses and repeats but no
 * key-up events. A press moves the control by a step. The stay stick (default) keeps it
 * there, so a partial deflection (a held slip, opposite aileron against the spiral) costs
 * no key work. The spring stick holds it for hold_s of simulated time, which the terminal's
 * key repeat (every 30-50 ms) renews while a key is down; once the hold has lapsed the
 * control returns towards centre at a slow rate, as a stick let go returns to its trimmed
 * position. A mouse drag moves stick and ailerons by the cells moved since the press. All
 * timing is simulated time (replays). */
#include <math.h>

#include "tui.h"

tui_stick_params tui_stick_default_params(void) {
  tui_stick_params p = {
      .mode = TUI_STICK_STAY,
      .de_step_deg = 0.5,
      .da_step_deg = 2.0,
      .dr_step_deg = 2.5,
      .hold_s = 0.6,
      .de_return_dps = 3.0,
      .da_return_dps = 10.0,
      .dr_return_dps = 12.0,
      /* a row is about twice a column's width: 1 deg a row, 1 deg a column puts full
       * aileron 20 columns and full elevator 25 rows from centre, and a row of the drag
       * is two key presses of elevator */
      .mouse_de_deg_row = 1.0,
      .mouse_da_deg_col = 1.0,
  };
  return p;
}

void tui_stick_reset(tui_stick *st, const ml_aircraft *ac, double de_trim) {
  tui_stick_params p = tui_stick_default_params();
  p.mode = st->par.mode;
  int assist = st->assist; /* the pilot's choice holds over a restart */
  *st = (tui_stick){.par = p, .assist = assist};
  st->de_trim = fmax(-ac->de_max_deg, fmin(ac->de_max_deg, de_trim));
  for (int i = 0; i < 3; i++) st->held_until[i] = -INFINITY;
}

static double clampd(double v, double lo, double hi) { return v < lo ? lo : v > hi ? hi : v; }

/* pull limits: de = de_trim - pull within [-de_max, de_max] */
static double clamp_pull(const tui_stick *st, const ml_aircraft *ac, double pull) {
  return clampd(pull, st->de_trim - ac->de_max_deg, st->de_trim + ac->de_max_deg);
}

/* The stick keys: the axis each moves (held_until's: 0 pull, 1 roll right, 2 yaw right) and
 * the way (+1 along the axis, -1 against it). */
static const struct {
  tui_action action;
  int axis, way;
} k_stick_keys[] = {{TUI_ACT_PULL, 0, 1},       {TUI_ACT_PUSH, 0, -1},
                    {TUI_ACT_ROLL_RIGHT, 1, 1}, {TUI_ACT_ROLL_LEFT, 1, -1},
                    {TUI_ACT_YAW_RIGHT, 2, 1},  {TUI_ACT_YAW_LEFT, 2, -1}};

void tui_stick_press(tui_stick *st, const ml_aircraft *ac, tui_action a, double t) {
  const tui_stick_params *p = &st->par;
  for (size_t i = 0; i < sizeof k_stick_keys / sizeof k_stick_keys[0]; i++) {
    if (k_stick_keys[i].action != a) continue;
    const int axis = k_stick_keys[i].axis;
    double *v[3] = {&st->pull, &st->right, &st->pedal};
    const double step[3] = {p->de_step_deg, p->da_step_deg, p->dr_step_deg};
    const double max[3] = {ac->de_max_deg, ac->da_max_deg, ac->dr_max_deg};
    double moved = *v[axis] + (k_stick_keys[i].way > 0 ? step[axis] : -step[axis]);
    /* pull within the elevator's travel from the trimmed position; roll and yaw from centre */
    *v[axis] = axis == 0 ? clamp_pull(st, ac, moved) : clampd(moved, -max[axis], max[axis]);
    st->held_until[axis] = t + p->hold_s;
    return;
  }
}

void tui_stick_mouse(tui_stick *st, const ml_aircraft *ac, tui_mouse_kind kind, int col, int row,
                     double t) {
  const tui_stick_params *p = &st->par;
  if (kind == TUI_MOUSE_PRESS) {
    st->grabbed = 1;
    st->grab_col = col;
    st->grab_row = row;
    st->grab_pull = st->pull;
    st->grab_right = st->right;
  }
  if (!st->grabbed) return;
  st->last_row = row;
  st->pull = clamp_pull(st, ac, st->grab_pull + (row - st->grab_row) * p->mouse_de_deg_row);
  st->right = clampd(st->grab_right + (col - st->grab_col) * p->mouse_da_deg_col, -ac->da_max_deg,
                     ac->da_max_deg);
  /* a held mouse holds the stick; let go, the spring stick starts its hold time */
  double until = kind == TUI_MOUSE_RELEASE ? t + p->hold_s : INFINITY;
  st->held_until[0] = st->held_until[1] = until;
  if (kind == TUI_MOUSE_RELEASE) st->grabbed = 0;
}

void tui_stick_centre(tui_stick *st) {
  st->pull = st->right = st->pedal = 0;
  st->grabbed = 0;
  for (int i = 0; i < 3; i++) st->held_until[i] = -INFINITY;
}

void tui_stick_trim(tui_stick *st, const ml_aircraft *ac) {
  st->de_trim = clampd(st->de_trim - st->pull, -ac->de_max_deg, ac->de_max_deg);
  st->pull = 0;
  st->grab_pull = 0; /* a drag in progress goes on from the trimmed stick */
  st->grab_row = st->last_row;
  st->held_until[0] = st->grabbed ? INFINITY : -INFINITY;
}

/* move v towards 0 by at most step */
static double towards_zero(double v, double step) {
  if (v > step) return v - step;
  if (v < -step) return v + step;
  return 0;
}

void tui_stick_update(tui_stick *st, double t, double dt) {
  const tui_stick_params *p = &st->par;
  if (p->mode != TUI_STICK_SPRING) return;
  if (t > st->held_until[0]) st->pull = towards_zero(st->pull, p->de_return_dps * dt);
  if (t > st->held_until[1]) st->right = towards_zero(st->right, p->da_return_dps * dt);
  if (t > st->held_until[2]) st->pedal = towards_zero(st->pedal, p->dr_return_dps * dt);
}

ml_controls tui_stick_controls(const tui_stick *st, const ml_aircraft *ac) {
  /* 0 - x, not -x: a centred stick gives +0, not -0 (same bits as a law holding 0) */
  ml_controls c = {.de = st->de_trim - st->pull, .da = 0.0 - st->right, .dr = 0.0 - st->pedal};
  if (st->assist_flying) c.dr = st->assist_dr;
  return ml_controls_clip(ac, c);
}

/* The assist's gains: deg of rudder per deg of sideslip, per deg s of its integral, per deg/s
 * of yaw rate. beta > 0 (air from the right) wants right rudder, dr < 0. Tuned on lesson 1's
 * roll reversals (tests/tui/test_lessons.c, rudder_assist_centres_the_string): the string
 * stays within a few degrees while full aileron rolls from 20 deg to 20 deg the other way. */
#define ASSIST_KP 12.0
#define ASSIST_KI 20.0
#define ASSIST_KR 1.0

void tui_stick_assist(tui_stick *st, const ml_aircraft *ac, double beta, double r, double dt) {
  if (!st->assist || st->pedal != 0.0) {
    st->assist_flying = 0;
    st->assist_dr = st->assist_int = 0.0;
    return;
  }
  const double r2d = 180.0 / M_PI, lim = ac->dr_max_deg;
  st->assist_int = clampd(st->assist_int - ASSIST_KI * beta * r2d * dt, -lim, lim);
  st->assist_dr = clampd(st->assist_int - ASSIST_KP * beta * r2d + ASSIST_KR * r * r2d, -lim, lim);
  st->assist_flying = 1;
}
