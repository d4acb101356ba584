/* tangent_avx2.c: tangent.c compiled for AVX2 without FMA (this file's compile options), its
 * entry points named _avx2; tangent.c's mlt_step takes them where the processor has AVX2 but
 * not AVX-512. The same operations in the same order: the same bits. */
#define MLT_AVX2 1
#include "tangent.c"
