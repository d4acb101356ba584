/* app.h: the command line. Each command is a function in its own file, listed in main.c. */
#ifndef MICROLIFT_APP_H
#define MICROLIFT_APP_H

#include <stdio.h>

#include "microlift.h"
#include "options.h"

/* A command: argv[0] is the command's name. Returns the exit status (0, 1 runtime, 2 usage
 * or input). */
typedef int (*app_cmd_fn)(int argc, char **argv);

typedef struct app_command {
  const char *name;
  app_cmd_fn run;
  const char *summary; /* one line for microlift --help */
} app_command;

/* Option parsing helpers: print "microlift CMD: ..." to stderr and return 2 on failure. */
int app_usage_error(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Parse a number for option opt within [lo, hi]; returns 0 or 2 (after the message). */
int app_parse_num(const char *cmd, const char *opt, const char *text, double lo, double hi,
                  double *out);
/* text, the value of option o, as one of the n words: its index into *pick; 0, or 2 after
 * "OPT TEXT: expected W1, W2 or W3". */
int app_opt_word(const char *cmd, const app_opt *o, const char *text, const char *const *words,
                 int n, int *pick);
/* text, the value of option o, as a file name ending in ending (".wav"), into the const char *
 * o->dst; 0, or 2 after a message. */
int app_opt_file_ending(const char *cmd, const app_opt *o, const char *text, const char *ending);
/* The value after an option (argv[*i + 1]); advances *i. NULL (and a message) if missing. */
const char *app_opt_value(const char *cmd, int argc, char **argv, int *i);

/* Before a long run: can path (of option opt) be written (ml_outfile_check)? 0, or the exit
 * status after the message. "-" and NULL pass. */
int app_check_output(const char *cmd, const char *opt, const char *path);

/* Load a scenario (name or path) with --set overrides; prints the error and returns 2. */
int app_load_model(const char *cmd, ml_model *m, const char *scenario, const char *const *sets,
                   int n_sets);
/* Warnings about a loaded model a user must know before trusting a flight (damping off),
 * on standard error. */
void app_warn_model(const char *cmd, const ml_model *m);
/* The steps in a CSV interval of every_s (a whole multiple of step_s); 0, or 2 after a
 * message naming --every. */
int app_every_steps(const char *cmd, double every_s, double step_s, long *n);

#if ML_WITH_PLOT
#include "plot.h"
/* Write fig to path through ml_outfile; ML_OK or the status with the message. */
ml_status app_plot_file(const mlp_figure *fig, const char *path, ml_error *err);
/* Write fig to path; prints "microlift CMD: ..." and returns the exit status (0, 1, 2). */
int app_write_plot(const char *cmd, const mlp_figure *fig, const char *path);
/* The --plot OUT.png row of an option table (and its comma), writing into the const char
 * *p; nothing when the program is built without plots. */
#define APP_OPT_PLOT(p, text)                                                                      \
  {.name = "--plot", .kind = APP_STR, .dst = (p), .meta = "OUT.png", .help = (text)},
#else
#define APP_OPT_PLOT(p, text)
#endif

/* optimize's options (cmd_optimize.c), parsed from its one table: by the command, and by a
 * study's point (point = 1: without the rows that write files, print, or choose the runs and
 * the threads). */
typedef struct app_optimize_opts {
  const char *outdir;
  int compare, quiet; /* compare: 1, 0, or -1 (when the scenario has an apparent mass) */
  int video;          /* --video: DIR/compare.mp4 (or DIR/flight.mp4) */
  double ratio, seed; /* ratio: NAN, the scenario's */
  ml_opt_options o;   /* o.seed from seed */
} app_optimize_opts;
void app_optimize_defaults(app_optimize_opts *c);
/* The defaults (app_optimize_defaults) into *c, then app_parse; always follow with
 * app_args_end. */
int app_optimize_args(int argc, char **argv, app_optimize_opts *c, app_args *args, int point);

/* modes' options (cmd_modes.c), from its one table (point = 1: without --csv and --plot). */
typedef struct app_modes_opts {
  const char *v_text, *csv, *plot; /* NULL: not given */
  double h, m33, da_rate;          /* h, m33: NAN, the scenario's */
  int no_hq;
} app_modes_opts;
void app_modes_defaults(app_modes_opts *c);
int app_modes_args(int argc, char **argv, app_modes_opts *c, app_args *args, int point);
/* The model modes analyses: the scenario (NULL: the aircraft alone in still air) with the
 * overrides, then --M33-over-m m33 (NAN: none), which wins over the file and --set. */
ml_status app_modes_model(ml_model *m, const char *scenario, const char *const *sets, int n_sets,
                          double m33, ml_error *err);

/* trim's options (cmd_trim.c), from its one table (point = 1: without --csv and --plot). */
enum { APP_TRIM_V, APP_TRIM_BETA, APP_TRIM_DUDX, APP_TRIM_DUDY, APP_TRIM_NVAR };
typedef struct app_trim_opts {
  const char *csv, *plot, *aircraft;
  double h, m33_ratio, m33_kg;   /* m33_*: NAN, not given */
  app_values val[APP_TRIM_NVAR]; /* V, beta (deg), dU/dx_B, dU/dy_B: owned by the app_args */
} app_trim_opts;
void app_trim_defaults(app_trim_opts *o);
int app_trim_args(int argc, char **argv, app_trim_opts *o, app_args *args, int point);
/* The aircraft alone with its apparent mass as the options say. */
ml_status app_trim_model(ml_model *m, const app_trim_opts *o, ml_error *err);
/* trim's CSV: the header and the row of a point (no newline), as --csv writes them. */
void app_trim_header(char *buf, size_t len);
void app_trim_row(const ml_trim *t, char *buf, size_t len);

int cmd_sim(int argc, char **argv);
int cmd_scenarios(int argc, char **argv);
int cmd_show(int argc, char **argv);
int cmd_trim(int argc, char **argv);        /* cmd_trim.c: steady trim, docs/model.md section 8 */
int cmd_polar(int argc, char **argv);       /* cmd_polar.c: polars and hodographs */
int cmd_derivatives(int argc, char **argv); /* cmd_derivatives.c: rotary derivatives */
int cmd_fly(int argc, char **argv);         /* cmd_fly.c: the terminal flight */
int cmd_replay(int argc, char **argv);      /* cmd_replay.c: a key script, headless */
int cmd_lessons(int argc, char **argv);     /* cmd_lessons.c: the lessons and best results */
int cmd_optimize(int argc, char **argv);
int cmd_modes(int argc, char **argv);  /* cmd_modes.c: linear modes, docs/model.md section 11 */
int cmd_render(int argc, char **argv); /* cmd_render.c (ML_WITH_RENDER) */
int cmd_uvlm(int argc, char **argv);   /* cmd_uvlm.c: vortex-lattice check of the model */
int cmd_study(int argc, char **argv);  /* cmd_study.c: a command over a grid of parameters */

#endif
