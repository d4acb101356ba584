/* batch_avx512.c: batch.c compiled for AVX-512 (this file's compile options), its entry point
 * named ml_step_batch_wide; batch.c's ml_step_batch takes it where the processor has
 * AVX-512. The same operations in the same order: the same bits. */
#define MLB_WIDE 1
#include "batch.c"
