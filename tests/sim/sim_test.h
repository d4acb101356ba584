/* sim_test.h: what the library's physics tests share. */
#ifndef MICROLIFT_SIM_TEST_H
#define MICROLIFT_SIM_TEST_H

#include "microlift.h"
#include "test.h"

static const double D2R = M_PI / 180.0;

/* A model from scenario text; aborts the test binary on a parse error (a broken test). */
static inline void model_from(ml_model *m, const char *text) {
  ml_error err;
  if (ml_model_parse(m, text, "test", NULL, 0, &err) != ML_OK) {
    fprintf(stderr, "test scenario: %s\n", err.msg);
    abort();
  }
}

#endif
