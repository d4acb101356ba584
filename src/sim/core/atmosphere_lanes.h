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

/* the troposphere's density at h by its closed form p / (R T) (it holds in a lane at h <= 11
 * km): the cells' values at their middles (atmosphere.c), and the density below them */
MLV_INLINE VM_D mlv_isa_density_formula(VM_D h) {
  const VM_D T = MLI_ISA_T0 - MLI_ISA_LAPSE * h;
  return mlv_isa_pressure(T) / (MLI_ISA_R * T);
}

/* The troposphere from 5 km below sea level to its top in cells of 250 m. In a cell of middle
 * h_m the density is rho(h_m) (1 + a d)^n, d = h - h_m, a = -lapse / T(h_m), n = g / (lapse
 * R) - 1: its Taylor series c_0 + c_1 d + ... + c_5 d^5, c_j = rho(h_m) C(n, j) a^j, whose
 * first term left out, C(n, 6) (a d)^6 with |a d| <= 0.0038, is 3e-17 of rho, a quarter of a
 * unit in the last place. Five products and adds where the closed form takes a logarithm, an
 * exponential and four quotients: the density leads one of the two chains of dependent
 * operations of each stage into the forces (the other runs through alpha and beta).
 * atmosphere.c fills the cells once, when the library loads, from the closed form. */
#define MLI_ISA_CELL_LO (-5000.0) /* m, the first cell's lower edge */
#define MLI_ISA_CELL_M 250.0      /* m, a cell's height */
enum { MLI_ISA_NCELL = 64, MLI_ISA_NTERM = 6 };
typedef struct {
  double c[MLI_ISA_NTERM]; /* the series' coefficients, kg/m^3 per m^j */
  double h_mid;            /* m */
  double pad;              /* (a cell is a 64-byte line) */
} mli_isa_cell;
extern mli_isa_cell mli_isa_cells[MLI_ISA_NCELL];

/* the troposphere's density at h <= 11 km: its cell's series, the closed form in a lane below
 * the cells (or NaN) */
MLV_INLINE VM_D mlv_isa_troposphere_density(VM_D h) {
  enum { NL = (int)(sizeof(VM_D) / sizeof(double)) };
  VM_D c[MLI_ISA_NTERM], mid;
  int below = 0, k[NL], same = 1;
  for (int l = 0; l < NL; l++) {
    const double u = (h[l] - MLI_ISA_CELL_LO) * (1.0 / MLI_ISA_CELL_M);
    below |= !(u >= 0.0);
    /* the last cell from its lower edge up (11 km ends it; a lane above the troposphere is
     * the caller's), the first below (and at NaN): the conversion sees only [0, 63) */
    k[l] = u >= MLI_ISA_NCELL - 1 ? MLI_ISA_NCELL - 1 : u > 0.0 ? (int)u : 0;
    same &= k[l] == k[0];
  }
  if (same) { /* one cell for all lanes (the single step's two, a batch flying together) */
    const mli_isa_cell *cell = &mli_isa_cells[k[0]];
    for (int j = 0; j < MLI_ISA_NTERM; j++) c[j] = mlv_splat(cell->c[j]);
    mid = mlv_splat(cell->h_mid);
  } else {
    for (int l = 0; l < NL; l++) {
      const mli_isa_cell *cell = &mli_isa_cells[k[l]];
      for (int j = 0; j < MLI_ISA_NTERM; j++) c[j][l] = cell->c[j];
      mid[l] = cell->h_mid;
    }
  }
  const VM_D d = h - mid;
  VM_D rho = c[0] + d * (c[1] + d * (c[2] + d * (c[3] + d * (c[4] + d * c[5]))));
  if (below) rho = mlv_select(~(VM_I)(h >= MLI_ISA_CELL_LO), mlv_isa_density_formula(h), rho);
  return rho;
}

#endif
