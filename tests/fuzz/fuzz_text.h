/* fuzz_text.h: a fuzz input as a NUL-terminated string (the parsers take text). */
#ifndef MICROLIFT_FUZZ_TEXT_H
#define MICROLIFT_FUZZ_TEXT_H
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "microlift.h"

/* libFuzzer calls this once before the inputs (and the plain driver, fuzz_driver.c, does the
 * same): the library's start-up call. */
int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerInitialize(int *argc, char ***argv) {
  (void)argc;
  (void)argv;
  ml_init();
  return 0;
}

/* malloc'd copy of data with a terminating NUL, or NULL */
static inline char *fuzz_text(const uint8_t *data, size_t size) {
  char *text = malloc(size + 1);
  if (!text) return NULL;
  memcpy(text, data, size);
  text[size] = '\0';
  return text;
}
/* A parser's answer to any input is ML_OK, or ML_EINPUT or ML_ERUNTIME with a message of
 * the same status: anything else (an unknown status, a failure without words) aborts, which
 * fails the fuzz test as a crash would. err must have been cleared (fuzz_clear) before. */
static inline void fuzz_check(ml_status st, const ml_error *err) {
  if (st == ML_OK) return;
  if ((st != ML_EINPUT && st != ML_ERUNTIME) || err->msg[0] == '\0' || err->code != st) abort();
}
static inline void fuzz_clear(ml_error *err) {
  err->msg[0] = '\0';
  err->code = ML_OK;
}

/* The body of a fuzz target: parse (the target's own) on the input as text. */
typedef void (*fuzz_parse_fn)(const char *text);
static inline int fuzz_run(const uint8_t *data, size_t size, fuzz_parse_fn parse) {
  char *text = fuzz_text(data, size);
  if (!text) return 0;
  parse(text);
  free(text);
  return 0;
}
#endif
