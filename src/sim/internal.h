/* internal.h: what the library's own files share and its users do not need. */
#ifndef MICROLIFT_INTERNAL_H
#define MICROLIFT_INTERNAL_H

#include "microlift.h"

/* Derivatives of x with controls ctl. winds = 0 evaluates in calm air whatever the model's
 * fields (for the glide trim). Returns 1 if the aerodynamic data was left. psi_ref (rad) is
 * the continuous heading to unwrap the reported psi against. */
int mli_deriv(const ml_model *m, const ml_xvec *x, ml_controls ctl, int winds, double psi_ref,
              ml_xvec *dx, ml_derived *d);

/* Sum of the model's wind fields at r. */
void mli_wind(const ml_model *m, const double r[3], double w[3], double grad[3][3]);

/* Glide trim on a model assumed finished (mass factors set). */
ml_status mli_trim_glide(const ml_model *m, double V, double h, ml_glide_trim *out,
                         ml_error *err);

#endif
