/* aero.c: the Table 1 coefficients as a tensor-product natural cubic spline.
 *
 * GSL's gsl_spline2d with gsl_interp2d_bicubic on the mirrored 11 x 7 grid is the
 * interpolant (docs/model.md section 4). It is built once here; its node values and derivatives are
 * then stored as bicubic Hermite patches, so that one evaluation of all six coefficients costs a
 * cell lookup and six 16-term dot products instead of six GSL calls with binary searches.
 * tests/sim/test_aero.c checks the patches against gsl_spline2d_eval and against an
 * independent spline of splines. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp2d.h>
#include <gsl/gsl_spline2d.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal_core.h"
#include "microlift/core/aero.h"
#include "microlift/core/aircraft.h"
#include "microlift/core/control_law.h"
#include "microlift/core/mathu.h"
#include "microlift/core/status.h"
#include "microlift/core/text.h"
#include "spline_eval.h"

/* Parity in beta of each coefficient: Cx, Cz, Cm even (+1); Cy, Cl, Cn odd (-1). */
static const double k_parity[ML_NCOEF] = {1, -1, 1, -1, 1, -1};

static ml_status parse_table(ml_aero_table *t, const char *text, const char *source,
                             ml_error *err) {
  int seen[ML_AERO_NA][4] = {{0}};
  const char *p = text;
  int line = 0, header_seen = 0;
  while (*p) {
    line++;
    char buf[512];
    if (ml_text_line(&p, buf, sizeof buf) >= sizeof buf)
      return ml_fail(err, ML_EINPUT, "%s:%d: line too long", source, line);
    char *s = buf;
    while (*s == ' ' || *s == '\t' || *s == '\r') s++;
    if (*s == '\0' || *s == '#') continue;
    if (!header_seen) {
      if (strncmp(s, "alpha_deg,beta_deg,Cx,Cy,Cz,Cl,Cm,Cn", 37) != 0)
        return ml_fail(err, ML_EINPUT,
                       "%s:%d: header: expected alpha_deg,beta_deg,Cx,Cy,Cz,Cl,Cm,Cn", source,
                       line);
      header_seen = 1;
      continue;
    }
    double v[8];
    char *field[9];
    int nf = ml_csv_split(s, field, 9);
    if (nf != 8)
      return ml_fail(err, ML_EINPUT, "%s:%d: expected 8 comma-separated columns", source, line);
    for (int k = 0; k < 8; k++)
      if (ml_parse_number(field[k], &v[k]))
        return ml_fail(err, ML_EINPUT, "%s:%d: column %d: expected a number", source, line, k + 1);
    double ia = (v[0] - t->alpha_deg[0]) / t->d_alpha, ib = v[1] / t->d_beta;
    if (ia < 0 || ia > ML_AERO_NA - 1 || ia != floor(ia))
      return ml_fail(err, ML_EINPUT, "%s:%d: alpha_deg: expected %g..%g in steps of %g", source,
                     line, t->alpha_deg[0], ml_aero_alpha_max(t), t->d_alpha);
    if (ib < 0 || ib > 3 || ib != floor(ib))
      return ml_fail(err, ML_EINPUT, "%s:%d: beta_deg: expected 0, %g, %g or %g", source, line,
                     t->d_beta, 2 * t->d_beta, 3 * t->d_beta);
    int i = (int)ia, j = (int)ib;
    if (seen[i][j])
      return ml_fail(err, ML_EINPUT, "%s:%d: duplicate row for alpha %g, beta %g", source, line,
                     v[0], v[1]);
    seen[i][j] = 1;
    for (int k = 0; k < ML_NCOEF; k++) {
      t->node[k][i][3 + j] = v[2 + k];
      t->node[k][i][3 - j] = k_parity[k] * v[2 + k];
    }
  }
  for (int i = 0; i < ML_AERO_NA; i++)
    for (int j = 0; j < 4; j++)
      if (!seen[i][j])
        return ml_fail(err, ML_EINPUT, "%s: missing row for alpha %g, beta %g", source,
                       t->alpha_deg[i], t->d_beta * j);
  for (int k = 0; k < ML_NCOEF; k++)
    if (k_parity[k] < 0)
      for (int i = 0; i < ML_AERO_NA; i++)
        if (t->node[k][i][3] != 0.0)
          return ml_fail(err, ML_EINPUT, "%s: odd coefficient %d is not 0 at beta 0", source, k);
  return ML_OK;
}

ml_status ml_aero_table_build(ml_aero_table *t, const char *csv_text, const char *source,
                              ml_error *err) {
  return ml_aero_table_build_grid(t, csv_text, source, 25.0, 15.0, err);
}

ml_status ml_aero_table_build_grid(ml_aero_table *t, const char *csv_text, const char *source,
                                   double alpha_max_deg, double beta_max_deg, ml_error *err) {
  memset(t, 0, sizeof *t);
  /* the paper's grid: edges 25 and 15 deg, steps of 5 */
  t->d_alpha = 2.0 * alpha_max_deg / (ML_AERO_NA - 1);
  t->d_beta = 2.0 * beta_max_deg / (ML_AERO_NB - 1);
  t->inv_d_alpha = 1.0 / t->d_alpha;
  t->inv_d_beta = 1.0 / t->d_beta;
  for (int i = 0; i < ML_AERO_NA; i++) t->alpha_deg[i] = -alpha_max_deg + t->d_alpha * i;
  for (int j = 0; j < ML_AERO_NB; j++) t->beta_deg[j] = -beta_max_deg + t->d_beta * j;
  ml_status st = parse_table(t, csv_text, source, err);
  if (st != ML_OK) return st;

  double za[ML_AERO_NA * ML_AERO_NB];
  st = ML_OK;
  for (int k = 0; k < ML_NCOEF && st == ML_OK; k++) {
    gsl_spline2d *sp = gsl_spline2d_alloc(gsl_interp2d_bicubic, ML_AERO_NA, ML_AERO_NB);
    gsl_interp_accel *xa = gsl_interp_accel_alloc(), *ya = gsl_interp_accel_alloc();
    if (!sp || !xa || !ya) {
      st = ml_fail(err, ML_ERUNTIME, "%s: out of memory building the spline", source);
    } else {
      for (int i = 0; i < ML_AERO_NA; i++)
        for (int j = 0; j < ML_AERO_NB; j++)
          gsl_spline2d_set(sp, za, (size_t)i, (size_t)j, t->node[k][i][j]);
      if (gsl_spline2d_init(sp, t->alpha_deg, t->beta_deg, za, ML_AERO_NA, ML_AERO_NB) !=
          GSL_SUCCESS)
        st = ml_fail(err, ML_ERUNTIME, "%s: spline initialisation failed", source);
    }
    for (int i = 0; i + 1 < ML_AERO_NA && st == ML_OK; i++)
      for (int j = 0; j + 1 < ML_AERO_NB; j++)
        for (int c = 0; c < 4; c++) {
          int m = c & 1, n = c >> 1;
          double a = t->alpha_deg[i + m], b = t->beta_deg[j + n];
          double(*pt)[ML_NCOEF] = t->patch[i][j];
          pt[c][k] = gsl_spline2d_eval(sp, a, b, xa, ya);
          pt[4 + c][k] = t->d_alpha * gsl_spline2d_eval_deriv_x(sp, a, b, xa, ya);
          pt[8 + c][k] = t->d_beta * gsl_spline2d_eval_deriv_y(sp, a, b, xa, ya);
          pt[12 + c][k] = t->d_alpha * t->d_beta * gsl_spline2d_eval_deriv_xy(sp, a, b, xa, ya);
        }
    gsl_spline2d_free(sp);
    gsl_interp_accel_free(xa);
    gsl_interp_accel_free(ya);
  }
  if (st != ML_OK) return st;

  double c[ML_NCOEF], da[ML_NCOEF], db[ML_NCOEF];
  ml_aero_eval_deriv(t, 0.0, 0.0, c, da, db);
  /* C_L = -Cz cos(a) + Cx sin(a); at a = 0: dC_L/da = -dCz/da + Cx (per rad). */
  t->CL_alpha_per_rad = -da[ML_CZ] * (180.0 / M_PI) + c[ML_CX];
  return ML_OK;
}

/* The derivatives of the Hermite basis of mli_hermite at t. */
static void hermite_slopes(double t, double dh0[2], double dh1[2]) {
  double t2 = t * t;
  dh0[0] = 6 * t2 - 6 * t;
  dh0[1] = -6 * t2 + 6 * t;
  dh1[0] = 3 * t2 - 4 * t + 1;
  dh1[1] = 3 * t2 - 2 * t;
}

void ml_aero_eval(const ml_aero_table *t, double alpha_deg, double beta_deg, double coef[ML_NCOEF],
                  int *outside) {
  int out = 0;
  mli_aero_eval(t, alpha_deg, beta_deg, coef, &out);
  if (outside) *outside = out;
}

void ml_aero_eval_deriv(const ml_aero_table *t, double alpha_deg, double beta_deg,
                        double coef[ML_NCOEF], double d_alpha[ML_NCOEF], double d_beta[ML_NCOEF]) {
  int out = 0;
  double ta, tb;
  int i = mli_locate(alpha_deg, t->alpha_deg[0], t->d_alpha, t->inv_d_alpha, ML_AERO_NA, &ta, &out);
  int j = mli_locate(beta_deg, t->beta_deg[0], t->d_beta, t->inv_d_beta, ML_AERO_NB, &tb, &out);
  double a0[2], a1[2], b0[2], b1[2], da0[2], da1[2], db0[2], db1[2], w[16], wa[16], wb[16];
  mli_hermite(ta, a0, a1);
  mli_hermite(tb, b0, b1);
  hermite_slopes(ta, da0, da1);
  hermite_slopes(tb, db0, db1);
  mli_weights(a0, a1, b0, b1, w);
  mli_weights(da0, da1, b0, b1, wa);
  mli_weights(a0, a1, db0, db1, wb);
  mli_combine(t->patch[i][j], w, coef);
  mli_combine(t->patch[i][j], wa, d_alpha);
  mli_combine(t->patch[i][j], wb, d_beta);
  /* outside the table the held edge value has zero slope */
  int a_out = alpha_deg < t->alpha_deg[0] || alpha_deg > ml_aero_alpha_max(t);
  int b_out = beta_deg < t->beta_deg[0] || beta_deg > ml_aero_beta_max(t);
  for (int k = 0; k < ML_NCOEF; k++) {
    d_alpha[k] = a_out ? 0.0 : d_alpha[k] / t->d_alpha;
    d_beta[k] = b_out ? 0.0 : d_beta[k] / t->d_beta;
  }
}

/* ------------------------------------------------------------------ the whole envelope */

/* Wind axes of (alpha, beta) in body axes: the relative wind's direction v^, the side axis
 * y_w and the lift axis l^ (perpendicular to v^, in the body's x-z plane, away from +z_B). */
static void wind_axes(double alpha, double beta, double vh[3], double yw[3], double lw[3]) {
  double ca = cos(alpha), sa = sin(alpha), cb = cos(beta), sb = sin(beta);
  vh[0] = ca * cb, vh[1] = sb, vh[2] = sa * cb;
  yw[0] = -ca * sb, yw[1] = cb, yw[2] = -sa * sb;
  lw[0] = sa, lw[1] = 0.0, lw[2] = -ca;
}

/* The extension beyond the data (docs/model.md section 4.5). Four properties,
 * each a test in tests/sim/test_envelope.c:
 *  (1) inside the data the caller never comes here: the spline is used as it is, to the bit;
 *  (2) continuous at the edge: at zero distance the clamped point is the actual point, the
 *      wind axes are the same and the force is rebuilt from its own components, the blend
 *      weight is 0 and the drag floor ramps in from 0 (the data's drag is positive);
 *  (3) dissipative: both parts have F . v^ <= 0 (the extension's drag is floored, the plate's
 *      power is -(CD0 + CN90 |v^.z|^3 + CY90 |v^.y|^3)), so their convex blend has too;
 *  (4) restoring: the plate's Cm = -Cm90 (v^.z) pitches towards alpha = 0 and its
 *      Cn = Cn90 (v^.y) yaws into the wind; where the blend is young the data's own edge
 *      moments act (nose down beyond +25 deg, into the wind beyond 15 deg of sideslip; beyond
 *      -25 deg the data's Cm is nose down, and the plate takes over within ~10 deg).
 * The control increments are part of the data at the clamped point, so they fade with it. */
void mli_envelope_extension(const ml_aircraft *ac, double alpha, double beta, ml_controls ctl,
                            double coef[ML_NCOEF]) {
  const ml_envelope *e = &ac->envelope;
  const double a_lim = ml_aero_alpha_max(&ac->aero) * (M_PI / 180.0),
               b_lim = ml_aero_beta_max(&ac->aero) * (M_PI / 180.0);
  double ac_ = fmax(-a_lim, fmin(a_lim, alpha)), bc = fmax(-b_lim, fmin(b_lim, beta));
  double cc[ML_NCOEF], dC[ML_NCOEF];
  ml_aero_eval(&ac->aero, ac_ * (180.0 / M_PI), bc * (180.0 / M_PI), cc, NULL);
  mli_control_increments(&ac->control, ctl, dC);
  for (int k = 0; k < ML_NCOEF; k++) cc[k] += dC[k];

  /* distance beyond the edge, deg, and the blend weight (smoothstep) */
  double dist = fmax(fabs(alpha) - a_lim, fabs(beta) - b_lim) * (180.0 / M_PI);
  double u = e->blend_deg > 0.0 ? fmin(1.0, fmax(0.0, dist / e->blend_deg)) : 1.0;
  double s = u * u * (3.0 - 2.0 * u);

  /* the data's force at the clamped point in its wind axes, applied in the actual ones */
  double vc[3], yc[3], lc[3], vh[3], yw[3], lw[3];
  wind_axes(ac_, bc, vc, yc, lc);
  wind_axes(alpha, beta, vh, yw, lw);
  const double F[3] = {cc[ML_CX], cc[ML_CY], cc[ML_CZ]};
  double D = -mlu_dot(F, vc), Y = mlu_dot(F, yc), Lf = mlu_dot(F, lc);
  D = fmax(D, s * e->CD0);
  double ext[3], plate[3];
  for (int i = 0; i < 3; i++) ext[i] = -D * vh[i] + Y * yw[i] + Lf * lw[i];
  double vy = vh[1], vz = vh[2];
  plate[0] = -e->CD0 * vh[0];
  plate[1] = -e->CD0 * vh[1] - e->CY90 * vy * fabs(vy);
  plate[2] = -e->CD0 * vh[2] - e->CN90 * vz * fabs(vz);
  coef[ML_CX] = (1.0 - s) * ext[0] + s * plate[0];
  coef[ML_CY] = (1.0 - s) * ext[1] + s * plate[1];
  coef[ML_CZ] = (1.0 - s) * ext[2] + s * plate[2];
  coef[ML_CL] = (1.0 - s) * cc[ML_CL];
  coef[ML_CM] = (1.0 - s) * cc[ML_CM] + s * (-e->Cm90 * vz);
  coef[ML_CN] = (1.0 - s) * cc[ML_CN] + s * (e->Cn90 * vy);
}

int ml_aero_coefficients(const ml_aircraft *ac, double alpha, double beta, ml_controls ctl,
                         double coef[ML_NCOEF]) {
  int outside = 0;
  ml_aero_eval(&ac->aero, alpha * (180.0 / M_PI), beta * (180.0 / M_PI), coef, &outside);
  if (outside) {
    mli_envelope_extension(ac, alpha, beta, ctl, coef);
    return 1;
  }
  double dC[ML_NCOEF];
  mli_control_increments(&ac->control, ctl, dC);
  for (int k = 0; k < ML_NCOEF; k++) coef[k] += dC[k];
  return 0;
}
