// Tests for engine/sim/src/uniform_grid.cc.
#include "uniform_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "swarm/rng.h"

namespace swarm {
namespace {

TEST(UniformGrid, QueriesReturnEveryPointInRange) {
  UniformGrid grid({{-1, -1}, {1, 1}}, 0.15);
  Rng rng(4);
  std::vector<Vec2> pts;
  for (int i = 0; i < 300; ++i) pts.push_back({rng.uniform(-1, 1), rng.uniform(-1, 1)});
  grid.build(pts);
  for (int q = 0; q < 200; ++q) {
    const Vec2 c{rng.uniform(-1, 1), rng.uniform(-1, 1)};
    std::vector<int> found;
    grid.query(c, 0.14, [&](int i) { found.push_back(i); });
    for (int i = 0; i < 300; ++i) {
      const Vec2 d = pts[i] - c;
      if (std::abs(d.x) <= 0.14 && std::abs(d.y) <= 0.14) {
        EXPECT_NE(std::find(found.begin(), found.end(), i), found.end());
      }
    }
  }
}

}  // namespace
}  // namespace swarm
