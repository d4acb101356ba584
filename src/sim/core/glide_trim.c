/* glide_trim.c: the wings-level steady glide in calm air.
 *
 * Unknowns alpha, theta, de; equations: body x and z force balance and pitching moment with
 * v' = omega = 0 (beta = phi = da = dr = 0 makes the lateral equations hold by symmetry).
 * Solved with GSL's hybrid (Powell) multiroot solver on the model's own force evaluation,
 * so a trimmed state is an equilibrium of exactly the equations that ml_step integrates. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multiroots.h>
#include <math.h>
#include <string.h>

#include "internal_core.h"
#include "microlift/core/aero.h"
#include "microlift/core/aircraft.h"
#include "microlift/core/atmosphere.h"
#include "microlift/core/control_law.h"
#include "microlift/core/derived.h"
#include "microlift/core/glide_trim.h"
#include "microlift/core/mathu.h"
#include "microlift/core/model.h"
#include "microlift/core/state.h"
#include "microlift/core/status.h"

typedef struct trim_ctx {
  const ml_model *m;
  double V, h;
} trim_ctx;

/* Forces and moment of the glide (alpha, theta, de) in calm air: F_A + weight, Q_y. */
static void glide_residual(const trim_ctx *c, double alpha, double theta, double de,
                           double res[3]) {
  const ml_model *m = c->m;
  ml_xvec x;
  memset(&x, 0, sizeof x);
  x.v[0] = c->V * cos(alpha);
  x.v[2] = c->V * sin(alpha);
  x.r[2] = -c->h;
  mlu_euler_to_quat(0.0, theta, 0.0, x.quat);
  ml_controls ctl = {de, 0.0, 0.0};
  ml_derived d;
  mli_deriv(m, &x, ctl, 0, 0.0, NULL, &d);
  double W = m->ac.mass_kg * ML_G0;
  res[0] = d.F_aero[0] + W * d.L[0][2];
  res[1] = d.F_aero[2] + W * d.L[2][2];
  res[2] = d.Q_aero[1];
}

static int gsl_residual(const gsl_vector *u, void *p, gsl_vector *f) {
  const trim_ctx *c = p;
  double res[3];
  glide_residual(c, gsl_vector_get(u, 0), gsl_vector_get(u, 1), gsl_vector_get(u, 2), res);
  /* scale to comparable sizes: forces by the weight, moment by weight x chord */
  double W = c->m->ac.mass_kg * ML_G0;
  gsl_vector_set(f, 0, res[0] / W);
  gsl_vector_set(f, 1, res[1] / W);
  gsl_vector_set(f, 2, res[2] / (W * c->m->ac.chord_m));
  return GSL_SUCCESS;
}

ml_status ml_trim_glide(const ml_model *m, double V, double h, ml_glide_trim *out, ml_error *err) {
  memset(out, 0, sizeof *out);
  if (!(V > 0.0) || !isfinite(V))
    return ml_fail(err, ML_EINPUT, "glide trim: airspeed %g m/s: expected a positive speed", V);
  trim_ctx c = {m, V, h};
  const ml_aircraft *ac = &m->ac;
  double rho = m->rho_fixed > 0.0 ? m->rho_fixed : ml_isa_density(h);
  double CL_req = 2.0 * ac->mass_kg * ML_G0 / (rho * V * V * ac->area_m2);
  double coef[ML_NCOEF];
  ml_aero_eval(&ac->aero, 0.0, 0.0, coef, NULL);
  double a0 = (CL_req + coef[ML_CZ]) / ac->aero.CL_alpha_per_rad;
  a0 = fmax(-20.0 * M_PI / 180, fmin(20.0 * M_PI / 180, a0));

  gsl_multiroot_fsolver *s = gsl_multiroot_fsolver_alloc(gsl_multiroot_fsolver_hybrids, 3);
  gsl_vector *u = gsl_vector_alloc(3);
  if (!s || !u) {
    if (s) gsl_multiroot_fsolver_free(s);
    if (u) gsl_vector_free(u);
    return ml_fail(err, ML_ERUNTIME, "glide trim: out of memory");
  }
  gsl_multiroot_function fn = {gsl_residual, 3, &c};
  gsl_vector_set(u, 0, a0);
  gsl_vector_set(u, 1, a0 - 0.06);
  gsl_vector_set(u, 2, 0.0);
  gsl_multiroot_fsolver_set(s, &fn, u);
  int status = GSL_CONTINUE, iter = 0;
  while (status == GSL_CONTINUE && iter < 200) {
    iter++;
    if (gsl_multiroot_fsolver_iterate(s)) break;
    status = gsl_multiroot_test_residual(s->f, 1e-14);
  }
  double alpha = gsl_vector_get(s->x, 0), theta = gsl_vector_get(s->x, 1),
         de = gsl_vector_get(s->x, 2);
  double fmaxabs = 0.0;
  for (int i = 0; i < 3; i++) fmaxabs = fmax(fmaxabs, fabs(gsl_vector_get(s->f, i)));
  gsl_vector_free(u);
  gsl_multiroot_fsolver_free(s);

  out->V = V;
  out->h = h;
  out->alpha = alpha;
  out->theta = theta;
  out->gamma = theta - alpha;
  out->de = de;
  out->sink = -V * sin(out->gamma);
  out->LD = -1.0 / tan(out->gamma);
  out->iterations = iter;
  glide_residual(&c, alpha, theta, de, out->residual);

  if (!(fmaxabs < 1e-10) || !isfinite(alpha))
    return ml_fail(err, ML_EINPUT,
                   "glide trim at V = %g m/s, h = %g m: no equilibrium found (residual %.3g)", V, h,
                   fmaxabs);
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
