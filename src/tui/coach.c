/* coach.c: the coach cues, computed from the model's derived quantities of the present
 * state and the flight's running statistics (flight.c). Nothing here changes the flight. */
#include <math.h>
#include <stdio.h>

#include "tui.h"

#define R2D (180.0 / M_PI)

void tui_coach_of(const tui_flight *f, tui_coach *c) {
  const ml_derived *d = &f->ss.d;
  c->grad_1ps = hypot(d->dUdx, d->dUdy);
  c->flat = !(c->grad_1ps >= TUI_COACH_FLAT_1PS);
  /* the gradient points where the updraft grows (Earth axes, x north, y east) */
  double grad_dir = atan2(d->dUdy, d->dUdx) * R2D;
  c->grad_rel_deg = c->flat ? NAN : mlu_wrap180_deg(grad_dir - d->psi * R2D);
  /* the ground track against the gradient (the lesson's measure of it, session.c) */
  c->cross_deg = ml_crossing_deg(d, NULL);
  /* beta*: the sideslip within the data's range that gives most microlift. In level flight
   * C_Lm grows with gx cos(alpha) cos(beta) + gy sin(beta) (docs/model.md section 6, gx along the
   * heading, gy along the span). Eq. 22's atan is its stationary point, a maximum when gx
   * cos(alpha) > 0, which clipped to the range is the best there; when the gradient points behind
   * the wing (gx cos(alpha) < 0) it is the minimum, and the best slip is the range's end on the
   * side of gy (the library's beta_star keeps Eq. 22 as printed). */
  double bmax = TUI_COACH_BETA_MAX_DEG;
  double cp = cos(d->psi), sp = sin(d->psi);
  double gx = d->dUdx * cp + d->dUdy * sp, gy = -d->dUdx * sp + d->dUdy * cp;
  double den = gx * cos(d->alpha), bs;
  if (den > 0)
    bs = atan(gy / den) * R2D;
  else if (fabs(gy) <= 0.01 * c->grad_1ps)
    bs = NAN; /* within 0.6 deg of straight behind */
  else
    bs = copysign(90.0, gy); /* an end of the range */
  c->beta_star_clipped = isfinite(bs) && fabs(bs) > bmax;
  c->beta_star_deg = isfinite(bs) ? fmax(-bmax, fmin(bmax, bs)) : NAN;
  if (c->flat || !isfinite(bs))
    c->slip = "any slip"; /* no gradient, or one straight behind */
  else if (fabs(c->beta_star_deg) < 0.5)
    c->slip = "no slip";
  else
    c->slip = c->beta_star_deg > 0 ? "slip right" : "slip left";
  if (c->flat) c->beta_star_deg = NAN;
  c->ml_vario_mps = f->ss.st.ml_vario;
  c->ml_vario_pk_mps = f->ss.st.ml_vario_pk;
  c->clm_pk = f->ss.st.clm_pk;
  /* the budget as the score counts it (physical sources, the artefact apart) */
  ml_score sc;
  ml_session_score(&f->ss, &sc);
  c->ml_m = sc.microlift;
  c->air_m = sc.air;
  c->drag_m = sc.drag;
  c->flow_m = sc.flow;
  c->artefact_m = sc.artefact;
  c->paper = f->ss.model->ac.apparent_mass_model == ML_AMM_PAPER;
}

int tui_coach_advice(const tui_flight *f, const tui_coach *c, char out[][96], int n) {
  int k = 0;
  if (n <= 0) return 0;
  if (c->flat) {
    snprintf(out[k++], 96, "No gradient here: fly to a band or thermal edge on the map.");
  } else {
    double a = c->grad_rel_deg;
    if (c->cross_deg < 60 && k < n)
      snprintf(out[k++], 96, "The updraft grows %.0f deg %s: turn to cross it square on.", fabs(a),
               a > 0 ? "right" : "left");
    else if (k < n)
      snprintf(out[k++], 96, "Crossing at %.0f deg: square enough.", c->cross_deg);
    if (fabs(a) > 45 && fabs(a) < 135 && isfinite(c->beta_star_deg) &&
        fabs(c->beta_star_deg) >= 5 && k < n)
      snprintf(out[k++], 96, "Gradient along the span: %s towards beta* (%s pedal, %s stick).",
               c->slip, c->beta_star_deg > 0 ? "left" : "right",
               c->beta_star_deg > 0 ? "right" : "left");
  }
  if (k < n && c->ml_vario_pk_mps > 0.02)
    snprintf(out[k++], 96, "Microlift working: %+.2f m/s of climb at its peak.",
             c->ml_vario_pk_mps);
  else if (k < n && c->ml_vario_pk_mps < -0.02)
    snprintf(out[k++], 96,
             "Microlift against you (%+.2f m/s): the updraft falls along the "
             "track.",
             c->ml_vario_pk_mps);
  if (k < n && !c->flat && f->ss.d.V > 14)
    snprintf(out[k++], 96, "Slower is more: microlift grows as the speed falls.");
  return k;
}
