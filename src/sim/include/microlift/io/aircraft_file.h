/* microlift/io/aircraft_file.h: reading an aircraft file (part of microlift.h). */
#ifndef MICROLIFT_IO_AIRCRAFT_FILE_H
#define MICROLIFT_IO_AIRCRAFT_FILE_H

#include "microlift/core/aircraft.h"
#include "microlift/core/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The built-in ASH-26E-like aircraft (assets/aircraft/ash26e.ini, compiled in). */
ml_status ml_aircraft_default(ml_aircraft *ac, ml_error *err);

/* The text of an aircraft file named source (its aero_table is read relative to source). */
ml_status ml_aircraft_parse(ml_aircraft *ac, const char *text, const char *source, ml_error *err);

/* An aircraft file (INI) or a built-in name ("ash26e"). */
ml_status ml_aircraft_load(ml_aircraft *ac, const char *name_or_path, ml_error *err);

/* Geometric estimate of M33 (paper Eq. 2): rho (pi/4) S c, at density rho. */
double ml_apparent_mass_estimate(const ml_aircraft *ac, double rho);

#ifdef __cplusplus
}
#endif

#endif
