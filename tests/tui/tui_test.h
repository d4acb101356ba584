/* tui_test.h: what the terminal flight's tests share. */
#ifndef MICROLIFT_TUI_TEST_H
#define MICROLIFT_TUI_TEST_H

#include <math.h>
#include <stdlib.h>

#include "test.h"
#include "tui.h"

#define R2D (180.0 / M_PI)

/* Open scenario with the override set (NULL: none), the duration cut to duration_s (if > 0);
 * NULL after a message. */
static inline tui_flight *open_flight_with(const char *scenario, const char *set,
                                           double duration_s) {
  tui_flight *f = calloc(1, sizeof *f);
  ml_error err;
  const char *sets[1] = {set};
  if (!f || tui_flight_open(f, scenario, sets, set ? 1 : 0, &err) != ML_OK) {
    fprintf(stderr, "open %s: %s\n", scenario, f ? err.msg : "out of memory");
    free(f);
    return NULL;
  }
  if (duration_s > 0) f->ss.owned->duration_s = duration_s;
  return f;
}

static inline tui_flight *open_flight(const char *scenario, double duration_s) {
  return open_flight_with(scenario, NULL, duration_s);
}

/* Close and free a flight of open_flight (NULL: nothing). */
static inline void close_flight(tui_flight *f) {
  if (!f) return;
  tui_flight_close(f);
  free(f);
}

#endif
