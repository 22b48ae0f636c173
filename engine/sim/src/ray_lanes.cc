#include "ray_lanes.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "lanes.h"
#include "ray_lanes_body.h"

namespace swarm {

namespace {

void cast_scalar(RayLanes& rays, const RayTargets& targets) {
  lanes::CastBody<Scalar>::cast(rays, targets);
}

void aim_scalar(RayLanes& rays, const RayAim& aim) {
  lanes::CastBody<Scalar>::aim(rays, aim);
}

#if defined(__SSE2__)
void cast_sse2(RayLanes& rays, const RayTargets& targets) {
  lanes::CastBody<Sse2>::cast(rays, targets);
}

void aim_sse2(RayLanes& rays, const RayAim& aim) {
  lanes::CastBody<Sse2>::aim(rays, aim);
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

AimKernel aim_kernel(SimdLevel level) {
  const int l = std::min(static_cast<int>(level), static_cast<int>(best_simd_level()));
#if defined(SWARM_AVX2_KERNELS)
  if (l >= static_cast<int>(SimdLevel::kAvx2)) return kAimAvx2;
#endif
#if defined(__SSE2__)
  if (l >= static_cast<int>(SimdLevel::kSse2)) return aim_sse2;
#endif
  (void)l;
  return aim_scalar;
}

}  // namespace swarm
