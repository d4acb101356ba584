/* bench_step.c: simulation speed on one core.
 *   steps per second of the full model (ml_step: RK4, aero spline, all wind fields,
 *   apparent mass, microlift, energy budget), and the real-time factor at 200 Hz with and
 *   without trajectory CSV output (a row every 0.05 s, with ml_derive, to a file); and a
 *   steadier figure for comparing builds on a loaded machine, the best of many short runs.
 *   --batch: also the steps per second of flights stepped together (ml_step_batch) and
 *   their ratio to the single flight's, all on this one thread, and the same steadier
 *   figure of the batch (and its ratio to the single flight's).
 * usage: bench_step [--batch] [SCENARIO] [SECONDS_OF_SIMULATED_TIME]
 *   (defaults gust-practice, 2000) */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_clock.h"
#include "bench_model.h"
#include "microlift.h"

/* The scenario's initial state, or the run ended with its message */
static ml_state initial_state(const ml_model *m) {
  ml_state s;
  ml_error err;
  if (ml_state_init(m, &s, &err) != ML_OK) {
    fprintf(stderr, "%s\n", err.msg);
    exit(1);
  }
  return s;
}

/* Run for sim_s simulated seconds, restarting the flight on ground contact; returns wall s
 * (and the thread's CPU seconds in *cpu). */
static double run(const ml_model *m, double sim_s, FILE *csv, long *steps_out, double *cpu) {
  ml_state s0 = initial_state(m), s = s0;
  long n = (long)(sim_s / m->step_s), every = (long)(0.05 / m->step_s + 0.5);
  ml_derived d;
  double t0 = now_s(), c0 = thread_cpu_s();
  for (long k = 1; k <= n; k++) {
    if (ml_step(m, &s, NULL) != ML_STEP_OK) s = s0;
    if (csv && k % every == 0) {
      ml_derive(m, &s, &d);
      ml_csv_row(csv, m, &s, &d);
    }
  }
  double wall = now_s() - t0;
  if (cpu) *cpu = thread_cpu_s() - c0;
  *steps_out = n;
  return wall;
}

/* The steadier figure: the best of `runs` short runs of `steps` steps each, by the thread's
 * CPU time, in ns a step. On a shared machine a long run's rate moves with the others' load
 * (by up to a fifth); the quickest of many short runs is the one least disturbed, so two
 * builds compared by it differ by their code. */
static double best_step_ns(const ml_model *m, int runs, long steps) {
  ml_state s0 = initial_state(m), s = s0;
  double best = 1e30;
  for (int r = 0; r < runs; r++) {
    double c0 = thread_cpu_s();
    for (long k = 0; k < steps; k++)
      if (ml_step(m, &s, NULL) != ML_STEP_OK) s = s0;
    double c = thread_cpu_s() - c0;
    if (c < best) best = c;
  }
  return best / (double)steps * 1e9;
}

enum { BATCH_FLIGHTS = 2 * ML_BATCH_LANES };

/* BATCH_FLIGHTS flights started a metre apart, each restarted at its start where it ends */
typedef struct {
  ml_state s0[BATCH_FLIGHTS], s[BATCH_FLIGHTS];
  ml_state *ps[BATCH_FLIGHTS];
  ml_step_result res[BATCH_FLIGHTS];
} batch_flights;

static void batch_start(const ml_model *m, batch_flights *b) {
  for (int i = 0; i < BATCH_FLIGHTS; i++) {
    b->s0[i] = initial_state(m);
    b->s0[i].x.r[0] += (double)i;
    b->s[i] = b->s0[i];
    b->ps[i] = &b->s[i];
  }
}

/* n steps of all the flights together by ml_step_batch */
static void batch_steps(const ml_model *m, batch_flights *b, long n) {
  for (long k = 0; k < n; k++) {
    ml_step_batch(m, BATCH_FLIGHTS, b->ps, NULL, b->res);
    for (int i = 0; i < BATCH_FLIGHTS; i++)
      if (b->res[i] != ML_STEP_OK) b->s[i] = b->s0[i];
  }
}

/* The flights for sim_s simulated seconds each; returns wall s, *cpu the thread's CPU s,
 * *steps_out the steps of all flights. */
static double run_batch(const ml_model *m, double sim_s, long *steps_out, double *cpu) {
  static batch_flights b;
  batch_start(m, &b);
  long n = (long)(sim_s / m->step_s);
  double t0 = now_s(), c0 = thread_cpu_s();
  batch_steps(m, &b, n);
  double wall = now_s() - t0;
  *cpu = thread_cpu_s() - c0;
  *steps_out = n * BATCH_FLIGHTS;
  return wall;
}

/* The batch's steadier figure, as best_step_ns's: the best of `runs` short runs of `steps`
 * steps of all BATCH_FLIGHTS flights each, by the thread's CPU time, in ns a flight's step.
 * With best_step_ns's runs and steps each flight flies what that single flight flew (a run
 * carries on from the last): a batch flying a sixteenth of it compared the gust bands alone
 * with the whole scenario (3.2 x against 2.6 x on gust-practice). */
static double best_batch_ns(const ml_model *m, int runs, long steps) {
  static batch_flights b;
  batch_start(m, &b);
  double best = 1e30;
  for (int r = 0; r < runs; r++) {
    double c0 = thread_cpu_s();
    batch_steps(m, &b, steps);
    double c = thread_cpu_s() - c0;
    if (c < best) best = c;
  }
  return best / (double)(steps * BATCH_FLIGHTS) * 1e9;
}

/* --batch: the batched steps per second beside the single flight's. Each batched flight flies
 * what the single flight flew (sim_s, restarted at the ground the same way): with a sixteenth
 * of it each, the batch flew only the scenario's first part (on gust-practice, 125 s of 300:
 * the bands, not the spiral beyond the data or the thermal), and the ratio compared different
 * flights (3.2x over 2000 s, 4.0x over 1000 s). */
static void report_batch(const ml_model *m, double sim_s, double single_wall, double single_cpu,
                         long single_n, double single_ns) {
  long n;
  double best = 1e30, best_cpu = 1e30, c;
  run_batch(m, 10.0, &n, &c); /* warm up */
  for (int r = 0; r < 3; r++) {
    double w = run_batch(m, sim_s, &n, &c);
    if (w < best) best = w;
    if (c < best_cpu) best_cpu = c;
  }
  double rate = (double)n / best, rate_cpu = (double)n / best_cpu;
  printf("batched, %d flights in groups of %d: %.3f M steps per second (per CPU second: %.3f M)\n",
         BATCH_FLIGHTS, ml_step_batch_lanes(), rate / 1e6, rate_cpu / 1e6);
  printf("batched against single flight: %.2f x (per CPU second: %.2f x)\n",
         rate / ((double)single_n / single_wall), rate_cpu / ((double)single_n / single_cpu));
  const double ns = best_batch_ns(m, 15, 100000);
  printf("steadier, batched: best of 15 runs of %d x 100000 steps by CPU time: %.1f ns a "
         "flight's step, %.2f x the single flight's steadier figure\n",
         BATCH_FLIGHTS, ns, single_ns / ns);
}

int main(int argc, char **argv) {
  ml_init();
  int batch = argc > 1 && strcmp(argv[1], "--batch") == 0;
  if (batch) {
    argc--;
    argv++;
  }
  const char *name = argc > 1 ? argv[1] : "gust-practice";
  double sim_s = argc > 2 ? atof(argv[2]) : 2000.0;
  static ml_model m;
  bench_model(&m, name);
  long n;
  run(&m, 50.0, NULL, &n, NULL); /* warm up */
  double best = 1e30, best_cpu = 1e30;
  for (int r = 0; r < 3; r++) {
    double c, w = run(&m, sim_s, NULL, &n, &c);
    if (w < best) best = w;
    if (c < best_cpu) best_cpu = c;
  }
  printf("scenario %s, %d wind fields, step %.4f s (%.0f Hz), %ld steps per run\n", name, m.n_wind,
         m.step_s, 1.0 / m.step_s, n);
  printf("steps per second (one core, best of 3): %.3f M (per CPU second: %.3f M)\n",
         (double)n / best / 1e6, (double)n / best_cpu / 1e6);
  printf("real-time factor at %.0f Hz, no output: %.0f x\n", 1.0 / m.step_s, sim_s / best);
  const double ns = best_step_ns(&m, 15, 100000);
  printf("steadier: best of 15 runs of 100000 steps by CPU time: %.1f ns a step (%.3f M steps "
         "per CPU second)\n",
         ns, 1e3 / ns);
  if (batch) report_batch(&m, sim_s, best, best_cpu, n, ns);
  char path[] = "/tmp/microlift-bench-XXXXXX";
  int fd = mkstemp(path);
  FILE *f = fd >= 0 ? fdopen(fd, "w") : NULL;
  if (!f) {
    fprintf(stderr, "cannot open a temporary file\n");
    return 1;
  }
  ml_csv_header(f, &m);
  double wc = run(&m, sim_s, f, &n, NULL);
  long bytes = ftell(f);
  fclose(f);
  remove(path);
  printf("real-time factor at %.0f Hz, CSV every 0.05 s: %.0f x (%.1f MB written)\n",
         1.0 / m.step_s, sim_s / wc, (double)bytes / 1e6);
  return 0;
}
