/* test_alloc.c: allocation failures. The test binary is linked with --wrap=malloc, calloc
 * and realloc, so every allocation the library makes (its own code: the static libraries'
 * calls, not those inside GSL, NLopt or inih) goes through the counting allocator below,
 * which can fail the N-th one. Each case runs a loader (or the optimizer) once to count its
 * allocations, then again failing each of them in turn: every run must come back with
 * ML_ERUNTIME and a message (memory running out is not the input's fault: the command exits
 * 1, not 2), never crash, never report success with a part missing; the ASan build checks
 * that nothing leaks on those error paths. */
#include <execinfo.h>
#include <gsl/gsl_multiroots.h>
#include <gsl/gsl_rng.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "microlift.h"
#include "mlrender.h"
#include "test.h"
#include "tui.h"

/* ------------------------------------------------------------------ the allocator */

void *__real_malloc(size_t n);
void *__real_calloc(size_t n, size_t size);
void *__real_realloc(void *p, size_t n);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t n, size_t size);
void *__wrap_realloc(void *p, size_t n);

/* the test binary's allocation counter and the allocation to fail (0: none): the one
 * process-wide state of this test, atomic since the optimizer allocates from threads */
static atomic_long g_count, g_fail_at;

/* Count an allocation; 1 if it is the one to fail. With ALLOC_TRACE set in the environment,
 * the stack of the failed allocation is printed (addr2line turns it into lines). */
static int fail_now(void) {
  long k = atomic_fetch_add(&g_count, 1) + 1;
  if (k != atomic_load(&g_fail_at)) return 0;
  if (getenv("ALLOC_TRACE")) {
    void *b[16];
    backtrace_symbols_fd(b, backtrace(b, 16), 2);
  }
  return 1;
}
/* GSL's generator is allocated inside GSL, out of the wrapped calls' reach: it is wrapped by
 * name (--wrap=gsl_rng_alloc) and counted as one allocation. */
gsl_rng *__real_gsl_rng_alloc(const gsl_rng_type *T);
gsl_rng *__wrap_gsl_rng_alloc(const gsl_rng_type *T);
gsl_rng *__wrap_gsl_rng_alloc(const gsl_rng_type *T) {
  return fail_now() ? NULL : __real_gsl_rng_alloc(T);
}
/* The glide trim's solver (GSL's too), which every trimmed start allocates. */
gsl_multiroot_fsolver *__real_gsl_multiroot_fsolver_alloc(const gsl_multiroot_fsolver_type *T,
                                                          size_t n);
gsl_multiroot_fsolver *__wrap_gsl_multiroot_fsolver_alloc(const gsl_multiroot_fsolver_type *T,
                                                          size_t n);
gsl_multiroot_fsolver *__wrap_gsl_multiroot_fsolver_alloc(const gsl_multiroot_fsolver_type *T,
                                                          size_t n) {
  return fail_now() ? NULL : __real_gsl_multiroot_fsolver_alloc(T, n);
}
void *__wrap_malloc(size_t n) { return fail_now() ? NULL : __real_malloc(n); }
void *__wrap_calloc(size_t n, size_t size) { return fail_now() ? NULL : __real_calloc(n, size); }
void *__wrap_realloc(void *p, size_t n) { return fail_now() ? NULL : __real_realloc(p, n); }

typedef ml_status (*run_fn)(void *ctx, ml_error *err);

/* Run fn once counting (it must succeed and allocate), then fail each allocation in turn.
 * Returns the number of allocations swept, or -1 after a failed check (printed). */
static long sweep(const char *what, run_fn fn, void *ctx) {
  ml_error err;
  atomic_store(&g_fail_at, 0);
  atomic_store(&g_count, 0);
  ml_status st = fn(ctx, &err);
  long n = atomic_load(&g_count);
  if (st != ML_OK || n == 0) {
    fprintf(stderr, "%s: the counting run gave status %d after %ld allocations: %s\n", what,
            (int)st, n, st != ML_OK ? err.msg : "(no allocation: nothing to test)");
    return -1;
  }
  for (long k = 1; k <= n; k++) {
    atomic_store(&g_count, 0);
    atomic_store(&g_fail_at, k);
    err.msg[0] = '\0';
    st = fn(ctx, &err);
    atomic_store(&g_fail_at, 0);
    if (st != ML_ERUNTIME || err.msg[0] == '\0') {
      fprintf(stderr, "%s: allocation %ld of %ld failed, yet status %d, message '%s'\n", what, k, n,
              (int)st, err.msg);
      return -1;
    }
  }
  printf("%s: %ld allocations, each failed in turn: an error every time\n", what, n);
  return n;
}

/* ------------------------------------------------------------------ the cases */

static ml_status load_scenario(void *ctx, ml_error *err) {
  static ml_model m;
  const char *sets[] = {"aircraft.M33_over_m=1", "initial.V_mps=12"};
  return ml_model_load(&m, ctx, sets, 2, err);
}

static ml_status load_aircraft(void *ctx, ml_error *err) {
  static ml_aircraft ac;
  return ml_aircraft_load(&ac, ctx, err);
}

static ml_status parse_table(void *ctx, ml_error *err) {
  ml_control_table tab;
  ml_status st = ml_control_table_parse(&tab, ctx, "law.csv", err);
  ml_control_table_free(&tab);
  return st;
}

static ml_status parse_keys(void *ctx, ml_error *err) {
  tui_keyscript ks;
  memset(&ks, 0, sizeof ks);
  ml_status st = tui_keyscript_parse(&ks, ctx, "keys", err);
  tui_keyscript_free(&ks);
  return st;
}

static ml_status parse_mesh(void *ctx, ml_error *err) {
  (void)ctx;
  mlv_mesh mesh;
  ml_status st = mlv_mesh_default(&mesh, err);
  if (st == ML_OK) mlv_mesh_free(&mesh);
  return st;
}

static ml_status optimize_small(void *ctx, ml_error *err) {
  const ml_model *m = ctx;
  ml_opt_options o;
  ml_opt_defaults(&o);
  o.nodes = 3;
  o.threads = 1; /* the same allocations in the same order every run */
  o.max_evals = 3;
  o.search = 0;
  ml_opt_result r;
  return ml_optimize(m, &o, NULL, &r, err);
}

static ml_status parse_scenario(void *ctx, ml_error *err) {
  static ml_model m;
  return ml_model_parse(&m, ctx, "random.ini", NULL, 0, err);
}

/* A session opened, started and flown a few steps, then closed. */
static ml_status open_session(void *ctx, ml_error *err) {
  ml_session *ss = malloc(sizeof *ss);
  if (!ss) return ml_fail(err, ML_ERUNTIME, "out of memory");
  ml_status st = ml_session_open(ss, ctx, NULL, 0, err);
  if (st != ML_OK) { /* a failed open leaves nothing to close */
    free(ss);
    return st;
  }
  /* an open session is closed whatever its start does */
  if ((st = ml_session_start(ss, err)) == ML_OK)
    for (int k = 0; k < 10; k++) ml_session_step(ss);
  ml_session_close(ss);
  free(ss);
  return st;
}

/* The terminal flight's open: its session, the trimmed start, the lesson's ghost. */
static ml_status open_flight(void *ctx, ml_error *err) {
  tui_flight *f = calloc(1, sizeof *f);
  if (!f) return ml_fail(err, ML_ERUNTIME, "out of memory");
  ml_status st = tui_flight_open(f, ctx, NULL, 0, err);
  if (st == ML_OK) tui_flight_close(f);
  free(f);
  return st;
}

/* The scenario chooser: open calm-glide, choose the next scenario. An allocation that fails
 * must leave the flight as it was and say so, not be taken silently. */
static ml_status choose_next(void *ctx, ml_error *err) {
  (void)ctx;
  tui_flight *f = calloc(1, sizeof *f);
  if (!f) return ml_fail(err, ML_ERUNTIME, "out of memory");
  ml_status st = tui_flight_open(f, "calm-glide", NULL, 0, err);
  if (st != ML_OK) {
    free(f);
    return st;
  }
  tui_flight_key(f, "o");
  tui_flight_key(f, "Down");
  tui_flight_key(f, "Enter");
  if (strcmp(f->ss.model->name, "calm-glide") == 0) /* not chosen: the message says why */
    st = ml_fail(err, strstr(f->message, "out of memory") ? ML_ERUNTIME : ML_EINPUT, "chooser: %s",
                 f->message[0] ? f->message : "(no message)");
  tui_flight_close(f);
  free(f);
  return st;
}

/* A failure: a loader crashed, leaked (ASan), took an allocation failure for success, or
 * blamed the input for it. */
TEST(scenario_loader_survives_every_allocation_failure) {
  ENSURE(sweep("paper-case2", load_scenario, "paper-case2") > 0);
  ENSURE(sweep("scenarios/thermal.ini", load_scenario, "scenarios/thermal.ini") > 0);
}

/* A random field whose generator cannot be had: the load fails, it does not fly calm air. */
TEST(random_wind_survives_a_failed_generator) {
  ENSURE(sweep("random wind", parse_scenario,
               "[scenario]\nname = r\n[initial]\nh_m = 500\nV_mps = 20\n"
               "[wind turbulence]\ntype = random\nseed = 7\nrms_mps = 1\n") > 0);
}

/* Opening a session parses the scenario once; every failure an error, nothing leaked. */
TEST(session_survives_every_allocation_failure) {
  ENSURE(sweep("session lesson-2-crossing", open_session, "lesson-2-crossing") > 0);
  ENSURE(sweep("session scenarios/thermal.ini", open_session, "scenarios/thermal.ini") > 0);
}

/* A flight whose start fails for memory (the glide trim's solver) is a run-time failure,
 * not the input's fault (exit 1, not 2); the lesson's ghost too. */
TEST(flight_open_survives_every_allocation_failure) {
  ENSURE(sweep("flight calm-glide", open_flight, "calm-glide") > 0);
  ENSURE(sweep("flight lesson-6-ghost-case2", open_flight, "lesson-6-ghost-case2") > 0);
}

/* The chooser loads the next scenario: an allocation failure is said, not dropped. */
TEST(chooser_says_out_of_memory) { ENSURE(sweep("chooser", choose_next, NULL) > 0); }

TEST(aircraft_loader_survives_every_allocation_failure) {
  ENSURE(sweep("assets/aircraft/ash26e.ini", load_aircraft, "assets/aircraft/ash26e.ini") > 0);
}

TEST(control_laws_survive_every_allocation_failure) {
  ENSURE(sweep("control table", parse_table,
               "t_s,de_deg,da_deg,dr_deg\n0,0,0,0\n2,-5,1,0\n2,-4,0,1\n10,-5,0,0\n") > 0);
  /* a spline-node file: its splines are GSL's allocations (not counted), the table's ours */
  const char *nodes = "# law = spline-nodes\n"
                      "t_s,de_deg,da_deg,dr_deg\n0,-1,0,0\n5,-2,3,0\n10,-1,0,-2\n";
  ENSURE(sweep("spline nodes", parse_table, (void *)nodes) > 0);
}

TEST(key_script_survives_every_allocation_failure) {
  ENSURE(sweep("key script", parse_keys, "# a script\n0 Up x3\n0.5 Left\n1.25 Space\n") > 0);
}

TEST(mesh_survives_every_allocation_failure) { ENSURE(sweep("mesh", parse_mesh, NULL) > 0); }

/* The optimizer allocates its problem, the seeds, the solver's state: a failure of any of
 * them must end the run with an error, never a crash or a half-made result. */
TEST(optimizer_survives_every_allocation_failure) {
  static ml_model m;
  ml_error err;
  ENSURE(ml_model_load(&m, "paper-case1", NULL, 0, &err) == ML_OK);
  m.duration_s = 2.0;
  ENSURE(sweep("optimize", optimize_small, &m) > 0);
}
