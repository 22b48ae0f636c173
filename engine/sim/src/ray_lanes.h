// The eight IR rays of one robot as lanes, cast against a robot's candidate boxes and team-mates
// in one kernel: scalar, SSE2 (every x86-64) and AVX2 (chosen at run time where the CPU has it).
// Every lane does the scalar tests' operations (ray_box(), ray_circle() and the nearest-hit
// rule) in their order, so every level gives the same results bit for bit.
#pragma once

#include <algorithm>

#include "swarm/base.h"
#include "swarm/epuck.h"
#include "swarm/geometry.h"

namespace swarm {

struct RayLanes {
  // in: origins and unit directions (world frame), and the range each ray starts with
  alignas(32) double ox[kNumIr], oy[kNumIr], dx[kNumIr], dy[kNumIr];
  alignas(32) double dist[kNumIr];  // in: the range; out: the nearest hit or the range
  // out: 1 where a ray hit something, then what (IrHit::Kind) and its index, as doubles
  // (exact small integers: the lanes select them as they select the distances)
  alignas(32) double found[kNumIr], kind[kNumIr], id[kNumIr];
  // scratch: the reciprocal directions, set by the kernel at the first axis-aligned box
  alignas(32) double inv_x[kNumIr], inv_y[kNumIr];
};

// What one robot's rays are cast against: statics[boxes[0..num_boxes)] in that order (the
// nearest hit of a ray wins; of equal ones, the first), then robots[mates[..]] as circles.
struct RayTargets {
  const Box2* statics;
  const int* boxes;
  int num_boxes;
  const Vec2* robots;
  const int* mates;
  int num_mates;
  double radius_m;
};

using CastKernel = void (*)(RayLanes& rays, const RayTargets& targets);

// The IR mounts (epuck_ir_mounts()) as lanes: positions and directions in the body frame.
struct IrMountLanes {
  alignas(32) double x[kNumIr], y[kNumIr], dir_x[kNumIr], dir_y[kNumIr];
};
const IrMountLanes& ir_mount_lanes();

// Where a robot at (x, y) with heading (c, s) points its rays: origins p + rotate(mount),
// directions rotate(direction), each at the full range (the scalar formulas, in lanes).
struct RayAim {
  double range_m;
  double x, y, c, s;
};
using AimKernel = void (*)(RayLanes& rays, const RayAim& aim);

// The kernels of a level (the best below it that this build and CPU have).
CastKernel cast_kernel(SimdLevel level);
AimKernel aim_kernel(SimdLevel level);

// The best of a kernel's builds at or below `level` and best_simd_level() (avx2 may be null:
// a build without the AVX2 file).
template <class K>
K kernel_for(SimdLevel level, K scalar, K sse2, K avx2) {
  const int l = std::min(static_cast<int>(level), static_cast<int>(best_simd_level()));
  if (avx2 && l >= static_cast<int>(SimdLevel::kAvx2)) return avx2;
  if (sse2 && l >= static_cast<int>(SimdLevel::kSse2)) return sse2;
  return scalar;
}

namespace lanes {
// ray_box() out of line, for rotated boxes (rare: the kernels take them one ray at a time)
double ray_box_one(Vec2 origin, Vec2 dir, double max_t, const Box2& box);
}  // namespace lanes

#if defined(SWARM_AVX2_KERNELS)
extern const CastKernel kCastAvx2;  // lanes_avx2.cc
extern const AimKernel kAimAvx2;
#endif

}  // namespace swarm
