/* fuzz_keyscript.c: the replay key-script parser on arbitrary text. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_text.h"
#include "tui.h"

static void parse(const char *text, ml_error *err) {
  tui_keyscript ks;
  if (fuzz_ok(tui_keyscript_parse(&ks, text, "fuzz.keys", err), err)) tui_keyscript_free(&ks);
}

FUZZ_TARGET(parse)
