// Tests for engine/sim/src/map_inputs.cc: what a robot reads of the shared map.
#include "swarm/controller.h"

#include <gtest/gtest.h>

#include <vector>

#include "swarm/mapping.h"
#include "swarm/neural_network.h"
#include "swarm/rng.h"
#include "test_util.h"

namespace swarm {
namespace {

using testing::open_room;

struct Scene {
  ArenaSpec arena = open_room(1.0);
  SharedMapper mapper{arena, MappingParams{}, EpuckParams{}, IrParams{}};
  SwarmView view;
  SensorFrame frame;
  explicit Scene(Pose2 robot) {
    view.map = &mapper;
    view.robots = 1;
    frame.pose = robot;
    frame.heading = {std::cos(robot.yaw_rad), std::sin(robot.yaw_rad)};
    frame.swarm = &view;
  }
  // footprints along a line: the floor a robot drove over becomes known
  void drive(Vec2 from, Vec2 to) {
    for (int k = 0; k <= 100; ++k) {
      const Vec2 p = from + (to - from) * (k / 100.0);
      mapper.mark_footprints({Pose2{p.x, p.y, 0.0}});
    }
  }
};

TEST(MapInputs, ValidatesSectorsAndRadius) {
  EXPECT_TRUE(validate(MapInputsSpec{}).empty());
  EXPECT_TRUE(validate(MapInputsSpec{8, 0.5}).empty());
  ASSERT_EQ(validate(MapInputsSpec{1, 0.3}).size(), 1u);
  EXPECT_EQ(validate(MapInputsSpec{1, 0.3})[0].path, "sectors");
  EXPECT_EQ(validate(MapInputsSpec{4, 0.0})[0].path, "radius_m");
  EXPECT_EQ(validate(MapInputsSpec{17, 0.3})[0].path, "sectors");
}

TEST(MapInputs, AnUnexploredFloorReadsUnknownEverywhereAndNoMapReadsZero) {
  Scene s({0.0, 0.0, 0.0});
  MapInputs in({4, 0.3});
  double v[4];
  in.compute(s.frame, v);
  for (double x : v) EXPECT_DOUBLE_EQ(x, 1.0);
  s.view.map = nullptr;
  in.compute(s.frame, v);
  for (double x : v) EXPECT_EQ(x, 0.0);
}

TEST(MapInputs, SectorsAreInTheRobotsFrame) {
  // the swarm has driven along +x from the robot: facing +x, that floor is ahead (sector 0);
  // facing +y, it is to the right (sector 3); behind and to the left stays unknown
  for (const auto& [yaw, known_sector] : {std::pair{0.0, 0}, std::pair{kPi / 2, 3}}) {
    SCOPED_TRACE(yaw);
    Scene s({0.0, 0.0, yaw});
    s.drive({0.05, 0.0}, {0.6, 0.0});
    MapInputs in({4, 0.3});
    double v[4];
    in.compute(s.frame, v);
    // (blocks are 16 cm: the sectors beside it see a little of that floor too)
    for (int k = 0; k < 4; ++k) {
      if (k != known_sector) {
        EXPECT_GT(v[k], v[known_sector] + 0.1) << "sector " << k;
      }
    }
    EXPECT_LT(v[known_sector], 0.8);
    EXPECT_GT(v[(known_sector + 2) % 4], 0.99);  // opposite: all but a block corner unknown
  }
}

TEST(MapInputs, ReadTheBlocksOfTheirSamplePointsBitForBit) {
  // compute() takes its samples two at a time; every input must be what the documented rule
  // gives, one sample at a time with unknown_share_at(): over a partly explored floor, every
  // sector count and radius, and poses near and beyond the map's edge (clamped samples)
  Scene s({0.0, 0.0, 0.0});
  Rng rng(5);
  for (int k = 0; k < 40; ++k)
    s.drive({rng.uniform(-0.9, 0.9), rng.uniform(-0.9, 0.9)},
            {rng.uniform(-0.9, 0.9), rng.uniform(-0.9, 0.9)});
  int partly_known = 0;
  for (int round = 0; round < 3000; ++round) {
    const int sectors = 2 + static_cast<int>(rng.below(kMaxMapSectors - 1));
    const double radius = rng.uniform(0.05, 0.9);
    const double yaw = rng.uniform(-kPi, kPi);
    s.frame.pose = {rng.uniform(-1.4, 1.4), rng.uniform(-1.4, 1.4), yaw};
    s.frame.heading = {std::cos(yaw), std::sin(yaw)};
    MapInputs in({sectors, radius});
    double got[kMaxMapSectors];
    in.compute(s.frame, got);
    const double width = 2.0 * kPi / sectors;
    for (int sec = 0; sec < sectors; ++sec) {
      double unknown = 0.0;
      int known = 0;
      for (double ring : {0.5, 1.0})
        for (double side : {-0.25, 0.25}) {
          const double a = (sec + side) * width;
          const Vec2 o{ring * radius * std::cos(a), ring * radius * std::sin(a)};
          const Vec2 q = s.frame.pose.position() + rotate(o, s.frame.heading.x, s.frame.heading.y);
          const SharedMapper::BlockView b = s.mapper.blocks();
          known += b.known[b.index(q)];
          unknown += s.mapper.unknown_share_at(q);
        }
      const double want = 1.0 - known * (1.0 / (4 * 16 * 16));
      ASSERT_EQ(got[sec], want) << "round " << round << " sector " << sec;
      EXPECT_NEAR(got[sec], unknown / 4.0, 1e-12);
      partly_known += want > 0.05 && want < 0.95;
    }
  }
  EXPECT_GT(partly_known, 1000);
}

TEST(MapInputs, AMapSectorReachesTheNetwork) {
  // no hidden layer; the left wheel follows map sector 0 only
  NetworkShape shape;
  shape.map = {4, 0.3};
  shape.inputs = input_count(shape);
  shape.hidden = 0;
  ASSERT_EQ(shape.inputs, kNumIr + 4);
  ASSERT_TRUE(validate(shape).empty());
  std::vector<double> w(weight_count(shape), 0.0);
  w[kNumIr] = 10.0;        // output 0 from map sector 0
  w[shape.inputs] = -5.0;  // its bias
  auto net = std::make_shared<const NeuralNetwork>(shape, w);
  NeuralController c(net, EpuckParams{});
  Scene unknown({0.0, 0.0, 0.0});
  Scene known({0.0, 0.0, 0.0});
  known.drive({-0.2, 0.0}, {0.6, 0.0});
  for (double dy : {-0.2, -0.1, 0.1, 0.2}) known.drive({-0.2, dy}, {0.6, dy});
  EXPECT_GT(c.act(unknown.frame).left_rad_s, 0.0);  // sigmoid(5) - 0.5
  EXPECT_LT(c.act(known.frame).left_rad_s, 0.0);
}

TEST(RabInputs, TheShareHeardIsOverTheTrialsOwnSwarmSize) {
  SwarmView view;
  view.robots = 9;
  SensorFrame f;
  f.swarm = &view;
  f.rab = {{1, 0.2, 0.0}, {2, 0.2, 0.0}};
  double v[kRabInputs];
  rab_inputs(f, RabInputScale{0.8, 0}, v);
  EXPECT_DOUBLE_EQ(v[4], 2.0 / 8.0);
  view.robots = 3;
  rab_inputs(f, RabInputScale{0.8, 0}, v);
  EXPECT_DOUBLE_EQ(v[4], 1.0);
  rab_inputs(f, RabInputScale{0.8, 5}, v);  // a fixed size, when one is given
  EXPECT_DOUBLE_EQ(v[4], 0.5);
}

}  // namespace
}  // namespace swarm
