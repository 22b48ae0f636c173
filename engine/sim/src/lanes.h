// Lane types for the engine's kernels, written once over them (ray_lanes_body.h,
// map_lanes_body.h): one lane, two of SSE2 and, in a file built with -mavx2, four of AVX2.
// They live in an unnamed namespace, so each file that includes this has its own, and every
// kernel instantiated over them is local to its file: the AVX2 file's code can never stand in
// for another file's (and run on a CPU without AVX2).
//
// Each provides D (its doubles) and M (its lane masks); load, store, set1, add, sub, mul, div,
// sqrt, abs, min(a, b) = a < b ? a : b, max(a, b) = a > b ? a : b, lt, le, ge, gt, eq, band, bor,
// bandnot(a, b) = !a & b, select(m, a, b) = m ? a : b, bits(m) (one bit per lane) and
// store_int(p, v) and trunc(v): each lane truncated to an int (and back to a double) where it
// fits one (elsewhere INT_MIN, or anything: callers use only lanes that fit).
#pragma once

#include <climits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace swarm {
namespace {

// one lane: the scalar tests' operations as written
struct Scalar {
  static constexpr int kWidth = 1;
  using D = double;
  using M = bool;
  static D load(const double* p) { return *p; }
  static void store(double* p, D v) { *p = v; }
  static D set1(double v) { return v; }
  static D add(D a, D b) { return a + b; }
  static D sub(D a, D b) { return a - b; }
  static D mul(D a, D b) { return a * b; }
  static D div(D a, D b) { return a / b; }
  static D sqrt(D a) { return __builtin_sqrt(a); }
  static D min(D a, D b) { return a < b ? a : b; }
  static D max(D a, D b) { return a > b ? a : b; }
  static M lt(D a, D b) { return a < b; }
  static M le(D a, D b) { return a <= b; }
  static M ge(D a, D b) { return a >= b; }
  static M eq(D a, D b) { return a == b; }
  static M band(M a, M b) { return a && b; }
  static M bor(M a, M b) { return a || b; }
  static M bandnot(M a, M b) { return !a && b; }
  static D select(M m, D a, D b) { return m ? a : b; }
  static int bits(M m) { return m; }
  static D abs(D a) { return __builtin_fabs(a); }
  static M gt(D a, D b) { return a > b; }
  static void store_int(int* p, D v) {
    *p = v > -2147483649.0 && v < 2147483648.0 ? static_cast<int>(v) : INT_MIN;
  }
  static D trunc(D v) { return v > -2147483649.0 && v < 2147483648.0 ? static_cast<int>(v) : v; }
};

#if defined(__SSE2__)
// two lanes (minpd and maxpd return their second operand unless the first is less / greater:
// min() and max() as defined above)
struct Sse2 {
  static constexpr int kWidth = 2;
  using D = __m128d;
  using M = __m128d;
  static D load(const double* p) { return _mm_load_pd(p); }
  static void store(double* p, D v) { _mm_store_pd(p, v); }
  static D set1(double v) { return _mm_set1_pd(v); }
  static D add(D a, D b) { return _mm_add_pd(a, b); }
  static D sub(D a, D b) { return _mm_sub_pd(a, b); }
  static D mul(D a, D b) { return _mm_mul_pd(a, b); }
  static D div(D a, D b) { return _mm_div_pd(a, b); }
  static D sqrt(D a) { return _mm_sqrt_pd(a); }
  static D min(D a, D b) { return _mm_min_pd(a, b); }
  static D max(D a, D b) { return _mm_max_pd(a, b); }
  static M lt(D a, D b) { return _mm_cmplt_pd(a, b); }
  static M le(D a, D b) { return _mm_cmple_pd(a, b); }
  static M ge(D a, D b) { return _mm_cmpge_pd(a, b); }
  static M eq(D a, D b) { return _mm_cmpeq_pd(a, b); }
  static M band(M a, M b) { return _mm_and_pd(a, b); }
  static M bor(M a, M b) { return _mm_or_pd(a, b); }
  static M bandnot(M a, M b) { return _mm_andnot_pd(a, b); }
  static D select(M m, D a, D b) { return _mm_or_pd(_mm_and_pd(m, a), _mm_andnot_pd(m, b)); }
  static int bits(M m) { return _mm_movemask_pd(m); }
  static D abs(D a) { return _mm_andnot_pd(_mm_set1_pd(-0.0), a); }
  static M gt(D a, D b) { return _mm_cmpgt_pd(a, b); }
  static void store_int(int* p, D v) {
    const __m128i i = _mm_cvttpd_epi32(v);  // two ints in the low half
    p[0] = _mm_cvtsi128_si32(i);
    p[1] = _mm_cvtsi128_si32(_mm_srli_si128(i, 4));
  }
  static D trunc(D v) { return _mm_cvtepi32_pd(_mm_cvttpd_epi32(v)); }
};
#endif

#if defined(__AVX2__)
struct Avx2 {
  static constexpr int kWidth = 4;
  using D = __m256d;
  using M = __m256d;
  static D load(const double* p) { return _mm256_load_pd(p); }
  static void store(double* p, D v) { _mm256_store_pd(p, v); }
  static D set1(double v) { return _mm256_set1_pd(v); }
  static D add(D a, D b) { return _mm256_add_pd(a, b); }
  static D sub(D a, D b) { return _mm256_sub_pd(a, b); }
  static D mul(D a, D b) { return _mm256_mul_pd(a, b); }
  static D div(D a, D b) { return _mm256_div_pd(a, b); }
  static D sqrt(D a) { return _mm256_sqrt_pd(a); }
  static D min(D a, D b) { return _mm256_min_pd(a, b); }
  static D max(D a, D b) { return _mm256_max_pd(a, b); }
  // ordered, as SSE2's cmplt / cmple / cmpge / cmpeq: false where either is NaN
  static M lt(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_LT_OS); }
  static M le(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_LE_OS); }
  static M ge(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_GE_OS); }
  static M eq(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_EQ_OQ); }
  static M band(M a, M b) { return _mm256_and_pd(a, b); }
  static M bor(M a, M b) { return _mm256_or_pd(a, b); }
  static M bandnot(M a, M b) { return _mm256_andnot_pd(a, b); }
  static D select(M m, D a, D b) { return _mm256_blendv_pd(b, a, m); }
  static int bits(M m) { return _mm256_movemask_pd(m); }
  static D abs(D a) { return _mm256_andnot_pd(_mm256_set1_pd(-0.0), a); }
  static M gt(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_GT_OS); }
  // (cvttpd2dq gives INT_MIN where a lane does not fit, as the scalar type does)
  static void store_int(int* p, D v) {
    _mm_storeu_si128(reinterpret_cast<__m128i*>(p), _mm256_cvttpd_epi32(v));
  }
  static D trunc(D v) { return _mm256_cvtepi32_pd(_mm256_cvttpd_epi32(v)); }
};
#endif

}  // namespace
}  // namespace swarm
