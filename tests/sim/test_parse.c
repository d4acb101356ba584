/* test_parse.c: scenario, aircraft and control-table parsers: every error path names the
 * file, the line and the key, and returns ML_EINPUT (exit status 2 at the command line). */
#include <stdarg.h>
#include <stdlib.h>
#include <unistd.h>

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

/* k_ok with extra inserted after its [initial] line */
static void with_initial(char *out, size_t n, const char *extra) {
  snprintf(out, n, "[scenario]\nname = ok\nduration_s = 10\n[initial]\n%sh_m = 1000\nV_mps = 10\n",
           extra);
}

/* A comment is one line whatever its length: a comment of 207 characters whose tail past
 * inih's 199-character buffer reads "h_m = 50", put after h_m = 1000, sets nothing (the start
 * height stays 1000 m); a comment of 200, 1000 or 5000 characters is no syntax error. A key
 * line too long for the reader is refused with its line number. A failure means a comment can
 * set a key nobody sees, or a long comment breaks a file. */
TEST(ini_long_lines) {
  ml_error err;
  static char comment[6000], text[7000];
  memset(comment, 'x', 198);
  snprintf(comment + 198, sizeof comment - 198, "h_m = 50");
  comment[0] = ';';
  snprintf(text, sizeof text, "%s%s\n", k_ok, comment);
  ENSURE(parse(text, &err) == ML_OK);
  ENSURE_NEAR(g_m.init.h_m, 1000, 0);
  static const int lengths[] = {200, 1000, 5000};
  for (int k = 0; k < 3; k++) {
    memset(comment, 'y', (size_t)lengths[k]);
    comment[0] = '#';
    snprintf(comment + lengths[k], 3, "\n");
    with_initial(text, sizeof text, comment);
    ENSURE(parse(text, &err) == ML_OK);
    ENSURE_NEAR(g_m.init.h_m, 1000, 0);
  }
  /* a long trailing comment after a value is the value's comment */
  snprintf(text, sizeof text, "%s", k_ok);
  size_t at = strlen(text) - 1; /* before the last newline */
  text[at] = ' ';
  memset(text + at + 1, ';', 300);
  snprintf(text + at + 301, 3, "\n");
  ENSURE(parse(text, &err) == ML_OK);
  ENSURE_NEAR(g_m.init.V_mps, 10, 0);
  /* a value line that does not fit: refused, not split */
  memset(comment, '0', 300);
  memcpy(comment, "h_m = 1", 7);
  snprintf(comment + 300, 3, "\n");
  with_initial(text, sizeof text, comment);
  ENSURE(refused(text, "case.ini:5:", "line too long", NULL));
}

/* A key given twice in a section, on the next line or further away, and a section given
 * twice are refused, naming both lines; an indented line still continues the key above. A
 * failure means one of two values silently wins (or the two are glued into one). */
TEST(ini_duplicates) {
  static const struct {
    const char *text, *where, *what, *first;
  } cases[] = {
      {"[scenario]\nname = ok\nduration_s = 5\nduration_s = 6\n[initial]\nh_m = 1000\nV_mps = 10\n",
       "case.ini:4:", "duration_s repeated", "line 3"},
      {"[scenario]\nname = ok\nduration_s = 5\n[initial]\nh_m = 1000\nV_mps = 10\n[scenario]\n"
       "duration_s = 6\n",
       "case.ini:7:", "[scenario] repeated", "line 1"},
      {"[scenario]\nname = ok\n[initial]\nh_m = 1000\nV_mps = 10\nh_m = 900\n",
       "case.ini:6:", "h_m repeated", "line 4"},
      {"[scenario]\nname = ok\n[initial]\nh_m = 1000\nV_mps = 10\n[wind a]\ntype = uniform\n"
       "[wind a]\ntype = uniform\n",
       "case.ini:8:", "[wind a] repeated", "line 6"},
  };
  for (size_t c = 0; c < sizeof cases / sizeof *cases; c++)
    ENSURE(refused(cases[c].text, cases[c].where, cases[c].what, cases[c].first, NULL));
  ml_error err;
  ENSURE(
      parse("[scenario]\nname = ok\ndescription = one\n  two\n[initial]\nh_m = 1000\nV_mps = 10\n",
            &err) == ML_OK);
  ENSURE(strcmp(g_m.description, "one two") == 0);
}

/* A value too long for an entry is bad input even when the caller wants no message (err ==
 * NULL): a failure means it is classed as memory running out (exit 1 instead of 2). */
TEST(ini_too_long_without_message) {
  static char text[2000];
  char value[700];
  memset(value, 'n', 600);
  value[600] = '\0';
  snprintf(text, sizeof text,
           "[scenario]\nname = ok\ndescription = %s\n[initial]\nh_m = 1000\n"
           "V_mps = 10\n",
           value);
  /* 600 characters do not fit one inih line: the line is too long either way */
  ENSURE(ml_model_parse(&g_m, text, "case.ini", NULL, 0, NULL) == ML_EINPUT);
  char set[700];
  snprintf(set, sizeof set, "scenario.description=%s", value);
  const char *sets[] = {set};
  ENSURE(ml_model_parse(&g_m, k_ok, "case.ini", sets, 1, NULL) == ML_EINPUT);
}

/* Unprintable bytes of a file reach the message escaped: a failure means a scenario file can
 * send escape sequences to the terminal through an error message. */
TEST(ini_message_escapes_control_bytes) {
  ml_error err;
  ENSURE(parse("[scenario]\nname = ok\n[air\x1b[31mcraft\x07]\nmodel = x\n", &err) == ML_EINPUT);
  for (const char *p = err.msg; *p; p++) ENSURE((unsigned char)*p >= 0x20 && *p != 0x7f);
  ENSURE(strstr(err.msg, "\\x1B[31m") && strstr(err.msg, "\\x07"));
}

/* An apparent-mass tensor is positive semi-definite (the air's kinetic energy is never
 * negative): a negative M33 from a scenario, --set or a command, and an aircraft file whose
 * terms are each in range but whose tensor has a negative eigenvalue (M11 = M22 = 10 kg,
 * M12 = 20 kg: eigenvalues 30 and -10) are refused naming the key; M12 = 10 kg (eigenvalue 0)
 * is accepted. A failure means a tensor that gives energy from nowhere is flown (M33 = -118
 * kg gave +6.8e24 m of h_t in the thermal scenario). */
TEST(apparent_mass_positive_semidefinite) {
  char t[800];
  snprintf(t, sizeof t, "%s[aircraft]\nM33_kg = -118\n", k_ok);
  ENSURE(refused(t, "case.ini:8:", "M33_kg", NULL));
  snprintf(t, sizeof t, "%s[aircraft]\nM33_over_m = -0.5\n", k_ok);
  ENSURE(refused(t, "case.ini:8:", "M33_over_m", NULL));
  ENSURE(set_refused("aircraft.M33_kg=-1", "M33_kg", NULL));
  ml_error err;
  ENSURE(parse(k_ok, &err) == ML_OK);
  ml_aircraft_set_M33(&g_m.ac, -1.0);
  ENSURE(ml_model_finish(&g_m, &err) == ML_EINPUT && strstr(err.msg, "M33_kg"));
  /* an aircraft file beside the tree's aero table */
  char dir[] = "/tmp/ml-test-am-XXXXXX", path[400], cwd[300];
  ENSURE(mkdtemp(dir) && getcwd(cwd, sizeof cwd));
  snprintf(path, sizeof path, "%s/ac.ini", dir);
  static const char *const m12[] = {"20", "10"};
  for (int k = 0; k < 2; k++) {
    FILE *f = fopen(path, "w");
    ENSURE(f);
    fprintf(f,
            "[aircraft]\nspan_m = 18\narea_m2 = 11.7\nlength_m = 13.5\nmass_kg = 119\n"
            "Ixx_kgm2 = 650\nIyy_kgm2 = 260\nIzz_kgm2 = 910\nM11_kg = 10\nM22_kg = 10\n"
            "M12_kg = %s\naero_table = %s/assets/aero/ash26e_table1.csv\n",
            m12[k], cwd);
    fclose(f);
    ml_aircraft ac;
    ml_status st = ml_aircraft_load(&ac, path, &err);
    if (k == 0) ENSURE(st == ML_EINPUT && strstr(err.msg, "M12_kg") && strstr(err.msg, "ac.ini"));
    if (k == 1) ENSURE(st == ML_OK);
  }
  remove(path);
  remove(dir);
}

/* A control-law file asks for bounded work: a spline law with a node at t = 1e9 s is refused
 * naming its line (it was resampled every 0.01 s: 4.5 GB in 33 s); one spanning the longest
 * flight (86400 s) keeps at most ML_LAW_MAX_SAMPLES + 1 rows for readers yet flies the spline
 * itself (the value at a node is the node's); a table of more than ML_TABLE_MAX_ROWS rows is
 * refused. A failure means a small file can ask for gigabytes. */
TEST(control_law_bounds) {
  ml_control_table tab;
  ml_error err;
  const char *far = "# law = spline-nodes\nt_s,de_deg,da_deg,dr_deg\n0,0,0,0\n1,1,0,0\n"
                    "1e9,0,0,0\n";
  ENSURE(ml_control_table_parse(&tab, far, "law.csv", &err) == ML_EINPUT);
  ENSURE(strstr(err.msg, "law.csv:5:") && strstr(err.msg, "t_s"));
  const char *day = "# law = spline-nodes\nt_s,de_deg,da_deg,dr_deg\n0,0,0,0\n43200,-2,0,0\n"
                    "86400,0,0,0\n";
  ENSURE(ml_control_table_parse(&tab, day, "law.csv", &err) == ML_OK);
  ENSURE(tab.n >= 2 && tab.n <= ML_LAW_MAX_SAMPLES + 1);
  ENSURE_NEAR(ml_control_table_at(&tab, 43200).de, -2, 1e-9);
  ml_control_table_free(&tab);
  /* a table of ML_TABLE_MAX_ROWS + 1 rows, "0,0,0,0\n" each */
  size_t row = 8, n = (size_t)ML_TABLE_MAX_ROWS + 1, head = strlen("t_s,de_deg,da_deg,dr_deg\n");
  char *text = malloc(head + n * row + 1);
  ENSURE(text);
  memcpy(text, "t_s,de_deg,da_deg,dr_deg\n", head);
  for (size_t i = 0; i < n; i++) memcpy(text + head + i * row, "0,0,0,0\n", row);
  text[head + n * row] = '\0';
  ml_status st = ml_control_table_parse(&tab, text, "big.csv", &err);
  free(text);
  ENSURE(st == ML_EINPUT && strstr(err.msg, "big.csv:") && strstr(err.msg, "rows"));
}
