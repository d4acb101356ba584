/* cmd_uvlm.c: microlift uvlm: the paper's validation of the microlift model (its Fig. 2) with
 * the library's unsteady vortex-lattice solver (src/sim/include/microlift/core/uvlm.h,
 * docs/uvlm.md). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "app.h"

static int write_csv(const ml_uvlm_fig2 *r, ml_outfile *out) {
  fprintf(out->f, "s_chords,t_s,CL_unsteady,CL_steady,CLm_uvlm,CLm_model\n");
  for (int k = 0; k < r->n; k++)
    fprintf(out->f, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", r->s_chords[k], r->t_s[k], r->CL_a[k],
            r->CL_b[k], r->CLm_uvlm[k], r->CLm_model[k]);
  return 0;
}

#if ML_WITH_PLOT
static int write_plot(const char *cmd, const ml_uvlm_fig2_spec *s, const ml_uvlm_fig2 *r,
                      const char *path) {
  /* the microlift panel in hundredths, so that its axis needs no exponent */
  double *h = malloc(5 * (size_t)r->n * sizeof *h);
  if (!h) {
    fprintf(stderr, "microlift %s: out of memory\n", cmd);
    return 1;
  }
  const double *src[5] = {r->CLm_uvlm, r->CLm_model, r->added, r->chordwise, r->lag};
  double lo = 0.0, hi = 0.0;
  for (int c = 0; c < 5; c++)
    for (int k = 0; k < r->n; k++) {
      double v = h[(size_t)c * r->n + k] = 100.0 * src[c][k];
      lo = fmin(lo, v);
      hi = fmax(hi, v);
    }
  mlp_curve lift[2] = {
      {"(a) unsteady, gradient over the wing", r->s_chords, r->CL_a, r->n, mlp_color(0), MLP_SOLID,
       0},
      {"(b) steady, wind at the c.g.", r->s_chords, r->CL_b, r->n, mlp_color(1), MLP_DASHED, 0},
  };
  static const char *const names[5] = {"solver: (a) - (b)", "model", "solver: added mass",
                                       "solver: chordwise gradient", "solver: wake lag"};
  static const mlp_style styles[5] = {MLP_SOLID, MLP_SOLID, MLP_DASHED, MLP_DASHED, MLP_DOTTED};
  mlp_curve clm[5];
  for (int c = 0; c < 5; c++)
    clm[c] = (mlp_curve){names[c],     r->s_chords, h + (size_t)c * r->n, r->n,
                         mlp_color(c), styles[c],   c < 2 ? 2.5 : 0};
  mlp_panel p[2];
  memset(p, 0, sizeof p);
  p[0].title = "Lift coefficient";
  p[0].xlabel = "chords flown s = V t / c";
  p[0].ylabel = "C#dL#u";
  p[0].curves = lift;
  p[0].n_curves = 2;
  p[0].legend = MLP_LEGEND_TOP_LEFT;
  p[1].title = "Microlift coefficient and the solver's parts of it";
  p[1].xlabel = "chords flown s = V t / c";
  p[1].ylabel = "100 C#dLm#u";
  p[1].curves = clm;
  p[1].n_curves = 5;
  /* room under the curves for the legend */
  double span = hi - lo > 0.0 ? hi - lo : 1.0;
  p[1].y_fixed = 1;
  p[1].ymin = lo - 0.75 * span;
  p[1].ymax = hi + 0.1 * span;
  p[1].legend = MLP_LEGEND_BOTTOM_RIGHT;
  char title[256];
  snprintf(title, sizeof title,
           "Vortex-lattice check of the microlift model: AR %g, taper %g, (dU/dx)(c/V) = %g, "
           "c.g. at %g MAC, %d x %d panels",
           s->AR, s->taper, s->gradient, s->xcg, s->nc, s->ns);
  mlp_figure fig = {title, 1, 2, p, 2, 1600, 640};
  int rc = app_write_plot(cmd, &fig, path);
  free(h);
  return rc;
}
#endif

/* The folder of path must be writable before the run starts (exit 2 otherwise). */
static int check_writable(const char *cmd, const char *opt, const char *path) {
  char dir[1024];
  snprintf(dir, sizeof dir, "%s", path);
  char *slash = strrchr(dir, '/');
  if (slash == dir)
    dir[1] = '\0';
  else if (slash)
    *slash = '\0';
  else
    snprintf(dir, sizeof dir, ".");
  if (access(dir, W_OK) != 0)
    return app_usage_error(cmd, "%s %s: cannot write into folder %s", opt, path, dir);
  return 0;
}

/* Run the case of spec s (after the options), print the figures, write the CSV and plot. */
static int run(const char *cmd, ml_uvlm_fig2_spec *sp, double alpha_deg, const char *csv,
               const char *plot) {
  ml_uvlm_fig2_spec s = *sp;
  int rc = 0;
  s.alpha_rad = alpha_deg * M_PI / 180.0;
  if (s.step_chords <= 0.0) s.step_chords = 1.0 / s.nc;

  ml_error err;
  ml_outfile out = {0};
  if (plot && (rc = check_writable(cmd, "--plot", plot))) return rc;
  if (csv && ml_outfile_open(&out, csv, &err)) return app_usage_error(cmd, "%s", err.msg);
  FILE *o = app_summary_stream(csv);

  ml_uvlm_fig2 r;
  ml_status st = ml_uvlm_fig2_run(&s, &r, &err);
  if (st != ML_OK) {
    if (csv) ml_outfile_abort(&out);
    fprintf(stderr, "microlift %s: %s\n", cmd, err.msg);
    return st == ML_EINPUT ? 2 : 1;
  }
  const int e = r.n - 1;
  fprintf(o,
          "wing: AR %g, taper %g, quarter-chord line unswept; %d x %d panels, step %.4g chords, "
          "%d steps\n"
          "flight: alpha %g deg, into (dU/dx)(c/V) = %g; c.g. at %g of the MAC (%.4f c behind "
          "the root leading edge), in the gradient after %.3f chords\n\n",
          s.AR, s.taper, s.nc, s.ns, s.step_chords, e, alpha_deg, s.gradient, s.xcg,
          r.x_cg_m / s.chord_m, r.s_cg_entry);
  fprintf(o, "steady lift slope   C_L_alpha = %.4f per rad\n", r.CL_alpha);
  fprintf(o, "lag factor          chi = (2/pi) C_L_alpha = %.4f\n", r.chi);
  fprintf(o, "model, steady       C_Lm = (pi/2)(dU/dx)(c/V) cos(alpha) = %+.5f\n",
          r.CLm_model_steady);
  fprintf(o, "at %g chords:       C_Lm solver = %+.5f, model = %+.5f\n", r.s_chords[e],
          r.CLm_uvlm_end, r.CLm_model_end);
  fprintf(o, "  solver's C_Lm = chordwise gradient %+.5f + added mass %+.5f + wake lag %+.5f\n",
          r.chordwise[e], r.added[e], r.lag[e]);
  fprintf(o,
          "  model - solver = %+.5f: model - added mass %+.5f, chordwise gradient %+.5f, "
          "wake lag %+.5f\n",
          r.CLm_model_end - r.CLm_uvlm_end, r.CLm_model_end - r.added[e], -r.chordwise[e],
          -r.lag[e]);
  fprintf(o,
          "largest |C_Lm solver - model| / |C_Lm model| after the first chord: %.1f %% "
          "(at %.2f chords)\n",
          100.0 * r.max_rel_diff, r.s_max_rel_diff);
  fprintf(o,
          "  the added-mass part alone against the model: largest %.1f %%, at the end %+.1f %%\n",
          100.0 * r.max_rel_diff_added, 100.0 * (r.added[e] / r.CLm_model_end - 1.0));
  fprintf(o, "model within 6 %% of the solver: %s\n", r.max_rel_diff <= 0.06 ? "yes" : "no");

  if (csv) {
    write_csv(&r, &out);
    if (ml_outfile_commit(&out, &err)) {
      fprintf(stderr, "microlift %s: %s\n", cmd, err.msg);
      rc = 1;
    }
  }
#if ML_WITH_PLOT
  if (!rc && plot) rc = write_plot(cmd, &s, &r, plot);
#endif
  ml_uvlm_fig2_free(&r);
  return rc;
}

int cmd_uvlm(int argc, char **argv) {
  const char *cmd = "uvlm";
  ml_uvlm_fig2_spec s;
  ml_uvlm_fig2_defaults(&s);
  const char *csv = NULL, *plot = NULL;
  double alpha_deg = 0.0;
  // clang-format off
  const app_opt opts[] = {
      APP_OPT_CSV(&csv,
                  "s_chords,t_s,CL_unsteady,CL_steady,CLm_uvlm,CLm_model per step (t_s for the "
                  "ash26e's mean chord 0.65 m at 10 m/s; '-': standard output)"),
      {.name = "--AR", .kind = APP_NUM, .dst = &s.AR, .meta = "R", .lo = 1, .hi = 100,
       .help = "aspect ratio b^2/S", .note = "27.59, the paper's wing"},
      {.name = "--taper", .kind = APP_NUM, .dst = &s.taper, .meta = "T", .lo = 0.05, .hi = 2,
       .help = "tip chord / root chord", .note = "0.54"},
      {.name = "--gradient", .kind = APP_NUM, .dst = &s.gradient, .meta = "G", .lo = -0.1,
       .hi = 0.1, .help = "(dU/dx)(c/V), c = S/b", .note = "0.005"},
      {.name = "--chords", .kind = APP_NUM, .dst = &s.chords, .meta = "S", .lo = 0.1, .hi = 1000,
       .help = "distance flown, mean chords", .note = "30"},
      {.name = "--alpha", .kind = APP_NUM, .dst = &alpha_deg, .meta = "DEG", .unit = "deg",
       .lo = -20, .hi = 20, .help = "angle of attack before the gradient", .def = "0"},
      {.name = "--nc", .kind = APP_INT, .dst = &s.nc, .meta = "N", .lo = 1, .hi = 64,
       .help = "chordwise panels", .note = "12"},
      {.name = "--ns", .kind = APP_INT, .dst = &s.ns, .meta = "N", .lo = 2, .hi = 400,
       .help = "spanwise panels, even, cosine-spaced", .note = "24"},
      {.name = "--step-chords", .kind = APP_NUM, .dst = &s.step_chords, .meta = "D", .lo = 1e-3,
       .hi = 2, .help = "time step, chords flown", .note = "1/NC: a step flies one panel"},
      {.name = "--xcg", .kind = APP_NUM, .dst = &s.xcg, .meta = "F", .lo = -1, .hi = 2,
       .help = "c.g. as a fraction of the mean aerodynamic chord", .note = "0.25"},
      APP_OPT_PLOT(&plot, "the two lift coefficients, and the two C_Lm with the solver's "
                   "parts, against chords flown") APP_OPT_END,
  };
  // clang-format on
  const app_cmd_spec spec = {
      .name = cmd,
      .usage = "[options]",
      .about =
          "A flat tapered wing (quarter-chord line unswept) flies at constant speed out of calm\n"
          "air into a vertical wind whose updraft grows linearly along its path. The unsteady\n"
          "vortex-lattice solver (docs/uvlm.md) computes its lift (a) with every panel in the\n"
          "wind at its own place (the gradient in the boundary condition, unsteady Bernoulli)\n"
          "and (b) as steady solutions in the wind at the c.g.; C_Lm = C_L(a) - C_L(b) is the\n"
          "solver's microlift. The model (G' = (chi V/c)(dU/dx - G), chi = (2/pi) C_L_alpha of\n"
          "this solver, M33 = rho (pi/4) S c) gives C_Lm,model for the same flight. Prints\n"
          "C_L_alpha, chi, both C_Lm, the split of the solver's C_Lm into chordwise gradient,\n"
          "added mass and wake lag, and the largest relative difference after the first chord.\n",
      .opts = opts,
  };
  app_args args;
  int rc = app_parse(&spec, argc, argv, &args);
  if (rc) return app_args_end(&args, rc);
  app_args_end(&args, 0);
  if (s.ns % 2) return app_usage_error(cmd, "--ns %d: expected an even number", s.ns);
  return run(cmd, &s, alpha_deg, csv, plot);
}
