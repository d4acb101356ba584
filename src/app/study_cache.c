/* study_cache.c: the M = 0 optimum of an optimize study's points, computed once per distinct
 * M = 0 problem and shared. In paper-claims the nine points of a case (three apparent-mass
 * models times three M33/m) fly the same M = 0 run: only its M run differs.
 *
 * The key is the M = 0 problem itself, not a description of it: the bytes of the M = 0
 * model as flown (the point's model with M = 0 and the apparent-mass model normalized, see
 * study_point.c) and of the optimizer's options that decide the result (the thread count and
 * the progress callback left out: the optimizer's answer does not depend on them). Two points
 * share an entry only when every input of the run is the same, so a shared run gives the
 * bytes a run of its own would; a difference in padding can only cost a miss. */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "study.h"

enum { CACHE_MAX = 64 }; /* entries kept (79 kB of model each): the oldest finished go first */

typedef struct m0_entry {
  ml_model *m0;
  ml_opt_options o;
  uint64_t hash;
  int done;
  study_m0 val;
  struct m0_entry *next;
} m0_entry;

struct study_m0_cache {
  pthread_mutex_t mu;
  pthread_cond_t cv;
  m0_entry *head; /* newest first */
  int n;
  long hits, misses;
};

study_m0_cache *study_m0_cache_new(void) {
  study_m0_cache *c = calloc(1, sizeof *c);
  if (!c) return NULL;
  pthread_mutex_init(&c->mu, NULL);
  pthread_cond_init(&c->cv, NULL);
  return c;
}

static void entry_free(m0_entry *e) {
  free(e->m0);
  free(e);
}

void study_m0_cache_free(study_m0_cache *c) {
  if (!c) return;
  for (m0_entry *e = c->head, *nx; e; e = nx) {
    nx = e->next;
    entry_free(e);
  }
  pthread_mutex_destroy(&c->mu);
  pthread_cond_destroy(&c->cv);
  free(c);
}

void study_m0_cache_stats(study_m0_cache *c, long *hits, long *misses) {
  pthread_mutex_lock(&c->mu);
  *hits = c->hits;
  *misses = c->misses;
  pthread_mutex_unlock(&c->mu);
}

/* the options as the key holds them: what does not decide the result zeroed */
static ml_opt_options key_options(const ml_opt_options *o) {
  ml_opt_options k;
  memcpy(&k, o, sizeof k);
  k.threads = 0;
  k.progress = NULL;
  k.progress_ctx = NULL;
  return k;
}

uint64_t study_m0_key(const ml_model *m0, const ml_opt_options *o) {
  ml_opt_options k = key_options(o);
  return mlu_fnv1a(mlu_fnv1a(ML_FNV_START, m0, sizeof *m0), &k, sizeof k);
}

static m0_entry *find(study_m0_cache *c, const ml_model *m0, const ml_opt_options *k,
                      uint64_t hash) {
  for (m0_entry *e = c->head; e; e = e->next)
    if (e->hash == hash && memcmp(&e->o, k, sizeof *k) == 0 && memcmp(e->m0, m0, sizeof *m0) == 0)
      return e;
  return NULL;
}

int study_m0_done(study_m0_cache *c, uint64_t hash) {
  int done = 0;
  pthread_mutex_lock(&c->mu);
  for (m0_entry *e = c->head; e && !done; e = e->next) done = e->hash == hash && e->done;
  pthread_mutex_unlock(&c->mu);
  return done;
}

/* drop the oldest finished entries past CACHE_MAX (a waiter looks its entry up again) */
static void trim(study_m0_cache *c) {
  while (c->n > CACHE_MAX) {
    m0_entry **last = NULL;
    for (m0_entry **pe = &c->head; *pe; pe = &(*pe)->next)
      if ((*pe)->done) last = pe;
    if (!last) return;
    m0_entry *e = *last;
    *last = e->next;
    entry_free(e);
    c->n--;
  }
}

int study_m0_get(study_m0_cache *c, const ml_model *m0, const ml_opt_options *o,
                 study_m0_fn compute, void *ctx, study_m0 *out) {
  ml_opt_options k = key_options(o);
  uint64_t hash = study_m0_key(m0, o);
  pthread_mutex_lock(&c->mu);
  for (;;) {
    m0_entry *e = find(c, m0, &k, hash);
    if (!e) break;
    if (e->done) {
      *out = e->val;
      c->hits++;
      pthread_mutex_unlock(&c->mu);
      return 0;
    }
    pthread_cond_wait(&c->cv, &c->mu); /* another point is computing it */
  }
  m0_entry *e = calloc(1, sizeof *e);
  ml_model *copy = e ? malloc(sizeof *copy) : NULL;
  if (!copy) {
    free(e);
    pthread_mutex_unlock(&c->mu);
    return 1;
  }
  memcpy(copy, m0, sizeof *copy);
  *e = (m0_entry){.m0 = copy, .o = k, .hash = hash, .next = c->head};
  c->head = e;
  c->n++;
  c->misses++;
  pthread_mutex_unlock(&c->mu);
  compute(ctx, m0, o, out);
  pthread_mutex_lock(&c->mu);
  e->val = *out;
  e->done = 1;
  trim(c);
  pthread_cond_broadcast(&c->cv);
  pthread_mutex_unlock(&c->mu);
  return 0;
}
