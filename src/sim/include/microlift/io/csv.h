/* microlift/io/csv.h: the trajectory CSV (part of microlift.h). */
#ifndef MICROLIFT_IO_CSV_H
#define MICROLIFT_IO_CSV_H

#include "microlift/core/derived.h"
#include "microlift/core/model.h"
#include "microlift/core/state.h"
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The trajectory CSV: a comment line (# microlift trajectory: scenario, apparent-mass model,
 * M33, step), the header row, and one row per call of ml_csv_row. */
void ml_csv_header(FILE *f, const ml_model *m);
void ml_csv_row(FILE *f, const ml_model *m, const ml_state *s, const ml_derived *d);

#ifdef __cplusplus
}
#endif

#endif
