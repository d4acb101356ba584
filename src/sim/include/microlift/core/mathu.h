/* microlift/core/mathu.h: small vector and matrix math (mlu_) (part of microlift.h). */
#ifndef MICROLIFT_CORE_MATHU_H
#define MICROLIFT_CORE_MATHU_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

void mlu_cross(const double a[3], const double b[3], double out[3]);
double mlu_dot(const double a[3], const double b[3]);
double mlu_norm(const double a[3]);
void mlu_mat_vec(const double m[3][3], const double v[3], double out[3]);
void mlu_mat_t_vec(const double m[3][3], const double v[3], double out[3]);
/* Word wrap: the length of the first line of s in at most width bytes, broken at the last
 * space that fits (a word longer than width is cut at width; trailing spaces dropped); *next
 * is where the rest begins, its leading spaces skipped. The one wrapper of the help text and the
 * terminal's panels. */
size_t mlu_wrap_line(const char *s, size_t width, const char **next);
/* FNV-1a, 64 bits, of n bytes at p, continuing from h (ML_FNV_START for a new hash): the
 * one hash of the state (ml_state_hash) and of the tests' pinned results. */
#define ML_FNV_START 1469598103934665603ull
uint64_t mlu_fnv1a(uint64_t h, const void *p, size_t n);
/* Cholesky factor of a symmetric positive definite 3x3 matrix (lower triangle in l).
 * Returns 0, or -1 if the matrix is not positive definite. */
int mlu_chol3(const double a[3][3], double l[3][3]);
/* Solve (l l^T) x = b for x, with l from mlu_chol3. */
void mlu_chol3_solve(const double l[3][3], const double b[3], double x[3]);
/* Earth-to-body rotation L of docs/model.md section 2 from 3-2-1 Euler angles (rad). */
void mlu_euler_to_dcm(double phi, double theta, double psi, double L[3][3]);
/* Unit quaternion (scalar first) of the same attitude, and back. */
void mlu_euler_to_quat(double phi, double theta, double psi, double q[4]);
void mlu_quat_to_dcm(const double q[4], double L[3][3]);
void mlu_dcm_to_euler(const double L[3][3], double *phi, double *theta, double *psi);
/* The angle equal to a modulo 2 pi that is nearest to ref. */
double mlu_unwrap(double a, double ref);
/* An angle in degrees to (-180, 180]. */
double mlu_wrap180_deg(double a);

#ifdef __cplusplus
}
#endif

#endif
