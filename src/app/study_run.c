/* study_run.c: the points of a study (or of one shard of it) on a pool of threads. Each
 * finished point is written at once to DIR/points/NNNNNN.csv (temporary name, then rename),
 * and results.csv is rebuilt from the rows (same way), so a kill loses at most the points
 * that were running; a second run of the same study over DIR skips the points whose files
 * name this study's hash and the point's parameters. */
#include <dirent.h>
#include <errno.h>
#include <pthread.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "app.h"
#include "study.h"

static void point_path(const char *dir, long p, char *buf, size_t len) {
  snprintf(buf, len, "%s/points/%06ld.csv", dir, p);
}

int study_write_point(const study_def *d, const char *dir, long p, const char *csv) {
  char path[1200], key[1024];
  point_path(dir, p, path, sizeof path);
  study_point_key(d, p, key, sizeof key);
  ml_outfile out;
  ml_error err;
  if (ml_outfile_open(&out, path, &err) != ML_OK) return app_report("study", ML_ERUNTIME, &err);
  fprintf(out.f, "# study %s %016llx\n# point %ld %s\n%s\n", d->name, (unsigned long long)d->hash,
          p, key, csv);
  return app_report("study", ml_outfile_commit(&out, &err), &err);
}

/* the row of point p from its file, if the file is whole and of this study and point */
static char *read_point(const study_def *d, const char *dir, long p) {
  char path[1200], key[1024], want[1200], line[8192];
  point_path(dir, p, path, sizeof path);
  FILE *f = fopen(path, "r");
  if (!f) return NULL;
  char *row = NULL;
  snprintf(want, sizeof want, "# study %s %016llx\n", d->name, (unsigned long long)d->hash);
  if (fgets(line, sizeof line, f) && strcmp(line, want) == 0) {
    study_point_key(d, p, key, sizeof key);
    snprintf(want, sizeof want, "# point %ld %s\n", p, key);
    if (fgets(line, sizeof line, f) && strcmp(line, want) == 0 && fgets(line, sizeof line, f)) {
      size_t n = strlen(line);
      if (n > 1 && line[n - 1] == '\n') {
        line[n - 1] = '\0';
        row = strdup(line);
      }
    }
  }
  fclose(f);
  return row;
}

int study_read_points(const study_def *d, const char *dir, char **rows, long *n_found) {
  *n_found = 0;
  for (long p = 0; p < d->n_points; p++) {
    rows[p] = read_point(d, dir, p);
    if (rows[p]) ++*n_found;
  }
  return 0;
}

int study_dir_def(const char *dir, study_def *d) {
  char path[1200];
  snprintf(path, sizeof path, "%s/study.ini", dir);
  if (access(path, F_OK) != 0) return -1;
  return study_def_load(d, path);
}

/* temporary files a killed run left in DIR/points */
static void remove_leftovers(const char *dir, int all) {
  char path[1200];
  snprintf(path, sizeof path, "%s/points", dir);
  DIR *dd = opendir(path);
  if (!dd) return;
  struct dirent *e;
  while ((e = readdir(dd))) {
    if (e->d_name[0] == '.') continue;
    if (all || strstr(e->d_name, ".tmp.")) {
      snprintf(path, sizeof path, "%s/points/%s", dir, e->d_name);
      remove(path);
    }
  }
  closedir(dd);
}

int study_dir_init(const study_def *d, const char *dir) {
  char path[1200];
  snprintf(path, sizeof path, "%s/points", dir);
  if ((mkdir(dir, 0777) != 0 && errno != EEXIST) || (mkdir(path, 0777) != 0 && errno != EEXIST))
    return app_usage_error("study", "--out %s: cannot create the folder: %s", dir, strerror(errno));
  snprintf(path, sizeof path, "%s/study.ini", dir);
  ml_outfile out;
  ml_error err;
  if (ml_outfile_open(&out, path, &err) != ML_OK) return app_report("study", ML_EINPUT, &err);
  fputs(d->text, out.f);
  return app_report("study", ml_outfile_commit(&out, &err), &err) ? 2 : 0;
}

/* A DIR that holds another definition is refused unless restart; restart starts over. */
static int check_dir(const study_def *d, const char *dir, int restart) {
  study_def old;
  int rc = study_dir_def(dir, &old);
  if (rc == -1) return 0;
  if (rc == 0 && old.hash == d->hash && strcmp(old.name, d->name) == 0) {
    study_def_free(&old);
    if (restart) remove_leftovers(dir, 1);
    return 0;
  }
  if (!restart) {
    fprintf(stderr,
            "microlift study: %s holds %s%s%s (definition hash %016llx), not this definition of "
            "%s (%016llx): its points would not be this study's. Give another --out, or "
            "--restart to discard them.\n",
            dir, rc ? "a study whose definition does not read" : "study ", rc ? "" : old.name,
            rc ? "" : "", rc ? 0ull : (unsigned long long)old.hash, d->name,
            (unsigned long long)d->hash);
    if (!rc) study_def_free(&old);
    return 2;
  }
  if (!rc) study_def_free(&old);
  remove_leftovers(dir, 1);
  return 0;
}

/* the pool's shared state */
typedef struct pool {
  const study_def *d;
  const study_run_opts *o;
  char **rows;
  long *todo, n_todo, n_taken, first, done, running, failed;
  long together, groups, alone; /* sim points flown together (in groups) and alone */
  char *taken;                  /* n_todo: todo[i] given to a worker */
  const uint64_t *key;          /* n_points: each point's M = 0 key (0: none) */
  const uint64_t *fly;          /* n_points: each point's flight key (0: flown alone) */
  ml_model **kept;              /* n_points (or NULL): the sim points' models as checked */
  uint64_t *running_key;        /* a slot per worker: the key of the point it runs (0: none) */
  int threads, n_slots;         /* threads per point; slots handed out */
  study_m0_cache *cache;
  pthread_mutex_t mu;
  pthread_cond_t cv;
} pool;

static volatile sig_atomic_t g_stop; /* Ctrl-C or SIGTERM: take no further point */

static void on_signal(int sig) {
  (void)sig;
  g_stop = 1;
}

/* Would a point of this M = 0 key wait: another worker runs one and the optimum is not yet
 * in the cache? (under P->mu) */
static int key_busy(pool *P, uint64_t key) {
  if (!key) return 0;
  for (int i = 0; i < P->n_slots; i++)
    if (P->running_key[i] == key) return !study_m0_done(P->cache, key);
  return 0;
}

static void take(pool *P, long i) {
  P->taken[i] = 1;
  P->n_taken++;
}

/* The next points into p[] (their number, 0 when none is left): the first not taken whose
 * M = 0 optimum no running point is computing (a point of that problem would only wait: one
 * of another keeps the core busy meanwhile), else the first not taken; with it the next
 * points not taken of its flight key, up to STUDY_BATCH (flown together). Under P->mu. */
static int pick(pool *P, long *p) {
  while (P->first < P->n_todo && P->taken[P->first]) P->first++;
  if (P->first == P->n_todo) return 0;
  long k = P->first;
  for (long i = P->first, seen = 0; i < P->n_todo && seen < 256; i++) {
    if (P->taken[i]) continue;
    seen++;
    if (!key_busy(P, P->key[P->todo[i]])) {
      k = i;
      break;
    }
  }
  take(P, k);
  int n = 0;
  p[n++] = P->todo[k];
  uint64_t fly = P->fly[P->todo[k]];
  for (long i = k + 1; fly && i < P->n_todo && n < STUDY_BATCH; i++)
    if (!P->taken[i] && P->fly[P->todo[i]] == fly) {
      take(P, i);
      p[n++] = P->todo[i];
    }
  return n;
}

/* The rows of points p[0..n-1] run: written, kept; failures counted. Under P->mu. */
static void store(pool *P, const long *p, int n, char **csv, int bad) {
  P->running -= n;
  if (bad) {
    P->failed += n;
    return;
  }
  for (int i = 0; i < n; i++) {
    P->rows[p[i]] = csv[i];
    P->done++;
  }
  if (study_write_results(P->d, P->o->dir, P->rows)) P->failed++;
}

static void *worker(void *arg) {
  pool *P = arg;
  pthread_mutex_lock(&P->mu);
  int slot = P->n_slots++;
  pthread_mutex_unlock(&P->mu);
  long p[STUDY_BATCH];
  char *csv[STUDY_BATCH];
  ml_model *models[STUDY_BATCH];
  for (;;) {
    pthread_mutex_lock(&P->mu);
    int n = g_stop ? 0 : pick(P, p);
    if (n == 0) {
      P->running_key[slot] = 0;
      pthread_mutex_unlock(&P->mu);
      return NULL;
    }
    P->running_key[slot] = P->key[p[0]];
    P->running += n;
    for (int i = 0; i < n; i++) {
      models[i] = P->kept ? P->kept[p[i]] : NULL;
      if (P->kept) P->kept[p[i]] = NULL;
    }
    if (P->d->cmd == STUDY_SIM) {
      P->together += n > 1 ? n : 0;
      P->groups += n > 1;
      P->alone += n == 1;
    }
    pthread_mutex_unlock(&P->mu);
    int bad = study_points_run(P->d, p, n, models, P->threads, P->cache, csv);
    for (int i = 0; i < n && !bad; i++) bad = study_write_point(P->d, P->o->dir, p[i], csv[i]);
    if (bad)
      for (int i = 0; i < n; i++) free(csv[i]), csv[i] = NULL;
    pthread_mutex_lock(&P->mu);
    P->running_key[slot] = 0;
    store(P, p, n, csv, bad);
    pthread_cond_signal(&P->cv);
    pthread_mutex_unlock(&P->mu);
  }
}

static void progress(const pool *P, double elapsed, int tty) {
  if (!tty) return;
  char eta[32] = "-";
  if (P->done > 0) {
    double left = elapsed / (double)P->done * (double)(P->n_todo - P->done);
    snprintf(eta, sizeof eta, "%ldm%02lds", (long)left / 60, (long)left % 60);
  }
  fprintf(stderr, "\rstudy %s: %ld/%ld points done, %ld running, ETA %s\033[K", P->d->name, P->done,
          P->n_todo, P->running, eta);
}

/* Wait for the workers, showing progress; 1 if stopped by a signal (the running points
 * abandoned: the caller exits without joining them). */
static int wait_pool(pool *P) {
  int tty = !P->o->quiet && isatty(2);
  struct timespec t0, now;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  pthread_mutex_lock(&P->mu);
  while (P->done + P->failed < P->n_todo && !(P->running == 0 && P->n_taken == P->n_todo)) {
    if (g_stop) return 1; /* the mutex stays held: no worker writes results.csv any more */
    struct timespec until;
    clock_gettime(CLOCK_REALTIME, &until);
    until.tv_sec += 1;
    pthread_cond_timedwait(&P->cv, &P->mu, &until);
    clock_gettime(CLOCK_MONOTONIC, &now);
    progress(P, (double)(now.tv_sec - t0.tv_sec) + 1e-9 * (double)(now.tv_nsec - t0.tv_nsec), tty);
  }
  pthread_mutex_unlock(&P->mu);
  if (tty) fputc('\n', stderr);
  return 0;
}

/* the shard's points not yet in rows */
static long shard_todo(const study_def *d, const study_run_opts *o, char **rows, long *todo) {
  long n = 0;
  for (long p = 0; p < d->n_points; p++)
    if (p % o->shard_n == o->shard_k - 1 && !rows[p]) todo[n++] = p;
  return n;
}

static int run_pool(pool *P) {
  long cores = sysconf(_SC_NPROCESSORS_ONLN);
  if (cores < 1) cores = 1;
  int jobs = P->o->jobs > 0 ? P->o->jobs : (int)cores;
  if (jobs > P->n_todo) jobs = (int)P->n_todo;
  P->threads = (int)(cores / (jobs > 0 ? jobs : 1));
  if (P->threads < 1) P->threads = 1;
  if (P->threads > 16) P->threads = 16;
  pthread_t *th = calloc((size_t)jobs + 1, sizeof *th);
  P->running_key = calloc((size_t)jobs + 1, sizeof *P->running_key);
  if (!th || !P->running_key) return free(th), free(P->running_key), 1;
  struct sigaction sa = {0}, old_int, old_term;
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  int started = 0;
  for (int i = 0; i < jobs; i++)
    if (pthread_create(&th[started], NULL, worker, P) == 0) started++;
  if (started == 0 && jobs > 0) worker(P); /* no thread to be had: run them here */
  if (wait_pool(P)) {
    /* a point whose file was written while the mutex was held here is in results.csv too */
    char **all = calloc((size_t)P->d->n_points, sizeof *all);
    long found = 0;
    if (all) {
      study_read_points(P->d, P->o->dir, all, &found);
      study_write_results(P->d, P->o->dir, all);
    }
    fprintf(stderr,
            "\nmicrolift study: interrupted: %ld points done in this run, %ld running "
            "abandoned; the same command again goes on\n",
            P->done, P->running);
    fflush(stdout);
    _exit(130); /* the workers hold no file half-written but their own temporary ones */
  }
  for (int i = 0; i < started; i++) pthread_join(th[i], NULL);
  sigaction(SIGINT, &old_int, NULL);
  sigaction(SIGTERM, &old_term, NULL);
  free(th);
  free(P->running_key);
  return P->failed ? 1 : 0;
}

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* every point's input checked, before anything runs, its M = 0 key into key, its flight key
 * into fly, and a sim point's model into kept[p] (kept NULL: none kept) */
static int check_points(const study_def *d, const study_run_opts *o, uint64_t *key, uint64_t *fly,
                        ml_model **kept) {
  int rc = 0;
  for (long p = 0; p < d->n_points && !rc; p++)
    if (p % o->shard_n == o->shard_k - 1)
      rc = study_point_check(d, p, &key[p], &fly[p], kept ? &kept[p] : NULL);
  return rc;
}

/* The sim points' models as checked, kept for the run (each is then loaded once: the load,
 * the aircraft's lattice-built rotary table above all, costs more than a 10 s flight) while
 * they take at most this much memory; a larger study loads them again point by point. */
enum { KEEP_BYTES = 64 << 20 };

static ml_model **keep_models(const study_def *d, const study_run_opts *o) {
  long n = (d->n_points + o->shard_n - 1) / o->shard_n;
  if (d->cmd != STUDY_SIM || (double)n * sizeof(ml_model) > KEEP_BYTES) return NULL;
  return calloc((size_t)d->n_points, sizeof(ml_model *));
}

/* the shard's points on the pool; 0 or the exit status */
static int run_points(const study_def *d, const study_run_opts *o, char **rows, long *todo,
                      const uint64_t *key, const uint64_t *fly, ml_model **kept) {
  long found;
  study_read_points(d, o->dir, rows, &found);
  pool P = {.d = d, .o = o, .rows = rows, .key = key, .fly = fly, .kept = kept, .todo = todo};
  P.n_todo = shard_todo(d, o, rows, todo);
  P.taken = calloc((size_t)P.n_todo + 1, 1);
  P.cache = study_m0_cache_new();
  if (!P.taken || !P.cache) return free(P.taken), study_m0_cache_free(P.cache), 1;
  pthread_mutex_init(&P.mu, NULL);
  pthread_cond_init(&P.cv, NULL);
  if (!o->quiet)
    fprintf(stderr, "microlift study %s: %ld points%s, %ld to run (%ld already in %s)\n", d->name,
            d->n_points, o->shard_n > 1 ? " in all" : "", P.n_todo, found, o->dir);
  double t0 = now_s();
  int rc = run_pool(&P);
  double wall = now_s() - t0;
  long hits, misses;
  study_m0_cache_stats(P.cache, &hits, &misses);
  if (!o->quiet && P.done > 0) {
    fprintf(stderr, "microlift study %s: %ld points in %.1f s (%.3g s a point)", d->name, P.done,
            wall, wall / (double)P.done);
    if (hits + misses > 0)
      fprintf(stderr, "; M = 0 optima: %ld computed, %ld shared", misses, hits);
    if (d->cmd == STUDY_SIM)
      fprintf(stderr, "; sim flights: %ld in %ld groups flown together, %ld alone", P.together,
              P.groups, P.alone);
    fputc('\n', stderr);
  }
  pthread_mutex_destroy(&P.mu);
  pthread_cond_destroy(&P.cv);
  study_m0_cache_free(P.cache);
  free(P.taken);
  return rc;
}

int study_run(const study_def *d, const study_run_opts *o) {
  int rc;
  if ((rc = check_dir(d, o->dir, o->restart))) return rc;
  char **rows = calloc((size_t)d->n_points, sizeof *rows);
  long *todo = calloc((size_t)d->n_points, sizeof *todo);
  uint64_t *key = calloc((size_t)d->n_points, sizeof *key);
  uint64_t *fly = calloc((size_t)d->n_points, sizeof *fly);
  ml_model **kept = keep_models(d, o);
  if (!rows || !todo || !key || !fly) rc = 1;
  if (!rc) rc = check_points(d, o, key, fly, kept);
  if (!rc) rc = study_dir_init(d, o->dir);
  if (!rc) {
    remove_leftovers(o->dir, 0);
    rc = run_points(d, o, rows, todo, key, fly, kept);
  }
  if (!rc) rc = study_write_results(d, o->dir, rows);
  if (!rc) rc = study_write_table(d, o->dir, rows, !o->quiet);
  if (!rc) rc = study_write_plot(d, o->dir, rows);
  if (!rc && !o->quiet)
    printf("written: %s/results.csv, table.txt%s\n", o->dir,
#if ML_WITH_PLOT
           ", study.png"
#else
           " (no study.png: built without ML_WITH_PLOT)"
#endif
    );
  for (long p = 0; rows && p < d->n_points; p++) free(rows[p]);
  free(rows);
  free(todo);
  free(key);
  free(fly);
  for (long p = 0; kept && p < d->n_points; p++) free(kept[p]); /* the points not run */
  free(kept);
  return rc;
}
