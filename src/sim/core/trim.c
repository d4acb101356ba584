/* trim.c: the one trim solver: steady rectilinear flight in a constant body-axes updraft
 * gradient (docs/model.md section 8, the paper's Fig. 5), and the wings-level glide in calm air
 * that every flight starts from, which is the same problem at beta = 0 without a gradient.
 *
 * The residual is the model's own equations of motion (mli_deriv) at omega = 0 and zero wind
 * at the c.g.: the body-axes gradient enters through the state's reduced gradient
 * G = L^T G_B L, so that M L G L^T v = M G_B v is exactly the F^_m of the paper's Eq. (18),
 * and the projection, the aerodynamic coefficients, control increments and damping are the
 * ones ml_step integrates. With omega = 0 and no wind the translation equation reduces to
 * F_A + F_m + m L g_E = 0 and the rotation equation to Q (+ Munk moment) = 0.
 *
 * Solved with GSL's hybrid (Powell) multiroot solver; controls are not clipped while solving
 * a trim in a gradient (a trim that needs more than the limits is reported as such, not as a
 * failure to converge). The glide solves the same residual for alpha, theta and de against
 * the x and z forces and the pitching moment: with beta = phi = da = dr = 0 the lateral
 * equations hold by symmetry, so a glide is a trim, and a trimmed state is an equilibrium of
 * exactly the equations that ml_step integrates (with the Munk moment of the models that
 * have one). */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multiroots.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal_core.h"
#include "microlift/core/aero.h"
#include "microlift/core/aircraft.h"
#include "microlift/core/atmosphere.h"
#include "microlift/core/control_law.h"
#include "microlift/core/derived.h"
#include "microlift/core/mathu.h"
#include "microlift/core/model.h"
#include "microlift/core/state.h"
#include "microlift/core/status.h"
#include "microlift/core/trim.h"

#define TRIM_N 6
#define TRIM_TOL 1e-10 /* max scaled residual of a converged trim */

typedef struct steady_ctx {
  const ml_model *m; /* a copy of the caller's model with the control limits opened */
  double V, h, beta, dUdx_B, dUdy_B;
} steady_ctx;

static void body_gradient(double dUdx_B, double dUdy_B, double GB[3][3]) {
  memset(GB, 0, 9 * sizeof GB[0][0]);
  GB[2][0] = -dUdx_B;
  GB[2][1] = -dUdy_B;
}

static void gradient_earth(double phi, double theta, double dUdx_B, double dUdy_B, double G[3][3]) {
  double L[3][3], GB[3][3];
  mlu_euler_to_dcm(phi, theta, 0.0, L);
  body_gradient(dUdx_B, dUdy_B, GB);
  /* G = L^T G_B L */
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double s = 0.0;
      for (int k = 0; k < 3; k++)
        for (int l = 0; l < 3; l++) s += L[k][i] * GB[k][l] * L[l][j];
      G[i][j] = s;
    }
}

/* The integrated vector of the steady point (alpha, theta, phi): calm air at the c.g. */
static void steady_xvec(const steady_ctx *c, double alpha, double theta, double phi, ml_xvec *x) {
  memset(x, 0, sizeof *x);
  double V = c->V, cb = cos(c->beta);
  x->v[0] = V * cos(alpha) * cb;
  x->v[1] = V * sin(c->beta);
  x->v[2] = V * sin(alpha) * cb;
  x->r[2] = -c->h;
  mlu_euler_to_quat(phi, theta, 0.0, x->quat);
  gradient_earth(phi, theta, c->dUdx_B, c->dUdy_B, x->G);
}

/* Forces (N) and moments (N m) left over at u = (alpha, theta, phi, de, da, dr). */
static void steady_residual(const steady_ctx *c, const double u[TRIM_N], double res[TRIM_N],
                            ml_derived *d) {
  ml_xvec x;
  steady_xvec(c, u[0], u[1], u[2], &x);
  ml_controls ctl = {u[3], u[4], u[5]};
  mli_deriv(c->m, &x, ctl, 0, 0.0, NULL, d);
  double W = c->m->ac.mass_kg * ML_G0;
  for (int i = 0; i < 3; i++) {
    res[i] = d->F_aero[i] + d->F_m[i] + W * d->L[i][2];
    res[3 + i] = d->Q_aero[i] + d->Q_munk[i];
  }
}

static void residual_scale(const ml_model *m, double scale[TRIM_N]) {
  const ml_aircraft *ac = &m->ac;
  double W = ac->mass_kg * ML_G0;
  scale[0] = scale[1] = scale[2] = W;
  scale[3] = W * ac->span_m;
  scale[4] = W * ac->chord_m;
  scale[5] = W * ac->span_m;
}

/* The unknowns of u = (alpha, theta, phi, de, da, dr) a solve changes and the equations (x,
 * y, z force, l, m, n moment) it zeroes: all six for a trim in a gradient; alpha, theta, de
 * against the x and z forces and the pitching moment for the wings-level glide. */
typedef struct trim_set {
  int n;
  int unknown[TRIM_N], equation[TRIM_N];
} trim_set;
static const trim_set TRIM_ALL = {TRIM_N, {0, 1, 2, 3, 4, 5}, {0, 1, 2, 3, 4, 5}};
static const trim_set TRIM_GLIDE = {3, {0, 1, 3}, {0, 2, 4}};

typedef struct solve_ctx {
  const steady_ctx *c;
  const trim_set *set;
  double u[TRIM_N]; /* the unknowns outside the set keep these values */
} solve_ctx;

static int gsl_steady(const gsl_vector *uv, void *p, gsl_vector *f) {
  const solve_ctx *sc = p;
  double u[TRIM_N], res[TRIM_N], scale[TRIM_N];
  memcpy(u, sc->u, sizeof u);
  for (int i = 0; i < sc->set->n; i++) u[sc->set->unknown[i]] = gsl_vector_get(uv, (size_t)i);
  ml_derived d;
  steady_residual(sc->c, u, res, &d);
  residual_scale(sc->c->m, scale);
  for (int i = 0; i < sc->set->n; i++) {
    int e = sc->set->equation[i];
    if (!isfinite(res[e])) return GSL_EBADFUNC;
    gsl_vector_set(f, (size_t)i, res[e] / scale[e]);
  }
  return GSL_SUCCESS;
}

/* One solve of set's unknowns from u (updated in place); returns the max scaled residual of
 * set's equations (INFINITY when the solver diverged, NaN when memory ran out). */
static double solve_set(const steady_ctx *c, const trim_set *set, double u[TRIM_N],
                        int *iterations) {
  size_t n = (size_t)set->n;
  gsl_multiroot_fsolver *s = gsl_multiroot_fsolver_alloc(gsl_multiroot_fsolver_hybrids, n);
  gsl_vector *uv = gsl_vector_alloc(n);
  if (!s || !uv) {
    if (s) gsl_multiroot_fsolver_free(s);
    if (uv) gsl_vector_free(uv);
    return NAN;
  }
  solve_ctx sc = {c, set, {0}};
  memcpy(sc.u, u, sizeof sc.u);
  gsl_multiroot_function fn = {gsl_steady, n, &sc};
  for (size_t i = 0; i < n; i++) gsl_vector_set(uv, i, u[set->unknown[i]]);
  double worst = INFINITY;
  int iter = 0;
  if (gsl_multiroot_fsolver_set(s, &fn, uv) == GSL_SUCCESS) {
    int status = GSL_CONTINUE;
    while (status == GSL_CONTINUE && iter < 200) {
      iter++;
      if (gsl_multiroot_fsolver_iterate(s)) break;
      status = gsl_multiroot_test_residual(s->f, 1e-14);
    }
    worst = 0.0;
    for (size_t i = 0; i < n; i++) {
      double fi = gsl_vector_get(s->f, i);
      worst = isfinite(fi) ? fmax(worst, fabs(fi)) : INFINITY;
    }
    for (size_t i = 0; i < n; i++) u[set->unknown[i]] = gsl_vector_get(s->x, i);
  }
  for (int i = 0; i < TRIM_N; i++)
    if (!isfinite(u[i])) worst = INFINITY;
  *iterations = iter;
  gsl_vector_free(uv);
  gsl_multiroot_fsolver_free(s);
  return worst;
}

static double solve_from(const steady_ctx *c, double u[TRIM_N], int *iterations) {
  return solve_set(c, &TRIM_ALL, u, iterations);
}

void ml_trim_gradient_earth(const ml_trim *t, double G[3][3]) {
  gradient_earth(t->phi, t->theta, t->dUdx_B, t->dUdy_B, G);
}

void ml_trim_state(const ml_model *m, const ml_trim *t, ml_state *s) {
  memset(s, 0, sizeof *s);
  double r[3] = {0.0, 0.0, -t->h};
  ml_state_set(m, s, r, t->V, t->alpha, t->beta, t->phi, t->theta, 0.0, NULL);
  ml_trim_gradient_earth(t, s->x.G);
  s->ctl = t->ctl;
}

/* Fill out from the solution u of the context's conditions. */
static void fill_result(const steady_ctx *c, const ml_model *user, const double u[TRIM_N],
                        double worst, ml_trim *out) {
  ml_derived d;
  double res[TRIM_N];
  steady_residual(c, u, res, &d);
  out->alpha = u[0];
  out->theta = u[1];
  out->phi = u[2];
  out->ctl = (ml_controls){u[3], u[4], u[5]};
  memcpy(out->residual, res, sizeof out->residual);
  double scale[TRIM_N];
  residual_scale(c->m, scale);
  out->max_residual = 0.0;
  for (int i = 0; i < TRIM_N; i++)
    out->max_residual = fmax(out->max_residual, fabs(res[i]) / scale[i]);
  if (!isfinite(worst)) out->max_residual = INFINITY;
  out->sink = d.sink;
  out->gamma = -asin(fmax(-1.0, fmin(1.0, d.sink / c->V)));
  out->CL = d.CL;
  out->CD = d.CD;
  out->CLm = d.CLm;
  /* E = |(F_A + F_m) perpendicular to v_r| / D */
  double vh[3], F[3], perp[3];
  for (int i = 0; i < 3; i++) {
    vh[i] = d.v_r[i] / d.V;
    F[i] = d.F_aero[i] + d.F_m[i];
  }
  double along = mlu_dot(F, vh), D = -mlu_dot(d.F_aero, vh);
  for (int i = 0; i < 3; i++) perp[i] = F[i] - along * vh[i];
  out->efficiency = D != 0.0 ? mlu_norm(perp) / D : NAN;
  out->converged = out->max_residual <= TRIM_TOL;

  const ml_aircraft *ac = &user->ac;
  const double r2d = 180.0 / M_PI;
  double a = out->alpha * r2d, b = c->beta * r2d;
  out->within_limits = 1;
  out->note[0] = '\0';
  if (!out->converged) {
    out->within_limits = 0;
    snprintf(out->note, sizeof out->note, "no equilibrium found (residual %.3g)",
             out->max_residual);
  } else if (fabs(a) > ml_aero_alpha_max(&ac->aero) + 1e-9 ||
             fabs(b) > ml_aero_beta_max(&ac->aero) + 1e-9) {
    /* (the data's own edge, beta = 15 deg, comes back from asin a few ulps outside: the
     * held edge value is then the node value, so the edge counts as inside) */
    out->within_limits = 0;
    snprintf(out->note, sizeof out->note,
             "needs alpha = %.2f deg, beta = %.2f deg: outside the aerodynamic data "
             "(|alpha| <= %g, |beta| <= %g deg)",
             a, b, ml_aero_alpha_max(&ac->aero), ml_aero_beta_max(&ac->aero));
  } else if (fabs(out->ctl.de) > ac->de_max_deg || fabs(out->ctl.da) > ac->da_max_deg ||
             fabs(out->ctl.dr) > ac->dr_max_deg) {
    out->within_limits = 0;
    snprintf(out->note, sizeof out->note,
             "needs de = %.2f, da = %.2f, dr = %.2f deg: beyond the limits +-%g, +-%g, +-%g",
             out->ctl.de, out->ctl.da, out->ctl.dr, ac->de_max_deg, ac->da_max_deg, ac->dr_max_deg);
  }
}

ml_status ml_trim_steady(const ml_model *m, double V, double h, double beta, double dUdx_B,
                         double dUdy_B, const ml_trim *guess, ml_trim *out, ml_error *err) {
  memset(out, 0, sizeof *out);
  out->V = V;
  out->h = h;
  out->beta = beta;
  out->dUdx_B = dUdx_B;
  out->dUdy_B = dUdy_B;
  out->alpha = out->theta = out->phi = out->gamma = NAN;
  out->sink = out->efficiency = out->CL = out->CD = out->CLm = NAN;
  out->max_residual = INFINITY;
  if (!(V > 0.0) || !isfinite(V))
    return ml_fail(err, ML_EINPUT, "trim: airspeed %g m/s: expected a positive speed", V);
  if (!(h >= -1000.0 && h <= 11000.0))
    return ml_fail(err, ML_EINPUT, "trim: altitude %g m: expected -1000 .. 11000 m", h);
  if (!(fabs(beta) < 0.5 * M_PI))
    return ml_fail(err, ML_EINPUT, "trim: sideslip %g deg: expected |beta| < 90 deg",
                   beta * 180.0 / M_PI);
  if (!isfinite(dUdx_B) || !isfinite(dUdy_B))
    return ml_fail(err, ML_EINPUT, "trim: the updraft gradient must be finite");

  /* solve on a copy whose control limits are open, so that a trim beyond them is found and
   * reported rather than hidden by clipping */
  ml_model *open = malloc(sizeof *open);
  if (!open) return ml_fail(err, ML_ERUNTIME, "trim: out of memory");
  *open = *m;
  open->ac.de_max_deg = open->ac.da_max_deg = open->ac.dr_max_deg = 89.0;
  steady_ctx c = {open, V, h, beta, dUdx_B, dUdy_B};
  double u[TRIM_N] = {NAN, NAN, NAN, NAN, NAN, NAN}, worst = INFINITY;
  int iters = 0;
  if (guess && isfinite(guess->alpha) && isfinite(guess->theta) && isfinite(guess->phi)) {
    double g[TRIM_N] = {guess->alpha,  guess->theta,  guess->phi,
                        guess->ctl.de, guess->ctl.da, guess->ctl.dr};
    memcpy(u, g, sizeof u);
    worst = solve_from(&c, u, &iters);
  }
  if (!(worst <= TRIM_TOL)) {
    /* walk from the calm wings-level glide to the target conditions in n steps */
    ml_glide_trim g0;
    if (ml_trim_glide(open, V, h, &g0, NULL) == ML_OK || isfinite(g0.alpha)) {
      for (int n = 1; n <= 64 && !(worst <= TRIM_TOL); n *= 4) {
        double w[TRIM_N] = {g0.alpha, g0.theta, 0.0, g0.de, 0.0, 0.0};
        double wk = 0.0;
        for (int k = 1; k <= n; k++) {
          double f = (double)k / n;
          steady_ctx ck = {open, V, h, f * beta, f * dUdx_B, f * dUdy_B};
          wk = solve_from(&ck, w, &iters);
          if (!(wk <= TRIM_TOL)) break;
        }
        if (wk <= TRIM_TOL || n == 64) {
          memcpy(u, w, sizeof u);
          worst = wk;
        }
      }
    }
  }
  if (!isfinite(u[0])) worst = INFINITY;
  if (isfinite(worst))
    fill_result(&c, m, u, worst, out);
  else
    snprintf(out->note, sizeof out->note, "no equilibrium found (the solver diverged)");
  out->iterations = iters;
  free(open);
  if (out->converged && out->within_limits) return ML_OK;
  return ml_fail(err, ML_ERUNTIME,
                 "trim at V = %g m/s, beta = %g deg, dU/dx_B = %g, "
                 "dU/dy_B = %g 1/s: %s",
                 V, beta * 180.0 / M_PI, dUdx_B, dUdy_B, out->note);
}

ml_status ml_trim_glide(const ml_model *m, double V, double h, ml_glide_trim *out, ml_error *err) {
  memset(out, 0, sizeof *out);
  if (!(V > 0.0) || !isfinite(V))
    return ml_fail(err, ML_EINPUT, "glide trim: airspeed %g m/s: expected a positive speed", V);
  const ml_aircraft *ac = &m->ac;
  double rho = m->rho_fixed > 0.0 ? m->rho_fixed : ml_isa_density(h);
  double CL_req = 2.0 * ac->mass_kg * ML_G0 / (rho * V * V * ac->area_m2);
  double coef[ML_NCOEF];
  ml_aero_eval(&ac->aero, 0.0, 0.0, coef, NULL);
  double a0 = (CL_req + coef[ML_CZ]) / ac->aero.CL_alpha_per_rad;
  a0 = fmax(-20.0 * M_PI / 180, fmin(20.0 * M_PI / 180, a0));

  /* the glide is flown with the model as it is (controls clipped as in flight) */
  steady_ctx c = {m, V, h, 0.0, 0.0, 0.0};
  double u[TRIM_N] = {a0, a0 - 0.06, 0.0, 0.0, 0.0, 0.0};
  int iter = 0;
  double fmaxabs = solve_set(&c, &TRIM_GLIDE, u, &iter);
  if (isnan(fmaxabs)) return ml_fail(err, ML_ERUNTIME, "glide trim: out of memory");
  double alpha = u[0], theta = u[1], de = u[3];
  ml_derived d;
  double res[TRIM_N];
  steady_residual(&c, u, res, &d);

  out->V = V;
  out->h = h;
  out->alpha = alpha;
  out->theta = theta;
  out->gamma = theta - alpha;
  out->de = de;
  out->sink = -V * sin(out->gamma);
  out->LD = -1.0 / tan(out->gamma);
  out->iterations = iter;
  out->residual[0] = res[0];
  out->residual[1] = res[2];
  out->residual[2] = res[4];

  if (!(fmaxabs < 1e-10) || !isfinite(alpha))
    return ml_fail(err, ML_EINPUT,
                   "glide trim at V = %g m/s, h = %g m: no equilibrium found (residual %.3g)%s", V,
                   h, fmaxabs,
                   ac->apparent_mass_model == ML_AMM_KIRCHHOFF
                       ? ": the kirchhoff model's Munk moment -v x M v adds to the pitching "
                         "moment, and at this speed and apparent mass the elevator cannot "
                         "hold it (docs/model.md 3.8)"
                       : "");
  double a_deg = alpha * 180.0 / M_PI;
  double a_max = ml_aero_alpha_max(&m->ac.aero);
  if (fabs(a_deg) > a_max)
    return ml_fail(err, ML_EINPUT,
                   "glide trim at V = %g m/s: needs alpha = %.2f deg, outside the aerodynamic "
                   "data (|alpha| <= %g deg)",
                   V, a_deg, a_max);
  if (fabs(de) > ac->de_max_deg)
    return ml_fail(err, ML_EINPUT,
                   "glide trim at V = %g m/s: needs elevator %.2f deg, beyond the limit of "
                   "+-%g deg",
                   V, de, ac->de_max_deg);
  if (!(out->gamma < 0.0))
    return ml_fail(err, ML_EINPUT, "glide trim at V = %g m/s: no descending glide", V);
  return ML_OK;
}
