/* microlift/analyses/optimize.h: optimal manoeuvres (part of microlift.h). */
#ifndef MICROLIFT_ANALYSES_OPTIMIZE_H
#define MICROLIFT_ANALYSES_OPTIMIZE_H

#include "microlift/core/model.h"
#include "microlift/core/spline_law.h"
#include "microlift/core/status.h"
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* docs/model.md section 9: maximize the final altitude over control laws given as node values
 * joined by a natural cubic spline, subject to final conditions (the scenario's [goal]) and path
 * constraints. */

typedef struct ml_opt_options {
  int nodes;       /* nodes per control (default 10) */
  int threads;     /* finite-difference workers (default 2) */
  int restarts;    /* extra local searches from perturbed seeds (default 0) */
  uint64_t seed;   /* of the restarts' perturbations (deterministic) */
  int max_evals;   /* objective evaluations per local search (default 400) */
  int central;     /* central differences (default forward) */
  int fd_only;     /* 1: finite differences even where exact gradients are written (0) */
  int search;      /* 1: seed with turns and S-turns and keep the best (default); 0: start
                      from the warm start or the trimmed controls only */
  double fd_step;  /* finite-difference step on node values scaled by their limit (1e-6) */
  double tol;      /* feasibility asked of the solver, scaled units (1e-7) */
  int coarse;      /* search on a step this many times the scenario's, then refine the
                      optimum on the scenario's step (1: off; default 0: automatic, 4 in
                      calm air, else as large as keeps G's RK4 accurate up to 20 m/s) */
  double accept;   /* converged only if every final residual <= accept (1e-4) */
  double sample_s; /* path-constraint sampling interval, s (0.05) */
  double window_s; /* path constraints: max over windows of this length, s (0.5) */
  double alpha_max_deg, beta_max_deg, theta_max_deg, phi_max_deg; /* 25, 15, 60, 60 */
  /* progress (may be NULL: silent): called from the calling thread after each stage of the
   * search with a one-line report (no newline), ctx passed back */
  void (*progress)(void *ctx, const char *line);
  void *progress_ctx;
} ml_opt_options;
void ml_opt_defaults(ml_opt_options *o);

/* A local or global optimum found, with what its flight achieves. */
typedef struct ml_opt_result {
  int n;                            /* nodes per control */
  double node[3][ML_LAW_MAX_NODES]; /* de, da, dr node values, deg */
  double h0_m, hT_m, gain_m;        /* h(0), h(T), h(T) - h(0) */
  double ht_gain_m;                 /* h_t(T) - h_t(0) */
  double residual[ML_GOAL_N];       /* final value - goal, m/s, deg, deg/s (0 if not imposed) */
  double max_residual;              /* max |residual| */
  double path_excess;               /* worst excess over a path limit, deg (<= 0: inside) */
  int converged;                    /* solver stopped at a tolerance, feasible within accept */
  int nlopt_code;                   /* the last local search's nlopt_result */
  long evaluations;                 /* simulated flights (a tangent flight counts as one) */
  long tangent_flights;             /* of which tangent-linear flights (exact gradients) */
  long gradients;                   /* Jacobians evaluated (values and constraints) */
  char gradient_method[128];        /* "exact (...)" or "finite differences (why)" */
  double wall_s;
  char message[256];
} ml_opt_result;

/* Optimize the model's [goal] (objective max_altitude) over spline-node laws. warm (NULL for
 * none) is a starting law, e.g. the optimum of a related problem (continuation); with search
 * on, seeds are tried too and the best feasible optimum is kept. Returns ML_OK with
 * res->converged telling whether it succeeded (the best attempt is in res either way), or an
 * error for bad input (no goal, bad options). */
ml_status ml_optimize(const ml_model *m, const ml_opt_options *o, const ml_opt_result *warm,
                      ml_opt_result *res, ml_error *err);

/* The law of a result (over [0, duration] of m, clipped to m's limits). */
ml_status ml_opt_law(const ml_model *m, const ml_opt_result *r, ml_spline_law *law, ml_error *err);

#ifdef __cplusplus
}
#endif

#ifdef __cplusplus
}
#endif

#endif
