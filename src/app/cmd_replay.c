/* cmd_replay.c: microlift replay SCENARIO --keys FILE: the terminal flight driven by a key
 * script on simulated time, through the same keymap and input path, with no terminal. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "app_render.h"
#include "app_tui.h"

static int opt_screen_size(const char *cmd, const app_opt *o, const char *text) {
  app_flight_opts *fo = o->dst;
  if (app_parse_size(text, 1, TUI_MAX_W, 1, TUI_MAX_H, &fo->screen_w, &fo->screen_h))
    return app_usage_error(cmd, "%s %s: expected WxH, at most %dx%d", o->name, text, TUI_MAX_W,
                           TUI_MAX_H);
  return 0;
}

/* the command's --help text */
static const char k_about[] =
    "Fly SCENARIO headless from a key script: one event a line, `TIME KEY [xCOUNT]`, TIME\n"
    "in simulated seconds (non-decreasing), KEY as the keymap names it (microlift fly\n"
    "--help lists them), xCOUNT presses at once (default 1), # comments. The mouse stick:\n"
    "`TIME mouse press|drag|release COL ROW`, cells from the CONTROLS box's top-left\n"
    "corner (0 0); a press grabs the stick, each drag moves it by the cells moved since\n"
    "the press (right: stick right, 1 deg of aileron a column; down: pull, 1 deg of\n"
    "elevator a row), a release leaves it there. Events at time T act before the step that\n"
    "starts at T; while simulated time is stopped (pause, help, chooser, result screen)\n"
    "the next event is taken at once. The same scenario and script give the same flight,\n"
    "to the bit.\n";

/* --screen OUT: the final screen as the terminal flight draws it, as text. */
static int write_screen(const char *cmd, tui_flight *f, tui_screen *sc, const app_flight_opts *o) {
  ml_outfile out;
  ml_error err;
  tui_draw(f, sc, o->screen_w, o->screen_h);
  int rc = app_report(cmd, ml_outfile_open(&out, o->screen, &err) ? ML_EINPUT : ML_OK, &err);
  if (rc) return rc;
  tui_screen_dump(sc, out.f);
  return ml_outfile_commit(&out, &err) ? app_report(cmd, ML_ERUNTIME, &err) : 0;
}

int cmd_replay(int argc, char **argv) {
  app_flight_cmd c;
  const char *cmd = app_flight_cmd_init(&c, "replay");
  // clang-format off
  const app_opt opts[] = {
      {.name = "--keys", .kind = APP_STR, .dst = &c.o.keys, .meta = "FILE",
       .help = "the key script (required)"},
      APP_OPT_CSV(&c.o.csv,
                  "write the trajectory CSV ('-': standard output; recording starts on, R "
                  "toggles it). Without --csv, R records to microlift-SCENARIO-N.csv in the "
                  "current directory"),
      {.name = "--screen", .kind = APP_STR, .dst = &c.o.screen, .meta = "OUT.txt",
       .help = "write the final screen, as the terminal flight draws it, as text"},
      {.name = "--screen-size", .kind = APP_FN, .dst = &c.o, .meta = "WxH",
       .help = "size of that screen, in characters", .def = "80x24", .fn = opt_screen_size},
      {.name = "--audio", .kind = APP_FN, .dst = &c.au.wav, .meta = "OUT.wav",
       .help = "write the audio vario's tone of the flight (the samples fly --audio plays, "
               "mono 16-bit at 48 kHz; after a restart OUT-2.wav, ...)", .fn = app_opt_wav},
      APP_OPT_AUDIO(&c.au.source, &c.au.volume),
      APP_FLIGHT_OPTS(&c.o, &c.fr.opt)};
  // clang-format on
  const app_cmd_spec spec = {
      .name = cmd,
      .usage = "SCENARIO --keys FILE [options]",
      .positional = "SCENARIO",
      .opts = opts,
      .about = k_about,
      .epilog = "With --frames or --video, every step of the flight is drawn, whatever R does to "
                "the CSV.\n",
  };
  int rc = app_flight_args(&spec, argc, argv, &c.o, &c.args);
  if (rc) return app_args_end(&c.args, rc);
  if (!c.o.scenario || !c.o.keys)
    return app_args_end(
        &c.args, app_usage_error(cmd, "usage: microlift replay SCENARIO --keys FILE (see --help)"));
  if ((rc = app_frames_check(cmd, &c.fr.opt))) return app_args_end(&c.args, rc);
  ml_error err;
  tui_keyscript ks = {0};
  if ((rc = app_report(cmd, tui_keyscript_load(&ks, c.o.keys, &err), &err)))
    return app_args_end(&c.args, rc);
  tui_flight *f = calloc(1, sizeof *f);
  tui_recorder *rec = calloc(1, sizeof *rec);
  tui_screen *sc = calloc(1, sizeof *sc);
  if (!f || !rec || !sc) {
    rc = 1;
    goto done;
  }
  if ((rc = app_flight_setup(cmd, &c.o, f, rec))) goto done;
  c.fr.volume = c.au.volume;
  if ((rc = app_audio_setup(&c.au, f))) goto done;
  /* --frames DIR, --video OUT.mp4: frames of the whole flight, whatever R does to the CSV */
  c.fr.always = 1;
  if (c.fr.opt.dir || c.fr.opt.video) tui_flight_observe(f, app_frames_observer(&c.fr));
  rc = tui_replay(f, &ks);
  int frc = app_frames_close(&c.fr);
  if (!rc) rc = frc;
  frc = app_audio_close(&c.au);
  if (!rc) rc = frc;
  int rrc = app_flight_report(cmd, f, rec, stderr);
  if (!rc) rc = rrc;
  if (!rc && c.o.screen) rc = write_screen(cmd, f, sc, &c.o);
done:
  app_audio_close(&c.au);
  if (rec) tui_recorder_close(rec);
  if (f && f->ss.model) tui_flight_close(f);
  free(f);
  free(rec);
  free(sc);
  tui_keyscript_free(&ks);
  return app_args_end(&c.args, rc);
}
