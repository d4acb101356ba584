/* test_parse.c: scenario, aircraft and control-table parsers: every error path names the
 * file, the line and the key, and returns ML_EINPUT (exit status 2 at the command line). */
#include <stdarg.h>

#include "microlift.h"
#include "test.h"

static ml_model g_m;

static ml_status parse(const char *text, ml_error *err) {
  return ml_model_parse(&g_m, text, "case.ini", NULL, 0, err);
}

static const char k_ok[] = "[scenario]\nname = ok\nduration_s = 10\n"
                           "[initial]\nh_m = 1000\nV_mps = 10\n";

/* 1 if text (as case.ini, with the n overrides sets) is refused as bad input with a message
 * holding every word of the NULL-ended list; 0 after a message saying what came instead. */
static int refused_words(const char *text, const char *const *sets, int n, va_list words) {
  ml_error err;
  ml_status st = ml_model_parse(&g_m, text, "case.ini", sets, n, &err);
  if (st != ML_EINPUT) {
    fprintf(stderr, "status %d, not ML_EINPUT, for:\n%s\n", (int)st, text);
    return 0;
  }
  for (const char *w = va_arg(words, const char *); w; w = va_arg(words, const char *))
    if (!strstr(err.msg, w)) {
      fprintf(stderr, "message '%s' lacks '%s'\n", err.msg, w);
      return 0;
    }
  return 1;
}

/* refused_words for text alone: refused(text, word, ..., NULL) */
static int refused(const char *text, ...) {
  va_list ap;
  va_start(ap, text);
  int r = refused_words(text, NULL, 0, ap);
  va_end(ap);
  return r;
}

/* refused_words for k_ok with the one override set: set_refused(set, word, ..., NULL) */
static int set_refused(const char *set, ...) {
  va_list ap;
  va_start(ap, set);
  int r = refused_words(k_ok, &set, 1, ap);
  va_end(ap);
  return r;
}

/* A valid file parses (the baseline the error cases below differ from by one line). */
TEST(parse_valid) {
  ml_error err;
  ENSURE(parse(k_ok, &err) == ML_OK);
  ENSURE(strcmp(g_m.name, "ok") == 0);
  ENSURE_NEAR(g_m.duration_s, 10, 0);
  ENSURE_NEAR(g_m.ac.apparent_mass[2][2], 0.5 * g_m.ac.mass_kg, 1e-12);
}

/* An unknown key is reported with its line: a silently ignored typo (V_mp = 30) would fly
 * a different scenario than the user wrote. */
TEST(parse_unknown_key) {
  const char *t = "[scenario]\nname = x\n[initial]\nh_m = 1000\nV_mp = 30\n";
  ENSURE(refused(t, "case.ini:5:", "V_mp", "unknown key", NULL));
}

/* A bad number names file, line, key and what was expected. */
TEST(parse_bad_number) {
  const char *t = "[scenario]\nname = x\n[initial]\nh_m = 1000\nV_mps = fast\n";
  ENSURE(refused(t, "case.ini:5:", "V_mps", "expected a number", NULL));
  const char *r = "[scenario]\nname = x\nstep_s = 0.2\n[initial]\nh_m = 1000\n";
  ENSURE(refused(r, "case.ini:3:", "step_s", NULL));
}

/* Missing sections and missing wind types are errors that name what is missing. */
TEST(parse_missing_section) {
  ENSURE(refused("[scenario]\nname = x\n", "case.ini", "[initial]", NULL));
  ENSURE(refused("[initial]\nh_m = 100\n", "[scenario]", NULL));
  char t[512];
  snprintf(t, sizeof t, "%s[wind g]\naxis = x\n", k_ok);
  ENSURE(refused(t, "type", NULL));
}

/* Unknown section, bad choice, bad boolean, syntax error: each with its line. */
TEST(parse_bad_values) {
  /* lines after k_ok's, and the words the message must hold (the second may be NULL) */
  static const struct {
    const char *extra, *word1, *word2;
  } bad[] = {
      {"[wnd g]\ntype = sin2\n", "case.ini:8:", "unknown section"},
      {"[wind g]\ntype = tornado\n", "case.ini:8:", "expected one of"},
      {"[aircraft]\nmunk_moment = perhaps\n", "case.ini:8:", "true or false"},
      {"this line has no equals sign\n", "case.ini:7:", "syntax"},
      {"[aircraft]\nM33_kg = 10\nM33_over_m = 1\n", "at most one", NULL},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    char t[512];
    snprintf(t, sizeof t, "%s%s", k_ok, bad[i].extra);
    ENSURE(refused(t, bad[i].word1, bad[i].word2, NULL));
  }
}

/* A speed that cannot be trimmed is an error at start, naming the [initial] section. */
TEST(parse_untrimmable_start) {
  ml_error err;
  ENSURE(parse("[scenario]\nname = x\n[initial]\nh_m = 1000\nV_mps = 3\n", &err) == ML_OK);
  ml_state s;
  ENSURE(ml_state_init(&g_m, &s, &err) == ML_EINPUT);
  ENSURE(strstr(err.msg, "[initial]") && strstr(err.msg, "V = 3"));
}

/* Unknown built-in names and unreadable files are input errors that say so. */
TEST(load_unknown_and_unreadable) {
  ml_error err;
  ENSURE(ml_model_load(&g_m, "no-such-scenario", NULL, 0, &err) == ML_EINPUT);
  ENSURE(strstr(err.msg, "no-such-scenario") && strstr(err.msg, "unknown scenario"));
  ENSURE(ml_model_load(&g_m, "/nonexistent/dir/x.ini", NULL, 0, &err) == ML_EINPUT);
  ENSURE(strstr(err.msg, "/nonexistent/dir/x.ini") && strstr(err.msg, "cannot open"));
  /* an aircraft file that does not exist, named from the scenario line that asks for it */
  ENSURE(refused("[scenario]\nname = x\n[aircraft]\nmodel = nowhere.ini\n[initial]\nh_m = 10\n",
                 "case.ini:4:", "nowhere.ini", NULL));
}

/* --set overrides are checked like file lines, and do override. */
TEST(set_overrides) {
  ml_error err;
  const char *sets[] = {"aircraft.M33_kg=0", "initial.V_mps=12"};
  ENSURE(ml_model_parse(&g_m, k_ok, "case.ini", sets, 2, &err) == ML_OK);
  ENSURE(g_m.ac.apparent_mass[2][2] == 0.0);
  ENSURE(g_m.init.V_mps == 12.0);
  ENSURE(set_refused("initial.V_mps=abc", "--set initial.V_mps=abc", "expected a number", NULL));
  ENSURE(set_refused("initial.speed=3", "--set initial.speed=3", "unknown key", NULL));
  /* an override replaces the file's apparent-mass option instead of conflicting with it */
  char t[512];
  snprintf(t, sizeof t, "%s[aircraft]\nM33_over_m = 1\n", k_ok);
  const char *m0[] = {"aircraft.M33_kg=0"};
  ENSURE(ml_model_parse(&g_m, t, "case.ini", m0, 1, &err) == ML_OK);
  ENSURE(g_m.has_apparent_mass == 0);
  ENSURE(set_refused("V_mps=3", "SECTION.KEY=VALUE", NULL));
}

/* The M33 options: kg, ratio, the geometric estimate (~6.6 kg at 1000 m), none. */
TEST(apparent_mass_options) {
  ml_error err;
  char t[512];
  snprintf(t, sizeof t, "%s[aircraft]\napparent_mass = estimate\n", k_ok);
  ENSURE(parse(t, &err) == ML_OK);
  ENSURE_NEAR(g_m.ac.apparent_mass[2][2], ml_isa_density(1000) * M_PI / 4 * 11.7 * 0.65, 1e-9);
  ENSURE(g_m.ac.apparent_mass[2][2] > 6.0 && g_m.ac.apparent_mass[2][2] < 7.0);
  snprintf(t, sizeof t, "%s[aircraft]\nM33_over_m = 1\n", k_ok);
  ENSURE(parse(t, &err) == ML_OK);
  ENSURE_NEAR(g_m.ac.apparent_mass[2][2], g_m.ac.mass_kg, 1e-12);
  ENSURE_NEAR(g_m.ac.mass_kg, 1170 / ML_G0, 1e-12);
  snprintf(t, sizeof t, "%s[aircraft]\napparent_mass = none\n", k_ok);
  ENSURE(parse(t, &err) == ML_OK);
  ENSURE(g_m.has_apparent_mass == 0);
}

/* Control tables: header by name, linear in time, right-continuous at repeated times, held
 * beyond the ends; errors with file:line. */
TEST(control_table) {
  ml_control_table tab;
  ml_error err;
  const char *t = "# law\nt_s,de_deg,da_deg,dr_deg\n0,0,0,0\n1,2,-4,6\n1,10,0,0\n3,10,0,0\n";
  ENSURE(ml_control_table_parse(&tab, t, "law.csv", &err) == ML_OK);
  ml_controls c = ml_control_table_at(&tab, 0.5);
  ENSURE_NEAR(c.de, 1, 1e-15);
  ENSURE_NEAR(c.da, -2, 1e-15);
  ENSURE_NEAR(c.dr, 3, 1e-15);
  c = ml_control_table_at(&tab, 1.0);
  ENSURE_NEAR(c.de, 10, 0);
  c = ml_control_table_at(&tab, 99.0);
  ENSURE_NEAR(c.de, 10, 0);
  c = ml_control_table_at(&tab, -1.0);
  ENSURE_NEAR(c.de, 0, 0);
  ml_control_table_free(&tab);
  ENSURE(ml_control_table_parse(&tab, "t_s,de_deg,da_deg,dr_deg\n0,0,0,0\n2,1,x,0\n", "law.csv",
                                &err) == ML_EINPUT);
  ENSURE(strstr(err.msg, "law.csv:3:") && strstr(err.msg, "da_deg"));
  ENSURE(ml_control_table_parse(&tab, "t_s,de_deg,da_deg,dr_deg\n2,0,0,0\n1,1,0,0\n", "law.csv",
                                &err) == ML_EINPUT);
  ENSURE(strstr(err.msg, "law.csv:3:") && strstr(err.msg, "must not decrease"));
  ENSURE(ml_control_table_parse(&tab, "t_s,de_deg\n0,0\n", "law.csv", &err) == ML_EINPUT);
  ENSURE(strstr(err.msg, "law.csv:1:") && strstr(err.msg, "da_deg"));
}

/* The aero table parser rejects a damaged table with its line. */
TEST(aero_table_errors) {
  static ml_aero_table t;
  ml_error err;
  ENSURE(ml_aero_table_build(&t, "alpha_deg,beta_deg,Cx,Cy,Cz,Cl,Cm,Cn\n-25,0,1,0,1,0,1\n",
                             "tab.csv", &err) == ML_EINPUT);
  ENSURE(strstr(err.msg, "tab.csv:2:") != NULL);
  ENSURE(ml_aero_table_build(&t, "alpha_deg,beta_deg,Cx,Cy,Cz,Cl,Cm,Cn\n-25,0,1,0,1,0,1,0\n",
                             "tab.csv", &err) == ML_EINPUT);
  ENSURE(strstr(err.msg, "missing row") != NULL);
}

/* The one number parser: whole finite numbers, blanks around allowed; a value below the
 * normal range is its subnormal (or zero), as the CSV writers may print it; overflow, inf,
 * nan, trailing text and empty text are errors. A failure means one reader of text accepts
 * what another refuses again (or a denormal the simulator wrote cannot be read back). */
TEST(number_parser_policy) {
  double v = 7;
  ENSURE(ml_parse_number("1.5", &v) == 0 && v == 1.5);
  ENSURE(ml_parse_number(" \t-2e3 \r\n", &v) == 0 && v == -2000.0);
  ENSURE(ml_parse_number("4.9e-320", &v) == 0 && v > 0.0 && v < 1e-300); /* subnormal */
  ENSURE(ml_parse_number("1e-400", &v) == 0 && v == 0.0);
  v = 7;
  ENSURE(ml_parse_number("1e400", &v) == -1 && v == 7);
  ENSURE(ml_parse_number("inf", &v) == -1);
  ENSURE(ml_parse_number("nan", &v) == -1);
  ENSURE(ml_parse_number("1.5x", &v) == -1);
  ENSURE(ml_parse_number("1.5 2", &v) == -1);
  ENSURE(ml_parse_number("", &v) == -1);
  ENSURE(ml_parse_number("  ", &v) == -1);
  ENSURE(v == 7);
}

/* The one CSV line reader: fields trimmed, empty fields kept, the count of the whole line
 * returned even beyond max. A failure shifts columns in every CSV reader. */
TEST(csv_split_policy) {
  char line[] = " a , b\t,,c \r";
  char *f[8];
  ENSURE(ml_csv_split(line, f, 8) == 4);
  ENSURE(strcmp(f[0], "a") == 0 && strcmp(f[1], "b") == 0 && strcmp(f[2], "") == 0 &&
         strcmp(f[3], "c") == 0);
  char line2[] = "1,2,3";
  ENSURE(ml_csv_split(line2, f, 2) == 3);
  ENSURE(strcmp(f[0], "1") == 0 && strcmp(f[1], "2") == 0);
}

/* A control table field with trailing text is not a number (it used to be read up to the
 * text). A failure means a typo in a law file flies a different law silently. */
TEST(control_table_rejects_trailing_text) {
  ml_control_table tab;
  ml_error err;
  ENSURE(ml_control_table_parse(&tab, "t_s,de_deg,da_deg,dr_deg\n0,0,0,0\n2,-5x,0,0\n", "l.csv",
                                &err) == ML_EINPUT);
  ENSURE(strstr(err.msg, "l.csv:3: de_deg: expected a number") != NULL);
}
