/* fuzz_traj_csv.c: render's reader of a trajectory CSV (src/app/traj_csv.c) on arbitrary
 * text. Besides the status (OK, or EINPUT / ERUNTIME with a message), what it accepts must be
 * what render can draw: at least one row, times increasing over a span of at most
 * TRAJ_MAX_FRAMES frames, every value finite and within its column's bound, and the poses
 * between the rows finite (a pose the scene cannot draw, or an unbounded frame count, is
 * what made render crash in OSMesa or run without end). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app_traj.h"
#include "fuzz_text.h"

static const double k_fps = 30;

static int pose_finite(const mlv_pose *p) {
  double s = p->t + p->psi + p->V + p->h + p->ht + p->CLm + p->Fm_N + p->updraft + p->nz;
  for (int i = 0; i < 3; i++) {
    s += p->r[i] + p->F_m[i] + p->v_r[i];
    for (int j = 0; j < 3; j++) s += p->L[i][j];
  }
  return isfinite(s);
}

/* what an accepted file must be; aborts (a failed fuzz test) where it is not */
static void check_accepted(const app_traj *tr) {
  if (tr->n < 1 || tr->n > TRAJ_MAX_ROWS || !tr->row) abort();
  double t0 = tr->row[0][TRAJ_T];
  if ((tr->row[tr->n - 1][TRAJ_T] - t0) * k_fps > TRAJ_MAX_FRAMES) abort();
  for (int k = 0; k < tr->n; k++) {
    if (k > 0 && !(tr->row[k][TRAJ_T] > tr->row[k - 1][TRAJ_T])) abort();
    for (int c = 0; c < TRAJ_NCOL; c++) {
      double v = tr->row[k][c];
      if ((c == TRAJ_V || c == TRAJ_NETTO) && isnan(v)) continue; /* absent V, unknown netto */
      if (!(fabs(v) <= app_traj_max_abs(c))) abort();
    }
    mlv_pose p;
    app_traj_pose(tr, k, tr->row[k][TRAJ_T], 10.0, &p);
    if (!pose_finite(&p)) abort();
    if (k + 1 < tr->n) { /* half way to the next row */
      app_traj_pose(tr, k, 0.5 * (tr->row[k][TRAJ_T] + tr->row[k + 1][TRAJ_T]), 10.0, &p);
      if (!pose_finite(&p)) abort();
    }
  }
}

static void parse(const char *text, ml_error *err) {
  FILE *f = fmemopen((void *)text, strlen(text), "r");
  if (!f) return;
  app_traj tr = {0};
  ml_status st = app_traj_read(&tr, f, "fuzz.csv", k_fps, err);
  fclose(f);
  if (fuzz_ok(st, err)) check_accepted(&tr);
  app_traj_free(&tr);
}

FUZZ_TARGET(parse)
