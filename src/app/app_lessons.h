/* app_lessons.h: the lessons' results between sessions (lesson_store.c): `fly` counts its
 * lesson flights there, `lessons` lists them. No terminal needed, so a build without the TUI
 * lists the lessons too. */
#ifndef MICROLIFT_APP_LESSONS_H
#define MICROLIFT_APP_LESSONS_H

#include "app.h"

/* The best result of each lesson between sessions (lesson_store.c). */
enum { APP_LESSON_MAX = 64 };
typedef struct app_lesson_result {
  char name[128];
  double best;        /* the best valid value, NAN for none */
  int passed;         /* a flight of the built-in lesson passed */
  int flights;        /* flights of the built-in lesson as it is */
  int practice;       /* flights with --set or another text: never a pass */
  uint64_t text_hash; /* of the lesson text the best was flown on (0: none) */
} app_lesson_result;
/* One lesson flight as the store counts it. */
typedef struct app_lesson_flight {
  const char *name;   /* the scenario's name */
  double valid_value; /* ml_session_valid_value: NAN for a void flight or none */
  int passed;         /* the verdict passed */
  int practice;       /* flown as practice (ml_session.practice): counted apart */
  uint64_t text_hash; /* ml_session.text_hash */
} app_lesson_flight;
typedef struct app_lesson_store {
  char path[1024];
  app_lesson_result r[APP_LESSON_MAX];
  int n;
  int broken; /* the file did not read back: never overwritten */
  int dirty;
} app_lesson_store;
/* The folder: $XDG_DATA_HOME/microlift, else ~/.local/share/microlift; -1 if neither. */
int app_lesson_store_path(char *out, size_t n);
/* Read the results file f (named path in messages) into st; 0, or ML_EINPUT with broken set
 * when a line does not read back. */
int app_lesson_store_read(app_lesson_store *st, FILE *f, const char *path, ml_error *err);
/* Load (a missing file is an empty store); a file that does not parse: error, broken set. */
int app_lesson_store_load(app_lesson_store *st, ml_error *err);
const app_lesson_result *app_lesson_store_find(const app_lesson_store *st, const char *name);
/* Count one flight of lesson l. */
void app_lesson_store_add(app_lesson_store *st, const ml_lesson *l, const app_lesson_flight *fl);
/* Write it back if anything changed (atomically); a broken store is not written. */
int app_lesson_store_save(app_lesson_store *st, ml_error *err);

#endif
