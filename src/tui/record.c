/* record.c: the CSV recorder, an observer of the flight. Rows go to a temporary file that is
 * renamed into place when the flight ends, so an interrupted run never leaves a half file. */
#include <string.h>
#include <unistd.h>

#include "tui.h"

void tui_recorder_init(tui_recorder *r, const char *path, const char *dir, long every_steps) {
  memset(r, 0, sizeof *r);
  r->path = path;
  r->dir = dir ? dir : ".";
  r->every_steps = every_steps > 0 ? every_steps : 1;
}

void tui_flight_output(const tui_flight *f, const char *path, int folder, const char *dir,
                       const char *suffix, char *out, size_t size) {
  if (path) {
    if (f->flight_no <= 1) {
      snprintf(out, size, "%s", path);
      return;
    }
    const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
    const char *end = path + strlen(path);
    if (folder || !dot || (slash && dot < slash)) dot = end;
    snprintf(out, size, "%.*s-%d%s", (int)(dot - path), path, f->flight_no, dot);
    return;
  }
  for (int n = 1; n < 100000; n++) {
    snprintf(out, size, "%s%s%s-%d%s", dir ? dir : "", dir ? "/microlift-" : "microlift-",
             f->ss.model->name, n, suffix);
    if (access(out, F_OK) != 0) return;
  }
}

/* the file of this flight: path, path-2.csv, ...; or the first free microlift-SCENARIO-N.csv in
 * dir */
static void target_name(const tui_recorder *r, const tui_flight *f, char *out, size_t size) {
  tui_flight_output(f, r->path, 0, r->dir, ".csv", out, size);
}

static int open_file(tui_recorder *r, const tui_flight *f) {
  if (r->path && strcmp(r->path, "-") == 0) /* standard output: every flight, one stream */
    snprintf(r->final, sizeof r->final, "-");
  else
    target_name(r, f, r->final, sizeof r->final);
  ml_status st = ml_outfile_open(&r->out, r->final, &r->err);
  if (st != ML_OK) {
    r->failed = 1;
    return (int)st;
  }
  ml_csv_header(r->out.f, f->ss.model);
  r->rows = 0;
  return 0;
}

static int write_row(tui_recorder *r, const tui_flight *f) {
  if (!r->out.is_open) {
    int rc = open_file(r, f);
    if (rc) return rc;
  }
  ml_csv_row(r->out.f, f->ss.model, &f->ss.s, &f->ss.d);
  r->rows++;
  if (ferror(r->out.f)) {
    ml_fail(&r->err, ML_ERUNTIME, "%s: write failed (disk full?)", r->final);
    r->failed = 1;
    return 1;
  }
  return 0;
}

int tui_recorder_close(tui_recorder *r) {
  if (!r->out.is_open) return r->failed;
  int to_stdout = r->out.kind == ML_OUT_STDOUT;
  ml_error err;
  if (r->failed) {
    ml_outfile_abort(&r->out);
    return 1;
  }
  if (ml_outfile_commit(&r->out, &err) != ML_OK) {
    r->err = err;
    r->failed = 1;
    return 1;
  }
  if (!to_stdout) snprintf(r->last_written, sizeof r->last_written, "%s", r->final);
  return 0;
}

static int rec_start(void *ctx, const tui_flight *f) {
  tui_recorder *r = ctx;
  tui_recorder_close(r);
  return f->recording ? write_row(r, f) : 0;
}

static int rec_step(void *ctx, const tui_flight *f) {
  tui_recorder *r = ctx;
  if (!f->recording) return 0;
  if (f->ss.s.steps % r->every_steps == 0 || f->ss.ended) return write_row(r, f);
  return 0;
}

static void rec_end(void *ctx, const tui_flight *f) {
  (void)f;
  tui_recorder_close(ctx);
}

static const char *rec_target(void *ctx, const tui_flight *f) {
  tui_recorder *r = ctx;
  if (r->path && strcmp(r->path, "-") == 0) return "standard output"; /* open or not */
  if (r->out.is_open) return r->final;
  target_name(r, f, r->next, sizeof r->next);
  return r->next;
}

tui_observer tui_recorder_observer(tui_recorder *r) {
  tui_observer o = {.ctx = r,
                    .on_start = rec_start,
                    .on_step = rec_step,
                    .on_end = rec_end,
                    .target = rec_target};
  return o;
}
