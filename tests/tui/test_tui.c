/* test_tui.c: the terminal flight without a terminal: key scripts, the stick's sign
 * conventions in flight, every key of the keymap, the screen model and replay determinism. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "tui_test.h"

/* Replay script text on f; returns the replay status, or -1 if the script does not parse. */
static int replay_text(tui_flight *f, const char *script) {
  tui_keyscript ks;
  ml_error err;
  if (tui_keyscript_parse(&ks, script, "test", &err) != ML_OK) {
    fprintf(stderr, "%s\n", err.msg);
    return -1;
  }
  int rc = tui_replay(f, &ks);
  tui_keyscript_free(&ks);
  return rc;
}

/* A key held down from t0 to t1: the terminal's key repeat, one press every 40 ms. */
static void held_key(char *buf, size_t size, const char *key, double t0, double t1) {
  size_t n = strlen(buf);
  for (double t = t0; t < t1 - 1e-9 && n + 40 < size; t += 0.04)
    n += (size_t)snprintf(buf + n, size - n, "%.3f %s\n", t, key);
}

/* Where a titled box's top-left corner is: "+ TITLE" on the screen; 0 if found. */
static int find_box(const tui_screen *sc, const char *title, int *bx, int *by);

/* scenario opened as open_flight does, with a screen model to draw it on in *sc; NULL (and
 * *sc NULL) after a message if either is not to be had. */
static tui_flight *open_with_screen(const char *scenario, double duration_s, tui_screen **sc) {
  tui_flight *f = open_flight(scenario, duration_s);
  *sc = f ? calloc(1, sizeof **sc) : NULL;
  if (f && !*sc) {
    fprintf(stderr, "screen model: out of memory\n");
    close_flight(f);
    f = NULL;
  }
  return f;
}

static void close_with_screen(tui_flight *f, tui_screen *sc) {
  free(sc);
  close_flight(f);
}

/* ENSURE(ok), with the screen dumped to stderr first when it fails (ok is read twice: no
 * side effects). */
#define ENSURE_ON_SCREEN(sc, ok)                                                                   \
  do {                                                                                             \
    if (!(ok)) tui_screen_dump((sc), stderr);                                                      \
    ENSURE(ok);                                                                                    \
  } while (0)

/* ------------------------------------------------------------------ key scripts */

/* Key scripts read as file `source`: bad ones, each to be refused as bad input with a message
 * holding want1 and want2 (NULL: no word asked for), and a good one that must parse. */
typedef struct script_cases {
  const char *source, *good;
  struct {
    const char *script, *want1, *want2;
  } bad[9]; /* up to the first NULL script */
} script_cases;

/* How many of c's scripts go otherwise than they should, each with a message; the good one
 * parsed into *ks for the caller to free (-1 if it does not parse, and *ks is not to be
 * freed). */
static int scripts_missed(const script_cases *c, tui_keyscript *ks) {
  int missed = 0;
  ml_error err;
  for (int i = 0; c->bad[i].script; i++) {
    ml_status st = tui_keyscript_parse(ks, c->bad[i].script, c->source, &err);
    if (st == ML_OK) tui_keyscript_free(ks);
    if (st == ML_EINPUT && (!c->bad[i].want1 || strstr(err.msg, c->bad[i].want1)) &&
        (!c->bad[i].want2 || strstr(err.msg, c->bad[i].want2)))
      continue;
    fprintf(stderr, "script \"%s\": status %d, message '%s'\n", c->bad[i].script, (int)st,
            st == ML_OK ? "" : err.msg);
    missed++;
  }
  if (tui_keyscript_parse(ks, c->good, c->source, &err) != ML_OK) {
    fprintf(stderr, "good script \"%s\" refused: %s\n", c->good, err.msg);
    return -1;
  }
  return missed;
}

/* A script with an unknown key, times out of order or a bad count must be refused with the
 * file and line; otherwise a typo would replay a different flight without a word. */
TEST(keyscript_errors_name_the_line) {
  static const script_cases c = {
      "k.txt",
      /* the good one: comments, blank lines, counts, equal times */
      "# start\n\n0.5 Down x3  # pull\n0.5 Space\n2 q\n",
      {{"# c\n1.0 Up\n2.0 Sideways\n", "k.txt:3:", "Sideways"},
       {"1.0 Up\n0.5 Down\n", "k.txt:2:", "time"},
       {"1.0 Up x0\n", "k.txt:1:", "count"},
       {"1.0 Up 3\n", "k.txt:1:", NULL},
       {"\n\nabc Up\n", "k.txt:3:", NULL},
       {"-1 Up\n", NULL, NULL},
       {"1.0\n", NULL, NULL},
       {"1.0 Up x2 extra\n", NULL, NULL}},
  };
  tui_keyscript ks;
  ENSURE(scripts_missed(&c, &ks) == 0);
  ENSURE(ks.n == 3 && ks.ev[0].count == 3 && ks.ev[0].line == 3 && ks.ev[2].t == 2.0);
  ENSURE(strcmp(ks.ev[1].key, "Space") == 0);
  tui_keyscript_free(&ks);
}

/* Every key name of the keymap must be accepted by the script parser (the README and the
 * help overlay promise that a script names keys as the keymap does). */
TEST(keyscript_accepts_every_keymap_name) {
  for (const tui_keybinding *b = tui_keymap(); b->key; b++) {
    char line[64];
    snprintf(line, sizeof line, "1.5 %s x2\n", b->key);
    tui_keyscript ks;
    ml_error err;
    ENSURE(tui_keyscript_parse(&ks, line, "k", &err) == ML_OK);
    ENSURE(ks.n == 1 && strcmp(ks.ev[0].key, b->key) == 0);
    tui_keyscript_free(&ks);
  }
}

/* A script event's time is a step index, the nearest step time's, a time halfway between two
 * going to the earlier (tui.h): at 200 steps a second, 1.0025 s (halfway between steps 200 and
 * 201) is step 200, a nanosecond later 201, and times a nanosecond either side of a step's own
 * time are that step. Checked on the conversion and on a replay, where a pause (Space) stops
 * the flight at the step its key was taken before. A failure means events land a step early or
 * late: a recorded script would replay another flight. */
TEST(keyscript_events_land_on_their_step) {
  static const struct {
    double t;
    int64_t step;
  } cases[] = {{0, 0},        {0.0025, 0},          {0.0025 + 1e-9, 1},
               {1.0, 200},    {1.0 - 1e-9, 200},    {1.0 + 1e-9, 200},
               {1.0025, 200}, {1.0025 - 1e-9, 200}, {1.0025 + 1e-9, 201},
               {1.0075, 201}, {1.3375, 267},        {1.3375 + 1e-9, 268}};
  for (size_t c = 0; c < sizeof cases / sizeof *cases; c++) {
    ENSURE(tui_key_step(cases[c].t, 0.005) == cases[c].step);
    tui_flight *f = open_flight("gust-practice", 2.0);
    ENSURE(f && f->ss.model->step_s == 0.005);
    char script[64];
    snprintf(script, sizeof script, "%.10f Space\n", cases[c].t);
    ENSURE(replay_text(f, script) == 0);
    if (!f->paused || f->ss.s.steps != cases[c].step)
      fprintf(stderr, "Space at %.10f s: paused %d at step %lld, expected step %lld\n", cases[c].t,
              f->paused, (long long)f->ss.s.steps, (long long)cases[c].step);
    ENSURE(f->paused && f->ss.s.steps == cases[c].step);
    close_flight(f);
  }
  /* where a second is no whole number of steps (0.375 s): t / dt, 1.5 steps exactly is step 1 */
  ENSURE(tui_key_step(0.5625, 0.375) == 1 && tui_key_step(0.5625 + 1e-9, 0.375) == 2);
  ENSURE(tui_key_step(1e300, 0.005) == INT64_MAX);
}

/* ------------------------------------------------------------------ stick and signs */

/* Pulling back for 2 s must raise the nose and slow the glider (pull = nose up, docs/model.md
 * section 4: de negative). A sign error in the stick mapping would pitch the nose down and speed
 * up. */
TEST(pull_back_raises_nose_and_slows) {
  tui_flight *base = open_flight("gust-practice", 2.6), *pull = open_flight("gust-practice", 2.6);
  ENSURE(base && pull);
  char script[8192] = "";
  held_key(script, sizeof script, "Down", 0.5, 2.5);
  ENSURE(replay_text(base, "") == 0);
  ENSURE(replay_text(pull, script) == 0);
  double dtheta = (pull->ss.d.theta - base->ss.d.theta) * R2D, dV = pull->ss.d.V - base->ss.d.V;
  fprintf(stderr, "pull 2 s: theta %+.2f deg, V %+.2f m/s, de %.2f deg\n", dtheta, dV,
          pull->ss.s.ctl.de);
  ENSURE(pull->ss.s.ctl.de < base->ss.s.ctl.de - 5.0); /* the elevator went trailing edge up */
  ENSURE(dtheta > 3.0);
  ENSURE(dV < -0.5);
  close_flight(base);
  close_flight(pull);
}

/* Stick right must bank right (phi > 0) and then turn the heading right (psi grows, north
 * to east); right pedal must yaw right (r > 0). Mirror-image mistakes in da or dr fail here.
 * The heading is read after 8 s: the first seconds carry adverse yaw (the aileron's own
 * yawing moment, dCn = -0.1611e-3 da, and the sideslip it builds) before the bank turns the
 * glider. */
TEST(roll_right_banks_and_turns_right) {
  tui_flight *base = open_flight("calm-glide", 8.0), *roll = open_flight("calm-glide", 8.0);
  ENSURE(base && roll);
  /* five presses of stick right held for 1.5 s, then centred (the stay stick) */
  ENSURE(replay_text(base, "") == 0);
  ENSURE(replay_text(roll, "0.5 Right x5\n2.0 c\n") == 0);
  fprintf(stderr, "roll right: phi %+.1f deg, psi %+.1f deg\n", roll->ss.d.phi * R2D,
          (roll->ss.d.psi - base->ss.d.psi) * R2D);
  ENSURE(roll->ss.d.phi * R2D > 5.0);
  ENSURE((roll->ss.d.psi - base->ss.d.psi) * R2D > 5.0);
  double base_psi = base->ss.d.psi;
  close_flight(base);
  close_flight(roll);

  tui_flight *left = open_flight("calm-glide", 8.0);
  ENSURE(left);
  ENSURE(replay_text(left, "0.5 Left x5\n2.0 c\n") == 0);
  ENSURE(left->ss.d.phi * R2D < -5.0);
  ENSURE((left->ss.d.psi - base_psi) * R2D < -5.0);
  close_flight(left);

  tui_flight *yaw = open_flight("calm-glide", 1.5);
  ENSURE(yaw);
  ENSURE(replay_text(yaw, "0.5 x x3\n") == 0);
  fprintf(stderr, "right pedal: r %+.2f deg/s, dr %.1f\n", yaw->ss.s.x.omega[2] * R2D,
          yaw->ss.s.ctl.dr);
  ENSURE(yaw->ss.s.ctl.dr < 0 && yaw->ss.s.x.omega[2] > 0);
  close_flight(yaw);
}

/* calm-glide flown for duration_s with the spring stick and script; de0_deg (if not NULL)
 * gets the elevator before the script. NULL after a message if the flight does not open or
 * the script does not replay. */
static tui_flight *fly_spring(double duration_s, const char *script, double *de0_deg) {
  tui_flight *f = open_flight("calm-glide", duration_s);
  if (!f) return NULL;
  f->stick.par.mode = TUI_STICK_SPRING;
  if (de0_deg) *de0_deg = f->ss.s.ctl.de;
  int rc = replay_text(f, script);
  if (rc != 0) {
    fprintf(stderr, "replay of \"%s\" with the spring stick: %d\n", script, rc);
    close_flight(f);
    return NULL;
  }
  return f;
}

/* The spring stick recentres once the key is let go (no key-up event in a terminal): the
 * control must come back to the trim position, and stay there while the key repeats. */
TEST(spring_stick_holds_while_repeating_and_recentres) {
  double de0;
  char script[8192] = "";
  held_key(script, sizeof script, "Down", 0.1, 1.0);
  tui_flight *f = fly_spring(1.0, script, &de0);
  ENSURE(f);
  ENSURE(f->ss.s.ctl.de < de0 - 5.0); /* held: still pulled at the end */
  close_flight(f);
  f = fly_spring(5.0, "0.1 Down x6\n", NULL);
  ENSURE(f);
  ENSURE_NEAR(f->ss.s.ctl.de, de0, 1e-12);       /* let go at 0.1 s: back to trim long before 5 s */
  ENSURE(f->stick.par.mode == TUI_STICK_SPRING); /* kept over the flight */
  close_flight(f);
}

/* The stay stick (the default) keeps a partial deflection with no further key work: six
 * pulls and three presses of left stick at 0.1 s must still be there at 5 s, exactly, and
 * survive a restart's reset of the mode. Failing, a pilot could not hold a slip or opposite
 * aileron against the spiral without hammering keys. */
TEST(stay_stick_keeps_its_deflection) {
  tui_flight *f = open_flight("calm-glide", 5.0);
  ENSURE(f);
  ENSURE(f->stick.par.mode == TUI_STICK_STAY);
  double de0 = f->ss.s.ctl.de;
  ENSURE(replay_text(f, "0.1 Down x6\n0.1 Left x3\n0.1 x x2\n") == 0);
  ENSURE_NEAR(f->ss.s.ctl.de, de0 - 3.0, 1e-12);
  ENSURE_NEAR(f->ss.s.ctl.da, 6.0, 1e-12);
  ENSURE_NEAR(f->ss.s.ctl.dr, -5.0, 1e-12);
  /* c centres all three: no pull, aileron or pedal is left on the stick */
  ENSURE(f->stick.pull != 0 && f->stick.right != 0 && f->stick.pedal != 0);
  ENSURE(tui_flight_key(f, "c") & TUI_HANDLED);
  ENSURE(f->stick.pull == 0 && f->stick.right == 0 && f->stick.pedal == 0);
  /* and a restart (r) keeps the stay mode */
  ENSURE(tui_flight_key(f, "r") & TUI_NEW_FLIGHT);
  ENSURE(f->stick.par.mode == TUI_STICK_STAY);
  close_flight(f);
}

/* The mouse stick: a press grabs, a drag moves stick and ailerons by the cells moved since
 * the press (down = pull, 1 deg a row; right = stick right, 1 deg a column), a release
 * leaves the stick there. A drag without a press does nothing, and with the spring stick
 * the stick holds while the button is down and returns after the release. */
TEST(mouse_drag_is_a_continuous_stick) {
  tui_flight *f = open_flight("calm-glide", 3.0);
  ENSURE(f);
  double de0 = f->ss.s.ctl.de;
  ENSURE(replay_text(f, "0.2 mouse drag 30 9\n" /* no press: ignored */
                        "0.5 mouse press 12 3\n"
                        "0.6 mouse drag 13 5\n"
                        "0.7 mouse drag 16 7\n" /* 4 rows down, 4 columns right */
                        "0.8 mouse release 16 7\n"
                        "1.0 mouse drag 0 0\n" /* released: ignored */
                        "1.2 Space\n") == 0);
  ENSURE_NEAR(f->ss.s.ctl.de, de0 - 4.0, 1e-12); /* pulled 4 deg: trailing edge up */
  ENSURE_NEAR(f->ss.s.ctl.da, -4.0, 1e-12);      /* stick right: da < 0 */
  ENSURE(!f->stick.grabbed);
  /* a second grab goes on from where the first left it; dragging far beyond the limits
   * clips at them */
  ENSURE(tui_flight_mouse(f, TUI_MOUSE_PRESS, 5, 5) & TUI_HANDLED);
  tui_flight_mouse(f, TUI_MOUSE_DRAG, 5 - 200, 5 - 300);
  ENSURE_NEAR(f->stick.right, -f->ss.model->ac.da_max_deg, 1e-12);
  ENSURE_NEAR(f->stick.de_trim - f->stick.pull, f->ss.model->ac.de_max_deg, 1e-12);
  close_flight(f);

  f = fly_spring(4.0, "0.5 mouse press 0 0\n0.6 mouse drag 0 3\n2.0 Space\n", NULL);
  ENSURE(f);
  ENSURE_NEAR(f->ss.s.ctl.de, de0 - 3.0, 1e-12); /* held 1.4 s: the spring does not pull back */
  close_flight(f);
  f = fly_spring(4.0, "0.5 mouse press 0 0\n0.6 mouse drag 0 3\n0.7 mouse release 0 3\n", NULL);
  ENSURE(f);
  ENSURE_NEAR(f->ss.s.ctl.de, de0, 1e-12); /* let go: back to trim */
  close_flight(f);
}

/* Mouse lines of a key script: a bad kind, missing or non-integer cells, too many fields
 * are refused naming file and line; good ones carry kind and cells. */
TEST(keyscript_mouse_lines) {
  static const script_cases c = {
      "k",
      "1 mouse press 3 4\n1.5 mouse drag -2 9\n2 Up x2\n",
      {{"1 mouse click 3 4\n", "k:1: mouse", "click"},
       {"1 mouse press 3\n", "k:1: mouse", NULL},
       {"\n1 mouse drag 3 x4\n", "k:2: mouse: ROW", "x4"},
       {"1 mouse drag 3 4 5\n", NULL, NULL},
       {"1 mouse drag 3000 4\n", NULL, NULL},
       {"1 Up 2 3\n", NULL, NULL}},
  };
  tui_keyscript ks;
  ENSURE(scripts_missed(&c, &ks) == 0);
  ENSURE(ks.n == 3 && ks.ev[0].mouse == TUI_MOUSE_PRESS && ks.ev[0].col == 3 && ks.ev[0].row == 4 &&
         ks.ev[1].mouse == TUI_MOUSE_DRAG && ks.ev[1].col == -2 && ks.ev[2].mouse == 0 &&
         ks.ev[2].count == 2);
  tui_keyscript_free(&ks);
}

/* SGR mouse reports as a terminal writes them (xterm's ctlseqs: button 0 press, 32 added
 * for motion, final m on release, 1-based cells): the first button's events come out with
 * 0-based cells, other buttons and the wheel are ignored, a malformed body refused. A wrong
 * decoding would move the stick by a cell too many, or take a wheel turn for a grab. */
TEST(sgr_mouse_reports_decode) {
  tui_mouse_kind k = 0;
  int x = -9, y = -9;
  ENSURE(tui_sgr_mouse_decode("0;12;5M", &k, &x, &y) == 1 && k == TUI_MOUSE_PRESS && x == 11 &&
         y == 4);
  ENSURE(tui_sgr_mouse_decode("32;200;100M", &k, &x, &y) == 1 && k == TUI_MOUSE_DRAG && x == 199 &&
         y == 99); /* beyond the X10 format's 223 - 32 limit too */
  ENSURE(tui_sgr_mouse_decode("0;3;4m", &k, &x, &y) == 1 && k == TUI_MOUSE_RELEASE && x == 2 &&
         y == 3);
  k = 0;
  ENSURE(tui_sgr_mouse_decode("64;3;4M", &k, &x, &y) == 0 && k == 0); /* wheel up */
  ENSURE(tui_sgr_mouse_decode("2;3;4M", &k, &x, &y) == 0 && k == 0);  /* right button */
  ENSURE(tui_sgr_mouse_decode("0;3;4", &k, &x, &y) == -1);
  ENSURE(tui_sgr_mouse_decode("0;0;4M", &k, &x, &y) == -1);
  ENSURE(tui_sgr_mouse_decode("0;3;4Mx", &k, &x, &y) == -1);
}

/* ------------------------------------------------------------------ every key */

typedef struct key_case {
  tui_action action;
  const char *script;     /* %s: the key under test */
  const char *ref_script; /* the reference flight's; NULL: the script without the key */
  int (*check)(const tui_flight *f, const tui_flight *ref);
} key_case;

static int ck_pull(const tui_flight *f, const tui_flight *r) {
  return f->ss.s.ctl.de < r->ss.s.ctl.de - 0.4;
}
static int ck_push(const tui_flight *f, const tui_flight *r) {
  return f->ss.s.ctl.de > r->ss.s.ctl.de + 0.4;
}
static int ck_roll_left(const tui_flight *f, const tui_flight *r) {
  return f->ss.s.ctl.da > r->ss.s.ctl.da + 1;
}
static int ck_roll_right(const tui_flight *f, const tui_flight *r) {
  return f->ss.s.ctl.da < r->ss.s.ctl.da - 1;
}
static int ck_yaw_left(const tui_flight *f, const tui_flight *r) {
  return f->ss.s.ctl.dr > r->ss.s.ctl.dr + 1;
}
static int ck_yaw_right(const tui_flight *f, const tui_flight *r) {
  return f->ss.s.ctl.dr < r->ss.s.ctl.dr - 1;
}
static int ck_centre(const tui_flight *f, const tui_flight *r) {
  /* at 0.6 s the reference still holds its pull, roll and pedal; the centred one does not */
  return r->stick.pull > 0 && r->stick.right > 0 && r->stick.pedal > 0 && f->stick.pull == 0 &&
         f->stick.right == 0 && f->stick.pedal == 0 && f->ss.s.ctl.de == f->stick.de_trim &&
         f->ss.s.ctl.da == 0 && f->ss.s.ctl.dr == 0;
}
static int ck_trim(const tui_flight *f, const tui_flight *r) {
  /* 4 pulls of 0.5 deg, then trim: the pulled elevator is now the hands-off one */
  return fabs(f->stick.de_trim - (r->stick.de_trim - 2.0)) < 1e-9 && f->stick.pull == 0 &&
         fabs(f->ss.s.ctl.de - f->stick.de_trim) < 1e-9;
}
static int ck_pause(const tui_flight *f, const tui_flight *r) {
  (void)r;
  return f->paused && fabs(f->ss.s.t - 1.0) < 0.003 && !f->ss.ended;
}
static int ck_step(const tui_flight *f, const tui_flight *r) {
  (void)r;
  return f->paused && f->ss.s.steps == 200 + 3;
}
static int ck_faster(const tui_flight *f, const tui_flight *r) {
  (void)r;
  return f->scale_exp == 3 && tui_flight_time_scale(f) == 8.0;
}
static int ck_slower(const tui_flight *f, const tui_flight *r) {
  (void)r;
  return f->scale_exp == -2 && tui_flight_time_scale(f) == 0.25;
}
static int ck_restart(const tui_flight *f, const tui_flight *r) {
  return f->flight_no == 2 && f->scale_exp == 0 && tui_flight_time_scale(f) == 1.0 &&
         f->ss.s.t == r->ss.s.t && f->ss.s.steps == r->ss.s.steps &&
         ml_state_hash(&f->ss.s) == ml_state_hash(&r->ss.s);
}
static int ck_chooser(const tui_flight *f, const tui_flight *r) {
  (void)r;
  return f->chooser == 1 && f->paused == 0 && !tui_flight_running(f);
}
static int ck_record(const tui_flight *f, const tui_flight *r) {
  (void)r;
  /* and the message says where the rows go */
  return f->recording == 1 && strstr(f->message, "recording on: ") &&
         strstr(f->message, "/microlift-gust-practice-1.csv");
}
static int ck_zoom_in(const tui_flight *f, const tui_flight *r) {
  return f->map_zoom == r->map_zoom - 1;
}
static int ck_zoom_out(const tui_flight *f, const tui_flight *r) {
  return f->map_zoom == r->map_zoom + 2;
}
static int ck_ghost(const tui_flight *f, const tui_flight *r) {
  (void)r;
  return f->ss.ghost.loaded ? f->ghost_visible == 0 : strstr(f->message, "no ghost") != NULL;
}
static int ck_view(const tui_flight *f, const tui_flight *r) {
  /* twice: full screen; the flight itself is the reference's, bit for bit */
  return r->view == TUI_VIEW_OFF && f->view == TUI_VIEW_FULL &&
         ml_state_hash(&f->ss.s) == ml_state_hash(&r->ss.s);
}
static int ck_view_camera(const tui_flight *f, const tui_flight *r) {
  return r->view_camera == 0 && f->view_camera == 1 &&
         ml_state_hash(&f->ss.s) == ml_state_hash(&r->ss.s);
}
static int ck_help(const tui_flight *f, const tui_flight *r) {
  (void)r;
  return f->help == 1 && !tui_flight_running(f);
}
static int ck_select(const tui_flight *f, const tui_flight *r) {
  const char *const *names = ml_builtin_scenario_names();
  return strcmp(r->ss.model->name, names[0]) == 0 && strcmp(f->ss.model->name, names[1]) == 0 &&
         f->chooser == 0 && f->flight_no == 2;
}
static int ck_back(const tui_flight *f, const tui_flight *r) {
  (void)r;
  return f->help == 0 && f->chooser == 0 && f->ss.s.t > 1.9;
}
static int ck_quit(const tui_flight *f, const tui_flight *r) {
  (void)r;
  return fabs(f->ss.s.t - 1.0) < 0.003 && f->stick.pull == 0; /* the pull after q never came */
}

/* The scenario every key case flies (ck_record looks for its name in the recording's). */
static const char k_key_scenario[] = "gust-practice";

/* What each key should do, through the key script and the one input path. "%s" is the key
 * under test; the reference flight flies the same script without it (key replaced by
 * nothing), and the check compares the two. */
/* Without a tone attached (these flights have none) the audio keys say so and leave the
 * flight as it was; test_audio_keys below presses them with a tone. */
static int ck_audio(const tui_flight *f, const tui_flight *r) {
  return strstr(f->message, "no audio vario") &&
         ml_state_hash(&f->ss.s) == ml_state_hash(&r->ss.s) && !f->audio_muted &&
         f->audio_source == MLA_SRC_TE;
}

/* the rudder assist: with 10 deg of aileron the adverse yaw slips the reference; the assist
 * moves the rudder (right, against the slip) and the slip is at most half of it */
static int ck_assist(const tui_flight *f, const tui_flight *r) {
  return f->stick.assist && f->stick.assist_flying && r->ss.s.ctl.dr == 0 &&
         f->ss.s.ctl.dr * r->ss.d.beta < 0 && fabs(f->ss.d.beta) < 0.5 * fabs(r->ss.d.beta) &&
         strstr(f->message, "rudder assist on");
}

static const key_case k_cases[] = {
    {TUI_ACT_ASSIST, "0.2 %s\n0.5 Right x5\n", NULL, ck_assist},
    {TUI_ACT_PULL, "1.0 %s\n1.2 Space\n", NULL, ck_pull},
    {TUI_ACT_PUSH, "1.0 %s\n1.2 Space\n", NULL, ck_push},
    {TUI_ACT_ROLL_LEFT, "1.0 %s\n1.2 Space\n", NULL, ck_roll_left},
    {TUI_ACT_ROLL_RIGHT, "1.0 %s\n1.2 Space\n", NULL, ck_roll_right},
    {TUI_ACT_YAW_LEFT, "1.0 %s\n1.2 Space\n", NULL, ck_yaw_left},
    {TUI_ACT_YAW_RIGHT, "1.0 %s\n1.2 Space\n", NULL, ck_yaw_right},
    {TUI_ACT_CENTRE, "0.5 Down x4\n0.5 Right x4\n0.5 x x4\n0.52 %s\n0.6 Space\n", NULL, ck_centre},
    {TUI_ACT_TRIM, "0.5 Down x4\n0.52 %s\n0.6 Space\n", NULL, ck_trim},
    {TUI_ACT_PAUSE, "1.0 %s\n", NULL, ck_pause},
    {TUI_ACT_STEP, "1.0 Space\n1.0 %s x3\n", NULL, ck_step},
    {TUI_ACT_FASTER, "0.5 %s x9\n", NULL, ck_faster},
    {TUI_ACT_SLOWER, "0.5 %s x9\n", NULL, ck_slower},
    /* after the restart the pull and the x4 time scale are gone: a fresh flight, bit for bit */
    {TUI_ACT_RESTART, "0.3 + x2\n0.4 Down x9\n1.0 %s\n", "", ck_restart},
    {TUI_ACT_CHOOSER, "1.0 %s\n", NULL, ck_chooser},
    {TUI_ACT_RECORD, "1.0 %s\n", NULL, ck_record},
    {TUI_ACT_ZOOM_IN, "1.0 %s\n", NULL, ck_zoom_in},
    {TUI_ACT_ZOOM_OUT, "1.0 %s x2\n", NULL, ck_zoom_out},
    {TUI_ACT_GHOST, "1.0 %s\n", NULL, ck_ghost},
    {TUI_ACT_VIEW, "1.0 %s x2\n", NULL, ck_view},
    {TUI_ACT_VIEW_CAMERA, "1.0 %s\n", NULL, ck_view_camera},
    {TUI_ACT_HELP, "1.0 %s\n", NULL, ck_help},
    {TUI_ACT_SELECT, "1.0 o\n1.0 Down\n1.0 %s\n", NULL, ck_select},
    {TUI_ACT_BACK, "0.5 h\n0.5 %s\n1.0 o\n1.0 %s\n", NULL, ck_back},
    {TUI_ACT_QUIT, "1.0 %s\n1.5 Down\n", NULL, ck_quit},
    {TUI_ACT_AUDIO, "1.0 %s\n", NULL, ck_audio},
    {TUI_ACT_AUDIO_SOURCE, "1.0 %s\n", NULL, ck_audio},
};

static void without_key(char *out, size_t n, const char *script) {
  /* the same script with the key under test left out (its lines become comments) */
  char tmp[512];
  snprintf(tmp, sizeof tmp, "%s", script);
  out[0] = '\0';
  for (char *line = strtok(tmp, "\n"); line; line = strtok(NULL, "\n")) {
    if (strstr(line, "%s")) continue;
    strncat(out, line, n - strlen(out) - 2);
    strncat(out, "\n", n - strlen(out) - 1);
  }
}

/* Every key the help overlay lists must do what its line says. A key added to the keymap
 * without a case here fails this test, so the table cannot drift from the keys. */
TEST(every_key_does_what_the_help_says) {
  char dir[] = "/tmp/mltui-rec-XXXXXX";
  ENSURE(mkdtemp(dir));
  for (const tui_keybinding *b = tui_keymap(); b->key; b++) {
    const key_case *kc = NULL;
    for (size_t i = 0; i < sizeof k_cases / sizeof k_cases[0]; i++)
      if (k_cases[i].action == b->action) kc = &k_cases[i];
    if (!kc) fprintf(stderr, "key %s (%s): no test case\n", b->key, tui_action_name(b->action));
    ENSURE(kc);
    char script[512], ref_script[512];
    snprintf(script, sizeof script, kc->script, b->key, b->key);
    without_key(ref_script, sizeof ref_script, kc->script);
    double dur = 2.0;
    tui_flight *f = open_flight(k_key_scenario, dur), *r = open_flight(k_key_scenario, dur);
    ENSURE(f && r);
    tui_recorder rec;
    tui_recorder_init(&rec, NULL, dir, 10);
    tui_flight_observe(f, tui_recorder_observer(&rec));
    if (kc->ref_script) snprintf(ref_script, sizeof ref_script, "%s", kc->ref_script);
    ENSURE(replay_text(r, ref_script) == 0);
    ENSURE(replay_text(f, script) == 0);
    int ok = kc->check(f, r);
    if (!ok)
      fprintf(stderr, "key %s (%s) did not do what the help says: t %.3f steps %lld\n", b->key,
              b->help, f->ss.s.t, (long long)f->ss.s.steps);
    ENSURE(ok);
    if (b->action == TUI_ACT_RECORD) {
      /* recording on at 1.0 s: a CSV with its comment line, a header and the rows from 1.0 s
       * to the end */
      ENSURE(rec.last_written[0]);
      FILE *csv = fopen(rec.last_written, "r");
      ENSURE(csv);
      int lines = 0, c;
      while ((c = fgetc(csv)) != EOF) lines += c == '\n';
      fclose(csv);
      ENSURE(lines == 2 + 20); /* comment, header and a row every 0.05 s in (1, 2] */
      remove(rec.last_written);
    }
    if (b->action == TUI_ACT_HELP) {
      tui_screen *sc = calloc(1, sizeof *sc);
      ENSURE(sc);
      tui_draw(f, sc, 80, 24);
      int has = tui_screen_contains(sc, "HELP") && tui_screen_contains(sc, "trim: hold");
      free(sc);
      ENSURE(has);
    }
    close_flight(f);
    close_flight(r);
  }
  rmdir(dir);
}

/* --duration holds for a scenario picked in the chooser too (it was the scenario's own). */
TEST(duration_holds_for_the_chooser) {
  tui_flight *f = open_flight("gust-practice", 0);
  ENSURE(f);
  f->ss.owned->duration_s = f->duration_s = 2.0;
  ENSURE(replay_text(f, "0.5 o\n0.5 Down\n0.5 Enter\n") == 0);
  ENSURE(f->flight_no == 2 && strcmp(f->ss.model->name, "gust-practice") != 0);
  ENSURE(f->ss.model->duration_s == 2.0 && f->ss.ended == ML_END_DURATION);
  ENSURE_NEAR(f->ss.s.t, 2.0, 1e-9);
  close_flight(f);
}

/* The ghost key hides and shows the track of a loaded control law, and the ghost flies the
 * law in its own state: a law holding the trimmed controls must glide exactly like a pilot
 * who touches nothing. */
TEST(ghost_flies_its_law_alongside) {
  tui_flight *f = open_flight("calm-glide", 3.0);
  ENSURE(f);
  char path[] = "/tmp/mltui-ghost-XXXXXX";
  int fd = mkstemp(path);
  ENSURE(fd >= 0);
  FILE *g = fdopen(fd, "w");
  ENSURE(g);
  fprintf(g, "t_s,de_deg,da_deg,dr_deg\n0,%.17g,0,0\n100,%.17g,0,0\n", f->ss.s.ctl.de,
          f->ss.s.ctl.de);
  fclose(g);
  ml_error err;
  ENSURE(tui_flight_load_ghost(f, path, &err) == ML_OK);
  remove(path);
  ENSURE(replay_text(f, "1.0 g\n") == 0);
  ENSURE(f->ghost_visible == 0 && f->ss.ghost.track.n > 5);
  ENSURE(f->ss.ghost.s.steps == f->ss.s.steps);
  ENSURE(ml_state_hash(&f->ss.ghost.s) == ml_state_hash(&f->ss.s));
  close_flight(f);
}

/* ------------------------------------------------------------------ screen model */

/* The layout at 80x24 shows every panel with numbers; below 80x24 it says it is too small;
 * a larger terminal gets a larger map. */
TEST(screen_layout_and_sizes) {
  tui_screen *sc;
  tui_flight *f = open_with_screen("gust-practice", 3.0, &sc);
  ENSURE(f);
  ENSURE(replay_text(f, "2.0 Space\n") == 0);
  tui_draw(f, sc, 80, 24);
  ENSURE(sc->w == 80 && sc->h == 24);
  static const char *const must[] = {
      "ATTITUDE",      "MAP",   "MICROLIFT", "CONTROLS", "SIDE VIEW", "speed",   "vario",
      "netto",         "h_t",   "C_Lm",      "beta*",    "F_m",       "HDG 000", "PAUSED",
      "gust-practice", "alpha", "L/D",       "load",     "slip",      "turn",    "updraft"};
  for (size_t i = 0; i < sizeof must / sizeof must[0]; i++) {
    if (!tui_screen_contains(sc, must[i])) fprintf(stderr, "80x24 screen lacks '%s':\n", must[i]);
    ENSURE_ON_SCREEN(sc, tui_screen_contains(sc, must[i]));
  }
  ENSURE(!tui_screen_contains(sc, "too small"));
  tui_draw(f, sc, 60, 20);
  ENSURE(tui_screen_contains(sc, "too small") && tui_screen_contains(sc, "80x24"));
  tui_draw(f, sc, 79, 40);
  ENSURE(tui_screen_contains(sc, "too small"));
  /* the map panel widens with the terminal: its top edge runs on from its corner */
  tui_draw(f, sc, 140, 45);
  ENSURE(sc->w == 140 && sc->h == 45);
  int edge = 0, mx = -1, my = -1;
  ENSURE(find_box(sc, "MAP", &mx, &my) == 0 && my == 1);
  for (int x = mx + 1; x < sc->w && sc->cell[1][x].ch != '+'; x++) edge++;
  ENSURE(edge > 70);
  ENSURE(tui_screen_contains(sc, "arrows stick"));
  close_with_screen(f, sc);
}

/* Extreme values keep to their fields: a number wider than its field loses decimals or
 * saturates (">999"), so it never runs into the bar, unit or panel next to it (seen before:
 * "alpha  -139.5 +", "vario  -71.92[", "3452 m flown+"). */
TEST(readouts_keep_to_their_fields) {
  tui_screen *sc;
  tui_flight *f = open_with_screen("gust-practice", 1.0, &sc);
  ENSURE(f);
  ml_derived *d = &f->ss.d;
  d->V = 79.4;
  d->alpha = -139.5 / R2D;
  d->beta = -139.0 / R2D;
  d->beta_star = -90.0 / R2D;
  d->vario = d->te_vario = -71.92;
  d->netto = 88.81;
  d->LD = -12345.0;
  d->nz = -12.25;
  d->h = -0.1;
  d->Fm_N = 12345.0;
  d->CLm = -1.2345;
  d->ht_gain[ML_WORK_AERO] = -1234.5;
  d->ht_gain[ML_WORK_MICROLIFT] = 0.004;
  d->ht_gain[ML_WORK_APPARENT] = 118.52;
  f->ss.track.dist = 34520.0;
  tui_draw(f, sc, 80, 24);
  char row[24][128];
  for (int y = 0; y < 24; y++) {
    for (int x = 0; x < 80; x++) row[y][x] = sc->cell[y][x].ch ? sc->cell[y][x].ch : ' ';
    row[y][80] = '\0';
  }
  int bad = 0;
  for (int y = 11; y < 23; y++) /* the flight column ends at 25, the map's frame at 27 */
    if (row[y][26] != ' ' || (row[y][27] != '|' && row[y][27] != '+')) bad = 1;
  for (int y = 0; y < 24; y++) {
    static const char *const bars[] = {" vario ", " TE ", " netto "};
    for (int k = 0; k < 3; k++)
      if (strncmp(row[y], bars[k], strlen(bars[k])) == 0 && row[y][14] != '[') bad = 1;
  }
  if (!tui_screen_contains(sc, "m flown +") || !tui_screen_contains(sc, "deg  L/D") ||
      !tui_screen_contains(sc, "m app.mass") || !tui_screen_contains(sc, "%W") ||
      !tui_screen_contains(sc, "L/D <-9") || !tui_screen_contains(sc, "km/h"))
    bad = 1;
  ENSURE_ON_SCREEN(sc, !bad);
  close_with_screen(f, sc);
}

/* ------------------------------------------------------------------ coach and plain words */

/* The cues against their closed forms in a known field: lateral-gradient has dU/dy = 0.3 1/s
 * everywhere (the updraft grows to the east). Flying north, the gradient is 90 deg right of
 * the nose, the track runs along the iso-updraft lines (cross 0) and Eq. 22 gives beta* =
 * +90 deg (all of the gradient along the span), clipped to the data's +15: slip right, to
 * the stronger updraft. Flying east: the gradient is ahead, the crossing square (90), beta*
 * 0. Flying north-west: gradient 135 right (behind the wing), crossing 45; Eq. 22's atan is
 * there the least microlift (-45 deg), the best within +-15 deg is +15 (C_Lm ~ gx cos(b) +
 * gy sin(b) with gx < 0 < gy). Flying west, gradient straight behind: any slip helps alike.
 * Calm air: flat, "any slip". A sign slip in any of these sends the pilot the wrong way. */
TEST(coach_cues_closed_forms) {
  tui_flight *f = open_flight("lateral-gradient", 1.0);
  ENSURE(f);
  double r0[3] = {0, 0, -1000}, om[3] = {0, 0, 0};
  tui_coach c;
  struct {
    double psi_deg, rel, cross, beta_star;
    const char *slip;
    int clipped;
  } k[] = {
      {0, 90, 0, 15, "slip right", 1},     {90, 0, 90, 0, "no slip", 0},
      {-45, 135, 45, 15, "slip right", 1}, {180, -90, 0, -15, "slip left", 1},
      {-90, 180, 90, NAN, "any slip", 0},
  };
  for (size_t i = 0; i < sizeof k / sizeof k[0]; i++) {
    ml_state_set(f->ss.model, &f->ss.s, r0, 12, 0.05, 0, 0, 0, k[i].psi_deg / R2D, om);
    ml_derive(f->ss.model, &f->ss.s, &f->ss.d);
    tui_coach_of(f, &c);
    fprintf(stderr, "psi %4.0f: grad %+.1f cross %.1f beta* %+.1f %s\n", k[i].psi_deg,
            c.grad_rel_deg, c.cross_deg, c.beta_star_deg, c.slip);
    ENSURE(!c.flat);
    ENSURE_NEAR(c.grad_1ps, 0.3, 1e-9);
    ENSURE_NEAR(c.grad_rel_deg, k[i].rel, 1e-6);
    ENSURE_NEAR(c.cross_deg, k[i].cross, 1e-6);
    if (isnan(k[i].beta_star))
      ENSURE(isnan(c.beta_star_deg));
    else
      ENSURE_NEAR(c.beta_star_deg, k[i].beta_star, 1e-6);
    ENSURE(strcmp(c.slip, k[i].slip) == 0 && c.beta_star_clipped == k[i].clipped);
  }
  close_flight(f);
  f = open_flight("calm-glide", 1.0);
  ENSURE(f);
  tui_coach_of(f, &c);
  ENSURE(c.flat && strcmp(c.slip, "any slip") == 0 && isnan(c.cross_deg) && isnan(c.beta_star_deg));
  close_flight(f);
}

/* The energy budget's split of the aerodynamic work: in still air (calm-glide) the air does
 * no work, so the drag is all of it (to the step's trapezoid error); the drag only ever
 * takes energy; in gust-practice's first band the rising air gives energy. Without the
 * split, "drag" read as the updraft's gain net of drag. */
TEST(energy_budget_air_work_and_drag) {
  tui_flight *f = open_flight("calm-glide", 20.0);
  ENSURE(f);
  ENSURE(replay_text(f, "2 Down x4\n8 Up x8\n") == 0);
  tui_coach c;
  tui_coach_of(f, &c);
  fprintf(stderr, "calm: air %+.6f drag %+.6f aero %+.6f m\n", c.air_m, c.drag_m,
          f->ss.d.ht_gain[ML_WORK_AERO]);
  ENSURE(c.drag_m < -5.0);
  ENSURE(fabs(c.air_m) < 1e-5 * fabs(c.drag_m));
  close_flight(f);
  f = open_flight("gust-practice", 22.0);
  ENSURE(f);
  double last = 0;
  int monotone = 1;
  for (int i = 0; i < 4400 && !f->ss.ended; i++) {
    tui_flight_step(f);
    tui_coach_of(f, &c);
    if (c.drag_m > last + 1e-9) monotone = 0;
    last = c.drag_m;
  }
  tui_coach_of(f, &c);
  fprintf(stderr, "band: air %+.2f drag %+.2f ML %+.3f m at x %.0f m\n", c.air_m, c.drag_m, c.ml_m,
          f->ss.s.x.r[0]);
  ENSURE(monotone && c.air_m > 2.0 && c.drag_m < 0);
  close_flight(f);
}

/* The peak holds: sharp-gust's microlift lasts about 0.1 s; the vario and C_Lm peaks must
 * still show it 1.5 s later (when the present value has died away) and let it go after
 * the 2 s hold. */
TEST(peak_hold_keeps_a_gust_pulse) {
  tui_flight *f = open_flight("sharp-gust", 8.0);
  ENSURE(f);
  double vmax = 0, tmax = 0, cmax = 0;
  while (!f->ss.ended && f->ss.s.t < 8.0) {
    tui_flight_step(f);
    if (fabs(f->ss.st.ml_vario) > fabs(vmax)) vmax = f->ss.st.ml_vario, tmax = f->ss.s.t;
    if (fabs(f->ss.d.CLm) > fabs(cmax)) cmax = f->ss.d.CLm;
    if (vmax != 0 && fabs(f->ss.s.t - (tmax + 1.5)) < 0.0025) {
      fprintf(stderr, "pulse %+.3f m/s at %.2f s; at +1.5 s: %+.4f, held %+.3f; C_Lm held %+.3f\n",
              vmax, tmax, f->ss.st.ml_vario, f->ss.st.ml_vario_pk, f->ss.st.clm_pk);
      ENSURE(fabs(f->ss.st.ml_vario) < 0.2 * fabs(vmax));
      ENSURE(f->ss.st.ml_vario_pk == vmax && f->ss.st.clm_pk == cmax);
    }
  }
  ENSURE(vmax > 0.05 && tmax < 5.0);
  ENSURE(fabs(f->ss.st.ml_vario_pk) < 0.2 * fabs(vmax) && fabs(f->ss.st.clm_pk) < 0.2 * fabs(cmax));
  close_flight(f);
}

/* Every symbol of the microlift and score panels is on the help's symbols page, at the start
 * of a line; every help line fits its box (none loses its end) and ends with a full stop. */
TEST(help_explains_every_panel_symbol) {
  tui_screen *sc;
  tui_flight *f = open_with_screen("gust-practice", 3.0, &sc);
  ENSURE(f);
  static const char *const symbols[] = {"updraft",  "dU/dxy", "G ",       "grad",  "cross",
                                        "F_m",      "C_Lm",   "ML vario", "beta*", "ML gain",
                                        "air work", "drag",   "flow",     "score"};
  ENSURE(replay_text(f, "1 Space\n") == 0);
  tui_draw(f, sc, 100, 32); /* the tall panels: every symbol */
  for (size_t i = 0; i < sizeof symbols / sizeof symbols[0]; i++) {
    if (!tui_screen_contains(sc, symbols[i])) fprintf(stderr, "panel lacks %s\n", symbols[i]);
    ENSURE(tui_screen_contains(sc, symbols[i]));
  }
  for (int page = 1; page <= 2; page++) {
    f->help = page;
    tui_draw(f, sc, 80, 24);
    int x0, y0, bad = 0, y1;
    ENSURE(find_box(sc, "HELP", &x0, &y0) == 0);
    for (y1 = y0 + 1; y1 < 24 && sc->cell[y1][x0].ch != '+'; y1++) continue;
    char last[80] = "";
    /* the keys' page ends with the glider's modes (their own lines) where there is room */
    int end = page == 1 ? y0 + 17 : y1;
    for (int y = y0 + 1; y < end; y++) {
      char row[80];
      for (int x = 0; x < 76; x++) row[x] = sc->cell[y][x0 + 1 + x].ch;
      row[76] = '\0';
      int n = 76;
      while (n > 0 && row[n - 1] == ' ') n--;
      if (n == 76) bad = 1; /* text runs to the border: cut */
      /* the glossary's lines are sentences */
      if (n > 0 && page == 2 && row[n - 1] != '.') bad = 1;
      if (bad) fprintf(stderr, "help page %d row %d: '%s'\n", page, y - y0, row);
      if (n > 0) snprintf(last, sizeof last, "%.*s", n, row);
    }
    if (last[strlen(last) - 1] != '.') fprintf(stderr, "help page %d ends '%s'\n", page, last);
    ENSURE(!bad && last[strlen(last) - 1] == '.');
  }
  for (size_t i = 0; i < sizeof symbols / sizeof symbols[0]; i++) {
    char want[16];
    snprintf(want, sizeof want, "| %s", symbols[i]);
    if (!tui_screen_contains(sc, want)) fprintf(stderr, "glossary lacks %s\n", symbols[i]);
    ENSURE(tui_screen_contains(sc, want));
  }
  close_with_screen(f, sc);
}

static int find_box(const tui_screen *sc, const char *title, int *bx, int *by) {
  size_t n = strlen(title);
  for (int y = 0; y < sc->h; y++)
    for (int x = 0; x + 2 + (int)n <= sc->w; x++) {
      if (sc->cell[y][x].ch != '+' || sc->cell[y][x + 1].ch != ' ') continue;
      size_t k = 0;
      while (k < n && sc->cell[y][x + 2 + (int)k].ch == title[k]) k++;
      if (k == n) {
        *bx = x;
        *by = y;
        return 0;
      }
    }
  return -1;
}

/* The layout at 80x24 and 160x48: every panel is there, the columns reach the last panel
 * row (no empty space below them), the side columns widen on the wide screen, and the side
 * view's track is one solid line (it was dashed where samples lay apart). */
TEST(layout_80x24_and_160x48) {
  static const int sizes[2][2] = {{80, 24}, {160, 48}};
  for (int k = 0; k < 2; k++) {
    int w = sizes[k][0], h = sizes[k][1], bottom = h == 24 ? 22 : h - 3;
    tui_screen *sc;
    tui_flight *f = open_with_screen("gust-practice", 60.0, &sc);
    ENSURE(f);
    /* 160 columns early in the flight: 200 m over 120 columns, samples 2.5 m apart */
    ENSURE(replay_text(f, k == 0 ? "1 Down x3\n20 Down x6\n40 Up x6\n59 Space\n"
                                 : "1 Down x3\n5 Down x6\n9 Up x6\n12 Space\n") == 0);
    tui_draw(f, sc, w, h);
    static const char *const boxes[] = {"ATTITUDE", "MAP",       "MICROLIFT", "CONTROLS",
                                        "SCORE",    "SIDE VIEW", "COACH"};
    int bx[7], by[7], bad = 0;
    for (int i = 0; i < 7; i++) {
      int found = find_box(sc, boxes[i], &bx[i], &by[i]) == 0;
      if (found != (i < 6 || h >= 34))
        bad = 1,
        fprintf(stderr, "%dx%d: %s %s\n", w, h, boxes[i], found ? "unexpected" : "missing");
    }
    /* the right column's last box closes on the last panel row, as do the map's side view
     * and the flight numbers ("load" is their last line) */
    int last = h >= 34 ? 6 : 4;
    if (sc->cell[bottom][w - 1].ch != '+' || sc->cell[bottom][bx[last]].ch != '+') bad = 1;
    if (sc->cell[bottom][bx[5]].ch != '+') bad = 1;
    if (strncmp(&sc->cell[bottom][1].ch, "l", 1) != 0 || sc->cell[bottom][2].ch != 'o') bad = 1;
    if (h == 48 && !(bx[2] < w - 27 && bx[1] > 27)) bad = 1; /* wider side columns */
    /* the side view's track: a '*' in every column from its first to its last */
    int first = -1, lastc = -1, gap = 0;
    for (int x = bx[5] + 6; x < w - 1; x++) {
      int has = 0;
      for (int y = by[5] + 1; y < bottom; y++)
        has |= sc->cell[y][x].ch == '*' || sc->cell[y][x].ch == '>';
      if (has) {
        if (first < 0) first = x;
        if (lastc >= 0 && x > lastc + 1) gap = 1;
        lastc = x;
      }
    }
    /* and no '*' stands alone: each touches another (a steep stretch was dashed) */
    for (int x = bx[5] + 6; x < w - 1; x++)
      for (int y = by[5] + 1; y < bottom; y++) {
        if (sc->cell[y][x].ch != '*') continue;
        int nb = 0;
        for (int dy = -1; dy <= 1; dy++)
          for (int dx = -1; dx <= 1; dx++) {
            char c = sc->cell[y + dy][x + dx].ch;
            nb += (dx || dy) && (c == '*' || c == '>');
          }
        if (!nb) gap = 1;
      }
    if (first < 0 || gap || lastc - first < 10)
      bad = 1, fprintf(stderr, "side-view track %d..%d gap %d\n", first, lastc, gap);
    ENSURE_ON_SCREEN(sc, !bad);
    close_with_screen(f, sc);
  }
}

/* The start zoom shows the wind features nearest the aircraft: at 80x24 gust-practice's side
 * band (east, y = 120..180 m) must be on the map, a column of shading from top to bottom
 * east of the aircraft, with the first band (north, x = 150..250 m) across it. */
TEST(start_map_shows_the_nearest_features) {
  tui_screen *sc;
  tui_flight *f = open_with_screen("gust-practice", 1.0, &sc);
  ENSURE(f);
  tui_draw(f, sc, 80, 24);
  int mx, my;
  ENSURE(find_box(sc, "MAP", &mx, &my) == 0);
  int ax = -1, ay = -1, inner_h = 0;
  for (int y = my + 1; sc->cell[y][mx].ch == '|'; y++, inner_h++)
    for (int x = mx + 1; x < mx + 25; x++)
      if (sc->cell[y][x].ch == '^') ax = x, ay = y;
  ENSURE(ax > 0 && inner_h > 8);
  int column = 0, row = 0;
  for (int x = ax + 1; x < mx + 25; x++) {
    int n = 0;
    for (int y = my + 1; y <= my + inner_h; y++) n += sc->cell[y][x].ch != ' ';
    if (n == inner_h) column = 1;
  }
  for (int y = my + 1; y < ay; y++) {
    int n = 0;
    for (int x = mx + 1; x < mx + 25; x++) n += sc->cell[y][x].ch != ' ';
    if (n == 24) row = 1;
  }
  ENSURE_ON_SCREEN(sc, column && row);
  /* and a scenario with its feature close ahead keeps the default 20 m a row */
  close_flight(f);
  f = open_flight("sharp-gust", 1.0);
  ENSURE(f);
  ENSURE(tui_map_start_zoom(f, 24, 13) == 1);
  close_with_screen(f, sc);
}

/* The attitude indicator: nose up puts the horizon below the middle, a right bank raises its
 * right end (the view from the cockpit). Reversed, a pilot would fly the wrong way. */
TEST(attitude_indicator_horizon) {
  tui_screen *sc;
  tui_flight *f = open_with_screen("calm-glide", 1.0, &sc);
  ENSURE(f);
  /* set an attitude directly: bank 20 deg right, pitch 0 */
  double r0[3] = {0, 0, -1000}, om[3] = {0, 0, 0};
  ml_state_set(f->ss.model, &f->ss.s, r0, 12, 0.05, 0, 20 / R2D, 0, 0, om);
  ml_derive(f->ss.model, &f->ss.s, &f->ss.d);
  tui_draw(f, sc, 80, 24);
  /* in the attitude box (columns 1..25, rows 2..8): first ground row at the left and right */
  int left = -1, right = -1;
  for (int y = 2; y <= 8; y++) {
    if (left < 0 && sc->cell[y][2].ch == '.') left = y;
    if (right < 0 && sc->cell[y][24].ch == '.') right = y;
  }
  ENSURE(left > 0 && right > 0 && right < left);
  close_with_screen(f, sc);
}

/* ------------------------------------------------------------------ determinism */

static void replay_outputs(const char *script, uint64_t *hash, char *screen, size_t n) {
  tui_screen *sc;
  tui_flight *f = open_with_screen("gust-practice", 40.0, &sc);
  if (!f) return;
  replay_text(f, script);
  *hash = ml_state_hash(&f->ss.s);
  tui_draw(f, sc, 80, 24);
  FILE *m = fmemopen(screen, n, "w");
  if (m) {
    tui_screen_dump(sc, m);
    fclose(m);
  }
  close_with_screen(f, sc);
}

/* The same scenario and key script give the same flight to the bit and the same screen. */
TEST(replay_is_deterministic) {
  const char *script =
      "0.5 Down x4\n3 Right x3\n6 c\n9 z x2\n12 t\n15 Up x2\n20 + x2\n25 Left x5\n";
  static char s1[8192], s2[8192];
  uint64_t h1 = 0, h2 = 1;
  replay_outputs(script, &h1, s1, sizeof s1);
  replay_outputs(script, &h2, s2, sizeof s2);
  ENSURE(h1 == h2);
  ENSURE(strcmp(s1, s2) == 0 && strlen(s1) > 500);
}

/* The README's keymap table lists every key of the keymap (as `KEY` in a table row of the
 * "Flying in the terminal" section): a key added or renamed without the README fails here. */
TEST(readme_lists_every_key) {
  static char *text; /* the whole README, kept to the end (no leak if a check fails) */
  ml_error err;
  free(text);
  ENSURE((text = ml_read_file("README.md", &err)));
  char *sec = strstr(text, "## Flying in the terminal");
  ENSURE(sec);
  char *end = strstr(sec + 3, "\n## ");
  if (end) *end = '\0';
  for (const tui_keybinding *b = tui_keymap(); b->key; b++) {
    char want[32];
    snprintf(want, sizeof want, "`%s`", b->key);
    int found = 0;
    for (char *line = sec; line && *line;
         line = strchr(line, '\n'), line = line ? line + 1 : NULL) {
      char *eol = strchr(line, '\n');
      size_t len = eol ? (size_t)(eol - line) : strlen(line);
      if (len > 0 && line[0] == '|') {
        char row[256];
        snprintf(row, sizeof row, "%.*s", (int)(len < 255 ? len : 255), line);
        char *second = strchr(row + 1, '|'); /* the key column only */
        if (second) *second = '\0';
        if (strstr(row, want)) found = 1;
      }
    }
    if (!found) fprintf(stderr, "README keymap table lacks %s\n", want);
    ENSURE(found);
  }
}

/* With a tone attached, a mutes and unmutes, A steps through the sources te, netto, ml and
 * back, each saying so; neither changes the flight (the same state bits as without them). */
TEST(audio_keys_mute_and_pick_source) {
  tui_flight *f = open_flight("gust-practice", 2.0), *r = open_flight("gust-practice", 2.0);
  ENSURE(f && r);
  f->audio = 1;
  ENSURE(replay_text(f, "0.5 a\n0.6 A\n0.7 A\n") == 0);
  ENSURE(f->audio_muted && f->audio_source == MLA_SRC_MICROLIFT);
  ENSURE(strstr(f->message, "audio off: microlift vario"));
  ENSURE(replay_text(r, "") == 0);
  ENSURE(ml_state_hash(&f->ss.s) == ml_state_hash(&r->ss.s));
  tui_flight_act(f, TUI_ACT_AUDIO);
  tui_flight_act(f, TUI_ACT_AUDIO_SOURCE);
  ENSURE(!f->audio_muted && f->audio_source == MLA_SRC_TE && strstr(f->message, "audio on"));
  close_flight(f);
  close_flight(r);
}

/* The README's first section after Quick start is for a pilot: "Your first flight" names the
 * stick, pedal, centre, trim and assist keys as the keymap has them (a key renamed in the
 * table would leave the newcomer pressing a dead key), the yaw string, the view key, and the
 * first lesson of the course by its real name; the engineering sections come after it. */
TEST(readme_first_flight_is_for_a_pilot) {
  static char *text; /* the whole README, kept to the end (no leak if a check fails) */
  ml_error err;
  free(text);
  ENSURE((text = ml_read_file("README.md", &err)));
  char *quick = strstr(text, "\n## Quick start"), *first = strstr(text, "\n## Your first flight");
  ENSURE(quick && first);
  char *between = strstr(quick + 3, "\n## ");
  ENSURE(between == first); /* right after Quick start */
  char *end = strstr(first + 3, "\n## ");
  ENSURE(end);
  *end = '\0';
  static const tui_action need[] = {TUI_ACT_ROLL_LEFT, TUI_ACT_ROLL_RIGHT, TUI_ACT_PULL,
                                    TUI_ACT_PUSH,      TUI_ACT_YAW_LEFT,   TUI_ACT_YAW_RIGHT,
                                    TUI_ACT_CENTRE,    TUI_ACT_TRIM,       TUI_ACT_ASSIST,
                                    TUI_ACT_VIEW,      TUI_ACT_HELP,       TUI_ACT_QUIT};
  for (size_t i = 0; i < sizeof need / sizeof need[0]; i++) {
    const tui_keybinding *b = tui_keymap();
    while (b->key && b->action != need[i]) b++;
    ENSURE(b->key);
    char want[32];
    snprintf(want, sizeof want, "`%s`", b->key);
    if (!strstr(first, want)) fprintf(stderr, "Your first flight lacks %s\n", want);
    ENSURE(strstr(first, want));
  }
  const char *names[32];
  ENSURE(ml_lesson_builtin(names, 32) >= 2);
  ENSURE(strstr(first, names[0]) && strstr(first, names[1]));
  ENSURE(strstr(first, "yaw string") && strstr(first, "--assist rudder"));
}

/* The yaw string at the top of ATTITUDE: its head 'o' on the centre line, its tail on the
 * row below blown one cell aside per 3 deg of sideslip, away from the side the air comes
 * from: beta +9 deg (air from the right) puts the tail 3 cells left ("__/" under the head),
 * beta -6 deg 2 cells right, none straight down ('|'). A sign slip here would tell the pilot
 * to press the wrong pedal. */
TEST(yaw_string_streams_with_the_air) {
  tui_screen *sc;
  tui_flight *f = open_with_screen("calm-glide", 1.0, &sc);
  ENSURE(f);
  static const struct {
    double beta_deg;
    int tail_cells; /* < 0: left */
  } k[] = {{9.0, -3}, {-6.0, 2}, {0.0, 0}};
  for (int i = 0; i < 3; i++) {
    f->ss.d.beta = k[i].beta_deg / R2D;
    tui_draw(f, sc, 80, 24);
    int bx, by;
    ENSURE(find_box(sc, "ATTITUDE", &bx, &by) == 0);
    int hx = -1;
    for (int x = bx + 1; x < bx + 26; x++)
      if (sc->cell[by + 1][x].ch == 'o') hx = x;
    ENSURE(hx > 0);
    int n = k[i].tail_cells, dir = n < 0 ? -1 : 1;
    if (n == 0) {
      ENSURE(sc->cell[by + 2][hx].ch == '|');
      continue;
    }
    ENSURE(sc->cell[by + 2][hx + dir].ch == (dir < 0 ? '/' : '\\'));
    for (int c = 2; c <= abs(n); c++) ENSURE(sc->cell[by + 2][hx + dir * c].ch == '_');
    ENSURE(sc->cell[by + 2][hx + dir * (abs(n) + 1)].ch != '_');
  }
  close_with_screen(f, sc);
}

/* The pedal the instruments name, from the screen as a pilot reads it: 'z' or 'x' after
 * "step " at the top of ATTITUDE (the yaw string), and the lit key of the slip ball's tube
 * ("slip z(...)x"); 0 where none is named, '?' where the two disagree. */
static char named_pedal(const tui_screen *sc) {
  int bx, by;
  if (find_box(sc, "ATTITUDE", &bx, &by) != 0) return '?';
  char string = 0, ball = 0;
  for (int x = bx + 1; x + 5 < sc->w; x++)
    if (memcmp((const char[]){sc->cell[by + 1][x].ch, sc->cell[by + 1][x + 1].ch,
                              sc->cell[by + 1][x + 2].ch, sc->cell[by + 1][x + 3].ch},
               "step", 4) == 0)
      string = (char)sc->cell[by + 1][x + 5].ch;
  for (int y = 0; y < sc->h; y++)
    for (int x = 0; x + 5 < sc->w; x++)
      if (sc->cell[y][x].ch == 's' && sc->cell[y][x + 1].ch == 'l' && sc->cell[y][x + 5].ch == 'z')
        for (int i = x + 5; i < x + 19 && i < sc->w; i++)
          if ((sc->cell[y][i].ch == 'z' || sc->cell[y][i].ch == 'x') &&
              (sc->cell[y][i].attr & TUI_BOLD))
            ball = (char)sc->cell[y][i].ch;
  return string == ball ? string : '?';
}

/* A first-timer read the yaw string and the slip readout with opposite senses and pressed
 * the wrong pedal. Both instruments now name the pedal: with the slip set to +-6 deg on the
 * screen, the string and the ball name the same key, x for air from the right (beta > 0);
 * and in flight (calm-glide, three presses of Left: adverse yaw blows the string out) the
 * key they name, pressed three times, leaves less slip 1.5 s later than the same flight
 * with the feet still, and the other key more. A failure means an instrument sends the
 * pilot to the wrong pedal. */
TEST(instruments_name_the_pedal_that_centres_the_string) {
  tui_screen *sc;
  tui_flight *f = open_with_screen("calm-glide", 1.0, &sc);
  ENSURE(f);
  static const struct {
    double beta_deg;
    char key;
  } k[] = {{6.0, 'x'}, {-6.0, 'z'}, {0.0, 0}};
  for (int i = 0; i < 3; i++) {
    f->ss.d.beta = k[i].beta_deg / R2D;
    tui_draw(f, sc, 80, 24);
    ENSURE_ON_SCREEN(sc, named_pedal(sc) == k[i].key);
  }
  close_with_screen(f, sc);
  double beta[3]; /* the feet: still, the named pedal, the other */
  char named = 0;
  for (int run = 0; run < 3; run++) {
    f = open_with_screen("calm-glide", 6.0, &sc);
    ENSURE(f);
    tui_flight_begin(f);
    for (int n = 0; n < 3; n++) tui_flight_key(f, "Left");
    while (f->ss.s.t < 2.0) tui_flight_step(f);
    tui_draw(f, sc, 80, 24);
    if (run == 0) named = named_pedal(sc);
    ENSURE_ON_SCREEN(sc, named == 'z' || named == 'x');
    const char *key = run == 1 ? (named == 'z' ? "z" : "x") : (named == 'z' ? "x" : "z");
    for (int n = 0; run > 0 && n < 3; n++) tui_flight_key(f, key);
    while (f->ss.s.t < 3.5) tui_flight_step(f);
    beta[run] = fabs(f->ss.d.beta * R2D);
    close_with_screen(f, sc);
  }
  fprintf(stderr, "named %c: |beta| at 3.5 s: feet still %.2f, named pedal %.2f, other %.2f\n",
          named, beta[0], beta[1], beta[2]);
  ENSURE(beta[1] < beta[0] && beta[0] < beta[2]);
}
