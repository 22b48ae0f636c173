// Tests for engine/sim/src/field_metrics.cc: LCN against geometry, T50/T90 against the coverage,
// the overlap against robots that drive over each other's tracks.
#include "swarm/mapping.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

#include "swarm/controller.h"
#include "swarm/evaluation.h"
#include "test_util.h"

namespace swarm {
namespace {

using testing::open_room;
using testing::quiet_spec;

// The area of two discs of radius r whose centres are d apart.
double two_discs(double r, double d) {
  if (d >= 2 * r) return 2 * kPi * r * r;
  const double lens = 2 * r * r * std::acos(d / (2 * r)) - 0.5 * d * std::sqrt(4 * r * r - d * d);
  return 2 * kPi * r * r - lens;
}

TEST(Lcn, IsTheAreaOfTheLargestLinkedGroup) {
  const double r = kLcnDiscRadius_m, disc = kPi * r * r;
  EXPECT_EQ(largest_covering_network_m2({}, 0.6), 0.0);
  EXPECT_NEAR(largest_covering_network_m2({{0, 0, 0}}, 0.6), disc, 0.005 * disc);
  // linked: the union of the two discs, not their sum
  EXPECT_NEAR(largest_covering_network_m2({{0, 0, 0}, {0.3, 0.1, 0}}, 0.6),
              two_discs(r, std::hypot(0.3, 0.1)), 0.005 * disc);
  // the same pair with a link shorter than their distance: two groups of one disc
  EXPECT_NEAR(largest_covering_network_m2({{0, 0, 0}, {0.3, 0.1, 0}}, 0.2), disc, 0.005 * disc);
  // a chain links through its middle robot (discs 0.55 m apart do not overlap); a far robot is
  // its own group
  EXPECT_NEAR(largest_covering_network_m2({{0, 0, 0}, {0.55, 0, 0}, {1.1, 0, 0}, {5, 5, 0}}, 0.6),
              3 * disc, 0.005 * disc);
}

// The LCN as first written (every disc tested on every row of its group, in robot order): the
// definition the engine's faster row scan must give bit for bit.
double lcn_every_disc_every_row(const std::vector<Pose2>& poses, double link_m, double r) {
  const int n = static_cast<int>(poses.size());
  if (n == 0) return 0.0;
  std::vector<int> parent(n);
  for (int i = 0; i < n; ++i) parent[i] = i;
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const Vec2 d = poses[j].position() - poses[i].position();
      if (dot(d, d) < link_m * link_m) parent[find(i)] = find(j);
    }
  double best = 0.0;
  for (int root = 0; root < n; ++root) {
    if (find(root) != root) continue;
    std::vector<Vec2> group;
    for (int i = 0; i < n; ++i)
      if (find(i) == root) group.push_back(poses[i].position());
    double y0 = group[0].y, y1 = group[0].y;
    for (const Vec2& c : group) y0 = std::min(y0, c.y), y1 = std::max(y1, c.y);
    y0 -= r;
    y1 += r;
    const int rows = static_cast<int>(std::ceil((y1 - y0) / 0.005));
    double area = 0.0;
    for (int k = 0; k < rows; ++k) {
      const double y = y0 + (k + 0.5) * 0.005;
      std::vector<std::pair<double, double>> chords;
      for (const Vec2& c : group) {
        const double dy = y - c.y, h2 = r * r - dy * dy;
        if (h2 <= 0.0) continue;
        const double h = std::sqrt(h2);
        chords.push_back({c.x - h, c.x + h});
      }
      std::sort(chords.begin(), chords.end());
      double end = -1e300, length = 0.0;
      for (const auto& [a, b] : chords) {
        if (a > end) {
          length += b - a;
          end = b;
        } else if (b > end) {
          length += b - end;
          end = b;
        }
      }
      area += length * 0.005;
    }
    best = std::max(best, area);
  }
  return best;
}

TEST(Lcn, TheRowScanGivesTheDefinitionBitForBit) {
  // swarms of 1 to 24 robots, spread or packed, some on a shared row or column and some with a
  // centre on a row's midpoint or a disc's edge on one, and discs thinner than a row
  Rng rng(36);
  int linked_groups = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int n = 1 + static_cast<int>(rng.below(24));
    const double spread = rng.uniform(0.05, 3.0);
    const double r = trial % 10 == 9 ? rng.uniform(0.0005, 0.004) : kLcnDiscRadius_m;
    std::vector<Pose2> poses;
    for (int i = 0; i < n; ++i) {
      Pose2 p{rng.uniform(-spread, spread), rng.uniform(-spread, spread), 0.0};
      if (i > 0 && rng.bernoulli(0.2)) p.y_m = poses[rng.below(i)].y_m;  // a shared row
      if (i > 0 && rng.bernoulli(0.1)) p.x_m = poses[rng.below(i)].x_m;
      if (rng.bernoulli(0.1)) p.y_m = std::round(p.y_m / 0.005) * 0.005 + 0.0025;
      poses.push_back(p);
    }
    const double link = rng.uniform(0.1, 1.5);
    const double want = lcn_every_disc_every_row(poses, link, r);
    const double got = largest_covering_network_m2(poses, link, r);
    ASSERT_EQ(std::memcmp(&got, &want, sizeof got), 0)
        << "trial " << trial << ": " << got << " against " << want;
    linked_groups += want > kPi * r * r * 1.01;
  }
  EXPECT_GT(linked_groups, 500);  // groups of overlapping discs, not only lone ones
}

TEST(FieldMetrics, OverlapCountsFloorCoveredTwice) {
  // two robots on one line, driving the same way: the one behind drives over the track of the
  // one ahead (overlap near 1); side by side, apart, they share no cell (overlap 0)
  auto overlap = [](std::vector<Pose2> start) {
    SimulationSpec spec = quiet_spec(open_room(1.0), start);
    auto sim = Simulation::create(spec, constant_controllers({3.0, 3.0}));
    EXPECT_TRUE(sim.ok());
    FieldMetricsTracker t(spec.arena, 0.01, spec.epuck.body_radius_m, 0.6, nullptr, true, 10);
    sim.value->add_observer(&t);
    sim.value->run(80);
    return t.result();
  };
  const FieldMetrics behind = overlap({{-0.8, 0.0, 0.0}, {-0.6, 0.0, 0.0}});
  // each track is a stadium 2r wide; they are offset by 0.2 m along x: both tracks' area over
  // their union, minus 1
  const EpuckParams ep;
  const double r = ep.body_radius_m, travel = 80 * 0.1 * 3.0 * ep.wheel_radius_m;
  const double track = 2 * r * travel + kPi * r * r, offset = 2 * r * 0.2;
  EXPECT_NEAR(behind.overlap_rate, 2 * track / (track + offset) - 1.0, 0.03);
  const FieldMetrics apart = overlap({{-0.8, -0.3, 0.0}, {-0.8, 0.3, 0.0}});
  EXPECT_EQ(apart.overlap_rate, 0.0);
  // 0.6 m apart: each its own group at a link of 0.6 m (closer than, not equal)
  EXPECT_NEAR(apart.lcn_final_m2, kPi * kLcnDiscRadius_m * kLcnDiscRadius_m, 0.002);
  EXPECT_EQ(apart.t50_s, -1.0);  // no coverage given
}

TEST(FieldMetrics, T50AndT90FollowTheCoverage) {
  Experiment e;
  e.sim.arena = open_room(0.3);
  e.sim.robots = 4;
  e.sim.rab.enabled = true;
  e.steps = 3000;
  e.fitness.kind = FitnessKind::kExploration;
  int reached = 0;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    const TrialResult r = run_trial(e, braitenberg_controllers(e.sim.epuck), seed);
    ASSERT_TRUE(r.mapped);
    // reached exactly when the final coverage (at the last whole second) is past the mark
    EXPECT_EQ(r.field.t50_s >= 0.0, r.map.coverage >= 0.5) << r.map.coverage;
    if (r.field.t90_s >= 0.0) {
      EXPECT_GE(r.field.t90_s, r.field.t50_s);
    }
    if (r.field.t50_s >= 0.0) {
      EXPECT_GT(r.field.t50_s, 0.0);
      EXPECT_EQ(std::fmod(r.field.t50_s + 1e-9, 1.0) < 1e-6, true) << r.field.t50_s;  // whole s
      ++reached;
    }
    EXPECT_GT(r.field.lcn_mean_m2, 0.0);
  }
  EXPECT_GT(reached, 0);  // a small room is half explored within 300 s
}

}  // namespace
}  // namespace swarm
