/* fuzz_keyscript.c: the replay key-script parser on arbitrary text. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_text.h"
#include "tui.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void parse(const char *text) {
  ml_error err;
  tui_keyscript ks;
  fuzz_clear(&err);
  ml_status st = tui_keyscript_parse(&ks, text, "fuzz.keys", &err);
  fuzz_check(st, &err);
  if (st == ML_OK) tui_keyscript_free(&ks);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) { return fuzz_run(data, size, parse); }
