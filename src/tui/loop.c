/* loop.c: the real-time loop. The simulation runs on its fixed step whatever the wall clock
 * does: wall time, scaled by the time scale, fills an accumulator that is emptied in whole
 * steps; a frame is drawn about frame_hz times a second; keys are taken between steps. */
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <time.h>

#include "tui.h"

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Draw the view into its cells. It costs what it costs: the steps below keep to the wall
 * clock whatever it takes (a slow frame only means fewer frames). Returns 0, or 1 when the
 * view cannot be drawn: then it is switched off and the status line says why. */
static int view_frame(tui_otw **view, tui_flight *f, tui_term *term, const tui_screen *sc) {
  int colours, utf8, cw, ch, mux;
  tui_term_view_caps(term, &colours, &utf8, &cw, &ch, &mux);
  tui_view_output out = (tui_view_output)f->view_output;
  if (out == TUI_OUT_AUTO && mux) out = TUI_OUT_SYMBOLS;
  if (!*view && !(*view = tui_otw_new(colours, utf8, out))) return 1;
  ml_error err;
  if (tui_otw_render(*view, f, sc->view_w, sc->view_h, cw, ch, &err) == ML_OK) return 0;
  f->view = TUI_VIEW_OFF;
  tui_flight_say(f, "%s", err.msg);
  return 1;
}

int tui_run(tui_flight *f, tui_term *term, double frame_hz) {
  tui_screen *sc = calloc(1, sizeof *sc);
  if (!sc) return 1;
  int rc = tui_flight_begin(f);
  const double frame = 1.0 / frame_hz;
  double last = now_s(), next_frame = last, acc = 0;
  int quit = 0, w = 0, h = 0;
  /* the out-the-window view: its track from the start (the ribbon is there when the view
   * is switched on later); OSMesa is loaded only when it is first drawn */
  tui_otw *view = NULL;
  {
    int colours, utf8, cw, ch, mux;
    tui_term_view_caps(term, &colours, &utf8, &cw, &ch, &mux);
    tui_view_output out = (tui_view_output)f->view_output;
    view = tui_otw_new(colours, utf8, out == TUI_OUT_AUTO && mux ? TUI_OUT_SYMBOLS : out);
  }
  while (!rc && !quit) {
    /* draw, then wait for keys until the next frame is due */
    tui_term_size(term, &w, &h);
    tui_draw(f, sc, w, h);
    if (sc->view_w > 0 && view_frame(&view, f, term, sc) != 0) tui_draw(f, sc, w, h);
    tui_term_present_view(term, sc, sc->view_w > 0 ? view : NULL);
    next_frame += frame;
    for (;;) {
      /* the keys that came are taken at every frame, also one late: a frame that costs more
       * than the frame period (a large sixel picture) only skips the wait. (Taking keys only
       * in the wait left a sixel view deaf to every key, and to the terminal going away.) */
      double wait = next_frame - now_s();
      char key[16];
      int k = tui_term_key(term, wait > 0 ? (int)ceil(wait * 1000.0) : 0, key);
      if (k < 0) {
        int sig = tui_term_signal(term);
        rc = 128 + sig;
        f->stop_why = sig == SIGHUP ? "the terminal went away" : "a signal";
        f->signalled = sig;
        break;
      }
      if (k == 0) break;
      tui_mouse_kind mk;
      int mx, my;
      if (!key[0] && tui_term_mouse(term, &mk, &mx, &my)) {
        /* a press grabs the stick only inside the CONTROLS box; cells are passed from the
         * box's corner, as key scripts give them */
        int bx, by, bw, bh;
        tui_controls_box(w, h, &bx, &by, &bw, &bh);
        int inside = mx >= bx && mx < bx + bw && my >= by && my < by + bh;
        if (mk != TUI_MOUSE_PRESS || inside) tui_flight_mouse(f, mk, mx - bx, my - by);
        continue;
      }
      if (tui_flight_key(f, key) & TUI_QUIT) {
        quit = 1;
        f->stop_why = "quit";
        break;
      }
      if ((rc = f->obs_status)) break;
    }
    double t = now_s();
    if (next_frame < t - frame) next_frame = t; /* late: do not try to catch up frames */
    double elapsed = fmin(t - last, 0.25);      /* a stall (suspend, debugger) drops time */
    last = t;
    if (rc || quit) break;
    int visible = w >= TUI_MIN_W && h >= TUI_MIN_H;
    if (!tui_flight_running(f) || !visible) {
      acc = 0;
      continue;
    }
    acc += elapsed * tui_flight_time_scale(f);
    while (acc >= f->ss.model->step_s && tui_flight_running(f) && !rc) {
      rc = tui_flight_step(f);
      tui_otw_follow(view, f);
      acc -= f->ss.model->step_s;
    }
  }
  tui_flight_finish(f);
  tui_otw_free(view);
  free(sc);
  return rc;
}
