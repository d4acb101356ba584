/* app_tui.h: what the terminal-flight commands (fly, replay) share: their options, the
 * flight set-up (scenario, ghost, CSV recorder) and the closing summary. */
#ifndef MICROLIFT_APP_TUI_H
#define MICROLIFT_APP_TUI_H

#include "app.h"
#include "app_lessons.h"
#include "app_render.h"
#include "tui.h"

/* The options of fly and replay; scenario and sets come from app_args. */
typedef struct app_flight_opts {
  const char *scenario, *ghost, *csv, *keys, *screen;
  double every, hz, duration;
  int screen_w, screen_h;
  int view_output; /* fly --view: a tui_view_output */
  tui_stick_mode stick;
  const char *const *sets;
  int n_sets;
} app_flight_opts;

/* The rows fly and replay share, and the end of their tables: writing into the
 * app_flight_opts *o and the recorder options *ro. */
// clang-format off
#define APP_FLIGHT_OPTS(o, ro)                                                                     \
  {.name = "--ghost", .kind = APP_STR, .dst = &(o)->ghost, .meta = "FILE",                         \
   .help = "fly a control law (CSV t_s,de_deg,da_deg,dr_deg, e.g. from microlift optimize) "       \
           "alongside as a ghost, drawn on the map and scored against at the end"},                \
  APP_OPT_EVERY(&(o)->every),                                                                      \
  APP_OPT_DURATION(&(o)->duration),                                                                \
  {.name = "--stick", .kind = APP_FN, .dst = &(o)->stick, .meta = "MODE", .def = "stay",           \
   .fn = app_opt_stick,                                                                            \
   .help = "stay: a control stays where a press or a mouse drag leaves it; spring: it returns "    \
           "slowly to centre 0.6 s after the last press"},                                         \
  APP_OPT_SET,                                                                                     \
  APP_FRAMES_OPTS(ro),                                                                             \
  APP_OPT_END
// clang-format on

/* --stick stay|spring into the tui_stick_mode at o->dst (an APP_FN row). */
int app_opt_stick(const char *cmd, const app_opt *o, const char *text);

/* Parse the options of the table spec (its rows writing into o) and fill o's scenario and
 * sets from a; returns what app_parse returns. */
int app_flight_args(const app_cmd_spec *spec, int argc, char **argv, app_flight_opts *o,
                    app_args *a);
/* Open the flight, load the ghost, attach the CSV recorder; 0 or the exit status. */
int app_flight_setup(const char *cmd, const app_flight_opts *o, tui_flight *f, tui_recorder *rec);
/* Commit the CSV and print a one-line summary of the flight to out; 0 or 1. */
int app_flight_report(const char *cmd, tui_flight *f, tui_recorder *rec, FILE *out);

#endif
