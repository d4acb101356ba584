/* bench_audio: what the audio vario costs and how late it sounds.
 *
 *   1. the synthesizer alone: CPU for a simulated second of tone (readings changing every
 *      5 ms step), and the share of a core that is in real time;
 *   2. with a sound server (PULSE_SERVER, or the session's; bench/audio_bench.sh starts a
 *      private one): a flight stepped against the wall clock as the terminal loop does it
 *      (frames at 30 Hz, the steps due in each), its tone played live. After each frame's
 *      steps the newest sample's latency is the loop's lag behind the wall clock plus the
 *      samples queued for the writer thread plus the server's own latency (what
 *      pa_simple_get_latency reports): a vario change in that step sounds that much later.
 *      The process's CPU over the same flight without the player gives what the live tone
 *      adds (writer thread and libpulse's own thread included; the server's is its own). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_clock.h"
#include "tui.h"

static double process_cpu_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void bench_synth(void) {
  mla_params p = mla_default_params();
  mla_synth s;
  mla_synth_init(&s, &p);
  static int16_t buf[4096];
  const double dur = 600.0, step = 0.005;
  double c0 = thread_cpu_s();
  for (long k = 1; k <= (long)(dur / step); k++) {
    double t = (double)k * step, v = 6.0 * sin(0.3 * t);
    mla_reading r = {v, v + 0.8, 0.2 * sin(2.0 * t)};
    mla_synth_set(&s, t, &r);
    while (mla_synth_render(&s, t, buf, 4096) > 0) {
    }
  }
  double cpu = thread_cpu_s() - c0;
  printf("synthesizer: %.1f us CPU a simulated second at %d Hz (%.3f %% of a core in real "
         "time), %ld pips\n",
         1e6 * cpu / dur, p.rate_hz, 100.0 * cpu / dur, s.pips);
}

typedef struct probe {
  mla_player *player;
  double *lat;
  int n, cap;
  double wall0;
} probe;

static int push(void *ctx, const tui_flight *f, const int16_t *x, size_t n) {
  (void)f;
  probe *pr = ctx;
  if (pr->player) mla_player_push(pr->player, x, n);
  return 0;
}

/* the flight in real time for dur s; latency samples into pr (with a player); CPU seconds */
static double fly_real_time(probe *pr, double dur) {
  static const char *const sets[] = {"wind step.start_m=-100", "wind step.amplitude_mps=-3"};
  tui_flight *f = calloc(1, sizeof *f);
  ml_error err;
  if (!f || tui_flight_open(f, "sharp-gust", sets, 2, &err) != ML_OK) {
    fprintf(stderr, "bench_audio: %s\n", f ? err.msg : "out of memory");
    exit(1);
  }
  f->ss.owned->duration_s = dur + 1;
  mla_params p = mla_default_params();
  tui_tone *tone = calloc(1, sizeof *tone);
  tui_tone_init(tone, &p, push, pr);
  tui_flight_observe(f, tui_tone_observer(tone));
  f->audio = 1;
  tui_flight_begin(f);
  double c0 = process_cpu_s(), w0 = now_s(), last = w0, acc = 0;
  const double frame = 1.0 / 30;
  for (double next = w0 + frame; now_s() - w0 < dur; next += frame) {
    double wait = next - now_s();
    if (wait > 0) nanosleep(&(struct timespec){0, (long)(wait * 1e9)}, NULL);
    double t = now_s();
    acc += t - last;
    last = t;
    while (acc >= f->ss.model->step_s) {
      tui_flight_step(f);
      acc -= f->ss.model->step_s;
    }
    if (pr->player && t - w0 > 1.0 && pr->n < pr->cap) { /* after a second of settling */
      size_t queued;
      long long server_us;
      mla_player_latency(pr->player, &queued, &server_us);
      double lag = (now_s() - w0) - f->ss.s.t;
      if (server_us >= 0)
        pr->lat[pr->n++] = lag + (double)queued / p.rate_hz + (double)server_us * 1e-6;
    }
  }
  double cpu = process_cpu_s() - c0;
  tui_flight_finish(f);
  tui_flight_close(f);
  free(f);
  free(tone);
  return cpu;
}

static int cmp_d(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int main(int argc, char **argv) {
  double dur = argc > 1 ? atof(argv[1]) : 10.0;
  ml_init();
  bench_synth();
  ml_error err;
  probe pr = {.cap = 100000};
  pr.lat = calloc((size_t)pr.cap, sizeof *pr.lat);
  mla_params p = mla_default_params();
  if (!(pr.player = mla_player_open(p.rate_hz, &err))) {
    printf("live tone: not measured: %s (bash bench/audio_bench.sh starts a server)\n", err.msg);
    free(pr.lat);
    return 0;
  }
  double cpu_on = fly_real_time(&pr, dur);
  mla_player_close(pr.player);
  pr.player = NULL;
  double cpu_off = fly_real_time(&pr, dur);
  qsort(pr.lat, (size_t)pr.n, sizeof *pr.lat, cmp_d);
  if (pr.n > 0)
    printf("live tone: latency from a vario change to its sound over %d frames: median %.1f ms, "
           "95 %% %.1f ms, max %.1f ms\n",
           pr.n, 1e3 * pr.lat[pr.n / 2], 1e3 * pr.lat[pr.n * 95 / 100], 1e3 * pr.lat[pr.n - 1]);
  printf("CPU of the flight in real time (%.0f s): %.2f %% of a core with the live tone, %.2f %% "
         "without: the tone adds %.2f %%\n",
         dur, 100 * cpu_on / dur, 100 * cpu_off / dur, 100 * (cpu_on - cpu_off) / dur);
  free(pr.lat);
  return 0;
}
