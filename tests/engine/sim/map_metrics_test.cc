// Tests for engine/sim/src/map_metrics.cc on hand-made grids.
#include "swarm/mapping.h"

#include <gtest/gtest.h>

namespace swarm {
namespace {

// A 10 x 10 grid whose truth has an obstacle block at i, j in [4, 5].
struct Scene {
  OccupancyGrid g;
  std::vector<uint8_t> truth;
  Scene() {
    g.width = g.height = 10;
    g.log_odds.assign(100, 0);
    g.visited.assign(100, 0);
    truth.assign(100, 0);
    for (int j = 4; j <= 5; ++j)
      for (int i = 4; i <= 5; ++i) truth[g.index(i, j)] = 1;
  }
};

TEST(MapMetrics, EmptyMapCoversNothing) {
  Scene s;
  const MapMetrics m = score_map(s.g, s.truth);
  EXPECT_EQ(m.coverage, 0.0);
  EXPECT_EQ(m.occupied_recall, 0.0);
  EXPECT_EQ(m.occupied_precision, 1.0);  // nothing claimed
  EXPECT_EQ(m.true_surface, 4);          // every block cell touches free floor
}

TEST(MapMetrics, CoverageCountsExploredFreeCells) {
  Scene s;
  for (int k = 0; k < 48; ++k)
    if (!s.truth[k]) s.g.log_odds[k] = -1000;  // the first rows seen free
  s.g.visited[99] = 1;
  const MapMetrics m = score_map(s.g, s.truth);
  // 48 cells minus the 2 block cells among them, plus the visited one
  EXPECT_NEAR(m.coverage, 47.0 / 96.0, 1e-12);
}

TEST(MapMetrics, PrecisionAndRecallWithOneCellTolerance) {
  Scene s;
  s.g.log_odds[s.g.index(3, 4)] = 1000;  // next to the block: counts as right
  s.g.log_odds[s.g.index(5, 5)] = 1000;  // on the block
  s.g.log_odds[s.g.index(0, 0)] = 1000;  // far away: wrong
  const MapMetrics m = score_map(s.g, s.truth);
  EXPECT_EQ(m.mapped_occupied, 3);
  EXPECT_NEAR(m.occupied_precision, 2.0 / 3.0, 1e-12);
  // (3,4) is within one cell of (4,4) and (4,5); (5,5) covers all four block cells
  EXPECT_NEAR(m.occupied_recall, 1.0, 1e-12);
}

TEST(MapMetrics, OccupiedCellsDoNotCountAsCoverage) {
  Scene s;
  s.g.log_odds[0] = 1000;
  EXPECT_EQ(score_map(s.g, s.truth).coverage, 0.0);
}

TEST(CommGraph, ConnectedOnlyWhenEveryoneIsLinked) {
  std::vector<SensorFrame> f(4);
  for (int i = 0; i < 4; ++i) f[i].robot = i;
  EXPECT_FALSE(comm_connected(f));
  f[0].rab = {{1, 0.1, 0}};
  f[2].rab = {{3, 0.1, 0}};
  EXPECT_FALSE(comm_connected(f));  // two pairs
  f[3].rab = {{1, 0.2, 0}};         // one direction is enough
  EXPECT_TRUE(comm_connected(f));
  EXPECT_TRUE(comm_connected(std::vector<SensorFrame>(1)));
}

}  // namespace
}  // namespace swarm
