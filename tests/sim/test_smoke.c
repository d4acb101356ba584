/* test_smoke.c: the built-in scenarios load and start. */
#include "microlift.h"
#include "test.h"

/* Every built-in scenario parses, finishes and starts: a failure means a broken file in
 * scenarios/ or a parser that rejects what it documents. */
TEST(builtin_scenarios_load) {
  static ml_model m;
  const char *const *names = ml_builtin_scenario_names();
  for (int i = 0; names[i]; i++) {
    ml_error err;
    ENSURE(ml_model_load(&m, names[i], NULL, 0, &err) == ML_OK);
    ml_state s;
    ENSURE(ml_state_init(&m, &s, &err) == ML_OK);
  }
}
