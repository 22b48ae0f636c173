// The cast kernel with four lanes of AVX2, compiled with -mavx2 (and without FMA: the lanes
// round as the scalar tests do). Only this file's unnamed namespace holds AVX2 code, so no
// function another file calls can come from here: a CPU without AVX2 never runs it.
#include <immintrin.h>

#include "ray_lanes_body.h"

namespace swarm {

namespace {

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
};

void cast_avx2(RayLanes& rays, const RayTargets& targets) {
  lanes::CastBody<Avx2>::cast(rays, targets);
}

}  // namespace

// (data, not a function: taking it runs no code of this file)
extern const CastKernel kCastAvx2 = cast_avx2;

}  // namespace swarm
