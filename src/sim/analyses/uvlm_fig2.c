/* uvlm_fig2.c: the paper's validation of the microlift model (its Fig. 2) with the
 * vortex-lattice solver of uvlm.c: a tapered wing flying into a linear updraft gradient,
 * unsteady with the gradient over the wing against steady in the wind at the c.g. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "microlift/analyses/uvlm_fig2.h"
#include "microlift/core/status.h"
#include "microlift/core/uvlm.h"

void ml_uvlm_fig2_defaults(ml_uvlm_fig2_spec *s) {
  /* step_chords 0: one panel a step (1 / nc); alpha 0. The chord and speed are the ash26e's
   * mean chord and trimmed speed: they set only the time axis. */
  *s = (ml_uvlm_fig2_spec){.AR = 27.59,
                           .taper = 0.54,
                           .gradient = 0.005,
                           .chords = 30.0,
                           .xcg = 0.25,
                           .chord_m = 0.65,
                           .V_mps = 10.0,
                           .nc = ML_UVLM_NC,
                           .ns = ML_UVLM_NS};
}

void ml_uvlm_fig2_free(ml_uvlm_fig2 *r) {
  free(r->s_chords); /* one block holds every series */
  memset(r, 0, sizeof *r);
}

/* The wind: updraft U = G (X - X0) for X >= X0, X along the flight path (Earth-fixed, the
 * c.g. at X = V t); a point at x (aft, wing frame) is at X = V t + (x_cg - x) cos(alpha). Its
 * normal component is U cos(alpha). */
typedef struct fig2_wind {
  double G, V, X0, x_cg, ca;
  int at_cg; /* 1: every control point gets the wind of the c.g. */
} fig2_wind;

static double updraft(const fig2_wind *w, double X) { return X > w->X0 ? w->G * (X - w->X0) : 0.0; }

static void fig2_wash(const void *ud, double t, int n, const double (*x)[3], double *wn) {
  const fig2_wind *w = ud;
  double Xg = w->V * t;
  for (int k = 0; k < n; k++) {
    double X = w->at_cg ? Xg : Xg + (w->x_cg - x[k][0]) * w->ca;
    wn[k] = updraft(w, X) * w->ca;
  }
}

static ml_status check_spec(const ml_uvlm_fig2_spec *s, ml_error *err) {
  if (!(s->AR >= 1.0 && s->AR <= 100.0))
    return ml_fail(err, ML_EINPUT, "uvlm: aspect ratio %g: expected 1..100", s->AR);
  if (!(s->taper > 0.0 && s->taper <= 2.0))
    return ml_fail(err, ML_EINPUT, "uvlm: taper %g: expected 0 < taper <= 2", s->taper);
  if (!(fabs(s->gradient) <= 0.1))
    return ml_fail(err, ML_EINPUT, "uvlm: gradient %g: expected |(dU/dx)(c/V)| <= 0.1",
                   s->gradient);
  if (!(s->chords > 0.0 && s->chords <= 1000.0))
    return ml_fail(err, ML_EINPUT, "uvlm: %g chords: expected 0..1000", s->chords);
  if (!(s->step_chords >= 1e-3 && s->step_chords <= 2.0))
    return ml_fail(err, ML_EINPUT, "uvlm: step %g chords: expected 0.001..2", s->step_chords);
  if (!(s->xcg >= -1.0 && s->xcg <= 2.0))
    return ml_fail(err, ML_EINPUT,
                   "uvlm: xcg %g: expected -1..2 (fraction of the mean "
                   "aerodynamic chord)",
                   s->xcg);
  if (!(s->chord_m > 0.0 && s->V_mps > 0.0))
    return ml_fail(err, ML_EINPUT, "uvlm: chord %g m, V %g m/s: expected > 0", s->chord_m,
                   s->V_mps);
  double steps = ceil(s->chords / s->step_chords - 1e-9);
  if (steps > 20000)
    return ml_fail(err, ML_EINPUT, "uvlm: %g chords in steps of %g: %.0f steps, at most 20000",
                   s->chords, s->step_chords, steps);
  return ML_OK;
}

/* The wing of the spec (span and chords from AR, taper and the mean chord, the step from
 * step_chords) into d; returns the number of steps. */
static int fig2_wing(const ml_uvlm_fig2_spec *spec, ml_uvlm_def *d) {
  const double c = spec->chord_m, V = spec->V_mps, lam = spec->taper;
  ml_uvlm_def_defaults(d);
  d->span_m = spec->AR * c;
  d->root_chord_m = 2.0 * c / (1.0 + lam);
  d->tip_chord_m = lam * d->root_chord_m;
  d->alpha_rad = spec->alpha_rad;
  d->V_mps = V;
  d->nc = spec->nc;
  d->ns = spec->ns;
  d->step_s = spec->step_chords * c / V;
  int N = (int)ceil(spec->chords / spec->step_chords - 1e-9);
  d->max_steps = N;
  return N;
}

/* The c.g. on the mean aerodynamic chord (quarter-chord line unswept: the MAC's leading edge
 * is at (c_r - mac) / 4) and the wind, whose gradient begins at the wing's foremost leading
 * edge at t = 0; out's geometry and steady model lift. */
static fig2_wind fig2_geometry(const ml_uvlm_fig2_spec *spec, const ml_uvlm_def *d,
                               ml_uvlm_fig2 *out) {
  const double c = spec->chord_m, V = spec->V_mps, lam = spec->taper;
  const double cr = d->root_chord_m, ct = d->tip_chord_m;
  out->mac_m = (2.0 / 3.0) * cr * (1.0 + lam + lam * lam) / (1.0 + lam);
  out->x_cg_m = 0.25 * (cr - out->mac_m) + spec->xcg * out->mac_m;
  const double ca = cos(spec->alpha_rad);
  double x_front = fmin(0.0, 0.25 * (cr - ct)); /* root or tip leading edge */
  fig2_wind w = {spec->gradient * V / c, V, (out->x_cg_m - x_front) * ca, out->x_cg_m, ca, 0};
  out->s_cg_entry = w.X0 / c;
  out->CLm_model_steady = 0.5 * M_PI * spec->gradient * ca;
  return w;
}

/* out's n samples of every series, in one block (ml_uvlm_fig2_free frees it). */
static ml_status fig2_alloc(ml_uvlm_fig2 *out, int n, ml_error *err) {
  out->n = n;
  double *blk = calloc((size_t)n * 10, sizeof *blk);
  if (!blk) return ml_fail(err, ML_ERUNTIME, "uvlm: out of memory");
  double **cols[] = {&out->s_chords, &out->t_s,       &out->CL_a, &out->CL_b,     &out->CL_q,
                     &out->added,    &out->chordwise, &out->lag,  &out->CLm_uvlm, &out->CLm_model};
  for (size_t i = 0; i < sizeof cols / sizeof cols[0]; i++) *cols[i] = blk + i * (size_t)n;
  return ML_OK;
}

/* The lattice: (a), the gradient over the wing; the wing flew steadily in calm air before
 * t = 0. At each instant also (q), steady in the same wind, and (b), steady in the wind of
 * the c.g.; CL_a split into the added-mass, chordwise and lag parts. *dt_out: the step (s). */
static ml_status fig2_lattice(const ml_uvlm_def *d, const fig2_wind *w, ml_uvlm_fig2 *out,
                              double *dt_out, ml_error *err) {
  ml_uvlm *u;
  ml_status st = ml_uvlm_create(d, &u, err);
  if (st != ML_OK) return st;
  const double dt = ml_uvlm_step(u);
  *dt_out = dt;
  ml_uvlm_loads l;
  fig2_wind wb = *w;
  wb.at_cg = 1;
  int np = ml_uvlm_n_panels(u), n = out->n;
  double *gq = malloc(2 * (size_t)np * sizeof *gq), *gq_prev = gq + np;
  if (!gq) st = ml_fail(err, ML_ERUNTIME, "uvlm: out of memory");
  if (st == ML_OK) st = ml_uvlm_start(u, 1, fig2_wash, w, &l, err);
  for (int k = 0; st == ML_OK && k < n; k++) {
    if (k > 0) st = ml_uvlm_advance(u, fig2_wash, w, &l, err);
    if (st != ML_OK) break;
    ml_uvlm_loads lq, lb;
    ml_uvlm_steady(u, k * dt, fig2_wash, w, &lq);
    memcpy(gq, ml_uvlm_gamma(u, 1), (size_t)np * sizeof *gq);
    ml_uvlm_steady(u, k * dt, fig2_wash, &wb, &lb);
    out->CL_a[k] = l.CL;
    out->CL_q[k] = lq.CL;
    out->CL_b[k] = lb.CL;
    out->added[k] = k > 0 ? ml_uvlm_added_CL(u, gq, gq_prev, dt) : 0.0;
    out->chordwise[k] = lq.CL - lb.CL;
    out->lag[k] = l.CL - lq.CL - out->added[k];
    memcpy(gq_prev, gq, (size_t)np * sizeof *gq);
  }
  free(gq);
  ml_uvlm_free(u);
  return st;
}

/* The model: G_m' = (chi V / c)(G - G_m) once the c.g. is in the gradient, G_m = 0 before;
 * its lift against the lattice's, every dt. */
static void fig2_model(const ml_uvlm_fig2_spec *spec, const fig2_wind *w, double dt,
                       ml_uvlm_fig2 *out) {
  const double c = spec->chord_m, V = spec->V_mps, ca = w->ca;
  const int n = out->n;
  const double rate = out->chi * V / c, t_e = w->X0 / V;
  out->max_rel_diff = out->max_rel_diff_added = 0.0;
  for (int k = 0; k < n; k++) {
    double t = k * dt;
    out->t_s[k] = t;
    out->s_chords[k] = V * t / c;
    double Gm = t > t_e ? w->G * -expm1(-rate * (t - t_e)) : 0.0;
    out->CLm_model[k] = 0.5 * M_PI * (c / V) * Gm * ca;
    out->CLm_uvlm[k] = out->CL_a[k] - out->CL_b[k];
    if (out->s_chords[k] >= 1.0 - 1e-9 && fabs(out->CLm_model[k]) > 0.0) {
      double r = fabs(out->CLm_uvlm[k] - out->CLm_model[k]) / fabs(out->CLm_model[k]);
      double ra = fabs(out->added[k] - out->CLm_model[k]) / fabs(out->CLm_model[k]);
      if (r > out->max_rel_diff) {
        out->max_rel_diff = r;
        out->s_max_rel_diff = out->s_chords[k];
      }
      if (ra > out->max_rel_diff_added) out->max_rel_diff_added = ra;
    }
  }
  out->CLm_uvlm_end = out->CLm_uvlm[n - 1];
  out->CLm_model_end = out->CLm_model[n - 1];
}

ml_status ml_uvlm_fig2_run(const ml_uvlm_fig2_spec *spec_in, ml_uvlm_fig2 *out, ml_error *err) {
  memset(out, 0, sizeof *out);
  ml_uvlm_fig2_spec sp = *spec_in;
  if (sp.step_chords <= 0.0 && sp.nc > 0) sp.step_chords = 1.0 / sp.nc;
  ml_status st = check_spec(&sp, err);
  if (st != ML_OK) return st;
  ml_uvlm_def d;
  int N = fig2_wing(&sp, &d);
  st = ml_uvlm_lift_slope(&d, &out->CL_alpha, err);
  if (st != ML_OK) return st;
  out->chi = 2.0 / M_PI * out->CL_alpha;
  fig2_wind w = fig2_geometry(&sp, &d, out);
  st = fig2_alloc(out, N + 1, err);
  if (st != ML_OK) return st;
  double dt = 0.0;
  st = fig2_lattice(&d, &w, out, &dt, err);
  if (st != ML_OK) {
    ml_uvlm_fig2_free(out);
    return st;
  }
  fig2_model(&sp, &w, dt, out);
  return ML_OK;
}
