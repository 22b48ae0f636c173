// Tests for engine/sim/src/ray_batch.h: the eight rays tested at once give exactly what the scalar
// ray_box() and ray_circle() give one ray at a time.
#include "ray_batch.h"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "swarm/rng.h"

namespace swarm {
namespace {

// Eight rays from around `centre`; some directions are exactly axis-parallel (a zero component,
// of either sign), which takes the slab test's flat branch.
struct Rays {
  alignas(16) double ox[kNumIr], oy[kNumIr], dx[kNumIr], dy[kNumIr], inv_x[kNumIr], inv_y[kNumIr],
      max_t[kNumIr];
};

Rays random_rays(Rng& rng, Vec2 centre) {
  Rays r;
  for (int s = 0; s < kNumIr; ++s) {
    r.ox[s] = centre.x + rng.uniform(-0.1, 0.1);
    r.oy[s] = centre.y + rng.uniform(-0.1, 0.1);
    const double a = rng.uniform(-kPi, kPi);
    r.dx[s] = std::cos(a), r.dy[s] = std::sin(a);
    switch (rng.below(6)) {
      case 0:
        r.dx[s] = 0.0, r.dy[s] = 1.0;
        break;
      case 1:
        r.dx[s] = -0.0, r.dy[s] = -1.0;
        break;
      case 2:
        r.dx[s] = 1.0, r.dy[s] = -0.0;
        break;
      default:
        break;
    }
    r.max_t[s] = rng.uniform(0.0, 0.15);
  }
  // (reciprocals() as cast_ir takes them; a division either way, so the same values)
  reciprocals(r.dx, r.inv_x);
  reciprocals(r.dy, r.inv_y);
  for (int s = 0; s < kNumIr; ++s) {
    EXPECT_EQ(r.inv_x[s], 1.0 / r.dx[s]);
    EXPECT_EQ(r.inv_y[s], 1.0 / r.dy[s]);
  }
  return r;
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

TEST(RayBatch, AnAxisAlignedBoxGivesTheScalarSlabTestsResultsBitForBit) {
  Rng rng(11);
  int hits = 0, flat_hits = 0;
  for (int round = 0; round < 20000; ++round) {
    const Vec2 c{rng.uniform(-1, 1), rng.uniform(-1, 1)};
    const Box2 box = make_box(c, {rng.uniform(0.005, 0.1), rng.uniform(0.005, 0.1)}, 0.0);
    // rays start in, at and around the box, some on its faces exactly
    Rays r = random_rays(rng, c);
    if (round % 7 == 0) r.ox[round % kNumIr] = c.x + box.half_extents.x;
    double got[kNumIr];
    for (double& g : got) g = -1.0;
    aligned_box_hits(box, r.ox, r.oy, r.dx, r.dy, r.inv_x, r.inv_y, r.max_t,
                     [&](int s, double t) { got[s] = t; });
    for (int s = 0; s < kNumIr; ++s) {
      const double want = ray_box({r.ox[s], r.oy[s]}, {r.dx[s], r.dy[s]}, r.max_t[s], box);
      ASSERT_TRUE(same_bits(got[s], want))
          << "round " << round << " ray " << s << ": " << got[s] << " against " << want;
      hits += want >= 0.0;
      flat_hits += want >= 0.0 && (r.dx[s] == 0.0 || r.dy[s] == 0.0);
    }
  }
  // the comparison covered both branches, with hits and misses
  EXPECT_GT(hits, 10000);
  EXPECT_GT(flat_hits, 1000);
}

TEST(RayBatch, ACircleGivesTheScalarTestsResultsBitForBit) {
  Rng rng(12);
  int hits = 0, inside = 0;
  for (int round = 0; round < 20000; ++round) {
    const Vec2 c{rng.uniform(-1, 1), rng.uniform(-1, 1)};
    const double radius = rng.uniform(0.01, 0.05);
    const Rays r = random_rays(rng, c);
    double got[kNumIr];
    for (double& g : got) g = -1.0;
    circle_hits(c, radius, r.ox, r.oy, r.dx, r.dy, r.max_t, [&](int s, double t) { got[s] = t; });
    for (int s = 0; s < kNumIr; ++s) {
      const double want = ray_circle({r.ox[s], r.oy[s]}, {r.dx[s], r.dy[s]}, r.max_t[s], c, radius);
      ASSERT_TRUE(same_bits(got[s], want))
          << "round " << round << " ray " << s << ": " << got[s] << " against " << want;
      hits += want > 0.0;
      inside += want == 0.0;
    }
  }
  EXPECT_GT(hits, 5000);
  EXPECT_GT(inside, 1000);
}

}  // namespace
}  // namespace swarm
