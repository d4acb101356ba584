/* fuzz_tables.c: the control-law table, the spline law and the aero table parsers on
 * arbitrary text. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_text.h"
#include "microlift.h"

static void parse(const char *text, ml_error *err) {
  ml_control_table tab;
  if (fuzz_ok(ml_control_table_parse(&tab, text, "fuzz.csv", err), err)) {
    for (double t = -1; t < 20; t += 0.37) (void)ml_control_table_at(&tab, t);
    ml_control_table_free(&tab);
  }
  /* the spline law's own reader (as a node file, with or without its marker line) */
  ml_spline_law law;
  if (fuzz_ok(ml_spline_law_parse(&law, text, "fuzz.csv", err), err)) {
    for (double t = -1; t < 20; t += 0.37) (void)ml_spline_law_at(&law, t);
    ml_spline_law_free(&law);
  }
  static ml_aero_table aero;
  if (fuzz_ok(ml_aero_table_build(&aero, text, "fuzz.csv", err), err)) {
    double c[ML_NCOEF];
    ml_aero_eval(&aero, 3.0, 2.0, c, NULL);
  }
}

FUZZ_TARGET(parse)
