/* test_aircraft_file.c: what the aircraft file now sets that was compiled in: Eq. 30's
 * control increments ([controls]) and the aerodynamic data's edges (aero_alpha_max_deg,
 * aero_beta_max_deg). */
#include <unistd.h>

#include "sim_test.h"

/* text with the line starting at anchor replaced by line (which may hold several). */
static char *edited(const char *text, const char *anchor, const char *line) {
  const char *at = strstr(text, anchor), *eol = at ? strchr(at, '\n') : NULL;
  if (!at || !eol) abort();
  size_t n = strlen(text) + strlen(line) + 2;
  char *out = malloc(n);
  if (!out) abort();
  snprintf(out, n, "%.*s%s%s", (int)(at - text), text, line, eol);
  return out;
}

static void write_file(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  if (!f) abort();
  fputs(text, f);
  fclose(f);
}

/* The built-in aircraft's text with the anchor's line replaced, loaded from a file beside a
 * copy of the table (table_text, or the built-in one). */
static ml_status load_edited2(const char *anchor, const char *line, const char *anchor2,
                              const char *line2, const char *table_text, ml_aircraft *ac,
                              ml_error *err) {
  char dir[] = "/tmp/mltest_aircraft_XXXXXX";
  if (!mkdtemp(dir)) abort();
  char ac_path[64], tab_path[64];
  snprintf(ac_path, sizeof ac_path, "%s/a.ini", dir);
  snprintf(tab_path, sizeof tab_path, "%s/t.csv", dir);
  write_file(tab_path, table_text ? table_text : ml_builtin_file("assets/aero/ash26e_table1.csv"));
  char *t1 =
      edited(ml_builtin_file("assets/aircraft/ash26e.ini"), "aero_table =", "aero_table = t.csv");
  char *t2 = edited(t1, anchor, line), *t3 = anchor2 ? edited(t2, anchor2, line2) : NULL;
  write_file(ac_path, t3 ? t3 : t2);
  ml_status st = ml_aircraft_load(ac, ac_path, err);
  remove(ac_path);
  remove(tab_path);
  rmdir(dir);
  free(t1);
  free(t2);
  free(t3);
  return st;
}

static ml_status load_edited(const char *anchor, const char *line, const char *table_text,
                             ml_aircraft *ac, ml_error *err) {
  return load_edited2(anchor, line, NULL, NULL, table_text, ac, err);
}

/* The defaults are today's numbers: the built-in file's [controls] as written and a file
 * without Cl_da give the same bits, and doubling Cl_da doubles the aileron's rolling
 * increment and nothing else. A failure means Eq. 30 is not read from the file, or its sums
 * changed (the paper's pinned flights would move). */
TEST(control_increments_from_the_file) {
  static ml_aircraft a, b, c;
  ml_error err;
  ENSURE(ml_aircraft_default(&a, &err) == ML_OK);
  ENSURE(load_edited("Cl_da = ", "; Cl_da: the default", NULL, &b, &err) == ML_OK);
  ENSURE(load_edited("Cl_da = ", "Cl_da = -1.0454e-2", NULL, &c, &err) == ML_OK);
  ml_controls u = {3.0, -7.0, 11.0};
  double ca[ML_NCOEF], cb[ML_NCOEF], cc[ML_NCOEF], c0[ML_NCOEF];
  ml_aero_coefficients(&a, 0.1, 0.05, u, ca);
  ml_aero_coefficients(&b, 0.1, 0.05, u, cb);
  ml_aero_coefficients(&c, 0.1, 0.05, u, cc);
  ml_aero_coefficients(&a, 0.1, 0.05, (ml_controls){3.0, 0.0, 11.0}, c0);
  ENSURE(memcmp(ca, cb, sizeof ca) == 0);
  ENSURE_NEAR(cc[ML_CL] - c0[ML_CL], 2.0 * (ca[ML_CL] - c0[ML_CL]), 1e-15);
  for (int k = 0; k < ML_NCOEF; k++)
    if (k != ML_CL) ENSURE(cc[k] == ca[k]);
}

/* The table's rows relabelled: alpha and beta times s. */
static char *relabelled(double s) {
  const char *t = ml_builtin_file("assets/aero/ash26e_table1.csv");
  size_t n = 2 * strlen(t) + 64, at = 0;
  char *out = malloc(n);
  if (!out) abort();
  for (const char *p = t; *p;) {
    const char *eol = strchr(p, '\n');
    size_t len = eol ? (size_t)(eol - p) : strlen(p);
    double a, b;
    int used = 0;
    if (sscanf(p, "%lf,%lf,%n", &a, &b, &used) == 2 && used > 0)
      at += (size_t)snprintf(out + at, n - at, "%.17g,%.17g,%.*s\n", a * s, b * s,
                             (int)(len - (size_t)used), p + used);
    else
      at += (size_t)snprintf(out + at, n - at, "%.*s\n", (int)len, p);
    p += len + (eol ? 1 : 0);
  }
  return out;
}

/* The edges: the default file's 25/15 deg grid is ml_aero_table_build's to the bit; with
 * aero_alpha_max_deg = 30 the built-in table is refused naming the grid it expects; a table
 * relabelled to 30/18 deg keeps its node values on the wider grid, so alpha = 28 deg is
 * inside the data there and outside with the default. A failure means the edges are still
 * typed in somewhere the file does not reach. */
TEST(data_edges_from_the_file) {
  static ml_aircraft a, w;
  static ml_aero_table t;
  ml_error err;
  ENSURE(ml_aircraft_default(&a, &err) == ML_OK);
  ENSURE(ml_aero_table_build(&t, ml_builtin_file("assets/aero/ash26e_table1.csv"), "t", &err) ==
         ML_OK);
  ENSURE(memcmp(&t, &a.aero, sizeof t) == 0);
  ENSURE(ml_aero_alpha_max(&a.aero) == 25.0 && ml_aero_beta_max(&a.aero) == 15.0);
  ENSURE(load_edited("aero_alpha_max_deg", "aero_alpha_max_deg = 30", NULL, &w, &err) != ML_OK);
  fprintf(stderr, "refused: %s\n", err.msg);
  ENSURE(strstr(err.msg, "alpha_deg: expected -30..30 in steps of 6"));
  char *wide = relabelled(1.2);
  ENSURE(load_edited2("aero_alpha_max_deg", "aero_alpha_max_deg = 30", "aero_beta_max_deg",
                      "aero_beta_max_deg = 18", wide, &w, &err) == ML_OK);
  free(wide);
  ENSURE(memcmp(w.aero.node, a.aero.node, sizeof a.aero.node) == 0);
  double c[ML_NCOEF];
  ml_controls z = {0, 0, 0};
  ENSURE(ml_aero_coefficients(&a, 28.0 * D2R, 0.0, z, c) == 1);
  ENSURE(ml_aero_coefficients(&w, 28.0 * D2R, 17.0 * D2R, z, c) == 0);
  /* "well outside" (what voids a lesson and ends a long flight) is 5 deg past the same
   * edges: a slip of 21 deg or an alpha of 32 deg is well outside the default's 15/25 deg
   * data and not the relabelled 18/30 deg's */
  static ml_model ma, mw;
  ma.ac = a;
  mw.ac = w;
  ENSURE(ml_well_outside(&ma, 0.0, 21.0 * D2R) && !ml_well_outside(&mw, 0.0, 21.0 * D2R));
  ENSURE(ml_well_outside(&ma, -32.0 * D2R, 0.0) && !ml_well_outside(&mw, -32.0 * D2R, 0.0));
  ENSURE(!ml_well_outside(&ma, -29.0 * D2R, -19.0 * D2R));
}
