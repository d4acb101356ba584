/* app.h: the command line. Each command is a function in its own file, listed in main.c. */
#ifndef MICROLIFT_APP_H
#define MICROLIFT_APP_H

#include <stdio.h>

#include "microlift.h"
#include "options.h"
#include "session.h"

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
/* The value after an option (argv[*i + 1]); advances *i. NULL (and a message) if missing. */
const char *app_opt_value(const char *cmd, int argc, char **argv, int *i);

/* A file written under a temporary name and renamed on success, so that a failed or
 * interrupted run never leaves a half-written file at the final path. "-" is stdout. */
typedef struct app_outfile {
  FILE *f;
  char path[1024];
  char tmp[1100];
  int is_stdout;
} app_outfile;
ml_status app_outfile_open(app_outfile *o, const char *path, ml_error *err);
/* Flush, close and rename; returns ML_OK or fills err (ML_ERUNTIME). */
ml_status app_outfile_commit(app_outfile *o, ml_error *err);
/* Close and remove the temporary file. */
void app_outfile_abort(app_outfile *o);
/* Before a long run: can path (of option opt) be written? 0, or 2 after the message. "-"
 * and NULL pass. */
int app_check_output(const char *cmd, const char *opt, const char *path);

/* Load a scenario (name or path) with --set overrides; prints the error and returns 2. */
int app_load_model(const char *cmd, ml_model *m, const char *scenario, const char *const *sets,
                   int n_sets);
/* The steps in a CSV interval of every_s (a whole multiple of step_s); 0, or 2 after a
 * message naming --every. */
int app_every_steps(const char *cmd, double every_s, double step_s, long *n);

#if ML_WITH_PLOT
#include "plot.h"
/* Write fig to path; prints "microlift CMD: ..." and returns 1 on failure, else 0. */
int app_write_plot(const char *cmd, const mlp_figure *fig, const char *path);
/* The --plot OUT.png row of an option table (and its comma), writing into the const char
 * *p; nothing when the program is built without plots. */
#define APP_OPT_PLOT(p, text)                                                                      \
  {.name = "--plot", .kind = APP_STR, .dst = (p), .meta = "OUT.png", .help = (text)},
#else
#define APP_OPT_PLOT(p, text)
#endif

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
