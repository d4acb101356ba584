/* test.h: plain C tests with small ENSURE macros, selectable by name (after Box2D's tests).
 * A test file defines tests with TEST(name) { ... } and lists them in TEST_LIST; each is
 * registered with ctest on its own and run as `test_binary name`. */
#ifndef MICROLIFT_TEST_H
#define MICROLIFT_TEST_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

extern int ml_test_failures;

#define ENSURE(c)                                                                                  \
  do {                                                                                             \
    if (!(c)) {                                                                                    \
      fprintf(stderr, "%s:%d: ENSURE(%s) failed\n", __FILE__, __LINE__, #c);                       \
      ml_test_failures++;                                                                          \
      return;                                                                                      \
    }                                                                                              \
  } while (0)

/* |a - b| <= tol, printing both values on failure */
#define ENSURE_NEAR(a, b, tol)                                                                     \
  do {                                                                                             \
    double ea_ = (a), eb_ = (b), et_ = (tol);                                                      \
    if (!(fabs(ea_ - eb_) <= et_)) {                                                               \
      fprintf(stderr, "%s:%d: ENSURE_NEAR(%s, %s, %s) failed: %.17g vs %.17g (diff %.3g)\n",       \
              __FILE__, __LINE__, #a, #b, #tol, ea_, eb_, fabs(ea_ - eb_));                        \
      ml_test_failures++;                                                                          \
      return;                                                                                      \
    }                                                                                              \
  } while (0)

#define ENSURE_SMALL(x, tol) ENSURE_NEAR((x), 0.0, (tol))

typedef struct ml_test_case {
  const char *name;
  void (*fn)(void);
} ml_test_case;

void ml_test_register(const char *name, void (*fn)(void));

/* SKIP("why"): the test cannot run here (and says why); return after it. A test binary run
 * for skipped tests only exits with 77, which ctest reports as skipped, not passed. */
extern int ml_test_skips;
#define SKIP(why)                                                                                  \
  do {                                                                                             \
    fprintf(stderr, "skipped: %s\n", (why));                                                       \
    ml_test_skips++;                                                                               \
  } while (0)

/* TEST(name) { ... } defines a test and registers it before main() runs. */
#define TEST(name)                                                                                 \
  static void test_##name(void);                                                                   \
  __attribute__((constructor)) static void register_##name(void) {                                 \
    ml_test_register(#name, test_##name);                                                          \
  }                                                                                                \
  static void test_##name(void)

#endif
