/* study_out.c: what a study writes from its rows: results.csv (sorted by point, the same bytes
 * from one run or merged shards but for the wall times), table.txt (the main figure pivoted
 * over two axes, the claims beside, and for optimize the energy budget of each point),
 * study.png; and study merge. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "study.h"

int study_write_results(const study_def *d, const char *dir, char *const *rows) {
  char path[1200];
  snprintf(path, sizeof path, "%s/results.csv", dir);
  ml_outfile out;
  ml_error err;
  if (ml_outfile_open(&out, path, &err) != ML_OK) return app_report("study", ML_ERUNTIME, &err);
  fprintf(out.f, "# microlift study %s, definition hash %016llx, %ld points\npoint", d->name,
          (unsigned long long)d->hash, d->n_points);
  for (int i = 0; i < d->n_axes; i++) fprintf(out.f, ",%s", d->axes[i].name);
  fprintf(out.f, ",%s\n", study_figures_header(d->cmd));
  for (long p = 0; p < d->n_points; p++)
    if (rows[p]) fprintf(out.f, "%ld,%s\n", p, rows[p]);
  return app_report("study", ml_outfile_commit(&out, &err), &err);
}

/* Field name of a row (the axes' values, then the figures) into buf; 0, or -1 if none. */
static int row_field(const study_def *d, const char *row, const char *name, char *buf, size_t len) {
  int col = -1, k = 0;
  for (int i = 0; i < d->n_axes; i++, k++)
    if (strcmp(d->axes[i].name, name) == 0) col = k;
  const char *h = study_figures_header(d->cmd);
  size_t nl = strlen(name);
  for (const char *s = h; col < 0 && *s; k++) {
    size_t n = strcspn(s, ",");
    if (n == nl && strncmp(s, name, n) == 0) col = k;
    s += n + (s[n] == ',');
  }
  if (col < 0 || !row) return -1;
  const char *s = row;
  for (int i = 0; i < col && s; i++) {
    s = strchr(s, ',');
    if (s) s++;
  }
  if (!s) return -1;
  size_t n = strcspn(s, ",");
  snprintf(buf, len, "%.*s", (int)(n < len ? n : len - 1), s);
  return 0;
}

static double row_num(const study_def *d, const char *row, const char *name) {
  char buf[64];
  double v;
  if (row_field(d, row, name, buf, sizeof buf) || ml_parse_number(buf, &v)) return NAN;
  return v;
}

/* is the point's figure an answer (converged, or a sim)? */
static int row_ok(const study_def *d, const char *row) {
  char st[32];
  return row && row_field(d, row, "status", st, sizeof st) == 0 &&
         (strcmp(st, "converged") == 0 || strcmp(st, "ok") == 0);
}

/* the point with value index k on the column axis of table row r (r over the row axes) */
static long table_point(const study_def *d, long r, int k) {
  long p = 0, rest = r;
  int idx[STUDY_MAX_AXES] = {0};
  for (int j = d->n_row_axes - 1; j >= 0; j--) {
    int a = d->row_axes[j];
    idx[a] = (int)(rest % d->axes[a].n);
    rest /= d->axes[a].n;
  }
  idx[d->col_axis] = k;
  for (int i = 0; i < d->n_axes; i++) p = p * d->axes[i].n + idx[i];
  return p;
}

static long table_rows(const study_def *d) {
  long n = 1;
  for (int j = 0; j < d->n_row_axes; j++) n *= d->axes[d->row_axes[j]].n;
  return n;
}

static void row_label(const study_def *d, long p, char *buf, size_t len) {
  buf[0] = '\0';
  for (int j = 0; j < d->n_row_axes; j++) {
    int a = d->row_axes[j];
    size_t n = strlen(buf);
    snprintf(buf + n, len - n, "%s%s", j ? " " : "", d->axes[a].value[study_point_value(d, p, a)]);
  }
}

/* the claims whose words are all among the values of point p */
static void claims_of(const study_def *d, long p, char *buf, size_t len) {
  buf[0] = '\0';
  for (int c = 0; c < d->n_claims; c++) {
    const char *s = d->claims[c].match;
    int all = 1;
    while (*s && all) {
      size_t n = strcspn(s, " ");
      int hit = 0;
      for (int a = 0; a < d->n_axes && !hit; a++) {
        const char *v = d->axes[a].value[study_point_value(d, p, a)];
        hit = strlen(v) == n && strncmp(v, s, n) == 0;
      }
      all = hit;
      s += n;
      while (*s == ' ') s++;
    }
    size_t n = strlen(buf);
    if (all) snprintf(buf + n, len - n, "%s%s", n ? "; " : "", d->claims[c].text);
  }
}

static void print_pivot(const study_def *d, char *const *rows, FILE *f) {
  const study_axis *ca = &d->axes[d->col_axis];
  char head[256] = "";
  for (int j = 0; j < d->n_row_axes; j++) {
    size_t n = strlen(head);
    snprintf(head + n, sizeof head - n, "%s%s", j ? " " : "", d->axes[d->row_axes[j]].name);
  }
  fprintf(f, "%s: %s\n%s by %s and %s (* not converged, - not run, error: see the row)\n\n",
          d->name, d->description, d->main_fig, head, ca->name);
  fprintf(f, "%-28s", head);
  for (int k = 0; k < ca->n; k++) fprintf(f, " %12s", ca->value[k]);
  fprintf(f, "%s\n", d->n_claims ? "   claims and notes" : "");
  for (long r = 0; r < table_rows(d); r++) {
    char label[256], claims[512];
    row_label(d, table_point(d, r, 0), label, sizeof label);
    fprintf(f, "%-28s", label);
    for (int k = 0; k < ca->n; k++) {
      long p = table_point(d, r, k);
      double v = row_num(d, rows[p], d->main_fig);
      char cell[40] = "-", st[32] = "";
      if (rows[p]) row_field(d, rows[p], "status", st, sizeof st);
      if (strcmp(st, "error") == 0) /* no figure: the reason is in the row's message */
        snprintf(cell, sizeof cell, "error");
      else if (rows[p])
        snprintf(cell, sizeof cell, "%.3g%s", v, row_ok(d, rows[p]) ? "" : "*");
      fprintf(f, " %12s", cell);
    }
    claims_of(d, table_point(d, r, 0), claims, sizeof claims);
    fprintf(f, "%s%s\n", claims[0] ? "   " : "", claims);
  }
}

/* optimize: where each point's difference in h_t between the runs comes from */
static void print_budget(const study_def *d, char *const *rows, FILE *f) {
  fprintf(f, "\nenergy budget at T, M run minus M = 0 run, metres of h_t: the difference = "
             "drag/aero + microlift + flow + artefact + moments\n");
  int w = 5;
  for (long p = 0; p < d->n_points; p++) {
    char key[512];
    study_point_key(d, p, key, sizeof key);
    if ((int)strlen(key) > w) w = (int)strlen(key);
  }
  fprintf(f, "%-*s %9s %9s %9s %9s %9s %9s  %s\n", w, "point", "d(h_t)", "d(aero)", "microlift",
          "flow", "artefact", "moments", "status");
  for (long p = 0; p < d->n_points; p++) {
    char key[512], st[32] = "-", msg[300] = "";
    study_point_key(d, p, key, sizeof key);
    if (rows[p]) {
      row_field(d, rows[p], "status", st, sizeof st);
      row_field(d, rows[p], "message", msg, sizeof msg);
    }
    const char *r = rows[p];
    double v[6] = {row_num(d, r, "ht_gain_M_m") - row_num(d, r, "ht_gain_M0_m"),
                   row_num(d, r, "aero_M_m") - row_num(d, r, "aero_M0_m"),
                   row_num(d, r, "microlift_m"),
                   row_num(d, r, "flow_m"),
                   row_num(d, r, "artefact_m"),
                   row_num(d, r, "moment_M_m")};
    fprintf(f, "%-*s", w, key);
    /* a point that did not run (an error row) has no budget: a dash, never "nan" */
    for (int i = 0; i < 6; i++) {
      if (isfinite(v[i]))
        fprintf(f, " %+9.3f", v[i]);
      else
        fprintf(f, " %9s", "-");
    }
    fprintf(f, "  %s\n", msg[0] ? msg : st);
  }
}

int study_write_table(const study_def *d, const char *dir, char *const *rows, int print) {
  char path[1200];
  snprintf(path, sizeof path, "%s/table.txt", dir);
  ml_outfile out;
  ml_error err;
  if (ml_outfile_open(&out, path, &err) != ML_OK) return app_report("study", ML_ERUNTIME, &err);
  print_pivot(d, rows, out.f);
  if (d->cmd == STUDY_OPTIMIZE) print_budget(d, rows, out.f);
  if (print) {
    print_pivot(d, rows, stdout);
    if (d->cmd == STUDY_OPTIMIZE) print_budget(d, rows, stdout);
  }
  return app_report("study", ml_outfile_commit(&out, &err), &err);
}

#if ML_WITH_PLOT
/* x of point p on the column axis: the M33/m the point flew when the axis sets the apparent
 * mass, else the value if it is a number, else its index */
static double column_x(const study_def *d, long p, const char *row) {
  const study_axis *a = &d->axes[d->col_axis];
  int k = study_point_value(d, p, d->col_axis);
  if (strstr(a->param, "M33") || (a->alias[k] && strstr(a->alias[k], "apparent_mass"))) {
    double v = row_num(d, row, "M33_over_m");
    if (isfinite(v)) return v;
  }
  double v;
  return ml_parse_number(a->value[k], &v) == 0 ? v : (double)k;
}

/* The figure's axis label: "improvement over M = 0 [%]" for improvement_pct (of h(T) - h(0)),
 * else the column's name in words with its unit from the suffix ("sink_mps": "sink [m/s]") */
static void figure_label(const char *name, char *buf, size_t len) {
  static const char *const units[][2] = {{"_pct", "%"}, {"_mps", "m/s"}, {"_deg", "deg"},
                                         {"_kg", "kg"}, {"_1ps", "1/s"}, {"_m", "m"},
                                         {"_s", "s"}};
  if (strcmp(name, "improvement_pct") == 0) {
    snprintf(buf, len, "improvement over M = 0 [%%]");
    return;
  }
  size_t n = strlen(name);
  const char *unit = NULL;
  for (size_t k = 0; k < sizeof units / sizeof units[0] && !unit; k++) {
    size_t u = strlen(units[k][0]);
    if (n > u && strcmp(name + n - u, units[k][0]) == 0) unit = units[k][1], n -= u;
  }
  snprintf(buf, len, "%.*s", (int)n, name);
  for (char *c = buf; *c; c++)
    if (*c == '_') *c = ' ';
  if (unit) snprintf(buf + strlen(buf), len - strlen(buf), " [%s]", unit);
}

/* "+13 %" in a claim's text: its value (NAN: none) */
static double claim_pct(const char *text) {
  for (const char *s = text; *s; s++) {
    if (!(*s == '+' || *s == '-' || (*s >= '0' && *s <= '9'))) continue;
    char *e;
    double v = strtod(s, &e);
    while (*e == ' ') e++;
    if (e != s && *e == '%') return v;
  }
  return NAN;
}

enum { PLOT_EXTRA = 1 + STUDY_MAX_CLAIMS }; /* a panel's lines besides its curves */

/* What the plot is made of: the curves of each panel (the rows of the table), then its zero
 * line and the claims' levels. */
typedef struct study_plot {
  int n_panels, nx, per_panel, stride; /* stride: curves a panel */
  double *xs, *ys, *lines;             /* lines: 4 doubles (x0, x1, y, y) a line */
  mlp_curve *curves;
  mlp_panel *panels;
  char (*labels)[160], (*titles)[128];
  char ylabel[128];
} study_plot;

/* the data's extent in panel k; 0 when it holds no finite point */
static int panel_extent(const study_plot *P, int k, double *x0, double *x1, double *y0,
                        double *y1) {
  *x0 = *y0 = INFINITY;
  *x1 = *y1 = -INFINITY;
  for (int c = 0; c < P->panels[k].n_curves; c++) {
    const mlp_curve *cv = &P->panels[k].curves[c];
    for (int i = 0; i < cv->n; i++)
      if (isfinite(cv->x[i]) && isfinite(cv->y[i])) {
        *x0 = fmin(*x0, cv->x[i]), *x1 = fmax(*x1, cv->x[i]);
        *y0 = fmin(*y0, cv->y[i]), *y1 = fmax(*y1, cv->y[i]);
      }
  }
  return *x0 <= *x1;
}

/* panel k's horizontal lines (the zero line where the data crosses it, and the level each
 * claim of its points states when the figure is a percentage), and its y range, with room at
 * the top for the legend so that the legend hides no point */
static void panel_lines(const study_def *d, study_plot *P, int k, long first_point) {
  mlp_panel *pn = &P->panels[k];
  double x0, x1, y0, y1;
  if (!panel_extent(P, k, &x0, &x1, &y0, &y1)) return;
  int n = pn->n_curves;
  double *ln = P->lines + (size_t)k * PLOT_EXTRA * 4;
  mlp_curve *cv = (mlp_curve *)pn->curves;
  if (y0 < 0.0 && y1 > 0.0) {
    ln[0] = x0, ln[1] = x1, ln[2] = ln[3] = 0.0;
    cv[n++] = (mlp_curve){NULL, ln, ln + 2, 2, 0x808080, MLP_DOTTED, 1.0};
  }
  for (int c = 0; c < d->n_claims && strstr(d->main_fig, "_pct"); c++) {
    double v = claim_pct(d->claims[c].text);
    char buf[512];
    claims_of(d, first_point, buf, sizeof buf);
    if (!isfinite(v) || !strstr(buf, d->claims[c].text)) continue;
    double *l = ln + 4 * (1 + c);
    l[0] = x0, l[1] = x1, l[2] = l[3] = v;
    cv[n++] = (mlp_curve){d->claims[c].text, l, l + 2, 2, 0x000000, MLP_DASHED, 1.5};
    y0 = fmin(y0, v), y1 = fmax(y1, v);
  }
  pn->n_curves = n;
  int entries = 0;
  for (int c = 0; c < n; c++) entries += cv[c].label && cv[c].label[0];
  double span = y1 > y0 ? y1 - y0 : fmax(1.0, fabs(y1));
  double room = 0.04 + 0.075 * entries; /* the legend's share of the height */
  pn->y_fixed = 1;
  pn->ymin = y0 - 0.05 * span;
  pn->ymax = y1 + 0.05 * span + (room / (1.0 - room)) * 1.1 * span;
}

/* the curve of table row r: its label says how many of its points did not converge (those
 * are not drawn: a search that failed is no answer) */
static void row_curve(const study_def *d, char *const *rows, study_plot *P, long r, int split) {
  int nx = P->nx, pan = (int)(r / P->per_panel), c = (int)(r % P->per_panel);
  char label[256];
  row_label(d, table_point(d, r, 0), label, sizeof label);
  const char *sp = split ? strchr(label, ' ') : NULL;
  int bad = 0;
  for (int k = 0; k < nx; k++) {
    long p = table_point(d, r, k);
    P->xs[r * nx + k] = column_x(d, p, rows[p]);
    int ok = row_ok(d, rows[p]);
    bad += rows[p] && !ok;
    P->ys[r * nx + k] = ok ? row_num(d, rows[p], d->main_fig) : NAN;
  }
  /* "model = paper" where one axis names the curves, as the panels' titles name theirs */
  char *lab = P->labels[r];
  int one = d->n_row_axes - split == 1;
  snprintf(lab, sizeof P->labels[r], "%s%s%s", one ? d->axes[d->row_axes[split]].name : "",
           one ? " = " : "", sp ? sp + 1 : label);
  if (bad)
    snprintf(lab + strlen(lab), sizeof P->labels[r] - strlen(lab), " (%d/%d not converged)", bad,
             nx);
  P->curves[(size_t)pan * P->stride + c] =
      (mlp_curve){lab, P->xs + r * nx, P->ys + r * nx, nx, mlp_color(c), MLP_LINE_POINTS, 2.0};
}

static void plot_free(study_plot *P) {
  free(P->xs), free(P->lines), free(P->curves), free(P->panels), free(P->labels), free(P->titles);
}

int study_write_plot(const study_def *d, const char *dir, char *const *rows) {
  /* panels: the first row axis when there are two or more; curves: the rest */
  int split = d->n_row_axes >= 2;
  study_plot P = {.n_panels = split ? d->axes[d->row_axes[0]].n : 1, .nx = d->axes[d->col_axis].n};
  long n_rows = table_rows(d);
  P.per_panel = (int)(n_rows / P.n_panels);
  P.stride = P.per_panel + PLOT_EXTRA;
  P.xs = calloc((size_t)(2 * n_rows * P.nx), sizeof *P.xs);
  P.lines = calloc((size_t)P.n_panels * PLOT_EXTRA * 4, sizeof *P.lines);
  P.curves = calloc((size_t)P.n_panels * P.stride, sizeof *P.curves);
  P.panels = calloc((size_t)P.n_panels, sizeof *P.panels);
  P.labels = calloc((size_t)n_rows, sizeof *P.labels);
  P.titles = calloc((size_t)P.n_panels, sizeof *P.titles);
  if (!P.xs || !P.lines || !P.curves || !P.panels || !P.labels || !P.titles)
    return plot_free(&P), 1;
  P.ys = P.xs + n_rows * P.nx;
  figure_label(d->main_fig, P.ylabel, sizeof P.ylabel);
  const char *xlabel = strstr(d->axes[d->col_axis].param, "M33") ? "M#d33#u/m (as flown)"
                                                                 : d->axes[d->col_axis].name;
  for (long r = 0; r < n_rows; r++) row_curve(d, rows, &P, r, split);
  for (int k = 0; k < P.n_panels; k++) {
    long first = table_point(d, (long)k * P.per_panel, 0);
    int a0 = d->row_axes[0];
    snprintf(P.titles[k], sizeof P.titles[k], "%s = %s", split ? d->axes[a0].name : d->name,
             split ? d->axes[a0].value[study_point_value(d, first, a0)] : "");
    P.panels[k] = (mlp_panel){.title = P.titles[k],
                              .xlabel = xlabel,
                              .ylabel = P.ylabel,
                              .curves = P.curves + (size_t)k * P.stride,
                              .n_curves = P.per_panel,
                              .legend = MLP_LEGEND_TOP_LEFT};
    panel_lines(d, &P, k, first);
  }
  int cols = P.n_panels < 3 ? P.n_panels : 3;
  mlp_figure fig = {
      d->description, (P.n_panels + cols - 1) / cols, cols, P.panels, P.n_panels, 0, 0};
  char path[1200];
  snprintf(path, sizeof path, "%s/study.png", dir);
  int rc = app_write_plot("study", &fig, path);
  plot_free(&P);
  return rc;
}
#else
int study_write_plot(const study_def *d, const char *dir, char *const *rows) {
  (void)d, (void)dir, (void)rows;
  return 0;
}
#endif

/* the rows of every folder; a point in two is named, the first kept; 0 or 2 */
static int gather(const study_def *d, const char *const *dirs, int n, char **rows, long *missing) {
  char **tmp = calloc((size_t)d->n_points, sizeof *tmp);
  int *from = calloc((size_t)d->n_points, sizeof *from);
  if (!tmp || !from) return free(tmp), free(from), 1;
  for (int i = 0; i < n; i++) {
    study_def di;
    int rc = study_dir_def(dirs[i], &di);
    if (rc == -1)
      rc = app_usage_error("study", "merge: %s: no study.ini: not a study folder", dirs[i]);
    if (!rc && (di.hash != d->hash || strcmp(di.name, d->name) != 0)) {
      rc = app_usage_error(
          "study", "merge: %s holds study %s (definition %016llx), %s holds %s (%016llx)", dirs[i],
          di.name, (unsigned long long)di.hash, dirs[0], d->name, (unsigned long long)d->hash);
    }
    if (rc != -1 && rc != 2) study_def_free(&di);
    if (rc) return free(tmp), free(from), rc;
    long found;
    study_read_points(d, dirs[i], tmp, &found);
    for (long p = 0; p < d->n_points; p++) {
      if (!tmp[p]) continue;
      if (rows[p]) {
        char key[512];
        study_point_key(d, p, key, sizeof key);
        fprintf(stderr, "microlift study merge: duplicate point %ld (%s): in %s and %s; %s kept\n",
                p, key, dirs[from[p]], dirs[i], dirs[from[p]]);
        free(tmp[p]);
      } else {
        rows[p] = tmp[p];
        from[p] = i;
      }
    }
  }
  *missing = 0;
  for (long p = 0; p < d->n_points; p++)
    if (!rows[p]) {
      char key[512];
      study_point_key(d, p, key, sizeof key);
      fprintf(stderr, "microlift study merge: missing point %ld (%s)\n", p, key);
      ++*missing;
    }
  free(tmp);
  free(from);
  return 0;
}

int study_merge(const char *const *dirs, int n, const char *out) {
  study_def d;
  int rc = study_dir_def(dirs[0], &d);
  if (rc == -1)
    return app_usage_error("study", "merge: %s: no study.ini: not a study folder", dirs[0]);
  if (rc) return rc;
  char **rows = calloc((size_t)d.n_points, sizeof *rows);
  long missing = 0;
  if (!rows) rc = 1;
  if (!rc) rc = gather(&d, dirs, n, rows, &missing);
  study_def od;
  int orc = rc ? -1 : study_dir_def(out, &od);
  if (orc == 0) {
    if (od.hash != d.hash)
      rc = app_usage_error("study", "merge: --out %s holds another study (%s, %016llx)", out,
                           od.name, (unsigned long long)od.hash);
    study_def_free(&od);
  } else if (orc == 2) {
    rc = 2;
  }
  if (!rc) rc = study_dir_init(&d, out);
  for (long p = 0; p < d.n_points && !rc; p++)
    if (rows[p]) rc = study_write_point(&d, out, p, rows[p]);
  if (!rc) rc = study_write_results(&d, out, rows);
  if (!rc) rc = study_write_table(&d, out, rows, 1);
  if (!rc) rc = study_write_plot(&d, out, rows);
  if (!rc)
    printf("merged %d folders: %ld of %ld points%s; written: %s/results.csv\n", n,
           d.n_points - missing, d.n_points, missing ? " (some missing, named above)" : "", out);
  for (long p = 0; rows && p < d.n_points; p++) free(rows[p]);
  free(rows);
  study_def_free(&d);
  return rc ? rc : missing ? 1 : 0;
}
