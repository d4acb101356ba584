/* fuzz_mesh.c: the Wavefront OBJ reader of the glider mesh on arbitrary text. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_text.h"
#include "mlrender.h"

static void parse(const char *text, ml_error *err) {
  mlv_mesh mesh;
  if (fuzz_ok(mlv_mesh_parse(&mesh, text, "fuzz.obj", err), err)) mlv_mesh_free(&mesh);
}

FUZZ_TARGET(parse)
