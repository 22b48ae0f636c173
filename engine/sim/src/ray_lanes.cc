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

#if defined(SWARM_AVX2_KERNELS)
const CastKernel kCastAvx2OrNone = kCastAvx2;
const AimKernel kAimAvx2OrNone = kAimAvx2;
#else
const CastKernel kCastAvx2OrNone = nullptr;
const AimKernel kAimAvx2OrNone = nullptr;
#endif
#if defined(__SSE2__)
const CastKernel kCastSse2 = cast_sse2;
const AimKernel kAimSse2 = aim_sse2;
#else
const CastKernel kCastSse2 = nullptr;
const AimKernel kAimSse2 = nullptr;
#endif

CastKernel cast_kernel(SimdLevel level) {
  return kernel_for<CastKernel>(level, cast_scalar, kCastSse2, kCastAvx2OrNone);
}

AimKernel aim_kernel(SimdLevel level) {
  return kernel_for<AimKernel>(level, aim_scalar, kAimSse2, kAimAvx2OrNone);
}

const IrMountLanes& ir_mount_lanes() {
  static const IrMountLanes lanes = [] {
    IrMountLanes m;
    const auto& mounts = epuck_ir_mounts();
    for (int k = 0; k < kNumIr; ++k) {
      m.x[k] = mounts[k].position_m.x, m.y[k] = mounts[k].position_m.y;
      m.dir_x[k] = mounts[k].direction.x, m.dir_y[k] = mounts[k].direction.y;
    }
    return m;
  }();
  return lanes;
}

}  // namespace swarm
