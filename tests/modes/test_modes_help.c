/* The flying-qualities part of the TUI's help overlay (src/tui/modes_help.c). */
#include <stdlib.h>

#include "modes_help.h"
#include "test.h"

/* At the default scenario's speed the overlay names the speed and altitude the pilot starts
 * at and the two growing modes, every line fits the help box, and a short terminal gets the
 * first lines and a pointer to `microlift modes` instead of text cut mid-way. A failure means
 * the help would describe another speed than the one flown, or spill out of its box. */
TEST(help_overlay_modes_text) {
  ml_model *m = malloc(sizeof *m);
  ml_error err;
  ENSURE(m && ml_model_load(m, ML_DEFAULT_SCENARIO, NULL, 0, &err) == ML_OK);
  tui_modes_text t;
  tui_modes_help_text(m, ML_DEFAULT_SCENARIO, TUI_MODES_MAX_LINES, &t);
  ENSURE(t.n_lines >= 6);
  char head[96];
  snprintf(head, sizeof head, "at %.3g m/s, h = %.0f m", m->init.V_mps, m->init.h_m);
  ENSURE(strstr(t.line[0], head));
  int phugoid = 0, spiral = 0;
  for (int i = 0; i < t.n_lines; i++) {
    ENSURE(strlen(t.line[i]) <= TUI_MODES_COLS);
    phugoid |= strstr(t.line[i], "Phugoid") && strstr(t.line[i], "grows");
    spiral |= strstr(t.line[i], "Spiral") && strstr(t.line[i], "steepens");
  }
  ENSURE(phugoid && spiral);
  tui_modes_help_text(m, ML_DEFAULT_SCENARIO, 3, &t);
  ENSURE(t.n_lines == 3);
  ENSURE(strstr(t.line[0], head));
  ENSURE(strcmp(t.line[2], "(more: microlift modes " ML_DEFAULT_SCENARIO ")") == 0);
  tui_modes_help_text(m, ML_DEFAULT_SCENARIO, 0, &t);
  ENSURE(t.n_lines == 0);
  free(m);
}
