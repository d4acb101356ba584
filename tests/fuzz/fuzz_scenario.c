/* fuzz_scenario.c: the INI parsers on arbitrary text: the scenario (with an override, then
 * a few steps), the aircraft file and the lesson section. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_text.h"
#include "microlift.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void parse(const char *text) {
  static ml_model m;
  ml_error err;
  fuzz_clear(&err);
  const char *sets[] = {"scenario.duration_s=1"};
  ml_status st = ml_model_parse(&m, text, "fuzz.ini", sets, 1, &err);
  fuzz_check(st, &err);
  if (st == ML_OK) {
    ml_state s;
    fuzz_clear(&err);
    st = ml_state_init(&m, &s, &err);
    fuzz_check(st, &err);
    if (st == ML_OK)
      for (int k = 0; k < 20; k++)
        if (ml_step(&m, &s, NULL) != ML_STEP_OK) break;
  }
  /* the same text as an aircraft file beside the tree's aero table, and as a lesson */
  static ml_aircraft ac;
  fuzz_clear(&err);
  fuzz_check(ml_aircraft_parse(&ac, text, "assets/aircraft/fuzz.ini", &err), &err);
  ml_lesson l;
  fuzz_clear(&err);
  fuzz_check(ml_lesson_parse(&l, text, "fuzz.ini", &err), &err);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) { return fuzz_run(data, size, parse); }
