/* batch_avx2.c: batch.c compiled for AVX2 without FMA (this file's compile options), four
 * lanes, its entry point named ml_step_batch_avx2; batch.c's ml_step_batch takes it where the
 * processor has AVX2 but not AVX-512. The same operations lane by lane: the same bits. */
#define MLB_AVX2 1
#define MLB_LANES 4
#include "batch.c"
