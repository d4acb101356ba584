/* control_spline.c: the spline-node control law of the optimal manoeuvres (docs/model.md section 9)
 * and its file form.
 *
 * Each control is a natural cubic spline through its node values (GSL cspline), clipped to
 * the aircraft's limits so the flown law never leaves them, held constant beyond the end
 * nodes. gsl_spline_eval is called without an accelerator (a binary search over at most
 * ML_LAW_MAX_NODES nodes), so evaluation writes nothing and a law can be shared by threads.
 *
 * In a file the law is its nodes, written with 17 significant digits: strtod gives back the
 * same doubles, GSL builds the same coefficients, and a flight flown from the file is the
 * optimizer's flight bit for bit. A linear table of the sampled spline would not be: RK4
 * evaluates the law at half steps. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_spline.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal_core.h"
#include "microlift/core/aircraft.h"
#include "microlift/core/control_law.h"
#include "microlift/core/spline_law.h"
#include "microlift/core/status.h"
#include "microlift/core/text.h"

static const char k_node_marker[] = "law = spline-nodes";
static const char k_sampled_marker[] = "law = sampled";

void ml_spline_law_free(ml_spline_law *law) {
  for (int c = 0; c < 3; c++) {
    if (law->spline[c]) gsl_spline_free(law->spline[c]);
    law->spline[c] = NULL;
  }
}

static ml_status alloc_splines(ml_spline_law *law, ml_error *err) {
  for (int c = 0; c < 3; c++) {
    law->spline[c] = gsl_spline_alloc(gsl_interp_cspline, (size_t)law->n);
    if (!law->spline[c]) {
      ml_spline_law_free(law);
      return ml_fail(err, ML_ERUNTIME, "spline law: out of memory");
    }
  }
  return ML_OK;
}

ml_status ml_spline_law_init(ml_spline_law *law, int n, double T_s, const double limit_deg[3],
                             ml_error *err) {
  memset(law, 0, sizeof *law);
  if (n < 3 || n > ML_LAW_MAX_NODES)
    return ml_fail(err, ML_EINPUT, "spline law: %d nodes: expected 3 to %d", n, ML_LAW_MAX_NODES);
  if (!(T_s > 0.0) || !isfinite(T_s))
    return ml_fail(err, ML_EINPUT, "spline law: duration %g s: expected > 0", T_s);
  law->n = n;
  for (int k = 0; k < n; k++) law->t[k] = (double)k * T_s / (double)(n - 1);
  for (int c = 0; c < 3; c++) law->limit[c] = limit_deg ? limit_deg[c] : INFINITY;
  ml_status st = alloc_splines(law, err);
  if (st == ML_OK) ml_spline_law_update(law);
  return st;
}

void ml_spline_law_update(ml_spline_law *law) {
  for (int c = 0; c < 3; c++) {
    gsl_spline_init(law->spline[c], law->t, law->node[c], (size_t)law->n);
    law->zero[c] = 1;
    for (int k = 0; k < law->n; k++)
      if (law->node[c][k] != 0.0 || signbit(law->node[c][k])) law->zero[c] = 0;
  }
}

ml_controls ml_spline_law_at(const void *p, double t) {
  const ml_spline_law *law = p;
  double u[3];
  /* stage times may pass T by a rounding error; beyond the end nodes the law is held */
  const double t0 = law->t[0], t1 = law->t[law->n - 1];
  double tc = t > t0 ? (t < t1 ? t : t1) : t0; /* fmin(fmax(t, t0), t1), NaN too */
  for (int c = 0; c < 3; c++) {
    /* GSL's spline through +0 nodes is +0 everywhere: y_lo = +0 plus products of zeros */
    double v = law->zero[c] ? 0.0 : gsl_spline_eval(law->spline[c], tc, NULL);
    u[c] = mli_clamp(v, -law->limit[c], law->limit[c]);
  }
  return (ml_controls){u[0], u[1], u[2]};
}

/* The text of a comment line after '#' and blanks, or NULL if the line is not a comment. */
static const char *comment_text(const char *line) {
  while (*line == ' ' || *line == '\t') line++;
  if (*line != '#') return NULL;
  line++;
  while (*line == ' ' || *line == '\t') line++;
  return line;
}

static int starts_with(const char *s, const char *prefix) {
  return strncmp(s, prefix, strlen(prefix)) == 0;
}

int ml_spline_law_is_node_file(const char *text) {
  const char *p = text;
  while (*p) {
    const char *c = comment_text(p);
    if (c && starts_with(c, k_node_marker)) return 1;
    const char *end = strchr(p, '\n');
    if (!end) break;
    p = end + 1;
  }
  return 0;
}

static const char *const k_law_names[4] = {"t_s", "de_deg", "da_deg", "dr_deg"};

ml_status mli_law_header_read(mli_law_header *h, char *const *f, int nf, int max,
                              const char *source, int line, ml_error *err) {
  h->seen = 1;
  h->ncols = nf;
  for (int k = 0; k < 4; k++) h->col[k] = -1;
  for (int c = 0; c < nf && c < max; c++)
    for (int k = 0; k < 4; k++)
      if (strcmp(f[c], k_law_names[k]) == 0) h->col[k] = c;
  for (int k = 0; k < 4; k++)
    if (h->col[k] < 0)
      return ml_fail(err, ML_EINPUT,
                     "%s:%d: header: missing column %s (expected "
                     "t_s,de_deg,da_deg,dr_deg)",
                     source, line, k_law_names[k]);
  return ML_OK;
}

ml_status mli_law_values(const mli_law_header *h, char *const *f, double v[4], const char *source,
                         int line, ml_error *err) {
  for (int k = 0; k < 4; k++)
    if (ml_parse_number(f[h->col[k]], &v[k]))
      return ml_fail(err, ML_EINPUT, "%s:%d: %s: expected a number", source, line, k_law_names[k]);
  return ML_OK;
}

ml_status ml_spline_law_parse(ml_spline_law *law, const char *text, const char *source,
                              ml_error *err) {
  memset(law, 0, sizeof *law);
  for (int c = 0; c < 3; c++) law->limit[c] = INFINITY;
  mli_law_header hdr = {0};
  int line = 0;
  const char *p = text;
  while (*p) {
    line++;
    char buf[4096];
    size_t len = ml_text_line(&p, buf, sizeof buf);
    if (len >= sizeof buf) return ml_fail(err, ML_EINPUT, "%s:%d: line too long", source, line);
    if (len && buf[len - 1] == '\r') buf[len - 1] = '\0';
    const char *com = comment_text(buf);
    if (com) {
      if (starts_with(com, k_sampled_marker)) break; /* the sampled section is for people */
      if (starts_with(com, "limits_deg")) {
        const char *eq = strchr(com, '=');
        char tmp[256];
        snprintf(tmp, sizeof tmp, "%s", eq ? eq + 1 : "");
        char *f[3];
        int nf = ml_csv_split(tmp, f, 3);
        double lim[3];
        if (nf != 3 || ml_parse_number(f[0], &lim[0]) || ml_parse_number(f[1], &lim[1]) ||
            ml_parse_number(f[2], &lim[2]) || lim[0] < 0 || lim[1] < 0 || lim[2] < 0)
          return ml_fail(err, ML_EINPUT,
                         "%s:%d: limits_deg: expected three numbers >= 0 "
                         "(|de|, |da|, |dr| in deg)",
                         source, line);
        for (int c = 0; c < 3; c++) law->limit[c] = lim[c];
      }
      continue;
    }
    const char *s = buf;
    while (*s == ' ' || *s == '\t') s++;
    if (*s == '\0') continue;
    char row[4096];
    snprintf(row, sizeof row, "%s", s);
    char *f[32];
    int nf = ml_csv_split(row, f, 32);
    if (!hdr.seen) {
      ml_status st = mli_law_header_read(&hdr, f, nf, 32, source, line, err);
      if (st != ML_OK) return st;
      continue;
    }
    if (nf != hdr.ncols)
      return ml_fail(err, ML_EINPUT, "%s:%d: expected %d columns, found %d", source, line,
                     hdr.ncols, nf);
    if (law->n == ML_LAW_MAX_NODES)
      return ml_fail(err, ML_EINPUT, "%s:%d: more than %d nodes", source, line, ML_LAW_MAX_NODES);
    double v[4];
    ml_status st = mli_law_values(&hdr, f, v, source, line, err);
    if (st != ML_OK) return st;
    if (!(v[0] >= 0 && v[0] <= ML_LAW_MAX_TIME_S))
      return ml_fail(err, ML_EINPUT, "%s:%d: t_s = %g: expected a time from 0 to %g s", source,
                     line, v[0], ML_LAW_MAX_TIME_S);
    if (law->n > 0 && !(v[0] > law->t[law->n - 1]))
      return ml_fail(err, ML_EINPUT, "%s:%d: t_s = %g: node times must increase", source, line,
                     v[0]);
    law->t[law->n] = v[0];
    for (int c = 0; c < 3; c++) law->node[c][law->n] = v[c + 1];
    law->n++;
  }
  if (law->n < 3)
    return ml_fail(err, ML_EINPUT,
                   "%s: %d nodes: a spline-node law needs at least 3 rows "
                   "t_s,de_deg,da_deg,dr_deg",
                   source, law->n);
  ml_status st = alloc_splines(law, err);
  if (st == ML_OK) ml_spline_law_update(law);
  return st;
}

int ml_spline_law_write(FILE *f, const ml_spline_law *law, const char *comment, double sample_s) {
  if (comment) {
    const char *p = comment;
    while (*p) {
      const char *end = strchr(p, '\n');
      int len = end ? (int)(end - p) : (int)strlen(p);
      fprintf(f, "# %.*s\n", len, p);
      p = end ? end + 1 : p + len;
    }
  }
  fprintf(f,
          "# %s (natural cubic spline through the nodes, clipped to the limits, held "
          "beyond the ends)\n",
          k_node_marker);
  if (isfinite(law->limit[0]) && isfinite(law->limit[1]) && isfinite(law->limit[2]))
    fprintf(f, "# limits_deg = %.17g,%.17g,%.17g\n", law->limit[0], law->limit[1], law->limit[2]);
  fprintf(f, "t_s,de_deg,da_deg,dr_deg\n");
  for (int k = 0; k < law->n; k++)
    fprintf(f, "%.17g,%.17g,%.17g,%.17g\n", law->t[k], law->node[0][k], law->node[1][k],
            law->node[2][k]);
  if (sample_s > 0.0) {
    fprintf(f, "# %s every %g s (for reading and plotting; the nodes above define the law)\n",
            k_sampled_marker, sample_s);
    fprintf(f, "t_s,de_deg,da_deg,dr_deg\n");
    double t0 = law->t[0], t1 = law->t[law->n - 1];
    long n = lround((t1 - t0) / sample_s);
    for (long i = 0; i <= n; i++) {
      double t = i == n ? t1 : t0 + (double)i * sample_s;
      ml_controls c = ml_spline_law_at(law, t);
      fprintf(f, "%.4f,%.6f,%.6f,%.6f\n", t, c.de, c.da, c.dr);
    }
  }
  return ferror(f) ? -1 : 0;
}
