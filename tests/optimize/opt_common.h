/* opt_common.h: helpers of the optimizer tests: load a case, optimize it, measure the flight. */
#ifndef ML_TEST_OPT_COMMON_H
#define ML_TEST_OPT_COMMON_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "microlift.h"

/* A scenario (its name, or its text: starting with '[') with n_sets "--set" overrides and
 * M33 = ratio * m (ratio < 0: as the scenario says); NULL after a message on error. */
static inline ml_model *opt_load_sets(const char *name, double ratio, const char *const *sets,
                                      int n_sets) {
  ml_model *m = malloc(sizeof *m);
  ml_error err;
  if (!m || (name[0] == '[' ? ml_model_parse(m, name, "test scenario", sets, n_sets, &err)
                            : ml_model_load(m, name, sets, n_sets, &err)) != ML_OK) {
    fprintf(stderr, "%s\n", m ? err.msg : "out of memory");
    free(m);
    return NULL;
  }
  if (ratio >= 0) {
    memset(m->ac.apparent_mass, 0, sizeof m->ac.apparent_mass);
    m->ac.apparent_mass[2][2] = ratio * m->ac.mass_kg;
    if (ml_model_finish(m, &err) != ML_OK) {
      fprintf(stderr, "%s\n", err.msg);
      free(m);
      return NULL;
    }
  }
  return m;
}

/* opt_load_sets with sets NULL or one override */
static inline ml_model *opt_load_set(const char *name, double ratio, const char *const *sets) {
  return opt_load_sets(name, ratio, sets, sets ? 1 : 0);
}

/* opt_load_set without overrides */
static inline ml_model *opt_load(const char *name, double ratio) {
  return opt_load_set(name, ratio, NULL);
}

typedef struct opt_case {
  ml_opt_result res;
  double max_ht_rise;    /* largest increase of h_t between 0.05 s samples, m */
  double ht_gain_budget; /* sum of the energy budget's four terms at T, m */
  double max_updraft;    /* largest updraft met, m/s */
  double min_y, max_y;   /* track extent across y, m */
  double prev_ht, t_prev;
  long k;
} opt_case;

static inline void opt_sample(const ml_model *m, const ml_state *s, void *ud) {
  opt_case *c = ud;
  if (c->k++ % 10 != 0) return;
  ml_derived d;
  ml_derive(m, s, &d);
  if (c->k > 1) c->max_ht_rise = fmax(c->max_ht_rise, d.ht - c->prev_ht);
  c->prev_ht = d.ht;
  c->ht_gain_budget = d.ht_gain[0] + d.ht_gain[1] + d.ht_gain[2] + d.ht_gain[3];
  c->max_updraft = fmax(c->max_updraft, d.updraft);
  c->min_y = fmin(c->min_y, s->x.r[1]);
  c->max_y = fmax(c->max_y, s->x.r[1]);
}

/* Optimize scenario name with M33 = ratio m (nodes, max_evals 0: default, sets: NULL or one
 * "--set" override), then fly the optimum and measure it. Returns 0, or -1 on error. */
static inline int opt_run_case(opt_case *c, const char *name, double ratio, int nodes,
                               int max_evals, const char *const *sets) {
  memset(c, 0, sizeof *c);
  c->max_ht_rise = -INFINITY;
  c->min_y = INFINITY;
  c->max_y = -INFINITY;
  ml_model *m = opt_load_set(name, ratio, sets);
  if (!m) return -1;
  ml_error err;
  ml_opt_options o;
  ml_opt_defaults(&o);
  if (nodes) o.nodes = nodes;
  if (max_evals) o.max_evals = max_evals;
  int rc = -1;
  if (ml_optimize(m, &o, NULL, &c->res, &err) == ML_OK) {
    ml_spline_law law;
    if (ml_opt_law(m, &c->res, &law, &err) == ML_OK) {
      ml_control_source src = {.at = ml_spline_law_at, .law = &law};
      ml_state s;
      ml_end end;
      c->k = 0;
      if (ml_fly(m, &src, &s, opt_sample, c, &end, &err) == ML_OK && end == ML_END_DURATION) rc = 0;
      ml_spline_law_free(&law);
    }
  } else {
    fprintf(stderr, "%s\n", err.msg);
  }
  fprintf(stderr,
          "%s M33/m = %g: gain %.4f m, residual %.2e, converged %d, %ld flights, "
          "%.2f s: %s\n",
          name, ratio, c->res.gain_m, c->res.max_residual, c->res.converged, c->res.evaluations,
          c->res.wall_s, c->res.message);
  free(m);
  return rc;
}

#endif
