/* fuzz_keyscript.c: the replay key-script parser on arbitrary text. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "tui.h"
#include "fuzz_text.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char *text = fuzz_text(data, size);
  if (!text) return 0;
  ml_error err;
  tui_keyscript ks;
  if (tui_keyscript_parse(&ks, text, "fuzz.keys", &err) == ML_OK) tui_keyscript_free(&ks);
  free(text);
  return 0;
}
