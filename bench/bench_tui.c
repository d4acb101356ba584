/* bench_tui.c: the terminal flight's frame time: laying out and drawing the screen model
 * (tui_draw) at 80x24 and 200x60 while the flight goes on, and the simulation's share of a 30 Hz
 * frame (6.7 steps of 5 ms at 1x). The curses output itself is measured by bench/tui_cpu.sh.
 *   ./build/bench/bench_tui */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "bench_clock.h"
#include "tui.h"

int main(void) {
  ml_init();
  tui_flight *f = calloc(1, sizeof *f);
  tui_screen *sc = calloc(1, sizeof *sc);
  ml_error err;
  if (!f || !sc || tui_flight_open(f, ML_DEFAULT_SCENARIO, NULL, 0, &err) != ML_OK) {
    fprintf(stderr, "bench_tui: cannot open the flight\n");
    return 1;
  }
  for (int i = 0; i < 4000; i++) tui_flight_step(f); /* 20 s in: a track to draw */
  const int sizes[2][2] = {{80, 24}, {200, 60}};
  for (int k = 0; k < 2; k++) {
    /* as in flight at 1x: about 6.7 steps between frames, so the aircraft moves on the map
     * and the map's shading is recomputed whenever it crosses a cell */
    int n = 0;
    double spent = 0, t0 = now_s();
    do {
      for (int i = 0; i < 7 && !f->ss.ended; i++) tui_flight_step(f);
      if (f->ss.ended) tui_flight_act(f, TUI_ACT_RESTART);
      double a = now_s();
      tui_draw(f, sc, sizes[k][0], sizes[k][1]);
      spent += now_s() - a;
      n++;
    } while (now_s() - t0 < 1.0);
    double us = 1e6 * spent / n;
    printf("draw %3dx%-3d  %8.1f us a frame  (%.2f %% of a core at 30 Hz)\n", sizes[k][0],
           sizes[k][1], us, 100.0 * us * 30 / 1e6);
  }
  int n = 0;
  double t0 = now_s(), t1;
  do {
    for (int i = 0; i < 200 && !f->ss.ended; i++) tui_flight_step(f);
    n += 200;
    if (f->ss.ended) tui_flight_act(f, TUI_ACT_RESTART);
    t1 = now_s();
  } while (t1 - t0 < 1.0);
  double us = 1e6 * (t1 - t0) / n;
  printf("flight step   %8.2f us a step   (%.2f %% of a core at 1x, 200 steps/s)\n", us,
         100.0 * us * 200 / 1e6);
  tui_flight_close(f);
  free(f);
  free(sc);
  return 0;
}
