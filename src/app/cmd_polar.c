/* cmd_polar.c: microlift polar: drag polars and steady-glide hodographs with a constant
 * microlift coefficient, for several aspect ratios (docs/model.md section 8, the paper's Fig. 4).
 * */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"

typedef struct polar_run {
  app_values ar, clm;
  ml_polar_best *best; /* n_ar x n_clm */
  ml_polar_best *base; /* n_ar: C_Lm = 0 */
} polar_run;

static int write_csv(const char *cmd, const ml_aircraft *ac, const polar_run *r, double W, double S,
                     double h, double step_deg, const char *path) {
  ml_outfile out = {0};
  ml_error err;
  int rc = app_report(cmd, ml_outfile_open(&out, path, &err), &err);
  if (rc) return rc;
  fprintf(out.f, "AR,CLm,alpha_deg,CL,CD,efficiency,V_mps,sink_mps\n");
  const double a_max = ml_aero_alpha_max(&ac->aero);
  int n = (int)floor(2.0 * a_max / step_deg + 1e-9);
  for (int a = 0; a < r->ar.n; a++)
    for (int c = 0; c < r->clm.n; c++) {
      ml_polar_spec sp = {W, S, r->ar.v[a], r->clm.v[c], h};
      for (int i = 0; i <= n; i++) {
        double al = -a_max + i * step_deg;
        ml_polar_point q;
        if (ml_polar_eval(ac, &sp, al * M_PI / 180.0, &q) != 0) continue;
        fprintf(out.f, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", sp.AR_N, sp.CLm, al,
                q.CL, q.CD, q.efficiency, q.V, q.sink);
      }
    }
  return app_report(cmd, ml_outfile_commit(&out, &err), &err);
}

#if ML_WITH_PLOT
/* The two panels: the polar (its n curves first in cv, up to C_D cd_hi and C_L cl_hi) and the
 * hodograph (the next n, up to horizontal speed v_hi and sink rate sink_hi). */
static void set_panels(mlp_panel panels[2], mlp_curve *cv, int n, double cd_hi, double cl_hi,
                       double v_hi, double sink_hi) {
  memset(panels, 0, 2 * sizeof panels[0]);
  panels[0].title = "Polar (dots: maximum efficiency)";
  panels[0].xlabel = "drag coefficient C#dD#u";
  panels[0].ylabel = "lift coefficient C#dL#u + C#dLm#u";
  panels[0].curves = cv;
  panels[0].n_curves = n;
  panels[0].x_fixed = panels[0].y_fixed = 1;
  panels[0].xmin = 0.0;
  panels[0].xmax = cd_hi;
  panels[0].ymin = 0.0;
  panels[0].ymax = cl_hi;
  panels[0].legend = MLP_LEGEND_BOTTOM_RIGHT;
  panels[1].title = "Hodograph of the steady glide (dots: maximum efficiency)";
  panels[1].xlabel = "horizontal speed [m/s]";
  panels[1].ylabel = "vertical speed dh/dt = -sink rate [m/s]";
  panels[1].curves = cv + n;
  panels[1].n_curves = n;
  panels[1].x_fixed = panels[1].y_fixed = 1;
  panels[1].xmin = 0.0;
  panels[1].xmax = v_hi;
  panels[1].ymin = -sink_hi;
  panels[1].ymax = 0.0;
  panels[1].legend = MLP_LEGEND_NONE;
}

/* The points of maximum efficiency (mark: CD, C_L total, V_horiz, -sink of each curve k), one
 * marker set per AR in each panel, into mx (4 x n_curves) and the curves after each panel's
 * polars in cv. */
static void marker_curves(const polar_run *r, const double *mark, double *mx, mlp_curve *cv) {
  int n_curves = r->ar.n * r->clm.n;
  for (int a = 0; a < r->ar.n; a++) {
    double *px = mx + 4 * (size_t)a * r->clm.n, *py = px + r->clm.n, *hx = py + r->clm.n,
           *hy = hx + r->clm.n;
    for (int c = 0; c < r->clm.n; c++) {
      int k = a * r->clm.n + c;
      px[c] = mark[4 * k + 0];
      py[c] = mark[4 * k + 1];
      hx[c] = mark[4 * k + 2];
      hy[c] = mark[4 * k + 3];
    }
    unsigned rgb = mlp_color_family(a, 0, 2);
    cv[n_curves + a] = (mlp_curve){NULL, px, py, r->clm.n, rgb, MLP_POINTS, 0};
    cv[2 * n_curves + r->ar.n + a] = (mlp_curve){NULL, hx, hy, r->clm.n, rgb, MLP_POINTS, 0};
  }
}

static int write_plot(const char *cmd, const ml_aircraft *ac, const polar_run *r, double W,
                      double S, double h, double step_deg, const char *path) {
  int n_curves = r->ar.n * r->clm.n;
  if (n_curves + r->ar.n > 64) {
    fprintf(stderr, "microlift %s: --plot: %d curves is too many for one plot (at most 60)\n", cmd,
            n_curves);
    return 1;
  }
  const double a_max = ml_aero_alpha_max(&ac->aero);
  int n = (int)floor(2.0 * a_max / step_deg + 1e-9) + 1;
  size_t np = (size_t)n_curves * (size_t)n;
  double *buf = malloc(4 * np * sizeof *buf);
  double *mark = malloc(4 * (size_t)n_curves * sizeof *mark);
  mlp_curve *cv = calloc(2 * ((size_t)n_curves + (size_t)r->ar.n), sizeof *cv);
  char(*labels)[48] = calloc((size_t)n_curves, sizeof *labels);
  int rc = 1;
  if (!buf || !mark || !cv || !labels) {
    fprintf(stderr, "microlift %s: out of memory\n", cmd);
    goto done;
  }
  double *cd = buf, *clt = buf + np, *vh = buf + 2 * np, *vz = buf + 3 * np;
  double v_max = 0.0, sink_max = 0.0, cd_max = 0.0, cl_max = 0.0;
  for (int a = 0; a < r->ar.n; a++)
    for (int c = 0; c < r->clm.n; c++) {
      int k = a * r->clm.n + c;
      ml_polar_spec sp = {W, S, r->ar.v[a], r->clm.v[c], h};
      for (int i = 0; i < n; i++) {
        size_t j = (size_t)k * n + i;
        ml_polar_point q;
        int ok = ml_polar_eval(ac, &sp, (-a_max + i * step_deg) * M_PI / 180.0, &q) == 0;
        /* the polar where there is lift (the hodograph: where there is a glide) */
        cd[j] = q.CL + sp.CLm >= 0.0 ? q.CD : NAN;
        clt[j] = q.CL + sp.CLm;
        vh[j] = ok ? q.V_horiz : NAN;
        vz[j] = ok ? -q.sink : NAN;
      }
      const ml_polar_best *b = &r->best[k];
      mark[4 * k + 0] = b->max_eff.CD;
      mark[4 * k + 1] = b->max_eff.CL + sp.CLm;
      mark[4 * k + 2] = b->max_eff.V_horiz;
      mark[4 * k + 3] = -b->max_eff.sink;
      v_max = fmax(v_max, b->max_eff.V_horiz);
      sink_max = fmax(sink_max, b->min_sink.sink);
      cd_max = fmax(cd_max, b->max_eff.CD);
      cl_max = fmax(cl_max, b->max_eff.CL + sp.CLm);
      /* the legend names the ends of each family; the curves between are in between */
      if (c == 0 || c == r->clm.n - 1)
        snprintf(labels[k], sizeof labels[k], "AR %g, C#dLm#u = %g", sp.AR_N, sp.CLm);
      unsigned rgb = mlp_color_family(a, c, r->clm.n);
      mlp_curve *p0 = &cv[k], *p1 = &cv[n_curves + r->ar.n + k];
      *p0 = (mlp_curve){labels[k], cd + (size_t)k * n, clt + (size_t)k * n, n, rgb, MLP_SOLID, 0};
      *p1 = (mlp_curve){labels[k], vh + (size_t)k * n, vz + (size_t)k * n, n, rgb, MLP_SOLID, 0};
    }
  /* the points of maximum efficiency, one marker set per AR */
  double *mx = malloc(4 * (size_t)n_curves * sizeof *mx);
  if (!mx) goto done;
  marker_curves(r, mark, mx, cv);
  /* the useful part of the polar: drag up to a few times that of the best glide */
  double cd_hi = 6.0 * cd_max, cl_hi = cl_max;
  for (size_t j = 0; j < np; j++)
    if (isfinite(cd[j]) && cd[j] <= cd_hi && clt[j] > cl_hi) cl_hi = clt[j];
  mlp_panel panels[2];
  set_panels(panels, cv, n_curves + r->ar.n, cd_hi, 1.05 * cl_hi, 2.5 * v_max, 4.0 * sink_max);
  char title[200];
  snprintf(title, sizeof title,
           "Polars with microlift: W = %g N, S = %g m#u2#d, h = %g m, Oswald e = %.3f "
           "(lighter: larger C#dLm#u)",
           W, S, h, ml_polar_oswald(ac));
  mlp_figure fig = {title, 1, 2, panels, 2, 1600, 720};
  rc = app_write_plot(cmd, &fig, path);
  free(mx);
done:
  free(buf);
  free(mark);
  free(cv);
  free(labels);
  return rc;
}
#endif

typedef struct polar_opts {
  double W, S, h, step; /* N, m^2, m, deg */
  const char *csv, *plot, *aircraft;
} polar_opts;

/* The options of polar, from its table (and --help), into o and the value lists of r;
 * returns what app_parse returns. */
static int polar_args(int argc, char **argv, polar_opts *o, polar_run *r, app_args *args) {
  // clang-format off
  const app_opt opts[] = {
      {.name = "--W", .kind = APP_NUM, .dst = &o->W, .meta = "N", .unit = "N", .help = "weight",
       .lo = 1e-3, .hi = 1e7, .def = "1000"},
      {.name = "--S", .kind = APP_NUM, .dst = &o->S, .meta = "M2", .unit = "m^2",
       .help = "wing area", .lo = 1e-3, .hi = 1e4, .def = "10"},
      {.name = "--AR", .kind = APP_LIST, .dst = &r->ar, .meta = "LIST",
       .help = "aspect ratios AR_N", .lo = 0.5, .hi = 200, .def = "5,10,15"},
      {.name = "--CLm", .kind = APP_LIST, .dst = &r->clm, .meta = "LIST",
       .help = "microlift coefficients", .lo = -5, .hi = 5, .def = "0:0.5:0.1"},
      APP_OPT_ALTITUDE(&o->h, "1000", NULL),
      {.name = "--alpha-step", .kind = APP_NUM, .dst = &o->step, .meta = "DEG", .unit = "deg",
       .help = "alpha step of the curves in the CSV and plot", .lo = 0.01, .hi = 5, .def = "0.25"},
      APP_OPT_AIRCRAFT(&o->aircraft, "aircraft whose table is used"),
      APP_OPT_CSV(&o->csv,
                  "AR,CLm,alpha_deg,CL,CD,efficiency,V_mps,sink_mps: the points of each curve with "
                  "a steady glide (CL is the table's, without C_Lm)"),
      APP_OPT_PLOT(&o->plot, "polar (C_L + C_Lm against C_D) and hodograph (sink rate against "
                   "horizontal speed), one curve per C_Lm, one colour family per AR")
                   APP_OPT_END,
  };
  // clang-format on
  const app_cmd_spec spec = {
      .name = "polar",
      .opts = opts,
      .usage = "[options]",
      .about = "Drag polar and hodograph of a vehicle of weight W and wing area S flying on the\n"
               "aircraft's aero table (beta = 0), its induced drag corrected to aspect ratio "
               "AR_N with the\n"
               "Oswald factor of the table at alpha = beta = 0, and a constant microlift "
               "coefficient C_Lm\n"
               "added to the lift, not to the drag (docs/model.md section 8).\n",
      .epilog = "A LIST is a number, a,b,c or start:stop:step (stop included).\n"
                "Prints per AR and C_Lm: maximum efficiency, its C_L and speed, minimum sink "
                "and its\n"
                "speed, and the efficiency gain against C_Lm = 0.\n",
  };
  return app_parse(&spec, argc, argv, args);
}

int cmd_polar(int argc, char **argv) {
  const char *cmd = "polar";
  polar_opts opt = {NAN, NAN, NAN, NAN, NULL, NULL, NULL};
  polar_run r;
  memset(&r, 0, sizeof r);
  app_args args;
  int rc = polar_args(argc, argv, &opt, &r, &args);
  const char *csv = opt.csv, *aircraft = opt.aircraft;
  double W = opt.W, S = opt.S, h = opt.h, step = opt.step;
  if (rc) return app_args_end(&args, rc);
  ml_aircraft *ac = NULL;
  if (r.ar.n * r.clm.n > 10000) {
    rc = app_usage_error(cmd, "more than 10000 curves");
    goto done;
  }
  ac = malloc(sizeof *ac);
  r.best = calloc((size_t)r.ar.n * r.clm.n, sizeof *r.best);
  r.base = calloc((size_t)r.ar.n, sizeof *r.base);
  if (!ac || !r.best || !r.base) {
    rc = 1;
    goto done;
  }
  ml_error err;
  if ((rc = app_report(cmd, ml_aircraft_load(ac, aircraft, &err), &err))) goto done;
  double e = ml_polar_oswald(ac);
  FILE *o = app_summary_stream(csv);
  fprintf(o, "polar of W = %g N, S = %g m^2 (W/S = %.1f N/m^2), h = %g m, on the table of %s\n", W,
          S, W / S, h, ac->name);
  fprintf(o, "Oswald factor of the table at alpha = beta = 0: e = %.4f (table AR = %.2f)\n\n", e,
          ac->span_m * ac->span_m / ac->area_m2);
  fprintf(o, "    AR    C_Lm |  E_max  alpha_deg  C_L(+C_Lm)    V_mps | sink_min    V_mps "
             "alpha_deg | E gain vs C_Lm = 0\n");
  for (int a = 0; a < r.ar.n; a++) {
    ml_polar_spec s0 = {W, S, r.ar.v[a], 0.0, h};
    if ((rc = app_report(cmd, ml_polar_best_points(ac, &s0, &r.base[a], &err), &err))) goto done;
    for (int c = 0; c < r.clm.n; c++) {
      ml_polar_spec sp = {W, S, r.ar.v[a], r.clm.v[c], h};
      ml_polar_best *b = &r.best[(size_t)a * r.clm.n + c];
      if ((rc = app_report(cmd, ml_polar_best_points(ac, &sp, b, &err), &err))) goto done;
      double E0 = r.base[a].max_eff.efficiency;
      fprintf(o,
              "%6g %7.3f | %6.2f %9.3f %6.4f(%.4f) %8.3f | %8.4f %8.3f %9.3f | %+6.2f (%+.1f%%)\n",
              sp.AR_N, sp.CLm, b->max_eff.efficiency, b->max_eff.alpha * 180.0 / M_PI,
              b->max_eff.CL, b->max_eff.CL + sp.CLm, b->max_eff.V, b->min_sink.sink, b->min_sink.V,
              b->min_sink.alpha * 180.0 / M_PI, b->max_eff.efficiency - E0,
              100.0 * (b->max_eff.efficiency / E0 - 1.0));
    }
  }
  if (csv && (rc = write_csv(cmd, ac, &r, W, S, h, step, csv))) goto done;
#if ML_WITH_PLOT
  if (opt.plot && (rc = write_plot(cmd, ac, &r, W, S, h, step, opt.plot))) goto done;
#endif
done:
  free(r.best);
  free(r.base);
  free(ac);
  return app_args_end(&args, rc);
}
