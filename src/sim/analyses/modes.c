/* modes.c: linear modes of the trimmed wings-level glide.
 *
 *   trim (ml_trim_steady, beta = 0, no gradient)  =>  x0, controls
 *   y' = f(y), f = the model's derivative (mli_deriv, calm air) in the linear coordinates
 *   A = df/dy by central differences  =>  eigenvalues, eigenvectors (gsl_eigen_nonsymmv)
 *   eigenvectors  =>  names (short period, phugoid, roll, spiral, Dutch roll, ...)
 *
 * The coordinates (microlift.h, ML_LIN_*): the state is integrated with a quaternion, but a
 * pilot and the textbooks read attitude as Euler angles, so the linearization perturbs
 * phi, theta, psi, converts them to the quaternion the derivative takes, and turns the
 * derivative's quaternion rate back into Euler-angle rates exactly (through the rate of L,
 * which is bilinear in q and q'). At the wings-level trim (theta away from 90 deg) the map is
 * smooth and invertible, so the eigenvalues are those of the quaternion form less its norm
 * direction.
 *
 * The microlift's direction F_m = |F^_m| unit(perp F^_m) is homogeneous of degree one in G,
 * not linear in general. With the paper's tensor M = diag(0, 0, M33), F^_m always lies along
 * z_B, so F_m = M33 c unit(perp z_B) with c linear in G, and the central difference is the
 * exact derivative. For a general M the derivative along each entry of G is what is taken. */
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "internal_analyses.h"
#include "microlift/analyses/handling.h"
#include "microlift/analyses/modes.h"
#include "microlift/core/aero.h"
#include "microlift/core/aircraft.h"
#include "microlift/core/atmosphere.h"
#include "microlift/core/mathu.h"
#include "microlift/core/model.h"
#include "microlift/core/state.h"
#include "microlift/core/status.h"
#include "microlift/core/trim.h"

enum { N = ML_LIN_N };

static const char *const k_kind_name[ML_MODE_NKIND] = {
    "short_period", "phugoid", "roll", "spiral", "dutch_roll", "lateral_real", "lag", "zero"};

const char *ml_mode_kind_name(ml_mode_kind k) {
  return (unsigned)k < ML_MODE_NKIND ? k_kind_name[k] : "unknown";
}

/* The integrated vector at trim + y. */
static void lin_xvec(const ml_modes *md, const double y[N], ml_xvec *x) {
  *x = md->x0.x;
  for (int i = 0; i < 3; i++) {
    x->v[i] += y[ML_LIN_U + i];
    x->omega[i] += y[ML_LIN_P + i];
  }
  mlu_euler_to_quat(md->trim.phi + y[ML_LIN_PHI], md->trim.theta + y[ML_LIN_THETA], y[ML_LIN_PSI],
                    x->quat);
  x->r[2] = -(md->h + y[ML_LIN_H]);
  for (int k = 0; k < 9; k++) x->G[k / 3][k % 3] += y[ML_LIN_G + k];
}

/* The rate of L = quat_to_dcm(q) along q' (each entry is a quadratic form in q). */
static void dcm_rate(const double q[4], const double qd[4], double Ld[3][3]) {
  double a = q[0], b = q[1], c = q[2], d = q[3];
  double ad = qd[0], bd = qd[1], cd = qd[2], dd = qd[3];
  Ld[0][0] = 2 * (a * ad + b * bd - c * cd - d * dd);
  Ld[0][1] = 2 * (bd * c + b * cd + ad * d + a * dd);
  Ld[0][2] = 2 * (bd * d + b * dd - ad * c - a * cd);
  Ld[1][0] = 2 * (bd * c + b * cd - ad * d - a * dd);
  Ld[1][1] = 2 * (a * ad - b * bd + c * cd - d * dd);
  Ld[1][2] = 2 * (cd * d + c * dd + ad * b + a * bd);
  Ld[2][0] = 2 * (bd * d + b * dd + ad * c + a * cd);
  Ld[2][1] = 2 * (cd * d + c * dd - ad * b - a * bd);
  Ld[2][2] = 2 * (a * ad - b * bd - c * cd + d * dd);
}

/* Euler-angle rates of phi = atan2(L_23, L_33), theta = -asin(L_13), psi = atan2(L_12, L_11)
 * (mlu_dcm_to_euler) when q moves at q'. */
static void euler_rates(const double q[4], const double qd[4], double out[3]) {
  double L[3][3], Ld[3][3];
  mlu_quat_to_dcm(q, L);
  double qn = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  dcm_rate(q, qd, Ld);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      L[i][j] /= qn;
      Ld[i][j] /= qn; /* q' is tangent (q . q' = 0): the norm does not move */
    }
  double c2 = L[1][2] * L[1][2] + L[2][2] * L[2][2]; /* cos^2 theta */
  out[0] = (L[2][2] * Ld[1][2] - L[1][2] * Ld[2][2]) / c2;
  out[1] = -Ld[0][2] / sqrt(c2);
  out[2] = (L[0][0] * Ld[0][1] - L[0][1] * Ld[0][0]) / (L[0][0] * L[0][0] + L[0][1] * L[0][1]);
}

/* y' at y: the model's derivative in calm air with the trim's controls. */
static void lin_rates(const ml_model *m, const ml_modes *md, const double y[N], double f[N]) {
  ml_xvec x, dx;
  lin_xvec(md, y, &x);
  mli_deriv(m, &x, md->trim.ctl, 0, 0.0, &dx, NULL);
  for (int i = 0; i < 3; i++) {
    f[ML_LIN_U + i] = dx.v[i];
    f[ML_LIN_P + i] = dx.omega[i];
  }
  euler_rates(x.quat, dx.quat, f + ML_LIN_PHI);
  f[ML_LIN_H] = -dx.r[2];
  for (int k = 0; k < 9; k++) f[ML_LIN_G + k] = dx.G[k / 3][k % 3];
}

/* Central differences. Steps: 1e-5 of each state's natural size (V for speeds, 2V/b for
 * rates, 1 rad, V/c for G; 1 m of height, over which the density changes by 1e-4): the
 * truncation error, O(step^2) of that size, and the rounding, O(1e-16 / step), both stay
 * below 1e-9 of the entries. */
static void jacobian(const ml_model *m, const ml_modes *md, double A[N][N]) {
  const ml_aircraft *ac = &m->ac;
  double V = md->V, scale[N];
  for (int i = 0; i < 3; i++) {
    scale[ML_LIN_U + i] = V;
    scale[ML_LIN_P + i] = 2.0 * V / ac->span_m;
    scale[ML_LIN_PHI + i] = 1.0;
  }
  scale[ML_LIN_H] = 1e5;
  for (int k = 0; k < 9; k++) scale[ML_LIN_G + k] = V / ac->chord_m;
  for (int j = 0; j < N; j++) {
    double y[N] = {0}, fp[N], fm[N], e = 1e-5 * scale[j];
    y[j] = e;
    lin_rates(m, md, y, fp);
    y[j] = -e;
    lin_rates(m, md, y, fm);
    for (int i = 0; i < N; i++) A[i][j] = (fp[i] - fm[i]) / (2.0 * e);
  }
}

/* Sizes of an eigenvector's parts in comparable units (radians): speeds over V, rates over
 * |lambda| (the angle they sweep), angles, height as the speed it trades for (g h / V^2). */
typedef struct shares {
  double lon, lat, g; /* norms of the longitudinal, lateral and G parts */
  double c[ML_LIN_G]; /* scaled magnitude of each rigid-body component */
} shares;

static shares mode_shares(const ml_mode *md, double V) {
  shares s;
  double lam = hypot(md->re, md->im), rate_scale = 1.0 / fmax(lam, 1e-9);
  for (int k = 0; k < ML_LIN_G; k++) {
    double mag = hypot(md->vec_re[k], md->vec_im[k]);
    double sc = k <= ML_LIN_W   ? 1.0 / V
                : k <= ML_LIN_R ? rate_scale
                : k == ML_LIN_H ? ML_G0 / (V * V)
                                : 1.0;
    s.c[k] = mag * sc;
  }
  static const int lon[] = {ML_LIN_U, ML_LIN_W, ML_LIN_Q, ML_LIN_THETA, ML_LIN_H};
  static const int lat[] = {ML_LIN_V, ML_LIN_P, ML_LIN_R, ML_LIN_PHI, ML_LIN_PSI};
  s.lon = s.lat = s.g = 0.0;
  for (int i = 0; i < 5; i++) {
    s.lon += s.c[lon[i]] * s.c[lon[i]];
    s.lat += s.c[lat[i]] * s.c[lat[i]];
  }
  s.lon = sqrt(s.lon);
  s.lat = sqrt(s.lat);
  for (int k = ML_LIN_G; k < N; k++)
    s.g += md->vec_re[k] * md->vec_re[k] + md->vec_im[k] * md->vec_im[k];
  s.g = sqrt(s.g); /* of a unit vector */
  return s;
}

static double mag(const ml_mode *m) { return hypot(m->re, m->im); }
static int mult(const ml_mode *m) { return m->im > 0.0 ? 2 : 1; }

/* Sort idx[0..n) by |lambda|, largest first. */
static void sort_by_mag(const ml_mode *modes, int *idx, int n) {
  for (int i = 1; i < n; i++)
    for (int j = i; j > 0 && mag(&modes[idx[j]]) > mag(&modes[idx[j - 1]]); j--) {
      int t = idx[j];
      idx[j] = idx[j - 1];
      idx[j - 1] = t;
    }
}

/* Name the modes from their eigenvectors. Each rigid-body root is longitudinal or lateral by
 * the larger part of its eigenvector (at the wings-level trim the two sets decouple to
 * rounding); a root whose eigenvector has any G part is a lag (the G rows depend on G alone,
 * so every other eigenvector has G = 0 to rounding). Of five longitudinal roots the real one
 * that is almost pure height is the height root (zero), the two largest |lambda| the short
 * period, the rest the phugoid. Of five lateral roots the real one that is almost pure
 * heading is the heading root, the complex pair with most sideslip the Dutch roll, the real
 * roots beside it roll (larger |lambda|) and spiral; where no pair is left, the two real
 * roots with most sideslip are the split Dutch roll (lateral_real). */
/* The lateral modes but heading (rest_lat, nrt of them): the complex pair with most sideslip
 * is the Dutch roll, the real ones roll and spiral; with no pair, the two real ones with most
 * sideslip are a split Dutch roll. */
static void name_lateral(ml_mode *modes, const int *rest_lat, int nrt, const shares *sh) {
  int dutch = -1;
  for (int k = 0; k < nrt; k++) {
    int i = rest_lat[k];
    if (modes[i].im > 0.0 &&
        (dutch < 0 || sh[i].c[ML_LIN_V] / sh[i].lat > sh[dutch].c[ML_LIN_V] / sh[dutch].lat))
      dutch = i;
  }
  if (dutch >= 0) {
    int first_real = 1;
    for (int k = 0; k < nrt; k++) {
      ml_mode *md = &modes[rest_lat[k]];
      if (rest_lat[k] == dutch) {
        md->kind = ML_MODE_DUTCH_ROLL;
      } else if (md->im > 0.0) {
        md->kind = ML_MODE_ROLL; /* a second lateral pair: roll and spiral coupled */
      } else {
        md->kind = first_real ? ML_MODE_ROLL : ML_MODE_SPIRAL;
        first_real = 0;
      }
    }
  } else {
    /* all real: the two with most sideslip are the split Dutch roll */
    int side[2] = {-1, -1};
    for (int k = 0; k < nrt; k++) {
      int i = rest_lat[k];
      double b = sh[i].c[ML_LIN_V] / sh[i].lat;
      if (side[0] < 0 || b > sh[side[0]].c[ML_LIN_V] / sh[side[0]].lat) {
        side[1] = side[0];
        side[0] = i;
      } else if (side[1] < 0 || b > sh[side[1]].c[ML_LIN_V] / sh[side[1]].lat) {
        side[1] = i;
      }
    }
    int first_real = 1;
    for (int k = 0; k < nrt; k++) {
      int i = rest_lat[k];
      if (nrt >= 4 && (i == side[0] || i == side[1])) {
        modes[i].kind = ML_MODE_LATERAL_REAL;
      } else {
        modes[i].kind = first_real ? ML_MODE_ROLL : ML_MODE_SPIRAL;
        first_real = 0;
      }
    }
  }
}

static void name_modes(ml_mode *modes, int n, double V) {
  int lon[N], lat[N], nlon = 0, nlat = 0;
  shares sh[N];
  for (int i = 0; i < n; i++) {
    sh[i] = mode_shares(&modes[i], V);
    if (sh[i].g > 1e-3)
      modes[i].kind = ML_MODE_LAG;
    else if (sh[i].lon >= sh[i].lat)
      lon[nlon++] = i;
    else
      lat[nlat++] = i;
  }
  sort_by_mag(modes, lon, nlon);
  sort_by_mag(modes, lat, nlat);
  /* height and heading: the smallest real root of each set, if its eigenvector is mostly h
   * (psi) */
  int rest_lon[N], nrl = 0, rest_lat[N], nrt = 0;
  int zl = -1, zt = -1;
  for (int k = nlon - 1; k >= 0 && zl < 0; k--) {
    const ml_mode *md = &modes[lon[k]];
    if (md->im == 0.0 && sh[lon[k]].c[ML_LIN_H] > 0.5 * sh[lon[k]].lon) zl = lon[k];
    if (md->im == 0.0) break; /* only the smallest real one */
  }
  /* (the heading root is exactly zero in still air; a neutral roll or spiral may share the
   * smallest |lambda|: of those, the most heading-like) */
  double lat_small = -1.0, best_psi = 0.5;
  for (int k = nlat - 1; k >= 0; k--) {
    const ml_mode *md = &modes[lat[k]];
    if (md->im != 0.0) continue;
    if (lat_small < 0.0) lat_small = mag(md);
    if (mag(md) > lat_small + ML_MODE_NEUTRAL) break;
    double share = sh[lat[k]].c[ML_LIN_PSI] / sh[lat[k]].lat;
    if (share > best_psi) {
      best_psi = share;
      zt = lat[k];
    }
  }
  for (int k = 0; k < nlon; k++)
    if (lon[k] == zl)
      modes[zl].kind = ML_MODE_ZERO;
    else
      rest_lon[nrl++] = lon[k];
  for (int k = 0; k < nlat; k++)
    if (lat[k] == zt)
      modes[zt].kind = ML_MODE_ZERO;
    else
      rest_lat[nrt++] = lat[k];

  int count = 0;
  for (int k = 0; k < nrl; k++) {
    ml_mode *md = &modes[rest_lon[k]];
    md->kind = count < 2 ? ML_MODE_SHORT_PERIOD : ML_MODE_PHUGOID;
    count += mult(md);
  }

  name_lateral(modes, rest_lat, nrt, sh);
}

/* Turn the eigenvector (and its left partner the other way) so that its largest component,
 * in the units of mode_shares, is real and positive: a reproducible phase for printing and
 * for tests. */
static void fix_phase(ml_mode *md, double V) {
  shares s = mode_shares(md, V);
  int kmax = 0;
  double best = -1.0;
  for (int k = 0; k < N; k++) {
    double c = k < ML_LIN_G ? s.c[k] : 0.0;
    if (md->kind == ML_MODE_LAG) c = k >= ML_LIN_G ? hypot(md->vec_re[k], md->vec_im[k]) : 0.0;
    if (c > best) {
      best = c;
      kmax = k;
    }
  }
  double a = hypot(md->vec_re[kmax], md->vec_im[kmax]);
  if (!(a > 0.0)) return;
  double cr = md->vec_re[kmax] / a, ci = -md->vec_im[kmax] / a; /* e^{-i theta} */
  for (int k = 0; k < N; k++) {
    double vr = md->vec_re[k], vi = md->vec_im[k];
    md->vec_re[k] = vr * cr - vi * ci;
    md->vec_im[k] = vr * ci + vi * cr;
    double wr = md->left_re[k], wi = md->left_im[k]; /* times e^{+i theta} */
    md->left_re[k] = wr * cr + wi * ci;
    md->left_im[k] = -wr * ci + wi * cr;
  }
  md->vec_im[kmax] = 0.0;
}

/* A pair with |lambda| below ML_MODE_NEUTRAL is a double zero root split by rounding (the
 * heading and, say, a neutral roll without roll damping): make it two real neutral roots
 * over the same two-dimensional subspace, the first as close to a pure heading change as the
 * subspace allows (the heading direction is an exact eigenvector in still air, nothing
 * depends on psi), the second orthogonal to it. With y's part c1 p1 + c2 p2 on
 * p1 = Re v, p2 = Im v (c1 = 2 Re(w) . y, c2 = -2 Im(w) . y) and the new basis P R, the new
 * coordinates are R^-1 c. */
static void split_neutral_pair(ml_mode *a, ml_mode *b) {
  double p[2][N], l[2][N];
  for (int k = 0; k < N; k++) {
    p[0][k] = a->vec_re[k];
    p[1][k] = a->vec_im[k];
    l[0][k] = 2.0 * a->left_re[k];
    l[1][k] = -2.0 * a->left_im[k];
  }
  double G00 = 0, G01 = 0, G11 = 0;
  for (int k = 0; k < N; k++) {
    G00 += p[0][k] * p[0][k];
    G01 += p[0][k] * p[1][k];
    G11 += p[1][k] * p[1][k];
  }
  double g0 = p[0][ML_LIN_PSI], g1 = p[1][ML_LIN_PSI], det = G00 * G11 - G01 * G01;
  double R[2][2] = {{1, 0}, {0, 1}}; /* columns: alpha, beta */
  if (hypot(g0, g1) > 1e-12 && det > 0.0) {
    R[0][0] = (G11 * g0 - G01 * g1) / det;
    R[1][0] = (G00 * g1 - G01 * g0) / det;
    R[0][1] = -g1;
    R[1][1] = g0;
  }
  double rdet = R[0][0] * R[1][1] - R[0][1] * R[1][0];
  double Ri[2][2] = {{R[1][1] / rdet, -R[0][1] / rdet}, {-R[1][0] / rdet, R[0][0] / rdet}};
  ml_mode *out[2] = {a, b};
  double re = a->re;
  for (int c = 0; c < 2; c++) {
    ml_mode *o = out[c];
    memset(o, 0, sizeof *o);
    o->re = re;
    double nrm = 0.0;
    for (int k = 0; k < N; k++) {
      o->vec_re[k] = R[0][c] * p[0][k] + R[1][c] * p[1][k];
      o->left_re[k] = Ri[c][0] * l[0][k] + Ri[c][1] * l[1][k];
      nrm += o->vec_re[k] * o->vec_re[k];
    }
    nrm = sqrt(nrm);
    for (int k = 0; k < N; k++) {
      o->vec_re[k] /= nrm;
      o->left_re[k] *= nrm;
    }
  }
}

static void fill_times(ml_mode *md) {
  md->period_s = md->im > 0.0 ? 2.0 * M_PI / md->im : NAN;
  md->damping_ratio = md->im > 0.0 ? -md->re / hypot(md->re, md->im) : NAN;
  md->t_half_s = md->re < -ML_MODE_NEUTRAL ? M_LN2 / -md->re : NAN;
  md->t_double_s = md->re > ML_MODE_NEUTRAL ? M_LN2 / md->re : NAN;
}

/* Why there is no glide to linearize at V, h (the trim did not converge): too slow for the
 * data, or the solver's own note. Returns ML_ERUNTIME. */
static ml_status untrimmable(const ml_model *m, double V, double h, const ml_trim *t,
                             ml_error *err) {
  /* too slow for the data the solver only says it diverged: say why */
  const ml_aircraft *ac = &m->ac;
  double rho = m->rho_fixed > 0.0 ? m->rho_fixed : ml_isa_density(h);
  double CL_req = 2.0 * ac->mass_kg * ML_G0 / (rho * V * V * ac->area_m2), CL_max = 0.0;
  for (int i = -250; i <= 250; i++) {
    double coef[ML_NCOEF], a = 0.1 * i * M_PI / 180.0;
    ml_aero_eval(&ac->aero, 0.1 * i, 0.0, coef, NULL);
    CL_max = fmax(CL_max, -coef[ML_CZ] * cos(a) + coef[ML_CX] * sin(a));
  }
  char reason[256];
  if (CL_req > CL_max)
    snprintf(reason, sizeof reason,
             "it needs C_L = %.2f, more than the largest of the "
             "aerodynamic data (%.2f): too slow to trim",
             CL_req, CL_max);
  else
    snprintf(reason, sizeof reason, "%s", t->note);
  return ml_fail(err, ML_ERUNTIME, "no wings-level glide to linearize at V = %g m/s, h = %g m: %s",
                 V, h, reason);
}

/* By kind, then the largest |lambda| first (an insertion sort: a score of modes). */
static void sort_modes(ml_mode *mode, int n) {
  for (int i = 1; i < n; i++)
    for (int j = i; j > 0; j--) {
      ml_mode *a = &mode[j - 1], *b = &mode[j];
      if (a->kind < b->kind || (a->kind == b->kind && mag(a) >= mag(b))) break;
      ml_mode tmp = *a;
      *a = *b;
      *b = tmp;
    }
}

/* The modes from the eigenvalues (one of each conjugate pair, im > 0), their right
 * eigenvectors (evec's columns) and left ones (inv's rows); a neutral pair split in two.
 * Returns how many; *roots: the eigenvalues they stand for. */
static int collect_modes(const gsl_vector_complex *eval, const gsl_matrix_complex *evec,
                         const gsl_matrix_complex *inv, ml_mode *mode, int *roots) {
  int n = 0;
  *roots = 0;
  for (int i = 0; i < N; i++) {
    gsl_complex l = gsl_vector_complex_get(eval, (size_t)i);
    if (GSL_IMAG(l) < 0.0) continue; /* the conjugate of a pair kept with im > 0 */
    ml_mode *md = &mode[n++];
    md->re = GSL_REAL(l);
    md->im = GSL_IMAG(l);
    *roots += md->im > 0.0 ? 2 : 1;
    for (int k = 0; k < N; k++) {
      gsl_complex v = gsl_matrix_complex_get(evec, (size_t)k, (size_t)i);
      gsl_complex wl = gsl_matrix_complex_get(inv, (size_t)i, (size_t)k);
      md->vec_re[k] = GSL_REAL(v);
      md->vec_im[k] = GSL_IMAG(v);
      md->left_re[k] = GSL_REAL(wl);
      md->left_im[k] = GSL_IMAG(wl);
    }
    if (md->im > 0.0 && hypot(md->re, md->im) < ML_MODE_NEUTRAL) {
      split_neutral_pair(md, &mode[n]);
      n++;
    }
  }
  return n;
}

ml_status ml_modes_compute(const ml_model *m, double V, double h, ml_modes *out, ml_error *err) {
  memset(out, 0, sizeof *out);
  out->V = V;
  out->h = h;
  ml_status st = ml_trim_steady(m, V, h, 0.0, 0.0, 0.0, NULL, &out->trim, err);
  if (st == ML_ERUNTIME) return untrimmable(m, V, h, &out->trim, err);
  if (st != ML_OK) return st;
  /* the trimmed state in calm air (the scenario's wind fields are left out: the glide and
   * its modes are those of still air) */
  const ml_trim *t = &out->trim;
  ml_state *s = &out->x0;
  s->x.v[0] = V * cos(t->alpha);
  s->x.v[2] = V * sin(t->alpha);
  mlu_euler_to_quat(t->phi, t->theta, 0.0, s->x.quat);
  s->x.r[2] = -h;
  s->ctl = t->ctl;
  out->lag_rate = m->chi * V / m->ac.chord_m;

  double y0[N] = {0}, f0[N];
  lin_rates(m, out, y0, f0);
  for (int i = 0; i < 6; i++) out->residual = fmax(out->residual, fabs(f0[i]));
  jacobian(m, out, out->A);

  gsl_matrix *A = gsl_matrix_alloc(N, N);
  gsl_vector_complex *eval = gsl_vector_complex_alloc(N);
  gsl_matrix_complex *evec = gsl_matrix_complex_alloc(N, N);
  gsl_matrix_complex *lu = gsl_matrix_complex_alloc(N, N);
  gsl_matrix_complex *inv = gsl_matrix_complex_alloc(N, N);
  gsl_permutation *perm = gsl_permutation_alloc(N);
  gsl_eigen_nonsymmv_workspace *w = gsl_eigen_nonsymmv_alloc(N);
  st = ML_OK;
  if (!A || !eval || !evec || !lu || !inv || !perm || !w) {
    st = ml_fail(err, ML_ERUNTIME, "modes: out of memory");
    goto done;
  }
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) gsl_matrix_set(A, (size_t)i, (size_t)j, out->A[i][j]);
  gsl_eigen_nonsymmv_params(1, w); /* balance: the states' units differ by orders */
  if (gsl_eigen_nonsymmv(A, eval, evec, w) != GSL_SUCCESS) {
    st = ml_fail(err, ML_ERUNTIME, "modes at V = %g m/s: the eigensolver did not converge", V);
    goto done;
  }
  /* left eigenvectors: the rows of the inverse of the eigenvector matrix */
  int sign;
  gsl_matrix_complex_memcpy(lu, evec);
  if (gsl_linalg_complex_LU_decomp(lu, perm, &sign) != GSL_SUCCESS ||
      gsl_linalg_complex_LU_invert(lu, perm, inv) != GSL_SUCCESS) {
    st = ml_fail(err, ML_ERUNTIME, "modes at V = %g m/s: the eigenvectors are not independent", V);
    goto done;
  }
  int roots, n = collect_modes(eval, evec, inv, out->mode, &roots);
  if (roots != N) {
    st = ml_fail(err, ML_ERUNTIME,
                 "modes at V = %g m/s: the eigenvalues are not in conjugate "
                 "pairs",
                 V);
    goto done;
  }
  out->n = n;
  name_modes(out->mode, n, V);
  for (int i = 0; i < n; i++) {
    fix_phase(&out->mode[i], V);
    fill_times(&out->mode[i]);
  }
  sort_modes(out->mode, n);
done:
  gsl_eigen_nonsymmv_free(w);
  gsl_permutation_free(perm);
  gsl_matrix_complex_free(inv);
  gsl_matrix_complex_free(lu);
  gsl_matrix_complex_free(evec);
  gsl_vector_complex_free(eval);
  gsl_matrix_free(A);
  return st;
}

void ml_modes_state(const ml_modes *md, const double y[N], ml_state *s) {
  memset(s, 0, sizeof *s);
  lin_xvec(md, y, &s->x);
  s->ctl = md->trim.ctl;
  s->psi_cont = y[ML_LIN_PSI];
}

void ml_modes_deviation(const ml_modes *md, const ml_state *s, double y[N]) {
  const ml_xvec *x = &s->x, *x0 = &md->x0.x;
  for (int i = 0; i < 3; i++) {
    y[ML_LIN_U + i] = x->v[i] - x0->v[i];
    y[ML_LIN_P + i] = x->omega[i] - x0->omega[i];
  }
  double L[3][3], qn = 0.0, phi, theta, psi;
  for (int i = 0; i < 4; i++) qn += x->quat[i] * x->quat[i];
  mlu_quat_to_dcm(x->quat, L);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) L[i][j] /= qn;
  mlu_dcm_to_euler(L, &phi, &theta, &psi);
  y[ML_LIN_PHI] = phi - md->trim.phi;
  y[ML_LIN_THETA] = theta - md->trim.theta;
  y[ML_LIN_PSI] = mlu_unwrap(psi, s->psi_cont);
  y[ML_LIN_H] = -x->r[2] - md->h;
  for (int k = 0; k < 9; k++) y[ML_LIN_G + k] = x->G[k / 3][k % 3] - x0->G[k / 3][k % 3];
}

void ml_modes_coordinate(const ml_modes *md, int k, const double y[N], double *z_re, double *z_im) {
  const ml_mode *mo = &md->mode[k];
  double zr = 0.0, zi = 0.0;
  for (int i = 0; i < N; i++) {
    zr += mo->left_re[i] * y[i];
    zi += mo->left_im[i] * y[i];
  }
  *z_re = zr;
  *z_im = zi;
}

/* ------------------------------------------------------------------ plain words */

typedef struct text_buf {
  char *out;
  size_t n, len;
} text_buf;

static void put(text_buf *b, const char *s, size_t k) {
  for (size_t i = 0; i < k; i++, b->len++)
    if (b->len + 1 < b->n) b->out[b->len] = s[i];
  if (b->n) b->out[b->len + 1 < b->n ? b->len : b->n - 1] = '\0';
}

/* One paragraph, word-wrapped: the first line starts with lead, the others with as many
 * spaces; '~' is a space that does not break ("doubling~in~14~s" stays on one line). */
static void para(text_buf *b, const char *lead, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void para(text_buf *b, const char *lead, const char *fmt, ...) {
  char text[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(text, sizeof text, fmt, ap);
  va_end(ap);
  size_t indent = strlen(lead), width = ML_MODES_TEXT_COLS - indent;
  const char *s = text;
  int first = 1;
  while (*s) {
    size_t len = strlen(s), cut = len;
    if (len > width) {
      cut = width;
      while (cut > 0 && s[cut] != ' ') cut--;
      if (cut == 0) cut = width;
    }
    if (first)
      put(b, lead, indent);
    else
      for (size_t i = 0; i < indent; i++) put(b, " ", 1);
    for (size_t i = 0; i < cut; i++) put(b, s[i] == '~' ? " " : s + i, 1);
    put(b, "\n", 1);
    s += cut;
    while (*s == ' ') s++;
    first = 0;
  }
}

const ml_mode *ml_modes_slowest(const ml_modes *md, ml_mode_kind k) {
  const ml_mode *best = NULL;
  for (int i = 0; i < md->n; i++)
    if (md->mode[i].kind == k && (!best || fabs(md->mode[i].re) < fabs(best->re)))
      best = &md->mode[i];
  return best;
}

/* "doubling in 14 s" / "halving in 3.2 s" (unbreakable) */
static void trend(const ml_mode *mo, char *buf, size_t n) {
  double t = isfinite(mo->t_double_s) ? mo->t_double_s : mo->t_half_s;
  const char *verb = isfinite(mo->t_double_s) ? "doubling" : "halving";
  if (!isfinite(t))
    snprintf(buf, n, "neither~growing nor dying~away");
  else
    snprintf(buf, n, "%s~in~%.*f~s", verb, t < 1 ? 2 : t < 10 ? 1 : 0, t);
}

/* What a mode's figures go into its sentence as, after the trend (tr): nothing more, its
 * period, or the time the roll rate takes to settle (three time constants: 95 %). */
typedef enum mode_arg { ARG_TR, ARG_PERIOD_TR, ARG_TR_PERIOD, ARG_SETTLE_TR } mode_arg;

typedef struct mode_text {
  const char *fmt; /* NULL: the next of the row's sentences */
  mode_arg arg;
} mode_text;

/* The sentences of a kind: where it grows (re > ML_MODE_NEUTRAL; for the phugoid only a swing
 * that grows is told so), swings (im > 0) and else, in the order of the summary. */
static const struct {
  ml_mode_kind kind;
  int grows_if_swings;
  mode_text grows, swings, still;
} k_mode_texts[] = {
    {ML_MODE_PHUGOID,
     1,
     {"Phugoid: speed and height swap every %.0f s and the swing grows (%s). Hold the pitch "
      "attitude steady; do not chase the airspeed.",
      ARG_PERIOD_TR},
     {"Phugoid: speed and height swap every %.0f s and the swing dies away (%s): let it settle.",
      ARG_PERIOD_TR},
     {"Phugoid: no swing; a speed change creeps on by itself (%s). Hold the pitch attitude.",
      ARG_TR}},
    {ML_MODE_SPIRAL,
     0,
     {"Spiral: a bank, once begun, steepens by itself (%s) into a tightening, diving turn. Keep "
      "the wings level with small aileron.",
      ARG_TR},
     {NULL, ARG_TR},
     {"Spiral: a small bank levels itself slowly (%s).", ARG_TR}},
    {ML_MODE_SHORT_PERIOD,
     0,
     {"Pitch (short period): unstable (%s): the nose will not hold an attitude by itself.", ARG_TR},
     {"Pitch (short period): after a gust the nose settles within a second or two (%s, period "
      "%.1f s).",
      ARG_TR_PERIOD},
     {"Pitch (short period): the nose settles without overshoot (%s).", ARG_TR}},
    {ML_MODE_ROLL,
     0,
     {"Roll: unstable (%s).", ARG_TR},
     {NULL, ARG_TR},
     {"Roll: the roll rate follows the stick, settling in %.1f~s (%s).", ARG_SETTLE_TR}},
    {ML_MODE_DUTCH_ROLL,
     0,
     {"Dutch roll: a yaw-and-roll wobble every %.1f s that grows (%s): damp it with the rudder.",
      ARG_PERIOD_TR},
     {NULL, ARG_TR},
     {"Dutch roll: a yaw-and-roll wobble every %.1f s that dies away (%s); coordinate turns with "
      "the rudder.",
      ARG_PERIOD_TR}},
    {ML_MODE_LATERAL_REAL,
     0,
     {"Yaw: no wobble; sideslip grows on its own (%s).", ARG_TR},
     {NULL, ARG_TR},
     {"Yaw: no wobble; sideslip settles (%s).", ARG_TR}},
};

size_t ml_modes_describe(const ml_modes *md, char *out, size_t n) {
  text_buf b = {out, n, 0};
  if (n) out[0] = '\0';
  para(&b, "", "Flying qualities at %.3g m/s, h = %.0f m, hands off in still air:", md->V, md->h);
  for (size_t r = 0; r < sizeof k_mode_texts / sizeof k_mode_texts[0]; r++) {
    const ml_mode *mo = ml_modes_slowest(md, k_mode_texts[r].kind);
    if (!mo) continue;
    char tr[64];
    trend(mo, tr, sizeof tr);
    const mode_text *t = &k_mode_texts[r].still;
    if (mo->im > 0.0 && k_mode_texts[r].swings.fmt) t = &k_mode_texts[r].swings;
    if (mo->re > ML_MODE_NEUTRAL && (mo->im > 0.0 || !k_mode_texts[r].grows_if_swings))
      t = &k_mode_texts[r].grows;
    if (t->arg == ARG_TR)
      para(&b, "- ", t->fmt, tr);
    else if (t->arg == ARG_TR_PERIOD)
      para(&b, "- ", t->fmt, tr, mo->period_s);
    else
      para(&b, "- ", t->fmt, t->arg == ARG_PERIOD_TR ? mo->period_s : 3.0 / -mo->re, tr);
  }
  return b.len;
}
