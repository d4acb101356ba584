/* app_traj.h: the reader of a trajectory CSV (as `microlift sim --csv` writes it) for
 * `render`: the columns a picture needs, found by header name, each value bounded, and the
 * renderer's pose at any time between two rows. Built with the renderer (cmd_render.c) and
 * into its fuzz target. */
#ifndef MICROLIFT_APP_TRAJ_H
#define MICROLIFT_APP_TRAJ_H

#include <stdio.h>

#include "mlrender.h"

/* The columns (the first seven required; absent optional ones read 0, V_mps NAN). */
enum {
  TRAJ_T,
  TRAJ_X,
  TRAJ_Y,
  TRAJ_H,
  TRAJ_PHI,
  TRAJ_THETA,
  TRAJ_PSI,
  TRAJ_V,
  TRAJ_HT,
  TRAJ_CLM,
  TRAJ_U,
  TRAJ_NZ,
  TRAJ_FM,
  TRAJ_FMX,
  TRAJ_FMY,
  TRAJ_FMZ,
  TRAJ_TE,
  TRAJ_NETTO,
  TRAJ_ML, /* what the audio vario follows */
  TRAJ_ALPHA,
  TRAJ_BETA, /* the air's direction: where the yaw string streams */
  TRAJ_NCOL
};

/* What a file may ask for: rows, bytes a line, frames at the frame rate given. */
enum {
  TRAJ_MAX_ROWS = 1000000,  /* 128 MB of rows: a 5000 s flight at every 5 ms step */
  TRAJ_MAX_LINE = 65536,    /* bytes a line */
  TRAJ_MAX_FRAMES = 360000, /* 3 h 20 min at 30 frames a second */
};

typedef struct app_traj {
  int n;          /* rows, at least 1 once read */
  int has_vector; /* the F_m vector's columns are there */
  int has_tone;   /* the audio vario's columns are there */
  double (*row)[TRAJ_NCOL];
} app_traj;

/* The largest |value| of column col a file may hold (the positions reach twice a scenario's
 * start range; the scene draws that near the origin). */
double app_traj_max_abs(int col);

/* Read the CSV text of f (named path in messages) into tr (zeroed before, freed with
 * app_traj_free on every path). Times must increase and span at most TRAJ_MAX_FRAMES frames
 * at fps. ML_EINPUT names path:line(:column) and what is wrong; ML_ERUNTIME: memory or a
 * read error. */
ml_status app_traj_read(app_traj *tr, FILE *f, const char *path, double fps, ml_error *err);
/* The same from the file at path. */
ml_status app_traj_load(app_traj *tr, const char *path, double fps, ml_error *err);
void app_traj_free(app_traj *tr);

/* The pose of row k, or between rows k and k+1 at time t (angles along the short way):
 * what the file says, the attitude's rotation from its Euler angles; V_start where the file
 * has no V_mps. */
void app_traj_pose(const app_traj *tr, int k, double t, double V_start, mlv_pose *p);

#endif
