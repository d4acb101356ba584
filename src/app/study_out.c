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
  app_outfile out;
  ml_error err;
  if (app_outfile_open(&out, path, &err) != ML_OK) return app_report("study", ML_ERUNTIME, &err);
  fprintf(out.f, "# microlift study %s, definition hash %016llx, %ld points\npoint", d->name,
          (unsigned long long)d->hash, d->n_points);
  for (int i = 0; i < d->n_axes; i++) fprintf(out.f, ",%s", d->axes[i].name);
  fprintf(out.f, ",%s\n", study_figures_header(d->cmd));
  for (long p = 0; p < d->n_points; p++)
    if (rows[p]) fprintf(out.f, "%ld,%s\n", p, rows[p]);
  return app_report("study", app_outfile_commit(&out, &err), &err);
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
  fprintf(f, "%s: %s\n%s by %s and %s (* not converged, - not run)\n\n", d->name, d->description,
          d->main_fig, head, ca->name);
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
      char cell[40] = "-";
      if (rows[p]) snprintf(cell, sizeof cell, "%.3g%s", v, row_ok(d, rows[p]) ? "" : "*");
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
    fprintf(f, "%-*s %+9.3f %+9.3f %+9.3f %+9.3f %+9.3f %+9.3f  %s\n", w, key,
            row_num(d, r, "ht_gain_M_m") - row_num(d, r, "ht_gain_M0_m"),
            row_num(d, r, "aero_M_m") - row_num(d, r, "aero_M0_m"), row_num(d, r, "microlift_m"),
            row_num(d, r, "flow_m"), row_num(d, r, "artefact_m"), row_num(d, r, "moment_M_m"),
            msg[0] ? msg : st);
  }
}

int study_write_table(const study_def *d, const char *dir, char *const *rows, int print) {
  char path[1200];
  snprintf(path, sizeof path, "%s/table.txt", dir);
  app_outfile out;
  ml_error err;
  if (app_outfile_open(&out, path, &err) != ML_OK) return app_report("study", ML_ERUNTIME, &err);
  print_pivot(d, rows, out.f);
  if (d->cmd == STUDY_OPTIMIZE) print_budget(d, rows, out.f);
  if (print) {
    print_pivot(d, rows, stdout);
    if (d->cmd == STUDY_OPTIMIZE) print_budget(d, rows, stdout);
  }
  return app_report("study", app_outfile_commit(&out, &err), &err);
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

int study_write_plot(const study_def *d, const char *dir, char *const *rows) {
  /* panels: the first row axis when there are two or more; curves: the rest */
  int split = d->n_row_axes >= 2;
  int n_panels = split ? d->axes[d->row_axes[0]].n : 1;
  long n_rows = table_rows(d), per_panel = n_rows / n_panels;
  int nx = d->axes[d->col_axis].n;
  double *xs = calloc((size_t)(2 * n_rows * nx), sizeof *xs);
  mlp_curve *curves = calloc((size_t)(2 * n_rows), sizeof *curves);
  mlp_panel *panels = calloc((size_t)n_panels, sizeof *panels);
  char(*labels)[128] = calloc((size_t)n_rows, sizeof *labels);
  char(*titles)[128] = calloc((size_t)n_panels, sizeof *titles);
  if (!xs || !curves || !panels || !labels || !titles)
    return free(xs), free(curves), free(panels), free(labels), free(titles), 1;
  double *ys = xs + n_rows * nx;
  const char *xlabel = strstr(d->axes[d->col_axis].param, "M33") ? "M#d33#u/m (as flown)"
                                                                 : d->axes[d->col_axis].name;
  for (long r = 0; r < n_rows; r++) {
    int pan = (int)(r / per_panel), c = (int)(r % per_panel);
    char label[256];
    row_label(d, table_point(d, r, 0), label, sizeof label);
    const char *sp = split ? strchr(label, ' ') : NULL;
    snprintf(labels[r], sizeof labels[r], "%s", sp ? sp + 1 : label);
    for (int k = 0; k < nx; k++) {
      long p = table_point(d, r, k);
      xs[r * nx + k] = column_x(d, p, rows[p]);
      ys[r * nx + k] = row_ok(d, rows[p]) ? row_num(d, rows[p], d->main_fig) : NAN;
    }
    curves[r] =
        (mlp_curve){labels[r], xs + r * nx, ys + r * nx, nx, mlp_color(c), MLP_LINE_POINTS, 2.0};
    if (c == 0) {
      int a0 = d->row_axes[0];
      snprintf(titles[pan], sizeof titles[pan], "%s = %s", split ? d->axes[a0].name : d->name,
               split ? d->axes[a0].value[study_point_value(d, table_point(d, r, 0), a0)] : "");
      panels[pan] = (mlp_panel){.title = titles[pan],
                                .xlabel = xlabel,
                                .ylabel = d->main_fig,
                                .curves = curves + r,
                                .n_curves = (int)per_panel,
                                .legend = MLP_LEGEND_TOP_LEFT};
    }
  }
  int cols = n_panels < 3 ? n_panels : 3;
  mlp_figure fig = {d->description, (n_panels + cols - 1) / cols, cols, panels, n_panels, 0, 0};
  char path[1200];
  snprintf(path, sizeof path, "%s/study.png", dir);
  int rc = app_write_plot("study", &fig, path);
  free(xs), free(curves), free(panels), free(labels), free(titles);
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
