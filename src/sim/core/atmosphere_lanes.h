/* atmosphere_lanes.h: the ISA troposphere's density (atmosphere.c) on GCC vectors, lane by
 * lane: ml_isa_density takes it on one lane of two, the batch (batch.c) on all of its lanes,
 * so a flight gets the same density alone or in a batch. Include after vmath.h (with its
 * VM_D and VM_I). Internal to src/sim/core. */
#ifndef MICROLIFT_ATMOSPHERE_LANES_H
#define MICROLIFT_ATMOSPHERE_LANES_H

#include "microlift/core/status.h"

/* ISA sea level and lapse rate; h is geopotential altitude (docs/model.md section 4). */
#define MLI_ISA_T0 288.15
#define MLI_ISA_P0 101325.0
#define MLI_ISA_LAPSE 0.0065
#define MLI_ISA_R 287.05287
#define MLI_ISA_H_TOP 11000.0 /* the tropopause */

/* p0 (T / T0)^(g / (lapse R)) of the troposphere at T = T0 - lapse h (vmath.h's pow, within
 * a unit in the last place of libm's) */
MLV_INLINE VM_D mlv_isa_pressure(VM_D T) {
  return MLI_ISA_P0 * mlv_pow_near1(T / MLI_ISA_T0, ML_G0 / (MLI_ISA_LAPSE * MLI_ISA_R));
}

/* the troposphere's density at h (the formula holds in a lane at h <= 11 km) */
MLV_INLINE VM_D mlv_isa_troposphere_density(VM_D h) {
  const VM_D T = MLI_ISA_T0 - MLI_ISA_LAPSE * h;
  return mlv_isa_pressure(T) / (MLI_ISA_R * T);
}

#endif
