/* atmosphere.c: the ISA troposphere, and above its top the isothermal lower stratosphere. */
#include <math.h>
#include <stdint.h>

#include "microlift/core/atmosphere.h"
#include "microlift/core/status.h"

typedef double v2d __attribute__((vector_size(2 * sizeof(double))));
typedef int64_t v2i __attribute__((vector_size(2 * sizeof(double))));
#define VM_D v2d
#define VM_I v2i
#include "vmath.h"

#include "atmosphere_lanes.h"

double ml_isa_density(double h_m) {
  /* the troposphere's formula in one lane (atmosphere_lanes.h: the batch's, lane for lane) */
  if (!(h_m > MLI_ISA_H_TOP)) return mlv_isa_troposphere_density(mlv_splat(h_m))[0];
  /* Above it the temperature stays at T(11 km) = 216.65 K, where the lapse formula would go on
   * to T <= 0 at 44.3 km (a negative base in pow: a NaN density): the pressure decays
   * exponentially instead. The ISA warms again above 20 km; the isothermal layer is held up
   * there, a guard for a state that climbs off the scale rather than a model of it. */
  const double R = MLI_ISA_R, T = MLI_ISA_T0 - MLI_ISA_LAPSE * MLI_ISA_H_TOP;
  double p_top = mlv_isa_pressure(mlv_splat(T))[0];
  double p = p_top * exp(-ML_G0 * (h_m - MLI_ISA_H_TOP) / (R * T));
  return p / (R * T);
}
