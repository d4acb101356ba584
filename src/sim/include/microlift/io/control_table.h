/* microlift/io/control_table.h: control tables read from text (part of microlift.h). */
#ifndef MICROLIFT_IO_CONTROL_TABLE_H
#define MICROLIFT_IO_CONTROL_TABLE_H

#include "microlift/core/aircraft.h"
#include "microlift/core/control_law.h"
#include "microlift/core/spline_law.h"
#include "microlift/core/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A table of absolute deflections, linear in time, right-continuous where two rows share a
 * time, held beyond its ends. Loaded from CSV t_s,de_deg,da_deg,dr_deg. */
typedef struct ml_control_table {
  int n;
  double *t, *de, *da, *dr;
  struct ml_spline_law *spline; /* node form (see ml_spline_law): evaluated as that spline;
                                   t..dr then hold it sampled every 0.01 s, for readers */
} ml_control_table;
ml_status ml_control_table_load(ml_control_table *tab, const char *path, ml_error *err);

ml_status ml_control_table_parse(ml_control_table *tab, const char *text, const char *source,
                                 ml_error *err);

void ml_control_table_free(ml_control_table *tab);

ml_controls ml_control_table_at(const void *tab, double t_s);

/* The table's left limit at t (the value just before a jump at t). */
ml_controls ml_control_table_left(const void *tab, double t_s);

/* The control source that flies a table (right limits at stage 1, left at stage 4). */
ml_control_source ml_control_table_source(const ml_control_table *tab);

#ifdef __cplusplus
}
#endif

#endif
