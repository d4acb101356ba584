/* polar.c: drag polar and steady-glide hodograph with a constant microlift coefficient
 * (docs/model.md section 8, the paper's Fig. 4).
 *
 * The aircraft's table at beta = 0 in wind axes, C_L = Cx sin(a) - Cz cos(a) and
 * C_D = -(Cx cos(a) + Cz sin(a)), with the induced drag moved from the table's aspect ratio
 * AR = b^2 / S to the vehicle's AR_N; the microlift coefficient adds to the lift only. In the
 * steady glide at glide angle g: (C_L + C_Lm) qbar S = W cos(g), C_D qbar S = W sin(g). */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <math.h>

#include "internal_analyses.h"
#include "microlift/analyses/polar.h"
#include "microlift/core/aero.h"
#include "microlift/core/aircraft.h"
#include "microlift/core/atmosphere.h"
#include "microlift/core/status.h"

static const double k_deg = M_PI / 180.0;

static double table_aspect_ratio(const ml_aircraft *ac) {
  return ac->span_m * ac->span_m / ac->area_m2;
}

double ml_polar_oswald(const ml_aircraft *ac) {
  double c[ML_NCOEF], da[ML_NCOEF], db[ML_NCOEF];
  ml_aero_eval_deriv(&ac->aero, 0.0, 0.0, c, da, db);
  /* at alpha = 0, per degree: dC_L/da = Cx k - dCz/da, dC_D/da = -(dCx/da + Cz k) */
  double CL = -c[ML_CZ];
  double dCL = c[ML_CX] * k_deg - da[ML_CZ];
  double dCD = -(da[ML_CX] + c[ML_CZ] * k_deg);
  return 2.0 * CL * dCL / (dCD * M_PI * table_aspect_ratio(ac));
}

/* Table coefficients with the aspect-ratio correction, for a given Oswald factor e. */
static int polar_point(const ml_aircraft *ac, const ml_polar_spec *p, double e, double alpha,
                       ml_polar_point *out) {
  double c[ML_NCOEF];
  ml_aero_eval(&ac->aero, alpha / k_deg, 0.0, c, NULL);
  double sa = sin(alpha), ca = cos(alpha);
  double CL = c[ML_CX] * sa - c[ML_CZ] * ca;
  double CD = -(c[ML_CX] * ca + c[ML_CZ] * sa);
  CD += (1.0 / p->AR_N - 1.0 / table_aspect_ratio(ac)) * CL * CL / (M_PI * e);
  double CLt = CL + p->CLm;
  out->alpha = alpha;
  out->CL = CL;
  out->CD = CD;
  out->efficiency = CD != 0.0 ? CLt / CD : NAN;
  out->V = out->sink = out->V_horiz = NAN;
  if (!(CLt > 0.0) || !(CD > 0.0)) return -1;
  double g = atan2(CD, CLt); /* glide angle, positive down */
  double V = sqrt(2.0 * p->W_N * cos(g) / (ml_isa_density(p->h_m) * p->S_m2 * CLt));
  out->V = V;
  out->sink = V * sin(g);
  out->V_horiz = V * cos(g);
  return 0;
}

int ml_polar_eval(const ml_aircraft *ac, const ml_polar_spec *p, double alpha,
                  ml_polar_point *out) {
  return polar_point(ac, p, ml_polar_oswald(ac), alpha, out);
}

typedef struct best_ctx {
  const ml_aircraft *ac;
  const ml_polar_spec *p;
  double e;
  int which; /* 0: maximize efficiency, 1: minimize sink */
} best_ctx;

/* The quantity to minimize at alpha; a large value where there is no glide. */
static double best_cost(double alpha, void *vp) {
  const best_ctx *b = vp;
  ml_polar_point q;
  if (polar_point(b->ac, b->p, b->e, alpha, &q) != 0) return 1e30;
  return b->which == 0 ? -q.efficiency : q.sink;
}

/* Grid search over the table's alpha range, then Brent's method in the best grid cell. */
static int best_alpha(best_ctx *b, double *alpha_out) {
  const double hi = ml_aero_alpha_max(&b->ac->aero) * k_deg, lo = -hi;
  const int n = 1000;
  int ibest = -1;
  double fbest = 1e30;
  for (int i = 0; i <= n; i++) {
    double f = best_cost(lo + (hi - lo) * i / n, b);
    if (f < fbest) {
      fbest = f;
      ibest = i;
    }
  }
  if (ibest < 0) return -1;
  double a = lo + (hi - lo) * ibest / n;
  *alpha_out = a;
  if (ibest == 0 || ibest == n) return 0; /* optimum at the edge of the data */
  double al = lo + (hi - lo) * (ibest - 1) / n, ar = lo + (hi - lo) * (ibest + 1) / n;
  if (!(best_cost(al, b) > fbest && best_cost(ar, b) > fbest)) return 0;
  gsl_min_fminimizer *s = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
  if (!s) return 0;
  gsl_function fn = {best_cost, b};
  if (gsl_min_fminimizer_set(s, &fn, a, al, ar) == GSL_SUCCESS) {
    for (int it = 0; it < 100; it++) {
      if (gsl_min_fminimizer_iterate(s)) break;
      double x0 = gsl_min_fminimizer_x_lower(s), x1 = gsl_min_fminimizer_x_upper(s);
      if (gsl_min_test_interval(x0, x1, 1e-12, 0.0) == GSL_SUCCESS) break;
    }
    *alpha_out = gsl_min_fminimizer_x_minimum(s);
  }
  gsl_min_fminimizer_free(s);
  return 0;
}

ml_status ml_polar_best_points(const ml_aircraft *ac, const ml_polar_spec *p, ml_polar_best *out,
                               ml_error *err) {
  if (!(p->W_N > 0.0) || !(p->S_m2 > 0.0) || !(p->AR_N > 0.0) || !isfinite(p->CLm))
    return ml_fail(err, ML_EINPUT, "polar: W, S and AR must be positive and C_Lm finite");
  double e = ml_polar_oswald(ac);
  if (!(e > 0.0) || !isfinite(e))
    return ml_fail(err, ML_ERUNTIME, "polar: the table gives no Oswald factor (e = %g)", e);
  best_ctx b = {ac, p, e, 0};
  double a_eff = NAN, a_sink = NAN;
  int r1 = best_alpha(&b, &a_eff);
  b.which = 1;
  int r2 = best_alpha(&b, &a_sink);
  if (r1 || r2)
    return ml_fail(err, ML_ERUNTIME,
                   "polar at AR = %g, C_Lm = %g: no steady glide in the table's alpha range",
                   p->AR_N, p->CLm);
  polar_point(ac, p, e, a_eff, &out->max_eff);
  polar_point(ac, p, e, a_sink, &out->min_sink);
  return ML_OK;
}
