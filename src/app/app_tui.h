/* app_tui.h: what the terminal-flight commands (fly, replay) share: their options, the
 * flight set-up (scenario, ghost, CSV recorder) and the closing summary. */
#ifndef MICROLIFT_APP_TUI_H
#define MICROLIFT_APP_TUI_H

#include "app.h"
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

/* The best result of each lesson between sessions (lesson_store.c). */
enum { APP_LESSON_MAX = 64 };
typedef struct app_lesson_result {
  char name[128];
  double best;
  int passed, flights;
} app_lesson_result;
typedef struct app_lesson_store {
  char path[1024];
  app_lesson_result r[APP_LESSON_MAX];
  int n;
  int broken; /* the file did not read back: never overwritten */
  int dirty;
} app_lesson_store;
/* The folder: $XDG_DATA_HOME/microlift, else ~/.local/share/microlift; -1 if neither. */
int app_lesson_store_path(char *out, size_t n);
/* Read the results file f (named path in messages) into st; 0, or ML_EINPUT with broken set
 * and no result taken when a line does not read back. */
int app_lesson_store_read(app_lesson_store *st, FILE *f, const char *path, ml_error *err);
/* Load (a missing file is an empty store); a file that does not parse: error, broken set. */
int app_lesson_store_load(app_lesson_store *st, ml_error *err);
const app_lesson_result *app_lesson_store_find(const app_lesson_store *st, const char *name);
/* Count one flight of lesson l (scenario name) with its value and verdict. */
void app_lesson_store_add(app_lesson_store *st, const ml_lesson *l, const char *name, double value,
                          int passed);
/* Write it back if anything changed (atomically); a broken store is not written. */
int app_lesson_store_save(app_lesson_store *st, ml_error *err);

#endif
