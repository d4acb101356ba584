/* cmd_optimize.c: microlift optimize SCENARIO: the optimal manoeuvre of the scenario's [goal]
 * (docs/model.md section 9), with M = 0 and with the scenario's apparent mass, compared. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "app.h"
#if ML_WITH_RENDER
#include "app_render.h"
#endif

enum { RUN_M0, RUN_M, RUN_N };

typedef struct run {
  const char *name;
  int active;
  ml_model *m;
  ml_opt_result res;
  ml_derived dT; /* derived at T */
  double M33_kg;
  char sets_note[128]; /* the --set that selects this run's M for `sim` */
  /* the trajectory sampled for the plots */
  int ns;
  double *t, *V, *alpha, *beta, *phi, *psi, *ht, *nz, *de, *da, *dr, *x, *y, *h;
} run;

typedef struct traj_writer {
  run *r;
  FILE *f;
  long every, k, n_steps;
  int cap;
} traj_writer;

static void sample_row(const ml_model *m, const ml_state *s, void *ud) {
  traj_writer *w = ud;
  int last = w->k == w->n_steps;
  if (w->k % w->every == 0 || last) {
    ml_derived d;
    ml_derive(m, s, &d);
    if (w->f) ml_csv_row(w->f, m, s, &d);
    run *r = w->r;
    if (r->ns < w->cap) {
      const double k = 180.0 / M_PI;
      int i = r->ns++;
      r->t[i] = s->t;
      r->V[i] = d.V;
      r->alpha[i] = d.alpha * k;
      r->beta[i] = d.beta * k;
      r->phi[i] = d.phi * k;
      r->psi[i] = d.psi * k;
      r->ht[i] = d.ht;
      r->nz[i] = d.nz;
      r->de[i] = s->ctl.de;
      r->da[i] = s->ctl.da;
      r->dr[i] = s->ctl.dr;
      r->x[i] = s->x.r[0];
      r->y[i] = s->x.r[1];
      r->h[i] = d.h;
    }
    if (last) r->dT = d;
  }
  w->k++;
}

static void run_free(run *r) {
  free(r->m);
  free(r->t);
  r->m = NULL;
  r->t = NULL;
}

static int run_alloc_samples(run *r, int cap) {
  r->t = calloc((size_t)cap * 14, sizeof *r->t);
  if (!r->t) return -1;
  double **cols[] = {&r->V,  &r->alpha, &r->beta, &r->phi, &r->psi, &r->ht, &r->nz,
                     &r->de, &r->da,    &r->dr,   &r->x,   &r->y,   &r->h};
  for (int i = 0; i < 13; i++) *cols[i] = r->t + (size_t)cap * (size_t)(i + 1);
  return 0;
}

/* The controls file and the trajectory of run r, flown as `sim --controls` flies it. */
static ml_status write_outputs(const char *dir, const char *scenario, run *r, ml_error *err) {
  char path[1100];
  ml_spline_law law;
  ml_status st = ml_opt_law(r->m, &r->res, &law, err);
  if (st != ML_OK) return st;
  /* controls */
  snprintf(path, sizeof path, "%s/controls_%s.csv", dir, r->name);
  ml_outfile out;
  if ((st = ml_outfile_open(&out, path, err)) != ML_OK) {
    ml_spline_law_free(&law);
    return st;
  }
  char comment[1024];
  snprintf(comment, sizeof comment,
           "microlift optimize %s, run %s (M33 = %.6g kg): %s\n"
           "gain %.6f m, max final residual %.3g, converged %d\n"
           "fly it again: microlift sim %s --controls controls_%s.csv%s",
           scenario, r->name, r->M33_kg, r->res.message, r->res.gain_m, r->res.max_residual,
           r->res.converged, scenario, r->name, r->sets_note);
  if (ml_spline_law_write(out.f, &law, comment, 0.05) != 0) {
    ml_outfile_abort(&out);
    ml_spline_law_free(&law);
    return ml_fail(err, ML_ERUNTIME, "%s: write failed", path);
  }
  if ((st = ml_outfile_commit(&out, err)) != ML_OK) {
    ml_spline_law_free(&law);
    return st;
  }
  /* trajectory */
  snprintf(path, sizeof path, "%s/traj_%s.csv", dir, r->name);
  if ((st = ml_outfile_open(&out, path, err)) != ML_OK) {
    ml_spline_law_free(&law);
    return st;
  }
  ml_csv_header(out.f, r->m);
  long n_steps = lround(r->m->duration_s / r->m->step_s);
  long every = lround(0.05 / r->m->step_s);
  if (every < 1) every = 1;
  int cap = (int)(n_steps / every) + 4;
  if (run_alloc_samples(r, cap)) {
    ml_outfile_abort(&out);
    ml_spline_law_free(&law);
    return ml_fail(err, ML_ERUNTIME, "out of memory");
  }
  traj_writer w = {r, out.f, every, 0, n_steps, cap};
  ml_control_source src = {.at = ml_spline_law_at, .law = &law};
  ml_state s;
  /* a flight that ended early (the result's message says why) keeps its rows up to there */
  ml_end end;
  st = ml_fly(r->m, &src, &s, sample_row, &w, &end, err);
  ml_spline_law_free(&law);
  if (st != ML_OK && end == ML_END_STOPPED) {
    ml_outfile_abort(&out);
    return st;
  }
  return ml_outfile_commit(&out, err);
}

#if ML_WITH_PLOT
/* The box the runs' tracks fly in (x and y, m), with a margin. */
static void track_box(const run *runs, double *xmin, double *xmax, double *ymin, double *ymax) {
  *xmin = *ymin = INFINITY;
  *xmax = *ymax = -INFINITY;
  for (int i = 0; i < RUN_N; i++) {
    const run *r = &runs[i];
    if (!r->active || !r->t) continue;
    for (int k = 0; k < r->ns; k++) {
      *xmin = fmin(*xmin, r->x[k]);
      *xmax = fmax(*xmax, r->x[k]);
      *ymin = fmin(*ymin, r->y[k]);
      *ymax = fmax(*ymax, r->y[k]);
    }
  }
  double pad = fmax(10.0, 0.1 * fmax(*xmax - *xmin, *ymax - *ymin));
  *xmin -= pad;
  *xmax += pad;
  *ymin -= pad;
  *ymax += pad;
}

static int write_plots(const char *dir, run *runs, const ml_model *m, char *msg, size_t msg_len) {
  enum { NP = 12 };
  static const char *const titles[NP] = {
      "airspeed V",       "angle of attack #ga",  "sideslip #gb",       "bank #gf",
      "heading #gq",      "energy height h#dt#u", "load factor n#dz#u", "elevator #gd#de#u",
      "aileron #gd#da#u", "rudder #gd#dr#u",      "altitude h",         "track over the gust"};
  static const char *const ylabels[NP] = {
      "V [m/s]",    "#ga [deg]",      "#gb [deg]",      "#gf [deg]",      "#gq [deg]", "h#dt#u [m]",
      "n#dz#u [g]", "#gd#de#u [deg]", "#gd#da#u [deg]", "#gd#dr#u [deg]", "h [m]",     "y [m]"};
  mlp_curve curves[NP][RUN_N];
  mlp_panel panels[NP];
  memset(panels, 0, sizeof panels);
  static const unsigned colour[RUN_N] = {0x1f77b4, 0xd62728};
  static const char *const label[RUN_N] = {"M = 0", "M#d33#u = m"};
  int nc = 0;
  for (int p = 0; p < NP; p++) {
    nc = 0;
    for (int i = 0; i < RUN_N; i++) {
      run *r = &runs[i];
      if (!r->active || !r->t) continue;
      const double *ys[NP] = {r->V,  r->alpha, r->beta, r->phi, r->psi, r->ht,
                              r->nz, r->de,    r->da,   r->dr,  r->h,   r->y};
      curves[p][nc] =
          (mlp_curve){label[i], p == NP - 1 ? r->x : r->t, ys[p], r->ns, colour[i], MLP_SOLID, 2.0};
      nc++;
    }
    panels[p].title = titles[p];
    panels[p].xlabel = p == NP - 1 ? "x [m]" : "t [s]";
    panels[p].ylabel = ylabels[p];
    panels[p].curves = curves[p];
    panels[p].n_curves = nc;
    panels[p].legend = p == 0 ? MLP_LEGEND_TOP_RIGHT : MLP_LEGEND_NONE;
  }
  /* the updraft under the track, over the range the runs flew */
  double xmin, xmax, ymin, ymax;
  track_box(runs, &xmin, &xmax, &ymin, &ymax);
  enum { NG = 81 };
  double *z = malloc(sizeof(double) * NG * NG);
  mlp_field field = {0};
  if (z && m->n_wind > 0) {
    for (int i = 0; i < NG; i++)
      for (int j = 0; j < NG; j++) {
        double r3[3] = {xmin + (xmax - xmin) * i / (NG - 1), ymin + (ymax - ymin) * j / (NG - 1),
                        -1000.0};
        double w[3], g[3][3];
        ml_wind_at(m, r3, w, g);
        z[i * NG + j] = -w[2];
      }
    field = (mlp_field){z, NG, NG, xmin, xmax, ymin, ymax, 0, 0, 0, MLP_PAL_SEQUENTIAL, "U [m/s]"};
    panels[NP - 1].field = &field;
  }
  panels[NP - 1].x_fixed = panels[NP - 1].y_fixed = 1;
  panels[NP - 1].xmin = xmin;
  panels[NP - 1].xmax = xmax;
  panels[NP - 1].ymin = ymin;
  panels[NP - 1].ymax = ymax;
  panels[NP - 1].equal_aspect = 1;
  /* no figure title: the runs are named in the legend, the case in the folder */
  mlp_figure fig = {NULL, 4, 3, panels, NP, 1400, 1900};
  char path[1100];
  snprintf(path, sizeof path, "%s/plots.png", dir);
  ml_error err;
  int rc = app_plot_file(&fig, path, &err) == ML_OK ? 0 : -1;
  if (rc) snprintf(msg, msg_len, "%s", err.msg);
  free(z);
  return rc;
}
#endif

static void print_budget(const run *r) {
  const ml_derived *d = &r->dT;
  printf("  %-3s h_t(T) - h_t(0) = %+8.3f m: drag/aero %+8.3f, microlift %+8.3f, other "
         "apparent-mass terms %+8.3f, moments %+8.3f m\n",
         r->name, r->res.ht_gain_m, d->ht_gain[0], d->ht_gain[1], d->ht_gain[2], d->ht_gain[3]);
  if (d->ht_gain[ML_WORK_ARTEFACT] != 0.0)
    printf("      of the apparent-mass terms, %+8.3f m is the model artefact (the paper model's "
           "omega x (M v_r), which no moment balances)\n",
           d->ht_gain[ML_WORK_ARTEFACT]);
}

/* the optimizer's progress lines, on standard error */
static void print_progress(void *ctx, const char *line) {
  (void)ctx;
  fprintf(stderr, "  %s\n", line);
}

/* The rows a study's point leaves out: those that write files, print, or set what the study
 * decides itself (the runs, the threads). */
static const char *const k_point_omit[] = {
    "--out", "--compare", "--no-compare", "--threads", "--video", "--quiet", NULL};

void app_optimize_defaults(app_optimize_opts *c) {
  memset(c, 0, sizeof *c);
  c->compare = -1;
  c->ratio = NAN;
  c->seed = 1;
  ml_opt_defaults(&c->o);
}

int app_optimize_args(int argc, char **argv, app_optimize_opts *c, app_args *args, int point) {
  app_optimize_defaults(c);
  // clang-format off
  const app_opt all[] = {
      {.name = "--out", .kind = APP_STR, .dst = &c->outdir, .meta = "DIR",
       .help = "output folder: summary.csv, traj_RUN.csv, controls_RUN.csv, plots.png; RUN is "
               "M0 or M",
       .note = "optimize-NAME"},
      {.name = "--nodes", .kind = APP_INT, .dst = &c->o.nodes, .meta = "N",
       .help = "nodes per control", .lo = 3, .hi = ML_LAW_MAX_NODES, .def = "10"},
      {.name = "--compare", .kind = APP_FLAG, .dst = &c->compare, .flag = 1,
       .help = "run with M = 0 and with the scenario's M (default when the scenario's M != 0)"},
      {.name = "--no-compare", .kind = APP_FLAG, .dst = &c->compare, .flag = 0,
       .help = "one run, with the scenario's M (or --M33-over-m)"},
      APP_OPT_M33_RATIO(&c->ratio, " for the M run", "the scenario's"),
      {.name = "--restarts", .kind = APP_INT, .dst = &c->o.restarts, .meta = "K", .lo = 0,
       .hi = 1000, .help = "extra searches from deterministic perturbations", .def = "0"},
      {.name = "--seed", .kind = APP_NUM, .dst = &c->seed, .meta = "S", .lo = 0, .hi = 4e9,
       .help = "seed of those perturbations", .def = "1"},
      {.name = "--no-search", .kind = APP_FLAG, .dst = &c->o.search, .flag = 0,
       .help = "start from the trimmed glide (and the continuation) only"},
      {.name = "--threads", .kind = APP_INT, .dst = &c->o.threads, .meta = "N", .lo = 1, .hi = 16,
       .help = "threads of the gradients' flights", .def = "2"},
      {.name = "--max-evals", .kind = APP_INT, .dst = &c->o.max_evals, .meta = "N", .lo = 1,
       .hi = 1e7, .help = "objective evaluations per local search", .def = "400"},
      {.name = "--central", .kind = APP_FLAG, .dst = &c->o.central, .flag = 1,
       .help = "central differences (default forward)"},
      APP_OPT_SET,
#if ML_WITH_RENDER
      {.name = "--video", .kind = APP_FLAG, .dst = &c->video, .flag = 1,
       .help = "also DIR/compare.mp4: both runs flown side by side (render --compare; one run: "
               "DIR/flight.mp4); needs ffmpeg"},
#endif
      APP_OPT_QUIET(&c->quiet, "no progress lines"),
      APP_OPT_END,
  };
  // clang-format on
  const app_cmd_spec spec = {
      .name = "optimize",
      .usage = "SCENARIO [options]",
      .about = "Maximize the final altitude h(T) over control laws de(t), da(t), dr(t), each a "
               "natural\n"
               "cubic spline through N equally spaced nodes over [0, T] (de only when the goal "
               "keeps the\n"
               "vertical plane), clipped to the control limits, subject to the final conditions "
               "of the\n"
               "scenario's [goal] and to the path constraints |alpha| <= 25, |beta| <= 15, "
               "|theta| <= 60,\n"
               "|phi| <= 60 deg (sampled every 0.05 s). Solver: NLopt SLSQP, exact gradients by\n"
               "tangent-linear flights; seeds (trim, turns, S-turns) and continuation from the "
               "M = 0\n"
               "optimum.\n",
      .opts = all,
      .omit = point ? k_point_omit : NULL,
      .positional = "SCENARIO",
      .example = point ? NULL : "paper-case2", /* a point's comes from its study */
      .epilog =
          point ? NULL
                : "Prints the summary table. Exit status 0 if every run converged, 1 if one did "
                  "not (its\n"
                  "best attempt is still written), 2 for bad usage or input. A controls file "
                  "flies again\n"
                  "with: microlift sim SCENARIO --controls DIR/controls_RUN.csv (plus, for the M0 "
                  "run,\n"
                  "--set aircraft.M33_over_m=0 as its header says).\n",
  };
  int rc = app_parse(&spec, argc, argv, args);
  c->o.seed = (uint64_t)c->seed;
  return rc;
}

/* The runs M0 (M = 0) and M (the scenario's M, or ratio m) of base, as compare asks; 0 or
 * the exit status. */
static int setup_runs(const char *cmd, const ml_model *base, double ratio, int compare,
                      run runs[RUN_N]) {
  ml_error err;
  int rc;
  if (compare < 0) compare = base->has_apparent_mass;
  runs[RUN_M].active = 1;
  runs[RUN_M0].active = compare || !base->has_apparent_mass;
  if (!base->has_apparent_mass) runs[RUN_M].active = 0;
  for (int i = 0; i < RUN_N; i++) {
    run *r = &runs[i];
    if (!r->active) continue;
    r->m = malloc(sizeof *r->m);
    if (!r->m) return 1;
    memcpy(r->m, base, sizeof *base);
    if (i == RUN_M0) {
      ml_aircraft_set_M33(&r->m->ac, 0.0);
      if ((rc = app_report(cmd, ml_model_finish(r->m, &err), &err))) return rc;
      snprintf(r->sets_note, sizeof r->sets_note, " --set aircraft.M33_over_m=0");
    } else if (isfinite(ratio)) {
      snprintf(r->sets_note, sizeof r->sets_note, " --set aircraft.M33_over_m=%.17g", ratio);
    }
    r->M33_kg = r->m->ac.apparent_mass[2][2];
  }
  return 0;
}

/* summary.csv and the summary table, the energy budget, and a line for each run that did
 * not converge; 0 (*all_converged set) or the exit status. */
static int write_summary(const char *cmd, const char *dir, const ml_model *base,
                         const run runs[RUN_N], int *all_converged) {
  ml_error err;
  int rc;
  char path[1100];
  snprintf(path, sizeof path, "%s/summary.csv", dir);
  ml_outfile out;
  if ((rc = app_report(cmd, ml_outfile_open(&out, path, &err), &err))) return rc;
  fprintf(out.f, "run,M33_kg,h0_m,hT_m,gain_m,ht_gain_m,improvement_pct,max_residual,converged,"
                 "evaluations,wall_s,ht_aero_m,ht_microlift_m,ht_apparent_m,ht_moment_m,"
                 "apparent_mass_model,ht_artefact_m\n");
  printf("%s: %s\n", base->name, base->description);
  printf("apparent-mass model: %s\n", ml_apparent_mass_model_name(base->ac.apparent_mass_model));
  printf("run  M33 [kg]   h(0) [m]   h(T) [m]  gain [m]  h_t gain [m]  improv. [%%]  "
         "max resid.  conv  flights  wall [s]\n");
  *all_converged = 1;
  for (int i = 0; i < RUN_N; i++) {
    const run *r = &runs[i];
    if (!r->active) continue;
    double imp = NAN;
    if (i == RUN_M && runs[RUN_M0].active && runs[RUN_M0].res.gain_m != 0.0)
      imp = 100.0 * (r->res.gain_m - runs[RUN_M0].res.gain_m) / fabs(runs[RUN_M0].res.gain_m);
    char imps[32] = "";
    if (isfinite(imp)) snprintf(imps, sizeof imps, "%.3f", imp);
    fprintf(out.f, "%s,%.6g,%.6f,%.6f,%.6f,%.6f,%s,%.3e,%d,%ld,%.3f,%.6f,%.6f,%.6f,%.6f,%s,%.6f\n",
            r->name, r->M33_kg, r->res.h0_m, r->res.hT_m, r->res.gain_m, r->res.ht_gain_m, imps,
            r->res.max_residual, r->res.converged, r->res.evaluations, r->res.wall_s,
            r->dT.ht_gain[0], r->dT.ht_gain[1], r->dT.ht_gain[2], r->dT.ht_gain[3],
            ml_apparent_mass_model_name(base->ac.apparent_mass_model),
            r->dT.ht_gain[ML_WORK_ARTEFACT]);
    printf("%-3s %9.3f %10.3f %10.3f %9.4f %13.4f %12s %11.2e %5d %8ld %9.2f\n", r->name, r->M33_kg,
           r->res.h0_m, r->res.hT_m, r->res.gain_m, r->res.ht_gain_m, isfinite(imp) ? imps : "-",
           r->res.max_residual, r->res.converged, r->res.evaluations, r->res.wall_s);
    if (!r->res.converged) *all_converged = 0;
  }
  for (int i = 0; i < RUN_N; i++)
    if (runs[i].active)
      printf("%-3s gradients: %s; %ld Jacobians, %ld tangent flights\n", runs[i].name,
             runs[i].res.gradient_method, runs[i].res.gradients, runs[i].res.tangent_flights);
  if ((rc = app_report(cmd, ml_outfile_commit(&out, &err), &err))) return rc;
  printf("energy budget at T (docs/model.md section 10, metres of h_t):\n");
  for (int i = 0; i < RUN_N; i++)
    if (runs[i].active) print_budget(&runs[i]);
  for (int i = 0; i < RUN_N; i++)
    if (runs[i].active && !runs[i].res.converged)
      fprintf(stderr, "microlift optimize: run %s: %s (best attempt written to %s)\n", runs[i].name,
              runs[i].res.message, dir);
  return 0;
}

#if ML_WITH_RENDER
/* DIR/compare.mp4: the two runs side by side (the M0 run first), or DIR/flight.mp4 of the one
 * run, in the base model's wind fields; 0 or the exit status (after a message) */
static int write_video(const char *cmd, const char *dir, const ml_model *base,
                       const run runs[RUN_N]) {
  char a[1200], b[1200], mp4[1200], labels[80];
  int two = runs[RUN_M0].active && runs[RUN_M].active;
  int first = runs[RUN_M0].active ? RUN_M0 : RUN_M;
  snprintf(a, sizeof a, "%s/traj_%s.csv", dir, runs[first].name);
  snprintf(b, sizeof b, "%s/traj_%s.csv", dir, runs[RUN_M].name);
  snprintf(mp4, sizeof mp4, "%s/%s.mp4", dir, two ? "compare" : "flight");
  snprintf(labels, sizeof labels, "M = 0,M33 = %.3g kg", runs[RUN_M].M33_kg);
  mlr_recorder_opts ro = mlr_recorder_default_opts();
  ro.video = mp4;
  return app_render_flights(cmd, base, a, two ? b : NULL, two ? labels : NULL, ro) ? 1 : 0;
}
#endif

/* Into the folder dir (made if need be): M = 0 first, then M != 0 continued from its
 * optimum, each run's outputs written; 0 or the exit status. */
static int optimize_runs(const char *cmd, const ml_model *base, const char *scenario,
                         const char *dir, const ml_opt_options *o, int quiet, run runs[RUN_N]) {
  if (mkdir(dir, 0777) != 0 && errno != EEXIST)
    return app_usage_error(cmd, "--out %s: cannot create the folder: %s", dir, strerror(errno));
  const ml_opt_result *warm = NULL;
  ml_error err;
  int rc;
  for (int i = 0; i < RUN_N; i++) {
    run *r = &runs[i];
    if (!r->active) continue;
    if (!quiet)
      fprintf(stderr, "microlift optimize: %s, run %s (M33 = %.4g kg)\n", base->name, r->name,
              r->M33_kg);
    if ((rc = app_report(cmd, ml_optimize(r->m, o, warm, &r->res, &err), &err))) return rc;
    warm = &r->res;
    if ((rc = app_report(cmd, write_outputs(dir, scenario, r, &err), &err))) return rc;
  }
  return 0;
}

int cmd_optimize(int argc, char **argv) {
  const char *cmd = "optimize";
  app_optimize_opts c;
  app_args args;
  int rc = app_optimize_args(argc, argv, &c, &args, 0);
  if (rc) return app_args_end(&args, rc);
  const char *scenario = args.positional;
#if ML_WITH_RENDER
  mlr_recorder_opts vo = mlr_recorder_default_opts();
  vo.video = "compare.mp4";
  if (c.video && (rc = app_frames_check(cmd, &vo))) /* before the search, not after it */
    return app_args_end(&args, rc);
#endif
  ml_opt_options o = c.o;
  if (!c.quiet) o.progress = print_progress;

  run runs[RUN_N];
  memset(runs, 0, sizeof runs);
  runs[RUN_M0].name = "M0";
  runs[RUN_M].name = "M";
  ml_error err;
  ml_model *base = malloc(sizeof *base);
  if (!base) return app_args_end(&args, 1);
  if ((rc = app_load_model(cmd, base, scenario, args.sets, args.n_sets))) goto done;
  if (!base->goal.present) {
    rc = app_usage_error(cmd,
                         "%s: no [goal] section: optimize needs the final conditions and "
                         "the objective",
                         base->source);
    goto done;
  }
  if (isfinite(c.ratio)) {
    ml_aircraft_set_M33(&base->ac, c.ratio * base->ac.mass_kg);
    if ((rc = app_report(cmd, ml_model_finish(base, &err), &err))) goto done;
  }
  if ((rc = setup_runs(cmd, base, c.ratio, c.compare, runs))) goto done;
  char dir[1024];
  if (c.outdir)
    snprintf(dir, sizeof dir, "%s", c.outdir);
  else
    snprintf(dir, sizeof dir, "optimize-%s", base->name);
  if ((rc = optimize_runs(cmd, base, scenario, dir, &o, c.quiet, runs))) goto done;

  int all_converged;
  if ((rc = write_summary(cmd, dir, base, runs, &all_converged))) goto done;
#if ML_WITH_PLOT
  {
    char msg[512];
    if (write_plots(dir, runs, base, msg, sizeof msg) != 0) {
      fprintf(stderr, "microlift optimize: plots: %s\n", msg);
      rc = 1;
      goto done;
    }
  }
#endif
#if ML_WITH_RENDER
  if (c.video && (rc = write_video(cmd, dir, base, runs))) goto done;
#endif
  printf("written: %s/summary.csv, traj_*.csv, controls_*.csv%s\n", dir,
#if ML_WITH_PLOT
         ", plots.png"
#else
         " (no plots: built without ML_WITH_PLOT)"
#endif
  );
  rc = all_converged ? 0 : 1;
done:
  for (int i = 0; i < RUN_N; i++) run_free(&runs[i]);
  free(base);
  return app_args_end(&args, rc);
}
