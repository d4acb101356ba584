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
  int assist_rudder; /* --assist rudder */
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
  {.name = "--assist", .kind = APP_FN, .dst = &(o)->assist_rudder, .meta = "WHAT", .def = "none",  \
   .fn = app_opt_assist,                                                                           \
   .help = "rudder: the rudder follows to null the sideslip while the pedals are centred (key y "  \
           "switches it; a lesson about the feet keeps it off); none: the pedals alone"},          \
  APP_OPT_SET,                                                                                     \
  APP_FRAMES_OPTS(ro),                                                                             \
  APP_OPT_END
// clang-format on

// clang-format off
#define APP_OPT_AUDIO(p, v)                                                                        \
  {.name = "--audio-source", .kind = APP_FN, .dst = (p), .meta = "S", .def = "te",                 \
   .fn = app_opt_audio_source,                                                                     \
   .help = "what the audio vario follows: te (total energy), netto, or ml (the microlift vario "   \
           "alone); key A changes it in flight"},                                              \
  {.name = "--volume", .kind = APP_INT, .dst = (v), .meta = "N", .lo = 0, .hi = 5, .def = "5",    \
   .help = "the audio vario's volume, 0 (silent) to 5, 6 dB a step"}
// clang-format on

/* --assist rudder|none into the int at o->dst (an APP_FN row). */
int app_opt_assist(const char *cmd, const app_opt *o, const char *text);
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

/* The audio vario of fly and replay (app_audio.c): the flight's tone to a WAV file per
 * flight (replay --audio OUT.wav: OUT.wav, OUT-2.wav after a restart, ...) and/or to the
 * live player (fly --audio on|auto; no sound server: a note, and the flight flies on). */
typedef struct app_audio {
  const char *cmd;
  const char *wav;   /* replay --audio OUT.wav, or NULL */
  int live;          /* fly --audio: 0 off, 1 on, 2 auto */
  mla_source source; /* --audio-source */
  int volume;        /* --volume */
  tui_tone tone;
  mla_player *player; /* the live tone, or NULL */
  int noted;          /* the player could not start: why in note */
  ml_error note;
  mla_wav w;
  int open, failed; /* a WAV file is being written; a write failed (message in err) */
  ml_error err;
  long files;
  char last[1024]; /* the last WAV file committed */
} app_audio;

/* What fly and replay hold alike: the options, the frames and the audio vario of the flight,
 * and what app_parse found. */
typedef struct app_flight_cmd {
  app_flight_opts o;
  app_frames fr;
  app_audio au;
  app_args args;
} app_flight_cmd;
/* c for the command cmd, no option given yet (app_frames_init, app_audio_init); returns cmd. */
const char *app_flight_cmd_init(app_flight_cmd *c, const char *cmd);

void app_audio_init(app_audio *au, const char *cmd);
/* Before the flight begins: check the WAV's name, connect the player, attach the tone as an
 * observer of f (f->audio set when there is a tone); 0 or the exit status. */
int app_audio_setup(app_audio *au, tui_flight *f);
/* Commit the last WAV, stop the player; 0, or the exit status after a message. */
int app_audio_close(app_audio *au);
/* APP_FN parsers: --audio on|off|auto into an int (0, 1, 2); --audio-source te|netto|ml into
 * an mla_source; a WAV file's name (ending in .wav) into a const char *. */
int app_opt_audio_live(const char *cmd, const app_opt *o, const char *text);
int app_opt_audio_source(const char *cmd, const app_opt *o, const char *text);
int app_opt_wav(const char *cmd, const app_opt *o, const char *text);

#endif
