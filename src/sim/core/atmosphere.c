/* atmosphere.c: the ISA troposphere, and above its top the isothermal lower stratosphere. */
#include <math.h>

#include "microlift/core/atmosphere.h"
#include "microlift/core/status.h"

double ml_isa_density(double h_m) {
  /* ISA sea level and lapse rate; h is geopotential altitude (docs/model.md section 4). */
  const double T0 = 288.15, p0 = 101325.0, lapse = 0.0065, R = 287.05287;
  const double h_top = 11000.0; /* the tropopause */
  if (!(h_m > h_top)) {
    double T = T0 - lapse * h_m;
    double p = p0 * pow(T / T0, ML_G0 / (lapse * R));
    return p / (R * T);
  }
  /* Above it the temperature stays at T(11 km) = 216.65 K, where the lapse formula would go on
   * to T <= 0 at 44.3 km (a negative base in pow: a NaN density): the pressure decays
   * exponentially instead. The ISA warms again above 20 km; the isothermal layer is held up
   * there, a guard for a state that climbs off the scale rather than a model of it. */
  double T = T0 - lapse * h_top;
  double p_top = p0 * pow(T / T0, ML_G0 / (lapse * R));
  double p = p_top * exp(-ML_G0 * (h_m - h_top) / (R * T));
  return p / (R * T);
}
