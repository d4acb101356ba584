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
  app_outfile out;
  ml_error err;
  if (app_outfile_open(&out, path, &err) != ML_OK) return app_report("study", ML_ERUNTIME, &err);
  fprintf(out.f, "# study %s %016llx\n# point %ld %s\n%s\n", d->name, (unsigned long long)d->hash,
          p, key, csv);
  return app_report("study", app_outfile_commit(&out, &err), &err);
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
  app_outfile out;
  ml_error err;
  if (app_outfile_open(&out, path, &err) != ML_OK) return app_report("study", ML_EINPUT, &err);
  fputs(d->text, out.f);
  return app_report("study", app_outfile_commit(&out, &err), &err) ? 2 : 0;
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
  long *todo, n_todo, next, done, running, failed;
  int threads; /* per point */
  pthread_mutex_t mu;
  pthread_cond_t cv;
} pool;

static volatile sig_atomic_t g_stop; /* Ctrl-C or SIGTERM: take no further point */

static void on_signal(int sig) {
  (void)sig;
  g_stop = 1;
}

static void *worker(void *arg) {
  pool *P = arg;
  for (;;) {
    pthread_mutex_lock(&P->mu);
    if (g_stop || P->next == P->n_todo) {
      pthread_mutex_unlock(&P->mu);
      return NULL;
    }
    long p = P->todo[P->next++];
    P->running++;
    pthread_mutex_unlock(&P->mu);
    char *csv = NULL;
    int bad = study_point_run(P->d, p, P->threads, &csv);
    if (!bad) bad = study_write_point(P->d, P->o->dir, p, csv);
    pthread_mutex_lock(&P->mu);
    P->running--;
    if (bad) {
      P->failed++;
      free(csv);
    } else {
      P->rows[p] = csv;
      P->done++;
      if (study_write_results(P->d, P->o->dir, P->rows)) P->failed++;
    }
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
  while (P->done + P->failed < P->n_todo && !(P->running == 0 && P->next == P->n_todo)) {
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
  if (!th) return 1;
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
  return P->failed ? 1 : 0;
}

int study_run(const study_def *d, const study_run_opts *o) {
  int rc;
  if ((rc = check_dir(d, o->dir, o->restart))) return rc;
  for (long p = 0; p < d->n_points; p++) /* every point's input, before anything runs */
    if (p % o->shard_n == o->shard_k - 1 && (rc = study_point_check(d, p))) return rc;
  if ((rc = study_dir_init(d, o->dir))) return rc;
  remove_leftovers(o->dir, 0);
  char **rows = calloc((size_t)d->n_points, sizeof *rows);
  long *todo = calloc((size_t)d->n_points, sizeof *todo);
  if (!rows || !todo) return free(rows), free(todo), 1;
  long found;
  study_read_points(d, o->dir, rows, &found);
  pool P = {.d = d, .o = o, .rows = rows};
  P.n_todo = shard_todo(d, o, rows, todo);
  P.todo = todo;
  pthread_mutex_init(&P.mu, NULL);
  pthread_cond_init(&P.cv, NULL);
  if (!o->quiet)
    fprintf(stderr, "microlift study %s: %ld points%s, %ld to run (%ld already in %s)\n", d->name,
            d->n_points, o->shard_n > 1 ? " in all" : "", P.n_todo, found, o->dir);
  rc = run_pool(&P);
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
  for (long p = 0; p < d->n_points; p++) free(rows[p]);
  free(rows);
  free(todo);
  return rc;
}
