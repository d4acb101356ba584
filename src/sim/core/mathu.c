/* mathu.c: small 3-vector, 3x3 and attitude helpers (mlu_: pure math, no model). */
#include <math.h>
#include <string.h>

#include "internal_core.h"
#include "microlift/core/mathu.h"

void mlu_cross(const double a[3], const double b[3], double out[3]) {
  MLI_CROSS(double, a, b, out);
}

double mlu_dot(const double a[3], const double b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

double mlu_norm(const double a[3]) { return sqrt(mlu_dot(a, a)); }

void mlu_mat_vec(const double m[3][3], const double v[3], double out[3]) {
  double r[3]; /* out may be v */
  MLI_UNROLL
  for (int i = 0; i < 3; i++) r[i] = mlu_dot(m[i], v);
  MLI_UNROLL
  for (int i = 0; i < 3; i++) out[i] = r[i];
}

/* m^T v: the products and sums in the same order as mlu_mat_vec of the transpose */
void mlu_mat_t_vec(const double m[3][3], const double v[3], double out[3]) {
  double mt[3][3];
  MLI_UNROLL
  for (int i = 0; i < 3; i++) {
    MLI_UNROLL
    for (int j = 0; j < 3; j++) mt[i][j] = m[j][i];
  }
  mlu_mat_vec(mt, v, out);
}

size_t mlu_wrap_line(const char *s, size_t width, const char **next) {
  size_t len = strlen(s), cut = len;
  if (width == 0) width = 1;
  if (cut > width) {
    cut = width;
    while (cut > 0 && s[cut] != ' ') cut--;
    if (cut == 0) cut = width;
  }
  const char *rest = s + cut;
  while (*rest == ' ') rest++;
  *next = rest;
  while (cut > 0 && s[cut - 1] == ' ') cut--;
  return cut;
}

uint64_t mlu_fnv1a(uint64_t h, const void *p, size_t n) {
  const unsigned char *b = p;
  for (size_t i = 0; i < n; i++) {
    h ^= b[i];
    h *= 1099511628211ull;
  }
  return h;
}

/* Our own 3x3 Cholesky rather than gsl_linalg_cholesky_decomp1 (which would not allocate on a
 * gsl_matrix_view of this array): M_T^-1 and J^-1 are solved from these factors once per
 * model, and every step multiplies by them, so the pinned state hashes depend on their last
 * bits; GSL's recursive factorization orders the operations its own way (and may change it
 * between versions). Eight lines of arithmetic are a price worth the fixed bits. */
int mlu_chol3(const double a[3][3], double l[3][3]) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) l[i][j] = 0.0;
  for (int j = 0; j < 3; j++) {
    double d = a[j][j];
    for (int k = 0; k < j; k++) d -= l[j][k] * l[j][k];
    if (!(d > 0.0)) return -1;
    l[j][j] = sqrt(d);
    for (int i = j + 1; i < 3; i++) {
      double s = a[i][j];
      for (int k = 0; k < j; k++) s -= l[i][k] * l[j][k];
      l[i][j] = s / l[j][j];
    }
  }
  return 0;
}

void mlu_chol3_solve(const double l[3][3], const double b[3], double x[3]) {
  double y[3];
  for (int i = 0; i < 3; i++) {
    double s = b[i];
    for (int k = 0; k < i; k++) s -= l[i][k] * y[k];
    y[i] = s / l[i][i];
  }
  for (int i = 2; i >= 0; i--) {
    double s = y[i];
    for (int k = i + 1; k < 3; k++) s -= l[k][i] * x[k];
    x[i] = s / l[i][i];
  }
}

void mlu_euler_to_dcm(double phi, double theta, double psi, double L[3][3]) {
  double cF = cos(phi), sF = sin(phi), cT = cos(theta), sT = sin(theta), cP = cos(psi),
         sP = sin(psi);
  L[0][0] = cT * cP;
  L[0][1] = cT * sP;
  L[0][2] = -sT;
  L[1][0] = sF * sT * cP - cF * sP;
  L[1][1] = sF * sT * sP + cF * cP;
  L[1][2] = sF * cT;
  L[2][0] = cF * sT * cP + sF * sP;
  L[2][1] = cF * sT * sP - sF * cP;
  L[2][2] = cF * cT;
}

void mlu_euler_to_quat(double phi, double theta, double psi, double q[4]) {
  double cf = cos(phi / 2), sf = sin(phi / 2), ct = cos(theta / 2), st = sin(theta / 2),
         cp = cos(psi / 2), sp = sin(psi / 2);
  q[0] = cf * ct * cp + sf * st * sp;
  q[1] = sf * ct * cp - cf * st * sp;
  q[2] = cf * st * cp + sf * ct * sp;
  q[3] = cf * ct * sp - sf * st * cp;
}

void mlu_quat_to_dcm(const double q[4], double L[3][3]) {
  double a = q[0], b = q[1], c = q[2], d = q[3];
  L[0][0] = a * a + b * b - c * c - d * d;
  L[0][1] = 2 * (b * c + a * d);
  L[0][2] = 2 * (b * d - a * c);
  L[1][0] = 2 * (b * c - a * d);
  L[1][1] = a * a - b * b + c * c - d * d;
  L[1][2] = 2 * (c * d + a * b);
  L[2][0] = 2 * (b * d + a * c);
  L[2][1] = 2 * (c * d - a * b);
  L[2][2] = a * a - b * b - c * c + d * d;
}

void mlu_dcm_to_euler(const double L[3][3], double *phi, double *theta, double *psi) {
  double s = -L[0][2];
  if (s > 1.0) s = 1.0;
  if (s < -1.0) s = -1.0;
  *theta = asin(s);
  *phi = atan2(L[1][2], L[2][2]);
  *psi = atan2(L[0][1], L[0][0]);
}

double mlu_unwrap(double a, double ref) {
  const double two_pi = 2.0 * M_PI;
  return a + two_pi * floor((ref - a) / two_pi + 0.5);
}

double mlu_wrap180_deg(double a) {
  a = fmod(a, 360.0);
  if (a > 180.0) a -= 360.0;
  if (a <= -180.0) a += 360.0;
  return a;
}
