/* uvlm.c: the unsteady vortex-lattice solver of uvlm.h (method in docs/uvlm.md).
 *
 * Stages of a step (ml_uvlm_advance):
 *   (wake history, kernels) => wake wash at the control points      (convolution)
 *   (wash callback, free stream, wake wash) => right-hand side
 *   (LU of the influence matrix, right-hand side) => ring strengths  (GSL)
 *   (strengths, previous strengths) => loads (Kutta-Joukowski + dGamma/dt)
 * Everything is allocated by ml_uvlm_create() (the arrays in one block); a step allocates
 * nothing. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal_core.h"
#include "microlift/core/aircraft.h"
#include "microlift/core/mathu.h"
#include "microlift/core/status.h"
#include "microlift/core/uvlm.h"

struct ml_uvlm {
  ml_uvlm_def d;
  int nc, ns, n, nh; /* rows, strips, panels, panels of the right half */
  int K;             /* wake rows the kernels cover (max_steps) */
  double S, c_mean, dt;
  double ca, sa;         /* cos, sin alpha */
  double shift[3];       /* wake displacement per step, V dt (cos a, 0, sin a) */
  double *block;         /* one allocation holding every array of doubles below (lay_out) */
  double *ye;            /* ns + 1 strip edges, y (m) */
  double *dy, *chord;    /* ns: strip width, strip chord */
  double (*cp)[3];       /* n control points */
  double (*ring)[4][3];  /* n rings: front-left, front-right, back-right, back-left */
  double *area;          /* n panel areas */
  double (*te)[3];       /* ns + 1: the trailing segment line of the last ring row */
  gsl_matrix *lu, *lu_s; /* unsteady and steady influence matrices, LU-factored */
  gsl_permutation *perm, *perm_s;
  double *kern;          /* K x nh x ns: wash at right-half control point h of the wake ring
                            (age k, strip j) of unit strength */
  double *hist, *hist_r; /* (K + 1) x ns: trailing-edge strengths of each solution, and the
                            same strip order reversed (for the mirrored half) */
  double *gam, *gam_prev, *gam_s; /* n: strengths now, one step ago, steady solution */
  double *rhs, *wash;             /* n scratch */
  int far_on;                     /* the wake of a steady start, beyond the rows shed since */
  double *far_gamma;              /* ns */
  int step;
  double t;
};

/* ------------------------------------------------------------------ Biot-Savart (z only) */
/* Every control point lies in the wing's plane with normal +z, so only the z component of the
 * induced velocity is ever needed. Unit circulation. */

/* Straight segment a -> b at point x. A point on the segment's line induces nothing. */
static double seg_wz(const double a[3], const double b[3], const double x[3]) {
  double r0[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  double r1[3] = {x[0] - a[0], x[1] - a[1], x[2] - a[2]};
  double r2[3] = {x[0] - b[0], x[1] - b[1], x[2] - b[2]};
  double c[3];
  mlu_cross(r1, r2, c);
  double c2 = mlu_dot(c, c), l2 = mlu_dot(r0, r0);
  if (c2 <= 1e-16 * l2 * l2) return 0.0;
  double n1 = mlu_norm(r1), n2 = mlu_norm(r2);
  double k = (mlu_dot(r0, r1) / n1 - mlu_dot(r0, r2) / n2) / (4.0 * M_PI * c2);
  return k * c[2];
}

/* Semi-infinite segment from a along the unit vector e. */
static double semi_wz(const double a[3], const double e[3], const double x[3]) {
  double r1[3] = {x[0] - a[0], x[1] - a[1], x[2] - a[2]};
  double c[3];
  mlu_cross(e, r1, c);
  double c2 = mlu_dot(c, c), n1 = mlu_norm(r1);
  if (c2 <= 1e-16 * n1 * n1) return 0.0;
  return c[2] * (1.0 + mlu_dot(e, r1) / n1) / (4.0 * M_PI * c2);
}

static double ring_wz(const double p[4][3], const double x[3]) {
  return seg_wz(p[0], p[1], x) + seg_wz(p[1], p[2], x) + seg_wz(p[2], p[3], x) +
         seg_wz(p[3], p[0], x);
}

/* Edge e of wake row boundary k (k steps of travel behind the trailing segment line). */
static void wake_point(const ml_uvlm *u, int e, int k, double out[3]) {
  out[0] = u->te[e][0] + k * u->shift[0];
  out[1] = u->te[e][1];
  out[2] = u->te[e][2] + k * u->shift[2];
}

/* The wake of a steady flight from row boundary k on: one ring per strip from
 * te + k shift to infinity, unit strength, at x; out[j] for the ns strips. */
static void far_wake_wz(const ml_uvlm *u, int k, const double x[3], double *out,
                        double *edge /* ns + 1 scratch */) {
  double e[3] = {u->ca, 0.0, u->sa};
  for (int i = 0; i <= u->ns; i++) {
    double a[3];
    wake_point(u, i, k, a);
    edge[i] = semi_wz(a, e, x);
  }
  for (int j = 0; j < u->ns; j++) {
    double a[3], b[3];
    wake_point(u, j, k, a);
    wake_point(u, j + 1, k, b);
    /* front segment left to right, right leg aft to infinity, left leg back (negated) */
    out[j] = seg_wz(a, b, x) + edge[j + 1] - edge[j];
  }
}

/* ------------------------------------------------------------------ geometry */

void ml_uvlm_def_defaults(ml_uvlm_def *d) {
  memset(d, 0, sizeof *d);
  const double AR = 27.59, taper = 0.54, c = 1.0;
  d->span_m = AR * c;
  d->root_chord_m = 2.0 * c / (1.0 + taper);
  d->tip_chord_m = taper * d->root_chord_m;
  d->alpha_rad = 0.0;
  d->V_mps = 10.0;
  d->nc = ML_UVLM_NC;
  d->ns = ML_UVLM_NS;
  d->step_s = 0.0;
  d->max_steps = 0;
}

static double chord_at(const ml_uvlm_def *d, double y) {
  return d->root_chord_m - (d->root_chord_m - d->tip_chord_m) * fabs(y) / (0.5 * d->span_m);
}

/* quarter-chord line unswept at x = c_r / 4 */
static double x_le_at(const ml_uvlm_def *d, double y) {
  return 0.25 * (d->root_chord_m - chord_at(d, y));
}

void ml_uvlm_free(ml_uvlm *u) {
  if (!u) return;
  free(u->block);
  if (u->lu) gsl_matrix_free(u->lu);
  if (u->lu_s) gsl_matrix_free(u->lu_s);
  if (u->perm) gsl_permutation_free(u->perm);
  if (u->perm_s) gsl_permutation_free(u->perm_s);
  free(u);
}

static ml_status check_def(const ml_uvlm_def *d, ml_error *err) {
  if (!(d->span_m > 0.0 && isfinite(d->span_m)))
    return ml_fail(err, ML_EINPUT, "uvlm: span %g m: expected > 0", d->span_m);
  if (!(d->root_chord_m > 0.0 && d->tip_chord_m > 0.0 && isfinite(d->root_chord_m) &&
        isfinite(d->tip_chord_m)))
    return ml_fail(err, ML_EINPUT, "uvlm: chords %g, %g m: expected > 0", d->root_chord_m,
                   d->tip_chord_m);
  if (!(fabs(d->alpha_rad) <= 0.5))
    return ml_fail(err, ML_EINPUT,
                   "uvlm: alpha %g rad: expected |alpha| <= 0.5 (a flat, "
                   "attached-flow wing)",
                   d->alpha_rad);
  if (!(d->V_mps > 0.0 && isfinite(d->V_mps)))
    return ml_fail(err, ML_EINPUT, "uvlm: V %g m/s: expected > 0", d->V_mps);
  if (d->nc < 1 || d->nc > 64)
    return ml_fail(err, ML_EINPUT, "uvlm: nc %d: expected 1..64 chordwise panels", d->nc);
  if (d->ns < 2 || d->ns > 400 || d->ns % 2)
    return ml_fail(err, ML_EINPUT,
                   "uvlm: ns %d: expected an even number 2..400 of spanwise "
                   "panels",
                   d->ns);
  if ((long)d->nc * d->ns > 6000)
    return ml_fail(err, ML_EINPUT, "uvlm: %d x %d panels: at most 6000", d->nc, d->ns);
  if (d->max_steps < 0 || d->max_steps > 100000)
    return ml_fail(err, ML_EINPUT, "uvlm: max_steps %d: expected 0..100000", d->max_steps);
  if (!(isfinite(d->step_s)))
    return ml_fail(err, ML_EINPUT, "uvlm: step %g s: not a number", d->step_s);
  double kern_bytes = 8.0 * d->max_steps * (0.5 * d->nc * d->ns) * d->ns;
  if (kern_bytes > 1e9)
    return ml_fail(err, ML_EINPUT,
                   "uvlm: %d steps on %d x %d panels need %.1f GB of wake "
                   "kernels: use fewer steps or panels",
                   d->max_steps, d->nc, d->ns, kern_bytes / 1e9);
  return ML_OK;
}

static void build_geometry(ml_uvlm *u) {
  const ml_uvlm_def *d = &u->d;
  int nc = u->nc, ns = u->ns;
  /* cosine spacing: strip edges at y = -(b/2) cos(pi e / ns), control points at the
   * interleaved stations -(b/2) cos(pi (j + 1/2) / ns); with them the lift slope converges
   * in a few dozen strips (midpoint control points on uniform strips converge like 1/ns).
   * The right half mirrors the left bit for bit. */
  double *ycp = u->wash; /* scratch: control-point stations */
  for (int e = 0; e <= ns / 2; e++) {
    u->ye[e] = -0.5 * d->span_m * cos(M_PI * e / ns);
    u->ye[ns - e] = -u->ye[e];
  }
  u->ye[ns / 2] = 0.0;
  for (int j = 0; j < ns / 2; j++) {
    ycp[j] = -0.5 * d->span_m * cos(M_PI * (j + 0.5) / ns);
    ycp[ns - 1 - j] = -ycp[j];
  }
  /* the trailing segment of the last row, where each step's shed vorticity starts: a quarter
   * of a step's travel behind the trailing edge */
  const double fs = 0.25;
  for (int e = 0; e <= ns; e++) {
    u->te[e][0] = x_le_at(d, u->ye[e]) + chord_at(d, u->ye[e]) + fs * u->shift[0];
    u->te[e][1] = u->ye[e];
    u->te[e][2] = fs * u->shift[2];
  }
  for (int j = 0; j < ns; j++) {
    double y0 = u->ye[j], y1 = u->ye[j + 1];
    double c0 = chord_at(d, y0), c1 = chord_at(d, y1), x0 = x_le_at(d, y0), x1 = x_le_at(d, y1);
    u->dy[j] = y1 - y0;
    u->chord[j] = 0.5 * (c0 + c1);
    for (int r = 0; r < nc; r++) {
      int p = r * ns + j;
      double f0 = (r + 0.25) / nc, f1 = (r + 1.25) / nc, fc = (r + 0.75) / nc;
      double(*g)[3] = u->ring[p];
      g[0][0] = x0 + c0 * f0, g[0][1] = y0, g[0][2] = 0.0;
      g[1][0] = x1 + c1 * f0, g[1][1] = y1, g[1][2] = 0.0;
      if (r < nc - 1) {
        g[2][0] = x1 + c1 * f1, g[2][1] = y1, g[2][2] = 0.0;
        g[3][0] = x0 + c0 * f1, g[3][1] = y0, g[3][2] = 0.0;
      } else {
        memcpy(g[2], u->te[j + 1], sizeof g[2]);
        memcpy(g[3], u->te[j], sizeof g[3]);
      }
      double w = (ycp[j] - y0) / (y1 - y0); /* the ring's edges, interpolated */
      u->cp[p][0] = x0 + w * (x1 - x0) + (c0 + w * (c1 - c0)) * fc;
      u->cp[p][1] = ycp[j];
      u->cp[p][2] = 0.0;
      u->area[p] = u->dy[j] * u->chord[j] / nc;
    }
  }
}

/* Influence matrices: a[p][q] = wash at control point p of ring q (unit strength); the
 * steady one adds the infinite wake of each trailing-edge ring. Then LU. */
static ml_status build_matrices(ml_uvlm *u, ml_error *err) {
  int n = u->n, ns = u->ns, te0 = (u->nc - 1) * ns;
  double *far = malloc((size_t)ns * sizeof *far), *edge = malloc((size_t)(ns + 1) * sizeof *edge);
  if (!far || !edge) {
    free(far);
    free(edge);
    return ml_fail(err, ML_ERUNTIME, "uvlm: out of memory");
  }
  for (int p = 0; p < n; p++) {
    for (int q = 0; q < n; q++) {
      double a = ring_wz((const double(*)[3])u->ring[q], u->cp[p]);
      gsl_matrix_set(u->lu, (size_t)p, (size_t)q, a);
      gsl_matrix_set(u->lu_s, (size_t)p, (size_t)q, a);
    }
    far_wake_wz(u, 0, u->cp[p], far, edge);
    for (int j = 0; j < ns; j++) *gsl_matrix_ptr(u->lu_s, (size_t)p, (size_t)(te0 + j)) += far[j];
  }
  free(far);
  free(edge);
  int sig;
  if (gsl_linalg_LU_decomp(u->lu, u->perm, &sig) != GSL_SUCCESS ||
      gsl_linalg_LU_decomp(u->lu_s, u->perm_s, &sig) != GSL_SUCCESS)
    return ml_fail(err, ML_ERUNTIME, "uvlm: LU factorisation failed");
  /* a singular lattice shows as a zero pivot */
  for (int p = 0; p < n; p++)
    if (!(fabs(gsl_matrix_get(u->lu, (size_t)p, (size_t)p)) > 0.0) ||
        !(fabs(gsl_matrix_get(u->lu_s, (size_t)p, (size_t)p)) > 0.0))
      return ml_fail(err, ML_ERUNTIME, "uvlm: singular influence matrix");
  return ML_OK;
}

/* Wake kernels for the right half's control points: ring (age k, strip j) is made of the
 * spanwise segments on row boundaries k (front, left to right) and k + 1 (back, negated) and
 * the streamwise segments of row k on edges j + 1 (aft) and j (negated). */
static ml_status build_kernels(ml_uvlm *u, ml_error *err) {
  int ns = u->ns, K = u->K, half = ns / 2;
  if (K == 0) return ML_OK;
  ml_status st = ML_OK;
  double *span_a = malloc((size_t)ns * sizeof *span_a);
  double *span_b = malloc((size_t)ns * sizeof *span_b);
  double *strm = malloc((size_t)(ns + 1) * sizeof *strm);
  if (!span_a || !span_b || !strm) {
    st = ml_fail(err, ML_ERUNTIME, "uvlm: out of memory");
    goto done;
  }
  for (int r = 0; r < u->nc; r++)
    for (int jh = 0; jh < half; jh++) {
      int h = r * half + jh;
      const double *x = u->cp[r * ns + half + jh];
      double *front = span_a, *back = span_b;
      for (int j = 0; j < ns; j++) front[j] = seg_wz(u->te[j], u->te[j + 1], x);
      for (int k = 0; k < K; k++) {
        for (int e = 0; e <= ns; e++) {
          double a[3], b[3];
          wake_point(u, e, k, a);
          wake_point(u, e, k + 1, b);
          strm[e] = seg_wz(a, b, x);
        }
        for (int j = 0; j < ns; j++) {
          double a[3], b[3];
          wake_point(u, j, k + 1, a);
          wake_point(u, j + 1, k + 1, b);
          back[j] = seg_wz(a, b, x);
        }
        double *kk = u->kern + ((size_t)k * u->nh + h) * ns;
        for (int j = 0; j < ns; j++) kk[j] = front[j] + strm[j + 1] - back[j] - strm[j];
        double *tmp = front;
        front = back;
        back = tmp;
      }
    }
done:
  free(span_a);
  free(span_b);
  free(strm);
  return st;
}

/* The next count doubles of the block at base (NULL: only counting). */
static double *part(double *base, size_t *at, size_t count) {
  double *p = base ? base + *at : NULL;
  *at += count;
  return p;
}

/* The arrays of doubles of u, one after the other from base (zeroed by the caller); with base
 * NULL only their total is counted (and the pointers stay NULL). Returns that total. */
static size_t lay_out(ml_uvlm *u, double *base) {
  const size_t n = (size_t)u->n, ns = (size_t)u->ns, K = (size_t)u->K, nh = (size_t)u->nh;
  size_t at = 0;
  u->ye = part(base, &at, ns + 1);
  u->dy = part(base, &at, ns);
  u->chord = part(base, &at, ns);
  u->cp = (double(*)[3])part(base, &at, 3 * n);
  u->ring = (double(*)[4][3])part(base, &at, 12 * n);
  u->area = part(base, &at, n);
  u->te = (double(*)[3])part(base, &at, 3 * (ns + 1));
  u->kern = part(base, &at, K * nh * ns);
  u->hist = part(base, &at, (K + 1) * ns);
  u->hist_r = part(base, &at, (K + 1) * ns);
  u->gam = part(base, &at, n);
  u->gam_prev = part(base, &at, n);
  u->gam_s = part(base, &at, n);
  u->rhs = part(base, &at, n);
  u->wash = part(base, &at, n);
  u->far_gamma = part(base, &at, ns);
  return at;
}

ml_status ml_uvlm_create(const ml_uvlm_def *d, ml_uvlm **out, ml_error *err) {
  *out = NULL;
  ml_status st = check_def(d, err);
  if (st != ML_OK) return st;
  ml_uvlm *u = calloc(1, sizeof *u);
  if (!u) return ml_fail(err, ML_ERUNTIME, "uvlm: out of memory");
  u->d = *d;
  u->nc = d->nc;
  u->ns = d->ns;
  u->n = d->nc * d->ns;
  u->nh = u->n / 2;
  u->K = d->max_steps;
  u->S = 0.5 * d->span_m * (d->root_chord_m + d->tip_chord_m);
  u->c_mean = u->S / d->span_m;
  u->dt = d->step_s > 0.0 ? d->step_s : u->c_mean / (d->nc * d->V_mps);
  u->ca = cos(d->alpha_rad);
  u->sa = sin(d->alpha_rad);
  u->shift[0] = d->V_mps * u->dt * u->ca;
  u->shift[1] = 0.0;
  u->shift[2] = d->V_mps * u->dt * u->sa;
  size_t n = (size_t)u->n;
  u->block = calloc(lay_out(u, NULL), sizeof *u->block);
  if (u->block) lay_out(u, u->block);
  u->lu = gsl_matrix_alloc(n, n);
  u->lu_s = gsl_matrix_alloc(n, n);
  u->perm = gsl_permutation_alloc(n);
  u->perm_s = gsl_permutation_alloc(n);
  if (!u->block || !u->lu || !u->lu_s || !u->perm || !u->perm_s) {
    ml_uvlm_free(u);
    return ml_fail(err, ML_ERUNTIME, "uvlm: out of memory for %d x %d panels and %d steps", d->nc,
                   d->ns, d->max_steps);
  }
  build_geometry(u);
  st = build_matrices(u, err);
  if (st != ML_OK) {
    ml_uvlm_free(u);
    return st;
  }
  st = build_kernels(u, err);
  if (st != ML_OK) {
    ml_uvlm_free(u);
    return st;
  }
  *out = u;
  return ML_OK;
}

int ml_uvlm_n_panels(const ml_uvlm *u) { return u->n; }
const double (*ml_uvlm_control_points(const ml_uvlm *u))[3] { return (const double(*)[3])u->cp; }
double ml_uvlm_area(const ml_uvlm *u) { return u->S; }
double ml_uvlm_mean_chord(const ml_uvlm *u) { return u->c_mean; }
double ml_uvlm_step(const ml_uvlm *u) { return u->dt; }
const ml_uvlm_def *ml_uvlm_definition(const ml_uvlm *u) { return &u->d; }
void ml_uvlm_strips(const ml_uvlm *u, const double **y_edge, const double **chord) {
  *y_edge = u->ye;
  *chord = u->chord;
}
const double *ml_uvlm_gamma(const ml_uvlm *u, int steady_solution) {
  return steady_solution ? u->gam_s : u->gam;
}

/* ------------------------------------------------------------------ solving */

/* rhs = -(Q_inf . n + external wash) at time t (the wake's wash is added by the caller) */
static void base_rhs(ml_uvlm *u, double t, ml_uvlm_wash_fn wash, const void *ud) {
  for (int p = 0; p < u->n; p++) u->wash[p] = 0.0;
  if (wash) wash(ud, t, u->n, (const double(*)[3])u->cp, u->wash);
  double qn = u->d.V_mps * u->sa;
  for (int p = 0; p < u->n; p++) u->rhs[p] = -(qn + u->wash[p]);
}

static void solve(const gsl_matrix *lu, const gsl_permutation *perm, const double *rhs, double *x,
                  int n) {
  gsl_vector_const_view b = gsl_vector_const_view_array(rhs, (size_t)n);
  gsl_vector_view v = gsl_vector_view_array(x, (size_t)n);
  gsl_linalg_LU_solve(lu, perm, &b.vector, &v.vector);
}

/* Lift = Kutta-Joukowski of the bound segments (rho V Gamma_TE dy per strip) + the unsteady
 * Bernoulli term (rho sum dGamma/dt A, normal to the plate). The added-mass (non-circulatory)
 * part is Theodorsen's: per strip, the dGamma/dt term less rho (c/2) dGamma_TE/dt dy, which
 * is the rate of change of the strip's bound circulation acting at the half chord and belongs
 * to the circulatory lift (for a plate in 2-D this leaves rho pi c^2/4 times the acceleration
 * of the normal flow, the flat plate's apparent mass). */
/* the dGamma/dt integral over the wing and its added-mass part, per unit density (m^3/s^2) */
static void unsteady_terms(const ml_uvlm *u, const double *g, const double *g_prev, double dt,
                           double *dphi_out, double *added_out) {
  double dphi = 0.0, arm = 0.0;
  /* the potential jump on panel (r, j) is Gamma_r-1,j ahead of its ring's leading segment
   * (the first quarter of the panel) and Gamma_r,j behind it */
  for (int p = 0; p < u->n; p++) {
    double gd = g[p] - g_prev[p];
    double ga = p >= u->ns ? g[p - u->ns] - g_prev[p - u->ns] : 0.0;
    dphi += (0.75 * gd + 0.25 * ga) / dt * u->area[p];
  }
  const double *gte = g + (size_t)(u->nc - 1) * u->ns;
  const double *pte = g_prev + (size_t)(u->nc - 1) * u->ns;
  for (int j = 0; j < u->ns; j++) arm += (gte[j] - pte[j]) / dt * 0.5 * u->chord[j] * u->dy[j];
  *dphi_out = u->ca * dphi;
  *added_out = u->ca * (dphi - arm);
}

double ml_uvlm_added_CL(const ml_uvlm *u, const double *gamma, const double *gamma_prev,
                        double dt_s) {
  double dphi, added;
  unsteady_terms(u, gamma, gamma_prev, dt_s, &dphi, &added);
  return added / (0.5 * u->d.V_mps * u->d.V_mps * u->S);
}

static void loads_of(const ml_uvlm *u, double t, const double *g, const double *g_prev, double dt,
                     ml_uvlm_loads *l) {
  const double V = u->d.V_mps;
  double kj = 0.0, dphi = 0.0, added = 0.0;
  const double *gte = g + (size_t)(u->nc - 1) * u->ns;
  for (int j = 0; j < u->ns; j++) kj += gte[j] * u->dy[j];
  if (g_prev) unsteady_terms(u, g, g_prev, dt, &dphi, &added);
  l->t_s = t;
  l->step = u->step;
  double q = 0.5 * V * V * u->S; /* per unit density */
  l->CL = (V * kj + dphi) / q;
  l->CL_added = added / q;
  l->CL_circ = l->CL - l->CL_added;
}

static void record_te(ml_uvlm *u, int k) {
  const double *gte = u->gam + (size_t)(u->nc - 1) * u->ns;
  double *h = u->hist + (size_t)k * u->ns, *hr = u->hist_r + (size_t)k * u->ns;
  for (int j = 0; j < u->ns; j++) {
    h[j] = gte[j];
    hr[u->ns - 1 - j] = gte[j];
  }
}

void ml_uvlm_steady(ml_uvlm *u, double t_s, ml_uvlm_wash_fn wash, const void *ud,
                    ml_uvlm_loads *loads) {
  base_rhs(u, t_s, wash, ud);
  solve(u->lu_s, u->perm_s, u->rhs, u->gam_s, u->n);
  if (loads) loads_of(u, t_s, u->gam_s, NULL, 1.0, loads);
}

ml_status ml_uvlm_start(ml_uvlm *u, int steady, ml_uvlm_wash_fn wash, const void *ud,
                        ml_uvlm_loads *loads, ml_error *err) {
  (void)err;
  u->t = 0.0;
  u->step = 0;
  base_rhs(u, 0.0, wash, ud);
  if (steady) {
    solve(u->lu_s, u->perm_s, u->rhs, u->gam, u->n);
    memcpy(u->gam_prev, u->gam, (size_t)u->n * sizeof *u->gam);
    const double *gte = u->gam + (size_t)(u->nc - 1) * u->ns;
    memcpy(u->far_gamma, gte, (size_t)u->ns * sizeof *gte);
    u->far_on = 1;
  } else {
    /* from rest: no wake yet; the trailing segment of the last row is the starting vortex */
    solve(u->lu, u->perm, u->rhs, u->gam, u->n);
    memset(u->gam_prev, 0, (size_t)u->n * sizeof *u->gam_prev);
    u->far_on = 0;
  }
  record_te(u, 0);
  if (loads) loads_of(u, u->t, u->gam, u->gam_prev, u->dt, loads);
  return ML_OK;
}

/* Wash of the wake at step n (rows of ages 0..n-1 carry the trailing-edge strengths of
 * solutions n-1..0), added to rhs with a minus sign. The mirrored half uses the kernels of its
 * mirror image with the strips reversed. */
static void subtract_wake(ml_uvlm *u, int n) {
  int ns = u->ns, half = ns / 2;
  for (int k = 0; k < n; k++) {
    const double *g = u->hist + (size_t)(n - 1 - k) * ns;
    const double *gr = u->hist_r + (size_t)(n - 1 - k) * ns;
    const double *kk = u->kern + (size_t)k * u->nh * ns;
    for (int r = 0; r < u->nc; r++)
      for (int jh = 0; jh < half; jh++) {
        const double *b = kk + (size_t)(r * half + jh) * ns;
        double w = 0.0, wm = 0.0;
        for (int j = 0; j < ns; j++) {
          w += b[j] * g[j];
          wm += b[j] * gr[j];
        }
        u->rhs[r * ns + half + jh] -= w;
        u->rhs[r * ns + half - 1 - jh] -= wm;
      }
  }
  if (u->far_on) {
    /* the wake of the steady flight before t = 0, now behind the rows shed since */
    double far[400], edge[401];
    for (int p = 0; p < u->n; p++) {
      far_wake_wz(u, n, u->cp[p], far, edge);
      double w = 0.0;
      for (int j = 0; j < ns; j++) w += far[j] * u->far_gamma[j];
      u->rhs[p] -= w;
    }
  }
}

ml_status ml_uvlm_advance(ml_uvlm *u, ml_uvlm_wash_fn wash, const void *ud, ml_uvlm_loads *loads,
                          ml_error *err) {
  int n = u->step + 1;
  if (n > u->K)
    return ml_fail(err, ML_EINPUT, "uvlm: step %d: the wake was sized for %d steps", n, u->K);
  double t = n * u->dt;
  base_rhs(u, t, wash, ud);
  subtract_wake(u, n);
  memcpy(u->gam_prev, u->gam, (size_t)u->n * sizeof *u->gam);
  solve(u->lu, u->perm, u->rhs, u->gam, u->n);
  for (int p = 0; p < u->n; p++)
    if (!isfinite(u->gam[p]))
      return ml_fail(err, ML_ERUNTIME, "uvlm: step %d: circulation not finite", n);
  u->step = n;
  u->t = t;
  record_te(u, n);
  if (loads) loads_of(u, u->t, u->gam, u->gam_prev, u->dt, loads);
  return ML_OK;
}

void ml_uvlm_section_cl(const ml_uvlm *u, double *cl) {
  const double V = u->d.V_mps;
  for (int j = 0; j < u->ns; j++) {
    double circ = u->gam[(u->nc - 1) * u->ns + j], added = 0.0;
    for (int r = 0; r < u->nc; r++) {
      int p = r * u->ns + j;
      double ga = r > 0 ? u->gam[p - u->ns] - u->gam_prev[p - u->ns] : 0.0;
      added += (0.75 * (u->gam[p] - u->gam_prev[p]) + 0.25 * ga) / u->dt * u->area[p];
    }
    cl[j] = 2.0 * circ / (V * u->chord[j]) + 2.0 * u->ca * added / (V * V * u->chord[j] * u->dy[j]);
  }
}

/* ------------------------------------------------------------------ lift slope, chi */

static void uniform_wash(const void *ud, double t, int n, const double (*x)[3], double *w) {
  (void)t;
  (void)x;
  double v = *(const double *)ud;
  for (int k = 0; k < n; k++) w[k] = v;
}

ml_status ml_uvlm_lift_slope(const ml_uvlm_def *d, double *CL_alpha, ml_error *err) {
  ml_uvlm_def dd = *d;
  dd.alpha_rad = 0.0;
  dd.max_steps = 0;
  dd.step_s = 0.0;
  ml_uvlm *u;
  ml_status st = ml_uvlm_create(&dd, &u, err);
  if (st != ML_OK) return st;
  /* alpha = 0 keeps the wake in the wing's plane: the lift is exactly linear in the wash,
   * and a uniform upwash w is an angle of attack w / V */
  double w = dd.V_mps;
  ml_uvlm_loads l;
  ml_uvlm_steady(u, 0.0, uniform_wash, &w, &l);
  *CL_alpha = l.CL;
  ml_uvlm_free(u);
  return ML_OK;
}

ml_status mli_need_planform(const ml_aircraft *ac, const char *what, ml_error *err) {
  if (ac->root_chord_m > 0.0 && ac->tip_chord_m > 0.0) return ML_OK;
  return ml_fail(err, ML_EINPUT,
                 "%s: %s needs the wing's planform: give root_chord_m and tip_chord_m in the "
                 "aircraft file",
                 ac->name, what);
}

ml_status ml_uvlm_aircraft_chi(const ml_aircraft *ac, double *chi, double *CL_alpha,
                               ml_error *err) {
  if (mli_need_planform(ac, "chi = uvlm", err)) return ML_EINPUT;
  ml_uvlm_def d;
  ml_uvlm_def_defaults(&d);
  d.span_m = ac->span_m;
  d.root_chord_m = ac->root_chord_m;
  d.tip_chord_m = ac->tip_chord_m;
  double cla;
  ml_status st = ml_uvlm_lift_slope(&d, &cla, err);
  if (st != ML_OK) return st;
  if (CL_alpha) *CL_alpha = cla;
  *chi = 2.0 / M_PI * cla;
  return ML_OK;
}
