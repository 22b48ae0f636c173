#include "ray_lanes.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "ray_lanes_body.h"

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
};
#endif

void cast_scalar(RayLanes& rays, const RayTargets& targets) {
  lanes::CastBody<Scalar>::cast(rays, targets);
}

#if defined(__SSE2__)
void cast_sse2(RayLanes& rays, const RayTargets& targets) {
  lanes::CastBody<Sse2>::cast(rays, targets);
}
#endif

SimdLevel detect() {
#if defined(SWARM_AVX2_KERNELS)
  if (__builtin_cpu_supports("avx2")) return SimdLevel::kAvx2;
#endif
#if defined(__SSE2__)
  return SimdLevel::kSse2;
#else
  return SimdLevel::kScalar;
#endif
}

std::atomic<int>& current_level() {
  static std::atomic<int> level{static_cast<int>(best_simd_level())};
  return level;
}

}  // namespace

namespace lanes {
double ray_box_one(Vec2 origin, Vec2 dir, double max_t, const Box2& box) {
  return ray_box(origin, dir, max_t, box);
}
}  // namespace lanes

SimdLevel best_simd_level() {
  static const SimdLevel best = detect();
  return best;
}

SimdLevel simd_level() {
  return static_cast<SimdLevel>(current_level().load(std::memory_order_relaxed));
}

SimdLevel set_simd_level(SimdLevel level) {
  const SimdLevel best = best_simd_level();
  if (static_cast<int>(level) > static_cast<int>(best)) level = best;
  current_level().store(static_cast<int>(level), std::memory_order_relaxed);
  return level;
}

const char* simd_level_name(SimdLevel level) {
  switch (level) {
    case SimdLevel::kScalar:
      return "scalar";
    case SimdLevel::kSse2:
      return "sse2";
    case SimdLevel::kAvx2:
      return "avx2";
  }
  return "?";
}

CastKernel cast_kernel(SimdLevel level) {
  const int l = std::min(static_cast<int>(level), static_cast<int>(best_simd_level()));
#if defined(SWARM_AVX2_KERNELS)
  if (l >= static_cast<int>(SimdLevel::kAvx2)) return kCastAvx2;
#endif
#if defined(__SSE2__)
  if (l >= static_cast<int>(SimdLevel::kSse2)) return cast_sse2;
#endif
  (void)l;
  return cast_scalar;
}

}  // namespace swarm
