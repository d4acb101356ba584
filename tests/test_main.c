/* test_main.c: runs the registered tests: all with no argument, or those named. */
#include <stdio.h>
#include <string.h>

#include "microlift.h"
#include "test.h"

int ml_test_failures = 0;
int ml_test_skips = 0;
static ml_test_case g_tests[256]; /* filled by constructors before main: the test binary's
                                     registry, the one process-wide table we accept */
static int g_n_tests = 0;

void ml_test_register(const char *name, void (*fn)(void)) {
  if (g_n_tests < (int)(sizeof g_tests / sizeof g_tests[0]))
    g_tests[g_n_tests++] = (ml_test_case){name, fn};
}

int main(int argc, char **argv) {
  ml_init(); /* as every program using the library starts */
  if (argc > 1 && strcmp(argv[1], "--list") == 0) {
    for (int i = 0; i < g_n_tests; i++) printf("%s\n", g_tests[i].name);
    return 0;
  }
  int ran = 0, skipped = 0;
  for (int i = 0; i < g_n_tests; i++) {
    int want = argc < 2;
    for (int a = 1; a < argc; a++) want |= strcmp(argv[a], g_tests[i].name) == 0;
    if (!want) continue;
    int before = ml_test_failures, skips = ml_test_skips;
    g_tests[i].fn();
    ran++;
    const int skip = ml_test_skips > skips && ml_test_failures == before;
    skipped += skip;
    printf("%s %s\n", ml_test_failures > before ? "FAIL" : skip ? "skip" : "ok  ", g_tests[i].name);
  }
  if (ran == 0) {
    fprintf(stderr, "no test matched\n");
    return 2;
  }
  if (ml_test_failures) return 1;
  return skipped == ran ? 77 : 0; /* (ctest's SKIP_RETURN_CODE) */
}
