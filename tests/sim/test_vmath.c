/* test_vmath.c: the step's own elementary functions (src/sim/core/vmath.h) against libm's,
 * in units in the last place; and the same bits in
 * a two-lane and an eight-lane vector (the single step's and the batch's widths). A failure
 * means a wrong coefficient or reduction (an error of many units), a special value mishandled
 * (zeros, signs, NaN), or lanes that do not compute alike. */
#include <stdint.h>

#include "microlift.h"
#include "test.h"

/* the functions twice: for eight lanes under other names, then for two */
typedef double v2d __attribute__((vector_size(16)));
typedef int64_t v2i __attribute__((vector_size(16)));
typedef double v8d __attribute__((vector_size(64)));
typedef int64_t v8i __attribute__((vector_size(64)));
/* static functions on eight-lane vectors without AVX-512: their ABI concerns no caller
 * outside this file */
#pragma GCC diagnostic ignored "-Wpsabi"
#define VM_D v8d
#define VM_I v8i
#define mlv_splat w8_splat
#define mlv_select w8_select
#define mlv_abs w8_abs
#define mlv_copysign w8_copysign
#define mlv_atan2 w8_atan2
#define mlv_all w8_all
#define mlv_atan_poly w8_atan_poly
#define mlv_pow_near1 w8_pow_near1
#define mlv_sin w8_sin
#define mlv_exp_parts w8_exp_parts
#define mlv_exp w8_exp
#include "vmath.h"
#undef mlv_splat
#undef mlv_select
#undef mlv_abs
#undef mlv_copysign
#undef mlv_atan2
#undef mlv_all
#undef mlv_atan_poly
#undef mlv_pow_near1
#undef mlv_sin
#undef mlv_exp_parts
#undef mlv_exp
#undef VM_D
#undef VM_I
#define VM_D v2d
#define VM_I v2i
#include "vmath.h"

#include "atmosphere_lanes.h"

/* |a - b| in units in the last place of b (b finite, nonzero; 0 if both are equal) */
static double ulps(double a, double b) {
  if (a == b) return 0.0;
  double u = nextafter(fabs(b), INFINITY) - fabs(b);
  return fabs(a - b) / u;
}

static uint64_t g_rng = 0x9e3779b97f4a7c15ull;
static double uniform(double lo, double hi) { /* xorshift64*, [lo, hi) */
  g_rng ^= g_rng >> 12, g_rng ^= g_rng << 25, g_rng ^= g_rng >> 27;
  return lo + (hi - lo) * (double)((g_rng * 2685821657736338717ull) >> 11) * 0x1p-53;
}

static int same_bits(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

/* atan2 over the four quadrants, both near-axis regions and the reduction's threshold
 * (|y| / |x| = tan(pi/8)): within 2 units of libm (fdlibm's 1, plus the rounding of pi/2 - r
 * where |y| > |x|), and libm's special values */
TEST(vmath_atan2_against_libm) {
  double worst = 0.0;
  for (int i = 0; i < 200000; i++) {
    double y = uniform(-10, 10), x = uniform(-10, 10);
    if (i % 4 == 1) y *= 1e-6;
    if (i % 4 == 2) y = x * (0.41421356237309503 + uniform(-1e-6, 1e-6));
    double r = mlv_atan2(mlv_splat(y), mlv_splat(x))[0];
    worst = fmax(worst, ulps(r, atan2(y, x)));
  }
  printf("atan2: worst %.2f ulp\n", worst);
  ENSURE(worst <= 2.0);
  const double sp[][2] = {{0.0, 1.0},  {-0.0, 1.0}, {0.0, -1.0}, {-0.0, -1.0}, {1.0, 0.0},
                          {-1.0, 0.0}, {0.0, 0.0},  {-0.0, 0.0}, {0.0, -0.0},  {1.0, -1.0}};
  for (size_t k = 0; k < sizeof sp / sizeof sp[0]; k++) {
    double y = sp[k][0], x = sp[k][1], r = mlv_atan2(mlv_splat(y), mlv_splat(x))[0];
    ENSURE(ulps(r, atan2(y, x)) <= 1.0 && signbit(r) == signbit(atan2(y, x)));
  }
  ENSURE(isnan(mlv_atan2(mlv_splat(NAN), mlv_splat(1.0))[0]));
}

/* Eight lanes give each lane the bits two lanes give it: the batch's flights are the single
 * step's (the functions must not depend on the vector's width or a lane's neighbours). Eight
 * random lanes nearly always hold one outside 0 <= |y| <= tan(pi/8) x, which takes atan2's
 * general sequence, while a splat inside it takes the branch (a failure there: the two
 * sequences differ). */
TEST(vmath_lanes_agree) {
  for (int i = 0; i < 20000; i++) {
    v8d a, b;
    for (int l = 0; l < 8; l++) a[l] = uniform(-50, 50), b[l] = uniform(-50, 50);
    a[i % 8] = i % 3 ? a[i % 8] : 0.0;
    v8d at = w8_atan2(a, b);
    for (int l = 0; l < 8; l++)
      ENSURE(same_bits(at[l], mlv_atan2(mlv_splat(a[l]), mlv_splat(b[l]))[0]));
    v8d x;
    for (int l = 0; l < 8; l++) x[l] = uniform(0.6, 1.5); /* across the domain's edges */
    v8d pw = w8_pow_near1(x, 5.2558);
    for (int l = 0; l < 8; l++) ENSURE(same_bits(pw[l], mlv_pow_near1(mlv_splat(x[l]), 5.2558)[0]));
    for (int l = 0; l < 8; l++) x[l] = uniform(-10, 10) * (l == i % 8 ? 3e5 : 1.0);
    v8d sn = w8_sin(x); /* (a lane beyond the domain among them at times) */
    for (int l = 0; l < 8; l++) ENSURE(same_bits(sn[l], mlv_sin(mlv_splat(x[l]))[0]));
    v8d ex = w8_exp(x * 100.0); /* (beyond the domain at times) */
    for (int l = 0; l < 8; l++) ENSURE(same_bits(ex[l], mlv_exp(mlv_splat(x[l] * 100.0))[0]));
  }
}

/* pow near 1 (the ISA's temperature ratio T / T0 to the power g / (lapse R), and other powers
 * |y| <= 8) across its domain [2^-1/2, 2^1/2]: within a unit of libm's for the density's
 * power, two for the others (a failure: a wrong coefficient, a lost low part of y log x, or
 * the reduction's k off by one, each an error of many units); outside the domain, and at
 * NaN, libm's own value */
TEST(vmath_pow_near1_against_libm) {
  const double isa = ML_G0 / (0.0065 * 287.05287), lo = 0.70710678118654757,
               hi = 1.4142135623730951;
  double worst = 0.0, worst_y = 0.0;
  for (int i = 0; i < 200000; i++) {
    double x = uniform(lo, hi), y = uniform(-8.0, 8.0);
    if (i % 8 == 0) x = 1.0 + uniform(-1e-9, 1e-9); /* where log x ~ x - 1 */
    worst = fmax(worst, ulps(mlv_pow_near1(mlv_splat(x), isa)[0], pow(x, isa)));
    worst_y = fmax(worst_y, ulps(mlv_pow_near1(mlv_splat(x), y)[0], pow(x, y)));
  }
  printf("pow near 1: worst %.2f ulp (the density's power), %.2f (|y| <= 8)\n", worst, worst_y);
  ENSURE(worst <= 1.0);
  ENSURE(worst_y <= 2.0);
  ENSURE(mlv_pow_near1(mlv_splat(1.0), isa)[0] == 1.0);
  const double out[] = {0.5, 0.7, 1.5, 3.0, 0.0};
  for (size_t k = 0; k < sizeof out / sizeof out[0]; k++)
    ENSURE(same_bits(mlv_pow_near1(mlv_splat(out[k]), isa)[0], pow(out[k], isa)));
  ENSURE(isnan(mlv_pow_near1(mlv_splat(NAN), isa)[0]));
}

/* The ISA troposphere's density by its cells (atmosphere_lanes.h) against the closed form
 * p0 (T / T0)^(g / (lapse R)) / (R T) evaluated in extended precision with the model's
 * constants, over the cells (random heights, and each cell's edges, where the series is
 * farthest from its middle): within 6 units in the last place, where the closed form in
 * double is within 10 (its T / T0 is rounded before the power of 4.26). A failure: a wrong
 * coefficient or one left out (an error of 200 units or more), a cell read for another's
 * heights, or a jump at an edge. Below the cells the closed form itself; NaN stays NaN. */
TEST(isa_cells_against_the_closed_form) {
  const long double n = (long double)ML_G0 / ((long double)MLI_ISA_LAPSE * MLI_ISA_R);
  double worst = 0.0, worst_formula = 0.0;
  for (int i = 0; i < 200000; i++) {
    double h = i < 130 ? MLI_ISA_CELL_LO + MLI_ISA_CELL_M * (i / 2) + (i % 2 ? -1e-9 : 0.0)
                       : uniform(MLI_ISA_CELL_LO, MLI_ISA_H_TOP);
    if (h < MLI_ISA_CELL_LO) h = MLI_ISA_CELL_LO;
    const long double T = (long double)MLI_ISA_T0 - (long double)MLI_ISA_LAPSE * h;
    const long double exact = (long double)MLI_ISA_P0 * powl(T / (long double)MLI_ISA_T0, n) /
                              ((long double)MLI_ISA_R * T);
    const double cells = mlv_isa_troposphere_density(mlv_splat(h))[0];
    const double formula = mlv_isa_density_formula(mlv_splat(h))[0];
    const double ulp = nextafter((double)exact, INFINITY) - (double)exact;
    worst = fmax(worst, (double)(fabsl(cells - exact) / ulp));
    worst_formula = fmax(worst_formula, (double)(fabsl(formula - exact) / ulp));
  }
  printf("ISA density: cells worst %.2f ulp, the closed form in double %.2f ulp\n", worst,
         worst_formula);
  ENSURE(worst <= 6.0);
  ENSURE(ml_isa_density(1000.0) == mlv_isa_troposphere_density(mlv_splat(1000.0))[0]);
  const double below = MLI_ISA_CELL_LO - 0.5;
  ENSURE(same_bits(mlv_isa_troposphere_density(mlv_splat(below))[0],
                   mlv_isa_density_formula(mlv_splat(below))[0]));
  ENSURE(isnan(mlv_isa_troposphere_density(mlv_splat(NAN))[0]));
}

/* sin over the bands' arguments (pi s / H and twice it, s across the band: [0, 2 pi]), over
 * +-1e5 and next to multiples of pi/2 up to the domain's end (2^19 pi), where the reduction
 * cancels most bits: within a unit of libm's (fdlibm's error is below one, glibc's below a
 * half); libm's own value beyond the domain, at infinities and NaN, and the sign of a zero.
 * A failure: a wrong coefficient or quadrant (many units, a wrong sign), or a part of pi/2
 * lost in the reduction (units near the multiples). */
TEST(vmath_sin_against_libm) {
  double worst_band = 0.0, worst_wide = 0.0, worst_near = 0.0;
  for (int i = 0; i < 200000; i++) {
    double a = uniform(0.0, 2.0 * M_PI), x = uniform(-1e5, 1e5);
    worst_band = fmax(worst_band, ulps(mlv_sin(mlv_splat(a))[0], sin(a)));
    worst_wide = fmax(worst_wide, ulps(mlv_sin(mlv_splat(x))[0], sin(x)));
  }
  const double end = 0x1.921fb54442d18p+20; /* 2^19 pi */
  for (int k = -4; k < 4000; k++) {
    double x = (k < 4 ? k : floor(uniform(0.0, end / M_PI_2))) * M_PI_2; /* (rounded) */
    for (int d = 0; d < 5; d++, x = nextafter(x, INFINITY))
      if (x != 0.0) worst_near = fmax(worst_near, ulps(mlv_sin(mlv_splat(x))[0], sin(x)));
  }
  printf("sin: worst %.2f ulp on [0, 2 pi], %.2f on +-1e5, %.2f next to k pi/2\n", worst_band,
         worst_wide, worst_near);
  ENSURE(worst_band <= 1.0);
  ENSURE(worst_wide <= 1.0);
  ENSURE(worst_near <= 1.0);
  ENSURE(mlv_sin(mlv_splat(M_PI))[0] == sin(M_PI)); /* a band's far edge: a = pi */
  ENSURE(same_bits(mlv_sin(mlv_splat(-0.0))[0], -0.0) &&
         same_bits(mlv_sin(mlv_splat(0.0))[0], 0.0));
  const double out[] = {nextafter(end, INFINITY), -1e7, 1e300, INFINITY, -INFINITY};
  for (size_t k = 0; k < sizeof out / sizeof out[0]; k++) {
    double r = mlv_sin(mlv_splat(out[k]))[0], e = sin(out[k]);
    ENSURE(same_bits(r, e) || (isnan(r) && isnan(e)));
  }
  ENSURE(isnan(mlv_sin(mlv_splat(NAN))[0]));
}

/* exp over the thermals' arguments (-d^2 / R^2 within six radii: [-36, 0]) and over its
 * whole domain +-708: within a unit of libm's (fdlibm's error is below one, glibc's below a
 * half), exact at 0; libm's own value beyond, at infinities and NaN. A failure: a wrong
 * coefficient or part of ln 2 (many units), or k off by one (a factor of 2). */
TEST(vmath_exp_against_libm) {
  double worst_col = 0.0, worst_all = 0.0;
  for (int i = 0; i < 200000; i++) {
    double a = uniform(-36.0, 0.0), x = uniform(-708.0, 708.0);
    worst_col = fmax(worst_col, ulps(mlv_exp(mlv_splat(a))[0], exp(a)));
    worst_all = fmax(worst_all, ulps(mlv_exp(mlv_splat(x))[0], exp(x)));
  }
  printf("exp: worst %.2f ulp on [-36, 0], %.2f on +-708\n", worst_col, worst_all);
  ENSURE(worst_col <= 1.0);
  ENSURE(worst_all <= 1.0);
  ENSURE(mlv_exp(mlv_splat(0.0))[0] == 1.0 && mlv_exp(mlv_splat(-0.0))[0] == 1.0);
  const double out[] = {708.5, -708.5, 800.0, -1000.0, INFINITY, -INFINITY};
  for (size_t k = 0; k < sizeof out / sizeof out[0]; k++)
    ENSURE(same_bits(mlv_exp(mlv_splat(out[k]))[0], exp(out[k])));
  ENSURE(isnan(mlv_exp(mlv_splat(NAN))[0]));
}
