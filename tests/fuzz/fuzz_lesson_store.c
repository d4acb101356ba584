/* fuzz_lesson_store.c: the reader of the lesson results file (src/app/lesson_store.c) on
 * arbitrary text: a file that does not read back is reported with its line, never half
 * taken. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app_lessons.h"
#include "fuzz_text.h"

static void parse(const char *text, ml_error *err) {
  static app_lesson_store st;
  FILE *f = fmemopen((void *)text, strlen(text), "r");
  if (!f) return;
  int rc = app_lesson_store_read(&st, f, "fuzz.txt", err);
  fclose(f);
  fuzz_check(rc ? ML_EINPUT : ML_OK, err);
  if (rc == 0 && (st.n < 0 || st.n > APP_LESSON_MAX || st.broken)) abort();
  if (rc != 0 && !st.broken) abort();
}

FUZZ_TARGET(parse)
