/* scenario.c: scenario files (INI) into a model. Sections:
 *   [scenario]  name, description, duration_s, step_s
 *   [aircraft]  model (built-in name or file), M33_kg | M33_over_m | apparent_mass,
 *               chi, munk_moment, damping, aero_forces
 *   [initial]   x_m, y_m, h_m, V_mps, psi_deg, trim = glide | none, and for trim = none:
 *               alpha_deg, beta_deg, theta_deg, phi_deg, p_dps, q_dps, r_dps, de/da/dr_deg
 *   [wind NAME] type = calm | uniform | gradient | sin2 | sharp | thermal | random, with
 *               the keys of each type (see parse_wind)
 *   [goal]      objective, V_mps, beta_deg, phi_deg, psi_deg, theta_deg, p/q/r_dps,
 *               vertical_plane
 * Scenario files speak of updraft U >= 0 (positive up); the model works in NED. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "inifile.h"
#include "internal_io.h"
#include "microlift/core/aircraft.h"
#include "microlift/core/atmosphere.h"
#include "microlift/core/model.h"
#include "microlift/core/status.h"
#include "microlift/core/text.h"
#include "microlift/core/uvlm.h"
#include "microlift/core/wind.h"
#include "microlift/io/aircraft_file.h"
#include "microlift/io/files.h"
#include "microlift/io/lesson.h"
#include "microlift/io/scenario.h"

static const char *const k_builtin[] = {"gust-practice", "calm-glide", "paper-case1", "paper-case2",
                                        "paper-case3", "lateral-gradient", "sharp-gust", "thermal",
                                        /* the lessons (their [lesson] sections: lesson.c) */
                                        "lesson-1-turns", "lesson-2-crossing", "lesson-3-square",
                                        "lesson-4-slip", "lesson-5-sharp-edge",
                                        "lesson-6-ghost-case2", "lesson-7-ghost-case3", NULL};

const char *const *ml_builtin_scenario_names(void) { return k_builtin; }

const char *ml_builtin_file(const char *path) { return mli_embedded(path); }

#define TRY(x)                                                                                     \
  do {                                                                                             \
    if ((x) < 0) return ML_EINPUT;                                                                 \
  } while (0)

/* Three keys giving north (or x), east (or y) and up (or h), read into NED (down = -up);
 * limits: |north|, |east| <= lim_ne, |up| <= lim_up. ned is written only when all three read. */
static ml_status read_ned(mli_ini *ini, const char *sec, const char *const key[3], double lim_ne,
                          double lim_up, const char *unit, double ned[3]) {
  double v[3] = {0, 0, 0};
  for (int i = 0; i < 3; i++) {
    double lim = i < 2 ? lim_ne : lim_up;
    TRY(mli_ini_num(ini, sec, key[i], -lim, lim, unit, &v[i]));
  }
  ned[0] = v[0];
  ned[1] = v[1];
  ned[2] = -v[2];
  return ML_OK;
}

/* [wind NAME] type = gradient: dU/dx and dU/dy, or any NED gradient, zero at a point. */
static ml_status parse_gradient(mli_ini *ini, const char *sec, ml_wind_field *f) {
  double dUdx = 0, dUdy = 0;
  TRY(mli_ini_num(ini, sec, "dUdx_1ps", -10, 10, "1/s", &dUdx));
  TRY(mli_ini_num(ini, sec, "dUdy_1ps", -10, 10, "1/s", &dUdy));
  f->grad[2][0] = -dUdx;
  f->grad[2][1] = -dUdy;
  mli_ini_entry *e = mli_ini_find(ini, sec, "grad_ned_1ps");
  if (e) {
    /* nine numbers, row-major, separated by commas or blanks */
    double g[9];
    char buf[sizeof e->value], *save = NULL;
    snprintf(buf, sizeof buf, "%s", e->value);
    int n = 0;
    for (char *tok = strtok_r(buf, " \t,", &save); tok; tok = strtok_r(NULL, " \t,", &save)) {
      if (n == 9) return mli_ini_error(ini, e, "expected exactly 9 numbers");
      if (ml_parse_number(tok, &g[n++]))
        return mli_ini_error(ini, e, "expected 9 numbers (row-major d w_i / d x_j, NED, 1/s)");
    }
    if (n != 9)
      return mli_ini_error(ini, e, "expected 9 numbers (row-major d w_i / d x_j, NED, 1/s)");
    for (int i = 0; i < 9; i++) f->grad[i / 3][i % 3] += g[i];
  }
  TRY(mli_ini_num(ini, sec, "extent_m", 0, 1e6, "m", &f->extent_m));
  if (f->extent_m > 0 && f->grad[2][0] == 0 && f->grad[2][1] == 0)
    return mli_ini_error(
        ini, mli_ini_find(ini, sec, "extent_m"),
        "needs a horizontal updraft gradient (dUdx_1ps or dUdy_1ps) to lie across");
  static const char *const point_keys[3] = {"x_m", "y_m", "h_m"};
  return read_ned(ini, sec, point_keys, 1e6, 1e5, "m", f->point);
}

static ml_status parse_wind(mli_ini *ini, const char *sec, ml_wind_field *f) {
  memset(f, 0, sizeof *f);
  snprintf(f->name, sizeof f->name, "%s", sec + 5);
  static const char *const types[] = {"calm",  "uniform", "gradient", "sin2",
                                      "sharp", "thermal", "random",   NULL};
  int type = -1;
  int has = mli_ini_choice(ini, sec, "type", types, &type);
  TRY(has);
  if (!has) {
    return ml_fail(ini->err, ML_EINPUT,
                   "%s: [%s] type: missing (expected one of calm, "
                   "uniform, gradient, sin2, sharp, thermal, random)",
                   ini->source, sec);
  }
  f->kind = (ml_wind_kind)type;
  static const char *const axes[] = {"x", "y", NULL};
  switch (f->kind) {
  case ML_WIND_CALM:
    break;
  case ML_WIND_UNIFORM: {
    static const char *const wind_keys[3] = {"north_mps", "east_mps", "updraft_mps"};
    return read_ned(ini, sec, wind_keys, 200, 50, "m/s", f->wind_ned);
  }
  case ML_WIND_GRADIENT:
    return parse_gradient(ini, sec, f);
  case ML_WIND_SIN2:
  case ML_WIND_SHARP: {
    int axis = 0;
    int ha = mli_ini_choice(ini, sec, "axis", axes, &axis);
    TRY(ha);
    if (!ha)
      return ml_fail(ini->err, ML_EINPUT, "%s: [%s] axis: missing (expected x or y)", ini->source,
                     sec);
    f->axis = axis;
    f->amplitude_mps = 5.0;
    TRY(mli_ini_num(ini, sec, "amplitude_mps", -50, 50, "m/s", &f->amplitude_mps));
    TRY(mli_ini_num(ini, sec, "start_m", -1e6, 1e6, "m", &f->start_m));
    if (f->kind == ML_WIND_SIN2) {
      f->width_m = 60.0;
      TRY(mli_ini_num(ini, sec, "width_m", 0.1, 1e6, "m", &f->width_m));
    }
    break;
  }
  case ML_WIND_THERMAL:
    f->radius_m = 50.0;
    f->core_mps = 3.0;
    TRY(mli_ini_num(ini, sec, "x_m", -1e6, 1e6, "m", &f->center_m[0]));
    TRY(mli_ini_num(ini, sec, "y_m", -1e6, 1e6, "m", &f->center_m[1]));
    TRY(mli_ini_num(ini, sec, "radius_m", 1, 1e5, "m", &f->radius_m));
    TRY(mli_ini_num(ini, sec, "core_mps", -50, 50, "m/s", &f->core_mps));
    break;
  case ML_WIND_RANDOM: {
    double seed = 1, modes = 12;
    f->radius_m = 60.0;
    f->core_mps = 1.0;
    TRY(mli_ini_num(ini, sec, "seed", 0, 4294967295.0, "(integer)", &seed));
    TRY(mli_ini_num(ini, sec, "modes", 1, ML_MAX_MODES, "(integer)", &modes));
    TRY(mli_ini_num(ini, sec, "wavelength_m", 1, 1e5, "m (shortest)", &f->radius_m));
    TRY(mli_ini_num(ini, sec, "rms_mps", 0, 20, "m/s", &f->core_mps));
    if (seed != floor(seed) || modes != floor(modes))
      return ml_fail(ini->err, ML_EINPUT, "%s: [%s] seed and modes must be whole numbers",
                     ini->source, sec);
    f->seed = (uint64_t)seed;
    f->n_modes = (int)modes;
    return ml_wind_random_build(f, ini->err);
  }
  }
  return ML_OK;
}

/* The stages of building a model from a parsed file, in order. Each reads its keys (marking
 * them used), fills its part of m and returns ML_OK, or ML_EINPUT with the message in the
 * ini's error (TRY returns it from the stage). */

/* Every section is one the format knows; [scenario] and [initial] are there. */
static ml_status check_sections(mli_ini *ini, const char *source, ml_error *err) {
  static const char *const known[] = {"scenario", "aircraft", "initial", "goal", "lesson", NULL};
  for (int i = 0; i < ini->n; i++) {
    const char *s = ini->e[i].section;
    int ok = strncmp(s, "wind ", 5) == 0 && s[5] != '\0';
    for (int k = 0; known[k] && !ok; k++) ok = strcmp(s, known[k]) == 0;
    if (!ok)
      return mli_ini_error(ini, &ini->e[i],
                           "unknown section [%s] (expected [scenario], [aircraft], [initial], "
                           "[wind NAME], [goal] or [lesson])",
                           s);
  }
  if (!mli_ini_has_section(ini, "scenario"))
    return ml_fail(err, ML_EINPUT, "%s: missing section [scenario]", source);
  if (!mli_ini_has_section(ini, "initial"))
    return ml_fail(err, ML_EINPUT, "%s: missing section [initial]", source);

  return ML_OK;
}

/* [aircraft] model: the built-in aircraft or a file beside the scenario; then the model's
 * defaults, which depend on its spline (chi). */
static ml_status load_aircraft(ml_model *m, mli_ini *ini, const char *source, ml_error *err) {
  mli_ini_entry *me = mli_ini_find(ini, "aircraft", "model");
  ml_status st;
  if (me) {
    ml_error aerr;
    st = mli_aircraft_load_beside(&m->ac, me->value, source, &aerr);
    if (st != ML_OK) {
      /* the aircraft file's message, placed at this line; memory running out stays a
       * run-time failure, not the scenario's fault */
      ml_status wrapped = mli_ini_error(ini, me, "%s", aerr.msg);
      if (st != ML_ERUNTIME) return wrapped;
      if (err) err->code = ML_ERUNTIME;
      return ML_ERUNTIME;
    }
  } else {
    st = ml_aircraft_default(&m->ac, err);
    if (st != ML_OK) return st;
  }
  ml_model_defaults(m);
  snprintf(m->source, sizeof m->source, "%s", source);
  return ML_OK;
}

/* [scenario] name, description, duration, step; the atmosphere (1: constant) in *atmo. */
static ml_status read_scenario(ml_model *m, mli_ini *ini, int *atmo) {
  TRY(mli_ini_str(ini, "scenario", "name", m->name, sizeof m->name));
  TRY(mli_ini_str(ini, "scenario", "description", m->description, sizeof m->description));
  TRY(mli_ini_num(ini, "scenario", "duration_s", 0.01, 86400, "s", &m->duration_s));
  TRY(mli_ini_num(ini, "scenario", "step_s", ML_STEP_MIN_S, ML_STEP_MAX_S, "s", &m->step_s));
  static const char *const atmospheres[] = {"isa", "constant", NULL};
  TRY(mli_ini_choice(ini, "scenario", "atmosphere", atmospheres, atmo));

  return ML_OK;
}

/* [aircraft] the apparent mass: one of M33_kg, M33_over_m, apparent_mass (an override by
 * --set replaces the file's choice: the file's entries are moved to a section that is not
 * read); the estimate needs the start's density, so [initial] h_m is read here (into *h0). */
static ml_status read_apparent_mass(ml_model *m, mli_ini *ini, const char *source, int atmo,
                                    double *h0_out, ml_error *err) {
  ml_aircraft *ac = &m->ac;
  /* one apparent-mass option at a time; an override (--set) replaces the file's choice */
  static const char *const am_keys[] = {"M33_kg", "M33_over_m", "apparent_mass"};
  int last_set = -1;
  for (int i = 0; i < ini->n; i++)
    for (int k = 0; k < 3; k++)
      if (ini->e[i].line == 0 && strcmp(ini->e[i].section, "aircraft") == 0 &&
          strcmp(ini->e[i].key, am_keys[k]) == 0)
        last_set = i;
  if (last_set >= 0)
    for (int i = 0; i < ini->n; i++)
      for (int k = 0; k < 3; k++)
        if (i != last_set && strcmp(ini->e[i].section, "aircraft") == 0 &&
            strcmp(ini->e[i].key, am_keys[k]) == 0)
          snprintf(ini->e[i].section, sizeof ini->e[i].section, "aircraft-overridden");
  double M33 = 0, ratio = 0;
  /* M is positive semi-definite (ml_apparent_mass_check): no negative M33 */
  int h1 = mli_ini_num(ini, "aircraft", "M33_kg", 0, 1e6, "kg", &M33);
  int h2 = mli_ini_num(ini, "aircraft", "M33_over_m", 0, 100, "(ratio)", &ratio);
  static const char *const am_choices[] = {"estimate", "none", "aircraft", NULL};
  int am = -1;
  int h3 = mli_ini_choice(ini, "aircraft", "apparent_mass", am_choices, &am);
  TRY(h1);
  TRY(h2);
  TRY(h3);
  if (h1 + h2 + h3 > 1)
    return ml_fail(err, ML_EINPUT,
                   "%s: [aircraft]: give at most one of M33_kg, M33_over_m, apparent_mass", source);
  /* the initial altitude is needed for the estimate: read [initial] h_m early */
  double h0 = 1000.0;
  TRY(mli_ini_num(ini, "initial", "h_m", 0.0, 11000, "m", &h0));
  if (atmo == 1) m->rho_fixed = ml_isa_density(h0); /* the density of the start, held */
  if (h1) ac->apparent_mass[2][2] = M33;
  if (h2) ac->apparent_mass[2][2] = ratio * ac->mass_kg;
  if (h3 && am == 0) ac->apparent_mass[2][2] = ml_apparent_mass_estimate(ac, ml_isa_density(h0));
  if (h3 && am == 1) memset(ac->apparent_mass, 0, sizeof ac->apparent_mass);
  *h0_out = h0;
  return ML_OK;
}

/* [aircraft] damping: on (the aircraft file's source), off, geometry or constants (true,
 * false and their synonyms as for any switch). */
static ml_status read_damping_choice(mli_ini *ini, ml_aircraft *ac) {
  static const char *const names[] = {"off", "on",  "geometry", "constants", "false", "true",
                                      "no",  "yes", "0",        "1",         NULL};
  int k = -1;
  TRY(mli_ini_choice(ini, "aircraft", "damping", names, &k));
  if (k < 0) return ML_OK;
  ac->damping = k != 0 && k != 4 && k != 6 && k != 8;
  if (k == 2 || k == 3) {
    if (k == 2 && !ac->rotary.built)
      return mli_ini_error(ini, mli_ini_find(ini, "aircraft", "damping"),
                           "geometry needs the aircraft's [tail] (aircraft file)");
    ac->damping_source = k == 2 ? ML_DAMPING_GEOMETRY : ML_DAMPING_CONSTANTS;
  }
  return ML_OK;
}

/* [aircraft] chi (a number, or uvlm from the planform), the apparent-mass model (or the older
 * munk_moment), damping and the test switch aero_forces. */
static ml_status read_aircraft_options(ml_model *m, mli_ini *ini) {
  ml_aircraft *ac = &m->ac;
  mli_ini_entry *chi_e = mli_ini_find(ini, "aircraft", "chi");
  if (chi_e && strcmp(chi_e->value, "uvlm") == 0) { /* from the planform (uvlm.h) */
    ml_error uerr;
    if (ml_uvlm_aircraft_chi(ac, &m->chi, &m->chi_uvlm_CL_alpha, &uerr) != ML_OK)
      return mli_ini_error(ini, chi_e, "%s", uerr.msg);
  } else if (chi_e) {
    TRY(mli_ini_num(ini, "aircraft", "chi", 0, 100, "(lag factor, or uvlm)", &m->chi));
    m->chi_uvlm_CL_alpha = 0.0;
  }
  /* the apparent-mass model: the aircraft's unless the scenario names one; the older key
   * munk_moment = on means kirchhoff (the paper's equations plus the Munk moment), off the
   * paper's equations without it */
  int amm = ac->apparent_mass_model, munk = 0;
  int ha =
      mli_ini_choice(ini, "aircraft", "apparent_mass_model", ml_apparent_mass_model_names, &amm);
  int hm = mli_ini_bool(ini, "aircraft", "munk_moment", &munk);
  TRY(ha);
  TRY(hm);
  if (ha && hm) {
    /* an override (--set, line 0) of one replaces the file's other */
    const mli_ini_entry *ea = mli_ini_find(ini, "aircraft", "apparent_mass_model");
    const mli_ini_entry *em = mli_ini_find(ini, "aircraft", "munk_moment");
    if ((ea->line == 0) == (em->line == 0))
      return mli_ini_error(ini, em, "give apparent_mass_model or munk_moment, not both");
    if (ea->line == 0) hm = 0;
  }
  if (hm) amm = munk ? ML_AMM_KIRCHHOFF : ML_AMM_PAPER;
  ac->apparent_mass_model = (ml_apparent_mass_model)amm;
  if (read_damping_choice(ini, ac) != ML_OK) return ML_EINPUT;
  TRY(mli_ini_bool(ini, "aircraft", "aero_forces", &m->aero_forces));

  return ML_OK;
}

/* [initial]: position, speed, heading, and either the trimmed glide or a free state. */
static ml_status read_initial(ml_model *m, mli_ini *ini, double h0) {
  ml_initial *in = &m->init;
  in->h_m = h0;
  TRY(mli_ini_num(ini, "initial", "x_m", -1e6, 1e6, "m", &in->x_m));
  TRY(mli_ini_num(ini, "initial", "y_m", -1e6, 1e6, "m", &in->y_m));
  int got_v = mli_ini_num(ini, "initial", "V_mps", 0.5, 150, "m/s", &in->V_mps);
  TRY(got_v);
  int got_vs = mli_ini_num(ini, "initial", "V_over_VS", 1.0, 10.0, "", &in->V_over_VS);
  TRY(got_vs);
  if (got_v && got_vs)
    return mli_ini_error(ini, mli_ini_find(ini, "initial", "V_over_VS"),
                         "give the speed once: V_mps or V_over_VS");
  TRY(mli_ini_num(ini, "initial", "psi_deg", -3600, 3600, "deg", &in->psi_deg));
  static const char *const trims[] = {"none", "glide", NULL};
  int tr = 1;
  TRY(mli_ini_choice(ini, "initial", "trim", trims, &tr));
  in->trim_glide = tr;
  struct {
    const char *key;
    double lo, hi;
    const char *unit;
    double *dst;
  } free_keys[] = {
      {"alpha_deg", -90, 90, "deg", &in->alpha_deg}, {"beta_deg", -90, 90, "deg", &in->beta_deg},
      {"theta_deg", -90, 90, "deg", &in->theta_deg}, {"phi_deg", -180, 180, "deg", &in->phi_deg},
      {"p_dps", -720, 720, "deg/s", &in->p_dps},     {"q_dps", -720, 720, "deg/s", &in->q_dps},
      {"r_dps", -720, 720, "deg/s", &in->r_dps},     {"de_deg", -90, 90, "deg", &in->ctl.de},
      {"da_deg", -90, 90, "deg", &in->ctl.da},       {"dr_deg", -90, 90, "deg", &in->ctl.dr},
  };
  for (size_t i = 0; i < sizeof free_keys / sizeof free_keys[0]; i++) {
    int got = mli_ini_num(ini, "initial", free_keys[i].key, free_keys[i].lo, free_keys[i].hi,
                          free_keys[i].unit, free_keys[i].dst);
    TRY(got);
    if (got && in->trim_glide)
      return mli_ini_error(ini, mli_ini_find(ini, "initial", free_keys[i].key),
                           "only with trim = none (the glide trim sets it)");
  }

  return ML_OK;
}

/* Every [wind NAME] section, in the file's order. */
static ml_status read_winds(ml_model *m, mli_ini *ini) {
  for (int i = 0; i < ini->n; i++) {
    const char *s = ini->e[i].section;
    if (strncmp(s, "wind ", 5) != 0) continue;
    int seen = 0;
    for (int k = 0; k < m->n_wind; k++) seen |= strcmp(m->wind[k].name, s + 5) == 0;
    if (seen) continue;
    if (m->n_wind == ML_MAX_WINDS)
      return mli_ini_error(ini, &ini->e[i], "more than %d wind fields", ML_MAX_WINDS);
    ml_status st = parse_wind(ini, s, &m->wind[m->n_wind]);
    if (st != ML_OK) return st;
    m->n_wind++;
  }

  return ML_OK;
}

/* [goal]: the objective and the final conditions imposed. */
static ml_status read_goal(ml_model *m, mli_ini *ini) {
  if (!mli_ini_has_section(ini, "goal")) return ML_OK;
  ml_goal *g = &m->goal;
  g->present = 1;
  snprintf(g->objective, sizeof g->objective, "max_altitude");
  static const char *const objectives[] = {"max_altitude", NULL};
  int ob = 0;
  TRY(mli_ini_choice(ini, "goal", "objective", objectives, &ob));
  static const char *const gk[ML_GOAL_N] = {"V_mps",     "beta_deg", "phi_deg", "psi_deg",
                                            "theta_deg", "p_dps",    "q_dps",   "r_dps"};
  for (int k = 0; k < ML_GOAL_N; k++) {
    int got =
        mli_ini_num(ini, "goal", gk[k], -3600, 3600, k == 0 ? "m/s" : "deg or deg/s", &g->value[k]);
    TRY(got);
    g->has[k] = got;
  }
  TRY(mli_ini_bool(ini, "goal", "vertical_plane", &g->vertical_plane));
  return ML_OK;
}

static ml_status build(ml_model *m, mli_ini *ini, const char *source, ml_error *err) {
  ml_status st;
  int atmo = 0;
  double h0 = 1000.0;
  if ((st = check_sections(ini, source, err)) || (st = load_aircraft(m, ini, source, err)) ||
      (st = read_scenario(m, ini, &atmo)) ||
      (st = read_apparent_mass(m, ini, source, atmo, &h0, err)) ||
      (st = read_aircraft_options(m, ini)) || (st = read_initial(m, ini, h0)) ||
      (st = read_winds(m, ini)) || (st = read_goal(m, ini)))
    return st;
  for (int i = 0; i < ini->n; i++) /* [lesson] is the lesson's (lesson.c), not the model's */
    if (strcmp(ini->e[i].section, "aircraft-overridden") == 0 ||
        strcmp(ini->e[i].section, "lesson") == 0)
      ini->e[i].used = 1;
  st = mli_ini_check_unused(ini);
  if (st != ML_OK) return st;
  return ml_model_finish(m, err);
}

/* Parse text once into the model and (l not NULL) the lesson: the --set overrides apply to
 * both, and both readers take their keys from the same entries. */
ml_status mli_scenario_parse(ml_model *m, ml_lesson *l, const char *text, const char *source,
                             const char *const *sets, int n_sets, ml_error *err) {
  memset(m, 0, sizeof *m);
  if (l) memset(l, 0, sizeof *l);
  mli_ini ini = {0};
  ml_status st = mli_ini_parse(&ini, text, source, err);
  if (st == ML_OK) st = mli_ini_add_sets(&ini, sets, n_sets, err);
  if (st == ML_OK) {
    ini.err = err;
    st = build(m, &ini, source, err);
  }
  if (st == ML_OK && mli_ini_has_section(&ini, "lesson")) {
    /* read whether or not the caller wants it, so that every command names a bad --set
     * lesson.KEY; a [lesson] that only --set made is no lesson */
    ml_lesson scratch;
    ml_lesson *lp = l ? l : &scratch;
    memset(lp, 0, sizeof *lp);
    lp->present = 1;
    int from_file = 0;
    for (int i = 0; i < ini.n; i++)
      from_file |= ini.e[i].line > 0 && !strcmp(ini.e[i].section, "lesson");
    for (int i = 0; i < ini.n && !from_file; i++)
      if (!strcmp(ini.e[i].section, "lesson"))
        st = ml_fail(err, ML_EINPUT, "%s: %s has no [lesson] to change", ini.e[i].source, source);
    if (st == ML_OK) st = mli_lesson_read(lp, &ini);
  }
  mli_ini_free(&ini);
  return st;
}

ml_status ml_model_parse(ml_model *m, const char *text, const char *source, const char *const *sets,
                         int n_sets, ml_error *err) {
  return mli_scenario_parse(m, NULL, text, source, sets, n_sets, err);
}

ml_status mli_scenario_load(ml_model *m, ml_lesson *l, const char *name_or_path,
                            const char *const *sets, int n_sets, ml_error *err) {
  ml_file_text f;
  ml_status st = ml_file_read(&f, ML_FILE_SCENARIO, name_or_path, NULL, err);
  if (st == ML_OK) st = mli_scenario_parse(m, l, f.text, f.source, sets, n_sets, err);
  ml_file_text_free(&f);
  return st;
}

ml_status ml_model_load(ml_model *m, const char *name_or_path, const char *const *sets, int n_sets,
                        ml_error *err) {
  return mli_scenario_load(m, NULL, name_or_path, sets, n_sets, err);
}
