/* cmd_study.c: microlift study STUDY (a built-in name or an INI file): its points on the
 * cores of this machine, or one shard of them (a Slurm job array, GNU parallel), and
 * microlift study merge, which joins shard folders (study.h). */
#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "study.h"

/* "K/N" (1 <= K <= N) or "slurm" (the array task's place among the array's tasks) */
static int parse_shard(const char *text, long *k, long *n) {
  char buf[64];
  const char *what = text;
  if (strcmp(text, "slurm") == 0) {
    const char *id = getenv("SLURM_ARRAY_TASK_ID"), *cnt = getenv("SLURM_ARRAY_TASK_COUNT");
    const char *mn = getenv("SLURM_ARRAY_TASK_MIN");
    if (!id || !cnt)
      return app_usage_error("study", "--shard slurm: SLURM_ARRAY_TASK_ID and "
                                      "SLURM_ARRAY_TASK_COUNT are not set (not in a job array?)");
    snprintf(buf, sizeof buf, "%ld/%s", atol(id) - (mn ? atol(mn) : 0) + 1, cnt);
    what = buf;
  }
  char *e;
  *k = strtol(what, &e, 10);
  if (e == what || *e != '/') goto bad;
  const char *s = e + 1;
  *n = strtol(s, &e, 10);
  if (e == s || *e || *n < 1 || *k < 1 || *k > *n) goto bad;
  return 0;
bad:
  return app_usage_error("study",
                         "--shard %s: expected K/N with 1 <= K <= N, or slurm (an array of "
                         "consecutive task ids)",
                         what);
}

static int study_merge_cmd(int argc, char **argv) {
  const char *out = NULL;
  const char **dirs = calloc((size_t)argc, sizeof *dirs);
  int n = 0;
  if (!dirs) return 1;
  for (int i = 2; i < argc; i++) {
    if (strcmp(argv[i], "--out") == 0 && i + 1 < argc)
      out = argv[++i];
    else if (strncmp(argv[i], "--out=", 6) == 0)
      out = argv[i] + 6;
    else if (strcmp(argv[i], "--help") == 0) {
      printf("usage: microlift study merge DIR... --out DIR\n"
             "Merge the shard folders of one study (study --shard) into one: the missing and "
             "duplicate\npoints are named; results.csv is the one a single run writes. Exit "
             "status 0, 1 if points\nare missing, 2 for bad usage or folders of different "
             "studies.\n");
      free(dirs);
      return 0;
    } else if (argv[i][0] == '-') {
      free(dirs);
      return app_usage_error("study",
                             "merge: %s: unknown option (see microlift study merge "
                             "--help)",
                             argv[i]);
    } else
      dirs[n++] = argv[i];
  }
  int rc = 0;
  if (!n || !out) rc = app_usage_error("study", "merge: expected DIR... --out DIR");
  if (!rc) rc = study_merge(dirs, n, out);
  free(dirs);
  return rc;
}

/* --list: the shard's points, as `microlift COMMAND ...` lines */
static int list_points(const study_def *d, const study_run_opts *o) {
  printf("%s: %s\n%ld points (definition hash %016llx)\n", d->name, d->description, d->n_points,
         (unsigned long long)d->hash);
  for (long p = 0; p < d->n_points; p++) {
    if (p % o->shard_n != o->shard_k - 1) continue;
    char key[512], **argv;
    study_point_key(d, p, key, sizeof key);
    if (study_point_argv(d, p, &argv)) return 1;
    printf("%ld %s: microlift", p, key);
    for (int i = 0; argv[i]; i++) printf(" %s", argv[i]);
    printf("\n");
    study_argv_free(argv);
  }
  return 0;
}

int cmd_study(int argc, char **argv) {
  if (argc >= 2 && strcmp(argv[1], "merge") == 0) return study_merge_cmd(argc, argv);
  const char *outdir = NULL, *shard = "1/1";
  int jobs = 0, restart = 0, quiet = 0, list = 0;
  // clang-format off
  const app_opt opts[] = {
      {.name = "--out", .kind = APP_STR, .dst = &outdir, .meta = "DIR",
       .help = "the study's folder: results.csv, table.txt, study.png, points/ (one file per "
               "finished point), study.ini", .note = "study-NAME"},
      {.name = "--jobs", .kind = APP_INT, .dst = &jobs, .meta = "N", .lo = 1, .hi = 256,
       .help = "points run at once", .note = "the cores"},
      {.name = "--restart", .kind = APP_FLAG, .dst = &restart, .flag = 1,
       .help = "discard the points already in DIR (needed when DIR holds another definition)"},
      {.name = "--shard", .kind = APP_STR, .dst = &shard, .meta = "K/N",
       .help = "run only the points p with p mod N = K - 1; slurm: K and N of the job array's "
               "task (SLURM_ARRAY_TASK_ID, _MIN, _COUNT)", .def = "1/1"},
      {.name = "--list", .kind = APP_FLAG, .dst = &list, .flag = 1,
       .help = "print the points (of the shard) and their command lines; run nothing"},
      {.name = "--quiet", .kind = APP_FLAG, .dst = &quiet, .flag = 1,
       .help = "no progress, no table on standard output"},
      APP_OPT_END,
  };
  // clang-format on
  const app_cmd_spec spec = {
      .name = "study",
      .usage = "STUDY [options] | merge DIR... --out DIR",
      .about = "Run a command (optimize, sim, modes or trim) over the product of a study's "
               "axes, one row of\nDIR/results.csv per point. STUDY is a built-in study "
               "(paper-claims, m33-sweep) or an INI\nfile ([study] name, description, command, "
               "scenario, options, figure, rows, columns;\n[axis NAME] param, values, aliases; "
               "[claims]: README \"Studies\"). The same command again\nskips the points "
               "already in DIR.\n",
      .opts = opts,
      .positional = "STUDY",
      .example = "paper-claims",
      .epilog = "Exit status 0 when every point of the shard has its row (a point that did not "
                "converge is\na row that says so), 1 on a failure, 130 when interrupted (Ctrl-C: "
                "the finished points\nare kept), 2 for bad usage, a bad definition, or DIR "
                "holding another definition.\n",
  };
  app_args args;
  int rc = app_parse(&spec, argc, argv, &args);
  if (rc) return app_args_end(&args, rc);
  study_run_opts o = {.jobs = jobs, .restart = restart, .quiet = quiet};
  if ((rc = parse_shard(shard, &o.shard_k, &o.shard_n))) return app_args_end(&args, rc);
  study_def d;
  if ((rc = study_def_load(&d, args.positional))) return app_args_end(&args, rc);
  char dir[1024];
  snprintf(dir, sizeof dir, outdir ? "%s" : "study-%s", outdir ? outdir : d.name);
  o.dir = dir;
  rc = list ? list_points(&d, &o) : study_run(&d, &o);
  study_def_free(&d);
  return app_args_end(&args, rc);
}
