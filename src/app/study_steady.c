/* study_steady.c: the rows of modes and trim points. A modes point is `microlift modes` at
 * one speed: the trim it linearizes about, the slowest root of each rigid-body mode (the
 * fields of modes --csv, in its format) and the handling levels; a trim point is one point of
 * `microlift trim`, its row the one trim --csv writes (app_trim_row). */
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "study.h"

enum { N_KINDS = 6, N_MODE_FIELDS = 6 };
static const ml_mode_kind k_kinds[N_KINDS] = {ML_MODE_SHORT_PERIOD, ML_MODE_PHUGOID,
                                              ML_MODE_ROLL,         ML_MODE_SPIRAL,
                                              ML_MODE_DUTCH_ROLL,   ML_MODE_LATERAL_REAL};
static const char *const k_mode_fields[N_MODE_FIELDS] = {"re",      "im",       "period_s",
                                                         "damping", "t_half_s", "t_double_s"};
static const char *const k_hq_names[ML_HQ_N] = {"spiral", "dutch_roll", "roll", "phugoid"};
static const char *const k_hq_at[2] = {"13VS", "minsink"}; /* ml_handling.at[] */

static char g_modes_header[2048], g_trim_header[1024];
static pthread_once_t g_once = PTHREAD_ONCE_INIT;

static void append(char *buf, size_t len, const char *fmt, const char *a, const char *b) {
  size_t n = strlen(buf);
  if (n < len) snprintf(buf + n, len - n, fmt, a, b);
}

static void build_headers(void) {
  char *h = g_modes_header;
  size_t len = sizeof g_modes_header;
  snprintf(h, len,
           "status,M33_kg,M33_over_m,V_mps,h_m,alpha_deg,gamma_deg,de_deg,sink_mps,"
           "trim_residual");
  for (int k = 0; k < N_KINDS; k++)
    for (int f = 0; f < N_MODE_FIELDS; f++)
      append(h, len, ",%s_%s", ml_mode_kind_name(k_kinds[k]), k_mode_fields[f]);
  append(h, len, ",V_S_mps,V_min_sink_mps%s%s", "", "");
  for (int a = 0; a < 2; a++)
    for (int q = 0; q < ML_HQ_N; q++) append(h, len, ",level_%s_%s", k_hq_names[q], k_hq_at[a]);
  append(h, len, ",reversal_s,message,wall_s%s%s", "", "");
  char cols[900];
  app_trim_header(cols, sizeof cols);
  snprintf(g_trim_header, sizeof g_trim_header, "status,M33_kg,M33_over_m,%s,message,wall_s", cols);
}

const char *study_modes_header(void) {
  pthread_once(&g_once, build_headers);
  return g_modes_header;
}

const char *study_trim_header(void) {
  pthread_once(&g_once, build_headers);
  return g_trim_header;
}

/* ",v" as modes --csv writes it, "," where it does not apply (NAN) */
static void num(char *buf, size_t len, double v) {
  size_t n = strlen(buf);
  if (n >= len) return;
  if (isfinite(v))
    snprintf(buf + n, len - n, ",%.10g", v);
  else
    snprintf(buf + n, len - n, ",");
}

static void blanks(char *buf, size_t len, int k) {
  for (int i = 0; i < k; i++) num(buf, len, NAN);
}

static void modes_figures(const ml_modes *md, char *buf, size_t len) {
  const double r2d = 180.0 / M_PI;
  const ml_trim *t = &md->trim;
  double v[4] = {t->alpha * r2d, t->gamma * r2d, t->ctl.de, t->sink};
  for (int i = 0; i < 4; i++) num(buf, len, v[i]);
  size_t n = strlen(buf);
  if (n < len) snprintf(buf + n, len - n, ",%.3e", md->residual);
  for (int k = 0; k < N_KINDS; k++) {
    const ml_mode *mo = ml_modes_slowest(md, k_kinds[k]);
    if (!mo) {
      blanks(buf, len, N_MODE_FIELDS);
      continue;
    }
    double f[N_MODE_FIELDS] = {mo->re,       mo->im,        mo->period_s, mo->damping_ratio,
                               mo->t_half_s, mo->t_double_s};
    for (int i = 0; i < N_MODE_FIELDS; i++) num(buf, len, f[i]);
  }
}

static void handling_figures(const ml_handling *hd, char *buf, size_t len) {
  num(buf, len, hd->V_S);
  num(buf, len, hd->V_min_sink);
  for (int a = 0; a < 2; a++)
    for (int q = 0; q < ML_HQ_N; q++) {
      size_t n = strlen(buf);
      if (n < len) snprintf(buf + n, len - n, ",%d", hd->at[a].level[q]);
    }
  num(buf, len, hd->reversal_s);
}

ml_status study_modes_row(const ml_model *m, double V, double h, double da_rate, int handling,
                          char *buf, size_t len, ml_error *err) {
  ml_modes *md = malloc(sizeof *md);
  ml_handling *hd = malloc(sizeof *hd);
  if (!md || !hd) return free(md), free(hd), ml_fail(err, ML_ERUNTIME, "out of memory");
  ml_error merr = {0}, herr = {0};
  ml_status st = ml_modes_compute(m, V, h, md, &merr);
  ml_status hst = handling ? ml_handling_compute(m, h, da_rate, hd, &herr) : ML_ERUNTIME;
  if (st == ML_EINPUT || hst == ML_EINPUT) {
    *err = st == ML_EINPUT ? merr : herr;
    return free(md), free(hd), ML_EINPUT;
  }
  double M33 = m->ac.apparent_mass[2][2];
  size_t n = strlen(buf);
  snprintf(buf + n, len - n, "%s,%.10g,%.10g,%.10g,%.10g", st == ML_OK ? "ok" : "not trimmed", M33,
           M33 / m->ac.mass_kg, V, h);
  if (st == ML_OK)
    modes_figures(md, buf, len);
  else
    blanks(buf, len, 5 + N_KINDS * N_MODE_FIELDS);
  if (hst == ML_OK)
    handling_figures(hd, buf, len);
  else
    blanks(buf, len, 3 + 2 * ML_HQ_N);
  char msg[600] = "";
  if (st != ML_OK) snprintf(msg, sizeof msg, "%s", merr.msg);
  if (handling && hst != ML_OK)
    snprintf(msg + strlen(msg), sizeof msg - strlen(msg), "%sno handling summary: %s",
             msg[0] ? "; " : "", herr.msg);
  study_csv_text(msg, sizeof msg, msg);
  n = strlen(buf);
  if (n < len) snprintf(buf + n, len - n, ",%s", msg);
  free(md);
  free(hd);
  return ML_OK;
}

ml_status study_trim_row(const ml_model *m, const double v[4], double h, char *buf, size_t len,
                         ml_error *err) {
  const double d2r = M_PI / 180.0;
  ml_trim t;
  ml_error terr = {0};
  ml_status st = ml_trim_steady(m, v[APP_TRIM_V], h, v[APP_TRIM_BETA] * d2r, v[APP_TRIM_DUDX],
                                v[APP_TRIM_DUDY], NULL, &t, &terr);
  if (st == ML_EINPUT) return *err = terr, st;
  double M33 = m->ac.apparent_mass[2][2];
  char row[1024], msg[300];
  app_trim_row(&t, row, sizeof row);
  study_csv_text(msg, sizeof msg, st == ML_OK ? "" : terr.msg);
  size_t n = strlen(buf);
  snprintf(buf + n, len - n, "%s,%.10g,%.10g,%s,%s", st == ML_OK ? "converged" : "not converged",
           M33, M33 / m->ac.mass_kg, row, msg);
  return ML_OK;
}
