/* microlift/core/step.h: stepping a flight (RK4) (part of microlift.h). */
#ifndef MICROLIFT_CORE_STEP_H
#define MICROLIFT_CORE_STEP_H

#include "microlift/core/control_law.h"
#include "microlift/core/model.h"
#include "microlift/core/state.h"
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum ml_step_result {
  ML_STEP_OK = 0,
  ML_STEP_GROUND = 1,    /* h <= 0 after the step */
  ML_STEP_NONFINITE = 2, /* the state is no longer finite */
} ml_step_result;

/* Advance s by one fixed step m->step_s with classic RK4. Controls: from src at each stage
 * time if src and src->at are set (and s->ctl is set to the law at the step's end), else
 * s->ctl held over the step. Sharp-edged gusts crossed during the step split it at the
 * crossing and apply their jump to G there. Never allocates. */
ml_step_result ml_step(const ml_model *m, ml_state *s, const ml_control_source *src);
/* The time after k steps of m->step_s: k / n where the step is 1/n s for a whole n (the time
 * of a whole number of steps is then the decimal time, to the bit: 3 steps of 0.1 s are
 * 0.3 s, a law's jump at 0.3 s falls on a step's end), else k dt. No running sum: the time
 * does not drift however long the flight. */
double ml_time_at(const ml_model *m, int64_t k);

/* Flights advanced together: up to ML_BATCH_LANES of them per group, in vector lanes (eight
 * in one AVX-512 register where the processor has it, four in one AVX2 register where it has
 * AVX2 but not AVX-512, eight in four SSE2 registers elsewhere); ml_step_batch_lanes: the
 * group of this processor's copy (one or two flights fly in a group of two). */
enum { ML_BATCH_LANES = 8 };
int ml_step_batch_lanes(void);
/* Advance n independent flights of m by one step each: s[i] with control source src[i]
 * (src NULL, or src[i] NULL: s[i]'s held controls), res[i] what ml_step returns for it.
 * Each flight's new state is, to the bit, the one ml_step gives it alone; the flights may
 * be at different times. Never allocates. */
void ml_step_batch(const ml_model *m, int n, ml_state *const s[],
                   const ml_control_source *const src[], ml_step_result res[]);

/* FNV-1a hash of a state's bits (for determinism tests). */
uint64_t ml_state_hash(const ml_state *s);

#ifdef __cplusplus
}
#endif

#endif
