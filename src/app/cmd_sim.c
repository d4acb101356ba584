/* cmd_sim.c: microlift sim SCENARIO: run the scenario with given control laws. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "app.h"

typedef struct sim_opts {
  const char *controls, *csv;
  double every, duration, step;
} sim_opts;

/* What the trajectory loop keeps: the CSV rows and the summary's extremes. */
typedef struct sim_run {
  FILE *csv;
  long every_steps, n_steps, k; /* k: steps done at the current call */
  ml_derived d0, d;
  double max_clm, max_nz, min_nz;
  int row_written;     /* the row of step k is in the CSV */
  long progress_every; /* > 0: a progress line on the terminal every this many steps */
} sim_run;

static void sim_each(const ml_model *m, const ml_state *s, void *ud) {
  sim_run *r = ud;
  ml_derive(m, s, &r->d);
  if (r->k == 0) {
    r->d0 = r->d;
    r->max_clm = r->d.CLm;
    r->max_nz = r->min_nz = r->d.nz;
  }
  if (fabs(r->d.CLm) > fabs(r->max_clm)) r->max_clm = r->d.CLm;
  r->max_nz = fmax(r->max_nz, r->d.nz);
  r->min_nz = fmin(r->min_nz, r->d.nz);
  r->row_written = r->csv && (r->k % r->every_steps == 0 || r->k == r->n_steps);
  if (r->row_written) ml_csv_row(r->csv, m, s, &r->d);
  r->k++;
  if (r->progress_every > 0 && r->k % r->progress_every == 0)
    fprintf(stderr, "\rmicrolift sim: t = %.1f of %.0f s (%ld%%) ", s->t, m->duration_s,
            100 * r->k / r->n_steps);
}

/* A run of many steps shows its progress when standard error is a terminal: every 1 % of
 * the steps (a count, not a clock, so what is printed does not depend on the machine). */
enum { PROGRESS_MIN_STEPS = 200000 };

static void progress_start(sim_run *r) {
  if (r->n_steps >= PROGRESS_MIN_STEPS && isatty(STDERR_FILENO))
    r->progress_every = r->n_steps / 100;
}

static void progress_end(const sim_run *r) {
  if (r->progress_every > 0) fprintf(stderr, "\r\033[K");
}

static void print_summary(FILE *o, const ml_model *m, const ml_state *s, const sim_run *r,
                          const char *end_reason) {
  const double r2d = 180.0 / M_PI;
  const ml_derived *d0 = &r->d0, *d = &r->d;
  fprintf(o, "scenario %s (%s): %s at t = %.2f s\n", m->name, m->source, end_reason, s->t);
  fprintf(o, "apparent-mass model %s, M33 = %.3g kg\n",
          ml_apparent_mass_model_name(m->ac.apparent_mass_model), m->ac.apparent_mass[2][2]);
  fprintf(o, "                 start        end\n");
  fprintf(o, "  V  [m/s]   %10.3f %10.3f\n", d0->V, d->V);
  fprintf(o, "  h  [m]     %10.3f %10.3f\n", d0->h, d->h);
  fprintf(o, "  h_t [m]    %10.3f %10.3f   (change %+.3f m)\n", d0->ht, d->ht, d->ht - d0->ht);
  fprintf(o, "  alpha [deg]%10.3f %10.3f\n", d0->alpha * r2d, d->alpha * r2d);
  fprintf(o, "  x [m]      %10.1f %10.1f\n", m->init.x_m, s->x.r[0]);
  fprintf(o, "  y [m]      %10.1f %10.1f\n", m->init.y_m, s->x.r[1]);
  fprintf(o, "  max |C_Lm| %10.4f   n_z range %.3f .. %.3f g\n", r->max_clm, r->min_nz, r->max_nz);
  fprintf(o,
          "  h_t from microlift %+.3f m, apparent-mass terms %+.3f m, aerodynamic force %+.3f m\n",
          d->ht_gain[1], d->ht_gain[2], d->ht_gain[0]);
  ml_score sc;
  ml_flight_score(m, d0, d, s->t, &sc);
  fprintf(o,
          "  score %+.3f m against a still-air glide: air %+.3f, microlift %+.3f, flow %+.3f, "
          "drag %+.3f m\n",
          sc.score, sc.air, sc.microlift, sc.flow, sc.drag);
  if (m->ac.apparent_mass_model == ML_AMM_PAPER)
    fprintf(o, "  model artefact %+.3f m (the paper model's omega x (M v_r)), not in the score\n",
            sc.artefact);
  if (sc.outside > 0.05)
    fprintf(o, "  warning: %+.3f m of h_t gained outside the aerodynamic data\n", sc.outside);
  if (!m->ac.damping) fprintf(o, "  warning: %s\n", ml_damping_off_note);
}

int cmd_sim(int argc, char **argv) {
  const char *cmd = "sim";
  sim_opts so = {NULL, NULL, 0.05, NAN, NAN};
  // clang-format off
  const app_opt opts[] = {
      {.name = "--controls", .kind = APP_STR, .dst = &so.controls, .meta = "FILE",
       .help = "control law: CSV t_s,de_deg,da_deg,dr_deg (absolute deflections, deg), linear "
               "in time, or, after a line '# law = spline-nodes' (as optimize writes), the "
               "natural cubic spline through those nodes",
       .note = "hold the initial (trimmed) controls"},
      APP_OPT_CSV(&so.csv, "write the trajectory CSV to OUT ('-' for standard output)"),
      APP_OPT_EVERY(&so.every),
      APP_OPT_DURATION(&so.duration),
      {.name = "--step", .kind = APP_NUM, .dst = &so.step, .meta = "S", .unit = "s",
       .help = "RK4 step", .lo = 1e-6, .hi = 0.05, .note = "the scenario's step_s, 0.005"},
      APP_OPT_SET,
      APP_OPT_END,
  };
  // clang-format on
  const app_cmd_spec spec = {
      .name = cmd,
      .usage = "SCENARIO [options]",
      .about = "Run SCENARIO (a built-in name or an .ini path) on the fixed step, headless.\n",
      .opts = opts,
      .positional = "SCENARIO",
      .epilog = "Without --csv, prints a summary table. Ends at the duration, on ground contact\n"
                "(h <= 0), or on a non-finite state (exit 1).\n",
  };
  app_args args;
  int rc = app_parse(&spec, argc, argv, &args);
  if (rc) return app_args_end(&args, rc);
  const char *scenario = args.positional ? args.positional : ML_DEFAULT_SCENARIO;

  ml_model *m = malloc(sizeof *m);
  ml_control_table tab = {0};
  ml_outfile out = {0};
  sim_run run = {0};
  ml_error err;
  if (!m) return app_args_end(&args, 1);
  if ((rc = app_load_model(cmd, m, scenario, args.sets, args.n_sets))) goto done;
  if (so.step > 0) m->step_s = so.step;
  if (so.duration > 0) m->duration_s = so.duration;
  if ((rc = app_every_steps(cmd, so.every, m->step_s, &run.every_steps))) goto done;
  if (so.controls && (rc = app_report(cmd, ml_control_table_load(&tab, so.controls, &err), &err)))
    goto done;
  if (so.csv) {
    ml_status st = ml_outfile_open(&out, so.csv, &err);
    if (st != ML_OK) {
      rc = app_report(cmd, st, &err);
      goto done;
    }
    run.csv = out.f;
    ml_csv_header(out.f, m);
  }
  run.n_steps = lround(m->duration_s / m->step_s);
  progress_start(&run);
  ml_control_source src = so.controls ? ml_control_table_source(&tab) : (ml_control_source){0};
  ml_state s;
  ml_step_result res = ml_fly(m, &src, &s, sim_each, &run, &err);
  progress_end(&run);
  if (run.k == 0) { /* the start failed: no state was flown */
    rc = app_report(cmd, ML_EINPUT, &err);
    goto done;
  }
  if (res == ML_STEP_NONFINITE) {
    fprintf(stderr,
            "microlift sim: %s: the state became non-finite at t = %.3f s (step %ld): "
            "v = (%g, %g, %g) m/s, omega = (%g, %g, %g) rad/s, r = (%g, %g, %g) m\n",
            m->source, s.t, run.k - 1, s.x.v[0], s.x.v[1], s.x.v[2], s.x.omega[0], s.x.omega[1],
            s.x.omega[2], s.x.r[0], s.x.r[1], s.x.r[2]);
    rc = 1;
    goto done;
  }
  /* the last state of a flight cut short on the ground is always a row */
  if (run.csv && res == ML_STEP_GROUND && !run.row_written) ml_csv_row(run.csv, m, &s, &run.d);
  if (run.csv) {
    run.csv = NULL;
    if ((rc = ml_outfile_commit(&out, &err))) {
      rc = app_report(cmd, ML_ERUNTIME, &err);
      goto done;
    }
  }
  print_summary(app_summary_stream(so.csv), m, &s, &run,
                res == ML_STEP_GROUND ? "ground contact" : "end of scenario");
done:
  if (run.csv) ml_outfile_abort(&out);
  ml_control_table_free(&tab);
  free(m);
  return app_args_end(&args, rc);
}

int cmd_scenarios(int argc, char **argv) {
  const app_opt opts[] = {APP_OPT_END};
  const app_cmd_spec spec = {.name = "scenarios",
                             .usage = "",
                             .opts = opts,
                             .about = "List the built-in scenarios, the default first.\n"};
  app_args args;
  int rc = app_parse(&spec, argc, argv, &args);
  if (rc) return app_args_end(&args, rc);
  const char *const *names = ml_builtin_scenario_names();
  ml_model *m = malloc(sizeof *m);
  if (!m) return app_args_end(&args, 1);
  for (int i = 0; names[i]; i++) {
    ml_error err;
    if (ml_model_load(m, names[i], NULL, 0, &err) == ML_OK)
      printf("%-18s %s%s\n", names[i], m->description, i == 0 ? " (default)" : "");
    else
      printf("%-18s (broken: %s)\n", names[i], err.msg);
  }
  free(m);
  return app_args_end(&args, 0);
}

/* Copy a file to standard output; 0, or 2 after a message. */
static int print_file(const char *cmd, const char *path) {
  FILE *f = fopen(path, "r");
  if (!f) return app_usage_error(cmd, "%s: cannot open: %s", path, strerror(errno));
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, f)) > 0) fwrite(buf, 1, n, stdout);
  fclose(f);
  return 0;
}

int cmd_show(int argc, char **argv) {
  const char *cmd = "show";
  const app_opt opts[] = {APP_OPT_END};
  const app_cmd_spec spec = {
      .name = cmd,
      .usage = "SCENARIO",
      .opts = opts,
      .positional = "SCENARIO",
      .about = "Print SCENARIO: a built-in one's text, or an .ini file once it has loaded.\n"};
  app_args args;
  int rc = app_parse(&spec, argc, argv, &args);
  if (rc) return app_args_end(&args, rc);
  const char *name = args.positional;
  if (!name) return app_args_end(&args, app_usage_error(cmd, "usage: microlift show SCENARIO"));
  const char *text = ml_builtin_text(name);
  if (text && !strchr(name, '/')) {
    fputs(text, stdout);
    return app_args_end(&args, 0);
  }
  ml_model *m = malloc(sizeof *m);
  if (!m) return app_args_end(&args, 1);
  rc = app_load_model(cmd, m, name, NULL, 0);
  double chi = m->chi, uvlm_cla = m->chi_uvlm_CL_alpha;
  free(m);
  if (!rc) rc = print_file(cmd, name);
  if (!rc && uvlm_cla > 0.0)
    printf("; chi = uvlm: %.4f = (2/pi) C_L_alpha, C_L_alpha = %.4f per rad of the planform "
           "(vortex-lattice solver)\n",
           chi, uvlm_cla);
  return app_args_end(&args, rc);
}
