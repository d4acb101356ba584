/* step_avx2.c: step.c compiled for AVX2 without FMA (this file's compile options), its step
 * named ml_step_avx2; step.c's ml_step takes it where the processor has AVX2 but not AVX-512.
 * The same operations in the same order: the same bits. */
#define MLS_AVX2 1
#include "step.c"
