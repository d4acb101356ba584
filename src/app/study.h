/* study.h: microlift study: a command (optimize, sim, modes or trim) run over the product of axes
 * of parameters, each point's summary figures one row of DIR/results.csv (README "Studies").
 *
 * study_def.c reads a definition (INI, built-in or a file) and enumerates its points;
 * study_point.c runs one point in-process through the library (study_cache.c sharing the M = 0
 * optimum among the points of one M = 0 problem); study_run.c runs the points
 * of a shard on a pool of threads, writing each finished point atomically; study_out.c writes
 * results.csv, table.txt and study.png, and merges shard folders (cmd_study.c). */
#ifndef MICROLIFT_APP_STUDY_H
#define MICROLIFT_APP_STUDY_H

#include <stdint.h>
#include <stdio.h>

#include "microlift.h"

enum { STUDY_MAX_AXES = 8, STUDY_MAX_CLAIMS = 16, STUDY_TEXT = 256 };

typedef enum study_cmd {
  STUDY_OPTIMIZE = 0,
  STUDY_SIM,
  STUDY_MODES,
  STUDY_TRIM,
  STUDY_NCMD
} study_cmd;
/* The command's name ("optimize", "sim", "modes", "trim"). */
const char *study_cmd_name(study_cmd cmd);
/* The column table.txt pivots when the definition names none. */
const char *study_default_figure(study_cmd cmd);

/* An axis: what it varies (param) and its values. param is "scenario" (the positional
 * argument), "--OPTION" (a command option given the value) or "SEC.KEY" (an override
 * --set SEC.KEY=VALUE). A value may stand for overrides of its own (alias, "SEC.KEY=V", one
 * or more separated by spaces) given in the axis' section as VALUE = SEC.KEY=V. */
typedef struct study_axis {
  char name[32];
  char param[64];
  int n;
  char **value; /* n labels as written */
  char **alias; /* n: the overrides a value stands for, or NULL */
  int line;     /* of the values key, for messages */
} study_axis;

typedef struct study_claim {
  char match[96]; /* words that must all be values of a row */
  char text[128];
} study_claim;

typedef struct study_def {
  char name[64];
  char description[STUDY_TEXT];
  char source[1024]; /* the file, or "built-in NAME" */
  char *text;        /* the definition as read (written to DIR/study.ini) */
  study_cmd cmd;
  char scenario[128];                       /* when no axis is the scenario */
  char options[512];                        /* the command's options, as on its command line */
  char main_fig[48];                        /* the column pivoted in table.txt and plotted */
  int row_axes[STUDY_MAX_AXES], n_row_axes; /* table rows (in order), the rest... */
  int col_axis;                             /* ...and its columns */
  int n_axes;
  study_axis axes[STUDY_MAX_AXES];
  int n_claims;
  study_claim claims[STUDY_MAX_CLAIMS];
  long n_points;
  uint64_t hash; /* of what decides the points' results (not the description) */
} study_def;

/* Read a definition: a built-in name or an INI file. 0, or 2 after a message naming the
 * file, line and key. */
int study_def_load(study_def *d, const char *name_or_path);
int study_def_parse(study_def *d, const char *text, const char *source);
void study_def_free(study_def *d);
/* The names of the built-in studies, NULL-terminated. */
const char *const *study_builtin_names(void);

/* Point p's value index on axis a (the last axis varies fastest). */
int study_point_value(const study_def *d, long p, int a);
/* "case=paper-case2 model=paper M33=0.5": the point's parameters (its key). */
void study_point_key(const study_def *d, long p, char *buf, size_t len);
/* The point's command line (argv[0] is the command's name); free with study_argv_free. */
int study_point_argv(const study_def *d, long p, char ***argv_out);
void study_argv_free(char **argv);

/* The row of one point: the CSV line (no newline) of the figures, wall time last. */
typedef struct study_row {
  long point;
  char *csv;
} study_row;

/* A message as one CSV field, unquoted: commas and line breaks become ';', quotes '\''. */
void study_csv_text(char *dst, size_t len, const char *s);
/* modes and trim points (study_steady.c): the header of their figures, and the figures of a
 * point appended to buf (status first, the message last, no wall time). ML_OK, or ML_EINPUT
 * for impossible conditions (err; an analysis that fails is a row that says why). */
const char *study_modes_header(void);
const char *study_trim_header(void);
ml_status study_modes_row(const ml_model *m, double V, double h, double da_rate, int handling,
                          char *buf, size_t len, ml_error *err);
ml_status study_trim_row(const ml_model *m, const double v[4], double h, char *buf, size_t len,
                         ml_error *err);

/* The header of results.csv after the axes' columns (no newline). */
const char *study_figures_header(study_cmd cmd);
/* The M = 0 optimum of an optimize point (study_cache.c), shared by the points whose M = 0
 * problem is the same: a run of its own would give the same bytes. */
typedef struct study_m0 {
  ml_status st; /* of the run (err says why when not ML_OK) */
  ml_opt_result r;
  ml_derived dT; /* its flight, derived at T */
  ml_error err;
} study_m0;
typedef struct study_m0_cache study_m0_cache;
typedef void (*study_m0_fn)(void *ctx, const ml_model *m0, const ml_opt_options *o, study_m0 *out);
study_m0_cache *study_m0_cache_new(void);
void study_m0_cache_free(study_m0_cache *c);
/* The key of an M = 0 problem (a hash of the model and the options that decide the result). */
uint64_t study_m0_key(const ml_model *m0, const ml_opt_options *o);
/* The optimum of (m0, o) into out: the cached one, or compute(ctx, m0, o, out) run here and
 * kept (a second point of the same problem waits for the first); 0, or 1 out of memory. */
int study_m0_get(study_m0_cache *c, const ml_model *m0, const ml_opt_options *o,
                 study_m0_fn compute, void *ctx, study_m0 *out);
/* Has the M = 0 problem of that key been computed (a point of it need not wait)? */
int study_m0_done(study_m0_cache *c, uint64_t key);
/* How many M = 0 runs were shared and how many computed. */
void study_m0_cache_stats(study_m0_cache *c, long *hits, long *misses);

/* Check a point's command line before any point runs; its M = 0 key into *m0_key (0: none, a
 * command other than optimize) and the key of its flight into *fly_key (sim: the same for
 * points whose models fly alike, ml_model_flight_hash; 0 for the other commands). A sim
 * point's model into *keep when keep is not NULL (the caller's to free, or to hand to
 * study_points_run: the point's model is then loaded once). 0 or 2 after a message. */
int study_point_check(const study_def *d, long p, uint64_t *m0_key, uint64_t *fly_key,
                      ml_model **keep);
/* The points flown together at most: ml_step_batch's lanes (a group of more would only
 * keep the other workers' cores idle). */
enum { STUDY_BATCH = ML_BATCH_LANES };
/* Run points p[0..n-1] in-process (threads: finite-difference threads of optimize; cache:
 * where the M = 0 optima are shared, or NULL); each row's figures into csv[i] (malloc'd, no
 * newline, the axes' values first). kept[i]: sim point p[i]'s model as study_point_check
 * kept it (taken and freed here), or NULL: loaded here. n > 1 only for sim points of one
 * fly_key: their flights are flown together (ml_fly_batch), each row the bytes its point run
 * alone writes but for the wall time, which they share. Returns 0, or 1 on a failure of the
 * machine (out of memory; no rows): a point that does not converge or fails its input is a
 * row. */
int study_points_run(const study_def *d, const long *p, int n, ml_model **kept, int threads,
                     study_m0_cache *cache, char **csv);

/* results.csv, table.txt (also printed when print) and study.png in dir from the rows
 * (rows[i] for point i, NULL: missing); 0 or 1 after a message. */
int study_write_results(const study_def *d, const char *dir, char *const *rows);
int study_write_table(const study_def *d, const char *dir, char *const *rows, int print);
int study_write_plot(const study_def *d, const char *dir, char *const *rows);

/* The options of a run of the points. */
typedef struct study_run_opts {
  const char *dir;
  int jobs;
  int restart;
  long shard_k, shard_n; /* 1-based shard k of n (1 of 1: all) */
  int quiet;
} study_run_opts;
/* Run the study's points of the shard in opts->dir; the exit status (0, 1 some point did not
 * converge or was interrupted, 2 bad usage or a changed definition). */
int study_run(const study_def *d, const study_run_opts *o);
/* Merge shard folders into out; the exit status. */
int study_merge(const char *const *dirs, int n, const char *out);

/* Shared by study_run.c and study_out.c: the rows of the finished points found in dir (each
 * points/NNNNNN.csv of this study's hash and the point's key); rows[] has n_points entries. */
int study_read_points(const study_def *d, const char *dir, char **rows, long *n_found);
/* Does dir hold a study (study.ini)? Its definition into d (0), or 2 after a message; -1 if
 * dir holds none. */
int study_dir_def(const char *dir, study_def *d);
/* Write one point's file (temp and rename); 0 or 1 after a message. */
int study_write_point(const study_def *d, const char *dir, long p, const char *csv);
/* Create dir and dir/points; write dir/study.ini; 0 or 2 after a message. */
int study_dir_init(const study_def *d, const char *dir);

#endif
