/* bench_view.c: the out-the-window view's cost a frame, without the terminal: drawing the
 * scene (OSMesa) and turning it into cells, full screen at 120x40 and 200x60 (view 120x38
 * and 200x58 cells), both cameras, 256 colours, block symbols; wall and CPU time (all
 * threads) per frame and what that is at 30 Hz. The cells are made two ways: view.c's half
 * blocks (what the TUI uses) and libchafa's symbol fitter (the same picture; what the first
 * version of the view used). The curses output on top is in bench/tui_cpu.sh (VIEW full).
 *   ./build/bench/bench_view */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "bench_clock.h"
#include "tui.h"

static double cpu_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(void) {
  tui_flight *f = calloc(1, sizeof *f);
  ml_error err;
  if (!f || tui_flight_open(f, ML_DEFAULT_SCENARIO, NULL, 0, &err) != ML_OK) {
    fprintf(stderr, "bench_view: cannot open the flight\n");
    return 1;
  }
  static const int sizes[2][2] = {{120, 38}, {200, 58}};
  for (int fit = 0; fit < 2; fit++)
    for (int cam = 0; cam < 2; cam++)
      for (int k = 0; k < 2; k++) {
        tui_otw *o = tui_otw_new(256, 1, TUI_OUT_SYMBOLS);
        tui_otw_fit_with_chafa(o, fit);
        f->view_camera = cam;
        int n = 0;
        double wall = 0, cpu = 0;
        for (int i = 0; i < 160; i++) {
          for (int j = 0; j < 7 && !f->ss.ended; j++) {
            tui_flight_step(f);
            tui_otw_follow(o, f);
          }
          if (f->ss.ended) tui_flight_act(f, TUI_ACT_RESTART);
          double a = now_s(), c = cpu_s();
          if (tui_otw_render(o, f, sizes[k][0], sizes[k][1], 0, 0, &err) != ML_OK) {
            fprintf(stderr, "bench_view: %s\n", err.msg);
            return 1;
          }
          if (i >= 10) { /* the first frames make the scene and the context */
            wall += now_s() - a, cpu += cpu_s() - c;
            n++;
          }
        }
        printf(
            "view %3dx%-3d %-7s %-11s %5.2f ms wall, %5.2f ms CPU a frame = %4.1f %% of a core at "
            "30 Hz\n",
            sizes[k][0], sizes[k][1], cam ? "chase" : "cockpit", fit ? "chafa fit" : "half blocks",
            1e3 * wall / n, 1e3 * cpu / n, 100 * 30 * cpu / n);
        tui_otw_free(o);
      }
  tui_flight_close(f);
  free(f);
  return 0;
}
