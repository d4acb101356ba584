/* hud.c: where the out-the-window view goes on the screen, and the one-line HUD of the full
 * screen view. Screen model only (the picture itself is view.c's, the cells curses.c's). */
#include <math.h>
#include <string.h>

#include "tui.h"

int tui_view_output_parse(const char *name) {
  static const char *const names[] = {"auto", "symbols", "sixel", "kitty"};
  for (int i = 0; i < 4; i++)
    if (strcmp(name, names[i]) == 0) return i;
  return -1;
}

static const char *camera_name(const tui_flight *f) { return f->view_camera ? "chase" : "cockpit"; }

/* the HUD: what a pilot reads without looking down, in one line */
static void hud_line(const tui_flight *f, tui_screen *sc, int y) {
  const ml_derived *d = &f->ss.d;
  /* microlift vario: the climb rate the microlift force's power gives, P_m / (m g) */
  double ml_vario = d->P_microlift / (f->ss.model->ac.mass_kg * ML_G0);
  char buf[160];
  int n = snprintf(buf, sizeof buf,
                   " V %5.1f m/s  h %6.1f m  vario %+5.2f m/s  ML vario %+5.2f m/s"
                   "  C_Lm %+6.3f ",
                   d->V, d->h, d->vario, ml_vario, d->CLm);
  tui_screen_fill(sc, 0, y, sc->w, 1, ' ', TUI_R_HILITE);
  tui_screen_text(sc, 0, y, sc->w, TUI_R_HILITE | TUI_BOLD, buf);
  /* the latest message (e.g. what the view needs), as the warnings line shows it */
  if (f->message[0] && f->ss.s.t - f->message_t <= 4.0 && f->ss.s.t >= f->message_t &&
      n + 2 < sc->w)
    tui_screen_text(sc, n + 1, y, sc->w - n - 1, TUI_R_TITLE, f->message);
  else if (n + 30 < sc->w)
    tui_screen_printf(sc, sc->w - 27, y, 27, TUI_R_HILITE, "%s  v view  V camera ", camera_name(f));
}

void tui_view_layout(const tui_flight *f, tui_screen *sc, int px, int py, int pw, int ph) {
  if (f->view == TUI_VIEW_FULL) {
    /* status line on top (drawn by the caller), the view, the HUD on the last line */
    sc->view_x = 0, sc->view_y = 1, sc->view_w = sc->w, sc->view_h = sc->h - 2;
    hud_line(f, sc, sc->h - 1);
    return;
  }
  char title[48];
  snprintf(title, sizeof title, "VIEW %s  (v: full, V: camera)", camera_name(f));
  tui_screen_box(sc, px, py, pw, ph, title);
  tui_screen_fill(sc, px + 1, py + 1, pw - 2, ph - 2, ' ', TUI_R_NORMAL);
  sc->view_x = px + 1, sc->view_y = py + 1, sc->view_w = pw - 2, sc->view_h = ph - 2;
}
