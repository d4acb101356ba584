/* bench_model.h: the scenario a benchmark times, by name or path, loaded or the run ended. */
#ifndef MICROLIFT_BENCH_MODEL_H
#define MICROLIFT_BENCH_MODEL_H
#include <stdio.h>
#include <stdlib.h>

#include "microlift.h"

/* Load scenario name into m; on failure the message and exit status 2 (bad input). */
static inline void bench_model(ml_model *m, const char *name) {
  ml_error err;
  if (ml_model_load(m, name, NULL, 0, &err) == ML_OK) return;
  fprintf(stderr, "%s\n", err.msg);
  exit(2);
}
#endif
