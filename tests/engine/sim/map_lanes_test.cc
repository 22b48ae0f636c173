// Tests for engine/sim/src/map_lanes.cc and its AVX2 kernels in lanes_avx2.cc: a robot's rays
// set up in lanes give, at every SIMD level, exactly the scalar code's origins, ends, cells and
// fast-walk starts (SharedMapper's ray geometry, trace()'s conversion, fast_walk_start()).
#include "map_lanes.h"

#include <gtest/gtest.h>

#include <cstring>

#include "swarm/mapping.h"
#include "swarm/rng.h"

namespace swarm {
namespace {

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

MapRayFrame test_frame() {
  MapRayFrame f;
  f.range_m = 0.07;
  f.origin_x_m = -0.63, f.origin_y_m = -1.03, f.inv_res = 1.0 / 0.01, f.pad = 8;
  f.fast_max_x = 141.0, f.fast_max_y = 221.0;  // a 1.26 x 2.06 m map of 1 cm cells, padded
  return f;
}

TEST(MapLanes, EveryLevelSetsUpTheRaysAsTheScalarCodeBitForBit) {
  const MapRayFrame f = test_frame();
  const auto& mounts = epuck_ir_mounts();
  Rng rng(38);
  int inside = 0, outside = 0, flat = 0, walks = 0;
  for (int round = 0; round < 20000; ++round) {
    // poses over the map and past its margin, so that some rays leave the fast walk's region
    const Pose2 q{rng.uniform(-0.75, 0.75), rng.uniform(-1.15, 1.15), rng.uniform(-kPi, kPi)};
    const double c = std::cos(q.yaw_rad), s = std::sin(q.yaw_rad);
    // the caller's ends: a return at some distance, or an end straight above the origin
    double dist[kNumIr];
    int shape[kNumIr];
    for (int k = 0; k < kNumIr; ++k) {
      shape[k] = static_cast<int>(rng.below(4));
      dist[k] = rng.uniform(0.0, 0.07);
    }
    for (int level = 0; level <= static_cast<int>(best_simd_level()); ++level) {
      const MapLaneKernels kern = map_lane_kernels(static_cast<SimdLevel>(level));
      MapRays m;
      kern.ends(m, f, q.x_m, q.y_m, c, s);
      for (int k = 0; k < kNumIr; ++k) {
        const Vec2 o = q.position() + rotate(mounts[k].position_m, c, s);
        const Vec2 d = rotate(mounts[k].direction, c, s);
        const Vec2 e = o + d * f.range_m;
        ASSERT_TRUE(same_bits(m.ox[k], o.x) && same_bits(m.oy[k], o.y) && same_bits(m.dx[k], d.x) &&
                    same_bits(m.dy[k], d.y) && same_bits(m.ex[k], e.x) && same_bits(m.ey[k], e.y))
            << "level " << level << ", round " << round << ", ray " << k;
        if (shape[k] == 1) {
          const Vec2 p = o + d * dist[k];
          m.ex[k] = p.x, m.ey[k] = p.y;
        } else if (shape[k] == 2) {
          m.ex[k] = m.ox[k], m.ey[k] = m.oy[k] + dist[k];  // no step along x
        } else if (shape[k] == 3) {
          m.ex[k] = m.ox[k] - dist[k], m.ey[k] = m.oy[k];  // none along y
        }
      }
      kern.cells(m, f);
      for (int k = 0; k < kNumIr; ++k) {
        const double fx = (m.ox[k] - f.origin_x_m) * f.inv_res + f.pad;
        const double fy = (m.oy[k] - f.origin_y_m) * f.inv_res + f.pad;
        const double tx = (m.ex[k] - f.origin_x_m) * f.inv_res + f.pad;
        const double ty = (m.ey[k] - f.origin_y_m) * f.inv_res + f.pad;
        ASSERT_TRUE(same_bits(m.fx[k], fx) && same_bits(m.fy[k], fy) && same_bits(m.tx[k], tx) &&
                    same_bits(m.ty[k], ty))
            << "level " << level << ", round " << round << ", ray " << k;
        const bool in = (fx >= 1.0) & (fy >= 1.0) & (tx >= 1.0) & (ty >= 1.0) &
                        (fx < f.fast_max_x) & (tx < f.fast_max_x) & (fy < f.fast_max_y) &
                        (ty < f.fast_max_y);
        ASSERT_EQ((m.inside >> k & 1) != 0, in) << "level " << level << ", round " << round;
        if (level == 0) (in ? inside : outside) += 1;
        if (!in) continue;
        const FastWalkStart w = fast_walk_start(fx, fy, tx, ty);
        ASSERT_TRUE(
            m.i[k] == w.i && m.j[k] == w.j && m.ie[k] == w.ie && m.je[k] == w.je &&
            static_cast<int64_t>(m.t_x[k]) == w.t_x && static_cast<int64_t>(m.t_y[k]) == w.t_y &&
            static_cast<int64_t>(m.d_x[k]) == w.d_x && static_cast<int64_t>(m.d_y[k]) == w.d_y)
            << "level " << level << ", round " << round << ", ray " << k;
        if (level == 0) {
          flat += tx == fx || ty == fy;
          walks += w.cells > 0;
        }
      }
    }
  }
  // the comparison covered both paths, axis-parallel rays and real walks
  EXPECT_GT(inside, 100000);
  EXPECT_GT(outside, 5000);
  EXPECT_GT(flat, 20000);
  EXPECT_GT(walks, 50000);
}

}  // namespace
}  // namespace swarm
