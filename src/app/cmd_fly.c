/* cmd_fly.c: microlift fly [SCENARIO]: the interactive terminal flight; and the options
 * fly and replay share (app_flight_args). */
#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "app_render.h"
#include "app_tui.h"

int app_opt_stick(const char *cmd, const app_opt *o, const char *text) {
  static const char *const words[] = {[TUI_STICK_STAY] = "stay", [TUI_STICK_SPRING] = "spring"};
  int k = 0, rc = app_opt_word(cmd, o, text, words, 2, &k);
  if (!rc) *(tui_stick_mode *)o->dst = (tui_stick_mode)k;
  return rc;
}

int app_opt_assist(const char *cmd, const app_opt *o, const char *text) {
  static const char *const words[] = {"none", "rudder"}; /* the index: assist on */
  return app_opt_word(cmd, o, text, words, 2, o->dst);
}

/* The keymap, as the help overlay lists it: one line an action, its keys together. */
static void print_keys(FILE *out) {
  fputs("keys in flight (also in the help overlay, h):\n", out);
  const tui_keybinding *km = tui_keymap();
  for (int i = 0; km[i].key; i++) {
    int first = 1;
    for (int k = 0; k < i; k++) first &= km[k].action != km[i].action;
    if (!first) continue;
    char keys[40] = "";
    for (int k = i; km[k].key; k++)
      if (km[k].action == km[i].action) {
        size_t n = strlen(keys);
        snprintf(keys + n, sizeof keys - n, "%s%s", n ? " " : "", km[k].key);
      }
    fprintf(out, "  %-16s  %s\n", keys, km[i].help);
  }
  fputs("  mouse             press and drag in the CONTROLS box: a continuous stick\n", out);
}

const char *app_flight_cmd_init(app_flight_cmd *c, const char *cmd) {
  memset(c, 0, sizeof *c);
  c->o.duration = NAN;
  app_frames_init(&c->fr, cmd);
  app_audio_init(&c->au, cmd);
  return cmd;
}

int app_flight_args(const app_cmd_spec *spec, int argc, char **argv, app_flight_opts *o,
                    app_args *a) {
  int rc = app_parse(spec, argc, argv, a);
  o->scenario = a->positional;
  o->sets = a->sets;
  o->n_sets = a->n_sets;
  return rc;
}

int app_flight_setup(const char *cmd, const app_flight_opts *o, tui_flight *f, tui_recorder *rec) {
  ml_error err;
  /* outputs first: a flight is not flown to find at its end that its file cannot be made */
  if (app_check_output(cmd, "--csv", o->csv) || app_check_output(cmd, "--screen", o->screen))
    return 2;
  const char *scenario = o->scenario ? o->scenario : ML_DEFAULT_SCENARIO;
  ml_status st = tui_flight_open(f, scenario, o->sets, o->n_sets, &err);
  if (st != ML_OK) return app_report(cmd, st, &err);
  app_warn_model(cmd, f->ss.model);
  if (o->duration > 0) f->ss.owned->duration_s = f->duration_s = o->duration;
  f->stick.par.mode = o->stick;
  if (o->assist_rudder && !tui_flight_set_assist(f, 1))
    fprintf(stderr,
            "microlift %s: --assist rudder: %s does not allow it (its lesson is about the "
            "pedals): flying without\n",
            cmd, f->ss.model->name);
  f->view_output = o->view_output;
  long every_steps;
  int rc = app_every_steps(cmd, o->every, f->ss.model->step_s, &every_steps);
  if (rc) return rc;
  if (o->ghost && (rc = app_report(cmd, tui_flight_load_ghost(f, o->ghost, &err), &err))) return rc;
  const char *law_for = f->ss.ghost.law_for;
  if (o->ghost && law_for[0] && strcmp(law_for, f->ss.model->name) != 0) {
    char shown[128];
    ml_escape(shown, sizeof shown, law_for, strlen(law_for)); /* from the file's comment */
    fprintf(stderr,
            "microlift %s: warning: %s was optimized for %s, not %s: the ghost flies it "
            "here all the same\n",
            cmd, o->ghost, shown, f->ss.model->name);
    tui_flight_say(f, "ghost law is for %.30s, not this scenario", shown);
  }
  tui_recorder_init(rec, o->csv, ".", every_steps);
  tui_flight_observe(f, tui_recorder_observer(rec));
  f->recording = o->csv != NULL;
  return 0;
}

/* Why the flight stopped, in words: the session's end, or what the front end did. */
static const char *end_words(const tui_flight *f) {
  if (f->ss.ended != ML_END_NONE) return ml_end_name(f->ss.ended);
  if (f->stop_why) return f->stop_why;
  return f->paused ? "paused" : "stopped";
}

int app_flight_report(const char *cmd, tui_flight *f, tui_recorder *rec, FILE *out) {
  int rc = tui_recorder_close(rec);
  if (rc) fprintf(stderr, "microlift %s: %s\n", cmd, rec->err.msg);
  if (rc && f->ss.s.steps == 0) return rc; /* nothing was flown: no summary of it */
  const ml_derived *d = &f->ss.d, *d0 = &f->ss.d0;
  fprintf(out,
          "%s: t = %.2f s (%s): altitude %.1f -> %.1f m (%+.1f), h_t %+.2f m, "
          "h_t from microlift %+.3f m, max |C_Lm| %.4f\n",
          f->ss.model->name, f->ss.s.t, end_words(f), d0->h, d->h, d->h - d0->h, d->ht - d0->ht,
          d->ht_gain[1], fabs(f->ss.st.max_clm));
  ml_score sc;
  ml_session_score(&f->ss, &sc);
  fprintf(out,
          "score %+.2f m of h_t against the best still-air glide (%s apparent-mass model): "
          "air %+.2f, microlift %+.3f, flow %+.3f, drag %+.2f m\n",
          sc.score, ml_apparent_mass_model_name(f->ss.model->ac.apparent_mass_model), sc.air,
          sc.microlift, sc.flow, sc.drag);
  if (f->ss.model->ac.apparent_mass_model == ML_AMM_PAPER)
    fprintf(out,
            "model artefact %+.2f m of h_t (the paper model's omega x (M v_r)), not in "
            "the score\n",
            sc.artefact);
  if (sc.outside > 0.05)
    fprintf(out, "warning: %+.2f m of h_t gained outside the aerodynamic data\n", sc.outside);
  if (!f->ss.model->ac.damping) fprintf(out, "warning: %s\n", ml_damping_off_note);
  if (f->ss.lesson.present) {
    const ml_lesson *l = &f->ss.lesson;
    int pass = ml_session_verdict(&f->ss);
    char val[32] = "none"; /* no value (a reversal not flown): no "nan" */
    if (isfinite(f->ss.lr.value)) snprintf(val, sizeof val, "%+.4g", f->ss.lr.value);
    fprintf(out, "lesson %d (%s): %s %s %s, pass %s %g: %s (%.2f s outside the data)\n", l->order,
            l->title, ml_lesson_measure_words(l->measure), val, ml_lesson_measure_unit(l->measure),
            l->at_least ? ">=" : "<=", l->threshold, pass == 1 ? "passed" : "not passed",
            f->ss.st.outside_s);
    if (f->ss.practice)
      fprintf(out, "a practice flight (%s): never recorded as a pass\n", f->ss.practice);
  }
  fprintf(out, "state hash %016" PRIx64 " after %" PRId64 " steps\n", ml_state_hash(&f->ss.s),
          f->ss.s.steps);
  if (rec->last_written[0]) fprintf(out, "recorded %s\n", rec->last_written);
  if (ml_end_status(f->ss.ended) != ML_OK) { /* the flight failed: a run-time end */
    fprintf(stderr, "microlift %s: %s: %s\n", cmd, f->ss.model->source, f->ss.end_msg);
    if (!rc) rc = 1;
  }
  return rc;
}

/* --view: symbols, sixel, kitty or auto, into the app_flight_opts' view_output */
static int opt_view(const char *cmd, const app_opt *opt, const char *text) {
  int k = tui_view_output_parse(text);
  if (k < 0)
    return app_usage_error(cmd, "%s %s: expected symbols, sixel, kitty or auto", opt->name, text);
  ((app_flight_opts *)opt->dst)->view_output = k;
  return 0;
}

/* The lesson results, saved as each lesson flight ends. */
typedef struct lesson_keeper {
  app_lesson_store store;
  int load_failed, save_failed; /* the store did not read back; a save failed (err says) */
  ml_error err;
} lesson_keeper;

/* Each lesson flight that comes to its end counts in the lesson results, and so does one a
 * signal (SIGHUP, SIGTERM: the terminal gone) stopped, with no value; a quit or a restart
 * in flight is the pilot's choice and counts not. The file is written at once (atomically):
 * whatever ends the program next, the flight is kept. */
static void lesson_end(void *ctx, const tui_flight *f) {
  lesson_keeper *k = ctx;
  int ended = f->ss.ended != ML_END_NONE && f->ss.ended != ML_END_STOPPED;
  int signalled = f->ss.ended == ML_END_NONE && f->signalled;
  if (!f->ss.lesson.present || !f->ss.lr.open || !(ended || signalled)) return;
  app_lesson_flight fl = {.name = f->ss.model->name,
                          .valid_value = ended ? ml_session_valid_value(&f->ss) : NAN,
                          .passed = ended && ml_session_verdict(&f->ss) == 1,
                          .practice = f->ss.practice != NULL,
                          .text_hash = f->ss.text_hash};
  app_lesson_store_add(&k->store, &f->ss.lesson, &fl);
  if (!k->load_failed && !k->save_failed && app_lesson_store_save(&k->store, &k->err))
    k->save_failed = 1;
}

/* The flight in the terminal, then its report, where the lesson results went (kept as each
 * flight ended), the frames and the sound closed. */
static int fly_in_terminal(const char *cmd, tui_flight *f, tui_recorder *rec, double hz,
                           const lesson_keeper *keep, app_frames *fr, app_audio *au) {
  ml_error err;
  tui_term *term = tui_term_open(&err);
  if (!term) return app_report(cmd, ML_EINPUT, &err);
  int rc = tui_run(f, term, hz);
  tui_term_close(term); /* the terminal is back before anything is printed */
  int rrc = app_flight_report(cmd, f, rec, stdout);
  if (!rc) rc = rrc;
  if (keep->load_failed)
    fprintf(stderr, "microlift %s: warning: %s\n", cmd, keep->err.msg);
  else if (keep->save_failed)
    fprintf(stderr, "microlift %s: lesson results: %s\n", cmd, keep->err.msg);
  else if (f->ss.lesson.present)
    printf("lesson results: %s\n", keep->store.path);
  rrc = app_frames_close(fr);
  if (!rc) rc = rrc;
  rrc = app_audio_close(au);
  if (!rc) rc = rrc;
  return rc;
}

/* the command's --help text */
static const char k_about[] =
    "Fly SCENARIO (a built-in name or an .ini path; default " ML_DEFAULT_SCENARIO
    ") by keyboard in\n"
    "the terminal (at least 80x24). Press h in flight for every key and symbol. A\n"
    "lesson (microlift lessons lists them) shows its task first: any key flies;\n"
    "its best result is kept in $XDG_DATA_HOME/microlift/lessons.txt.\n";

int cmd_fly(int argc, char **argv) {
  app_flight_cmd c;
  const char *cmd = app_flight_cmd_init(&c, "fly");
  // clang-format off
  const app_opt opts[] = {
      {.name = "--hz", .kind = APP_NUM, .dst = &c.o.hz, .meta = "N", .lo = 1, .hi = 240,
       .help = "screen frames per second", .def = "30"},
      {.name = "--view", .kind = APP_FN, .dst = &c.o, .meta = "OUT",
       .help = "the out-the-window view (key v) as symbols (character cells), sixel or kitty "
               "graphics, or auto (symbols inside tmux or screen, else what the terminal offers)",
       .def = "auto", .fn = opt_view},
      {.name = "--audio", .kind = APP_FN, .dst = &c.au.live, .meta = "on|off|auto", .def = "off",
       .fn = app_opt_audio_live,
       .help = "the audio vario through the sound server (PulseAudio or PipeWire's pulse "
               "server; auto: where one answers, quietly; on: a note when none does); key a "
               "mutes it"},
      APP_OPT_AUDIO(&c.au.source, &c.au.volume),
      APP_OPT_CSV(&c.o.csv,
                  "record the flight to OUT (recording starts on; R toggles it; after a restart "
                  "the next flight goes to OUT-2.csv, ...). Without --csv, R records to "
                  "microlift-SCENARIO-N.csv in the current directory"),
      APP_FLIGHT_OPTS(&c.o, &c.fr.opt)};
  // clang-format on
  const app_cmd_spec spec = {
      .name = cmd,
      .usage = "[SCENARIO] [options]",
      .about = k_about,
      .opts = opts,
      .positional = "SCENARIO",
      .epilog = "With --frames or --video, recording starts on, and R toggles the frames (and\n"
                "the video) with the CSV, which without --csv goes to microlift-SCENARIO-N.csv;\n"
                "a restart records to DIR-2 (OUT-2.mp4), ...; drawing takes real time: --size\n"
                "640x360 keeps the flight smooth on a small machine.\n",
  };
  int rc = app_flight_args(&spec, argc, argv, &c.o, &c.args);
  if (rc == APP_HELP) print_keys(stdout);
  if (!rc) rc = app_frames_check(cmd, &c.fr.opt);
  if (rc) return app_args_end(&c.args, rc);
  tui_flight *f = malloc(sizeof *f);
  tui_recorder *rec = malloc(sizeof *rec);
  if (!f || !rec) {
    free(f);
    free(rec);
    return app_args_end(&c.args, 1);
  }
  memset(f, 0, sizeof *f);
  memset(rec, 0, sizeof *rec);
  if (app_is_stdout(c.o.csv))
    rc = app_usage_error(cmd, "--csv -: the terminal is in use; give a file name");
  if (!rc) rc = app_flight_setup(cmd, &c.o, f, rec);
  lesson_keeper *keep = calloc(1, sizeof *keep);
  if (!keep) rc = 1;
  if (!rc) {
    keep->load_failed = app_lesson_store_load(&keep->store, &keep->err) != 0;
    tui_flight_observe(f, (tui_observer){.ctx = keep, .on_end = lesson_end});
  }
  c.fr.volume = c.au.volume;
  if (!rc) rc = app_audio_setup(&c.au, f);
  if (!rc && (c.fr.opt.dir || c.fr.opt.video)) { /* frames while recording (key R) */
    tui_flight_observe(f, app_frames_observer(&c.fr));
    f->recording = 1;
  }
  if (!rc) rc = fly_in_terminal(cmd, f, rec, c.o.hz, keep, &c.fr, &c.au);
  tui_recorder_close(rec);
  app_audio_close(&c.au);
  if (f->ss.model) tui_flight_close(f);
  free(keep);
  free(f);
  free(rec);
  return app_args_end(&c.args, rc);
}
