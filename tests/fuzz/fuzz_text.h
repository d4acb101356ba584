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

/* fuzz_check for the answer st of a parser, then err cleared for the next parser: whether st
 * is ML_OK (what was parsed is the caller's to free). */
static inline int fuzz_ok(ml_status st, ml_error *err) {
  fuzz_check(st, err);
  fuzz_clear(err);
  return st == ML_OK;
}

/* The body of a fuzz target: parse (the target's own) on the input as text, with err
 * cleared. */
typedef void (*fuzz_parse_fn)(const char *text, ml_error *err);
static inline int fuzz_run(const uint8_t *data, size_t size, fuzz_parse_fn parse) {
  char *text = fuzz_text(data, size);
  if (!text) return 0;
  ml_error err;
  fuzz_clear(&err);
  parse(text, &err);
  free(text);
  return 0;
}

/* The target's entry point for libFuzzer (and fuzz_driver.c): fuzz_run with parse. */
#define FUZZ_TARGET(parse)                                                                         \
  int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);                                    \
  int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {                                   \
    return fuzz_run(data, size, parse);                                                            \
  }
#endif
