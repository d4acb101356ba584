/* study_point.c: one point of a study, run in-process through the library as the command
 * runs it (optimize: the M = 0 run, then the M run continued from its optimum; sim: the
 * scenario flown with its trimmed controls held; modes and trim: study_steady.c), and its
 * summary figures as a CSV row. A point's command line is parsed with the command's own
 * option table (app_optimize_args, app_modes_args, app_trim_args) less the rows that write
 * files or print, so a study takes exactly the options the command takes.
 *
 * Everything here is re-entrant: the model is loaded per point, the optimizer keeps its
 * state (and its NLopt objects) per call, so points run on threads side by side. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "app.h"
#include "study.h"

static const char k_opt_header[] =
    "status,M33_kg,M33_over_m,gain_M0_m,gain_M_m,improvement_pct,converged,converged_M0,"
    "converged_M,max_residual,evaluations,ht_gain_M0_m,ht_gain_M_m,aero_M0_m,aero_M_m,"
    "microlift_m,flow_m,artefact_m,moment_M_m,air_M0_m,air_M_m,message,wall_s";
static const char k_sim_header[] =
    "status,M33_kg,M33_over_m,h0_m,hT_m,gain_m,ht_gain_m,aero_m,microlift_m,flow_m,artefact_m,"
    "moment_m,air_m,message,wall_s";

enum { ROW_LEN = 8192 }; /* a row's buffer */

static const char *const k_cmd_names[STUDY_NCMD] = {"optimize", "sim", "modes", "trim"};
static const char *const k_default_figures[STUDY_NCMD] = {"improvement_pct", "gain_m",
                                                          "spiral_t_double_s", "sink_mps"};

const char *study_cmd_name(study_cmd cmd) { return k_cmd_names[cmd]; }
const char *study_default_figure(study_cmd cmd) { return k_default_figures[cmd]; }

const char *study_figures_header(study_cmd cmd) {
  switch (cmd) {
  case STUDY_OPTIMIZE:
    return k_opt_header;
  case STUDY_SIM:
    return k_sim_header;
  case STUDY_MODES:
    return study_modes_header();
  default:
    return study_trim_header();
  }
}

/* what a point's command line holds */
typedef struct point_opts {
  app_optimize_opts opt;  /* optimize */
  double ratio, duration; /* sim */
  app_modes_opts modes;
  double V, h; /* modes: the one speed, the altitude */
  app_trim_opts trim;
  double tv[APP_TRIM_NVAR]; /* trim: the one V, beta, dU/dx_B, dU/dy_B */
} point_opts;

/* sim's options a point takes (sim's own table has none but these that do not write files) */
static int sim_args(int argc, char **argv, point_opts *c, app_args *args) {
  const app_opt rows[] = {
      APP_OPT_DURATION(&c->duration),
      APP_OPT_M33_RATIO(&c->ratio, "", "the scenario's"),
      APP_OPT_SET,
      APP_OPT_END,
  };
  const app_cmd_spec spec = {.name = "sim",
                             .usage = "SCENARIO [options]",
                             .about = "A study's point.\n",
                             .opts = rows,
                             .positional = "SCENARIO"};
  return app_parse(&spec, argc, argv, args);
}

static int point_args(study_cmd cmd, int argc, char **argv, point_opts *c, app_args *args) {
  memset(c, 0, sizeof *c);
  c->ratio = c->duration = NAN;
  switch (cmd) { /* each command's args store its defaults */
  case STUDY_OPTIMIZE:
    return app_optimize_args(argc, argv, &c->opt, args, 1);
  case STUDY_SIM:
    return sim_args(argc, argv, c, args);
  case STUDY_MODES:
    return app_modes_args(argc, argv, &c->modes, args, 1);
  default:
    return app_trim_args(argc, argv, &c->trim, args, 1);
  }
}

/* a scenario's model with the sets and the M33/m ratio (NAN: none) */
static ml_status scenario_model(ml_model *m, const app_args *a, double ratio, ml_error *err) {
  if (!a->positional)
    return ml_fail(err, ML_EINPUT, "no scenario: give [study] scenario or a scenario axis");
  ml_status st = ml_model_load(m, a->positional, a->sets, a->n_sets, err);
  if (st != ML_OK || !isfinite(ratio)) return st;
  ml_aircraft_set_M33(&m->ac, ratio * m->ac.mass_kg);
  return ml_model_finish(m, err);
}

/* modes at one speed: --V one number (the scenario's initial speed without it) */
static ml_status modes_model(ml_model *m, const app_args *a, point_opts *c, ml_error *err) {
  const app_modes_opts *o = &c->modes;
  ml_status st = app_modes_model(m, a->positional, a->sets, a->n_sets, o->m33, err);
  if (st != ML_OK) return st;
  c->V = m->init.V_mps;
  if (o->v_text && ml_parse_number(o->v_text, &c->V) != 0)
    return ml_fail(err, ML_EINPUT, "--V %s: a point takes one speed (make the speeds an axis)",
                   o->v_text);
  c->h = isfinite(o->h) ? o->h : m->init.h_m;
  return ML_OK;
}

/* trim at one point: each of --V, --beta, --dUdx, --dUdy one value */
static ml_status trim_model(ml_model *m, const app_args *a, point_opts *c, ml_error *err) {
  static const char *const names[APP_TRIM_NVAR] = {"--V", "--beta", "--dUdx", "--dUdy"};
  if (a->positional) return ml_fail(err, ML_EINPUT, "trim takes no scenario (give --aircraft)");
  for (int k = 0; k < APP_TRIM_NVAR; k++) {
    if (c->trim.val[k].n != 1)
      return ml_fail(err, ML_EINPUT, "%s: a point takes one value (make the values an axis)",
                     names[k]);
    c->tv[k] = c->trim.val[k].v[0];
  }
  c->h = c->trim.h;
  return app_trim_model(m, &c->trim, err);
}

/* The point's model (with its --set overrides and --M33-over-m) into m, its options into c;
 * 0, 2 (bad input, message in err) or 1 (the machine). */
static int point_model(const study_def *d, long p, ml_model *m, point_opts *c, ml_error *err) {
  char **argv;
  if (study_point_argv(d, p, &argv)) return 1;
  int argc = 0;
  while (argv[argc]) argc++;
  app_args args;
  int rc = point_args(d->cmd, argc, argv, c, &args);
  ml_status st = ML_OK;
  if (rc)
    st = ml_fail(err, ML_EINPUT, "bad options (the message above)");
  else if (d->cmd == STUDY_MODES)
    st = modes_model(m, &args, c, err);
  else if (d->cmd == STUDY_TRIM)
    st = trim_model(m, &args, c, err);
  else
    st = scenario_model(m, &args, d->cmd == STUDY_SIM ? c->ratio : c->opt.ratio, err);
  if (st == ML_OK && d->cmd == STUDY_SIM && isfinite(c->duration)) m->duration_s = c->duration;
  if (st == ML_OK && d->cmd == STUDY_OPTIMIZE && !m->goal.present)
    st = ml_fail(err, ML_EINPUT, "%s: no [goal] section: optimize needs one", m->source);
  app_args_end(&args, 0);
  study_argv_free(argv);
  return st == ML_OK ? 0 : st == ML_EINPUT ? 2 : 1;
}

/* the axes' values, then the figures */
static void row_start(const study_def *d, long p, char *buf, size_t len) {
  buf[0] = '\0';
  for (int i = 0; i < d->n_axes; i++) {
    size_t n = strlen(buf);
    snprintf(buf + n, len - n, "%s,", d->axes[i].value[study_point_value(d, p, i)]);
  }
}

void study_csv_text(char *dst, size_t len, const char *s) {
  size_t n = 0;
  for (; *s && n + 1 < len; s++) dst[n++] = (*s == ',' || *s == '\n') ? ';' : *s == '"' ? '\'' : *s;
  dst[n] = '\0';
}

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* the state at T of the law flown as `sim --controls` flies it, derived */
static ml_status fly_law(const ml_model *m, const ml_opt_result *r, ml_derived *dT, ml_error *err) {
  ml_spline_law law;
  ml_status st = ml_opt_law(m, r, &law, err);
  if (st != ML_OK) return st;
  ml_control_source src = {.at = ml_spline_law_at, .law = &law};
  ml_state s;
  /* a flight that diverges keeps its last finite state: the budget is read there, and the
   * optimizer's own message says the attempt failed */
  ml_fly(m, &src, &s, NULL, NULL, NULL, err);
  ml_derive(m, &s, dT);
  ml_spline_law_free(&law);
  return ML_OK;
}

typedef struct opt_runs {
  ml_opt_result r[2]; /* M0, M */
  ml_derived dT[2];
  double M33_kg, ratio;
} opt_runs;

/* The M = 0 problem of model m into m0 (allocated by the caller): m with M = 0. With M = 0 the
 * apparent-mass model is never consulted (has_apparent_mass guards each of its terms), so it
 * is set to one value: the M = 0 problems of points that differ only in it are then the same
 * bytes, and study_cache.c shares one run among them. */
static ml_status m0_model(const ml_model *m, ml_model *m0, ml_error *err) {
  memcpy(m0, m, sizeof *m);
  ml_aircraft_set_M33(&m0->ac, 0.0);
  m0->ac.apparent_mass_model = ML_AMM_TRANSLATIONAL;
  return ml_model_finish(m0, err);
}

/* the M = 0 run, for the cache: the optimum and its flight */
static void m0_compute(void *ctx, const ml_model *m0, const ml_opt_options *o, study_m0 *out) {
  (void)ctx;
  memset(out, 0, sizeof *out);
  out->st = ml_optimize(m0, o, NULL, &out->r, &out->err);
  if (out->st == ML_OK) out->st = fly_law(m0, &out->r, &out->dT, &out->err);
}

/* the two runs of optimize: M = 0 (shared through the cache), then M continued from its
 * optimum */
static ml_status optimize_runs(const ml_model *m, const ml_opt_options *o, study_m0_cache *cache,
                               opt_runs *R, ml_error *err) {
  ml_model *m0 = calloc(1, sizeof *m0);
  if (!m0) return ml_fail(err, ML_ERUNTIME, "out of memory");
  ml_status st = m0_model(m, m0, err);
  study_m0 a;
  if (st == ML_OK) {
    if (cache && study_m0_get(cache, m0, o, m0_compute, NULL, &a))
      st = ml_fail(err, ML_ERUNTIME, "out of memory");
    else if (!cache)
      m0_compute(NULL, m0, o, &a);
  }
  if (st == ML_OK && (st = a.st) != ML_OK) *err = a.err;
  if (st == ML_OK) {
    R->r[0] = a.r;
    R->dT[0] = a.dT;
    st = ml_optimize(m, o, &R->r[0], &R->r[1], err);
  }
  if (st == ML_OK) st = fly_law(m, &R->r[1], &R->dT[1], err);
  free(m0);
  R->M33_kg = m->ac.apparent_mass[2][2];
  R->ratio = R->M33_kg / m->ac.mass_kg;
  return st;
}

int study_point_check(const study_def *d, long p, uint64_t *m0_key, uint64_t *fly_key,
                      ml_model **keep) {
  ml_model *m = calloc(1, sizeof *m), *m0 = calloc(1, sizeof *m0);
  if (!m || !m0) return free(m), free(m0), 1;
  point_opts c;
  ml_error err = {0};
  int rc = point_model(d, p, m, &c, &err);
  *m0_key = *fly_key = 0;
  if (rc == 0 && d->cmd == STUDY_OPTIMIZE && m0_model(m, m0, &err) == ML_OK)
    *m0_key = study_m0_key(m0, &c.opt.o);
  if (rc == 0 && d->cmd == STUDY_SIM) *fly_key = ml_model_flight_hash(m) | 1; /* never 0 */
  if (rc == 0 && d->cmd == STUDY_SIM && keep) *keep = m, m = NULL;
  free(m);
  free(m0);
  if (rc) {
    char key[512];
    study_point_key(d, p, key, sizeof key);
    fprintf(stderr, "microlift study: %s: point %ld (%s): %s\n", d->source, p, key, err.msg);
  }
  return rc;
}

static void optimize_row(const opt_runs *R, char *buf, size_t len) {
  const ml_opt_result *a = &R->r[0], *b = &R->r[1];
  const double *g0 = R->dT[0].ht_gain, *g1 = R->dT[1].ht_gain;
  int conv = a->converged && b->converged;
  double imp = a->gain_m != 0.0 ? 100.0 * (b->gain_m - a->gain_m) / fabs(a->gain_m) : NAN;
  char msg[300];
  study_csv_text(msg, sizeof msg, conv ? "" : !b->converged ? b->message : a->message);
  size_t n = strlen(buf);
  snprintf(buf + n, len - n,
           "%s,%.6g,%.6g,%.6f,%.6f,%.4f,%d,%d,%d,%.3e,%ld,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,"
           "%.6f,%.6f,%.6f,%s",
           conv ? "converged" : "not converged", R->M33_kg, R->ratio, a->gain_m, b->gain_m, imp,
           conv, a->converged, b->converged, fmax(a->max_residual, b->max_residual),
           a->evaluations + b->evaluations, a->ht_gain_m, b->ht_gain_m, g0[ML_WORK_AERO],
           g1[ML_WORK_AERO], g1[ML_WORK_MICROLIFT], g1[ML_WORK_APPARENT] - g1[ML_WORK_ARTEFACT],
           g1[ML_WORK_ARTEFACT], g1[ML_WORK_MOMENT], g0[ML_WORK_AIR], g1[ML_WORK_AIR], msg);
}

static void sim_row(const ml_model *m, const ml_state *s0, const ml_state *s, char *buf,
                    size_t len) {
  ml_derived d0, d;
  ml_derive(m, s0, &d0);
  ml_derive(m, s, &d);
  const double *g = d.ht_gain;
  size_t n = strlen(buf);
  snprintf(buf + n, len - n, "ok,%.6g,%.6g,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,",
           m->ac.apparent_mass[2][2], m->ac.apparent_mass[2][2] / m->ac.mass_kg, d0.h, d.h,
           d.h - d0.h, d.ht - d0.ht, g[ML_WORK_AERO], g[ML_WORK_MICROLIFT],
           g[ML_WORK_APPARENT] - g[ML_WORK_ARTEFACT], g[ML_WORK_ARTEFACT], g[ML_WORK_MOMENT],
           g[ML_WORK_AIR]);
}

/* a point that failed its input or the run: a row that says so, the figures empty (all the
 * header's but status, message and wall_s) */
static void error_row(study_cmd cmd, const char *why, char *buf, size_t len) {
  char msg[300];
  study_csv_text(msg, sizeof msg, why);
  int n_empty = -2;
  for (const char *h = study_figures_header(cmd); *h; h++) n_empty += *h == ',';
  size_t n = strlen(buf);
  n += (size_t)snprintf(buf + n, len - n, "error,");
  for (int i = 0; i < n_empty && n < len; i++) n += (size_t)snprintf(buf + n, len - n, ",");
  snprintf(buf + n, len - n, "%s", msg);
}

/* the command's figures after the axes' values in buf (a command other than sim:
 * sim_together flies those); ML_OK, or the failure (err) that makes the point an error row */
static ml_status point_figures(const study_def *d, ml_model *m, point_opts *c, int threads,
                               study_m0_cache *cache, char *buf, size_t len, ml_error *err) {
  ml_status st;
  if (d->cmd == STUDY_OPTIMIZE) {
    c->opt.o.threads = threads;
    opt_runs R;
    memset(&R, 0, sizeof R);
    if ((st = optimize_runs(m, &c->opt.o, cache, &R, err)) == ML_OK) optimize_row(&R, buf, len);
  } else if (d->cmd == STUDY_MODES) {
    st = study_modes_row(m, c->V, c->h, c->modes.da_rate, !c->modes.no_hq, buf, len, err);
  } else {
    st = study_trim_row(m, c->tv, c->h, buf, len, err);
  }
  return st;
}

/* a point's row under way: its buffer, model, options and what went wrong */
typedef struct point_run {
  char *buf;
  ml_model *m;
  point_opts c;
  ml_error err;
  int rc; /* 0, 2 its input failed (an error row), 1 the machine */
} point_run;

/* point p's row begun, its model the one checked (kept, taken here) or loaded now */
static void point_begin(const study_def *d, long p, ml_model *kept, point_run *r) {
  memset(r, 0, sizeof *r);
  r->buf = malloc(ROW_LEN);
  r->m = kept ? kept : calloc(1, sizeof *r->m);
  r->rc = !r->buf || !r->m;
  if (r->rc) return;
  row_start(d, p, r->buf, ROW_LEN);
  if (!kept) r->rc = point_model(d, p, r->m, &r->c, &r->err);
}

/* the row's end (an error row if the point failed), its wall time; NULL on rc 1 */
static char *point_end(const study_def *d, point_run *r, double wall) {
  char *buf = r->buf;
  if (r->rc == 1) {
    free(buf);
    buf = NULL;
  } else {
    if (r->rc) error_row(d->cmd, r->err.msg, buf, ROW_LEN);
    size_t n = strlen(buf);
    snprintf(buf + n, ROW_LEN - n, ",%.3f", wall);
  }
  free(r->m);
  return buf;
}

/* The sim points of r[] whose models fly alike flown together (ml_fly_batch: each flight the
 * bits ml_fly gives it alone), their rows; 0, or 1 out of memory. */
static int sim_together(point_run *r, int n) {
  enum { N = STUDY_BATCH };
  const ml_model *pm[N];
  ml_control_source held[N]; /* the trimmed controls, as sim without --controls */
  const ml_control_source *ps[N];
  ml_state s0[N], s[N];
  ml_end end[N];
  ml_status st[N];
  ml_error err[N];
  int idx[N], nf = 0;
  for (int i = 0; i < n; i++) {
    if (r[i].rc) continue;
    if (ml_state_init(r[i].m, &s0[nf], &r[i].err) != ML_OK) {
      r[i].rc = 2;
      continue;
    }
    held[nf] = (ml_control_source){0};
    ps[nf] = &held[nf];
    pm[nf] = r[i].m;
    idx[nf++] = i;
  }
  if (nf > 0 && ml_fly_batch(nf, pm, ps, s, end, st, err) != ML_OK) return 1;
  for (int j = 0; j < nf; j++) {
    point_run *q = &r[idx[j]];
    if (st[j] == ML_OK) {
      sim_row(q->m, &s0[j], &s[j], q->buf, ROW_LEN);
    } else {
      q->err = err[j]; /* a flight that failed (out of memory too) is a row that says so */
      q->rc = 2;
    }
  }
  return 0;
}

int study_points_run(const study_def *d, const long *p, int n, ml_model **kept, int threads,
                     study_m0_cache *cache, char **csv) {
  double t0 = now_s();
  point_run r[STUDY_BATCH];
  if (n < 1 || n > STUDY_BATCH || (n > 1 && d->cmd != STUDY_SIM)) {
    for (int i = 0; i < n && i < STUDY_BATCH; i++) free(kept[i]);
    return 1;
  }
  for (int i = 0; i < n; i++) point_begin(d, p[i], d->cmd == STUDY_SIM ? kept[i] : NULL, &r[i]);
  int bad = 0;
  if (d->cmd == STUDY_SIM) {
    bad = sim_together(r, n);
  } else if (r[0].rc == 0 && point_figures(d, r[0].m, &r[0].c, threads, cache, r[0].buf, ROW_LEN,
                                           &r[0].err) != ML_OK) {
    r[0].rc = 2;
  }
  /* points flown together share their wall time */
  double wall = (now_s() - t0) / n;
  for (int i = 0; i < n; i++) {
    if (bad) r[i].rc = 1;
    csv[i] = point_end(d, &r[i], wall);
    bad |= !csv[i];
  }
  if (bad)
    for (int i = 0; i < n; i++) free(csv[i]), csv[i] = NULL;
  return bad;
}
