/* rotary.c: the rotary derivatives of the geometry (docs/model.md section 4.4).
 *
 *   wing planform => vortex lattice (uvlm.c): steady strip circulations for a unit angle of
 *                    attack and for a unit roll rate p^ = 1 (normal wash p y)
 *   (table's C_L at alpha, circulations) => strip forces with the rates' velocities =>
 *                    the wing's Clp, Clr, Cnp, Cnr (central differences in the rates)
 *   tail surfaces => their lattice lift slopes, with the arms => Cmq, and the fin's
 *                    Clp, Clr, Cnp, Cnr, Cyp, Cyr
 *   nodes over alpha => GSL natural cubic spline slopes => cubic Hermite in flight
 *
 * The lattice is linear and its wake lies in the wing's plane, so one factorisation serves
 * every angle of attack: the base circulation at alpha is the unit-angle one scaled to the
 * table's C_L there (that is how C_L enters), the roll's is the same at every alpha, and
 * alpha itself enters through the body-axis geometry of the flow (the chordwise speed
 * V cos alpha, the normal V sin alpha). */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_spline.h>
#include <math.h>
#include <string.h>

#include "internal_core.h"
#include "microlift/core/aero.h"
#include "microlift/core/aircraft.h"
#include "microlift/core/status.h"
#include "microlift/core/uvlm.h"
#include "spline_eval.h"

const char *const ml_rotary_names[ML_NRD] = {"Clp", "Clr", "Cnp", "Cnr", "Cmq", "Cyp", "Cyr"};

/* The lattices' meshes: the derivatives are spanwise integrals, which the strips resolve
 * (32 cosine-spaced strips), while the chordwise rows only refine the lift slope (4 rows give
 * the 12-row slope within 0.3 %, at a fiftieth of the load time). */
enum { NS_MAX = 64, WING_NC = 4, WING_NS = 32, TAIL_NC = 4, TAIL_NS = 16 };

/* The wing's strips from the lattice: station y, width dy, chord c, edges ye, and the bound
 * circulations of a unit angle (g_a, uniform wash V) and of p^ = 1 (g_p, wash 2 V y / b). */
typedef struct wing_strips {
  int ns;
  double b, S, V, CL_alpha;
  double y[NS_MAX], dy[NS_MAX], c[NS_MAX], ye[NS_MAX + 1], g_a[NS_MAX], g_p[NS_MAX];
} wing_strips;

typedef struct wash_spec {
  double uniform, per_y; /* wash = uniform + per_y * y */
} wash_spec;

static void linear_wash(const void *ud, double t, int n, const double (*x)[3], double *w) {
  (void)t;
  const wash_spec *ws = ud;
  for (int k = 0; k < n; k++) w[k] = ws->uniform + ws->per_y * x[k][1];
}

static ml_status lattice_strips(const ml_aircraft *ac, wing_strips *w, ml_error *err) {
  ml_uvlm_def d;
  ml_uvlm_def_defaults(&d);
  d.span_m = ac->span_m;
  d.root_chord_m = ac->root_chord_m;
  d.tip_chord_m = ac->tip_chord_m;
  d.nc = WING_NC;
  d.ns = WING_NS;
  ml_uvlm *u;
  ml_status st = ml_uvlm_create(&d, &u, err);
  if (st != ML_OK) return st;
  const int nc = d.nc, ns = d.ns;
  const double *ye, *chord, (*cp)[3] = ml_uvlm_control_points(u);
  ml_uvlm_strips(u, &ye, &chord);
  w->ns = ns;
  w->b = d.span_m;
  w->S = ml_uvlm_area(u);
  w->V = d.V_mps;
  for (int j = 0; j < ns; j++) {
    w->y[j] = cp[j][1];
    w->dy[j] = ye[j + 1] - ye[j];
    w->c[j] = chord[j];
    w->ye[j] = ye[j];
  }
  w->ye[ns] = ye[ns];
  const double *g = ml_uvlm_gamma(u, 1) + (size_t)(nc - 1) * ns;
  ml_uvlm_loads l;
  wash_spec unit = {w->V, 0.0}, roll = {0.0, 2.0 * w->V / w->b};
  ml_uvlm_steady(u, 0.0, linear_wash, &unit, &l);
  w->CL_alpha = l.CL;
  memcpy(w->g_a, g, (size_t)ns * sizeof *g);
  ml_uvlm_steady(u, 0.0, linear_wash, &roll, NULL);
  memcpy(w->g_p, g, (size_t)ns * sizeof *g);
  ml_uvlm_free(u);
  return ML_OK;
}

/* Downwash at the lifting line (half the Trefftz plane's) of strip circulations g, at each
 * station: w(y) = (1 / 4 pi) sum over the edges of the circulation's jump / (y - y_e). */
static void downwash(const wing_strips *w, const double *g, double *wi) {
  for (int j = 0; j < w->ns; j++) {
    double s = 0.0;
    for (int e = 0; e <= w->ns; e++) {
      double jump = (e < w->ns ? g[e] : 0.0) - (e > 0 ? g[e - 1] : 0.0);
      s += jump / (w->y[j] - w->ye[e]);
    }
    wi[j] = s / (4.0 * M_PI);
  }
}

/* Rolling and yawing moment coefficients of the wing as a flat lattice at the flow angle ae,
 * rolling at ph and yawing at rh in its own axes, with profile drag coefficient cd0. Per
 * strip, in the lattice's frame (x aft, z up), the air's velocity is Qx = V cos ae - r y
 * along the chord and Qz = V sin ae + p y - w_i across it; the bound vortex carries
 * rho Q x Gamma (lift rho Qx Gamma, a forward pull rho Qz Gamma) and the section's profile
 * drag acts along Q. */
static void lattice_moments(const wing_strips *w, double ae, double cd0, double ph, double rh,
                            double *Cl, double *Cn) {
  double g[NS_MAX], wi[NS_MAX];
  const double V = w->V, p = 2.0 * V * ph / w->b, r = 2.0 * V * rh / w->b;
  for (int j = 0; j < w->ns; j++) g[j] = ae * w->g_a[j] + ph * w->g_p[j];
  downwash(w, g, wi);
  double L = 0.0, N = 0.0;
  for (int j = 0; j < w->ns; j++) {
    double qx = V * cos(ae) - r * w->y[j], qz = V * sin(ae) + p * w->y[j] - wi[j];
    double drag = 0.5 * cd0 * w->c[j] * w->dy[j] * hypot(qx, qz);
    double fz = -g[j] * qx * w->dy[j] - drag * qz; /* body axes: z down, x forward */
    double fx = g[j] * qz * w->dy[j] - drag * qx;
    L += w->y[j] * fz;
    N -= w->y[j] * fx;
  }
  double qSb = 0.5 * V * V * w->S * w->b;
  *Cl = L / qSb;
  *Cn = N / qSb;
}

/* Body-axis rolling and yawing moment coefficients at body alpha with the table's C_L, rolling
 * at ph and yawing at rh. The flat lattice stands for the wing's zero-lift line: it carries
 * C_L at the flow angle ae = C_L / C_L_alpha, so its axes are the body's turned by
 * th = ae - alpha about y (the camber's zero-lift angle, and the table's nonlinearity); rates
 * go into those axes and the moments come back. */
static void wing_moments(const wing_strips *w, double alpha, double CL, double cd0, double ph,
                         double rh, double *Cl, double *Cn) {
  const double ae = CL / w->CL_alpha, th = ae - alpha, c = cos(th), s = sin(th);
  double lz, nz;
  lattice_moments(w, ae, cd0, c * ph - s * rh, s * ph + c * rh, &lz, &nz);
  *Cl = c * lz + s * nz;
  *Cn = -s * lz + c * nz;
}

/* The wing's four derivatives at alpha, C_L (exact differences: the moments are linear in
 * the rates but for the profile drag's |Q|, whose curvature the small step makes negligible). */
static void wing_derivatives(const wing_strips *w, double alpha, double CL, double cd0,
                             double out[ML_NRD]) {
  const double h = 1e-3;
  double lp, np, lm, nm, lr, nr, lrm, nrm;
  wing_moments(w, alpha, CL, cd0, h, 0.0, &lp, &np);
  wing_moments(w, alpha, CL, cd0, -h, 0.0, &lm, &nm);
  wing_moments(w, alpha, CL, cd0, 0.0, h, &lr, &nr);
  wing_moments(w, alpha, CL, cd0, 0.0, -h, &lrm, &nrm);
  memset(out, 0, ML_NRD * sizeof *out);
  out[ML_RD_CLP] = (lp - lm) / (2 * h);
  out[ML_RD_CNP] = (np - nm) / (2 * h);
  out[ML_RD_CLR] = (lr - lrm) / (2 * h);
  out[ML_RD_CNR] = (nr - nrm) / (2 * h);
}

ml_status mli_rotary_wing(const ml_aircraft *ac, double alpha, double CL, double cd0,
                          double out[ML_NRD], double *CL_alpha, ml_error *err) {
  wing_strips w;
  ml_status st = lattice_strips(ac, &w, err);
  if (st != ML_OK) return st;
  wing_derivatives(&w, alpha, CL, cd0, out);
  if (CL_alpha) *CL_alpha = w.CL_alpha;
  return ML_OK;
}

/* Steady lift slope (per rad) of a trapezoidal surface of area S, span b and taper ratio. */
static ml_status surface_slope(double S, double b, double taper, double *a, ml_error *err) {
  ml_uvlm_def d;
  ml_uvlm_def_defaults(&d);
  d.span_m = b;
  d.root_chord_m = 2.0 * S / (b * (1.0 + taper));
  d.tip_chord_m = taper * d.root_chord_m;
  d.nc = TAIL_NC;
  d.ns = TAIL_NS;
  return ml_uvlm_lift_slope(&d, a, err);
}

/* The tail's derivatives (constant in alpha): the tailplane's pitch damping, the fin's side
 * force from the sideslip the rates give it at its place, beta_fin = (p z_v - r l_v) / V. */
static void tail_derivatives(const ml_aircraft *ac, double a_t, double a_v, double out[ML_NRD]) {
  const ml_tail *t = &ac->tail;
  const double S = ac->area_m2, b = ac->span_m, c = ac->chord_m;
  const double VH = t->ht_area_m2 * t->ht_arm_m / (S * c);
  const double Sv = t->fin_area_m2, lv = t->fin_arm_m, zv = t->fin_z_m;
  const double kv = 2.0 * a_v * Sv / (S * b); /* side force per unit (p z_v - r l_v) b/2 */
  memset(out, 0, ML_NRD * sizeof *out);
  out[ML_RD_CMQ] = -2.0 * a_t * VH * t->ht_arm_m / c;
  out[ML_RD_CYP] = -kv * zv;
  out[ML_RD_CYR] = kv * lv;
  out[ML_RD_CLP] = -kv * zv * zv / b;
  out[ML_RD_CLR] = kv * lv * zv / b;
  out[ML_RD_CNP] = kv * zv * lv / b;
  out[ML_RD_CNR] = -kv * lv * lv / b;
}

/* The table's C_L = -Cz cos a + Cx sin a at alpha (deg), beta = 0, no controls. */
static double table_CL(const ml_aircraft *ac, double alpha_deg) {
  double c[ML_NCOEF], a = alpha_deg * (M_PI / 180.0);
  ml_aero_eval(&ac->aero, alpha_deg, 0.0, c, NULL);
  return -c[ML_CZ] * cos(a) + c[ML_CX] * sin(a);
}

/* Slopes at the nodes of each total from GSL's natural cubic spline. */
static ml_status node_slopes(ml_rotary *rt, ml_error *err) {
  gsl_spline *sp = gsl_spline_alloc(gsl_interp_cspline, ML_RD_NA);
  if (!sp) return ml_fail(err, ML_ERUNTIME, "rotary derivatives: out of memory");
  ml_status st = ML_OK;
  for (int k = 0; k < ML_NRD && st == ML_OK; k++) {
    if (gsl_spline_init(sp, rt->alpha_deg, rt->total[k], ML_RD_NA) != GSL_SUCCESS) {
      st = ml_fail(err, ML_ERUNTIME, "rotary derivatives: spline initialisation failed");
      break;
    }
    for (int i = 0; i < ML_RD_NA; i++) {
      rt->slope[k][i] = gsl_spline_eval_deriv(sp, rt->alpha_deg[i], NULL);
      rt->by_node[i][0][k] = rt->total[k][i];
      rt->by_node[i][1][k] = rt->slope[k][i];
    }
  }
  gsl_spline_free(sp);
  return st;
}

ml_status ml_rotary_build(ml_aircraft *ac, ml_error *err) {
  ml_rotary *rt = &ac->rotary;
  memset(rt, 0, sizeof *rt);
  if (mli_need_planform(ac, "the rotary derivatives of the geometry", err)) return ML_EINPUT;
  wing_strips w;
  ml_status st = lattice_strips(ac, &w, err);
  const ml_tail *t = &ac->tail;
  double a_t = 0.0, a_v = 0.0;
  if (st == ML_OK)
    st = surface_slope(t->ht_area_m2, sqrt(t->ht_aspect * t->ht_area_m2), t->ht_taper, &a_t, err);
  /* the fin with its image in the tailplane and fuselage: a surface of twice its height and
   * area, whose slope per its own area is the fin's (the end-plate effect, an upper bound) */
  if (st == ML_OK)
    st = surface_slope(2.0 * t->fin_area_m2, 2.0 * t->fin_height_m, t->fin_taper, &a_v, err);
  if (st != ML_OK) return st;
  rt->wing_CL_alpha = w.CL_alpha;
  rt->ht_CL_alpha = a_t;
  rt->fin_CL_alpha = a_v;
  double tail[ML_NRD], wing[ML_NRD];
  tail_derivatives(ac, a_t, a_v, tail);
  const double lo = ac->aero.alpha_deg[0], hi = ac->aero.alpha_deg[ML_AERO_NA - 1];
  const double cd0 = ac->envelope.CD0;
  for (int i = 0; i < ML_RD_NA; i++) {
    double a = lo + (hi - lo) * i / (ML_RD_NA - 1);
    rt->alpha_deg[i] = a;
    rt->CL[i] = table_CL(ac, a);
    wing_derivatives(&w, a * (M_PI / 180.0), rt->CL[i], cd0, wing);
    for (int k = 0; k < ML_NRD; k++) {
      rt->wing[k][i] = wing[k];
      rt->tail[k][i] = tail[k];
      rt->total[k][i] = wing[k] + tail[k];
    }
  }
  wing_derivatives(&w, 0.0, 0.0, cd0, wing);
  for (int k = 0; k < ML_NRD; k++) rt->zero_lift[k] = wing[k] + tail[k];
  rt->inv_step = 1.0 / (rt->alpha_deg[1] - rt->alpha_deg[0]);
  st = node_slopes(rt, err);
  rt->built = st == ML_OK;
  return st;
}

void ml_rotary_eval(const ml_aircraft *ac, double alpha, double d[ML_NRD]) {
  const ml_rotary *rt = &ac->rotary;
  if (ac->damping_source == ML_DAMPING_CONSTANTS || !rt->built) {
    d[ML_RD_CLP] = ac->Clp;
    d[ML_RD_CLR] = ac->Clr;
    d[ML_RD_CNP] = ac->Cnp;
    d[ML_RD_CNR] = ac->Cnr;
    d[ML_RD_CMQ] = ac->Cmq;
    d[ML_RD_CYP] = d[ML_RD_CYR] = 0.0;
    return;
  }
  const double a = alpha * (180.0 / M_PI), lo = rt->alpha_deg[0], hi = rt->alpha_deg[ML_RD_NA - 1];
  if (a >= lo && a <= hi) {
    mli_rotary_spline(rt, a, d);
    return;
  }
  /* beyond the data: the edge's values fade into the zero-lift ones (a smoothstep over the
   * envelope's blend width), the same on both sides, so alpha = +-180 deg agree */
  double edge = a > hi ? hi : lo, dist = fabs(a - edge);
  double bw = ac->envelope.blend_deg, u = bw > 0.0 ? fmin(1.0, dist / bw) : 1.0;
  double s = u * u * (3.0 - 2.0 * u);
  mli_rotary_spline(rt, edge, d);
  for (int k = 0; k < ML_NRD; k++) d[k] = (1.0 - s) * d[k] + s * rt->zero_lift[k];
}
