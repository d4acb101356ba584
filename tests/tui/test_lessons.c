/* test_lessons.c: the built-in lessons flown by a scripted pilot and hands-off, through the
 * flight's one input path (key presses on simulated time, as a replay). The pilot reads
 * only what the screen shows (attitude, heading, speed, the stick, the time) and presses
 * keys ten times a second; tests/tui/lessons.py flies the same rules in a real terminal.
 * A lesson that a good technique fails or that hands-off passes (where hands-off is not
 * the point) has a threshold that does not tell technique apart. */
#include <math.h>
#include <regex.h>
#include <stdlib.h>
#include <string.h>

#include "tui_test.h"

/* ENSURE(ok), with the screen dumped to stderr first when it fails (ok is read twice: no
 * side effects). */
#define ENSURE_ON_SCREEN(sc, ok)                                                                   \
  do {                                                                                             \
    if (!(ok)) tui_screen_dump((sc), stderr);                                                      \
    ENSURE(ok);                                                                                    \
  } while (0)

static void press(tui_flight *f, const char *key, int n) {
  for (int i = 0; i < n; i++) tui_flight_key(f, key);
}

/* Move a stick axis towards a wanted position (deg, pilot's sense) by key presses of step
 * deg: what a pilot does looking at the CONTROLS bars. */
static void stick_to(tui_flight *f, double now, double want, double step, const char *more,
                     const char *less) {
  int n = (int)lround((want - now) / step);
  if (n > 0) press(f, more, n);
  if (n < 0) press(f, less, -n);
}

/* wings: bank to phi_want (deg) with aileron proportional to the bank error and roll rate */
static void fly_bank(tui_flight *f, double phi_want) {
  double phi = f->ss.d.phi * R2D, p = f->ss.s.x.omega[0] * R2D;
  double want = fmax(-20, fmin(20, 0.8 * (phi_want - phi) - 0.4 * p));
  stick_to(f, f->stick.right, want, 2.0, "Right", "Left");
}

/* feet: the slip ball in the middle (this glider's adverse yaw needs rudder with aileron) */
static void fly_ball(tui_flight *f) {
  double want = fmax(-25, fmin(25, 0.8 * f->stick.right + 1.5 * f->ss.d.beta * R2D));
  stick_to(f, f->stick.pedal, want, 2.5, "x", "z");
}

/* heading by bank, up to 15 deg, rolling out early: the roll is slow (4 deg/s) against the
 * turn rate (the heading tape and the turn needle) */
static void fly_heading(tui_flight *f, double psi_want, int ball, double k) {
  double e = fmod(psi_want - f->ss.d.psi * R2D + 540.0, 360.0) - 180.0;
  double sF = sin(f->ss.d.phi), cF = cos(f->ss.d.phi), cT = cos(f->ss.d.theta);
  double turn = (f->ss.s.x.omega[1] * sF + f->ss.s.x.omega[2] * cF) / cT * R2D;
  fly_bank(f, fmax(-15, fmin(15, k * e - 1.2 * turn)));
  if (ball) fly_ball(f);
}

/* speed by elevator: pull with the speed error and its rate (the speed readout's change
 * since the last look, 0.1 s ago), which damps the phugoid */
static double g_last_v, g_int;
static void fly_speed(tui_flight *f, double v_want) {
  double vdot = f->ss.s.t > 0.05 ? (f->ss.d.V - g_last_v) / 0.1 : 0.0;
  g_last_v = f->ss.d.V;
  g_int = fmax(-8, fmin(12, g_int + 0.05 * (f->ss.d.V - v_want))); /* and the trim it finds */
  double want = fmax(-8, fmin(12, g_int + 1.2 * (f->ss.d.V - v_want) + 3.0 * vdot));
  stick_to(f, f->stick.pull, want, 0.5, "Down", "Up");
}

/* the ghost's law, as the CONTROLS bars would show a pilot following it */
static void fly_law(tui_flight *f) {
  ml_controls c = ml_control_table_at(&f->ss.ghost.law, f->ss.s.t + 0.05);
  stick_to(f, f->stick.pull, f->stick.de_trim - c.de, 0.5, "Down", "Up");
  stick_to(f, f->stick.right, -c.da, 2.0, "Right", "Left");
  stick_to(f, f->stick.pedal, -c.dr, 2.5, "x", "z");
}

/* the pilot's feet: 0 for the aileron-only pilot of lesson 1's derivation */
static int g_feet = 1;

/* Lesson 1's turns: 15 deg left, then through level to 15 deg right, then level, at 12 m/s
 * (the speed by elevator); the bank by aileron against the bank error and the roll rate,
 * firmer than fly_bank (a slow glider steepens its bank on its own: opposite aileron holds
 * it); the string centred by the feet, pedal with the slip and its sum over time (what the
 * rudder assist does, pressed as keys; g_feet 0: the feet stay still) */
static double g_pedal_int;
static void fly_turns(tui_flight *f) {
  double t = f->ss.s.t, want = t < 20 ? -15.0 : t < 40 ? 15.0 : 0.0;
  double phi = f->ss.d.phi * R2D, p = f->ss.s.x.omega[0] * R2D;
  stick_to(f, f->stick.right, fmax(-20, fmin(20, 2.0 * (want - phi) - 1.2 * p)), 2.0, "Right",
           "Left");
  fly_speed(f, 12.0);
  if (!g_feet) return;
  double beta = f->ss.d.beta * R2D, r = f->ss.s.x.omega[2] * R2D;
  g_pedal_int = fmax(-25, fmin(25, g_pedal_int + 4.0 * beta * 0.1));
  stick_to(f, f->stick.pedal, fmax(-25, fmin(25, 2.0 * beta + g_pedal_int - 0.3 * r)), 2.5, "x",
           "z");
}

/* One lesson's technique, ten times a second. */
static void pilot(tui_flight *f, int lesson) {
  switch (lesson) {
  case 1: /* bank left, reverse to the right, string centred */
    fly_turns(f);
    break;
  case 2: /* turn left onto north, cross the band */
  case 3: /* turn onto north before the band: square on */
    fly_heading(f, 0.0, 1, 0.3);
    fly_speed(f, 11.0);
    break;
  case 4: /* a steady slip to the right: left pedal held, wings level by aileron */
    if (f->stick.pedal > -5.0) press(f, "z", 1);
    fly_heading(f, 0.0, 0, 0.5); /* the nose held north: the slip carries it east */
    break;
  case 5: /* slow to 10 m/s before the edge and hold it, wings level */
    fly_speed(f, 10.0);
    fly_bank(f, 0.0);
    break;
  default: /* follow the ghost */
    fly_law(f);
    break;
  }
}

/* Fly a lesson to its end: the pilot (lesson > 0) or hands-off (0). Returns the ended
 * flight (close_flight it), or NULL after a message. */
static tui_flight *fly_flight(const char *name, int lesson) {
  tui_flight *f = open_flight(name, 0);
  if (!f) return NULL;
  tui_flight_begin(f);
  tui_flight_key(f, "Enter"); /* the task read: fly */
  g_last_v = f->ss.d.V;
  g_int = 0;
  g_pedal_int = 0;
  while (!f->ss.ended) {
    if (lesson > 0 && f->ss.s.steps % 20 == 0) pilot(f, lesson);
    /* ML_LESSON_SCREEN=N:T:FILE: the 80x24 screen of lesson N's pilot at T s (the README's) */
    const char *shot = getenv("ML_LESSON_SCREEN");
    int sn = 0;
    double st = 0;
    char sp[256];
    if (shot && sscanf(shot, "%d:%lf:%255s", &sn, &st, sp) == 3 && sn == lesson &&
        f->ss.s.steps == lround(st / f->ss.model->step_s)) {
      tui_screen *sc = calloc(1, sizeof *sc);
      FILE *out = fopen(sp, "w");
      if (sc && out) {
        tui_draw(f, sc, 80, 24);
        tui_screen_dump(sc, out);
      }
      if (out) fclose(out);
      free(sc);
    }
    if (getenv("ML_PILOT_LOG") && f->ss.s.steps % 100 == 0)
      fprintf(stderr,
              "t %5.1f psi %6.1f phi %6.1f p %6.1f right %5.1f da %5.1f pedal %5.1f beta %5.1f V "
              "%5.1f\n",
              f->ss.s.t, f->ss.d.psi * R2D, f->ss.d.phi * R2D, f->ss.s.x.omega[0] * R2D,
              f->stick.right, f->ss.s.ctl.da, f->stick.pedal, f->ss.d.beta * R2D, f->ss.d.V);
    tui_flight_step(f);
  }
  tui_flight_finish(f);
  return f;
}

/* Fly a lesson: the pilot (lesson > 0) or hands-off (0). Returns the lesson's value. */
static double fly(const char *name, int lesson, int *passed) {
  tui_flight *f = fly_flight(name, lesson);
  if (!f) return NAN;
  fprintf(stderr,
          "  end: x %.0f y %.0f h %.0f psi %.0f phi %.0f V %.1f t %.1f, %.2f s outside the data\n",
          f->ss.s.x.r[0], f->ss.s.x.r[1], f->ss.d.h, f->ss.d.psi * R2D, f->ss.d.phi * R2D,
          f->ss.d.V, f->ss.s.t, f->ss.st.outside_s);
  double v = f->ss.lr.value;
  *passed = ml_session_verdict(&f->ss);
  fprintf(stderr, "%-22s %-9s %-20s %+9.4f %s (pass %s %g): %s\n", name,
          lesson ? "pilot" : "hands-off", ml_lesson_measure_words(f->ss.lesson.measure), v,
          ml_lesson_measure_unit(f->ss.lesson.measure),
          f->ss.lesson.at_least ? ">=" : "<=", f->ss.lesson.threshold,
          *passed == 1 ? "passed" : "not passed");
  close_flight(f);
  return v;
}

/* The thresholds' derivation: each lesson's value for the scripted pilot and hands-off, and
 * the mark two fifths of the way from hands-off to the pilot (nearer hands-off: a pilot in a
 * real terminal reacts later than this one), the threshold its file gives (rounded to two
 * figures):
 *   ML_LESSON_DERIVE=1 build/tests/tui/test_lessons lesson_thresholds_between_pilot_and_hands_off
 * The threshold must lie within three tenths of the gap of that mark, so at least a tenth of
 * the gap from hands-off and half of it from the pilot. */
TEST(lesson_thresholds_between_pilot_and_hands_off) {
  const char *names[32];
  int n = ml_lesson_builtin(names, 32), ok = 1;
  for (int i = 0; i < n; i++) {
    int p1, p0;
    double good = fly(names[i], i + 1, &p1), poor = fly(names[i], 0, &p0);
    ml_lesson l0;
    ml_error e0;
    if (ml_lesson_load(&l0, names[i], &e0) == ML_OK && l0.measure == ML_LM_REVERSAL) {
      g_feet = 0; /* hands-off flies no reversal: the mark lies above the aileron alone */
      poor = fly(names[i], i + 1, &p0);
      g_feet = 1;
    }
    ml_lesson l;
    ml_error err;
    ENSURE(ml_lesson_load(&l, names[i], &err) == ML_OK);
    double mid = poor + 0.4 * (good - poor), gap = fabs(good - poor);
    if (getenv("ML_LESSON_DERIVE"))
      printf("%-22s pilot %+.4g  hands-off %+.4g  mark %.2g  (file: %g)\n", names[i], good, poor,
             mid, l.threshold);
    if (!(fabs(l.threshold - mid) < 0.3 * gap)) ok = 0;
  }
  ENSURE(ok);
}

/* A lesson's start: the task holds the time until a key (which does nothing else), the
 * help's arrows reach the lesson's page and wrap, and the result screen gives the verdict
 * with the value and the mark. Without this a lesson would start before its task is read,
 * or the key that closes it would also move the stick. */
TEST(lesson_task_holds_the_start) {
  tui_flight *f = open_flight("lesson-2-crossing", 0);
  tui_screen *sc = calloc(1, sizeof *sc);
  ENSURE(f && sc);
  ENSURE(f->lesson_intro && !tui_flight_running(f));
  tui_draw(f, sc, 80, 24);
  ENSURE(tui_screen_contains(sc, "LESSON 2: Cross the lines") &&
         tui_screen_contains(sc, "Pass: peak microlift vario at least"));
  /* the task says to the end what is judged: its window runs to the end of the flight, so a
   * pilot who crossed the band can still void it by stalling or spiralling away after it */
  ENSURE(tui_screen_contains(sc, "fly level to the end") &&
         tui_screen_contains(sc, "still voids it."));
  double pull = f->stick.pull;
  ENSURE(tui_flight_key(f, "Down") & TUI_HANDLED);
  ENSURE(!f->lesson_intro && tui_flight_running(f) && f->stick.pull == pull);
  tui_flight_key(f, "h");
  ENSURE(f->help == 1);
  tui_flight_key(f, "Right");
  tui_flight_key(f, "Right");
  ENSURE(f->help == 3);
  tui_draw(f, sc, 80, 24);
  ENSURE(tui_screen_contains(sc, "HELP 3/3: LESSON 2"));
  tui_flight_key(f, "Right");
  ENSURE(f->help == 1);
  tui_flight_key(f, "Left");
  ENSURE(f->help == 3);
  tui_flight_key(f, "Esc");
  while (!f->ss.ended) tui_flight_step(f);
  tui_draw(f, sc, 80, 24);
  ENSURE(tui_screen_contains(sc, "LESSON NOT PASSED: peak microlift vario +0 m/s (pass >= "));
  ENSURE(!tui_screen_contains(sc, "VOID")); /* hands-off stays inside the data: not void */
  ENSURE(tui_screen_contains(sc, "Turn earlier"));
  free(sc);
  close_flight(f);
}

/* ------------------------------------------------------------------ whole sentences */

/* s with every run of blanks made one space, into out (n bytes). */
static void one_space(const char *s, char *out, size_t n) {
  size_t k = 0;
  for (; *s && k + 1 < n; s++)
    if (*s != ' ' || (k > 0 && out[k - 1] != ' ')) out[k++] = *s;
  while (k > 0 && out[k - 1] == ' ') k--;
  out[k] = '\0';
}

/* What a reader reads in the box whose frame's top starts "+ TITLE": its rows inside the
 * frame joined with spaces, blanks made one (a word-wrapped sentence reads on across rows).
 * 0, or -1 if there is no such box or its frame does not close on the screen. */
static int box_text(const tui_screen *sc, const char *title, char *out, size_t n) {
  size_t tl = strlen(title);
  for (int by = 0; by < sc->h; by++)
    for (int bx = 0; bx + 2 + (int)tl <= sc->w; bx++) {
      int k = 0;
      if (sc->cell[by][bx].ch != '+' || sc->cell[by][bx + 1].ch != ' ') continue;
      while (k < (int)tl && sc->cell[by][bx + 2 + k].ch == title[k]) k++;
      if (k < (int)tl) continue;
      int ex = bx + 2 + k; /* the top right corner */
      while (ex < sc->w && sc->cell[by][ex].ch != '+') ex++;
      char *raw = malloc(TUI_MAX_W * TUI_MAX_H);
      if (!raw || ex == sc->w) {
        free(raw);
        return -1;
      }
      size_t m = 0;
      int y = by + 1;
      for (; y < sc->h && sc->cell[y][bx].ch == '|'; y++) {
        for (int x = bx + 1; x < ex; x++) raw[m++] = sc->cell[y][x].ch;
        raw[m++] = ' ';
      }
      raw[m] = '\0';
      int closed = y < sc->h && sc->cell[y][bx].ch == '+' && sc->cell[y][ex].ch == '+';
      one_space(raw, out, n);
      free(raw);
      return closed ? 0 : -1;
    }
  return -1;
}

/* The sentence whole in text (blanks made one in both); says which is missing. */
static int has_whole(const char *text, const char *sentence, const char *where) {
  char want[1024];
  one_space(sentence, want, sizeof want);
  if (strstr(text, want)) return 1;
  fprintf(stderr, "%s: missing whole: \"%s\"\n", where, want);
  return 0;
}

/* A sentence matching the extended regular expression pattern in text. */
static int has_match(const char *text, const char *pattern, const char *where) {
  regex_t re;
  if (regcomp(&re, pattern, REG_EXTENDED | REG_NOSUB) != 0) return 0;
  int ok = regexec(&re, text, 0, NULL, 0) == 0;
  regfree(&re);
  if (!ok) fprintf(stderr, "%s: nothing matches /%s/\n", where, pattern);
  return ok;
}

/* The lesson's page (the start box and help page 3): the task, each hint, the mark, the
 * window and the start, each whole. */
static int lesson_page_whole(const ml_lesson *l, const char *text, const char *where) {
  int ok = has_whole(text, l->task, where);
  for (int i = 0; i < l->n_hints; i++) {
    char b[256];
    snprintf(b, sizeof b, "- %s", l->hint[i]);
    ok &= has_whole(text, b, where);
  }
  char pass[160];
  snprintf(pass, sizeof pass, "Pass: %s %s %g", ml_lesson_measure_words(l->measure),
           l->at_least ? "at least" : "at most", l->threshold);
  ok &= has_whole(text, pass, where);
  ok &= has_match(text,
                  "Measured from [0-9.]+ s to [^;]+; more than [0-9.]+ s of it well outside "
                  "the aerodynamic data \\(alpha past [0-9]+ deg: a stall; or a slip past "
                  "[0-9]+ deg\\) voids the flight\\.",
                  where);
  ok &= has_match(text,
                  "Start: trimmed at [0-9.]+ m/s, [0-9.]+ times the stall speed \\([0-9.]+ "
                  "m/s\\); minimum sink [0-9.]+ m/s at [0-9.]+ m/s\\.",
                  where);
  return ok;
}

/* The result box of an ended lesson flight: the verdict with the value and the mark, where
 * the mark comes from, what next, the score and its reference glide, each whole. */
static int result_whole(const tui_flight *f, const char *text, const char *where) {
  const ml_lesson *l = &f->ss.lesson;
  int pass = ml_session_verdict(&f->ss) == 1, ok = 1;
  char b[320];
  snprintf(b, sizeof b, "LESSON %s: %s", pass ? "PASSED" : "NOT PASSED",
           ml_lesson_measure_words(l->measure));
  ok &= has_whole(text, b, where);
  snprintf(b, sizeof b, "(pass %s %g)", l->at_least ? ">=" : "<=", l->threshold);
  ok &= has_whole(text, b, where);
  ok &= has_whole(text, l->reference, where);
  if (!pass)
    ok &= has_whole(text, f->ss.st.left_data ? "You left the aerodynamic data" : l->next, where);
  else
    ok &= has_match(text, "(Next: o, then lesson-[^ ]+\\.|The last lesson: free practice)", where);
  ok &= has_match(text, "SCORE [-+][0-9.]+ m: h_t gained against the best still-air glide", where);
  ok &= has_match(text,
                  "\\(best glide: minimum sink [0-9.]+ m/s at [0-9.]+ m/s, [0-9.]+ m in "
                  "[0-9]+ s\\)",
                  where);
  ok &= has_whole(text, "r fly again o other scenario q quit", where);
  return ok;
}

/* Every lesson's start box, help page and coach panel, and its result box after a pass (the
 * scripted pilot) and after a fail (hands-off), drawn at 80x24 and at 120x40: each sentence
 * whole on the screen. A box of fixed size cut its lines ("(pass >= 0.064", "not
 * trustwort") and a panel's frame cut its title ("LESSON 6: Follow the gh"); a reader missed
 * the end of what the mark was and why the flight did not count. */
TEST(lesson_boxes_hold_every_sentence_whole) {
  static const int sizes[2][2] = {{80, 24}, {120, 40}};
  const char *names[32];
  int n = ml_lesson_builtin(names, 32), ok = 1;
  tui_screen *sc = calloc(1, sizeof *sc);
  char *text = malloc(TUI_MAX_W * TUI_MAX_H);
  ENSURE(sc && text && n >= 6);
  for (int i = 0; i < n; i++) {
    tui_flight *f = open_flight(names[i], 0);
    ENSURE(f);
    const ml_lesson *l = &f->ss.lesson;
    char title[128], where[160];
    snprintf(title, sizeof title, "LESSON %d: %s", l->order, l->title);
    for (int k = 0; k < 2; k++) { /* the start box, then help page 3 over the flight */
      snprintf(where, sizeof where, "%s start %dx%d", names[i], sizes[k][0], sizes[k][1]);
      tui_draw(f, sc, sizes[k][0], sizes[k][1]);
      ENSURE_ON_SCREEN(sc, box_text(sc, title, text, TUI_MAX_W * TUI_MAX_H) == 0);
      ok &= lesson_page_whole(l, text, where);
    }
    tui_flight_key(f, "Enter");
    const char *to_page3[] = {"h", "Right", "Right"};
    for (int k = 0; k < 3; k++) tui_flight_key(f, to_page3[k]);
    char help_title[160];
    snprintf(help_title, sizeof help_title, "HELP 3/3: %s", title);
    for (int k = 0; k < 2; k++) {
      snprintf(where, sizeof where, "%s help %dx%d", names[i], sizes[k][0], sizes[k][1]);
      tui_draw(f, sc, sizes[k][0], sizes[k][1]);
      ENSURE_ON_SCREEN(sc, box_text(sc, help_title, text, TUI_MAX_W * TUI_MAX_H) == 0);
      ok &= lesson_page_whole(l, text, where);
    }
    tui_flight_key(f, "Esc");
    /* the coach (tall screens): the title whole, inside the panel if not in its frame, and
     * the measure with its mark */
    tui_flight_step(f);
    tui_draw(f, sc, 120, 40);
    char frame[32], mark[64];
    snprintf(frame, sizeof frame, "LESSON %d", l->order);
    snprintf(mark, sizeof mark, "(pass %s %g)", l->at_least ? ">=" : "<=", l->threshold);
    snprintf(where, sizeof where, "%s coach 120x40", names[i]);
    ENSURE_ON_SCREEN(sc, box_text(sc, frame, text, TUI_MAX_W * TUI_MAX_H) == 0);
    int in_frame = box_text(sc, title, text, TUI_MAX_W * TUI_MAX_H) == 0;
    ok &= (in_frame || has_whole(text, l->title, where)) && has_whole(text, mark, where);
    close_flight(f);
    for (int mode = 0; mode < 2; mode++) { /* the pass box (the pilot), the fail box */
      f = fly_flight(names[i], mode == 0 ? i + 1 : 0);
      ENSURE(f);
      ENSURE(ml_session_verdict(&f->ss) == (mode == 0 ? 1 : 0) ||
             (mode == 1 && ml_session_verdict(&f->ss) == -1));
      for (int k = 0; k < 2; k++) {
        snprintf(where, sizeof where, "%s %s %dx%d", names[i], mode ? "fail" : "pass", sizes[k][0],
                 sizes[k][1]);
        tui_draw(f, sc, sizes[k][0], sizes[k][1]);
        ENSURE_ON_SCREEN(sc, box_text(sc, "FLIGHT OVER: ", text, TUI_MAX_W * TUI_MAX_H) == 0);
        int whole = result_whole(f, text, where);
        if (!whole) tui_screen_dump(sc, stderr);
        ok &= whole;
      }
      close_flight(f);
    }
  }
  free(text);
  free(sc);
  ENSURE(ok);
}

/* Every built-in lesson parses, in course order 1, 2, ..., with a task, a reference and a
 * criterion, and there are at least six. */
TEST(lessons_are_built_in_in_order) {
  const char *names[32];
  int n = ml_lesson_builtin(names, 32);
  ENSURE(n >= 6);
  for (int i = 0; i < n; i++) {
    ml_lesson l;
    ml_error err;
    ENSURE(ml_lesson_load(&l, names[i], &err) == ML_OK);
    ENSURE(l.present && l.order == i + 1 && l.title[0] && l.task[0] && l.reference[0]);
    ENSURE(strstr(l.reference, "PLACEHOLDER") == NULL);
  }
}

/* The scripted pilot passes every lesson. */
TEST(scripted_pilot_passes_every_lesson) {
  const char *names[32];
  int n = ml_lesson_builtin(names, 32), all = 1;
  for (int i = 0; i < n; i++) {
    int passed = 0;
    fly(names[i], i + 1, &passed);
    all &= passed == 1;
  }
  ENSURE(all);
}

/* Hands-off fails every lesson (none of them is about leaving the stick alone). */
TEST(hands_off_fails_every_lesson) {
  const char *names[32];
  int n = ml_lesson_builtin(names, 32), none = 1;
  for (int i = 0; i < n; i++) {
    int passed = 1;
    fly(names[i], 0, &passed);
    none &= passed != 1; /* -1: no value at all (lesson 1: no reversal flown) */
  }
  ENSURE(none);
}

/* A clumsy pilot: twenty presses of pull at once in lesson 4 zoom the glider up, through the
 * edge at a crawl and into a stall. Its C_Lm peak (counted only inside the data) beats the
 * mark, but seconds outside the aerodynamic data fail the lesson: the model extrapolates
 * there, and a stall is not the technique. */
TEST(a_stall_passes_no_lesson) {
  tui_flight *f = open_flight("lesson-5-sharp-edge", 0);
  ENSURE(f);
  /* the flight was scripted on the damping constants: with the geometry's the same pull
   * leaves the data before the gust, and no clumsy pull found reaches it inside (a rule test,
   * not an aircraft test) */
  f->ss.owned->ac.damping_source = ML_DAMPING_CONSTANTS;
  tui_flight_begin(f);
  tui_flight_key(f, "Enter");
  while (!f->ss.ended) {
    if (f->ss.s.steps == 100) press(f, "Down", 20);
    tui_flight_step(f);
  }
  tui_flight_finish(f);
  fprintf(stderr, "clumsy: peak C_Lm %+.3f, %.2f s outside the data\n", f->ss.lr.value,
          f->ss.st.outside_s);
  ENSURE(f->ss.st.outside_s > ML_LESSON_OUTSIDE_S);
  ENSURE(ml_lesson_passed(&f->ss.lesson, f->ss.lr.value)); /* the number alone would pass */
  ENSURE(ml_session_verdict(&f->ss) == 0);
  /* the result box says why a value past the mark did not pass: without it the pilot reads
   * "NOT PASSED: peak C_Lm +0.9.. (pass >= 0.91)" with nothing but a hint to explain it */
  tui_screen *sc = calloc(1, sizeof *sc);
  ENSURE(sc);
  tui_draw(f, sc, 100, 40);
  ENSURE(tui_screen_contains(sc, "LESSON NOT PASSED: "));
  ENSURE(tui_screen_contains(sc, "VOID: ") && tui_screen_contains(sc, "well outside the"));
  free(sc);
  close_flight(f);
}

/* ------------------------------------------------------------------ the score */

/* The score of scenario flown with --set sets (NULL: none) and a key script. */
static int score_of(const char *scenario, const char *set, const char *script, ml_score *sc) {
  tui_flight *f = open_flight_with(scenario, set, 0);
  if (!f) return -1;
  ml_error err;
  tui_keyscript ks;
  int rc = tui_keyscript_parse(&ks, script, "test", &err) == ML_OK ? 0 : -1;
  if (rc == 0) {
    rc = tui_replay(f, &ks);
    tui_keyscript_free(&ks);
    ml_session_score(&f->ss, sc);
    fprintf(stderr, "%-20s %-18s score %+8.2f m (air %+.2f, microlift %+.3f, drag %+.2f)\n",
            scenario, set ? set : "", sc->score, sc->air, sc->microlift, sc->drag);
  }
  close_flight(f);
  return rc;
}

/* The score is energy taken from the air against the best still-air glide (the polar's
 * minimum sink): in calm air no flight scores above zero, whatever it does with the stick
 * and whatever speed it starts at. The flights that scored before: 15 pushes and a trim in
 * calm-glide (+22 m: the reference was the start's sink, beaten by flying nearer best
 * glide), a start at 79 m/s with a held pull (+1532 m: the reference was the sink at
 * 79 m/s), and hands-off starts from 8 to 60 m/s. A positive score here would reward
 * nothing the air gave. */
TEST(still_air_never_scores_above_zero) {
  ml_score sc;
  ENSURE(score_of("calm-glide", NULL, "0 Enter\n1 Up x15\n2 t\n", &sc) == 0);
  ENSURE(sc.score <= 0.0);
  ENSURE(score_of("calm-glide", "initial.V_mps=79", "0 Down x20\n", &sc) == 0);
  ENSURE(sc.score <= 0.0);
  /* and above the polar's speeds, up to a start that breaks the airframe at once (90 m/s):
   * the score printed +nan there once (its reference was the sink at the start's speed) */
  static const char *const v0[] = {"initial.V_mps=8",    "initial.V_mps=12", "initial.V_mps=16",
                                   "initial.V_mps=22",   "initial.V_mps=35", "initial.V_mps=60",
                                   "initial.V_mps=79.9", "initial.V_mps=90"};
  for (int i = 0; i < 8; i++) {
    ENSURE(score_of("calm-glide", v0[i], "0 Enter\n", &sc) == 0);
    ENSURE(isfinite(sc.score) && isfinite(sc.reference) && sc.score <= 0.0);
  }
}

/* Lesson 3's lateral gradient is windowed (extent_m = 12): a clumsy flight that yaws right
 * with rudder alone and wanders east into the lift side scored +406 m in an unbounded
 * gradient; now the air there tops out at 1.5 m/s over a shear line about 25 m wide, and the
 * flight, which turns circles through it, scores below zero. Hands-off in every lesson:
 * whatever the air and microlift gave, the glide itself (drag, the flow exchange, against the
 * minimum-sink reference) is a loss, so the score never exceeds the air's and microlift's
 * work. */
TEST(clumsy_and_hands_off_scores_hold_to_the_air) {
  ml_score sc;
  ENSURE(score_of("lesson-4-slip", NULL, "0 Enter\n1 x x4\n", &sc) == 0);
  ENSURE(sc.score <= 0.0);
  const char *names[32];
  int n = ml_lesson_builtin(names, 32);
  for (int i = 0; i < n; i++) {
    ENSURE(score_of(names[i], NULL, "0 Enter\n", &sc) == 0);
    ENSURE(sc.score - sc.air - sc.microlift <= 0.0);
  }
}
