/* lesson.c: the [lesson] section, read with the typed INI getters so a bad entry is named by
 * file and line. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "inifile.h"
#include "internal_io.h"
#include "microlift/core/status.h"
#include "microlift/core/text.h"
#include "microlift/io/files.h"
#include "microlift/io/lesson.h"
#include "microlift/io/scenario.h"

static const char *const k_keys[ML_LM_COUNT + 1] = {
    "microlift_m", "ml_vario_peak_mps", "clm_peak",          "cross_deg",
    "ht_gain_m",   "clm_mean",          "reversal_beta_deg", NULL};
static const char *const k_units[ML_LM_COUNT] = {"m", "m/s", "", "deg", "m", "", "deg"};
static const char *const k_words[ML_LM_COUNT] = {
    "h_t from microlift",         "peak microlift vario", "peak C_Lm",
    "mean crossing angle",        "h_t gained",           "mean C_Lm",
    "mean |slip| with a reversal"};

const char *ml_lesson_measure_key(ml_lesson_measure m) {
  return m >= 0 && m < ML_LM_COUNT ? k_keys[m] : "?";
}
const char *ml_lesson_measure_unit(ml_lesson_measure m) {
  return m >= 0 && m < ML_LM_COUNT ? k_units[m] : "";
}
const char *ml_lesson_measure_words(ml_lesson_measure m) {
  return m >= 0 && m < ML_LM_COUNT ? k_words[m] : "?";
}

int ml_lesson_passed(const ml_lesson *l, double value) {
  if (!isfinite(value)) return 0;
  return l->at_least ? value >= l->threshold : value <= l->threshold;
}

#define TRY(x)                                                                                     \
  do {                                                                                             \
    if ((x) < 0) return ini->status ? ini->status : ML_EINPUT;                                     \
  } while (0)

ml_status mli_lesson_read(ml_lesson *l, mli_ini *ini) {
  for (int i = 0; i < ini->n; i++) ini->e[i].used = strcmp(ini->e[i].section, "lesson") != 0;
  double order = 0;
  TRY(mli_ini_num(ini, "lesson", "order", 1, 99, "", &order));
  l->order = (int)order;
  int got;
  static const char *const required[] = {"title", "task", "measure", "pass", "reference", NULL};
  for (int k = 0; required[k]; k++)
    if (!mli_ini_find(ini, "lesson", required[k]))
      return ml_fail(ini->err, ML_EINPUT, "%s: [lesson]: missing key %s", ini->source, required[k]);
  TRY(mli_ini_str(ini, "lesson", "title", l->title, sizeof l->title));
  TRY(mli_ini_str(ini, "lesson", "task", l->task, sizeof l->task));
  TRY(mli_ini_str(ini, "lesson", "reference", l->reference, sizeof l->reference));
  TRY(mli_ini_str(ini, "lesson", "next", l->next, sizeof l->next));
  TRY(mli_ini_str(ini, "lesson", "ghost", l->ghost, sizeof l->ghost));
  for (int k = 0; k < ML_LESSON_HINTS; k++) {
    char key[16];
    snprintf(key, sizeof key, "hint%d", k + 1);
    TRY(got = mli_ini_str(ini, "lesson", key, l->hint[l->n_hints], sizeof l->hint[0]));
    if (got) l->n_hints++;
  }
  static const char *const assist[] = {"allowed", "off", NULL};
  int a = 0;
  TRY(mli_ini_choice(ini, "lesson", "assist", assist, &a));
  l->assist_allowed = a == 0;
  int m = 0;
  TRY(mli_ini_choice(ini, "lesson", "measure", k_keys, &m));
  l->measure = (ml_lesson_measure)m;
  TRY(mli_ini_num(ini, "lesson", "from_s", 0, 86400, "s", &l->from_s));
  TRY(mli_ini_num(ini, "lesson", "to_s", 0, 86400, "s", &l->to_s));
  if (l->to_s > 0 && l->to_s <= l->from_s)
    return mli_ini_error(ini, mli_ini_find(ini, "lesson", "to_s"), "expected more than from_s");
  /* pass = >= VALUE or <= VALUE */
  mli_ini_entry *e = mli_ini_find(ini, "lesson", "pass");
  const char *v = e->value;
  while (*v == ' ') v++;
  if ((v[0] != '>' && v[0] != '<') || v[1] != '=')
    return mli_ini_error(ini, e, "expected >= VALUE or <= VALUE");
  l->at_least = v[0] == '>';
  if (ml_parse_number(v + 2, &l->threshold))
    return mli_ini_error(ini, e, "expected >= VALUE or <= VALUE (a number)");
  return mli_ini_check_unused(ini);
}

ml_status ml_lesson_parse(ml_lesson *l, const char *text, const char *source, ml_error *err) {
  memset(l, 0, sizeof *l);
  mli_ini ini = {0};
  ml_status st = mli_ini_parse(&ini, text, source, err);
  if (st == ML_OK && mli_ini_has_section(&ini, "lesson")) {
    ini.err = err;
    l->present = 1;
    st = mli_lesson_read(l, &ini);
  }
  mli_ini_free(&ini);
  return st;
}

ml_status ml_lesson_load(ml_lesson *l, const char *name_or_path, ml_error *err) {
  memset(l, 0, sizeof *l);
  ml_file_text f;
  ml_status st = ml_file_read(&f, ML_FILE_SCENARIO, name_or_path, NULL, err);
  if (st == ML_OK) st = ml_lesson_parse(l, f.text, f.source, err);
  ml_file_text_free(&f);
  return st;
}

int ml_lesson_builtin(const char **names, int max) {
  int n = 0, order[64];
  for (const char *const *p = ml_builtin_scenario_names(); *p && n < max && n < 64; p++) {
    ml_lesson l;
    ml_error err;
    if (ml_lesson_load(&l, *p, &err) != ML_OK || !l.present) continue;
    /* insertion by order */
    int k = n++;
    while (k > 0 && order[k - 1] > l.order) {
      names[k] = names[k - 1];
      order[k] = order[k - 1];
      k--;
    }
    names[k] = *p;
    order[k] = l.order;
  }
  return n;
}
