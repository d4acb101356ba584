/* step_avx512.c: step.c compiled for AVX-512 (this file's compile options), its step named
 * ml_step_wide; step.c's ml_step takes it where the processor has AVX-512. The same
 * operations in the same order: the same bits. */
#define MLS_WIDE 1
#include "step.c"
