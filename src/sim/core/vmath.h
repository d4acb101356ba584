/* vmath.h: the elementary functions of the equations of motion on GCC vectors, lane by lane
 * (atan2: the flight's angles of attack and sideslip, its heading; pow near 1: the ISA
 * density's temperature ratio to its power, atmosphere_lanes.h; sin: the wind bands' sin^2
 * and its slope; exp: the thermals' columns, wind.c).
 *
 * Why our own rather than libm's: a flight stepped alone and the same flight stepped in a
 * batch lane (batch.c) must get the same bits, so both must do the same operations. libm is
 * scalar, and the vector variants of glibc's libmvec differ from it, and from each other
 * between SSE2, AVX2 and AVX-512, in their last bits. Here each function is one sequence of
 * IEEE additions, products, quotients and exact bit operations, a select per lane where
 * lanes differ (atan2's one branch chooses between two sequences that give every lane the
 * same value), so it gives the same bits in any lane of any vector width, compiled for any
 * x86-64 level (-ffp-contract=off: no fused multiply-adds). The single step calls the same
 * code on two-lane vectors (dynamics.c, step.c).
 *
 * The method and coefficients are fdlibm's (Sun Microsystems, freely redistributable; the
 * same in FreeBSD's msun and musl): atan's polynomial (s_atan.c) with atan2's quadrants
 * (e_atan2.c); log's (e_log.c) and exp's (e_exp.c) polynomials for pow and exp; sine's and cosine's
 * (k_sin.c, k_cos.c) after the reduction by pi/2 in three parts (e_rem_pio2.c) for sin. The
 * error stays within two units in the last place of libm's value (tests/sim/test_vmath.c
 * measures it against libm).
 *
 * Include with VM_D defined as a GCC vector of doubles and VM_I as the int64_t vector of
 * the same size; the functions are static, named mlv_. */
#ifndef VM_D
#error "define VM_D (a vector of doubles) and VM_I (int64_t lanes of its size) first"
#endif
#include <immintrin.h>
#include <math.h>
#include <stdint.h>

/* inlined always: a call would pass vectors in registers its caller's target may lack (an
 * eight-lane copy compiled for SSE2 beside one for AVX-512, whose ABIs differ) */
#ifndef MLV_INLINE
#define MLV_INLINE static inline __attribute__((always_inline))
#endif

/* a in every lane (a - 0 keeps the sign of a zero, as 0 + a would not) */
MLV_INLINE VM_D mlv_splat(double a) { return a - (VM_D){0}; }

/* a where mask is set, b where it is clear. The masks here are comparisons' (a lane all ones
 * or all zeros), so a blend by each lane's sign bit, where the copy has one, is the same
 * select in one instruction for three. */
MLV_INLINE VM_D mlv_select(VM_I mask, VM_D a, VM_D b) {
#if defined(__AVX__)
  if (sizeof(VM_D) == 32) {
    union {
      VM_D v;
      __m256d m;
    } ua = {a}, ub = {b}, um = {(VM_D)mask}, r;
    r.m = _mm256_blendv_pd(ub.m, ua.m, um.m);
    return r.v;
  }
#endif
#if defined(__SSE4_1__)
  if (sizeof(VM_D) == 16) {
    union {
      VM_D v;
      __m128d m;
    } ua = {a}, ub = {b}, um = {(VM_D)mask}, r;
    r.m = _mm_blendv_pd(ub.m, ua.m, um.m);
    return r.v;
  }
#endif
  return (VM_D)(((VM_I)a & mask) | ((VM_I)b & ~mask));
}

/* The sign bit's operations below in the floating-point instructions where the copy has them
 * (and, and-not, or of doubles): the integer vector forms compile to the integer unit's, whose
 * results reach the next floating-point operation a cycle late on some processors, in the
 * chain of dependent operations from the speed to the angles. The same bits. */
#if defined(__AVX__)
#define MLV_BITS_256(expr)                                                                         \
  if (sizeof(VM_D) == 32) {                                                                        \
    union {                                                                                        \
      VM_D v;                                                                                      \
      __m256d m;                                                                                   \
    } ua = {a}, us = {s}, r;                                                                       \
    const __m256d sign = _mm256_set1_pd(-0.0);                                                     \
    (void)us;                                                                                      \
    r.m = (expr);                                                                                  \
    return r.v;                                                                                    \
  }
#else
#define MLV_BITS_256(expr)
#endif
#define MLV_BITS_128(expr)                                                                         \
  if (sizeof(VM_D) == 16) {                                                                        \
    union {                                                                                        \
      VM_D v;                                                                                      \
      __m128d m;                                                                                   \
    } ua = {a}, us = {s}, r;                                                                       \
    const __m128d sign = _mm_set1_pd(-0.0);                                                        \
    (void)us;                                                                                      \
    r.m = (expr);                                                                                  \
    return r.v;                                                                                    \
  }

MLV_INLINE VM_D mlv_abs(VM_D a) {
  const VM_D s = a;
  MLV_BITS_256(_mm256_andnot_pd(sign, ua.m))
  MLV_BITS_128(_mm_andnot_pd(sign, ua.m))
  (void)s;
  return (VM_D)((VM_I)a & INT64_MAX);
}

/* |a| with the sign bit of s */
MLV_INLINE VM_D mlv_copysign(VM_D a, VM_D s) {
  MLV_BITS_256(_mm256_or_pd(_mm256_andnot_pd(sign, ua.m), _mm256_and_pd(sign, us.m)))
  MLV_BITS_128(_mm_or_pd(_mm_andnot_pd(sign, ua.m), _mm_and_pd(sign, us.m)))
  return (VM_D)(((VM_I)a & INT64_MAX) | ((VM_I)s & INT64_MIN));
}
#undef MLV_BITS_256
#undef MLV_BITS_128

/* 1 where every lane of mask is set (a comparison's mask: all bits or none; the lanes' sign
 * bits in one move where the copy has it, not an extraction and an AND a lane) */
MLV_INLINE int mlv_all(VM_I mask) {
#if defined(__AVX__)
  if (sizeof(VM_I) == 32) {
    union {
      VM_I v;
      __m256d m;
    } u = {mask};
    return _mm256_movemask_pd(u.m) == 15;
  }
#endif
  if (sizeof(VM_I) == 16) {
    union {
      VM_I v;
      __m128d m;
    } u = {mask};
    return _mm_movemask_pd(u.m) == 3;
  }
  VM_I a = mask;
  for (int l = 1; l < (int)(sizeof(VM_I) / sizeof(int64_t)); l++) a &= mask[l];
  return a[0] == -1;
}

/* fdlibm's atan polynomial s1 + s2 of u: atan(u) = u - u (s1 + s2) on |u| <= 7/16. Its
 * coefficients, summed by Estrin's scheme (pairs, then pairs of pairs by w^2 and w^4) rather
 * than fdlibm's Horner chains: the angles of attack and sideslip lead each stage's chain of
 * dependent operations into the aero table, and this one is three products and adds long
 * where Horner's is five. The terms fall off by w = u^4 <= 0.037 a step, so the rounding of
 * either order stays below a unit of the last place of u (s1 + s2); test_vmath measures the
 * sum against libm's atan2. */
MLV_INLINE VM_D mlv_atan_poly(VM_D u) {
  static const double aT[11] = {
      3.33333333333329318027e-01,  -1.99999999998764832476e-01, 1.42857142725034663711e-01,
      -1.11111104054623557880e-01, 9.09088713343650656196e-02,  -7.69187620504482999495e-02,
      6.66107313738753120669e-02,  -5.83357013379057348645e-02, 4.97687799461593236017e-02,
      -3.65315727442169155270e-02, 1.62858201153657823623e-02};
  const VM_D z = u * u, w = z * z, w2 = w * w, w4 = w2 * w2;
  const VM_D s1 =
      z * (((aT[0] + w * aT[2]) + w2 * (aT[4] + w * aT[6])) + w4 * (aT[8] + w * aT[10]));
  const VM_D s2 = w * (((aT[1] + w * aT[3]) + w2 * (aT[5] + w * aT[7])) + w4 * aT[9]);
  return s1 + s2;
}

/* atan2(y, x): t = min/max of |x|, |y| in [0, 1]; above tan(pi/8), atan(t) = pi/4 +
 * atan((t - 1) / (t + 1)), one quotient either way; fdlibm's odd polynomial on |u| <= 7/16;
 * then pi/2 - r where |y| > |x|, pi - r where x is negative (its sign bit), and y's sign. */
MLV_INLINE VM_D mlv_atan2(VM_D y, VM_D x) {
  const double pio4_hi = 7.85398163397448278999e-01, pio4_lo = 3.06161699786838301793e-17;
  const double pio2_hi = 1.57079632679489655800e+00, pio2_lo = 6.12323399573676603587e-17;
  const double pi_hi = 3.14159265358979311600e+00, pi_lo = 1.22464679914735317720e-16;
  const VM_D ax = mlv_abs(x), ay = mlv_abs(y);
  const VM_I swap = (VM_I)(ay > ax);
  /* every lane with 0 <= |y| <= tan(pi/8) x, x > 0 (the angles of attack and sideslip in
   * flight): u = |y| / x, and the selects below would each keep r; a branch that is not taken
   * leaves them, and what they wait for, off the chain of dependent operations */
  const VM_I near =
      ~swap & ~(VM_I)(ay > 0.41421356237309503 * ax) & ~(VM_I)(ax == 0.0) & ~((VM_I)x >> 63);
  if (mlv_all(near)) {
    const VM_D u = ay / ax;
    return mlv_copysign(mlv_splat(0.0) - ((u * mlv_atan_poly(u) - 0.0) - u), y);
  }
  const VM_D num = mlv_select(swap, ax, ay), den = mlv_select(swap, ay, ax);
  const VM_I big = (VM_I)(num > 0.41421356237309503 * den);
  VM_D u = mlv_select(big, num - den, num) / mlv_select(big, num + den, den);
  u = mlv_select((VM_I)(den == 0.0), mlv_splat(0.0), u); /* atan2(+-0, +-0) */
  const VM_D off_hi = mlv_select(big, mlv_splat(pio4_hi), mlv_splat(0.0));
  const VM_D off_lo = mlv_select(big, mlv_splat(pio4_lo), mlv_splat(0.0));
  VM_D r = off_hi - ((u * mlv_atan_poly(u) - off_lo) - u);
  r = mlv_select(swap, pio2_hi - (r - pio2_lo), r);
  r = mlv_select((VM_I)x < 0, pi_hi - (r - pi_lo), r);
  return mlv_copysign(r, y);
}

/* e^(zh + zl) for |zh| <= 708 and zl below a unit of zh's last place: fdlibm's exp (e_exp.c)
 * of zh with zl taken into its reduced argument (r = zh - k ln 2 + zl, k = zh / ln 2
 * rounded, ln 2 in two parts), and 2^k set in the exponent's bits. */
MLV_INLINE VM_D mlv_exp_parts(VM_D zh, VM_D zl) {
  const double P[5] = {1.66666666666666019037e-01, -2.77777777770155933842e-03,
                       6.61375632143793436117e-05, -1.65339022054652515390e-06,
                       4.13813679705723846039e-08};
  const double ln2_hi = 6.93147180369123816490e-01, ln2_lo = 1.90821492927058770002e-10;
  const double inv_ln2 = 1.44269504088896338700e+00;
  const VM_D kt = zh * inv_ln2 + 0x1.8p52, k = kt - 0x1.8p52; /* k = zh / ln 2 rounded */
  const VM_D hi = zh - k * ln2_hi, lo = k * ln2_lo - zl, r = hi - lo;
  const VM_D t = r * r, c = r - t * (P[0] + t * (P[1] + t * (P[2] + t * (P[3] + t * P[4]))));
  const VM_D ex = 1.0 - ((lo - (r * c) / (2.0 - c)) - hi);
  const VM_I ki = (VM_I)kt - (VM_I)mlv_splat(0x1.8p52);
  return ex * (VM_D)((ki + 1023) << 52);
}

/* e^x for |x| <= 708 (fdlibm's, above), libm's exp lane by lane beyond (NaN too) */
MLV_INLINE VM_D mlv_exp(VM_D x) {
  VM_D out = mlv_exp_parts(x, mlv_splat(0.0));
  const VM_I in = (VM_I)(mlv_abs(x) <= 708.0);
  if (!mlv_all(in))
    for (int l = 0; l < (int)(sizeof(VM_D) / sizeof(double)); l++)
      if (!in[l]) out[l] = exp(x[l]);
  return out;
}

/* x^y for x in [2^-1/2, 2^1/2] and |y| <= 16 (the ISA's T / T0 from 17 km below sea level to
 * 13 km above, to the power g / (lapse R)), libm's pow lane by lane elsewhere (NaN too).
 * log x = f + g with f = x - 1 exact there and g fdlibm's log1p terms (f - hfsq + s (hfsq
 * + R), the leading f kept apart); y log x = p + e + y g, with y f = p + e exactly (Dekker's
 * product: halves of 26 bits, whose products are exact), summed into zh + zl; then fdlibm's
 * exp of zh with zl taken into its reduced argument, and 2^k set in the exponent's bits. */
MLV_INLINE VM_D mlv_pow_near1(VM_D x, double y) {
  const double Lg[7] = {6.666666666666735130e-01, 3.999999999940941908e-01,
                        2.857142874366239149e-01, 2.222219843214978396e-01,
                        1.818357216161805012e-01, 1.531383769920937332e-01,
                        1.479819860511658591e-01};
  const double split = 134217729.0; /* 2^27 + 1 */
  const VM_D f = x - 1.0, s = f / (2.0 + f), z = s * s, w = z * z;
  const VM_D t1 = w * (Lg[1] + w * (Lg[3] + w * Lg[5]));
  const VM_D t2 = z * (Lg[0] + w * (Lg[2] + w * (Lg[4] + w * Lg[6])));
  const VM_D hfsq = 0.5 * f * f, g = s * (hfsq + (t2 + t1)) - hfsq;
  const double cy = split * y, yh = cy - (cy - y), yl = y - yh;
  const VM_D cf = split * f, fh = cf - (cf - f), fl = f - fh, p = y * f;
  const VM_D e = ((yh * fh - p) + yh * fl + yl * fh) + yl * fl, q = y * g;
  const VM_D zh = p + q, zl = ((p - zh) + q) + e; /* |q| <= |p|: the sum's error exactly */
  VM_D out = mlv_exp_parts(zh, zl);
  const VM_I in = (VM_I)(x >= 0.70710678118654757) & (VM_I)(x <= 1.4142135623730951);
  if (!mlv_all(in))
    for (int l = 0; l < (int)(sizeof(VM_D) / sizeof(double)); l++)
      if (!in[l]) out[l] = pow(x[l], y);
  return out;
}

/* sin x for |x| <= 2^19 pi (libm's sin lane by lane beyond, NaN and infinities too). fdlibm's
 * reduction (e_rem_pio2.c for |x| < 2^20 pi/2), its two tests a select each: x = n pi/2 + y0
 * + y1 with n = x 2/pi rounded, pi/2 in parts of 33 bits (each product by n exact), the
 * rounding error of each difference carried on; a second part where the first difference
 * cancelled more than 16 bits, a third past 49. Then fdlibm's sine and cosine polynomials on
 * |y0| <= pi/4 (musl's forms), the one n's parity asks for, negated where n mod 4 >= 2. */
MLV_INLINE VM_D mlv_sin(VM_D x) {
  const double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
               S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
               S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
               C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
               C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double invpio2 = 6.36619772367581382433e-01, pio2_1 = 1.57079632673412561417e+00,
               pio2_1t = 6.07710050650619224932e-11, pio2_2 = 6.07710050630396597660e-11,
               pio2_2t = 2.02226624879595063154e-21, pio2_3 = 2.02226624871116645580e-21,
               pio2_3t = 8.47842766036889956997e-32;
  const VM_D kt = x * invpio2 + 0x1.8p52, fn = kt - 0x1.8p52; /* n = x 2/pi rounded */
  const VM_I ex = ((VM_I)x >> 52) & 0x7ff;
  VM_D r = x - fn * pio2_1, w = fn * pio2_1t; /* r exact: fn pio2_1 has at most 53 bits */
  VM_I more = ex - (((VM_I)(r - w) >> 52) & 0x7ff) > 16;
  VM_D t = r, u = fn * pio2_2, rn = t - u, wn = fn * pio2_2t - ((t - rn) - u);
  r = mlv_select(more, rn, r), w = mlv_select(more, wn, w);
  more &= ex - (((VM_I)(r - w) >> 52) & 0x7ff) > 49;
  t = r, u = fn * pio2_3, rn = t - u, wn = fn * pio2_3t - ((t - rn) - u);
  r = mlv_select(more, rn, r), w = mlv_select(more, wn, w);
  const VM_D y0 = r - w, y1 = (r - y0) - w;
  const VM_D z = y0 * y0, zz = z * z, v = z * y0;
  const VM_D rs = S2 + z * (S3 + z * S4) + z * zz * (S5 + z * S6);
  const VM_D ks = y0 - ((z * (0.5 * y1 - v * rs) - y1) - v * S1);
  const VM_D rc = z * (C1 + z * (C2 + z * C3)) + zz * zz * (C4 + z * (C5 + z * C6));
  const VM_D hz = 0.5 * z, wc = 1.0 - hz, kc = wc + (((1.0 - wc) - hz) + (z * rc - y0 * y1));
  const VM_I n = (VM_I)kt - (VM_I)mlv_splat(0x1.8p52);
  VM_D out = mlv_select((n & 1) != 0, kc, ks);
  out = (VM_D)((VM_I)out ^ (((n & 2) != 0) & INT64_MIN)); /* negated where n mod 4 >= 2 */
  const VM_I in = (VM_I)(mlv_abs(x) <= 0x1.921fb54442d18p+20);
  if (!mlv_all(in))
    for (int l = 0; l < (int)(sizeof(VM_D) / sizeof(double)); l++)
      if (!in[l]) out[l] = sin(x[l]);
  return out;
}
