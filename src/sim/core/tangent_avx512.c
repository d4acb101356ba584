/* tangent_avx512.c: tangent.c compiled for AVX-512 (this file's compile options), its entry
 * points named _wide; tangent.c's mlt_step takes them where the processor has AVX-512. */
#define MLT_WIDE 1
#include "tangent.c"
