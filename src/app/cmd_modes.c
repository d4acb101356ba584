/* cmd_modes.c: microlift modes: the linear modes (flying qualities) of the trimmed glide at
 * one or more airspeeds, as tables, CSV and a plot. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"

/* The aircraft alone, in still air: what `modes` analyses without a scenario. */
static const char k_default_scenario[] = "[scenario]\n"
                                         "name = ash26e\n"
                                         "description = The aircraft alone in still air.\n"
                                         "[aircraft]\n"
                                         "model = ash26e\n"
                                         "[initial]\n"
                                         "h_m = 1000\n"
                                         "V_mps = 10\n";

/* An empty field where the value does not apply (NAN). */
static void csv_num(FILE *f, double v) {
  if (isfinite(v))
    fprintf(f, ",%.10g", v);
  else
    fputc(',', f);
}

static void describe_model(FILE *f, const char *prefix, const ml_model *m) {
  const ml_aircraft *ac = &m->ac;
  double M33 = ac->apparent_mass[2][2];
  fprintf(f, "%sscenario %s (%s), aircraft %s\n", prefix, m->name, m->source, ac->name);
  fprintf(f,
          "%sapparent-mass model %s, M33 = %.4g kg (M33/m = %.3g), chi = %.4g, rotary "
          "damping %s\n",
          prefix, ml_apparent_mass_model_name(ac->apparent_mass_model), M33, M33 / ac->mass_kg,
          m->chi, ac->damping ? "on" : "off");
}

static void print_modes(FILE *o, const ml_modes *md) {
  const double r2d = 180.0 / M_PI;
  const ml_trim *t = &md->trim;
  fprintf(o,
          "\nV = %g m/s, h = %g m: alpha %.3f deg, gamma %.3f deg, de %.3f deg, sink %.3f "
          "m/s (trim residual %.1e)\n",
          md->V, md->h, t->alpha * r2d, t->gamma * r2d, t->ctl.de, t->sink, md->residual);
  fprintf(o, "  mode           re [1/s]   im [1/s]  period [s]  damping  t_half [s]  "
             "t_double [s]\n");
  for (int i = 0; i < md->n; i++) {
    const ml_mode *mo = &md->mode[i];
    /* the nine lags are one repeated root in still air: print them once, counted */
    int same = 1;
    while (mo->kind == ML_MODE_LAG && i + same < md->n && md->mode[i + same].kind == ML_MODE_LAG)
      same++;
    char name[32];
    if (same > 1)
      snprintf(name, sizeof name, "%s (x%d)", ml_mode_kind_name(mo->kind), same);
    else
      snprintf(name, sizeof name, "%s", ml_mode_kind_name(mo->kind));
    fprintf(o, "  %-13s %+10.4f %10.4f", name, mo->re, mo->im);
    double v[4] = {mo->period_s, mo->damping_ratio, mo->t_half_s, mo->t_double_s};
    static const char *const fmt[4] = {" %11.3f", " %8.3f", " %11.2f", " %13.2f"};
    static const int width[4] = {12, 9, 12, 14};
    for (int k = 0; k < 4; k++)
      if (isfinite(v[k]))
        fprintf(o, fmt[k], v[k]);
      else
        fprintf(o, "%*s", width[k], "");
    fputc('\n', o);
    i += same - 1;
  }
}

static int write_csv(const char *cmd, const ml_model *m, const ml_modes *md, int n,
                     const char *path) {
  ml_outfile out = {0};
  ml_error err;
  if (ml_outfile_open(&out, path, &err)) return app_usage_error(cmd, "%s", err.msg);
  FILE *f = out.f;
  fprintf(f, "# microlift modes: linear modes of the wings-level glide in still air\n");
  describe_model(f, "# ", m);
  fprintf(f, "V_mps,h_m,M33_kg,mode,re_1ps,im_1ps,period_s,damping_ratio,t_half_s,t_double_s\n");
  for (int j = 0; j < n; j++)
    for (int i = 0; i < md[j].n; i++) {
      const ml_mode *mo = &md[j].mode[i];
      fprintf(f, "%.10g,%.10g,%.10g,%s", md[j].V, md[j].h, m->ac.apparent_mass[2][2],
              ml_mode_kind_name(mo->kind));
      csv_num(f, mo->re);
      csv_num(f, mo->im);
      csv_num(f, mo->period_s);
      csv_num(f, mo->damping_ratio);
      csv_num(f, mo->t_half_s);
      csv_num(f, mo->t_double_s);
      fputc('\n', f);
    }
  if (ml_outfile_commit(&out, &err)) {
    fprintf(stderr, "microlift %s: %s\n", cmd, err.msg);
    return 1;
  }
  return 0;
}

#if ML_WITH_PLOT
/* The named rigid-body modes, in the order of the plot's curves; the slow ones (a pilot's
 * business) and the fast ones (over in a second) get a panel each. */
static const ml_mode_kind k_plot_kinds[] = {ML_MODE_PHUGOID, ML_MODE_SPIRAL, ML_MODE_SHORT_PERIOD,
                                            ML_MODE_ROLL, ML_MODE_DUTCH_ROLL};
static const char *const k_plot_label[] = {"phugoid", "spiral", "short period", "roll",
                                           "Dutch roll or lateral real"};
enum { N_PLOT_KINDS = sizeof k_plot_kinds / sizeof k_plot_kinds[0], N_SLOW = 2, MAX_V_GROUPS = 64 };

/* Time to double (dbl = 1) or halve of the slowest root of kind k at each speed (NAN where
 * none applies; the Dutch roll's curve goes on through its two real roots where it splits);
 * returns whether any applies. */
static int mode_times(const ml_modes *md, int n, ml_mode_kind k, int dbl, double *y) {
  int any = 0;
  for (int j = 0; j < n; j++) {
    double best = NAN;
    for (int i = 0; i < md[j].n; i++) {
      const ml_mode *mo = &md[j].mode[i];
      double t = dbl ? mo->t_double_s : mo->t_half_s;
      int match = mo->kind == k || (k == ML_MODE_DUTCH_ROLL && mo->kind == ML_MODE_LATERAL_REAL);
      if (match && isfinite(t) && (!isfinite(best) || t > best)) best = t;
    }
    y[j] = best;
    any |= isfinite(best);
  }
  return any;
}

/* What the four panels are made of: the roots' curves (one a group of speeds, n_grp of
 * them) and the times' curves (tc: the slow modes from tc[0], the fast from
 * tc[N_PLOT_KINDS]), their buffers, and the extents the panels are fitted to. */
typedef struct modes_plot {
  int n, n_grp, per; /* speeds, groups of them, speeds a group */
  double *px, *py, *vx, *ty;
  mlp_curve *cv, *tc;
  char (*labels)[48];
  double re_lo, re_hi, im_hi;             /* all the roots but the lags */
  double slow_re_lo, slow_re_hi, slow_im; /* phugoid, spiral, zero roots */
  int n_slow, n_fast;
  double slow_hi, fast_hi; /* the longest times */
} modes_plot;

/* top: the roots of each V (one shade per V, dark = slow, light = fast), both members of a
 * pair; the lags (-chi V / c, far left) are left out of the view, their values are in the
 * table */
static void root_curves(modes_plot *p, const ml_modes *md) {
  size_t k = 0;
  for (int c = 0; c < p->n_grp; c++) {
    size_t start = k;
    int j0 = c * p->per, j1 = j0 + p->per - 1 < p->n - 1 ? j0 + p->per - 1 : p->n - 1;
    for (int j = j0; j <= j1; j++)
      for (int i = 0; i < md[j].n; i++) {
        const ml_mode *mo = &md[j].mode[i];
        if (mo->kind == ML_MODE_LAG) continue;
        for (int s = mo->im > 0.0 ? -1 : 1; s <= 1; s += 2) {
          p->px[k] = mo->re;
          p->py[k] = s * mo->im;
          k++;
        }
        p->re_lo = fmin(p->re_lo, mo->re);
        p->re_hi = fmax(p->re_hi, mo->re);
        p->im_hi = fmax(p->im_hi, mo->im);
        if (mo->kind == ML_MODE_PHUGOID || mo->kind == ML_MODE_SPIRAL || mo->kind == ML_MODE_ZERO) {
          p->slow_re_lo = fmin(p->slow_re_lo, mo->re);
          p->slow_re_hi = fmax(p->slow_re_hi, mo->re);
          p->slow_im = fmax(p->slow_im, mo->im);
        }
      }
    if (j1 > j0)
      snprintf(p->labels[c], sizeof p->labels[c], "V = %g-%g m/s", md[j0].V, md[j1].V);
    else
      snprintf(p->labels[c], sizeof p->labels[c], "V = %g m/s", md[j0].V);
    mlp_curve *q = &p->cv[c];
    q->label = (p->n_grp <= 8 || c == 0 || c == p->n_grp - 1) ? p->labels[c] : NULL;
    q->x = p->px + start;
    q->y = p->py + start;
    q->n = (int)(k - start);
    q->rgb = mlp_color_family(0, c, p->n_grp);
    q->style = MLP_POINTS;
  }
}

/* bottom left: the slow modes' doubling (solid) and halving (dashed) times; bottom right:
 * the fast modes' halving times */
static void time_curves(modes_plot *p, const ml_modes *md) {
  int n = p->n;
  for (int j = 0; j < n; j++) p->vx[j] = md[j].V;
  for (int q = 0; q < N_PLOT_KINDS; q++)
    for (int dbl = 1; dbl >= 0; dbl--) {
      double *y = p->ty + ((size_t)q * 2 + (size_t)dbl) * (size_t)n;
      if (!mode_times(md, n, k_plot_kinds[q], dbl, y)) continue;
      int slow = q < N_SLOW;
      mlp_curve *c = slow ? &p->tc[p->n_slow] : &p->tc[N_PLOT_KINDS + p->n_fast];
      char *lab = p->labels[p->n_grp + (slow ? p->n_slow : N_PLOT_KINDS + p->n_fast)];
      snprintf(lab, 48, "%s, %s", k_plot_label[q], dbl ? "t#ddouble#u" : "t#dhalf#u");
      double *hi = slow ? &p->slow_hi : &p->fast_hi;
      for (int j = 0; j < n; j++)
        if (isfinite(y[j])) *hi = fmax(*hi, y[j]);
      c->label = lab;
      c->x = p->vx;
      c->y = y;
      c->n = n;
      c->rgb = mlp_color(q);
      c->style = n < 6 ? (dbl ? MLP_LINE_POINTS : MLP_POINTS) : dbl ? MLP_SOLID : MLP_DASHED;
      if (slow)
        p->n_slow++;
      else
        p->n_fast++;
    }
}

/* the roots, all of them and zoomed on the slow ones, above the times */
static void modes_panels(const modes_plot *p, mlp_panel panels[4]) {
  memset(panels, 0, 4 * sizeof *panels);
  panels[0].title = "Roots of the glide (the lags at -#gxV/c left out)";
  panels[1].title = "Slow roots: phugoid, spiral, heading and height";
  for (int k = 0; k < 2; k++) {
    panels[k].xlabel = "Re #gl [1/s]  (right of 0: grows)";
    panels[k].ylabel = "Im #gl [1/s]";
    panels[k].curves = p->cv;
    panels[k].n_curves = p->n_grp;
    panels[k].legend = p->n_grp > 1 && k == 0 ? MLP_LEGEND_TOP_LEFT : MLP_LEGEND_NONE;
    panels[k].x_fixed = panels[k].y_fixed = 1;
  }
  double span = fmax(p->re_hi - p->re_lo, 0.1), sspan = fmax(p->slow_re_hi - p->slow_re_lo, 0.02);
  panels[0].xmin = p->re_lo - 0.05 * span;
  panels[0].xmax = p->re_hi + 0.05 * span;
  panels[0].ymin = -1.15 * fmax(p->im_hi, 0.1);
  panels[0].ymax = 1.15 * fmax(p->im_hi, 0.1);
  panels[1].xmin = p->slow_re_lo - 0.15 * sspan;
  panels[1].xmax = p->slow_re_hi + 0.15 * sspan;
  panels[1].ymin = -1.15 * fmax(p->slow_im, 0.05);
  panels[1].ymax = 1.15 * fmax(p->slow_im, 0.05);
  panels[2].title = "Slow modes: time to double (solid) or halve (dashed)";
  panels[2].curves = p->tc;
  panels[2].n_curves = p->n_slow;
  panels[2].y_fixed = 1;
  panels[2].ymax = fmin(1.05 * p->slow_hi, 60.0);
  panels[3].title = "Fast modes: time to halve (double: solid)";
  panels[3].curves = p->tc + N_PLOT_KINDS;
  panels[3].n_curves = p->n_fast;
  panels[3].y_fixed = 1;
  panels[3].ymax = 1.1 * p->fast_hi;
  for (int k = 2; k < 4; k++) {
    panels[k].xlabel = "airspeed V [m/s]";
    panels[k].ylabel = "time [s]";
    panels[k].legend = MLP_LEGEND_TOP_RIGHT;
    panels[k].ymin = 0.0;
    if (!(panels[k].ymax > 0.0)) panels[k].ymax = 1.0;
  }
}

static int write_plot(const char *cmd, const ml_model *m, const ml_modes *md, int n,
                      const char *path) {
  modes_plot p = {.n = n};
  p.n_grp = n < MAX_V_GROUPS ? n : MAX_V_GROUPS;
  p.per = (n + p.n_grp - 1) / p.n_grp;
  p.n_grp = (n + p.per - 1) / p.per;
  size_t cap = (size_t)n * 2 * ML_LIN_N;
  p.px = malloc(cap * sizeof *p.px), p.py = malloc(cap * sizeof *p.py);
  p.vx = malloc((size_t)n * sizeof *p.vx);
  p.ty = malloc((size_t)n * 2 * N_PLOT_KINDS * sizeof *p.ty);
  p.cv = calloc((size_t)p.n_grp + 2 * N_PLOT_KINDS, sizeof *p.cv);
  p.labels = calloc((size_t)p.n_grp + 2 * N_PLOT_KINDS, sizeof *p.labels);
  int rc = 1;
  if (!p.px || !p.py || !p.vx || !p.ty || !p.cv || !p.labels) {
    fprintf(stderr, "microlift %s: out of memory\n", cmd);
  } else {
    p.tc = p.cv + p.n_grp;
    root_curves(&p, md);
    time_curves(&p, md);
    mlp_panel panels[4];
    modes_panels(&p, panels);
    char title[256];
    snprintf(title, sizeof title,
             "Linear modes of the glide in still air: %s, h = %g m, M#d33#u/m = %.3g", m->ac.name,
             md[0].h, m->ac.apparent_mass[2][2] / m->ac.mass_kg);
    mlp_figure fig = {title, 2, 2, panels, 4, 0, 0};
    rc = app_write_plot(cmd, &fig, path);
  }
  free(p.px);
  free(p.py);
  free(p.vx);
  free(p.ty);
  free(p.cv);
  free(p.labels);
  return rc;
}
#endif

/* The modes at each speed of vs, printed to o as they come (and, for one speed, what they
 * mean for the pilot); md gets those that trimmed. Returns their number, or -1 after a
 * usage message. */
static int compute_all(const char *cmd, FILE *o, const ml_model *m, const app_values *vs, double h,
                       ml_modes *md) {
  ml_error err;
  fprintf(o, "linear modes of the wings-level glide in still air\n");
  describe_model(o, "  ", m);
  int n_ok = 0;
  for (int j = 0; j < vs->n; j++) {
    ml_status st = ml_modes_compute(m, vs->v[j], h, &md[n_ok], &err);
    if (st == ML_EINPUT) {
      app_usage_error(cmd, "%s", err.msg);
      return -1;
    }
    if (st != ML_OK) {
      fprintf(stderr, "microlift %s: warning: %s\n", cmd, err.msg);
      continue;
    }
    print_modes(o, &md[n_ok]);
    n_ok++;
  }
  if (n_ok == 1) {
    char text[2048];
    ml_modes_describe(&md[0], text, sizeof text);
    fprintf(o, "\nFor the pilot:\n%s", text);
  }
  return n_ok;
}

ml_status app_modes_model(ml_model *m, const char *scenario, const char *const *sets, int n_sets,
                          double m33, ml_error *err) {
  ml_status st = scenario
                     ? ml_model_load(m, scenario, sets, n_sets, err)
                     : ml_model_parse(m, k_default_scenario, "builtin:ash26e", sets, n_sets, err);
  if (st != ML_OK || !isfinite(m33)) return st;
  ml_aircraft_set_M33(&m->ac, m33 * m->ac.mass_kg);
  return ml_model_finish(m, err);
}

static const char k_about[] =
    "Linear modes of the wings-level glide in still air (docs/model.md section 11):\n"
    "trim at airspeed V and altitude h, linearize the equations of motion (the ones\n"
    "the simulator integrates, with the scenario's aircraft, apparent mass and\n"
    "apparent-mass model) about the trim, and name the eigenvalues from their\n"
    "eigenvectors. The scenario's winds are left out. Without SCENARIO: the\n"
    "aircraft ash26e alone, h = 1000 m, V = 10 m/s.\n"
    "Then the handling summary (MIL-F-8785C levels at 1.3 V_S and minimum sink, and a roll\n"
    "reversal at 1.4 V_S flown through the model; docs/model.md section 11).\n";

static const char k_epilog[] =
    "A LIST is a number, a,b,c or start:stop:step (stop included).\n"
    "Modes: short_period (pitch), phugoid (speed and height), roll (roll subsidence),\n"
    "spiral, dutch_roll (yaw and roll), lateral_real (the Dutch roll split into two real\n"
    "roots), zero (heading, height), lag (the reduced wind gradient G, -chi V / c).\n"
    "lambda = re +- i im in 1/s; a mode with re > 0 grows: t_double = ln 2 / re.\n"
    "Examples:\n"
    "  microlift modes                               (the aircraft at 10 m/s)\n"
    "  microlift modes calm-glide --V 10,15,20,30 --M33-over-m 0\n"
    "  microlift modes --V 8:30:0.5 --plot modes.png --csv modes.csv\n"
    "  microlift modes paper-case2 --set aircraft.apparent_mass_model=translational\n";

/* The handling summary (handling.c) at altitude h, or why there is none. */
static void print_handling(FILE *o, const ml_model *m, double h, double da_rate) {
  ml_handling hd;
  ml_error err;
  if (ml_handling_compute(m, h, da_rate, &hd, &err) != ML_OK) {
    fprintf(o, "\nNo handling summary: %s\n", err.msg);
    return;
  }
  char text[6144];
  ml_handling_describe(m, &hd, text, sizeof text);
  fprintf(o, "\n%s", text);
}

void app_modes_defaults(app_modes_opts *c) {
  memset(c, 0, sizeof *c);
  c->h = c->m33 = NAN;
}

/* a study's point leaves out the rows that write files */
static const char *const k_point_omit[] = {"--csv", "--plot", NULL};

int app_modes_args(int argc, char **argv, app_modes_opts *c, app_args *args, int point) {
  app_modes_defaults(c);
  // clang-format off
  const app_opt all[] = {
      {.name = "--V", .kind = APP_STR, .dst = &c->v_text, .meta = "LIST", .unit = "m/s",
       .help = "airspeed", .note = "the scenario's initial V_mps"},
      APP_OPT_ALTITUDE(&c->h, NULL, "the scenario's initial h_m"),
      APP_OPT_M33_RATIO(&c->m33, "; wins over the file and --set", "the scenario's"),
      APP_OPT_SET,
      APP_OPT_CSV(&c->csv, "V_mps,h_m,M33_kg,mode,re_1ps,im_1ps,period_s,damping_ratio,t_half_s,"
                  "t_double_s: one row per real root or complex pair (im > 0), empty where a "
                  "field does not apply ('-': standard output)"),
      {.name = "--no-handling", .kind = APP_FLAG, .dst = &c->no_hq, .flag = 1,
       .help = "leave out the handling summary"},
      {.name = "--aileron-rate", .kind = APP_NUM, .dst = &c->da_rate, .meta = "DEG_S",
       .unit = "deg/s", .help = "the aileron's rate in the roll reversal (0: as fast as the "
       "pilot's law asks)", .lo = 0, .hi = 1000, .def = "0"},
      APP_OPT_PLOT(&c->plot, "the roots in the complex plane coloured by V, and the time to "
                   "double (or halve) of each mode against V") APP_OPT_END,
  };
  // clang-format on
  const app_cmd_spec spec = {
      .name = "modes",
      .usage = "[SCENARIO] [options]",
      .about = k_about,
      .opts = all,
      .omit = point ? k_point_omit : NULL,
      .positional = "SCENARIO",
      .epilog = k_epilog,
  };
  return app_parse(&spec, argc, argv, args);
}

int cmd_modes(int argc, char **argv) {
  const char *cmd = "modes";
  app_modes_opts c;
  app_args args;
  int rc = app_modes_args(argc, argv, &c, &args, 0);
  if (rc) return app_args_end(&args, rc);
  const char *v_text = c.v_text, *csv = c.csv, *plot = c.plot;
  double h = c.h;
  const char *scenario = args.positional;
  const char *const *sets = args.sets;
  int n_sets = args.n_sets;
  ml_model *m = malloc(sizeof *m);
  ml_modes *md = NULL;
  app_values vs = {0};
  if (!m) return app_args_end(&args, 1);
  ml_error err;
  if ((rc = app_report(cmd, app_modes_model(m, scenario, sets, n_sets, c.m33, &err), &err)))
    goto done;
  if (scenario) app_warn_model(cmd, m);
  if (!isfinite(h)) h = m->init.h_m;
  char v_default[32];
  snprintf(v_default, sizeof v_default, "%.17g", m->init.V_mps);
  if ((rc = app_parse_values(cmd, "--V", v_text ? v_text : v_default, 0.5, 300, &vs))) goto done;
  md = calloc((size_t)vs.n, sizeof *md);
  if (!md) {
    rc = 1;
    goto done;
  }
  FILE *o = app_summary_stream(csv);
  int n_ok = compute_all(cmd, o, m, &vs, h, md);
  if (n_ok < 0) {
    rc = 2;
    goto done;
  }
  if (n_ok < vs.n) fprintf(o, "\n%d of %d speeds trimmed inside the data and limits\n", n_ok, vs.n);
  if (n_ok == 0) {
    rc = 1;
    goto done;
  }
  if (!c.no_hq) print_handling(o, m, h, c.da_rate);
  if (csv && (rc = write_csv(cmd, m, md, n_ok, csv))) goto done;
#if ML_WITH_PLOT
  if (plot && (rc = write_plot(cmd, m, md, n_ok, plot))) goto done;
#else
  (void)plot; /* no --plot without PLplot */
#endif
done:
  app_values_free(&vs);
  free(md);
  free(m);
  return app_args_end(&args, rc);
}
