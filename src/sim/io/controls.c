/* controls.c: control-law tables t_s,de_deg,da_deg,dr_deg (absolute deflections). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "inifile.h"
#include "internal_io.h"
#include "microlift/core/aircraft.h"
#include "microlift/core/control_law.h"
#include "microlift/core/spline_law.h"
#include "microlift/core/status.h"
#include "microlift/core/text.h"
#include "microlift/io/control_table.h"
#include "microlift/io/files.h"

/* The table's four columns, in the order of a row: t, de, da, dr. */
static void columns(ml_control_table *tab, double **col[4]) {
  col[0] = &tab->t;
  col[1] = &tab->de;
  col[2] = &tab->da;
  col[3] = &tab->dr;
}

void ml_control_table_free(ml_control_table *tab) {
  if (tab->spline) {
    ml_spline_law_free(tab->spline);
    free(tab->spline);
  }
  double **col[4];
  columns(tab, col);
  for (int k = 0; k < 4; k++) free(*col[k]);
  memset(tab, 0, sizeof *tab);
}

static int push(ml_control_table *tab, int *cap, const double row[4]) {
  double **col[4];
  columns(tab, col);
  if (tab->n == *cap) {
    int nc = *cap ? 2 * *cap : 64, ok = 1;
    for (int k = 0; k < 4; k++) { /* every column grown (or kept where that fails) */
      double *a = realloc(*col[k], (size_t)nc * sizeof *a);
      if (a)
        *col[k] = a;
      else
        ok = 0;
    }
    if (!ok) return 0;
    *cap = nc;
  }
  for (int k = 0; k < 4; k++) (*col[k])[tab->n] = row[k];
  tab->n++;
  return 1;
}

/* The node form of a spline law (control_spline.c): evaluated as that spline; the rows hold
 * it sampled every 0.01 s (sparser beyond ML_LAW_MAX_SAMPLES samples) for readers of the
 * table. */
static ml_status parse_spline_nodes(ml_control_table *tab, const char *text, const char *source,
                                    ml_error *err) {
  tab->spline = calloc(1, sizeof *tab->spline);
  if (!tab->spline) return ml_fail(err, ML_ERUNTIME, "%s: out of memory", source);
  ml_status st = ml_spline_law_parse(tab->spline, text, source, err);
  if (st != ML_OK) {
    free(tab->spline);
    tab->spline = NULL;
    return st;
  }
  const ml_spline_law *law = tab->spline;
  double t0 = law->t[0], t1 = law->t[law->n - 1];
  double dt = fmax(0.01, (t1 - t0) / ML_LAW_MAX_SAMPLES);
  long n = lround((t1 - t0) / dt);
  int cap = 0;
  for (long i = 0; i <= n; i++) {
    double t = i == n ? t1 : t0 + dt * (double)i;
    ml_controls c = ml_spline_law_at(law, t);
    double row[4] = {t, c.de, c.da, c.dr};
    if (!push(tab, &cap, row)) {
      ml_control_table_free(tab);
      return ml_fail(err, ML_ERUNTIME, "%s: out of memory", source);
    }
  }
  return ML_OK;
}

ml_status ml_control_table_parse(ml_control_table *tab, const char *text, const char *source,
                                 ml_error *err) {
  memset(tab, 0, sizeof *tab);
  int cap = 0, line = 0;
  if (ml_spline_law_is_node_file(text)) return parse_spline_nodes(tab, text, source, err);
  mli_law_header hdr = {0};
  const char *p = text;
  while (*p) {
    line++;
    char buf[4096];
    size_t len = ml_text_line(&p, buf, sizeof buf);
    if (len >= sizeof buf) {
      ml_control_table_free(tab);
      return ml_fail(err, ML_EINPUT, "%s:%d: line too long", source, line);
    }
    if (len && buf[len - 1] == '\r') buf[len - 1] = '\0';
    char *s = buf;
    while (*s == ' ' || *s == '\t') s++;
    if (*s == '\0' || *s == '#') continue;
    char *f[64];
    int nf = ml_csv_split(s, f, 64);
    if (!hdr.seen) { /* extra columns (the optimizer's) are ignored */
      ml_status st = mli_law_header_read(&hdr, f, nf, 64, source, line, err);
      if (st != ML_OK) {
        ml_control_table_free(tab);
        return st;
      }
      continue;
    }
    double row[4] = {0};
    if (nf < hdr.ncols) {
      ml_control_table_free(tab);
      return ml_fail(err, ML_EINPUT, "%s:%d: expected %d columns", source, line, hdr.ncols);
    }
    ml_status st = mli_law_values(&hdr, f, row, source, line, err);
    if (st != ML_OK) {
      ml_control_table_free(tab);
      return st;
    }
    if (tab->n > 0 && row[0] < tab->t[tab->n - 1]) {
      ml_control_table_free(tab);
      return ml_fail(err, ML_EINPUT, "%s:%d: t_s = %g: times must not decrease", source, line,
                     row[0]);
    }
    if (tab->n == ML_TABLE_MAX_ROWS) {
      ml_control_table_free(tab);
      return ml_fail(err, ML_EINPUT, "%s:%d: more than %d rows", source, line, ML_TABLE_MAX_ROWS);
    }
    if (!push(tab, &cap, row)) {
      ml_control_table_free(tab);
      return ml_fail(err, ML_ERUNTIME, "%s: out of memory", source);
    }
  }
  if (tab->n == 0) {
    ml_control_table_free(tab);
    return ml_fail(err, ML_EINPUT,
                   "%s: no rows (expected a header t_s,de_deg,da_deg,dr_deg "
                   "and at least one row)",
                   source);
  }
  return ML_OK;
}

ml_status ml_control_table_load(ml_control_table *tab, const char *path, ml_error *err) {
  ml_file_text f;
  ml_status st = ml_file_read(&f, ML_FILE_CONTROLS, path, NULL, err);
  if (st == ML_OK)
    st = ml_control_table_parse(tab, f.text, f.source, err);
  else
    memset(tab, 0, sizeof *tab);
  ml_file_text_free(&f);
  return st;
}

/* The table at t, right-continuous where two rows share a time. */
static ml_controls table_right(const ml_control_table *tab, double t) {
  if (tab->spline) return ml_spline_law_at(tab->spline, t);
  ml_controls c = {0, 0, 0};
  int n = tab->n;
  if (n == 0) return c;
  int i;
  if (t < tab->t[0]) {
    i = 0;
  } else if (t >= tab->t[n - 1]) {
    i = n - 1;
  } else {
    /* last row with t_i <= t: right-continuous where two rows share a time */
    int lo = 0, hi = n - 1;
    while (hi - lo > 1) {
      int mid = (lo + hi) / 2;
      if (tab->t[mid] <= t)
        lo = mid;
      else
        hi = mid;
    }
    i = lo;
    double span = tab->t[i + 1] - tab->t[i];
    double f = span > 0 ? (t - tab->t[i]) / span : 0.0;
    c.de = tab->de[i] + f * (tab->de[i + 1] - tab->de[i]);
    c.da = tab->da[i] + f * (tab->da[i + 1] - tab->da[i]);
    c.dr = tab->dr[i] + f * (tab->dr[i + 1] - tab->dr[i]);
    return c;
  }
  c.de = tab->de[i];
  c.da = tab->da[i];
  c.dr = tab->dr[i];
  return c;
}

/* A step's end is the step count's time (ml_time_at), the decimal time of a whole number of
 * steps to the bit: a jump at a step's end is at that time exactly, with no window. */
ml_controls ml_control_table_at(const void *law, double t) { return table_right(law, t); }

ml_controls ml_control_table_left(const void *law, double t) {
  const ml_control_table *tab = law;
  if (tab->spline) return ml_spline_law_at(tab->spline, t);
  int n = tab->n;
  if (n == 0 || t <= tab->t[0] || t > tab->t[n - 1]) return table_right(tab, t);
  /* first row with t_i >= t: the value approached from the left of a jump at t */
  int lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    int mid = (lo + hi) / 2;
    if (tab->t[mid] >= t)
      hi = mid;
    else
      lo = mid;
  }
  double span = tab->t[hi] - tab->t[lo];
  double f = span > 0 ? (t - tab->t[lo]) / span : 1.0;
  if (f == 1.0) return (ml_controls){tab->de[hi], tab->da[hi], tab->dr[hi]};
  return (ml_controls){tab->de[lo] + f * (tab->de[hi] - tab->de[lo]),
                       tab->da[lo] + f * (tab->da[hi] - tab->da[lo]),
                       tab->dr[lo] + f * (tab->dr[hi] - tab->dr[lo])};
}

ml_control_source ml_control_table_source(const ml_control_table *tab) {
  return (ml_control_source){ml_control_table_at, tab, ml_control_table_left};
}
