// Tests for engine/sim/src/ray_lanes.cc and its AVX2 kernels in lanes_avx2.cc: a robot's eight
// rays cast in lanes give, at every SIMD level, exactly what the scalar ray_box() and
// ray_circle() give one ray at a time with the nearest-hit rule.
#include "ray_lanes.h"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "swarm/controller.h"
#include "swarm/rng.h"

namespace swarm {
namespace {

struct Scene {
  std::vector<Box2> statics;
  std::vector<int> boxes;  // candidates, in the order the rays meet them
  std::vector<Vec2> robots;
  std::vector<int> mates;
  double radius_m = 0.037;
  RayLanes rays;
};

// Rays from around a point among boxes (most axis-aligned, as walls are; some rotated), some
// starting on a face or inside, some exactly axis-parallel (a zero component of either sign,
// which takes the slab test's flat branch), and team-mates' circles, some around a ray's origin.
Scene random_scene(Rng& rng) {
  Scene sc;
  const Vec2 c{rng.uniform(-1, 1), rng.uniform(-1, 1)};
  const int nb = static_cast<int>(rng.below(6));
  for (int k = 0; k < nb; ++k) {
    const double yaw = rng.below(4) == 0 ? rng.uniform(-kPi, kPi) : 0.0;
    const Vec2 at = c + Vec2{rng.uniform(-0.12, 0.12), rng.uniform(-0.12, 0.12)};
    sc.statics.push_back(make_box(at, {rng.uniform(0.003, 0.08), rng.uniform(0.003, 0.08)}, yaw));
    sc.boxes.push_back(k);
  }
  if (nb > 1 && rng.below(3) == 0) std::swap(sc.boxes[0], sc.boxes[1]);  // not in index order
  const int nm = static_cast<int>(rng.below(5));
  for (int j = 0; j < nm; ++j) {
    sc.robots.push_back(c + Vec2{rng.uniform(-0.12, 0.12), rng.uniform(-0.12, 0.12)});
    sc.mates.push_back(j);
  }
  sc.radius_m = rng.uniform(0.01, 0.05);
  RayLanes& r = sc.rays;
  for (int s = 0; s < kNumIr; ++s) {
    r.ox[s] = c.x + rng.uniform(-0.05, 0.05);
    r.oy[s] = c.y + rng.uniform(-0.05, 0.05);
    const double a = rng.uniform(-kPi, kPi);
    r.dx[s] = std::cos(a), r.dy[s] = std::sin(a);
    switch (rng.below(8)) {
      case 0:
        r.dx[s] = 0.0, r.dy[s] = 1.0;
        break;
      case 1:
        r.dx[s] = -0.0, r.dy[s] = -1.0;
        break;
      case 2:
        r.dx[s] = 1.0, r.dy[s] = -0.0;
        break;
      case 3:  // on a face of the first box
        if (!sc.statics.empty() && sc.statics[0].cos_yaw == 1.0)
          r.ox[s] = sc.statics[0].center.x + sc.statics[0].half_extents.x;
        break;
      default:
        break;
    }
    r.dist[s] = rng.uniform(0.0, 0.15);
  }
  return sc;
}

// one ray at a time: the reference the kernels must equal
std::vector<IrHit> reference(const Scene& sc) {
  std::vector<IrHit> out(kNumIr);
  const RayLanes& r = sc.rays;
  for (int s = 0; s < kNumIr; ++s) {
    IrHit h{r.dist[s], IrHit::kNone, -1};
    auto offer = [&](double t, IrHit::Kind k, int id) {
      if (t >= 0.0 && (h.kind == IrHit::kNone || t < h.distance_m)) h = IrHit{t, k, id};
    };
    const Vec2 o{r.ox[s], r.oy[s]}, d{r.dx[s], r.dy[s]};
    for (int k : sc.boxes) offer(ray_box(o, d, h.distance_m, sc.statics[k]), IrHit::kStatic, k);
    for (int j : sc.mates)
      offer(ray_circle(o, d, h.distance_m, sc.robots[j], sc.radius_m), IrHit::kRobot, j);
    out[s] = h;
  }
  return out;
}

std::vector<IrHit> cast_at(SimdLevel level, Scene sc) {
  cast_kernel(level)(
      sc.rays, RayTargets{sc.statics.data(), sc.boxes.data(), static_cast<int>(sc.boxes.size()),
                          sc.robots.data(), sc.mates.data(), static_cast<int>(sc.mates.size()),
                          sc.radius_m});
  std::vector<IrHit> out(kNumIr);
  const RayLanes& r = sc.rays;
  for (int s = 0; s < kNumIr; ++s)
    out[s] = r.found[s] != 0.0
                 ? IrHit{r.dist[s], static_cast<IrHit::Kind>(static_cast<int>(r.kind[s])),
                         static_cast<int>(r.id[s])}
                 : IrHit{r.dist[s], IrHit::kNone, -1};
  return out;
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

std::vector<SimdLevel> levels() {
  std::vector<SimdLevel> out;
  for (SimdLevel l : {SimdLevel::kScalar, SimdLevel::kSse2, SimdLevel::kAvx2})
    if (static_cast<int>(l) <= static_cast<int>(best_simd_level())) out.push_back(l);
  return out;
}

TEST(RayLanes, EveryLevelCastsAsTheScalarTestsBitForBit) {
  Rng rng(11);
  int static_hits = 0, robot_hits = 0, flat_hits = 0, zero_hits = 0, rotated_hits = 0;
  for (int round = 0; round < 40000; ++round) {
    const Scene sc = random_scene(rng);
    const std::vector<IrHit> want = reference(sc);
    for (SimdLevel level : levels()) {
      const std::vector<IrHit> got = cast_at(level, sc);
      for (int s = 0; s < kNumIr; ++s) {
        ASSERT_TRUE(same_bits(got[s].distance_m, want[s].distance_m) &&
                    got[s].kind == want[s].kind && got[s].id == want[s].id)
            << simd_level_name(level) << ", round " << round << ", ray " << s << ": "
            << got[s].distance_m << " (" << static_cast<int>(got[s].kind) << " " << got[s].id
            << ") against " << want[s].distance_m << " (" << static_cast<int>(want[s].kind) << " "
            << want[s].id << ")";
      }
    }
    for (int s = 0; s < kNumIr; ++s) {
      static_hits += want[s].kind == IrHit::kStatic;
      robot_hits += want[s].kind == IrHit::kRobot;
      zero_hits += want[s].kind != IrHit::kNone && want[s].distance_m == 0.0;
      flat_hits += want[s].kind == IrHit::kStatic && (sc.rays.dx[s] == 0.0 || sc.rays.dy[s] == 0.0);
      rotated_hits += want[s].kind == IrHit::kStatic && sc.statics[want[s].id].cos_yaw != 1.0;
    }
  }
  // the comparison covered every branch, with hits and misses
  EXPECT_GT(static_hits, 20000);
  EXPECT_GT(robot_hits, 20000);
  EXPECT_GT(flat_hits, 2000);
  EXPECT_GT(zero_hits, 2000);
  EXPECT_GT(rotated_hits, 2000);
}

TEST(RayLanes, EveryLevelAimsTheRaysAsTheScalarFormulas) {
  RayAim aim;
  const auto& mounts = epuck_ir_mounts();
  aim.range_m = 0.07;
  Rng rng(13);
  for (int round = 0; round < 20000; ++round) {
    const Vec2 p{rng.uniform(-3, 3), rng.uniform(-3, 3)};
    const double yaw = rng.uniform(-kPi, kPi);
    aim.x = p.x, aim.y = p.y, aim.c = std::cos(yaw), aim.s = std::sin(yaw);
    for (SimdLevel level : levels()) {
      RayLanes r;
      aim_kernel(level)(r, aim);
      for (int k = 0; k < kNumIr; ++k) {
        // (the caster's and the mapper's scalar formulas)
        const Vec2 o = p + rotate(mounts[k].position_m, aim.c, aim.s);
        const Vec2 d = rotate(mounts[k].direction, aim.c, aim.s);
        ASSERT_TRUE(same_bits(r.ox[k], o.x) && same_bits(r.oy[k], o.y) && same_bits(r.dx[k], d.x) &&
                    same_bits(r.dy[k], d.y) && same_bits(r.dist[k], aim.range_m))
            << simd_level_name(level) << ", round " << round << ", ray " << k;
      }
    }
  }
}

TEST(RayLanes, TheLevelIsChosenOncePerCasterAndClampedToTheCpu) {
  const SimdLevel was = simd_level();
  EXPECT_EQ(set_simd_level(SimdLevel::kScalar), SimdLevel::kScalar);
  EXPECT_EQ(simd_level(), SimdLevel::kScalar);
  EXPECT_EQ(set_simd_level(SimdLevel::kAvx2), best_simd_level());
#if defined(__x86_64__)
  EXPECT_GE(static_cast<int>(best_simd_level()), static_cast<int>(SimdLevel::kSse2));
#endif
  set_simd_level(was);
}

}  // namespace
}  // namespace swarm
