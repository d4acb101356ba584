/* internal_analyses.h: what the analyses share and the library's users do not need. */
#ifndef MICROLIFT_INTERNAL_ANALYSES_H
#define MICROLIFT_INTERNAL_ANALYSES_H

#include "internal_core.h"
#include "microlift/analyses/optimize.h"

/* The optimizer's local search on any function (optimize.c), for tests and other problems:
 * maximize out[0] over -1 <= x[i] <= 1 subject to out[1 .. n_eq] = 0 and
 * out[1 + n_eq .. n_eq + n_ineq] <= 0, where fn(ctx, thread, x, out) fills out and returns 0
 * (it is called from o->threads threads at once, thread = 0 .. threads - 1). Uses SLSQP with
 * o's finite differences, tolerance and max_evals. x: start in, optimum out; out (if not
 * NULL): the values there. Returns the nlopt_result code. */
typedef int (*mli_opt_fn)(void *ctx, int thread, const double *x, double *out);
int mli_opt_maximize(mli_opt_fn fn, void *ctx, int nv, int n_eq, int n_ineq,
                     const ml_opt_options *o, double *x, double *out, long *evaluations);

/* The optimizer's problem on m (its step as it is) at unknowns x: the values val[n_out]
 * (gain, final conditions, path maxima) and the Jacobian jac[n_out * nv] (row by row), by its
 * tangent flights (exact 1) or o's finite differences, their flights flown together as the
 * optimizer flies them (exact 0) or each alone (exact -1, the reference); with val or jac
 * NULL only *nv and *n_out. For tests. Returns 0, or -1 (options, memory). */
int mli_opt_jacobian(const ml_model *m, const ml_opt_options *o, const double *x, int exact,
                     double *val, double *jac, int *nv, int *n_out);

/* The seeds of the optimizer's search on m (its step as it is; at most MLI_MAX_SEEDS): their
 * unknowns x[ns * nv] and the values val[ns * n_out] of the first flight of each seed's
 * search, *ns of them. together: the pilots' flights and those first flights flown together
 * (ml_step_batch) as the search flies them; else each alone (ml_step, one flight at a
 * time), the reference. For tests. Returns 0, or -1 (options, memory). */
enum { MLI_MAX_SEEDS = 48 };
int mli_opt_seeds(const ml_model *m, const ml_opt_options *o, int together, double *x, double *val,
                  int *ns);

#endif
