/* options.h: the commands' options, one table per command. Each option is a row (name, kind,
 * where the value goes, range and unit, default, help); app_parse() walks the table and
 * prints the command's --help from the same table, so help and parser cannot disagree.
 *
 * A row's default is stored by the parser before it reads argv (numbers and lists parsed as
 * if given), so the default the help shows is the one the command uses. A default that is
 * not a value ("the scenario's duration_s") is a note: the parser leaves the destination as
 * the command initialised it (NAN or NULL: not given). */
#ifndef MICROLIFT_APP_OPTIONS_H
#define MICROLIFT_APP_OPTIONS_H

#include <stdio.h>

#include "microlift.h"

/* A list of values from "a,b,c", "start:stop:step" (stop included when the steps land on it
 * to within 1e-9 of a step) or a single number. */
typedef struct app_values {
  int n;
  double *v;
} app_values;

typedef enum app_opt_kind {
  APP_END = 0, /* ends a table */
  APP_FLAG,    /* no value: stores .flag in an int */
  APP_STR,     /* a string (const char *), pointing into argv or at the default */
  APP_NUM,     /* a finite number within [lo, hi] (double) */
  APP_INT,     /* a whole number within [lo, hi] (int) */
  APP_LIST,    /* a, a,b,c or start:stop:step, each value within [lo, hi] (app_values) */
  APP_SET,     /* SEC.KEY=V, repeatable: gathered in app_args.sets (no destination) */
  APP_FN,      /* parsed by .fn into .dst */
} app_opt_kind;

typedef struct app_opt app_opt;
/* Parse text (the value given, or the default) into o->dst; 0, or 2 after a message. */
typedef int (*app_opt_fn)(const char *cmd, const app_opt *o, const char *text);

struct app_opt {
  const char *name; /* "--every" */
  app_opt_kind kind;
  void *dst;        /* where the value goes (the type the kind says) */
  const char *meta; /* the value's name in the help: "S", "FILE" (not for APP_FLAG) */
  const char *help; /* what it does; wrapped on output */
  const char *unit; /* printed as [unit] after the help; NULL: none */
  double lo, hi;    /* range (APP_NUM, APP_INT, APP_LIST) */
  const char *def;  /* the default value, stored before parsing (NULL: none) */
  const char *note; /* the default as the help says it, when it is not a value */
  int flag;         /* APP_FLAG: the value stored */
  app_opt_fn fn;    /* APP_FN */
};

/* A command's interface: `microlift NAME USAGE`, then about, the options, then epilog. */
typedef struct app_cmd_spec {
  const char *name;        /* "sim" */
  const char *usage;       /* "SCENARIO [options]" */
  const char *about;       /* paragraph after the usage line (lines end in \n) */
  const app_opt *opts;     /* the table, ended by a row of kind APP_END */
  const char *positional;  /* the one positional argument's name ("SCENARIO"); NULL: none */
  const char *epilog;      /* text after the options (lines end in \n), or NULL */
  const char *example;     /* the positional argument must be given (else "missing NAME (e.g.
                              EXAMPLE; see microlift CMD --help)", exit 2): an example of it;
                              NULL: it may be left out */
  const char *const *omit; /* names of rows left out (NULL-terminated; NULL: none): one table
                              for a command and for a study's point, which parses its options
                              without the rows that write files or print */
} app_cmd_spec;

enum { APP_MAX_LISTS = 8 }; /* APP_LIST rows in one table */

/* What app_parse found besides the rows' destinations; it owns the sets and the lists'
 * values (the table itself need not outlive app_parse). */
typedef struct app_args {
  const char *positional; /* NULL if not given */
  const char **sets;      /* the --set values, in order (n_sets) */
  int n_sets;
  app_values *lists[APP_MAX_LISTS]; /* the APP_LIST destinations, freed by app_args_end */
  int n_lists;
} app_args;

/* app_parse's result when --help was asked for and printed (app_args_end maps it to 0). */
enum { APP_HELP = -1 };

/* Store the table's defaults (of the rows not in spec->omit), then parse argv[1..argc-1]. Accepts
 * --name VALUE and
 * --name=VALUE. Returns 0, APP_HELP (help printed to stdout), 2 after a usage message, or 1
 * (out of memory). Always follow with app_args_end. */
int app_parse(const app_cmd_spec *spec, int argc, char **argv, app_args *a);
/* Free what app_parse allocated (the sets, the values of every APP_LIST row); returns the
 * exit status for rc (APP_HELP: 0). */
int app_args_end(app_args *a, int rc);
/* Print the command's help from its table. */
void app_print_help(const app_cmd_spec *spec, FILE *f);
/* The rows of in but those named in omit (NULL-terminated), the end row included, into out (cap
 * rows): one table for a command and for a caller that parses its options without the rows
 * that write files or print (a study's point). Returns the rows copied, or -1 if cap is too
 * small. */
int app_opts_without(const app_opt *in, const char *const *omit, app_opt *out, int cap);

enum { APP_VALUES_MAX = 100000 };

/* Parse text for option opt; every value must lie in [lo, hi]. Returns 0, or 2 after a
 * message (malformed, step 0, a step that walks away from stop, out of range, too many). */
int app_parse_values(const char *cmd, const char *opt, const char *text, double lo, double hi,
                     app_values *out);
void app_values_free(app_values *v);

/* "WxH" within the bounds; 0, or -1 if malformed or out of range. */
int app_parse_size(const char *text, int w_lo, int w_hi, int h_lo, int h_hi, int *w, int *h);

/* Rows every scenario command shares. */
#define APP_OPT_SET                                                                                \
  {                                                                                                \
    .name = "--set", .kind = APP_SET, .meta = "SEC.KEY=V",                                         \
    .help = "override a scenario key, e.g. --set aircraft.M33_kg=0 (repeatable)"                   \
  }
#define APP_OPT_EVERY(p)                                                                           \
  {                                                                                                \
    .name = "--every", .kind = APP_NUM, .dst = (p), .meta = "S", .unit = "s",                      \
    .help = "CSV row interval, a whole multiple of the step", .lo = 1e-6, .hi = 1e6, .def = "0.05" \
  }
#define APP_OPT_DURATION(p)                                                                        \
  {                                                                                                \
    .name = "--duration", .kind = APP_NUM, .dst = (p), .meta = "S", .unit = "s",                   \
    .help = "simulated time", .lo = 1e-6, .hi = 86400, .note = "the scenario's duration_s"         \
  }
/* --csv OUT, writing into the const char *p, with what the file holds. */
#define APP_OPT_CSV(p, what)                                                                       \
  { .name = "--csv", .kind = APP_STR, .dst = (p), .meta = "OUT", .help = (what) }
/* --quiet into the int *p (1 when given), with what it leaves out. */
#define APP_OPT_QUIET(p, what)                                                                     \
  { .name = "--quiet", .kind = APP_FLAG, .dst = (p), .flag = 1, .help = (what) }
#define APP_OPT_END                                                                                \
  { .kind = APP_END }

/* Rows the analyses share (trim, polar, modes, optimize). --h into the double *p: def is its
 * default value, or NULL and note says where it comes from. */
#define APP_OPT_ALTITUDE(p, def_, note_)                                                           \
  {                                                                                                \
    .name = "--h", .kind = APP_NUM, .dst = (p), .meta = "M", .unit = "m", .help = "altitude",      \
    .lo = -1000, .hi = 11000, .def = (def_), .note = (note_)                                       \
  }
/* --M33-over-m into the double *p (NAN: not given); what follows "M = diag(0, 0, R m)" in the
 * help, and where the value comes from when not given. */
#define APP_OPT_M33_RATIO(p, more, note_)                                                          \
  {                                                                                                \
    .name = "--M33-over-m", .kind = APP_NUM, .dst = (p), .meta = "R",                              \
    .help = "apparent mass M = diag(0, 0, R m)" more, .lo = 0, .hi = 100, .note = (note_)          \
  }
/* --aircraft into the const char *p: a file or a built-in name, ash26e by default. */
#define APP_OPT_AIRCRAFT(p, what)                                                                  \
  {                                                                                                \
    .name = "--aircraft", .kind = APP_STR, .dst = (p), .meta = "FILE", .help = (what),             \
    .def = "ash26e"                                                                                \
  }

/* Where a command's summary goes: standard output, unless --csv writes the CSV there. */
FILE *app_summary_stream(const char *csv_path);
/* Is path "-" (standard output)? */
int app_is_stdout(const char *path);

/* Print "microlift CMD: err" for a failed status and return its exit status: ML_OK 0,
 * ML_EINPUT 2, ML_ERUNTIME (and anything else) 1. */
int app_report(const char *cmd, ml_status st, const ml_error *err);

#endif
