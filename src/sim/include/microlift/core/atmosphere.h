/* microlift/core/atmosphere.h: the standard atmosphere (part of microlift.h). */
#ifndef MICROLIFT_CORE_ATMOSPHERE_H
#define MICROLIFT_CORE_ATMOSPHERE_H

#ifdef __cplusplus
extern "C" {
#endif

/* ISA density (kg/m^3) at geopotential altitude h (m); rho(1000) = 1.11164. The troposphere
 * to 11 km, the isothermal 216.65 K layer above it (positive and finite at any height). */
double ml_isa_density(double h_m);

#ifdef __cplusplus
}
#endif

#endif
