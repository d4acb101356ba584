/* test_lesson_results.c: what counts as a lesson's result. A pass is recorded only for the
 * built-in lesson as it is (its text's hash, no --set); the best kept is the best valid
 * value (a flight voided outside the data has none); the results file reads back what was
 * written, and a file of the first version still reads. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "app_lessons.h"
#include "test.h"

/* name's built-in text with its pass line replaced by pass (NULL: as it is), written to
 * path; 0 if written. */
static int write_copy(const char *name, const char *pass, const char *path) {
  ml_file_text file;
  const char *text =
      ml_file_read(&file, ML_FILE_SCENARIO, name, NULL, NULL) == ML_OK ? file.text : NULL;
  const char *at = text ? strstr(text, "\npass = ") : NULL;
  FILE *f = at ? fopen(path, "w") : NULL;
  int rc = -1;
  if (f) {
    const char *eol = strchr(at + 1, '\n');
    if (pass)
      fprintf(f, "%.*s\n%s%s", (int)(at - text), text, pass, eol ? eol : "\n");
    else
      fputs(text, f);
    rc = fclose(f);
  }
  ml_file_text_free(&file);
  return rc;
}

/* Whether scenario (with set, NULL: none) opens as practice. -1 if it does not open. */
static int practice_of(const char *scenario, const char *set) {
  ml_session *ss = malloc(sizeof *ss);
  ml_error err;
  const char *sets[1] = {set};
  if (!ss || ml_session_open(ss, scenario, sets, set ? 1 : 0, &err) != ML_OK) {
    fprintf(stderr, "open %s: %s\n", scenario, ss ? err.msg : "out of memory");
    free(ss);
    return -1;
  }
  int p = ss->practice != NULL;
  if (p) fprintf(stderr, "%s %s: practice (%s)\n", scenario, set ? set : "", ss->practice);
  ml_session_close(ss);
  free(ss);
  return p;
}

/* A copied lesson file whose mark is moved (pass = >= -1: every flight passes) and a --set
 * flight fly as practice; the built-in lesson, and a byte-identical copy of it, do not.
 * Without this a copy or --set lesson.pass would record any flight as the lesson passed. */
TEST(a_changed_lesson_flies_as_practice) {
  char moved[] = "/tmp/ml-lesson-moved-XXXXXX.ini", same[] = "/tmp/ml-lesson-same-XXXXXX.ini";
  int fd1 = mkstemps(moved, 4), fd2 = mkstemps(same, 4);
  ENSURE(fd1 >= 0 && fd2 >= 0);
  close(fd1);
  close(fd2);
  ENSURE(write_copy("lesson-2-crossing", "pass = >= -1", moved) == 0);
  ENSURE(write_copy("lesson-2-crossing", NULL, same) == 0);
  int p_builtin = practice_of("lesson-2-crossing", NULL);
  int p_moved = practice_of(moved, NULL), p_same = practice_of(same, NULL);
  int p_set = practice_of("lesson-2-crossing", "lesson.pass=>= -1");
  int p_set_air = practice_of("lesson-2-crossing", "initial.psi_deg=0");
  unlink(moved);
  unlink(same);
  ENSURE(p_builtin == 0 && p_same == 0);
  ENSURE(p_moved == 1 && p_set == 1 && p_set_air == 1);
}

/* The store counts flights as a pilot reads them: a void flight above the mark is no best
 * and no pass; a practice pass is no pass; a valid fail is the best until a pass comes; a
 * worse pass after a better fail is the best (a pass beats any fail). Saved and read back,
 * the file holds the same. A failure means `microlift lessons` shows a best or a pass the
 * pilot did not fly. */
TEST(the_store_keeps_the_best_valid_result) {
  ml_lesson l;
  ml_error err;
  ENSURE(ml_lesson_load(&l, "lesson-2-crossing", &err) == ML_OK && l.at_least);
  double mark = l.threshold;
  app_lesson_store st;
  memset(&st, 0, sizeof st);
  snprintf(st.path, sizeof st.path, "/tmp/ml-lesson-store-%ld.txt", (long)getpid());
  const char *n = "lesson-2-crossing";
  app_lesson_flight voided = {.name = n, .valid_value = NAN, .passed = 0, .text_hash = 7};
  app_lesson_store_add(&st, &l, &voided);
  const app_lesson_result *r = app_lesson_store_find(&st, n);
  ENSURE(r && r->flights == 1 && !isfinite(r->best) && !r->passed);
  app_lesson_flight practice = {.name = n, .valid_value = 2 * mark, .passed = 1, .practice = 1};
  app_lesson_store_add(&st, &l, &practice);
  ENSURE(r->practice == 1 && r->flights == 1 && !r->passed && !isfinite(r->best));
  app_lesson_flight fail = {.name = n, .valid_value = 0.5 * mark, .passed = 0, .text_hash = 9};
  app_lesson_store_add(&st, &l, &fail);
  ENSURE(r->flights == 2 && r->best == 0.5 * mark && !r->passed && r->text_hash == 9);
  app_lesson_flight pass = {.name = n, .valid_value = 1.5 * mark, .passed = 1, .text_hash = 11};
  app_lesson_store_add(&st, &l, &pass);
  app_lesson_store_add(&st, &l, &fail);
  ENSURE(r->flights == 4 && r->best == 1.5 * mark && r->passed && r->text_hash == 11);
  ENSURE(app_lesson_store_save(&st, &err) == 0);
  app_lesson_store back;
  FILE *f = fopen(st.path, "r");
  ENSURE(f);
  int rc = app_lesson_store_read(&back, f, st.path, &err);
  fclose(f);
  unlink(st.path);
  ENSURE(rc == 0 && back.n == 1);
  const app_lesson_result *b = &back.r[0];
  ENSURE(strcmp(b->name, n) == 0 && b->best == r->best && b->passed == 1 && b->flights == 4 &&
         b->practice == 1 && b->text_hash == 11);
}

/* A results file of the first version (NAME BEST PASSED FLIGHTS) still reads. */
TEST(a_first_version_results_file_reads) {
  static const char text[] = "# microlift lesson results 1\nlesson-2-crossing 0.2 1 3\n";
  FILE *f = fmemopen((void *)text, strlen(text), "r");
  ENSURE(f);
  app_lesson_store st;
  ml_error err;
  int rc = app_lesson_store_read(&st, f, "v1.txt", &err);
  fclose(f);
  ENSURE(rc == 0 && st.n == 1 && st.r[0].best == 0.2 && st.r[0].passed == 1 &&
         st.r[0].flights == 3 && st.r[0].practice == 0 && st.r[0].text_hash == 0);
}
