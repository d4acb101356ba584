/* aircraft.c: aircraft definition files (assets/aircraft/ash26e.ini is the built-in one). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "inifile.h"
#include "internal_io.h"
#include "microlift/core/aero.h"
#include "microlift/core/aircraft.h"
#include "microlift/core/model.h"
#include "microlift/core/status.h"
#include "microlift/core/uvlm.h"
#include "microlift/io/aircraft_file.h"
#include "microlift/io/files.h"

#define ML_BUILTIN_AIRCRAFT "ash26e"

double ml_apparent_mass_estimate(const ml_aircraft *ac, double rho) {
  /* paper Eq. 2 (after Jones): M_A = rho (pi/4) S c */
  return rho * (M_PI / 4.0) * ac->area_m2 * (ac->area_m2 / ac->span_m);
}

/* A symmetric 3x3 matrix of [aircraft], from the keys of its upper triangle (key[i][j],
 * j >= i); diagonal elements in [lo_diag, hi], the others in [-hi, hi]. Returns < 0 on an
 * error (reported by the ini reader). */
static int read_symmetric(mli_ini *ini, const char *const key[3][3], double lo_diag, double hi,
                          const char *unit, double out[3][3]) {
  for (int i = 0; i < 3; i++)
    for (int j = i; j < 3; j++) {
      double v = 0;
      double lo = i == j ? lo_diag : -hi;
      if (mli_ini_num(ini, "aircraft", key[i][j], lo, hi, unit, &v) < 0) return -1;
      out[i][j] = out[j][i] = v;
    }
  return 0;
}

/* Read the aero table an aircraft file names: beside that file, or built in beside a
 * built-in one. */
static ml_status load_table(ml_aircraft *ac, const ml_file_text *ac_file, const char *rel,
                            double a_max, double b_max, ml_error *err) {
  ml_file_text f;
  ml_status st = ml_file_read(&f, ML_FILE_AERO_TABLE, rel, ac_file, err);
  if (st == ML_OK) {
    snprintf(ac->aero_source, sizeof ac->aero_source, "%s", f.path);
    st = ml_aero_table_build_grid(&ac->aero, f.text, f.path, a_max, b_max, err);
  }
  ml_file_text_free(&f);
  return st;
}

/* [aircraft]'s required keys, size, mass, inertia and apparent mass. Returns 0, or -1 with
 * the error reported. */
static int read_mass_properties(mli_ini *ini, ml_aircraft *ac, const char *source, ml_error *err) {
  static const char *const req[] = {"span_m",   "area_m2",  "length_m",  "Ixx_kgm2",
                                    "Iyy_kgm2", "Izz_kgm2", "aero_table"};
  for (size_t i = 0; i < sizeof req / sizeof req[0]; i++)
    if (!mli_ini_find(ini, "aircraft", req[i])) {
      ml_fail(err, ML_EINPUT, "%s: [aircraft] %s: missing (required)", source, req[i]);
      return -1;
    }
  /* mark nothing used yet: mli_ini_find above marked them, the getters below read them */
  if (mli_ini_str(ini, "aircraft", "name", ac->name, sizeof ac->name) < 0) return -1;
  if (mli_ini_num(ini, "aircraft", "span_m", 0.1, 1000, "m", &ac->span_m) < 0) return -1;
  if (mli_ini_num(ini, "aircraft", "area_m2", 0.01, 10000, "m^2", &ac->area_m2) < 0) return -1;
  if (mli_ini_num(ini, "aircraft", "length_m", 0.1, 1000, "m", &ac->length_m) < 0) return -1;
  double W = 0, mass = 0;
  int hw = mli_ini_num(ini, "aircraft", "weight_N", 1e-3, 1e8, "N", &W);
  int hm = mli_ini_num(ini, "aircraft", "mass_kg", 1e-4, 1e7, "kg", &mass);
  if (hw < 0 || hm < 0) return -1;
  if (hw == hm) {
    ml_fail(err, ML_EINPUT, "%s: [aircraft]: give exactly one of weight_N and mass_kg", source);
    return -1;
  }
  ac->mass_kg = hw ? W / ML_G0 : mass;
  static const char *const inertia_keys[3][3] = {{"Ixx_kgm2", "Ixy_kgm2", "Ixz_kgm2"},
                                                 {"Ixy_kgm2", "Iyy_kgm2", "Iyz_kgm2"},
                                                 {"Ixz_kgm2", "Iyz_kgm2", "Izz_kgm2"}};
  if (read_symmetric(ini, inertia_keys, 1e-6, 1e9, "kg m^2", ac->inertia) < 0) return -1;
  static const char *const am_keys[3][3] = {{"M11_kg", "M12_kg", "M13_kg"},
                                            {"M12_kg", "M22_kg", "M23_kg"},
                                            {"M13_kg", "M23_kg", "M33_kg"}};
  /* an apparent mass is the kinetic energy of the air the wing carries along: M is positive
   * semi-definite (docs/model.md section 3), so no diagonal term is negative */
  if (read_symmetric(ini, am_keys, 0, 1e7, "kg", ac->apparent_mass) < 0) return -1;
  double ratio;
  int hr = mli_ini_num(ini, "aircraft", "M33_over_m", 0, 100, "(ratio)", &ratio);
  if (hr < 0) return -1;
  if (hr) ac->apparent_mass[2][2] = ratio * ac->mass_kg;
  char why[128];
  if (ml_apparent_mass_check(ac->apparent_mass, why, sizeof why)) {
    ml_fail(err, ML_EINPUT,
            "%s: [aircraft] %s: the apparent-mass tensor is not positive semi-definite (the air "
            "would give energy for nothing)",
            source, why);
    return -1;
  }
  return 0;
}

/* The optional settings: [damping], [limits], the apparent-mass model, [envelope]. Returns 0,
 * or -1 with the error reported. */
static int read_handling(mli_ini *ini, ml_aircraft *ac) {
  ac->damping = 1;
  ac->Clp = -0.80;
  ac->Clr = 0.40;
  ac->Cmq = -25.0;
  ac->Cnp = -0.20;
  ac->Cnr = -0.06;
  if (mli_ini_bool(ini, "damping", "enabled", &ac->damping) < 0) return -1;
  const char *dk[] = {"Clp", "Clr", "Cmq", "Cnp", "Cnr"};
  double *dv[] = {&ac->Clp, &ac->Clr, &ac->Cmq, &ac->Cnp, &ac->Cnr};
  for (int i = 0; i < 5; i++)
    if (mli_ini_num(ini, "damping", dk[i], -1000, 1000, "(per unit rate)", dv[i]) < 0) return -1;
  ac->de_max_deg = 25;
  ac->da_max_deg = 20;
  ac->dr_max_deg = 25;
  if (mli_ini_num(ini, "limits", "de_max_deg", 0, 90, "deg", &ac->de_max_deg) < 0 ||
      mli_ini_num(ini, "limits", "da_max_deg", 0, 90, "deg", &ac->da_max_deg) < 0 ||
      mli_ini_num(ini, "limits", "dr_max_deg", 0, 90, "deg", &ac->dr_max_deg) < 0)
    return -1;
  /* how the apparent mass enters the equations (docs/model.md section 3.8) */
  int amm = ML_AMM_TRANSLATIONAL;
  if (mli_ini_choice(ini, "aircraft", "apparent_mass_model", ml_apparent_mass_model_names, &amm) <
      0)
    return -1;
  ac->apparent_mass_model = (ml_apparent_mass_model)amm;
  /* aerodynamics outside Table 1 (docs/model.md section 4.5) */
  ac->envelope = (ml_envelope){
      .CD0 = 0.013, .CN90 = 1.2, .CY90 = 0.25, .Cm90 = 1.2, .Cn90 = 0.06, .blend_deg = 20.0};
  const char *ek[] = {"CD0", "CN90", "CY90", "Cm90", "Cn90"};
  double *ev[] = {&ac->envelope.CD0, &ac->envelope.CN90, &ac->envelope.CY90, &ac->envelope.Cm90,
                  &ac->envelope.Cn90};
  for (int i = 0; i < 5; i++)
    if (mli_ini_num(ini, "envelope", ek[i], 0, 10, "(coefficient)", ev[i]) < 0) return -1;
  if (mli_ini_num(ini, "envelope", "blend_deg", 0.1, 90, "deg", &ac->envelope.blend_deg) < 0)
    return -1;
  return 0;
}

/* [controls]: Eq. 30's coefficients (defaults: the paper's). Returns 0, or -1 with the
 * error reported. */
static int read_control_derivs(mli_ini *ini, ml_aircraft *ac) {
  ac->control = (ml_control_derivs){.Cx_de2 = -0.8829e-5,
                                    .Cx_dr2 = -0.1705e-4,
                                    .Cx_da2 = -0.3448e-4,
                                    .Cy_dr = 0.2976e-2,
                                    .Cz_de = -0.4025e-2,
                                    .Cz_dr2 = -0.3004e-5,
                                    .Cz_da2 = 0.6076e-4,
                                    .Cl_da = -0.5227e-2,
                                    .Cl_dr = 0.1485e-3,
                                    .Cm_de = -0.3422e-1,
                                    .Cm_da2 = 0.4824e-4,
                                    .Cm_dr2 = -0.1731e-5,
                                    .Cn_da = -0.1611e-3,
                                    .Cn_dr = -0.7259e-3};
  ml_control_derivs *k = &ac->control;
  static const char *const keys[] = {"Cx_de2", "Cx_dr2", "Cx_da2", "Cy_dr", "Cz_de",
                                     "Cz_dr2", "Cz_da2", "Cl_da",  "Cl_dr", "Cm_de",
                                     "Cm_da2", "Cm_dr2", "Cn_da",  "Cn_dr"};
  double *dst[] = {&k->Cx_de2, &k->Cx_dr2, &k->Cx_da2, &k->Cy_dr, &k->Cz_de,
                   &k->Cz_dr2, &k->Cz_da2, &k->Cl_da,  &k->Cl_dr, &k->Cm_de,
                   &k->Cm_da2, &k->Cm_dr2, &k->Cn_da,  &k->Cn_dr};
  for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
    if (mli_ini_num(ini, "controls", keys[i], -10, 10, "(per deg or deg^2)", dst[i]) < 0) return -1;
  return 0;
}

/* [tail]: the tailplane and the fin (every key required when the section is given, the
 * tapers default to 1). Returns 0, or -1 with the error reported. */
static int read_tail(mli_ini *ini, ml_aircraft *ac, const char *source, ml_error *err) {
  ac->has_tail = mli_ini_has_section(ini, "tail");
  if (!ac->has_tail) return 0;
  ml_tail *t = &ac->tail;
  t->ht_taper = t->fin_taper = 1.0;
  static const char *const keys[] = {"ht_area_m2", "ht_aspect",   "ht_taper",
                                     "ht_arm_m",   "fin_area_m2", "fin_height_m",
                                     "fin_taper",  "fin_arm_m",   "fin_z_m"};
  double *dst[] = {&t->ht_area_m2,   &t->ht_aspect, &t->ht_taper,  &t->ht_arm_m, &t->fin_area_m2,
                   &t->fin_height_m, &t->fin_taper, &t->fin_arm_m, &t->fin_z_m};
  static const double lo[] = {1e-4, 0.2, 0.05, 1e-3, 1e-4, 1e-3, 0.05, 1e-3, -100};
  static const double hi[] = {1e4, 50, 1, 1000, 1e4, 100, 1, 1000, 100};
  static const char *const unit[] = {"m^2", "(ratio)", "(ratio)", "m", "m^2",
                                     "m",   "(ratio)", "m",       "m"};
  for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
    int h = mli_ini_num(ini, "tail", keys[i], lo[i], hi[i], unit[i], dst[i]);
    if (h < 0) return -1;
    if (!h && strstr(keys[i], "taper") == NULL) {
      ml_fail(err, ML_EINPUT, "%s: [tail] %s: missing (required with [tail])", source, keys[i]);
      return -1;
    }
  }
  return 0;
}

/* [damping] source: constants or geometry (the default when [tail] is given). Returns 0, or -1
 * with the error reported. */
static int read_damping_source(mli_ini *ini, ml_aircraft *ac) {
  static const char *const names[] = {"constants", "geometry", NULL};
  int src = ac->has_tail ? ML_DAMPING_GEOMETRY : ML_DAMPING_CONSTANTS;
  int h = mli_ini_choice(ini, "damping", "source", names, &src);
  if (h < 0) return -1;
  ac->damping_source = (ml_damping_source)src;
  if (src == ML_DAMPING_GEOMETRY && !ac->has_tail) {
    mli_ini_error(ini, mli_ini_find(ini, "damping", "source"),
                  "geometry needs the tail: give [tail] (see assets/aircraft/ash26e.ini)");
    return -1;
  }
  return 0;
}

/* The derivatives of the geometry (when the tail is given), once the table is loaded. */
static ml_status build_rotary(ml_aircraft *ac, const char *source, ml_error *err) {
  if (!ac->has_tail) return ML_OK;
  ml_error rerr;
  ml_status st = ml_rotary_build(ac, &rerr);
  if (st != ML_OK) return ml_fail(err, st, "%s: %s", source, rerr.msg);
  return ML_OK;
}

/* A trapezoidal planform (optional: both chords, consistent with span and area) and chi.
 * Returns 0, or -1 with the error reported. */
static int read_planform_chi(mli_ini *ini, ml_aircraft *ac, const char *source, ml_error *err) {
  int hcr = mli_ini_num(ini, "aircraft", "root_chord_m", 1e-3, 1000, "m", &ac->root_chord_m);
  int hct = mli_ini_num(ini, "aircraft", "tip_chord_m", 1e-3, 1000, "m", &ac->tip_chord_m);
  if (hcr < 0 || hct < 0) return -1;
  if (hcr != hct) {
    ml_fail(err, ML_EINPUT,
            "%s: [aircraft]: give both root_chord_m and tip_chord_m (a "
            "trapezoidal wing) or neither",
            source);
    return -1;
  }
  if (hcr) {
    double S = 0.5 * ac->span_m * (ac->root_chord_m + ac->tip_chord_m);
    if (fabs(S - ac->area_m2) > 1e-3 * ac->area_m2) {
      ml_fail(err, ML_EINPUT,
              "%s: [aircraft] root_chord_m, tip_chord_m: span (c_r + c_t) / 2 "
              "= %g m^2, but area_m2 = %g",
              source, S, ac->area_m2);
      return -1;
    }
  }
  /* chi: a number, or uvlm (from the planform, by the vortex-lattice solver); else the
   * model takes (2/pi) C_L_alpha of the aero table */
  mli_ini_entry *ce = mli_ini_find(ini, "aircraft", "chi");
  if (ce && strcmp(ce->value, "uvlm") == 0) {
    ml_error uerr;
    if (ml_uvlm_aircraft_chi(ac, &ac->chi, &ac->chi_uvlm_CL_alpha, &uerr) != ML_OK) {
      mli_ini_error(ini, ce, "%s", uerr.msg);
      return -1;
    }
  } else if (mli_ini_num(ini, "aircraft", "chi", 1e-6, 100, "(lag factor, or uvlm)", &ac->chi) <
             0) {
    return -1;
  }
  return 0;
}

static ml_status parse_aircraft(ml_aircraft *ac, const ml_file_text *file, ml_error *err) {
  memset(ac, 0, sizeof *ac);
  const char *source = file->source;
  mli_ini ini = {0};
  ml_status st = mli_ini_parse(&ini, file->text, source, err);
  if (st != ML_OK) goto done;
  st = ML_EINPUT;
  if (!mli_ini_has_section(&ini, "aircraft")) {
    ml_fail(err, ML_EINPUT, "%s: missing section [aircraft]", source);
    goto done;
  }
  if (read_mass_properties(&ini, ac, source, err) < 0 || read_handling(&ini, ac) < 0 ||
      read_planform_chi(&ini, ac, source, err) < 0)
    goto done;
  char table[256];
  if (mli_ini_str(&ini, "aircraft", "aero_table", table, sizeof table) < 0) goto done;
  if (read_tail(&ini, ac, source, err) < 0 || read_damping_source(&ini, ac) < 0 ||
      read_control_derivs(&ini, ac) < 0)
    goto done;
  double a_max = 25.0, b_max = 15.0; /* the data's edges, deg */
  if (mli_ini_num(&ini, "aircraft", "aero_alpha_max_deg", 1, 90, "deg", &a_max) < 0 ||
      mli_ini_num(&ini, "aircraft", "aero_beta_max_deg", 1, 90, "deg", &b_max) < 0)
    goto done;
  if (mli_ini_check_unused(&ini) != ML_OK) goto done;
  ac->chord_m = ac->area_m2 / ac->span_m;
  st = load_table(ac, file, table, a_max, b_max, err);
  /* the derivatives of the geometry need the table's C_L */
  if (st == ML_OK) st = build_rotary(ac, source, err);
done:
  mli_ini_free(&ini);
  return st;
}

ml_status ml_aircraft_default(ml_aircraft *ac, ml_error *err) {
  return ml_aircraft_load(ac, ML_BUILTIN_AIRCRAFT, err);
}

ml_status ml_aircraft_parse(ml_aircraft *ac, const char *text, const char *source, ml_error *err) {
  ml_file_text f = {.text = text};
  snprintf(f.path, sizeof f.path, "%s", source);
  snprintf(f.source, sizeof f.source, "%s", source);
  return parse_aircraft(ac, &f, err);
}

/* A file read for another (beside it), or on its own (beside NULL). */
static ml_status load_beside(ml_aircraft *ac, const char *name_or_path, const ml_file_text *beside,
                             ml_error *err) {
  ml_file_text f;
  ml_status st = ml_file_read(&f, ML_FILE_AIRCRAFT, name_or_path, beside, err);
  if (st == ML_OK) st = parse_aircraft(ac, &f, err);
  ml_file_text_free(&f);
  return st;
}

ml_status ml_aircraft_load(ml_aircraft *ac, const char *name_or_path, ml_error *err) {
  return load_beside(ac, name_or_path, NULL, err);
}

ml_status mli_aircraft_load_beside(ml_aircraft *ac, const char *name_or_path,
                                   const char *scenario_source, ml_error *err) {
  /* the scenario as ml_file_read gave it: a built-in's source is "builtin:NAME" */
  ml_file_text sc = {.builtin = strncmp(scenario_source, "builtin:", 8) == 0};
  if (sc.builtin)
    snprintf(sc.path, sizeof sc.path, "scenarios/%s.ini", scenario_source + 8);
  else
    snprintf(sc.path, sizeof sc.path, "%s", scenario_source);
  snprintf(sc.source, sizeof sc.source, "%s", scenario_source);
  return load_beside(ac, name_or_path, &sc, err);
}
