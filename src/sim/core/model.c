/* model.c: a model's defaults and its derived members (checked once, so that a step only
 * multiplies), and the aircraft's apparent mass as the commands set it. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "microlift/core/aircraft.h"
#include "microlift/core/derived.h"
#include "microlift/core/mathu.h"
#include "microlift/core/model.h"
#include "microlift/core/status.h"
#include "microlift/core/trim.h"

void ml_aircraft_set_M33(ml_aircraft *ac, double M33_kg) {
  memset(ac->apparent_mass, 0, sizeof ac->apparent_mass);
  ac->apparent_mass[2][2] = M33_kg;
}

const char ml_damping_off_note[] =
    "rotary damping is off (aircraft.damping = off): the aero table's static moments do net "
    "work in still air, so h_t is not conserved and the budget does not close";

int ml_apparent_mass_check(const double M[3][3], char *why, size_t n) {
  /* positive semi-definite: every principal minor >= 0 (the leading ones alone do not
   * suffice for semi-definiteness); a rounding allowance of 1e-12 of the terms' scale */
  double scale = 0;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) scale = fmax(scale, fabs(M[i][j]));
  double tol = 1e-12 * scale;
  for (int i = 0; i < 3; i++)
    if (M[i][i] < 0) {
      snprintf(why, n, "M%d%d_kg = %g < 0", i + 1, i + 1, M[i][i]);
      return 1;
    }
  for (int i = 0; i < 3; i++)
    for (int j = i + 1; j < 3; j++)
      if (M[i][i] * M[j][j] - M[i][j] * M[i][j] < -tol * scale) {
        snprintf(why, n, "M%d%d_kg = %g: |M%d%d| > sqrt(M%d%d M%d%d)", i + 1, j + 1, M[i][j], i + 1,
                 j + 1, i + 1, i + 1, j + 1, j + 1);
        return 1;
      }
  double det = M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
               M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
               M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
  if (det < -tol * scale * scale) {
    snprintf(why, n, "M12_kg, M13_kg, M23_kg: det M = %g < 0", det);
    return 1;
  }
  return 0;
}

void ml_model_defaults(ml_model *m) {
  /* keeps m->ac: callers load the aircraft first */
  snprintf(m->name, sizeof m->name, "unnamed");
  m->description[0] = '\0';
  m->source[0] = '\0';
  m->duration_s = 60.0;
  m->step_s = 0.005;
  m->chi = m->ac.chi > 0.0 ? m->ac.chi : (2.0 / M_PI) * m->ac.aero.CL_alpha_per_rad;
  m->chi_uvlm_CL_alpha = m->ac.chi > 0.0 ? m->ac.chi_uvlm_CL_alpha : 0.0;
  m->aero_forces = 1;
  m->rho_fixed = 0.0;
  m->n_wind = 0;
  memset(&m->init, 0, sizeof m->init);
  m->init.h_m = 1000.0;
  m->init.V_mps = 10.0;
  m->init.trim_glide = 1;
  memset(&m->goal, 0, sizeof m->goal);
  m->polar_n = 0;
}

ml_status ml_model_finish(ml_model *m, ml_error *err) {
  ml_aircraft *ac = &m->ac;
  if (!(ac->span_m > 0) || !(ac->area_m2 > 0) || !(ac->mass_kg > 0))
    return ml_fail(err, ML_EINPUT, "%s: aircraft: span, area and mass must be positive", m->source);
  ac->chord_m = ac->area_m2 / ac->span_m;
  double MT[3][3];
  int any = 0;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      if (ac->apparent_mass[i][j] != ac->apparent_mass[j][i])
        return ml_fail(err, ML_EINPUT, "%s: aircraft: apparent-mass tensor is not symmetric",
                       m->source);
      if (ac->apparent_mass[i][j] != 0.0) any = 1;
      MT[i][j] = ac->apparent_mass[i][j] + (i == j ? ac->mass_kg : 0.0);
    }
  m->has_apparent_mass = any;
  char why[128];
  if (ml_apparent_mass_check(ac->apparent_mass, why, sizeof why))
    return ml_fail(err, ML_EINPUT,
                   "%s: aircraft: %s: the apparent-mass tensor is not positive semi-definite",
                   m->source, why);
  m->apparent_mass_diagonal = ac->apparent_mass[0][1] == 0.0 && ac->apparent_mass[0][2] == 0.0 &&
                              ac->apparent_mass[1][2] == 0.0;
  m->inertia_diagonal =
      ac->inertia[0][1] == 0.0 && ac->inertia[0][2] == 0.0 && ac->inertia[1][2] == 0.0;
  if (mlu_chol3(MT, m->mass_total_chol))
    return ml_fail(err, ML_EINPUT,
                   "%s: aircraft: m I + M is not positive definite (apparent mass too negative)",
                   m->source);
  if (mlu_chol3(ac->inertia, m->inertia_chol))
    return ml_fail(err, ML_EINPUT, "%s: aircraft: inertia tensor is not positive definite",
                   m->source);
  /* the inverses are solved once here (M_T X = I): a step then multiplies, never divides */
  for (int j = 0; j < 3; j++) {
    double e[3] = {0, 0, 0}, col[3];
    e[j] = 1.0;
    mlu_chol3_solve(m->mass_total_chol, e, col);
    for (int i = 0; i < 3; i++) m->mass_total_inv[i][j] = col[i];
    mlu_chol3_solve(m->inertia_chol, e, col);
    for (int i = 0; i < 3; i++) m->inertia_inv[i][j] = col[i];
  }
  if (!(m->step_s >= ML_STEP_MIN_S && m->step_s <= ML_STEP_MAX_S))
    return ml_fail(err, ML_EINPUT, "%s: scenario.step_s = %g: expected %g <= step <= %g s",
                   m->source, m->step_s, ML_STEP_MIN_S, ML_STEP_MAX_S);
  if (!(m->duration_s > 0.0))
    return ml_fail(err, ML_EINPUT, "%s: scenario.duration_s = %g: expected a positive time",
                   m->source, m->duration_s);
  if (!(m->chi >= 0.0))
    return ml_fail(err, ML_EINPUT, "%s: aircraft.chi = %g: expected chi >= 0", m->source, m->chi);

  if (m->init.V_over_VS > 0.0) { /* a start at a multiple of the stall speed */
    double VS = ml_stall_speed(m, m->init.h_m);
    if (!isfinite(VS))
      return ml_fail(err, ML_EINPUT, "%s: initial.V_over_VS: the aerodynamic data give no lift",
                     m->source);
    m->init.V_mps = m->init.V_over_VS * VS;
  }
  /* still-air polar against equivalent airspeed (sea level), for the netto variometer */
  m->polar_n = 0;
  m->polar_V0 = 5.0;
  m->polar_dV = 0.5;
  int n = (int)(sizeof m->polar_sink_ratio / sizeof m->polar_sink_ratio[0]);
  for (int i = 0; i < n; i++) {
    ml_glide_trim g;
    ml_error e;
    double V = m->polar_V0 + i * m->polar_dV;
    ml_status st = ml_trim_glide(m, V, 0.0, &g, &e);
    if (st == ML_ERUNTIME) /* the solver could not be had: not an untrimmable speed */
      return ml_fail(err, st, "%s: still-air polar: %s", m->source, e.msg);
    m->polar_sink_ratio[i] = st == ML_OK ? -sin(g.gamma) : NAN;
  }
  m->polar_n = n;
  return ML_OK;
}
