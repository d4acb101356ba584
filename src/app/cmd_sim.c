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

/* The lesson's verdict of a flight of a lesson scenario (headless: a control law flies it). */
static void print_lesson(FILE *o, const ml_session *ss) {
  const ml_lesson *l = &ss->lesson;
  int pass = ml_session_verdict(ss);
  char val[32] = "none"; /* no value (a reversal not flown): no "nan" */
  if (isfinite(ss->lr.value)) snprintf(val, sizeof val, "%+.4g", ss->lr.value);
  fprintf(o, "  lesson %d (%s): %s %s %s, pass %s %g: %s (%.2f s outside the data)\n", l->order,
          l->title, ml_lesson_measure_words(l->measure), val, ml_lesson_measure_unit(l->measure),
          l->at_least ? ">=" : "<=", l->threshold, pass == 1 ? "passed" : "not passed",
          ss->st.outside_s);
}

static void print_summary(FILE *o, const ml_session *ss) {
  const double r2d = 180.0 / M_PI;
  const ml_model *m = ss->model;
  const ml_state *s = &ss->s;
  const ml_derived *d0 = &ss->d0, *d = &ss->d;
  fprintf(o, "scenario %s (%s): %s at t = %.2f s\n", m->name, m->source, ml_end_name(ss->ended),
          s->t);
  fprintf(o, "apparent-mass model %s, M33 = %.3g kg\n",
          ml_apparent_mass_model_name(m->ac.apparent_mass_model), m->ac.apparent_mass[2][2]);
  fprintf(o, "                 start        end\n");
  fprintf(o, "  V  [m/s]   %10.3f %10.3f\n", d0->V, d->V);
  fprintf(o, "  h  [m]     %10.3f %10.3f\n", d0->h, d->h);
  fprintf(o, "  h_t [m]    %10.3f %10.3f   (change %+.3f m)\n", d0->ht, d->ht, d->ht - d0->ht);
  fprintf(o, "  alpha [deg]%10.3f %10.3f\n", d0->alpha * r2d, d->alpha * r2d);
  fprintf(o, "  x [m]      %10.1f %10.1f\n", m->init.x_m, s->x.r[0]);
  fprintf(o, "  y [m]      %10.1f %10.1f\n", m->init.y_m, s->x.r[1]);
  fprintf(o, "  max |C_Lm| %10.4f   n_z range %.3f .. %.3f g\n", ss->st.max_clm, ss->st.min_nz,
          ss->st.max_nz);
  fprintf(o,
          "  h_t from microlift %+.3f m, apparent-mass terms %+.3f m, aerodynamic force %+.3f m\n",
          d->ht_gain[1], d->ht_gain[2], d->ht_gain[0]);
  ml_score sc;
  ml_session_score(ss, &sc);
  fprintf(
      o,
      "  score %+.3f m against the best still-air glide: air %+.3f, microlift %+.3f, flow %+.3f, "
      "drag %+.3f m\n",
      sc.score, sc.air, sc.microlift, sc.flow, sc.drag);
  if (m->ac.apparent_mass_model == ML_AMM_PAPER)
    fprintf(o, "  model artefact %+.3f m (the paper model's omega x (M v_r)), not in the score\n",
            sc.artefact);
  if (sc.outside > 0.05)
    fprintf(o, "  warning: %+.3f m of h_t gained outside the aerodynamic data\n", sc.outside);
  if (!m->ac.damping) fprintf(o, "  warning: %s\n", ml_damping_off_note);
  if (ss->lesson.present) print_lesson(o, ss);
}

/* A run of many steps shows its progress when standard error is a terminal: every 1 % of
 * the steps (a count, not a clock, so what is printed does not depend on the machine). */
enum { PROGRESS_MIN_STEPS = 200000 };

/* Fly the session to its end, a CSV row every every_steps steps and at the end (the last
 * finite state). */
static void sim_fly(ml_session *ss, FILE *csv, long every_steps) {
  if (csv) ml_csv_row(csv, ss->model, &ss->s, &ss->d);
  long n_steps = lround(ss->model->duration_s / ss->model->step_s);
  long progress_every = n_steps >= PROGRESS_MIN_STEPS && isatty(STDERR_FILENO) ? n_steps / 100 : 0;
  ml_end why = ML_END_NONE;
  while (why == ML_END_NONE) {
    why = ml_session_step(ss);
    if (csv && why != ML_END_NONFINITE && (ss->s.steps % every_steps == 0 || why != ML_END_NONE))
      ml_csv_row(csv, ss->model, &ss->s, &ss->d);
    if (progress_every > 0 && ss->s.steps % progress_every == 0)
      fprintf(stderr, "\rmicrolift sim: t = %.1f of %.0f s (%ld%%) ", ss->s.t,
              ss->model->duration_s, (long)(100 * ss->s.steps / n_steps));
  }
  if (progress_every > 0) fprintf(stderr, "\r\033[K");
}

/* sim's options into so and args; what app_parse returns. */
static int sim_args(int argc, char **argv, sim_opts *so, app_args *args) {
  // clang-format off
  const app_opt opts[] = {
      {.name = "--controls", .kind = APP_STR, .dst = &so->controls, .meta = "FILE",
       .help = "control law: CSV t_s,de_deg,da_deg,dr_deg (absolute deflections, deg), linear "
               "in time, or, after a line '# law = spline-nodes' (as optimize writes), the "
               "natural cubic spline through those nodes",
       .note = "hold the initial (trimmed) controls"},
      APP_OPT_CSV(&so->csv, "write the trajectory CSV to OUT ('-' for standard output)"),
      APP_OPT_EVERY(&so->every),
      APP_OPT_DURATION(&so->duration),
      {.name = "--step", .kind = APP_NUM, .dst = &so->step, .meta = "S", .unit = "s",
       .help = "RK4 step", .lo = ML_STEP_MIN_S, .hi = ML_STEP_MAX_S, .note = "the scenario's step_s, 0.005"},
      APP_OPT_SET,
      APP_OPT_END,
  };
  // clang-format on
  const app_cmd_spec spec = {
      .name = "sim",
      .usage = "SCENARIO [options]",
      .about = "Run SCENARIO (a built-in name or an .ini path) on the fixed step, headless.\n",
      .opts = opts,
      .positional = "SCENARIO",
      .epilog = "Without --csv, prints a summary table (with the lesson's verdict for a lesson).\n"
                "Ends at the duration, on ground contact (h <= 0), or, as a run-time failure\n"
                "(exit 1, no CSV), on a non-finite state or above the airframe's 80 m/s.\n",
  };
  return app_parse(&spec, argc, argv, args);
}

int cmd_sim(int argc, char **argv) {
  const char *cmd = "sim";
  sim_opts so = {NULL, NULL, 0.05, NAN, NAN};
  app_args args;
  int rc = sim_args(argc, argv, &so, &args);
  if (rc) return app_args_end(&args, rc);
  const char *scenario = args.positional ? args.positional : ML_DEFAULT_SCENARIO;

  ml_session *ss = malloc(sizeof *ss);
  ml_control_table tab = {0};
  ml_outfile out = {0};
  FILE *csv = NULL;
  long every_steps = 1;
  ml_error err;
  if (!ss) return app_args_end(&args, 1);
  if ((rc = app_report(cmd, ml_session_open(ss, scenario, args.sets, args.n_sets, &err), &err))) {
    free(ss);
    return app_args_end(&args, rc);
  }
  ml_model *m = ss->owned;
  app_warn_model(cmd, m);
  if (so.step > 0) m->step_s = so.step;
  if (so.duration > 0) m->duration_s = so.duration;
  if ((rc = app_every_steps(cmd, so.every, m->step_s, &every_steps))) goto done;
  if (so.controls && (rc = app_report(cmd, ml_control_table_load(&tab, so.controls, &err), &err)))
    goto done;
  if (so.controls) ss->src = ml_control_table_source(&tab);
  /* the start's own status: a scenario that cannot start is its input's fault or a run-time
   * failure, as ml_state_init says */
  if ((rc = app_report(cmd, ml_session_start(ss, &err), &err))) goto done;
  if (so.csv) {
    ml_status st = ml_outfile_open(&out, so.csv, &err);
    if (st != ML_OK) {
      rc = app_report(cmd, st, &err);
      goto done;
    }
    csv = out.f;
    ml_csv_header(out.f, m);
  }
  sim_fly(ss, csv, every_steps);
  if ((rc = ml_end_status(ss->ended) ? 1 : 0)) { /* a failed flight leaves no CSV */
    print_summary(app_summary_stream(so.csv), ss);
    fprintf(stderr, "microlift sim: %s: %s\n", m->source, ss->end_msg);
    goto done;
  }
  if (csv) {
    csv = NULL;
    if ((rc = ml_outfile_commit(&out, &err))) {
      rc = app_report(cmd, (ml_status)rc, &err);
      goto done;
    }
  }
  print_summary(app_summary_stream(so.csv), ss);
done:
  if (csv) ml_outfile_abort(&out);
  ml_control_table_free(&tab);
  ml_session_close(ss);
  free(ss);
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
  if (ml_file_is_name(ML_FILE_SCENARIO, name)) {
    ml_file_text f;
    ml_error err;
    rc = app_report(cmd, ml_file_read(&f, ML_FILE_SCENARIO, name, NULL, &err), &err);
    if (!rc) fputs(f.text, stdout);
    ml_file_text_free(&f);
    return app_args_end(&args, rc);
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
