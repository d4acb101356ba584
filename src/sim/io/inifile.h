/* inifile.h: INI files read with inih into a list of entries that remember their line, then
 * taken out by typed getters that report "file:line: [section] key = value: what was
 * expected". Every entry must be taken, or it is reported as an unknown key. */
#ifndef MICROLIFT_INIFILE_H
#define MICROLIFT_INIFILE_H

#include "microlift/core/status.h"

typedef struct mli_ini_entry {
  char section[64];
  char key[64];
  char value[512];
  char source[256]; /* file name, or "--set" */
  int line;         /* 0 for --set */
  int used;
} mli_ini_entry;

typedef struct mli_ini {
  mli_ini_entry *e;
  int n, cap;
  char source[256];
  ml_error *err;
  ml_status status; /* first error */
} mli_ini;

/* Parse text into ini (appending). Returns ML_OK or ML_EINPUT with err filled. */
ml_status mli_ini_parse(mli_ini *ini, const char *text, const char *source, ml_error *err);
/* Add "section.key=value" overrides, each checked like a file line. */
ml_status mli_ini_add_sets(mli_ini *ini, const char *const *sets, int n, ml_error *err);
void mli_ini_free(mli_ini *ini);

int mli_ini_has_section(const mli_ini *ini, const char *section);
/* The last entry for (section, key), or NULL; marks it and earlier duplicates used. */
mli_ini_entry *mli_ini_find(mli_ini *ini, const char *section, const char *key);

/* Typed getters: return 1 if found and valid (writes *out), 0 if absent (leaves *out), and
 * -1 after filling the error on a bad value. */
int mli_ini_num(mli_ini *ini, const char *section, const char *key, double lo, double hi,
                const char *unit, double *out);
int mli_ini_bool(mli_ini *ini, const char *section, const char *key, int *out);
int mli_ini_str(mli_ini *ini, const char *section, const char *key, char *out, size_t n);
/* One of choices (NULL-terminated); *out is its index. */
int mli_ini_choice(mli_ini *ini, const char *section, const char *key, const char *const *choices,
                   int *out);
/* An error about an entry (file:line: [section] key = value: msg). Returns ML_EINPUT. */
ml_status mli_ini_error(mli_ini *ini, const mli_ini_entry *e, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* Report the first entry not taken by a getter as an unknown key. */
ml_status mli_ini_check_unused(mli_ini *ini);

/* Directory part of path ("." if none), into out. */
void mli_dirname(const char *path, char *out, size_t n);
/* Join dir and rel unless rel is absolute. */
void mli_join(const char *dir, const char *rel, char *out, size_t n);

/* Files compiled into the program (scenarios/, assets/), from cmake/embed.cmake. */
const char *mli_embedded(const char *path);

#endif
