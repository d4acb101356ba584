/* png_writer.c: frames to PNG files (src/png: libpng, zlib level 1, no filter) and the writer
 * threads that encode frames while the next is drawn. Every file goes through ml_outfile (a
 * temporary name in the same folder, renamed into place), so a crash never leaves a broken
 * PNG. */
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "png_encode.h"
#include "render_internal.h"

ml_status mlr_png_write(const char *path, const unsigned char *rgba, int w, int h, int bottom_up,
                        ml_error *err) {
  ml_outfile out;
  ml_status st = ml_outfile_open(&out, path, err);
  if (st != ML_OK) return st;
  char msg[256] = "";
  if (mlpng_encode(out.f, rgba, w, h, bottom_up, msg, sizeof msg) != 0) {
    ml_outfile_abort(&out);
    return ml_fail(err, ML_ERUNTIME, "%s: write failed: %s", path, msg);
  }
  return ml_outfile_commit(&out, err);
}

/* ------------------------------------------------------------------ the writer thread */

enum { MAX_BUFFERS = 8 };

typedef struct job {
  unsigned char *buf;
  char name[64];
} job;

enum { N_THREADS = 2 }; /* encoders: PNG encoding costs about as much as drawing a frame */

struct mlr_writer {
  pthread_t thread[N_THREADS];
  int n_threads;
  pthread_mutex_t mu;
  pthread_cond_t have_job, have_free;
  char dir[1024];
  int w, h, n_buffers;
  unsigned char *buffers[MAX_BUFFERS];
  unsigned char *free_list[MAX_BUFFERS];
  int n_free;
  job queue[MAX_BUFFERS];
  int q_head, q_n;
  int stop, aborting, failed;
  ml_error err;
};

static void *writer_main(void *arg) {
  mlr_writer *wr = arg;
  pthread_mutex_lock(&wr->mu);
  for (;;) {
    while (wr->q_n == 0 && !wr->stop) pthread_cond_wait(&wr->have_job, &wr->mu);
    if (wr->q_n == 0) break;
    job j = wr->queue[wr->q_head];
    wr->q_head = (wr->q_head + 1) % MAX_BUFFERS;
    wr->q_n--;
    int skip = wr->failed || wr->aborting || !j.name[0];
    pthread_mutex_unlock(&wr->mu);
    ml_error e;
    ml_status st = ML_OK;
    if (!skip) {
      char path[1200];
      snprintf(path, sizeof path, "%s/%s", wr->dir, j.name);
      st = mlr_png_write(path, j.buf, wr->w, wr->h, 1, &e);
    }
    pthread_mutex_lock(&wr->mu);
    if (st != ML_OK && !wr->failed) {
      wr->failed = 1;
      wr->err = e;
    }
    wr->free_list[wr->n_free++] = j.buf;
    pthread_cond_signal(&wr->have_free);
  }
  pthread_mutex_unlock(&wr->mu);
  return NULL;
}

static void writer_free(mlr_writer *wr) {
  for (int i = 0; i < wr->n_buffers; i++) free(wr->buffers[i]);
  pthread_cond_destroy(&wr->have_job);
  pthread_cond_destroy(&wr->have_free);
  pthread_mutex_destroy(&wr->mu);
  free(wr);
}

mlr_writer *mlr_writer_new(const char *dir, int w, int h, int n_buffers, ml_error *err) {
  if (n_buffers < 2) n_buffers = 2;
  if (n_buffers > MAX_BUFFERS) n_buffers = MAX_BUFFERS;
  mlr_writer *wr = ml_zalloc(sizeof *wr, err);
  if (!wr) return NULL;
  snprintf(wr->dir, sizeof wr->dir, "%s", dir);
  wr->w = w;
  wr->h = h;
  pthread_mutex_init(&wr->mu, NULL);
  pthread_cond_init(&wr->have_job, NULL);
  pthread_cond_init(&wr->have_free, NULL);
  for (int i = 0; i < n_buffers; i++) {
    wr->buffers[i] = malloc((size_t)w * (size_t)h * 4);
    if (!wr->buffers[i]) {
      writer_free(wr);
      ml_fail(err, ML_ERUNTIME, "out of memory for %d frame buffers of %dx%d", n_buffers, w, h);
      return NULL;
    }
    wr->n_buffers = i + 1;
    wr->free_list[wr->n_free++] = wr->buffers[i];
  }
  for (int i = 0; i < N_THREADS; i++) {
    if (pthread_create(&wr->thread[i], NULL, writer_main, wr) != 0) {
      if (i == 0) {
        writer_free(wr);
        ml_fail(err, ML_ERUNTIME, "cannot start the PNG writer thread");
        return NULL;
      }
      break; /* fewer encoders is still correct */
    }
    wr->n_threads = i + 1;
  }
  return wr;
}

unsigned char *mlr_writer_acquire(mlr_writer *wr) {
  pthread_mutex_lock(&wr->mu);
  while (wr->n_free == 0 && !wr->failed) pthread_cond_wait(&wr->have_free, &wr->mu);
  unsigned char *b = wr->failed ? NULL : wr->free_list[--wr->n_free];
  pthread_mutex_unlock(&wr->mu);
  return b;
}

void mlr_writer_submit(mlr_writer *wr, unsigned char *buf, const char *name) {
  pthread_mutex_lock(&wr->mu);
  job *j = &wr->queue[(wr->q_head + wr->q_n) % MAX_BUFFERS];
  j->buf = buf;
  snprintf(j->name, sizeof j->name, "%s", name);
  wr->q_n++;
  pthread_cond_signal(&wr->have_job);
  pthread_mutex_unlock(&wr->mu);
}

ml_status mlr_writer_error(mlr_writer *wr, ml_error *err) {
  pthread_mutex_lock(&wr->mu);
  ml_status st = wr->failed ? ML_ERUNTIME : ML_OK;
  if (wr->failed && err) *err = wr->err;
  pthread_mutex_unlock(&wr->mu);
  return st;
}

static void stop(mlr_writer *wr, int aborting) {
  pthread_mutex_lock(&wr->mu);
  wr->stop = 1;
  wr->aborting |= aborting;
  pthread_cond_broadcast(&wr->have_job);
  pthread_mutex_unlock(&wr->mu);
  for (int i = 0; i < wr->n_threads; i++) pthread_join(wr->thread[i], NULL);
}

ml_status mlr_writer_finish(mlr_writer *wr, ml_error *err) {
  stop(wr, 0);
  ml_status st = wr->failed ? ML_ERUNTIME : ML_OK;
  if (wr->failed && err) *err = wr->err;
  writer_free(wr);
  return st;
}

void mlr_writer_abort(mlr_writer *wr) {
  stop(wr, 1);
  writer_free(wr);
}
