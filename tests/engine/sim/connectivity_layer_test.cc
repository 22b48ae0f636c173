// Tests for engine/sim/src/connectivity_layer.cc: the payload the boards carry, the tree the
// tether mode keeps, the filter's bound on a link, the way back when the swarm is lost, and a
// swarm kept connected on floors where the bare controller splits.
#include "swarm/controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "swarm/arena.h"
#include "swarm/benchmark.h"
#include "swarm/evaluation.h"
#include "test_util.h"

namespace swarm {
namespace {

using testing::open_room;
using testing::quiet_spec;

ConnectivityParams tether() {
  ConnectivityParams p;
  p.mode = ConnectivityMode::kTether;
  return p;
}

// A controller that broadcasts a number of its own and records what it heard.
class Talker final : public Controller {
 public:
  explicit Talker(uint32_t word) : word_(word) {}
  WheelCommand act(const SensorFrame& f) override {
    heard.clear();
    for (const RabMessage& m : f.rab) heard.push_back(m.payload);
    return {};
  }
  uint64_t broadcast() const override { return word_; }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<Talker>(*this); }
  std::vector<uint32_t> heard;

 private:
  uint32_t word_;
};

TEST(RangeAndBearing, MessagesCarryWhatTheSenderBroadcastAfterItsLastStep) {
  auto spec = quiet_spec(open_room(), {{0.0, 0.0, 0.0}, {0.3, 0.0, 0.0}, {0.0, 0.3, 0.0}});
  spec.rab.enabled = true;
  auto sim = Simulation::create(spec, [](int robot, uint64_t) {
    return std::make_unique<Talker>(1000u + static_cast<uint32_t>(robot));
  });
  ASSERT_TRUE(sim.ok());
  sim.value->step();
  // before anyone has acted, nothing was broadcast
  for (const RabMessage& m : sim.value->frames()[0].rab) EXPECT_EQ(m.payload, 0u);
  sim.value->step();
  const auto& heard = dynamic_cast<const Talker&>(sim.value->controller(0)).heard;
  EXPECT_EQ(heard, (std::vector<uint32_t>{1001u, 1002u}));
}

// Robots that stand still (or drive at a fixed command) under the layer.
ControllerFactory layered(WheelCommand c, const SimulationSpec& spec, ConnectivityParams p) {
  return with_connectivity(constant_controllers(c), p, spec.epuck, spec.rab.range_m,
                           spec.physics.control_period_s);
}

const ConnectivityLayer& layer_of(const Simulation& sim, int i) {
  return dynamic_cast<const ConnectivityLayer&>(sim.controller(i));
}

TEST(ConnectivityLayer, TetherBuildsTheHopCountTreeOfTheCommGraph) {
  // a chain 0 - 1 - 2 - 3, 0.4 m apart with a 0.6 m range: hops 0, 1, 2, 3, each robot's parent
  // the one before it (robots listed out of order, so the tree is not the index order)
  auto spec = quiet_spec(open_room(1.0),
                         {{-0.6, 0.0, 0.0}, {0.2, 0.0, 0.0}, {-0.2, 0.0, 0.0}, {0.6, 0.0, 0.0}});
  spec.rab.enabled = true;
  spec.rab.range_m = 0.6;
  auto sim = Simulation::create(spec, layered({}, spec, tether()));
  ASSERT_TRUE(sim.ok());
  sim.value->run(10);
  EXPECT_EQ(layer_of(*sim.value, 0).hops(), 0);
  EXPECT_EQ(layer_of(*sim.value, 2).hops(), 1);
  EXPECT_EQ(layer_of(*sim.value, 2).parent(), 0);
  EXPECT_EQ(layer_of(*sim.value, 1).hops(), 2);
  EXPECT_EQ(layer_of(*sim.value, 1).parent(), 2);
  EXPECT_EQ(layer_of(*sim.value, 3).hops(), 3);
  EXPECT_EQ(layer_of(*sim.value, 3).parent(), 1);
  // standing still, nothing was changed
  EXPECT_EQ(connectivity_intervention_share(*sim.value), 0.0);
}

TEST(ConnectivityLayer, ASubtreeCutOffFromTheRootKnowsItWithinTheStaleTime) {
  // 1 and 2 hear each other but not the root: their counters stop, so within stale_s they call
  // themselves lost, whatever hop counts they had passed between them
  ArenaSpec a = open_room(1.0);
  a.obstacles = {{"wall", {0.0, 0.0}, {0.05, 1.9}, 0.0}};
  auto spec = quiet_spec(a, {{-0.3, 0.0, 0.0}, {0.3, 0.0, 0.0}, {0.3, 0.4, 0.0}});
  spec.rab.enabled = true;
  spec.rab.range_m = 0.8;
  ConnectivityParams p = tether();
  p.retrace_s = 0.0;  // (they would otherwise back along a path they never took)
  auto sim = Simulation::create(spec, layered({}, spec, p));
  ASSERT_TRUE(sim.ok());
  const int stale_steps = static_cast<int>(std::lround(p.stale_s / 0.1));
  sim.value->run(stale_steps + 3);
  EXPECT_EQ(layer_of(*sim.value, 1).hops(), ConnectivityLayer::kLostHops);
  EXPECT_EQ(layer_of(*sim.value, 2).hops(), ConnectivityLayer::kLostHops);
  EXPECT_EQ(layer_of(*sim.value, 0).hops(), 0);
}

TEST(ConnectivityLayer, KeepsALinkWithinTheSafeRangeAgainstAControllerThatDrivesAway) {
  // robot 1 drives straight away from robot 0 at full speed: bare, the link breaks within 3 s;
  // under the layer the range stays near the safe range and the pair never loses each other
  auto spec = quiet_spec(open_room(1.5), {{-1.0, 0.0, 0.0}, {-0.7, 0.0, 0.0}});
  spec.rab.enabled = true;
  spec.rab.range_m = 0.6;
  const double max = spec.epuck.max_wheel_speed_rad_s;
  auto away = [&](ConnectivityParams p) {
    return [=](int robot, uint64_t seed) -> std::unique_ptr<Controller> {
      auto inner = std::make_unique<ConstantController>(robot == 1 ? WheelCommand{max, max}
                                                                   : WheelCommand{});
      if (p.mode == ConnectivityMode::kNone) return inner;
      (void)seed;
      return std::make_unique<ConnectivityLayer>(std::move(inner), p, spec.epuck, spec.rab.range_m,
                                                 0.1);
    };
  };
  auto run = [&](ConnectivityParams p, double& worst_range, int& unheard) {
    auto sim = Simulation::create(spec, away(p));
    EXPECT_TRUE(sim.ok());
    worst_range = 0;
    unheard = 0;
    for (int k = 0; k < 100; ++k) {
      sim.value->step();
      worst_range = std::max(
          worst_range, length(sim.value->poses()[0].position() - sim.value->poses()[1].position()));
      unheard += sim.value->frames()[1].rab.empty();
    }
    return connectivity_intervention_share(*sim.value);
  };
  double bare_range = 0, layered_range = 0;
  int bare_unheard = 0, layered_unheard = 0;
  run({}, bare_range, bare_unheard);
  const double share = run(tether(), layered_range, layered_unheard);
  EXPECT_GT(bare_range, 1.0);
  EXPECT_GT(bare_unheard, 50);
  EXPECT_EQ(layered_unheard, 0);
  const double safe_m = ConnectivityParams{}.safe_fraction * 0.6;
  EXPECT_LT(layered_range, safe_m + 0.03) << "safe range " << safe_m << " m";
  EXPECT_GT(layered_range, safe_m - 0.05);  // it let the robot go as far as it safely could
  // robot 1 was held back at nearly every step, and robot 0 came along (each end takes half)
  EXPECT_GT(share, 0.6);
}

TEST(ConnectivityLayer, ModeNoneIsTheBareControllerBitForBit) {
  auto spec = quiet_spec(open_room(1.0), {{-0.5, 0.0, 0.3}, {0.4, 0.2, 2.0}, {0.0, -0.5, -1.0}});
  spec.rab.enabled = true;
  spec.seed = 5;
  auto bare = Simulation::create(spec, braitenberg_controllers(spec.epuck));
  auto none = Simulation::create(
      spec, with_connectivity(braitenberg_controllers(spec.epuck), {}, spec.epuck, 0.8, 0.1));
  ASSERT_TRUE(bare.ok() && none.ok());
  bare.value->run(300);
  none.value->run(300);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(bare.value->poses()[i].x_m, none.value->poses()[i].x_m);
    EXPECT_EQ(bare.value->poses()[i].yaw_rad, none.value->poses()[i].yaw_rad);
  }
}

TEST(ConnectivityLayer, ALostRobotBacksAlongItsOwnPath) {
  // fed by hand: heard for 20 steps while its controller drives an arc, then never again; once
  // the memory runs out, it plays its commands back reversed, the last first
  EpuckParams epuck;
  SwarmView view;
  view.robots = 2;
  int k = 0;
  class Arc final : public Controller {
   public:
    explicit Arc(int* k) : k_(k) {}
    WheelCommand act(const SensorFrame&) override { return {1.0 + 0.1 * *k_, 2.0}; }
    std::unique_ptr<Controller> clone() const override { return std::make_unique<Arc>(*this); }

   private:
    int* k_;
  };
  ConnectivityParams p;
  p.mode = ConnectivityMode::kKNearest;
  ConnectivityLayer layer(std::make_unique<Arc>(&k), p, epuck, 0.8, 0.1);
  SensorFrame f;
  f.robot = 1;
  f.swarm = &view;
  std::vector<WheelCommand> sent;
  for (; k < 20; ++k) {
    f.step = k;
    f.rab = {{0, 0.2, 0.0, 0}};  // close, ahead: nothing to filter
    sent.push_back(layer.act(f));
    EXPECT_EQ(sent.back(), (WheelCommand{1.0 + 0.1 * k, 2.0}));
  }
  f.rab.clear();
  const int memory = static_cast<int>(std::lround(p.memory_s / 0.1));
  for (int s = 0; s < memory; ++s, ++k) {  // remembered: it drives on as its controller says
    f.step = k;
    EXPECT_EQ(layer.act(f), (WheelCommand{1.0 + 0.1 * k, 2.0})) << s;
  }
  // the way back: the commands of steps 19, 18, ... reversed (the remembered steps count too)
  std::vector<WheelCommand> expected;
  for (int s = memory - 1; s >= 0; --s) expected.push_back({-(1.0 + 0.1 * (20 + s)), -2.0});
  for (int s = 19; s >= 10; --s) expected.push_back({-sent[s].left_rad_s, -sent[s].right_rad_s});
  for (const WheelCommand& want : expected) {
    f.step = k++;
    EXPECT_EQ(layer.act(f), want);
  }
  EXPECT_GT(layer.interventions(), 10);
}

// The bare controller and the layered one on the same generated occlusion-heavy floors and
// seeds: the connected share and the coverage.
struct Pair {
  double bare_connected = 0, layered_connected = 0, layered_worst = 1, bare_coverage = 0,
         layered_coverage = 0;
};
Pair compare_on_floors(const std::string& baseline, ConnectivityParams p, int robots) {
  RoomsParams rooms;
  rooms.seed = 91;
  rooms.count = 4;
  rooms.size_min_m = 1.8;
  rooms.size_max_m = 2.4;
  rooms.layouts = {FloorLayout::kLongWalls, FloorLayout::kCorridors, FloorLayout::kDivided,
                   FloorLayout::kGrid};
  Pair out;
  int n = 0;
  for (int k = 0; k < rooms.count; ++k)
    for (uint64_t seed : {1, 2}) {
      Experiment e;
      e.sim.arena = generate_rooms(rooms, k);
      e.sim.robots = robots;
      e.sim.rab.enabled = true;
      e.sim.rab.range_m = 0.6;
      e.steps = 1000;
      e.fitness.kind = FitnessKind::kExploration;
      const TrialResult bare = run_trial(e, baseline_controllers(baseline, e, {}), seed);
      const TrialResult lay = run_trial(e, baseline_controllers(baseline, e, p), seed);
      EXPECT_EQ(lay.failure, TrialFailure::kNone);
      out.bare_connected += bare.connected_fraction;
      out.layered_connected += lay.connected_fraction;
      out.layered_worst = std::min(out.layered_worst, lay.connected_fraction);
      out.bare_coverage += bare.map.coverage;
      out.layered_coverage += lay.map.coverage;
      ++n;
    }
  out.bare_connected /= n;
  out.layered_connected /= n;
  out.bare_coverage /= n;
  out.layered_coverage /= n;
  return out;
}

TEST(ConnectivityLayer, TetherKeepsFourBraitenbergRobotsConnectedWhereTheySplitBare) {
  const Pair r = compare_on_floors("braitenberg", tether(), 4);
  EXPECT_LT(r.bare_connected, 0.6);
  EXPECT_GT(r.layered_connected, 0.9);
  EXPECT_GT(r.layered_worst, 0.75);
  EXPECT_GT(r.layered_coverage, 0.3);  // and they still explore
  std::printf("braitenberg connected %.3f -> %.3f (worst %.3f), coverage %.3f -> %.3f\n",
              r.bare_connected, r.layered_connected, r.layered_worst, r.bare_coverage,
              r.layered_coverage);
}

TEST(ConnectivityLayer, TheTetheredFrontierPlannerStaysConnectedWhereThePlainOneSplits) {
  // (frontier_tethered is the frontier baseline under the default tether layer)
  const Pair r = compare_on_floors("frontier", tether(), 4);
  EXPECT_LT(r.bare_connected, 0.6);
  EXPECT_GT(r.layered_connected, 0.9);
  EXPECT_GT(r.layered_coverage, 0.25);
  std::printf("frontier connected %.3f -> %.3f (worst %.3f), coverage %.3f -> %.3f\n",
              r.bare_connected, r.layered_connected, r.layered_worst, r.bare_coverage,
              r.layered_coverage);
}

}  // namespace
}  // namespace swarm
