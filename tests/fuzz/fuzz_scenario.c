/* fuzz_scenario.c: the INI parsers on arbitrary text: the scenario (with an override, then
 * a few steps), the aircraft file and the lesson section. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_text.h"
#include "microlift.h"

static void parse(const char *text, ml_error *err) {
  static ml_model m;
  const char *sets[] = {"scenario.duration_s=1"};
  if (fuzz_ok(ml_model_parse(&m, text, "fuzz.ini", sets, 1, err), err)) {
    ml_state s;
    if (fuzz_ok(ml_state_init(&m, &s, err), err))
      for (int k = 0; k < 20; k++)
        if (ml_step(&m, &s, NULL) != ML_STEP_OK) break;
  }
  /* the same text as an aircraft file beside the tree's aero table, and as a lesson */
  static ml_aircraft ac;
  fuzz_ok(ml_aircraft_parse(&ac, text, "assets/aircraft/fuzz.ini", err), err);
  ml_lesson l;
  fuzz_ok(ml_lesson_parse(&l, text, "fuzz.ini", err), err);
}

FUZZ_TARGET(parse)
