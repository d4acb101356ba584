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

mli_isa_cell mli_isa_cells[MLI_ISA_NCELL];

/* The cells' series (atmosphere_lanes.h), once when the library loads: every use of the
 * density, from the first model loaded on, finds them filled. Each c_j = c_(j-1) (n - j + 1)
 * / j a from c_0 = rho(h_m) by the closed form, the same IEEE operations on every machine. */
__attribute__((constructor)) static void isa_cells_fill(void) {
  const double n = ML_G0 / (MLI_ISA_LAPSE * MLI_ISA_R) - 1.0;
  for (int k = 0; k < MLI_ISA_NCELL; k++) {
    mli_isa_cell *cell = &mli_isa_cells[k];
    const double h = MLI_ISA_CELL_LO + MLI_ISA_CELL_M * (k + 0.5); /* a multiple of 125 m */
    const double a = -MLI_ISA_LAPSE / (MLI_ISA_T0 - MLI_ISA_LAPSE * h);
    cell->h_mid = h;
    cell->pad = 0.0;
    cell->c[0] = mlv_isa_density_formula(mlv_splat(h))[0];
    for (int j = 1; j < MLI_ISA_NTERM; j++) cell->c[j] = cell->c[j - 1] * ((n - (j - 1)) / j) * a;
  }
}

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
