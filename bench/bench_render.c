/* bench_render.c: PNG frames per second end to end: simulate, build the scene, draw it with
 * OSMesa, encode and write the PNG (on the writer thread), at 640x360 and 1280x720; and the
 * share of each stage measured alone; without anti-aliasing and with --aa 2. Targets on a
 * 2-core machine: >= 100 fps at 640x360,
 * >= 45 fps at 1280x720.
 * usage: bench_render [SCENARIO] [FRAMES] [DIR]   (defaults paper-case2, 300, a temporary folder
 *        that is removed afterwards) */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "bench_clock.h"
#include "mlrender.h"

static double cpu_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void clear_dir(const char *dir) {
  DIR *d = opendir(dir);
  if (!d) return;
  struct dirent *e;
  while ((e = readdir(d))) {
    if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) continue;
    char p[1400];
    snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
    remove(p);
  }
  closedir(d);
}

/* Record n_frames at 30 fps of the scenario flown with its trimmed controls held (the flight
 * restarts on ground contact). Returns the wall time, s. */
static double record(const ml_model *m, int w, int h, int aa, long n_frames, const char *dir,
                     double *cpu) {
  mlr_recorder_opts o = mlr_recorder_default_opts();
  o.dir = dir;
  o.view.width = w;
  o.view.height = h;
  o.view.aa = aa;
  o.overview = 0;
  ml_error err;
  ml_state s0, s;
  ml_derived d;
  if (ml_state_init(m, &s0, &err) != ML_OK) {
    fprintf(stderr, "bench_render: %s\n", err.msg);
    exit(1);
  }
  double t0 = now_s(), c0 = cpu_s();
  mlr_recorder *rec = mlr_recorder_open(m, &o, &err);
  if (!rec) {
    fprintf(stderr, "bench_render: %s\n", err.msg);
    exit(1);
  }
  s = s0;
  ml_derive(m, &s, &d);
  while (mlr_recorder_frames(rec) < n_frames) {
    mlv_pose p;
    mlv_pose_of(&p, &s, &d);
    if (mlr_recorder_step(rec, &p, &err) != ML_OK) {
      fprintf(stderr, "bench_render: %s\n", err.msg);
      exit(1);
    }
    if (ml_step(m, &s, NULL) != ML_STEP_OK) {
      double t = s.t;
      s = s0;
      s.t = t; /* keep simulated time running for the frame clock */
    }
    ml_derive(m, &s, &d);
  }
  if (mlr_recorder_close(rec, &err) != ML_OK) {
    fprintf(stderr, "bench_render: %s\n", err.msg);
    exit(1);
  }
  *cpu = cpu_s() - c0;
  return now_s() - t0;
}

/* the stages alone, per frame, ms: scene build, draw (OSMesa), PNG encode + write */
static void stages(const ml_model *m, int w, int h, int aa, int n, const char *dir, double ms[3]) {
  ml_error err;
  mlv_options vo = mlv_default_options();
  vo.width = w;
  vo.height = h;
  vo.aa = aa;
  mlv_scene *sc = mlv_scene_new(m, &vo, &err);
  mlr_context *ctx = mlr_context_new(w, h, &err);
  unsigned char *buf = malloc((size_t)w * (size_t)h * 4);
  if (!sc || !ctx || !buf) {
    fprintf(stderr, "bench_render: %s\n", err.msg);
    exit(1);
  }
  ml_state s;
  ml_derived d;
  mlv_pose p;
  ml_state_init(m, &s, &err);
  mlv_track tr = {0, 0, NULL, 0.049};
  for (int k = 0; k < 600; k++) { /* three seconds of track */
    ml_step(m, &s, NULL);
    ml_derive(m, &s, &d);
    mlv_pose_of(&p, &s, &d);
    mlv_track_add(&tr, &p);
  }
  char path[1200];
  snprintf(path, sizeof path, "%s/stage.png", dir);
  double t_build = 0, t_draw = 0, t_png = 0;
  for (int k = 0; k < 5; k++) { /* warm-up: llvmpipe compiles its shaders on first use */
    mlv_scene_build(sc, &p, &tr);
    mlr_render(ctx, sc, buf, &err);
  }
  for (int k = 0; k < n; k++) {
    double a = now_s();
    mlv_scene_build(sc, &p, &tr);
    double b = now_s();
    mlr_render(ctx, sc, buf, &err);
    double c = now_s();
    mlr_png_write(path, buf, w, h, 1, &err);
    double e = now_s();
    t_build += b - a, t_draw += c - b, t_png += e - c;
  }
  remove(path);
  ms[0] = 1e3 * t_build / n, ms[1] = 1e3 * t_draw / n, ms[2] = 1e3 * t_png / n;
  mlv_track_free(&tr);
  free(buf);
  mlr_context_free(ctx);
  mlv_scene_free(sc);
}

int main(int argc, char **argv) {
  ml_init();
  const char *scenario = argc > 1 ? argv[1] : "paper-case2";
  long n = argc > 2 ? atol(argv[2]) : 300;
  char dir[1024];
  int own_dir = argc <= 3;
  if (own_dir) {
    snprintf(dir, sizeof dir, "/tmp/microlift-bench-render-XXXXXX");
    if (!mkdtemp(dir)) {
      perror("bench_render: mkdtemp");
      return 1;
    }
  } else {
    snprintf(dir, sizeof dir, "%s", argv[3]);
  }
  ml_model *m = malloc(sizeof *m);
  ml_error err;
  if (!m || ml_model_load(m, scenario, NULL, 0, &err) != ML_OK) {
    fprintf(stderr, "bench_render: %s\n", m ? err.msg : "out of memory");
    return 1;
  }
  double load = -1;
  FILE *la = fopen("/proc/loadavg", "r");
  if (la) {
    if (fscanf(la, "%lf", &load) != 1) load = -1;
    fclose(la);
  }
  printf("bench_render: scenario %s, %ld frames at 30 fps of simulated time, %ld cores, "
         "load average %.2f before the run\n",
         scenario, n, sysconf(_SC_NPROCESSORS_ONLN), load);
  static const int sizes[2][2] = {{640, 360}, {1280, 720}};
  static const double target[2] = {100, 45};
  /* without anti-aliasing, then with --aa 2 (what a user who asks for it gets) */
  for (int aa = 1; aa <= 2; aa++)
    for (int i = 0; i < 2; i++) {
      int w = sizes[i][0], h = sizes[i][1];
      double ms[3];
      stages(m, w, h, aa, 20, dir, ms);
      double cpu, wall = record(m, w, h, aa, n, dir, &cpu);
      printf("  %4dx%-4d aa %d  %6.1f frames/s end to end (target >= %.0f); CPU %.1f ms a "
             "frame, all threads; alone: scene %.2f ms, draw %.2f ms, PNG %.2f ms\n",
             w, h, aa, (double)n / wall, target[i], 1e3 * cpu / (double)n, ms[0], ms[1], ms[2]);
      clear_dir(dir);
    }
  if (own_dir) rmdir(dir);
  free(m);
  return 0;
}
