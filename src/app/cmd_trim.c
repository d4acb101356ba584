/* cmd_trim.c: microlift trim: steady glides in an updraft gradient (docs/model.md section 8,
 * the paper's Fig. 5), one point or sweeps, with CSV and the four-panel plot. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"

enum {
  VAR_V = APP_TRIM_V,
  VAR_BETA = APP_TRIM_BETA,
  VAR_DUDX = APP_TRIM_DUDX,
  VAR_DUDY = APP_TRIM_DUDY,
  NVAR = APP_TRIM_NVAR
};
static const char *const k_var_name[NVAR] = {"V", "beta", "dU/dx", "dU/dy"};
static const char *const k_var_unit[NVAR] = {"m/s", "deg", "1/s", "1/s"};

typedef struct sweep {
  app_values val[NVAR];
  int xvar; /* the variable along each curve */
  int n_curves, nx;
  int curve_var[NVAR - 1]; /* the others, outermost first */
  ml_trim *pts;            /* n_curves x nx */
} sweep;

/* Values of the four variables at curve c, point i. */
static void sweep_at(const sweep *s, int c, int i, double v[NVAR]) {
  int rem = c;
  for (int k = NVAR - 2; k >= 0; k--) {
    int var = s->curve_var[k], n = s->val[var].n;
    v[var] = s->val[var].v[rem % n];
    rem /= n;
  }
  v[s->xvar] = s->val[s->xvar].v[i];
}

static void print_point(FILE *o, const ml_model *m, const ml_trim *t) {
  const double r2d = 180.0 / M_PI;
  const ml_aircraft *ac = &m->ac;
  double rho = ml_isa_density(t->h), M33 = ac->apparent_mass[2][2];
  double eq21 = 2.0 * M33 / (rho * ac->area_m2 * t->V) *
                (t->dUdx_B * cos(t->alpha) * cos(t->beta) + t->dUdy_B * sin(t->beta));
  fprintf(o, "trim at V = %g m/s, h = %g m, beta = %g deg, dU/dx_B = %g 1/s, dU/dy_B = %g 1/s\n",
          t->V, t->h, t->beta * r2d, t->dUdx_B, t->dUdy_B);
  fprintf(o, "  aircraft %s, M33 = %.3f kg (M33/m = %.3f)\n", ac->name, M33, M33 / ac->mass_kg);
  fprintf(o, "  alpha             %10.4f deg\n", t->alpha * r2d);
  fprintf(o, "  flight path gamma %10.4f deg   (theta %.4f deg)\n", t->gamma * r2d, t->theta * r2d);
  fprintf(o, "  bank phi          %10.4f deg\n", t->phi * r2d);
  fprintf(o, "  elevator de       %10.4f deg\n", t->ctl.de);
  fprintf(o, "  aileron da        %10.4f deg\n", t->ctl.da);
  fprintf(o, "  rudder dr         %10.4f deg\n", t->ctl.dr);
  fprintf(o, "  sink rate         %10.4f m/s\n", t->sink);
  fprintf(o, "  efficiency E      %10.4f\n", t->efficiency);
  fprintf(o, "  C_L %.5f   C_D %.6f   C_Lm %.5f (Eq. 21: %.5f)\n", t->CL, t->CD, t->CLm, eq21);
  fprintf(o, "  residuals: force x %.2e, y %.2e, z %.2e N; moment l %.2e, m %.2e, n %.2e N m\n",
          t->residual[0], t->residual[1], t->residual[2], t->residual[3], t->residual[4],
          t->residual[5]);
  fprintf(o, "  max scaled residual %.2e, %s\n", t->max_residual,
          t->converged && t->within_limits ? "converged" : t->note);
}

/* Vertex of the parabola through (x[i-1..i+1], y[...]) when it is an interior extremum. */
static void parabola_vertex(const double *x, const double *y, int i, double *xv, double *yv) {
  double x0 = x[i - 1], x1 = x[i], x2 = x[i + 1], y0 = y[i - 1], y1 = y[i], y2 = y[i + 1];
  double d = (x0 - x1) * (x0 - x2) * (x1 - x2);
  double A = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / d;
  double B = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / d;
  double C = y1 - A * x1 * x1 - B * x1;
  if (A == 0.0) {
    *xv = x1;
    *yv = y1;
    return;
  }
  *xv = -B / (2 * A);
  *yv = C - B * B / (4 * A);
}

/* Best point of one curve: which = 0 minimum sink, 1 maximum efficiency. */
static int curve_best(const sweep *s, int c, int which, double *x_best, double *y_best,
                      int *interp) {
  int nx = s->nx, ib = -1;
  double *x = malloc((size_t)nx * sizeof *x), *y = malloc((size_t)nx * sizeof *y);
  if (!x || !y) {
    free(x);
    free(y);
    return -1;
  }
  for (int i = 0; i < nx; i++) {
    const ml_trim *t = &s->pts[(size_t)c * nx + i];
    double v[NVAR];
    sweep_at(s, c, i, v);
    x[i] = v[s->xvar];
    int ok = t->converged && t->within_limits;
    y[i] = ok ? (which == 0 ? t->sink : t->efficiency) : NAN;
    if (ok && (ib < 0 || (which == 0 ? y[i] < y[ib] : y[i] > y[ib]))) ib = i;
  }
  *interp = 0;
  double span = nx > 1 ? fabs(x[nx - 1] - x[0]) : 1.0;
  if (ib >= 0) {
    *x_best = x[ib];
    *y_best = y[ib];
    if (ib > 0 && ib < nx - 1 && isfinite(y[ib - 1]) && isfinite(y[ib + 1])) {
      parabola_vertex(x, y, ib, x_best, y_best);
      if (fabs(*x_best) < 1e-9 * span) *x_best = 0.0; /* a symmetric curve's own rounding */
      *interp = 1;
    }
  }
  free(x);
  free(y);
  return ib;
}

static void curve_label(const sweep *s, int c, char *buf, size_t n) {
  double v[NVAR];
  sweep_at(s, c, 0, v);
  buf[0] = '\0';
  size_t len = 0;
  for (int k = 0; k < NVAR - 1; k++) {
    int var = s->curve_var[k];
    if (s->val[var].n < 2) continue;
    len += (size_t)snprintf(buf + len, len < n ? n - len : 0, "%s%s = %g %s", len ? ", " : "",
                            k_var_name[var], v[var], k_var_unit[var]);
  }
  if (!buf[0]) snprintf(buf, n, "%s", "(the sweep)");
}

/* The columns of a point, in the CSV and in the printed table: the CSV's name, and the
 * table's heading, width and decimals (heading NULL: CSV only). Both are written from
 * point_values, so the two cannot list different things. */
enum { N_COLS = 18 };
static const struct trim_col {
  const char *csv, *head;
  int width, prec;
} k_cols[N_COLS] = {
    {"V_mps", "V_mps", 8, 3},
    {"h_m", NULL, 0, 0},
    {"beta_deg", "beta_deg", 8, 3},
    {"dUdx_1ps", "dUdx", 5, 2},
    {"dUdy_1ps", "dUdy", 5, 2},
    {"alpha_deg", "alpha_deg", 9, 4},
    {"gamma_deg", "gamma_deg", 9, 4},
    {"phi_deg", "phi_deg", 7, 3},
    {"de_deg", "de_deg", 7, 3},
    {"da_deg", "da_deg", 7, 3},
    {"dr_deg", "dr_deg", 7, 3},
    {"sink_mps", "sink_mps", 8, 4},
    {"efficiency", "E", 6, 3},
    {"CL", "CL", 8, 5},
    {"CD", "CD", 8, 6},
    {"CLm", "CLm", 8, 5},
    {"converged", "ok", 2, 0},
    {"max_residual", NULL, 0, 0},
};
enum { COL_OK = 16, COL_RESIDUAL = 17 };

static void point_values(const ml_trim *t, double v[N_COLS]) {
  const double r2d = 180.0 / M_PI;
  const double x[N_COLS] = {t->V,
                            t->h,
                            t->beta * r2d,
                            t->dUdx_B,
                            t->dUdy_B,
                            t->alpha * r2d,
                            t->gamma * r2d,
                            t->phi * r2d,
                            t->ctl.de,
                            t->ctl.da,
                            t->ctl.dr,
                            t->sink,
                            t->efficiency,
                            t->CL,
                            t->CD,
                            t->CLm,
                            t->converged && t->within_limits,
                            t->max_residual};
  memcpy(v, x, sizeof x);
}

void app_trim_header(char *buf, size_t len) {
  size_t n = 0;
  for (int k = 0; k < N_COLS && n < len; k++)
    n += (size_t)snprintf(buf + n, len - n, "%s%s", k ? "," : "", k_cols[k].csv);
}

void app_trim_row(const ml_trim *t, char *buf, size_t len) {
  double v[N_COLS];
  point_values(t, v);
  size_t n = 0;
  for (int k = 0; k < N_COLS && n < len; k++)
    if (k == COL_OK)
      n += (size_t)snprintf(buf + n, len - n, "%d,", (int)v[k]);
    else if (k == COL_RESIDUAL)
      n += (size_t)snprintf(buf + n, len - n, "%.3e", v[k]);
    else
      n += (size_t)snprintf(buf + n, len - n, "%.10g,", v[k]);
}

static int write_csv(const char *cmd, const sweep *s, const char *path) {
  ml_outfile out = {0};
  ml_error err;
  int rc = app_report(cmd, ml_outfile_open(&out, path, &err), &err);
  if (rc) return rc;
  char line[1024];
  app_trim_header(line, sizeof line);
  fprintf(out.f, "%s\n", line);
  for (int i = 0; i < s->n_curves * s->nx; i++) {
    app_trim_row(&s->pts[i], line, sizeof line);
    fprintf(out.f, "%s\n", line);
  }
  return app_report(cmd, ml_outfile_commit(&out, &err), &err);
}

enum { N_PANELS = 4 };

#if ML_WITH_PLOT
static const char *const k_var_axis[NVAR] = {"airspeed V [m/s]", "sideslip #gb [deg]",
                                             "dU/dx#dB#u [1/s]", "dU/dy#dB#u [1/s]"};

/* The four panels of the sweep s (curves: N_PANELS x s->n_curves), axes and one legend. */
static void set_panels(mlp_panel *panels, const sweep *s, mlp_curve *curves) {
  static const char *const titles[N_PANELS] = {"Angle of attack", "Sink rate",
                                               "Aerodynamic efficiency", "Elevator"};
  static const char *const ylabels[N_PANELS] = {"#ga [deg]", "sink rate [m/s]",
                                                "efficiency E = cot(glide angle)",
                                                "#gd#de#u [deg] (+ trailing edge down)"};
  memset(panels, 0, N_PANELS * sizeof *panels);
  for (int p = 0; p < N_PANELS; p++) {
    panels[p].title = titles[p];
    panels[p].xlabel = k_var_axis[s->xvar];
    panels[p].ylabel = ylabels[p];
    panels[p].curves = curves + (size_t)p * s->n_curves;
    panels[p].n_curves = s->n_curves;
    panels[p].legend = s->n_curves > 1 ? MLP_LEGEND_TOP_RIGHT : MLP_LEGEND_NONE;
    panels[p].legend_columns = s->n_curves > 8 ? 2 : 1;
    /* the swept range, also where points failed (they are gaps, not a shorter axis) */
    const app_values *xv = &s->val[s->xvar];
    double xlo = xv->v[0], xhi = xv->v[0];
    for (int i = 1; i < xv->n; i++) {
      xlo = fmin(xlo, xv->v[i]);
      xhi = fmax(xhi, xv->v[i]);
    }
    if (xhi > xlo) {
      panels[p].x_fixed = 1;
      panels[p].xmin = xlo - 0.02 * (xhi - xlo);
      panels[p].xmax = xhi + 0.02 * (xhi - xlo);
    }
  }
  /* one legend, where the curves leave room: alpha and sink rise towards the ends */
  for (int p = 1; p < N_PANELS; p++) panels[p].legend = MLP_LEGEND_NONE;
  if (s->xvar == VAR_BETA) panels[0].legend = MLP_LEGEND_TOP_CENTER;
  if (s->xvar == VAR_V) {
    panels[0].legend = MLP_LEGEND_NONE;
    panels[2].legend = MLP_LEGEND_BOTTOM_CENTER;
  }
  if (s->n_curves < 2) panels[0].legend = panels[2].legend = MLP_LEGEND_NONE;
}

static int write_plot(const char *cmd, const ml_model *m, const sweep *s, double h,
                      const char *path) {
  if (s->n_curves > 64) {
    fprintf(stderr, "microlift %s: --plot: %d curves is too many for one plot (at most 64)\n", cmd,
            s->n_curves);
    return 1;
  }
  const double r2d = 180.0 / M_PI;
  size_t np = (size_t)s->n_curves * (size_t)s->nx;
  double *x = malloc(np * sizeof *x), *y = malloc(N_PANELS * np * sizeof *y);
  mlp_curve *curves = calloc(N_PANELS * (size_t)s->n_curves, sizeof *curves);
  char(*labels)[96] = calloc((size_t)s->n_curves, sizeof *labels);
  int rc = 1;
  if (!x || !y || !curves || !labels) goto done;
  for (int c = 0; c < s->n_curves; c++) {
    curve_label(s, c, labels[c], sizeof labels[c]);
    for (int i = 0; i < s->nx; i++) {
      size_t k = (size_t)c * s->nx + i;
      const ml_trim *t = &s->pts[k];
      double v[NVAR];
      sweep_at(s, c, i, v);
      x[k] = v[s->xvar];
      int ok = t->converged && t->within_limits;
      y[0 * np + k] = ok ? t->alpha * r2d : NAN;
      y[1 * np + k] = ok ? t->sink : NAN;
      y[2 * np + k] = ok ? t->efficiency : NAN;
      y[3 * np + k] = ok ? t->ctl.de : NAN;
    }
    for (int p = 0; p < N_PANELS; p++) {
      mlp_curve *cv = &curves[(size_t)p * s->n_curves + c];
      cv->label = labels[c];
      cv->x = x + (size_t)c * s->nx;
      cv->y = y + p * np + (size_t)c * s->nx;
      cv->n = s->nx;
      cv->rgb = mlp_color(c);
      cv->style = s->nx < 6 ? MLP_LINE_POINTS : MLP_SOLID;
    }
  }
  mlp_panel panels[N_PANELS];
  set_panels(panels, s, curves);
  char title[256];
  double M33 = m->ac.apparent_mass[2][2];
  size_t len = (size_t)snprintf(
      title, sizeof title, "Steady glide trim: h = %g m, M#d33#u/m = %.3g", h, M33 / m->ac.mass_kg);
  for (int var = 0; var < NVAR; var++)
    if (s->val[var].n == 1 && (var == VAR_V || s->val[var].v[0] != 0.0) && len < sizeof title)
      len += (size_t)snprintf(title + len, sizeof title - len, ", %s = %g %s", k_var_name[var],
                              s->val[var].v[0], k_var_unit[var]);
  mlp_figure fig = {title, 2, 2, panels, N_PANELS, 0, 0};
  rc = app_write_plot(cmd, &fig, path);
done:
  if (rc && !(x && y && curves && labels)) fprintf(stderr, "microlift %s: out of memory\n", cmd);
  free(x);
  free(y);
  free(curves);
  free(labels);
  return rc;
}
#endif

void app_trim_defaults(app_trim_opts *o) {
  memset(o, 0, sizeof *o);
  o->h = o->m33_ratio = o->m33_kg = NAN;
}

/* a study's point leaves out the rows that write files */
static const char *const k_point_omit[] = {"--csv", "--plot", NULL};

int app_trim_args(int argc, char **argv, app_trim_opts *o, app_args *args, int point) {
  app_trim_defaults(o);
  // clang-format off
  const app_opt all[] = {
      {.name = "--V", .kind = APP_LIST, .dst = &o->val[VAR_V], .meta = "LIST", .unit = "m/s",
       .help = "airspeed", .lo = 0.5, .hi = 300, .def = "10"},
      APP_OPT_ALTITUDE(&o->h, "1000", NULL),
      {.name = "--beta", .kind = APP_LIST, .dst = &o->val[VAR_BETA], .meta = "LIST", .unit = "deg",
       .help = "sideslip", .lo = -89, .hi = 89, .def = "0"},
      {.name = "--dUdy", .kind = APP_LIST, .dst = &o->val[VAR_DUDY], .meta = "LIST", .unit = "1/s",
       .help = "updraft gradient along the span dU/dy_B", .lo = -100, .hi = 100, .def = "0"},
      {.name = "--dUdx", .kind = APP_LIST, .dst = &o->val[VAR_DUDX], .meta = "LIST", .unit = "1/s",
       .help = "updraft gradient along the body x axis dU/dx_B", .lo = -100, .hi = 100, .def = "0"},
      APP_OPT_M33_RATIO(&o->m33_ratio, "", "the aircraft's, 0.5"),
      {.name = "--M33", .kind = APP_NUM, .dst = &o->m33_kg, .meta = "KG", .unit = "kg",
       .help = "apparent mass M = diag(0, 0, KG)", .lo = 0, .hi = 1e5},
      APP_OPT_AIRCRAFT(&o->aircraft, "aircraft file or built-in name"),
      APP_OPT_CSV(&o->csv, "one row per point ('-' for standard output)"),
      APP_OPT_PLOT(&o->plot, "alpha, sink rate, efficiency and de against the swept variable "
                   "with the most values (beta first), one curve per value of the "
                   "others") APP_OPT_END,
  };
  // clang-format on
  const app_cmd_spec spec = {
      .name = "trim",
      .usage = "[options]",
      .about = "Steady rectilinear glide at airspeed V, altitude h and sideslip beta in a "
               "constant\n"
               "updraft gradient given in body axes (y_B along the span), wind zero at the "
               "c.g.\n"
               "(docs/model.md section 8). Unknowns alpha, theta, phi, de, da, dr; the six force "
               "and\n"
               "moment balances.\n",
      .opts = all,
      .omit = point ? k_point_omit : NULL,
      .epilog =
          "A LIST is a number, a,b,c or start:stop:step (stop included). Sweeps continue each\n"
          "point from its neighbour. Points that do not converge, or need alpha, beta or a "
          "control\n"
          "beyond the data or the limits, are rows with converged = 0 and a warning.\n"
          "Examples:\n"
          "  microlift trim --V 10 --h 1000 --beta 5 --dUdy 0.3\n"
          "  microlift trim --V 10 --beta -15:15:1 --dUdy 0:0.5:0.1 --M33-over-m 0.5 --plot "
          "fig5.png\n"
          "  microlift trim --V 8:30:0.5 --beta 0      (the calm speed polar)\n",
  };
  return app_parse(&spec, argc, argv, args);
}

ml_status app_trim_model(ml_model *m, const app_trim_opts *o, ml_error *err) {
  if (isfinite(o->m33_ratio) && isfinite(o->m33_kg))
    return ml_fail(err, ML_EINPUT, "--M33-over-m and --M33: give one of them");
  memset(m, 0, sizeof *m);
  ml_status st = ml_aircraft_load(&m->ac, o->aircraft, err);
  if (st != ML_OK) return st;
  if (isfinite(o->m33_ratio) || isfinite(o->m33_kg))
    ml_aircraft_set_M33(&m->ac, isfinite(o->m33_kg) ? o->m33_kg : o->m33_ratio * m->ac.mass_kg);
  ml_model_defaults(m);
  snprintf(m->source, sizeof m->source, "%s", o->aircraft);
  return ml_model_finish(m, err);
}

/* The table of the points and the best point of each curve (one point: its full report). */
static void print_sweep(FILE *o, const ml_model *m, const sweep *s, int n_ok) {
  int n_total = s->n_curves * s->nx;
  if (n_total == 1) {
    print_point(o, m, &s->pts[0]);
  } else {
    for (int k = 0; k < N_COLS; k++)
      if (k_cols[k].head) fprintf(o, "%s%*s", k ? " " : "", k_cols[k].width, k_cols[k].head);
    fputc('\n', o);
    for (int i = 0; i < n_total; i++) {
      double v[N_COLS];
      point_values(&s->pts[i], v);
      for (int k = 0; k < N_COLS; k++)
        if (k_cols[k].head)
          fprintf(o, "%s%*.*f", k ? " " : "", k_cols[k].width, k_cols[k].prec, v[k]);
      fputc('\n', o);
    }
    fprintf(o,
            "\nper curve, against %s (values between sweep points from a parabola through "
            "the three best):\n",
            k_var_name[s->xvar]);
    for (int c = 0; c < s->n_curves; c++) {
      char label[96];
      curve_label(s, c, label, sizeof label);
      double xs, ys, xe, ye;
      int is, ie;
      int bs = curve_best(s, c, 0, &xs, &ys, &is), be = curve_best(s, c, 1, &xe, &ye, &ie);
      if (bs < 0 || be < 0) {
        fprintf(o, "  %-28s no converged point\n", label);
        continue;
      }
      const char *best_e = s->xvar == VAR_V ? "best L/D" : "max efficiency";
      fprintf(o, "  %-28s min sink %.4f m/s at %s = %.4g %s%s; %s %.3f at %s = %.4g %s%s\n", label,
              ys, k_var_name[s->xvar], xs, k_var_unit[s->xvar], is ? "" : " (sweep point)", best_e,
              ye, k_var_name[s->xvar], xe, k_var_unit[s->xvar], ie ? "" : " (sweep point)");
    }
    fprintf(o, "%d of %d points converged within the limits\n", n_ok, n_total);
  }
}

/* The variable along the curves (the one with the most values, beta first on ties), and
 * the curves: one for each combination of the others' values. */
static void sweep_shape(sweep *s) {
  static const int pref[NVAR] = {VAR_BETA, VAR_V, VAR_DUDY, VAR_DUDX};
  s->xvar = pref[0];
  for (int k = 1; k < NVAR; k++)
    if (s->val[pref[k]].n > s->val[s->xvar].n) s->xvar = pref[k];
  s->nx = s->val[s->xvar].n;
  s->n_curves = 1;
  for (int var = 0, k = 0; var < NVAR; var++)
    if (var != s->xvar) {
      s->curve_var[k++] = var;
      s->n_curves *= s->val[var].n;
    }
}

int cmd_trim(int argc, char **argv) {
  const char *cmd = "trim";
  app_trim_opts opt;
  sweep s;
  memset(&s, 0, sizeof s);
  app_args args;
  int rc = app_trim_args(argc, argv, &opt, &args, 0);
  if (rc) return app_args_end(&args, rc);
  memcpy(s.val, opt.val, sizeof s.val); /* owned by args */
  const char *csv = opt.csv;
  double h = opt.h;
  ml_model *m = malloc(sizeof *m);
  if (!m) {
    rc = 1;
    goto done;
  }
  ml_error err;
  if ((rc = app_report(cmd, app_trim_model(m, &opt, &err), &err))) goto done;

  sweep_shape(&s);
  if ((double)s.n_curves * s.nx > APP_VALUES_MAX) {
    rc = app_usage_error(cmd, "the sweep has more than %d points", APP_VALUES_MAX);
    goto done;
  }
  s.pts = calloc((size_t)s.n_curves * s.nx, sizeof *s.pts);
  if (!s.pts) {
    rc = 1;
    goto done;
  }
  const double d2r = M_PI / 180.0;
  int n_ok = 0;
  for (int c = 0; c < s.n_curves; c++)
    for (int i = 0; i < s.nx; i++) {
      double v[NVAR];
      sweep_at(&s, c, i, v);
      /* continuation: start from the neighbour on this curve, else the same point of the
       * previous curve, else from the calm glide */
      const ml_trim *guess = NULL;
      if (i > 0 && s.pts[(size_t)c * s.nx + i - 1].converged)
        guess = &s.pts[(size_t)c * s.nx + i - 1];
      else if (c > 0 && s.pts[(size_t)(c - 1) * s.nx + i].converged)
        guess = &s.pts[(size_t)(c - 1) * s.nx + i];
      ml_trim *t = &s.pts[(size_t)c * s.nx + i];
      ml_status st = ml_trim_steady(m, v[VAR_V], h, v[VAR_BETA] * d2r, v[VAR_DUDX], v[VAR_DUDY],
                                    guess, t, &err);
      if (st == ML_EINPUT) {
        rc = app_report(cmd, st, &err);
        goto done;
      }
      if (st == ML_OK)
        n_ok++;
      else
        fprintf(stderr, "microlift %s: warning: %s\n", cmd, err.msg);
    }

  print_sweep(app_summary_stream(csv), m, &s, n_ok);
  if (csv && (rc = write_csv(cmd, &s, csv))) goto done;
#if ML_WITH_PLOT
  if (opt.plot && (rc = write_plot(cmd, m, &s, h, opt.plot))) goto done;
#endif
  if (n_ok == 0) rc = 1;
done:
  free(s.pts);
  free(m);
  return app_args_end(&args, rc);
}
