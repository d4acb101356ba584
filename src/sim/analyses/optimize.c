/* optimize.c: optimal manoeuvres (docs/model.md section 9). Maximize h(T) over spline-node control
 * laws, subject to the final conditions of the scenario's [goal] and to path constraints.
 *
 * Unknowns: the node values of de (and da, dr unless the goal keeps the vertical plane),
 * scaled by the control limits to [-1, 1], which are the bounds. NLopt's SLSQP solves
 *   max  h(T) - h(0)
 *   s.t. final V - V_goal = 0 (m/s), beta, phi, psi, theta - goal = 0 (deg), p, q, r = 0 (deg/s)
 *        max over each window of the samples of |alpha| - 25, |beta| - 15, |theta| - 60,
 *        |phi| - 60 <= 0 (deg), samples every sample_s (0.05 s), windows of window_s (0.5 s).
 * One flight gives the objective and all constraints; NLopt asks for them one after the
 * other at the same point, so the values (and the Jacobian) are cached per point.
 *
 * Gradients: exact, by tangent-linear flights (tangent.c): one flight carries the derivatives
 * of its state with respect to MLT_W node values, so a Jacobian costs ceil(unknowns / MLT_W)
 * tangent flights, shared among threads; asked at a new point, the first of them gives the
 * values there too (it flies the value flight's flight, to the bit). When asked (fd_only), they
 * are forward (or central) finite differences of the whole flight, one flight per unknown,
 * flown together (ml_step_batch, each flight the bits it has alone). The result says which
 * (gradient_method). The model is const and shared; each thread has its own law and state.
 * The result does not depend on the number of threads.
 *
 * Poor local optima: with search on, the solver starts from several seeds (the trimmed
 * glide, and turns or S-turns flown by a simple heading-hold pilot, its controls fitted
 * by the law's spline in least squares whatever the node count), screens them with a
 * short budget and polishes the most promising; a warm start (continuation from a related
 * optimum) replaces the seeds; restarts add searches from deterministic perturbations of
 * the best. Only a feasible optimum counts as one.
 *
 * Speed: the search may fly a coarser step (where the reduced-gradient equation allows it);
 * its optimum is then carried to the scenario's step by a Gauss-Newton projection onto the
 * final conditions, and the result is always the flight on the scenario's step, as `sim`
 * flies it. */
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_spline.h>
#include <math.h>
#include <nlopt.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "internal_analyses.h"
#include "microlift/analyses/optimize.h"
#include "microlift/core/aircraft.h"
#include "microlift/core/control_law.h"
#include "microlift/core/derived.h"
#include "microlift/core/model.h"
#include "microlift/core/spline_law.h"
#include "microlift/core/state.h"
#include "microlift/core/status.h"
#include "microlift/core/step.h"
#include "microlift/core/wind.h"
#include "microlift/flight/session.h"

/* FD_BATCH: the finite-difference flights a thread flies together (ml_step_batch) */
enum { MAX_THREADS = 16, MAX_SEEDS = MLI_MAX_SEEDS, FD_BATCH = 2 * ML_BATCH_LANES };
/* the seeds a heading-hold pilot flies: two turns, two S-turns */
enum { MAX_PILOTS = 4 };

static const double k_r2d = 180.0 / M_PI;

void ml_opt_defaults(ml_opt_options *o) {
  /* what is not named is 0 (forward differences, no coarse pass, no progress callback) */
  *o = (ml_opt_options){.nodes = 10,
                        .threads = 2,
                        .seed = 1,
                        .max_evals = 400,
                        .search = 1,
                        .fd_step = 1e-6,
                        .tol = 1e-7,
                        .accept = 1e-4,
                        .sample_s = 0.05,
                        .window_s = 0.5,
                        .alpha_max_deg = 25,
                        .beta_max_deg = 15,
                        .theta_max_deg = 60,
                        .phi_max_deg = 60};
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ------------------------------------------------------------------ the problem */

enum { PATH_ALPHA, PATH_BETA, PATH_THETA, PATH_PHI, PATH_N };

typedef struct problem {
  const ml_model *m;
  const ml_opt_options *o;
  ml_state s0; /* the initial state */
  double h0;
  int n, nctl, nv; /* nodes, controls optimized (1: de only, 3), unknowns */
  double lim[3];   /* control limits, deg */
  long n_steps;
  int sample_every; /* steps between path samples */
  int n_win;        /* path windows */
  int n_eq, eq_kind[ML_GOAL_N];
  int n_path; /* path quantities constrained (2 in the vertical plane) */
  int path_kind[PATH_N];
  double path_lim[PATH_N];
  int n_ineq, n_out; /* out = [gain, eq..., ineq...] */
  int threads;
  mli_opt_fn fn; /* the evaluation: a flight (fly_eval) or a test's function */
  void *ctx;
  ml_spline_law law[MAX_THREADS];
  ml_spline_law *fd_law; /* FD_BATCH laws per thread for the batched differences */
  int n_fd_law;
  double *fd_x, *fd_out; /* their unknowns (nv) and values (n_out), per law: one block */
  /* the point last evaluated, its values and (if have_jac) Jacobian (n_out x nv) */
  double *xc, *val, *jac, *scratch; /* one block, from xc */
  int have, have_jac;
  long flights;
  /* exact gradients: fd_why NULL, the directions of each block of MLT_W unknowns, and per
   * thread the path maxima of a tangent flight and their tangents (n_ineq each) */
  const char *fd_why;
  mlt_dirs *dirs;
  int n_blocks;
  double *tan_max;
  mlt_v *tan_dmax;
  long tangent_flights, gradients;
  /* value flights flown ahead, together (the seeds' starts), for evaluate to take once each:
   * their unknowns (nv each), values (n_out each) and fly_values' returns */
  double *ahead_x, *ahead_val; /* one block, from ahead_x */
  int *ahead_fail, n_ahead;
  int alone;  /* fly every flight by itself (mli_opt_seeds', mli_opt_jacobian's reference) */
  int failed; /* a trial flight reached the ground or diverged */
  int oom;    /* an allocation failed: the result is an error, not an attempt */
} problem;

static void set_law(const problem *P, ml_spline_law *law, const double *x) {
  for (int c = 0; c < 3; c++)
    for (int k = 0; k < P->n; k++)
      law->node[c][k] = c < P->nctl ? x[c * P->n + k] * P->lim[c] : 0.0;
  ml_spline_law_update(law);
}

/* The goal's quantities (ML_GOAL_* order) of a state: m/s, deg, deg/s; psi continuous. */
static void final_values(const ml_state *s, const mli_angles *d, double fin[ML_GOAL_N]) {
  fin[ML_GOAL_V] = d->V;
  fin[ML_GOAL_BETA] = d->beta * k_r2d;
  fin[ML_GOAL_PHI] = d->phi * k_r2d;
  fin[ML_GOAL_PSI] = d->psi * k_r2d;
  fin[ML_GOAL_THETA] = d->theta * k_r2d;
  fin[ML_GOAL_P] = s->x.omega[0] * k_r2d;
  fin[ML_GOAL_Q] = s->x.omega[1] * k_r2d;
  fin[ML_GOAL_R] = s->x.omega[2] * k_r2d;
}

/* An optimizer flight under way: its law, state, last sample and values out[n_out]. */
typedef struct trial_flight {
  ml_control_source src;
  ml_state s;
  mli_angles d; /* what the samples need of ml_derive's readouts, the same bits */
  double *out;
} trial_flight;

static void flight_start(const problem *P, ml_spline_law *law, const double *x, double *out,
                         trial_flight *f) {
  set_law(P, law, x);
  f->src = (ml_control_source){.at = ml_spline_law_at, .law = law};
  f->s = P->s0;
  f->s.ctl = ml_spline_law_at(law, f->s.t);
  f->out = out;
  double *ineq = out + 1 + P->n_eq;
  for (int i = 0; i < P->n_ineq; i++) ineq[i] = -INFINITY;
}

/* The path sample after step k, if k is a sample step. */
static void flight_sample(const problem *P, long k, trial_flight *f) {
  if (k % P->sample_every != 0 && k != P->n_steps) return;
  mli_flight_angles(P->m, &f->s, &f->d);
  const mli_angles *d = &f->d;
  int w = (int)floor(f->s.t / P->o->window_s);
  if (w >= P->n_win) w = P->n_win - 1;
  if (w < 0) w = 0;
  double q[PATH_N] = {d->alpha * k_r2d, d->beta * k_r2d, d->theta * k_r2d, d->phi * k_r2d};
  double *ineq = f->out + 1 + P->n_eq;
  for (int j = 0; j < P->n_path; j++) {
    double e = fabs(q[P->path_kind[j]]) - P->path_lim[j];
    double *slot = &ineq[w * P->n_path + j];
    if (e > *slot) *slot = e;
  }
}

/* The values of a flight that flew to the end (bad = 0) or ended early; returns 0 or -1. A
 * flight that ends on the ground (or diverges) ends early, as `sim` ends it: it counts as
 * failed, with the worst values, so the solver backs away from it. */
static int flight_end(const problem *P, const trial_flight *f, int bad) {
  double *out = f->out;
  if (bad) {
    out[0] = -1e6;
    for (int i = 1; i < P->n_out; i++) out[i] = 1e6;
    return -1;
  }
  out[0] = f->d.h - P->h0;
  const ml_goal *g = &P->m->goal;
  double fin[ML_GOAL_N];
  final_values(&f->s, &f->d, fin);
  for (int i = 0; i < P->n_eq; i++) out[1 + i] = fin[P->eq_kind[i]] - g->value[P->eq_kind[i]];
  return 0;
}

/* Fly with unknowns x on law; out[n_out]. Returns 0, or -1 if the flight failed. */
static int fly_values(const problem *P, ml_spline_law *law, const double *x, double *out) {
  trial_flight f;
  flight_start(P, law, x, out, &f);
  for (long k = 0; k <= P->n_steps; k++) {
    if (k > 0 && ml_step(P->m, &f.s, &f.src) != ML_STEP_OK) return flight_end(P, &f, 1);
    flight_sample(P, k, &f);
  }
  return flight_end(P, &f, 0);
}

/* n <= FD_BATCH flights, unknowns x[i] (nv each) on law[i], values out[i] (n_out each),
 * flown together by ml_step_batch: each one the bits fly_values gives it. fail[i] = -1 if
 * flight i failed, else 0. */
static void fly_batch(const problem *P, int n, ml_spline_law *law, const double *x, double *out,
                      int *fail) {
  trial_flight f[FD_BATCH];
  ml_state *ps[FD_BATCH];
  const ml_control_source *pc[FD_BATCH];
  int live[FD_BATCH], nl = n;
  for (int i = 0; i < n; i++) {
    flight_start(P, &law[i], x + (size_t)i * P->nv, out + (size_t)i * P->n_out, &f[i]);
    live[i] = i;
    flight_sample(P, 0, &f[i]);
  }
  for (long k = 1; k <= P->n_steps && nl > 0; k++) {
    for (int j = 0; j < nl; j++) {
      ps[j] = &f[live[j]].s;
      pc[j] = &f[live[j]].src;
    }
    ml_step_result r[FD_BATCH];
    ml_step_batch(P->m, nl, ps, pc, r);
    int kept = 0;
    for (int j = 0; j < nl; j++) {
      int i = live[j];
      if (r[j] != ML_STEP_OK) {
        fail[i] = flight_end(P, &f[i], 1);
        continue;
      }
      flight_sample(P, k, &f[i]);
      live[kept++] = i;
    }
    nl = kept;
  }
  for (int j = 0; j < nl; j++) fail[live[j]] = flight_end(P, &f[live[j]], 0);
}

static int fly_eval(void *ctx, int tid, const double *x, double *out) {
  problem *P = ctx;
  return fly_values(P, &P->law[tid], x, out);
}

/* ------------------------------------------------------------------ exact gradients */

/* The path sample of a tangent flight after step k: the window maxima and their tangents. */
static void tangent_sample(const problem *P, long k, const ml_state *s, const mlt_x *ds, double *mx,
                           mlt_v *dmx, mli_angles *a, mlt_angles *da) {
  if (k % P->sample_every != 0 && k != P->n_steps) return;
  mlt_flight_angles(P->m, s, ds, a, da);
  int w = (int)floor(s->t / P->o->window_s);
  if (w >= P->n_win) w = P->n_win - 1;
  if (w < 0) w = 0;
  double q[PATH_N] = {a->alpha * k_r2d, a->beta * k_r2d, a->theta * k_r2d, a->phi * k_r2d};
  const mlt_v dq[PATH_N] = {da->alpha, da->beta, da->theta, da->phi};
  for (int j = 0; j < P->n_path; j++) {
    double e = fabs(q[P->path_kind[j]]) - P->path_lim[j];
    int slot = w * P->n_path + j;
    if (e > mx[slot]) {
      mx[slot] = e;
      dmx[slot] = (q[P->path_kind[j]] < 0.0 ? -k_r2d : k_r2d) * dq[P->path_kind[j]];
    }
  }
}

/* Block b's columns of the Jacobian at x from one tangent flight on thread tid's law, and
 * (out not NULL) the values fly_values gives at x, to the bit: the tangent flight is ml_step's
 * flight, its path samples mli_flight_angles' angles. Returns 0, or -1 if the flight failed
 * (its columns 0, as the failed flight's values are constant). */
static int fly_tangent(problem *P, int tid, int b, const double *x, double *out) {
  ml_spline_law *law = &P->law[tid];
  const mlt_dirs *D = &P->dirs[b];
  set_law(P, law, x);
  ml_state s = P->s0;
  s.ctl = ml_spline_law_at(law, s.t);
  mlt_x ds;
  memset(&ds, 0, sizeof ds);
  double *mx = P->tan_max + (size_t)tid * P->n_ineq;
  mlt_v *dmx = P->tan_dmax + (size_t)tid * P->n_ineq;
  for (int i = 0; i < P->n_ineq; i++) {
    mx[i] = -INFINITY;
    dmx[i] = (mlt_v){0};
  }
  mli_angles a;
  mlt_angles da;
  int rc = 0;
  for (long k = 0; k <= P->n_steps && rc == 0; k++) {
    if (k > 0 && mlt_step(P->m, &s, law, D, &ds) != ML_STEP_OK) rc = -1;
    if (rc == 0) tangent_sample(P, k, &s, &ds, mx, dmx, &a, &da);
  }
  if (out) { /* flight_end's values, from this flight's state, samples and maxima */
    trial_flight f = {.s = s, .d = a, .out = out};
    memcpy(out + 1 + P->n_eq, mx, (size_t)P->n_ineq * sizeof *mx);
    flight_end(P, &f, rc != 0);
  }
  const mlt_v fin[ML_GOAL_N] = {[ML_GOAL_V] = da.V,
                                [ML_GOAL_BETA] = k_r2d * da.beta,
                                [ML_GOAL_PHI] = k_r2d * da.phi,
                                [ML_GOAL_PSI] = k_r2d * da.psi,
                                [ML_GOAL_THETA] = k_r2d * da.theta,
                                [ML_GOAL_P] = k_r2d * ds.omega[0],
                                [ML_GOAL_Q] = k_r2d * ds.omega[1],
                                [ML_GOAL_R] = k_r2d * ds.omega[2]};
  for (int l = 0; l < MLT_W; l++) {
    int j = b * MLT_W + l;
    if (j >= P->nv) break;
    P->jac[j] = rc ? 0.0 : da.h[l];
    for (int i = 0; i < P->n_eq; i++)
      P->jac[(1 + i) * P->nv + j] = rc ? 0.0 : fin[P->eq_kind[i]][l];
    for (int i = 0; i < P->n_ineq; i++)
      P->jac[(1 + P->n_eq + i) * P->nv + j] = rc ? 0.0 : dmx[i][l];
  }
  return rc;
}

typedef struct tan_job {
  problem *P;
  int tid;
  double *val; /* block 0's flight gives the values (NULL: they are known) */
  int fail;    /* that flight's return */
} tan_job;

static void *tan_worker(void *arg) {
  tan_job *J = arg;
  for (int b = J->tid; b < J->P->n_blocks; b += J->P->threads) {
    int rc = fly_tangent(J->P, J->tid, b, J->P->xc, b == 0 ? J->val : NULL);
    if (b == 0) J->fail = rc;
  }
  return NULL;
}

/* Run fn on each of n jobs (an array of elements of size bytes): job 0 here, the others on
 * threads of their own, a job whose thread did not start here too. */
static void run_shares(void *(*fn)(void *), void *jobs, size_t size, int n) {
  pthread_t th[MAX_THREADS];
  int started[MAX_THREADS] = {0};
  char *job = jobs;
  for (int t = 1; t < n; t++) started[t] = pthread_create(&th[t], NULL, fn, job + t * size) == 0;
  fn(job);
  for (int t = 1; t < n; t++) {
    if (started[t])
      pthread_join(th[t], NULL);
    else
      fn(job + t * size); /* no thread: do its share here */
  }
}

/* The Jacobian at P->xc by tangent flights, the threads taking blocks in turn; with val, the
 * values there too (the first block's flight, no flight of their own). Returns that flight's
 * return (0 without val). */
static int exact_jacobian(problem *P, double *val) {
  tan_job jobs[MAX_THREADS] = {{0}}; /* zeroed: the compiler cannot see threads >= 1 */
  for (int t = 0; t < P->threads; t++) jobs[t] = (tan_job){P, t, t == 0 ? val : NULL, 0};
  run_shares(tan_worker, jobs, sizeof jobs[0], P->threads);
  P->flights += P->n_blocks;
  P->tangent_flights += P->n_blocks;
  return jobs[0].fail;
}

typedef struct fd_job {
  problem *P;
  int tid;
  const double *x;
  double *xp, *vp, *vm;
  int failed;
} fd_job;

/* The thread's share of directions, FD_BATCH flights at a time (the optimizer's own
 * flights): the same columns, to the bit, as the loop of fd_worker below. */
static void fd_batched(fd_job *J) {
  problem *P = J->P;
  const double h = P->o->fd_step;
  const size_t base = (size_t)J->tid * FD_BATCH;
  double *xs = P->fd_x + base * P->nv, *vs = P->fd_out + base * P->n_out;
  int dir[FD_BATCH], fail[FD_BATCH], nf = 0;
  double hp[FD_BATCH];
  for (int j = J->tid; j < P->nv; j += P->threads) {
    int central = P->o->central && J->x[j] + h <= 1.0 && J->x[j] - h >= -1.0;
    for (int side = 0; side < 1 + central; side++) {
      double *xp = xs + (size_t)nf * P->nv;
      memcpy(xp, J->x, (size_t)P->nv * sizeof *xp);
      hp[nf] = side ? -h : J->x[j] + h <= 1.0 ? h : -h; /* stay inside the bounds */
      xp[j] = side ? J->x[j] - h : J->x[j] + hp[nf];
      dir[nf++] = central ? -1 - j : j; /* central: a pair, + then - */
    }
    if (nf + 2 <= FD_BATCH && j + P->threads < P->nv) continue;
    fly_batch(P, nf, P->fd_law + base, xs, vs, fail);
    for (int f = 0; f < nf; f++) {
      if (fail[f]) J->failed = 1;
      const double *vp = vs + (size_t)f * P->n_out;
      if (dir[f] >= 0) {
        for (int i = 0; i < P->n_out; i++) P->jac[i * P->nv + dir[f]] = (vp[i] - P->val[i]) / hp[f];
      } else {
        int jj = -1 - dir[f];
        const double *vm = vp + P->n_out;
        for (int i = 0; i < P->n_out; i++) P->jac[i * P->nv + jj] = (vp[i] - vm[i]) / (2 * h);
        f++;
      }
    }
    nf = 0;
  }
}

static void *fd_worker(void *arg) {
  fd_job *J = arg;
  problem *P = J->P;
  const ml_opt_options *o = P->o;
  if (P->fn == fly_eval && P->fd_law && !P->alone) {
    fd_batched(J);
    return NULL;
  }
  for (int j = J->tid; j < P->nv; j += P->threads) {
    memcpy(J->xp, J->x, (size_t)P->nv * sizeof *J->xp);
    double h = o->fd_step;
    int central = o->central && J->x[j] + h <= 1.0 && J->x[j] - h >= -1.0;
    double hp = J->x[j] + h <= 1.0 ? h : -h; /* stay inside the bounds */
    J->xp[j] = J->x[j] + hp;
    if (P->fn(P->ctx, J->tid, J->xp, J->vp)) J->failed = 1;
    if (central) {
      J->xp[j] = J->x[j] - h;
      if (P->fn(P->ctx, J->tid, J->xp, J->vm)) J->failed = 1;
      for (int i = 0; i < P->n_out; i++) P->jac[i * P->nv + j] = (J->vp[i] - J->vm[i]) / (2 * h);
    } else {
      for (int i = 0; i < P->n_out; i++) P->jac[i * P->nv + j] = (J->vp[i] - P->val[i]) / hp;
    }
  }
  return NULL;
}

/* The values at x into val if x was flown ahead (*fail: the flight's return), the entry then
 * taken: it counts as a flight where it is taken, as the flight it stands for would. Returns
 * 1, or 0 when x is not among them. */
static int take_ahead(problem *P, const double *x, double *val, int *fail) {
  const size_t nb = (size_t)P->nv * sizeof *x;
  for (int i = 0; i < P->n_ahead; i++) {
    double *xi = P->ahead_x + (size_t)i * P->nv, *vi = P->ahead_val + (size_t)i * P->n_out;
    if (memcmp(x, xi, nb) != 0) continue;
    memcpy(val, vi, (size_t)P->n_out * sizeof *val);
    *fail = P->ahead_fail[i];
    int last = --P->n_ahead; /* the last entry takes its place */
    memcpy(xi, P->ahead_x + (size_t)last * P->nv, nb);
    memcpy(vi, P->ahead_val + (size_t)last * P->n_out, (size_t)P->n_out * sizeof *val);
    P->ahead_fail[i] = P->ahead_fail[last];
    return 1;
  }
  return 0;
}

/* Values (and the Jacobian if want_jac) at x, cached. */
static void evaluate(problem *P, const double *x, int want_jac) {
  size_t nb = (size_t)P->nv * sizeof *x;
  int same = P->have && memcmp(x, P->xc, nb) == 0;
  if (!same) {
    memcpy(P->xc, x, nb);
    P->have = 1;
    P->have_jac = 0;
    int fail;
    if (take_ahead(P, x, P->val, &fail)) {
      P->flights++;
    } else if (want_jac && !P->fd_why) {
      /* the tangent flights fly the value flight's flight: its values come with them */
      P->gradients++;
      fail = exact_jacobian(P, P->val);
      P->have_jac = 1;
    } else {
      fail = P->fn(P->ctx, 0, x, P->val);
      P->flights++;
    }
    if (fail) P->failed = 1;
  }
  if (!want_jac || P->have_jac) return;
  P->gradients++;
  if (!P->fd_why) {
    exact_jacobian(P, NULL);
    P->have_jac = 1;
    return;
  }
  fd_job jobs[MAX_THREADS];
  size_t per = (size_t)P->nv + 2 * (size_t)P->n_out;
  for (int t = 0; t < P->threads; t++) {
    jobs[t] = (fd_job){P,
                       t,
                       P->xc,
                       P->scratch + (size_t)t * per,
                       P->scratch + (size_t)t * per + P->nv,
                       P->scratch + (size_t)t * per + P->nv + P->n_out,
                       0};
  }
  run_shares(fd_worker, jobs, sizeof jobs[0], P->threads);
  for (int t = 0; t < P->threads; t++)
    if (jobs[t].failed) P->failed = 1;
  P->flights += (long)P->nv * (P->o->central ? 2 : 1);
  P->have_jac = 1;
}

static double cb_objective(unsigned n, const double *x, double *grad, void *data) {
  problem *P = data;
  evaluate(P, x, grad != NULL);
  if (grad) memcpy(grad, P->jac, n * sizeof *grad);
  return P->val[0];
}

static void copy_rows(problem *P, int first, unsigned m, double *result, double *grad) {
  memcpy(result, P->val + first, m * sizeof *result);
  if (grad) memcpy(grad, P->jac + (size_t)first * P->nv, (size_t)m * P->nv * sizeof *grad);
}

static void cb_equality(unsigned m, double *result, unsigned n, const double *x, double *grad,
                        void *data) {
  (void)n;
  problem *P = data;
  evaluate(P, x, grad != NULL);
  copy_rows(P, 1, m, result, grad);
}

static void cb_inequality(unsigned m, double *result, unsigned n, const double *x, double *grad,
                          void *data) {
  (void)n;
  problem *P = data;
  evaluate(P, x, grad != NULL);
  copy_rows(P, 1 + P->n_eq, m, result, grad);
}

static void problem_free(problem *P) {
  for (int t = 0; t < MAX_THREADS; t++) ml_spline_law_free(&P->law[t]);
  for (int i = 0; i < P->n_fd_law; i++) ml_spline_law_free(&P->fd_law[i]);
  free(P->fd_law);
  free(P->fd_x); /* and fd_out, in the same block */
  free(P->xc);   /* and val, jac and scratch */
  free(P->dirs);
  free(P->tan_max);
  free(P->tan_dmax);
  free(P->ahead_x); /* and ahead_val */
  free(P->ahead_fail);
}

/* The solver's buffers for nv unknowns and n_out values; returns 0 or -1. */
static int solver_alloc(problem *P) {
  size_t nv = (size_t)P->nv, no = (size_t)P->n_out;
  P->xc = calloc(nv + no + no * nv + (size_t)P->threads * (nv + 2 * no), sizeof *P->xc);
  if (!P->xc) return -1;
  P->val = P->xc + nv;
  P->jac = P->val + no;
  P->scratch = P->jac + no * nv;
  return 0;
}

/* The exact gradients' directions and buffers, or fd_why; returns 0 or -1 (memory). */
static int exact_init(problem *P) {
  P->fd_why = P->o->fd_only ? "asked for" : NULL;
  if (P->fd_why) return 0;
  P->n_blocks = (P->nv + MLT_W - 1) / MLT_W;
  P->dirs = malloc((size_t)P->n_blocks * sizeof *P->dirs);
  size_t nm = (size_t)P->threads * (size_t)(P->n_ineq > 0 ? P->n_ineq : 1);
  size_t bytes = (nm * sizeof(mlt_v) + _Alignof(mlt_v) - 1) / _Alignof(mlt_v) * _Alignof(mlt_v);
  P->tan_max = malloc(nm * sizeof *P->tan_max);
  P->tan_dmax = aligned_alloc(_Alignof(mlt_v), bytes);
  if (!P->dirs || !P->tan_max || !P->tan_dmax || mlt_dirs_basis(&P->dirs[0], &P->law[0])) return -1;
  for (int b = 0; b < P->n_blocks; b++) {
    mlt_dirs *D = &P->dirs[b];
    if (b > 0) memcpy(D, &P->dirs[0], sizeof *D);
    for (int l = 0; l < MLT_W; l++) {
      int j = b * MLT_W + l;
      D->ctl[l] = j < P->nv ? j / P->n : -1;
      D->node[l] = j < P->nv ? j % P->n : 0;
      D->scale[l] = j < P->nv ? P->lim[j / P->n] : 0.0;
    }
  }
  return 0;
}

static ml_status problem_init(problem *P, const ml_model *m, const ml_opt_options *o,
                              ml_error *err) {
  memset(P, 0, sizeof *P);
  P->m = m;
  P->o = o;
  const ml_goal *g = &m->goal;
  if (!g->present)
    return ml_fail(err, ML_EINPUT,
                   "%s: no [goal] section: optimize needs the final "
                   "conditions and the objective (objective = max_altitude)",
                   m->source);
  if (o->nodes < 3 || o->nodes > ML_LAW_MAX_NODES)
    return ml_fail(err, ML_EINPUT, "--nodes %d: expected 3 to %d", o->nodes, ML_LAW_MAX_NODES);
  if (o->threads < 1 || o->threads > MAX_THREADS)
    return ml_fail(err, ML_EINPUT, "--threads %d: expected 1 to %d", o->threads, MAX_THREADS);
  if (!(o->sample_s > 0) || !(o->window_s >= o->sample_s))
    return ml_fail(err, ML_EINPUT,
                   "path sampling %g s, window %g s: expected 0 < sample <= "
                   "window",
                   o->sample_s, o->window_s);
  ml_status st = ml_state_init(m, &P->s0, err);
  if (st != ML_OK) return st;
  P->h0 = -P->s0.x.r[2];
  P->n = o->nodes;
  P->nctl = g->vertical_plane ? 1 : 3;
  P->nv = P->n * P->nctl;
  P->lim[0] = m->ac.de_max_deg;
  P->lim[1] = m->ac.da_max_deg;
  P->lim[2] = m->ac.dr_max_deg;
  P->n_steps = lround(m->duration_s / m->step_s);
  P->sample_every = (int)fmax(1.0, floor(o->sample_s / m->step_s + 1e-9));
  P->n_win = (int)ceil(m->duration_s / o->window_s - 1e-9);
  if (P->n_win < 1) P->n_win = 1;
  for (int k = 0; k < ML_GOAL_N; k++)
    if (g->has[k]) P->eq_kind[P->n_eq++] = k;
  const double lims[PATH_N] = {o->alpha_max_deg, o->beta_max_deg, o->theta_max_deg, o->phi_max_deg};
  for (int j = 0; j < PATH_N; j++) {
    if (g->vertical_plane && (j == PATH_BETA || j == PATH_PHI)) continue;
    P->path_kind[P->n_path] = j;
    P->path_lim[P->n_path] = lims[j];
    P->n_path++;
  }
  P->n_ineq = P->n_win * P->n_path;
  P->n_out = 1 + P->n_eq + P->n_ineq;
  P->threads = o->threads;
  for (int t = 0; t < P->threads; t++) {
    st = ml_spline_law_init(&P->law[t], P->n, m->duration_s, P->lim, err);
    if (st != ML_OK) {
      problem_free(P);
      return st;
    }
  }
  P->fn = fly_eval;
  P->ctx = P;
  int nb = P->threads * FD_BATCH;
  P->fd_law = calloc((size_t)nb, sizeof *P->fd_law);
  P->fd_x = calloc((size_t)nb * ((size_t)P->nv + (size_t)P->n_out), sizeof *P->fd_x);
  P->fd_out = P->fd_x ? P->fd_x + (size_t)nb * (size_t)P->nv : NULL;
  for (; P->fd_law && P->n_fd_law < nb && st == ML_OK; P->n_fd_law++)
    st = ml_spline_law_init(&P->fd_law[P->n_fd_law], P->n, m->duration_s, P->lim, err);
  if (st != ML_OK) {
    problem_free(P);
    return st;
  }
  if (!P->fd_law || !P->fd_x || !P->fd_out || solver_alloc(P) || exact_init(P)) {
    problem_free(P);
    return ml_fail(err, ML_ERUNTIME, "optimize: out of memory");
  }
  return ML_OK;
}

/* ------------------------------------------------------------------ a candidate */

typedef struct candidate {
  double x[3 * ML_LAW_MAX_NODES];
  double gain, max_res, path_excess;
  int code, valid;
} candidate;

/* Fill c's figures from a flight at c->x. */
static void assess(problem *P, candidate *c) {
  evaluate(P, c->x, 0);
  c->gain = P->val[0];
  c->max_res = 0;
  for (int i = 0; i < P->n_eq; i++) c->max_res = fmax(c->max_res, fabs(P->val[1 + i]));
  c->path_excess = -INFINITY;
  for (int i = 0; i < P->n_ineq; i++)
    c->path_excess = fmax(c->path_excess, P->val[1 + P->n_eq + i]);
  c->valid = 1;
}

static int feasible(const problem *P, const candidate *c) {
  return c->valid && c->max_res <= P->o->accept && c->path_excess <= 1e3 * P->o->tol;
}

/* Infeasibility measure for ranking attempts that are not feasible. */
static double infeasibility(const candidate *c) { return c->max_res + fmax(0.0, c->path_excess); }

/* Ranking of attempts still on their way: altitude, less 10 m per unit of infeasibility. */
static double merit(const candidate *c) { return c->gain - 10.0 * infeasibility(c); }

/* Did the search that gave c stop at one of its tolerances (not at its budget)? */
static int stopped_at_tol(const candidate *c) {
  return c->code == NLOPT_SUCCESS || c->code == NLOPT_FTOL_REACHED ||
         c->code == NLOPT_XTOL_REACHED || c->code == NLOPT_ROUNDOFF_LIMITED;
}

/* Is a better than b? Feasible beats infeasible; then gain (within a millimetre, a search
 * that stopped at its tolerances beats one that ran out of budget), or infeasibility. */
static int better(const problem *P, const candidate *a, const candidate *b) {
  if (!b->valid) return a->valid;
  if (!a->valid) return 0;
  int fa = feasible(P, a), fb = feasible(P, b);
  if (fa != fb) return fa;
  if (fa) {
    if (fabs(a->gain - b->gain) <= 1e-3 && stopped_at_tol(a) != stopped_at_tol(b))
      return stopped_at_tol(a);
    return a->gain > b->gain;
  }
  return infeasibility(a) < infeasibility(b);
}

/* x clipped to the bounds [-1, 1] (where a search starts) */
static void clip_unit(double *x, int n) {
  for (int i = 0; i < n; i++) x[i] = fmin(1.0, fmax(-1.0, x[i]));
}

/* The first flight of each seed's search (at its start, clipped as local_search clips it)
 * flown ahead, FD_BATCH at a time together (fly_batch: each the bits fly_values gives it
 * alone), for evaluate to take. Without the memory for it the searches fly them alone. */
static void fly_ahead(problem *P, candidate *seeds, int ns) {
  P->ahead_x = malloc(sizeof(double) * (size_t)ns * ((size_t)P->nv + (size_t)P->n_out));
  P->ahead_val = P->ahead_x ? P->ahead_x + (size_t)ns * (size_t)P->nv : NULL;
  P->ahead_fail = malloc(sizeof(int) * (size_t)ns);
  if (!P->ahead_x || !P->ahead_val || !P->ahead_fail || !P->fd_law) return;
  for (int i = 0; i < ns; i++) {
    clip_unit(seeds[i].x, P->nv);
    memcpy(P->ahead_x + (size_t)i * P->nv, seeds[i].x, (size_t)P->nv * sizeof(double));
  }
  for (int i = 0; i < ns; i += P->alone ? 1 : FD_BATCH) {
    double *xi = P->ahead_x + (size_t)i * P->nv, *vi = P->ahead_val + (size_t)i * P->n_out;
    if (P->alone)
      P->ahead_fail[i] = fly_values(P, &P->law[0], xi, vi);
    else
      fly_batch(P, ns - i < FD_BATCH ? ns - i : FD_BATCH, P->fd_law, xi, vi, P->ahead_fail + i);
  }
  P->n_ahead = ns;
}

/* One SLSQP search from c->x with a budget of objective evaluations; c is updated. */
static void local_search(problem *P, candidate *c, int max_evals) {
  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, (unsigned)P->nv);
  if (!opt) {
    c->code = NLOPT_OUT_OF_MEMORY;
    P->oom = 1;
    assess(P, c);
    return;
  }
  double lb[3 * ML_LAW_MAX_NODES], ub[3 * ML_LAW_MAX_NODES];
  int ntol = P->n_eq > P->n_ineq ? P->n_eq : P->n_ineq;
  double *tol = malloc(sizeof(double) * (size_t)(ntol > 0 ? ntol : 1));
  if (!tol) {
    nlopt_destroy(opt);
    c->code = NLOPT_OUT_OF_MEMORY;
    P->oom = 1;
    assess(P, c);
    return;
  }
  for (int i = 0; i < P->nv; i++) {
    lb[i] = -1.0;
    ub[i] = 1.0;
  }
  clip_unit(c->x, P->nv);
  for (int i = 0; i < ntol; i++) tol[i] = P->o->tol;
  nlopt_set_lower_bounds(opt, lb);
  nlopt_set_upper_bounds(opt, ub);
  nlopt_set_max_objective(opt, cb_objective, P);
  if (P->n_eq) nlopt_add_equality_mconstraint(opt, (unsigned)P->n_eq, cb_equality, P, tol);
  if (P->n_ineq) nlopt_add_inequality_mconstraint(opt, (unsigned)P->n_ineq, cb_inequality, P, tol);
  /* a search ends when an iteration gains less than a micrometre of altitude: the gains are
   * told to 0.1 mm, and with 1e-9 m SLSQP crept on for as many iterations again (paper Case
   * 2's M run 249 flights instead of 126, Case 3's 227 instead of 142; every paper case's
   * gain the same to 3e-6 m) */
  nlopt_set_ftol_abs(opt, 1e-6);
  nlopt_set_xtol_rel(opt, 1e-9);
  nlopt_set_maxeval(opt, max_evals);
  double f = 0;
  c->code = nlopt_optimize(opt, c->x, &f);
  nlopt_destroy(opt);
  free(tol);
  if (c->code == NLOPT_OUT_OF_MEMORY) P->oom = 1;
  assess(P, c);
}

int mli_opt_maximize(mli_opt_fn fn, void *ctx, int nv, int n_eq, int n_ineq,
                     const ml_opt_options *o, double *x, double *out, long *evaluations) {
  if (nv < 1 || nv > 3 * ML_LAW_MAX_NODES || o->threads < 1 || o->threads > MAX_THREADS)
    return NLOPT_INVALID_ARGS;
  problem *P = calloc(1, sizeof *P);
  candidate *c = calloc(1, sizeof *c);
  int code = NLOPT_OUT_OF_MEMORY;
  if (P && c) {
    P->o = o;
    P->nv = nv;
    P->n_eq = n_eq;
    P->n_ineq = n_ineq;
    P->n_out = 1 + n_eq + n_ineq;
    P->threads = o->threads;
    P->fn = fn;
    P->ctx = ctx;
    P->fd_why = "the caller's function"; /* no flight to carry tangents */
    if (solver_alloc(P) == 0) {
      memcpy(c->x, x, (size_t)nv * sizeof *x);
      local_search(P, c, o->max_evals);
      code = c->code;
      memcpy(x, c->x, (size_t)nv * sizeof *x);
      evaluate(P, x, 0);
      if (out) memcpy(out, P->val, (size_t)P->n_out * sizeof *out);
      if (evaluations) *evaluations = P->flights;
    }
  }
  if (P) problem_free(P);
  free(P);
  free(c);
  return code;
}

int mli_opt_jacobian(const ml_model *m, const ml_opt_options *o, const double *x, int exact,
                     double *val, double *jac, int *nv, int *n_out) {
  ml_opt_options oo = *o;
  oo.fd_only = exact <= 0;
  problem *P = calloc(1, sizeof *P);
  if (!P) return -1;
  ml_error err;
  if (problem_init(P, m, &oo, &err) != ML_OK) {
    free(P);
    return -1;
  }
  P->alone = exact < 0;
  *nv = P->nv;
  *n_out = P->n_out;
  if (val && jac) {
    evaluate(P, x, 1);
    memcpy(val, P->val, (size_t)P->n_out * sizeof *val);
    memcpy(jac, P->jac, (size_t)P->n_out * (size_t)P->nv * sizeof *jac);
  }
  problem_free(P);
  free(P);
  return 0;
}

/* ------------------------------------------------------------------ seeds */

/* A heading-hold pilot flies the model with schedule psi_cmd(t) (deg) and holds the trimmed
 * elevator plus pitch damping; its controls sampled at the nodes are a seed that turns. */
typedef struct pilot_plan {
  int n;         /* legs */
  double t[4];   /* start of each leg, s */
  double psi[4]; /* heading ordered on each leg, deg */
} pilot_plan;

/* The node values (scaled, clipped to the bounds) of the spline nearest, in least squares
 * over the samples u[k] at times t[k] (k < ns), to those controls: node j's natural-spline
 * basis b_j (GSL's, as the law) at the samples, then (B^T B) x = B^T u. Returns 0, or -1
 * (no memory: P->oom; a singular system). */
static int fit_nodes(problem *P, const double *t, const double (*u)[3], long ns, double *x) {
  const int n = P->n;
  double y[ML_LAW_MAX_NODES], BtB[ML_LAW_MAX_NODES * ML_LAW_MAX_NODES] = {0};
  double Btu[3][ML_LAW_MAX_NODES] = {{0}};
  double *b = malloc(sizeof(double) * (size_t)ns * (size_t)n);
  gsl_spline *sp = gsl_spline_alloc(gsl_interp_cspline, (size_t)n);
  int rc = -1;
  if (!b || !sp) {
    P->oom = 1;
    goto out;
  }
  for (int j = 0; j < n; j++) {
    for (int i = 0; i < n; i++) y[i] = i == j;
    gsl_spline_init(sp, P->law[0].t, y, (size_t)n);
    for (long k = 0; k < ns; k++) b[k * n + j] = gsl_spline_eval(sp, t[k], NULL);
  }
  for (long k = 0; k < ns; k++)
    for (int i = 0; i < n; i++) {
      for (int j = 0; j < n; j++) BtB[i * n + j] += b[k * n + i] * b[k * n + j];
      for (int c = 0; c < P->nctl; c++) Btu[c][i] += b[k * n + i] * u[k][c];
    }
  gsl_matrix_view mv = gsl_matrix_view_array(BtB, (size_t)n, (size_t)n);
  if (gsl_linalg_cholesky_decomp1(&mv.matrix)) goto out;
  for (int c = 0; c < P->nctl; c++) {
    gsl_vector_view bv = gsl_vector_view_array(Btu[c], (size_t)n);
    if (gsl_linalg_cholesky_svx(&mv.matrix, &bv.vector)) goto out;
    for (int i = 0; i < n; i++) x[c * n + i] = fmin(1.0, fmax(-1.0, Btu[c][i] / P->lim[c]));
  }
  rc = 0;
out:
  free(b);
  if (sp) gsl_spline_free(sp);
  return rc;
}

/* The pilot's controls in state s (trimmed elevator de0) following plan. */
static ml_controls pilot_controls(const problem *P, const pilot_plan *plan, double de0,
                                  const ml_state *s) {
  ml_derived d;
  ml_derive(P->m, s, &d);
  double psi_cmd = 0;
  for (int i = 0; i < plan->n; i++)
    if (s->t >= plan->t[i]) psi_cmd = plan->psi[i];
  /* bank ordered from the heading error (1.5 deg per deg, at most 45 deg) */
  double phi_cmd = fmax(-45.0, fmin(45.0, 1.5 * (psi_cmd - d.psi * k_r2d)));
  double p_dps = s->x.omega[0] * k_r2d, q_dps = s->x.omega[1] * k_r2d;
  ml_controls c;
  /* +da rolls left: rolling right toward phi_cmd needs -da; roll damping on p */
  c.da = -((phi_cmd - d.phi * k_r2d) - 0.8 * p_dps);
  /* +dr yaws left: cancel sideslip (beta > 0 is wind from the right: yaw right, -dr) */
  c.dr = -2.0 * d.beta * k_r2d;
  /* +de pitches nose down: damp the pitch rate, pull a little more in a bank */
  c.de = de0 + 0.3 * q_dps - 0.6 * fabs(d.phi * k_r2d) / 45.0;
  return ml_controls_clip(&P->m->ac, c);
}

/* Seeds that turn: the heading-hold pilot flies each of the n plans (the flights together,
 * ml_step_batch: each the bits ml_step gives it alone), and seed i is the spline nearest to
 * the controls of flight i over the whole flight (fit_nodes). Sampling them at the nodes
 * instead takes whatever the pilot held at those instants (a roll-in, or none of it): with 5
 * or 8 nodes paper Case 3's S-turn seeds then ended 45 to 60 deg off the goal heading, SLSQP
 * stalled there, and the optimum was the glide beside the gust band. A flight that ends
 * early holds its last controls. */
static void pilot_seeds(problem *P, const pilot_plan *plan, int n, candidate *seeds) {
  ml_state s[MAX_PILOTS], *ps[MAX_PILOTS];
  int flying[MAX_PILOTS], live[MAX_PILOTS];
  const double de0 = P->s0.ctl.de;
  const long ns = P->n_steps + 1;
  double *t = malloc(sizeof(double) * (size_t)ns);
  double(*u)[3] = malloc(sizeof(double[3]) * (size_t)ns * (size_t)n);
  if (!t || !u) P->oom = 1;
  for (int i = 0; i < n; i++) s[i] = P->s0, flying[i] = 1;
  for (long k = 0; k < ns && t && u; k++) {
    int nl = 0;
    t[k] = P->s0.t + (double)k * P->m->step_s;
    for (int i = 0; i < n; i++) {
      if (flying[i]) s[i].ctl = pilot_controls(P, &plan[i], de0, &s[i]);
      double *uk = u[(size_t)i * ns + k];
      uk[0] = s[i].ctl.de, uk[1] = s[i].ctl.da, uk[2] = s[i].ctl.dr;
      if (flying[i]) ps[nl] = &s[i], live[nl++] = i;
    }
    ml_step_result r[MAX_PILOTS];
    if (nl > 0 && k + 1 < ns) { /* (after the last sample no step) */
      if (P->alone)
        for (int j = 0; j < nl; j++) r[j] = ml_step(P->m, ps[j], NULL);
      else
        ml_step_batch(P->m, nl, ps, NULL, r);
    }
    for (int j = 0; j < nl && k + 1 < ns; j++)
      if (r[j] != ML_STEP_OK) flying[live[j]] = 0;
  }
  for (int i = 0; i < n; i++) {
    double *x = seeds[i].x;
    memset(&seeds[i], 0, sizeof seeds[i]);
    if (!t || !u || fit_nodes(P, t, (const double(*)[3])(u + (size_t)i * ns), ns, x))
      for (int j = 0; j < P->nv; j++) x[j] = j < P->n ? de0 / P->lim[0] : 0.0; /* the glide */
  }
  free(t);
  free(u);
}

static uint64_t rng_next(uint64_t *s) {
  /* splitmix64: deterministic from the seed on every platform. Kept over GSL's generators:
   * the optimizer's random restarts (and so its pinned results) come from this sequence,
   * and a gsl_rng would be an allocation per run for four lines of arithmetic */
  uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

static double rng_uniform(uint64_t *s) {
  return (double)(rng_next(s) >> 11) * (1.0 / 9007199254740992.0) * 2.0 - 1.0;
}

/* The seeds: warm start, trimmed controls, and turns toward the goal heading. */
static int make_seeds(problem *P, const ml_opt_result *warm, candidate *seeds) {
  int ns = 0;
  const ml_model *m = P->m;
  if (warm && warm->n == P->n) {
    memset(&seeds[ns], 0, sizeof seeds[ns]);
    for (int c = 0; c < P->nctl; c++)
      for (int k = 0; k < P->n; k++) seeds[ns].x[c * P->n + k] = warm->node[c][k] / P->lim[c];
    ns++;
    /* continuation: the trimmed glide and the turns were tried on the related problem */
    return ns;
  }
  memset(&seeds[ns], 0, sizeof seeds[ns]);
  for (int k = 0; k < P->n; k++) seeds[ns].x[k] = P->s0.ctl.de / P->lim[0];
  ns++;
  if (!P->o->search || P->nctl == 1) return ns;
  const ml_goal *g = &m->goal;
  double psi_goal = g->has[ML_GOAL_PSI] ? g->value[ML_GOAL_PSI] : 0.0;
  double T = m->duration_s;
  pilot_plan plan[MAX_PILOTS];
  int np = 0;
  if (fabs(psi_goal) > 1.0) {
    /* a turn to the goal heading, started early or late */
    for (int i = 0; i < 2; i++) plan[np++] = (pilot_plan){1, {T * (0.05 + 0.25 * i)}, {psi_goal}};
  }
  /* S-turns: away from the initial heading to either side, then to the goal heading */
  static const double k_away[] = {45.0, -45.0};
  double psi0 = P->s0.psi_cont * k_r2d;
  for (int side = 0; side < 2; side++)
    plan[np++] = (pilot_plan){2, {0.0, T * 0.3}, {psi0 + k_away[side], psi_goal}};
  pilot_seeds(P, plan, np, &seeds[ns]);
  return ns + np;
}

int mli_opt_seeds(const ml_model *m, const ml_opt_options *o, int together, double *x, double *val,
                  int *ns) {
  problem *P = calloc(1, sizeof *P);
  candidate *seeds = calloc(MAX_SEEDS, sizeof *seeds);
  int rc = -1;
  if (P && seeds && problem_init(P, m, o, NULL) == ML_OK) {
    P->alone = !together;
    *ns = make_seeds(P, NULL, seeds);
    fly_ahead(P, seeds, *ns);
    rc = P->oom || P->n_ahead != *ns ? -1 : 0;
    for (int i = 0; i < *ns && rc == 0; i++)
      memcpy(x + (size_t)i * P->nv, seeds[i].x, (size_t)P->nv * sizeof *x);
    if (rc == 0) memcpy(val, P->ahead_val, (size_t)*ns * (size_t)P->n_out * sizeof *val);
    problem_free(P);
  }
  free(P);
  free(seeds);
  return rc;
}

/* ------------------------------------------------------------------ refinement */

/* Gauss-Newton projection onto the final conditions (and the active path constraints): the
 * smallest change of the free unknowns (those not on a bound) that zeroes their linearization,
 * repeated while it helps. Used to carry an optimum found on the coarse step over to the
 * scenario's step, where the conditions move by the step's truncation error only, and to
 * finish a search that stopped just outside them (finish, below). */
static void project(problem *P, candidate *c) {
  int nv = P->nv, nr = P->n_eq + P->n_ineq;
  double *A = malloc(sizeof(double) * (size_t)nr * (size_t)nv);
  double *AAt = malloc(sizeof(double) * (size_t)nr * (size_t)nr);
  double *rhs = malloc(sizeof(double) * (size_t)nr);
  int *row = malloc(sizeof(int) * (size_t)nr), *fre = malloc(sizeof(int) * (size_t)nv);
  if (!A || !AAt || !rhs || !row || !fre) {
    P->oom = 1;
    goto out;
  }
  for (int it = 0; it < 6; it++) {
    assess(P, c);
    if (c->max_res <= 10 * P->o->tol && c->path_excess <= 1e3 * P->o->tol) break;
    candidate prev = *c;
    evaluate(P, c->x, 1);
    int na = 0, nf = 0;
    for (int i = 0; i < nr; i++)
      if (i < P->n_eq || P->val[1 + i] > -1e-3) row[na++] = 1 + i;
    for (int j = 0; j < nv; j++)
      if (fabs(c->x[j]) < 1.0 - 1e-12) fre[nf++] = j;
    if (na == 0 || nf == 0) break;
    for (int a = 0; a < na; a++) {
      for (int f = 0; f < nf; f++) A[a * nf + f] = P->jac[row[a] * nv + fre[f]];
      rhs[a] = -P->val[row[a]]; /* path rows: an active constraint stays active */
    }
    double tr = 0;
    for (int a = 0; a < na; a++)
      for (int b = 0; b < na; b++) {
        double sum = 0;
        for (int f = 0; f < nf; f++) sum += A[a * nf + f] * A[b * nf + f];
        AAt[a * na + b] = sum;
        if (a == b) tr += sum;
      }
    for (int a = 0; a < na; a++) AAt[a * na + a] += 1e-12 * tr / na + 1e-300;
    gsl_matrix_view mv = gsl_matrix_view_array(AAt, (size_t)na, (size_t)na);
    gsl_vector_view bv = gsl_vector_view_array(rhs, (size_t)na);
    int bad =
        gsl_linalg_cholesky_decomp1(&mv.matrix) || gsl_linalg_cholesky_svx(&mv.matrix, &bv.vector);
    if (bad) break;
    for (int f = 0; f < nf; f++) {
      double dx = 0;
      for (int a = 0; a < na; a++) dx += A[a * nf + f] * rhs[a];
      c->x[fre[f]] = fmin(1.0, fmax(-1.0, c->x[fre[f]] + dx));
    }
    assess(P, c);
    if (infeasibility(c) >= infeasibility(&prev)) {
      *c = prev; /* no progress: keep the better point */
      break;
    }
  }
out:
  free(A);
  free(AAt);
  free(rhs);
  free(row);
  free(fre);
}

/* ------------------------------------------------------------------ the driver */

ml_status ml_opt_law(const ml_model *m, const ml_opt_result *r, ml_spline_law *law, ml_error *err) {
  double lim[3] = {m->ac.de_max_deg, m->ac.da_max_deg, m->ac.dr_max_deg};
  ml_status st = ml_spline_law_init(law, r->n, m->duration_s, lim, err);
  if (st != ML_OK) return st;
  for (int c = 0; c < 3; c++)
    for (int k = 0; k < r->n; k++) law->node[c][k] = r->node[c][k];
  ml_spline_law_update(law);
  return ML_OK;
}

/* a progress line to the caller's callback, if any: the library prints nothing itself */
static void say(const problem *P, const char *what, const candidate *c, double t0) {
  if (!P->o->progress) return;
  char line[256];
  snprintf(line, sizeof line,
           "%-14s gain %+9.4f m  residual %.2e  path %+.2e deg  code %d  %ld flights  %.2f s", what,
           c->gain, c->max_res, c->path_excess, c->code, P->flights, now_s() - t0);
  P->o->progress(P->o->progress_ctx, line);
}

/* How many scenario steps the search flies as one (1: the scenario's step). */
static int coarse_factor(const ml_model *m, const ml_opt_options *o) {
  long n_fine = lround(m->duration_s / m->step_s);
  int coarse = o->coarse;
  if (coarse <= 0) {
    /* automatic: RK4 on G' = (chi V / c)(grad w - G) needs rate * step well inside its
     * stability limit 2.8: at most 1.5 at 20 m/s; in calm air G stays 0, with M = 0 it acts
     * on nothing, and 4 times the step is accurate enough for the search */
    int gradients = 0;
    for (int k = 0; k < m->n_wind; k++)
      if (m->wind[k].kind != ML_WIND_CALM && m->wind[k].kind != ML_WIND_UNIFORM) gradients = 1;
    double dt_max =
        gradients && m->has_apparent_mass ? 1.5 * m->ac.chord_m / (m->chi * 20.0) : 4.0 * m->step_s;
    coarse = (int)floor(dt_max / m->step_s + 1e-9);
    if (coarse > 4) coarse = 4;
    while (coarse > 1 && n_fine % coarse != 0) coarse--;
  }
  return coarse > 1 && n_fine % coarse == 0 ? coarse : 1;
}

/* A search that stopped at its tolerances just outside the final conditions or a path limit
 * (SLSQP's last steps trade the two: paper Case 3, 5 nodes, M33 = m, polished to +19.92 m with
 * a path limit exceeded by 1.2e-4 deg, where 1e-4 is accepted) is carried onto them by the
 * projection before it is ranked; ranked as it stood, any feasible point beat it, there one at
 * +1.38 m beside the band, and a change of h(0) by 1e-4 m chose between the two. */
static void finish(problem *P, candidate *c, double t0) {
  if (!c->valid || feasible(P, c) || !stopped_at_tol(c)) return;
  const int code = c->code;
  project(P, c);
  c->code = code;
  say(P, "projected", c, t0);
}

/* The search on S: a short search from every seed, the most promising polished, then the
 * restarts; the best point found in *best (trial: scratch). */
static void search(problem *S, const ml_opt_options *o, const ml_opt_result *warm, candidate *seeds,
                   candidate *best, candidate *trial, double t0) {
  int ns = make_seeds(S, warm, seeds);
  /* screening: a short search from every seed; then the most promising ones polished (by
   * merit: a feasible point is not yet known after a short search, and the seed that
   * leads to the best optimum is often still infeasible there) */
  int screen = ns > 1 ? (o->max_evals / 20 > 20 ? o->max_evals / 20 : 20) : o->max_evals;
  if (ns > 1 && S->fn == fly_eval) fly_ahead(S, seeds, ns);
  for (int i = 0; i < ns; i++) {
    local_search(S, &seeds[i], screen);
    say(S, "seed", &seeds[i], t0);
  }
  S->n_ahead = 0; /* a start the cache already held was not flown again: not a flight */
  if (ns == 1) {
    finish(S, &seeds[0], t0);
    *best = seeds[0];
  }
  /* polish the seed with the highest altitude first (a seed that enters the gust climbs
   * long before it meets the final conditions), then in order of merit while a seed may
   * still beat the best feasible optimum */
  for (int k = 0; k < 3 && ns > 1; k++) {
    int pick = -1;
    for (int i = 0; i < ns; i++) {
      if (!seeds[i].valid) continue;
      double a = k == 0 ? seeds[i].gain : merit(&seeds[i]);
      double b = pick < 0 ? -INFINITY : k == 0 ? seeds[pick].gain : merit(&seeds[pick]);
      if (pick < 0 || a > b) pick = i;
    }
    if (pick < 0) break;
    if (feasible(S, best) && merit(&seeds[pick]) < best->gain) break;
    *trial = seeds[pick];
    seeds[pick].valid = 0;
    local_search(S, trial, o->max_evals);
    say(S, "polished", trial, t0);
    finish(S, trial, t0);
    if (better(S, trial, best)) *best = *trial;
  }
  uint64_t rs = o->seed;
  for (int r = 0; r < o->restarts; r++) {
    *trial = *best;
    for (int i = 0; i < S->nv; i++) trial->x[i] += 0.25 * rng_uniform(&rs);
    local_search(S, trial, o->max_evals);
    say(S, "restart", trial, t0);
    finish(S, trial, t0);
    if (better(S, trial, best)) *best = *trial;
  }
}

/* A search that ran out of evaluations (NLopt's MAXEVAL) at a feasible point has stalled, not
 * failed: near the optimum SLSQP's quasi-Newton matrix, built from finite-difference
 * gradients of path maxima that switch between samples, can leave it creeping along an
 * active path constraint (paper Case 2, translational, M33 = m/2: the continuation from the
 * M = 0 optimum met the conditions to 2e-6 and stopped at 400 evaluations). Search afresh
 * from that point (a new matrix), at most twice, while it does better. A search that stopped
 * at its tolerances, or an infeasible one, is left as it is. */
static void resume_stalled(problem *P, candidate *best, candidate *trial, int max_evals,
                           double t0) {
  for (int k = 0; k < 2 && best->code == NLOPT_MAXEVAL_REACHED && feasible(P, best); k++) {
    *trial = *best;
    local_search(P, trial, max_evals);
    say(P, "resumed", trial, t0);
    if (!better(P, trial, best)) break;
    *best = *trial;
  }
}

/* Carry the optimum of the coarse search over to the scenario's step (problem P). */
static void refine(problem *P, candidate *best, int max_evals, double t0) {
  int code = best->code;
  double coarse_gain = best->gain;
  project(P, best);
  best->code = code;
  say(P, "refined", best, t0);
  /* the coarse step is only a means: if its flight differs from the scenario's by more
   * than a centimetre of altitude, or the projection could not restore the conditions,
   * search again on the scenario's step */
  if (!feasible(P, best) || fabs(best->gain - coarse_gain) > 0.01) {
    local_search(P, best, max_evals);
    say(P, "fine search", best, t0);
  }
}

/* The result: the flight of the best point, as ml_fly (and `sim --controls`) flies it.
 * failed: a trial flight of the search reached the ground or diverged. */
static ml_status fly_result(const problem *P, const candidate *best, int failed, ml_opt_result *res,
                            ml_error *err) {
  const ml_model *m = P->m;
  res->n = P->n;
  for (int c = 0; c < 3; c++)
    for (int k = 0; k < P->n; k++)
      res->node[c][k] = c < P->nctl ? best->x[c * P->n + k] * P->lim[c] : 0.0;
  ml_spline_law law;
  ml_status st = ml_opt_law(m, res, &law, err);
  if (st != ML_OK) return st;
  ml_control_source src = {.at = ml_spline_law_at, .law = &law};
  ml_state s;
  ml_derived d0, d;
  if ((st = ml_state_init(m, &s, err)) != ML_OK) {
    ml_spline_law_free(&law);
    return st;
  }
  s.ctl = ml_spline_law_at(&law, 0.0);
  ml_derive(m, &s, &d0);
  /* a flight that reaches the ground, diverges or overspeeds is not a converged optimum; only
   * a failure to fly at all (memory) is an error */
  ml_end end;
  ml_error fly_err;
  st = ml_fly(m, &src, &s, NULL, NULL, &end, &fly_err);
  if (st != ML_OK && end == ML_END_STOPPED) {
    ml_spline_law_free(&law);
    if (err) *err = fly_err;
    return st;
  }
  ml_derive(m, &s, &d);
  res->h0_m = d0.h;
  res->hT_m = d.h;
  res->gain_m = d.h - d0.h;
  res->ht_gain_m = d.ht - d0.ht;
  double fin[ML_GOAL_N];
  mli_angles a;
  mli_flight_angles(m, &s, &a);
  final_values(&s, &a, fin);
  res->max_residual = 0;
  for (int k = 0; k < ML_GOAL_N; k++) {
    res->residual[k] = m->goal.has[k] ? fin[k] - m->goal.value[k] : 0.0;
    res->max_residual = fmax(res->max_residual, fabs(res->residual[k]));
  }
  res->path_excess = best->path_excess;
  res->nlopt_code = best->code;
  res->converged = stopped_at_tol(best) && feasible(P, best) && end == ML_END_DURATION &&
                   res->max_residual <= P->o->accept;
  if (res->converged)
    snprintf(res->message, sizeof res->message,
             "converged: final conditions met to %.1e, "
             "path constraints held",
             res->max_residual);
  else if (!feasible(P, best))
    snprintf(res->message, sizeof res->message,
             "not converged: no attempt met the final "
             "conditions (best: residual %.3g, path excess %.3g deg); the goal may be "
             "unreachable in %.3g s%s",
             res->max_residual, fmax(0.0, best->path_excess), m->duration_s,
             failed ? " (some trial flights reached the ground or diverged)" : "");
  else if (end != ML_END_DURATION)
    snprintf(res->message, sizeof res->message, "not converged: the best law's flight ended (%s)",
             ml_end_name(end));
  else
    snprintf(res->message, sizeof res->message,
             "not converged: the solver stopped (NLopt "
             "code %d) before its tolerances",
             best->code);
  ml_spline_law_free(&law);
  return ML_OK;
}

/* What gave the gradients, for the result. */
static void describe_gradients(const problem *P, ml_opt_result *res) {
  if (P->fd_why)
    snprintf(res->gradient_method, sizeof res->gradient_method, "finite differences (%s)",
             P->fd_why);
  else
    snprintf(res->gradient_method, sizeof res->gradient_method,
             "exact (tangent-linear flights, %d per Jacobian)", P->n_blocks);
}

/* ml_optimize from the seeds, or (warm not NULL) from the related problem's optimum */
static ml_status optimize_from(const ml_model *m, const ml_opt_options *o,
                               const ml_opt_result *warm, ml_opt_result *res, ml_error *err) {
  double t0 = now_s();
  memset(res, 0, sizeof *res);
  /* the search runs on a coarser step when the duration allows it */
  ml_model *mc = NULL;
  int coarse = coarse_factor(m, o);
  if (coarse > 1) {
    mc = malloc(sizeof *mc);
    if (!mc) return ml_fail(err, ML_ERUNTIME, "optimize: out of memory");
    *mc = *m;
    mc->step_s = m->step_s * coarse;
  }
  problem P, Pc;
  ml_status st = problem_init(&P, m, o, err);
  if (st == ML_OK && mc) {
    st = problem_init(&Pc, mc, o, err);
    if (st != ML_OK) problem_free(&P);
  }
  if (st != ML_OK) {
    free(mc);
    return st;
  }
  problem *S = mc ? &Pc : &P; /* the search problem */
  candidate *seeds = calloc(MAX_SEEDS, sizeof *seeds);
  candidate *best = calloc(1, sizeof *best), *trial = calloc(1, sizeof *trial);
  if (seeds && best && trial) {
    search(S, o, warm, seeds, best, trial, t0);
    resume_stalled(S, best, trial, o->max_evals, t0);
    if (mc) refine(&P, best, o->max_evals, t0);
    if (mc) resume_stalled(&P, best, trial, o->max_evals, t0);
    st = fly_result(&P, best, P.failed || (mc && Pc.failed), res, err);
    res->evaluations = P.flights + (mc ? Pc.flights : 0);
    res->tangent_flights = P.tangent_flights + (mc ? Pc.tangent_flights : 0);
    res->gradients = P.gradients + (mc ? Pc.gradients : 0);
    describe_gradients(&P, res);
  }
  /* an allocation that failed on the way would leave a search that did not search */
  if (!seeds || !best || !trial || P.oom || (mc && Pc.oom))
    st = ml_fail(err, ML_ERUNTIME, "optimize: out of memory");
  res->wall_s = now_s() - t0;
  free(seeds);
  free(best);
  free(trial);
  problem_free(&P);
  if (mc) problem_free(&Pc);
  free(mc);
  return st;
}

/* An M run asked from the seeds starts where `optimize` starts it when it compares: the seeds
 * search the problem with M = 0, whose optimum the M run continues. Searched from the seeds
 * itself, paper Case 3 with 5 nodes and M33 = m ended at +19.92, +19.26 or +1.38 m (beside
 * the band) as its start moved by 1e-6 to 1e-4 m: the polish of a seed still far from the
 * final conditions went to whichever optimum its first steps met. The M = 0 optimum is already
 * in the band, and the continuation from it held +19.92 m at each of those starts. */
ml_status ml_optimize(const ml_model *m, const ml_opt_options *o, const ml_opt_result *warm,
                      ml_opt_result *res, ml_error *err) {
  if (warm || !o->search || !m->has_apparent_mass) return optimize_from(m, o, warm, res, err);
  const double t0 = now_s();
  ml_model *m0 = malloc(sizeof *m0);
  ml_opt_result *r0 = malloc(sizeof *r0);
  ml_status st = m0 && r0 ? ML_OK : ml_fail(err, ML_ERUNTIME, "optimize: out of memory");
  if (st == ML_OK) {
    *m0 = *m;
    ml_aircraft_set_M33(&m0->ac, 0.0);
    st = ml_model_finish(m0, err);
  }
  if (st == ML_OK) st = optimize_from(m0, o, NULL, r0, err);
  if (st == ML_OK) st = optimize_from(m, o, r0, res, err);
  if (st == ML_OK) { /* the M = 0 search is part of this run's cost */
    res->evaluations += r0->evaluations;
    res->tangent_flights += r0->tangent_flights;
    res->gradients += r0->gradients;
    res->wall_s = now_s() - t0;
  }
  free(m0);
  free(r0);
  return st;
}
