/* player.c: the live tone through PulseAudio's simple API (PipeWire's pulse server speaks it
 * too).
 *
 * libpulse-simple is opened at run time (dlopen), not linked: the program then starts and
 * flies on a machine without libpulse at all, as the view does without OSMesa, and the same
 * path covers "library missing" and "no server" with one clear message. Only the header is
 * needed at build time (libpulse-dev).
 *
 * The flight loop pushes the samples of each simulated step into a queue and never waits; a
 * writer thread takes them in chunks of chunk_s and hands them to pa_simple_write, which
 * blocks while the server's buffer (target_s) is full. Latency from a reading to its sound is
 * then the loop's lag behind the wall clock (under a frame), the queue (capped at
 * max_queue_s: older samples are dropped, so the tone keeps to the present) and the server's
 * buffer; bench/bench_audio measures it. */
#include <dlfcn.h>
#include <pthread.h>
#include <pulse/simple.h>
#include <stdlib.h>
#include <string.h>

#include "mlaudio.h"

#define MLA_PULSE_DEFAULT "libpulse-simple.so.0"

enum { QUEUE_CAP = 1 << 16 }; /* samples (1.4 s at 48 kHz), a power of two */

static const double k_chunk_s = 0.005, k_target_s = 0.03, k_max_queue_s = 0.05;

typedef struct pulse_api {
  void *lib;
  pa_simple *(*simple_new)(const char *, const char *, pa_stream_direction_t, const char *,
                           const char *, const pa_sample_spec *, const pa_channel_map *,
                           const pa_buffer_attr *, int *);
  int (*simple_write)(pa_simple *, const void *, size_t, int *);
  int (*simple_drain)(pa_simple *, int *);
  void (*simple_free)(pa_simple *);
  pa_usec_t (*simple_get_latency)(pa_simple *, int *);
  const char *(*strerror)(int);
} pulse_api;

struct mla_player {
  pulse_api api;
  pa_simple *pa;
  int rate;
  pthread_t thread;
  pthread_mutex_t mu;
  pthread_cond_t cv;
  int16_t q[QUEUE_CAP];
  size_t head, count; /* the oldest sample, samples queued */
  size_t max_queue, chunk;
  long long server_us;
  int closing, failed;
  ml_error err;
};

static ml_status load_api(pulse_api *a, ml_error *err) {
  static const ml_library lib = {"ML_PULSE_LIBRARY", MLA_PULSE_DEFAULT,
                                 "the audio vario needs PulseAudio's client library", "libpulse0",
                                 "PulseAudio's simple API"};
  static const char *const syms[] = {"pa_simple_new",
                                     "pa_simple_write",
                                     "pa_simple_drain",
                                     "pa_simple_free",
                                     "pa_simple_get_latency",
                                     "pa_strerror",
                                     NULL}; /* pa_strerror: libpulse's, a dependency */
  memset(a, 0, sizeof *a);
  void **const dst[] = {(void **)&a->simple_new,         (void **)&a->simple_write,
                        (void **)&a->simple_drain,       (void **)&a->simple_free,
                        (void **)&a->simple_get_latency, (void **)&a->strerror};
  const char *name;
  a->lib = ml_library_open(&lib, syms, dst, &name, err);
  return a->lib ? ML_OK : ML_ERUNTIME;
}

static void *writer(void *arg) {
  mla_player *p = arg;
  int16_t buf[4096];
  pthread_mutex_lock(&p->mu);
  for (;;) {
    while (p->count == 0 && !p->closing) pthread_cond_wait(&p->cv, &p->mu);
    if (p->count == 0) break; /* closing, and everything played */
    size_t k = p->count < p->chunk ? p->count : p->chunk;
    for (size_t i = 0; i < k; i++) buf[i] = p->q[(p->head + i) & (QUEUE_CAP - 1)];
    p->head = (p->head + k) & (QUEUE_CAP - 1);
    p->count -= k;
    pthread_mutex_unlock(&p->mu);
    int e = 0;
    int rc = p->api.simple_write(p->pa, buf, k * sizeof buf[0], &e);
    pa_usec_t lat = rc < 0 ? 0 : p->api.simple_get_latency(p->pa, &e);
    pthread_mutex_lock(&p->mu);
    if (rc < 0) {
      p->failed = 1;
      ml_fail(&p->err, ML_ERUNTIME, "audio: the sound server went away (%s)", p->api.strerror(e));
      break;
    }
    p->server_us = lat == (pa_usec_t)-1 ? -1 : (long long)lat;
  }
  pthread_mutex_unlock(&p->mu);
  return NULL;
}

mla_player *mla_player_open(int rate_hz, ml_error *err) {
  mla_player *p = ml_zalloc(sizeof *p, err);
  if (!p) return NULL;
  if (load_api(&p->api, err) != ML_OK) {
    free(p);
    return NULL;
  }
  p->rate = rate_hz;
  p->chunk = (size_t)(k_chunk_s * rate_hz);
  p->max_queue = (size_t)(k_max_queue_s * rate_hz);
  p->server_us = -1;
  pa_sample_spec spec = {.format = PA_SAMPLE_S16LE, .rate = (uint32_t)rate_hz, .channels = 1};
  uint32_t target = (uint32_t)(k_target_s * rate_hz) * 2; /* bytes */
  pa_buffer_attr attr = {.maxlength = (uint32_t)-1,
                         .tlength = target,
                         .prebuf = (uint32_t)p->chunk * 2,
                         .minreq = (uint32_t)p->chunk * 2,
                         .fragsize = (uint32_t)-1};
  int e = 0;
  p->pa = p->api.simple_new(NULL, "microlift", PA_STREAM_PLAYBACK, NULL, "variometer", &spec, NULL,
                            &attr, &e);
  if (!p->pa) {
    ml_fail(err, ML_ERUNTIME, "audio: no sound server answers (%s)", p->api.strerror(e));
    dlclose(p->api.lib);
    free(p);
    return NULL;
  }
  pthread_mutex_init(&p->mu, NULL);
  pthread_cond_init(&p->cv, NULL);
  if (pthread_create(&p->thread, NULL, writer, p) != 0) {
    ml_fail(err, ML_ERUNTIME, "audio: cannot start the writer thread");
    p->api.simple_free(p->pa);
    dlclose(p->api.lib);
    pthread_mutex_destroy(&p->mu);
    pthread_cond_destroy(&p->cv);
    free(p);
    return NULL;
  }
  return p;
}

void mla_player_push(mla_player *p, const int16_t *x, size_t n) {
  pthread_mutex_lock(&p->mu);
  if (!p->failed) {
    for (size_t i = 0; i < n; i++) {
      if (p->count == QUEUE_CAP) { /* full: the oldest goes */
        p->head = (p->head + 1) & (QUEUE_CAP - 1);
        p->count--;
      }
      p->q[(p->head + p->count) & (QUEUE_CAP - 1)] = x[i];
      p->count++;
    }
    if (p->count > p->max_queue) { /* behind the present: drop the oldest */
      size_t drop = p->count - p->max_queue;
      p->head = (p->head + drop) & (QUEUE_CAP - 1);
      p->count -= drop;
    }
    pthread_cond_signal(&p->cv);
  }
  pthread_mutex_unlock(&p->mu);
}

void mla_player_latency(mla_player *p, size_t *queued, long long *server_us) {
  pthread_mutex_lock(&p->mu);
  *queued = p->count;
  *server_us = p->server_us;
  pthread_mutex_unlock(&p->mu);
}

int mla_player_failed(mla_player *p, ml_error *err) {
  pthread_mutex_lock(&p->mu);
  int failed = p->failed;
  if (failed && err) *err = p->err;
  pthread_mutex_unlock(&p->mu);
  return failed ? -1 : 0;
}

void mla_player_close(mla_player *p) {
  if (!p) return;
  pthread_mutex_lock(&p->mu);
  p->closing = 1;
  pthread_cond_signal(&p->cv);
  pthread_mutex_unlock(&p->mu);
  pthread_join(p->thread, NULL);
  int e;
  if (!p->failed) p->api.simple_drain(p->pa, &e);
  p->api.simple_free(p->pa);
  dlclose(p->api.lib);
  pthread_mutex_destroy(&p->mu);
  pthread_cond_destroy(&p->cv);
  free(p);
}
