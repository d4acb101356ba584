/* batch_pair.c: batch.c with two lanes (one SSE2 register), its entry point named
 * ml_step_batch_pair; batch.c's ml_step_batch takes it for one or two flights. The same
 * operations lane by lane as the eight-lane copies: the same bits. */
#define MLB_PAIR 1
#define MLB_LANES 2
#include "batch.c"
