/* microlift/core/aero.h: the aerodynamic table (part of microlift.h). */
#ifndef MICROLIFT_CORE_AERO_H
#define MICROLIFT_CORE_AERO_H

#include "microlift/core/status.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { ML_AERO_NA = 11, ML_AERO_NB = 7 }; /* nodes after mirroring in beta */
enum { ML_CX, ML_CY, ML_CZ, ML_CL, ML_CM, ML_CN, ML_NCOEF };

/* Tensor-product natural cubic spline of the six body-axis coefficients over
 * alpha = -25..25 deg (step 5) and beta = -15..15 deg (step 5, mirrored from beta >= 0).
 * Built once with GSL's gsl_spline2d (bicubic); evaluation uses the same interpolant stored
 * as Hermite patches per cell, so the hot path is a few dozen multiplies (tested equal to
 * gsl_spline2d_eval). */
typedef struct ml_aero_table {
  double alpha_deg[ML_AERO_NA];
  double beta_deg[ML_AERO_NB];
  double node[ML_NCOEF][ML_AERO_NA][ML_AERO_NB]; /* mirrored table values */
  /* patch[i][j][w][k]: Hermite data of cell (i, j) for coefficient k: w = 0..3 corner values
   * f, 4..7 f_a * da, 8..11 f_b * db, 12..15 f_ab * da * db (corner c = (i + c%2, j + c/2));
   * the six coefficients innermost so one set of weights serves all six */
  double patch[ML_AERO_NA - 1][ML_AERO_NB - 1][16][ML_NCOEF];
  double CL_alpha_per_rad;        /* slope of C_L = -Cz cos a + Cx sin a at alpha = beta = 0 */
  double d_alpha, d_beta;         /* grid steps, deg: the data's edges over 5 and 3 steps */
  double inv_d_alpha, inv_d_beta; /* 1 / d_alpha, 1 / d_beta: a cell's coordinate is a product */
} ml_aero_table;

/* The data's edges, deg: |alpha| <= alpha_deg[NA - 1], |beta| <= beta_deg[NB - 1]. */
static inline double ml_aero_alpha_max(const ml_aero_table *t) {
  return t->alpha_deg[ML_AERO_NA - 1];
}
static inline double ml_aero_beta_max(const ml_aero_table *t) {
  return t->beta_deg[ML_AERO_NB - 1];
}

/* Parse the Table 1 CSV text (source names it in messages) and build the spline, on the
 * paper's grid (edges 25 and 15 deg). */
ml_status ml_aero_table_build(ml_aero_table *t, const char *csv_text, const char *source,
                              ml_error *err);
/* The same on a grid of the given edges: alpha = -alpha_max..alpha_max in 10 steps, beta =
 * 0..beta_max in 3 (the aircraft file's aero_alpha_max_deg, aero_beta_max_deg). */
ml_status ml_aero_table_build_grid(ml_aero_table *t, const char *csv_text, const char *source,
                                   double alpha_max_deg, double beta_max_deg, ml_error *err);
/* The table's spline at (alpha, beta) in degrees; outside the table the edge value is held
 * (the raw interpolant: the flight model uses ml_aero_coefficients, which extends the data to
 * the whole envelope) and *outside (if not NULL) is set to 1, else 0. */
void ml_aero_eval(const ml_aero_table *t, double alpha_deg, double beta_deg, double coef[ML_NCOEF],
                  int *outside);
/* Same, with the partial derivatives d/dalpha and d/dbeta (per degree). */
void ml_aero_eval_deriv(const ml_aero_table *t, double alpha_deg, double beta_deg,
                        double coef[ML_NCOEF], double d_alpha[ML_NCOEF], double d_beta[ML_NCOEF]);

#ifdef __cplusplus
}
#endif

#endif
