/* plot.h (app): what the analyses' commands share: value lists for sweeps, and writing a
 * figure (the figure library itself is src/plot/plot.h, included here). */
#ifndef MICROLIFT_APP_PLOT_H
#define MICROLIFT_APP_PLOT_H

#include "../plot/plot.h"
#include "app.h"

/* A list of values from "a,b,c", "start:stop:step" (stop included when the steps land on it
 * to within 1e-9 of a step) or a single number. */
typedef struct app_values {
  int n;
  double *v;
} app_values;

enum { APP_VALUES_MAX = 100000 };

/* Parse text for option opt; every value must lie in [lo, hi]. Returns 0, or 2 after a
 * message (malformed, step 0, a step that walks away from stop, out of range, too many). */
int app_parse_values(const char *cmd, const char *opt, const char *text, double lo, double hi,
                     app_values *out);
void app_values_free(app_values *v);

/* Write fig to path; prints the error and returns 1 on failure, else 0. */
int app_write_plot(const char *cmd, const mlp_figure *fig, const char *path);

#endif
