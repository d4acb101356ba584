/* microlift/core/spline_law.h: spline control laws (nodes) (part of microlift.h). */
#ifndef MICROLIFT_CORE_SPLINE_LAW_H
#define MICROLIFT_CORE_SPLINE_LAW_H

#include "microlift/core/aircraft.h"
#include "microlift/core/status.h"
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

enum { ML_LAW_MAX_NODES = 64 };
/* What a control-law file may ask for: node times within the longest flight (a scenario's
 * duration_s is at most a day), at most this many table rows, and a spline law's rows for
 * readers (ml_control_table) at most this many samples (every 0.01 s, or sparser for a long
 * law), so that a file of a few bytes cannot ask for gigabytes. */
#define ML_LAW_MAX_TIME_S 86400.0
enum { ML_TABLE_MAX_ROWS = 2000000, ML_LAW_MAX_SAMPLES = 100000 };

/* Spline-node control law: for each control (de, da, dr) the values at n nodes t_0 < ... <
 * t_{n-1} (the optimizer uses n equally spaced nodes over [0, T], both ends included), joined
 * by a natural cubic spline (GSL cspline), clipped to +-limit, held beyond the end nodes.
 * Evaluated at RK4 stage times through ml_control_source (at = ml_spline_law_at). Evaluation
 * changes nothing, so one law may be shared between threads. */
typedef struct ml_spline_law {
  int n;                            /* nodes per control, 3..ML_LAW_MAX_NODES */
  double t[ML_LAW_MAX_NODES];       /* node times, s, increasing */
  double node[3][ML_LAW_MAX_NODES]; /* de, da, dr at the nodes, deg */
  double limit[3];                  /* |de|, |da|, |dr| clip, deg */
  void *spline[3];                  /* GSL gsl_spline per control, owned */
  int zero[3];                      /* the control's nodes are all +0 (set by update) */
} ml_spline_law;

/* Allocate a law of n nodes over [0, T] (t_k = k T / (n - 1)) with all node values 0. */
ml_status ml_spline_law_init(ml_spline_law *law, int n, double T_s, const double limit_deg[3],
                             ml_error *err);

/* Rebuild the splines after law->node (or law->t) changed. */
void ml_spline_law_update(ml_spline_law *law);

void ml_spline_law_free(ml_spline_law *law);

ml_controls ml_spline_law_at(const void *law, double t_s);

/* The control-law file in node form (what `optimize` writes; ml_control_table_load reads it):
 *   # law = spline-nodes
 *   # limits_deg = DE,DA,DR          (optional: the clip; default none)
 *   t_s,de_deg,da_deg,dr_deg
 *   one row per node (numbers written with 17 digits, so the law is read back bit for bit)
 *   # law = sampled                  (optional: the law sampled for people and plots; ignored
 *   t_s,de_deg,da_deg,dr_deg          when reading)
 *   rows ...
 * comment lines (#) anywhere. */
int ml_spline_law_is_node_file(const char *text);

ml_status ml_spline_law_parse(ml_spline_law *law, const char *text, const char *source,
                              ml_error *err);

/* Write the node form; comment (may be NULL, may hold several lines) goes first as # lines;
 * sample_s > 0 adds the sampled section at that interval. Returns 0, or -1 on a write error. */
int ml_spline_law_write(FILE *f, const ml_spline_law *law, const char *comment, double sample_s);

#ifdef __cplusplus
}
#endif

#endif
