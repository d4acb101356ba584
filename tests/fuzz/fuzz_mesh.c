/* fuzz_mesh.c: the Wavefront OBJ reader of the glider mesh on arbitrary text. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_text.h"
#include "mlrender.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void parse(const char *text) {
  ml_error err;
  mlv_mesh mesh;
  fuzz_clear(&err);
  ml_status st = mlv_mesh_parse(&mesh, text, "fuzz.obj", &err);
  fuzz_check(st, &err);
  if (st == ML_OK) mlv_mesh_free(&mesh);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) { return fuzz_run(data, size, parse); }
