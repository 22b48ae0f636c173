// Tests for engine/sim/src/frontier.cc: the frontier planners explore, share out the frontiers and
// (frontier_connected) keep the swarm together, against the baselines on the same starts.
#include "frontier.h"

#include <gtest/gtest.h>

#include <cmath>

#include "swarm/arena.h"
#include "swarm/evaluation.h"
#include "swarm/mapping.h"
#include "test_util.h"

namespace swarm {
namespace {

using testing::open_room;

Experiment room_task(const ArenaSpec& arena, int robots, int steps) {
  Experiment e;
  e.sim.arena = arena;
  e.sim.robots = robots;
  e.sim.rab.enabled = true;
  e.sim.rab.range_m = 0.6;
  e.steps = steps;
  e.fitness.kind = FitnessKind::kExploration;
  return e;
}

ControllerFactory named(const std::string& name, const Experiment& e) {
  return baseline_controllers(name, e.sim.epuck, e.sim.rab.range_m, e.sim.robots,
                              e.sim.physics.control_period_s);
}

TEST(Frontier, ExploresWithLessOverlapThanBraitenberg) {
  // generated floors of every layout, paired starts: the planner shares out the frontiers, so
  // its robots cover each other's floor less often; it explores about as much floor (more on
  // the held-out suites, less on some small floors where bouncing off walls is efficient:
  // docs/baselines.md), so coverage is only held to a floor here
  RoomsParams p;
  p.seed = 77;
  p.count = 5;
  p.size_min_m = 1.8;
  p.size_max_m = 2.6;
  p.layouts = {FloorLayout::kGrid, FloorLayout::kDivided, FloorLayout::kLShape,
               FloorLayout::kCorridors, FloorLayout::kLongWalls};
  double frontier = 0, braitenberg = 0, overlap_f = 0, overlap_b = 0;
  for (int k = 0; k < p.count; ++k)
    for (uint64_t seed : {1, 2}) {
      const Experiment e = room_task(generate_rooms(p, k), 4, 1000);
      TrialOutputs out;
      out.map_metrics = true;
      const TrialResult f = run_trial(e, named("frontier", e), seed, out);
      const TrialResult b = run_trial(e, named("braitenberg", e), seed, out);
      ASSERT_EQ(f.failure, TrialFailure::kNone);
      frontier += f.map.coverage;
      braitenberg += b.map.coverage;
      overlap_f += f.field.overlap_rate;
      overlap_b += b.field.overlap_rate;
    }
  EXPECT_LT(overlap_f, 0.7 * overlap_b) << overlap_f / 10 << " against " << overlap_b / 10;
  EXPECT_GT(frontier, 0.8 * braitenberg) << frontier / 10 << " against " << braitenberg / 10;
  EXPECT_GT(frontier / 10, 0.5);
}

TEST(Frontier, TheConnectedVariantStaysConnectedMoreOften) {
  RoomsParams p;
  p.seed = 78;
  p.count = 3;
  p.size_min_m = 1.6;
  p.size_max_m = 2.2;
  p.layouts = {FloorLayout::kLongWalls, FloorLayout::kCorridors};
  double plain = 0, connected = 0, coverage = 0;
  for (int k = 0; k < p.count; ++k)
    for (uint64_t seed : {1, 2}) {
      const Experiment e = room_task(generate_rooms(p, k), 4, 800);
      plain += run_trial(e, named("frontier", e), seed).connected_fraction;
      const TrialResult c = run_trial(e, named("frontier_connected", e), seed);
      connected += c.connected_fraction;
      coverage += c.map.coverage;
    }
  EXPECT_GT(connected, plain + 0.6) << connected / 6 << " against " << plain / 6;
  EXPECT_GT(coverage / 6, 0.15);  // and it still explores, not only holds
}

TEST(Frontier, TwoRobotsDoNotAnnounceTheSameGoal) {
  // the claims: at nearly every step the announced goals are a claim radius apart (they may
  // share one only when every frontier is claimed)
  const Experiment e = room_task(open_room(0.8), 4, 600);
  SimulationSpec spec = e.sim;
  spec.seed = 3;
  auto sim = Simulation::create(spec, named("frontier", e));
  ASSERT_TRUE(sim.ok());
  SharedMapper mapper(spec.arena, e.mapping, spec.epuck, spec.ir);
  mapper.mark_footprints(sim.value->poses());
  sim.value->add_observer(&mapper);
  sim.value->set_shared_map(&mapper);
  const FrontierParams fp;
  int steps_with_goals = 0, close = 0;
  for (int k = 0; k < e.steps; ++k) {
    sim.value->step();
    const std::vector<Vec2>& goals = *sim.value->frames()[0].swarm->goals;
    int announced = 0;
    for (size_t i = 0; i < goals.size(); ++i) {
      if (!std::isfinite(goals[i].x)) continue;
      ++announced;
      for (size_t j = i + 1; j < goals.size(); ++j)
        close += std::isfinite(goals[j].x) && length(goals[i] - goals[j]) < fp.claim_radius_m;
    }
    steps_with_goals += announced >= 2;
  }
  EXPECT_GT(steps_with_goals, e.steps / 2);
  EXPECT_LT(close, steps_with_goals / 10);
}

TEST(Frontier, WithoutAMapItAvoidsObstaclesAsBraitenbergDoes) {
  SimulationSpec spec = testing::quiet_spec(open_room(0.5), {{0.0, 0.0, 0.0}});
  FrontierController f(spec.epuck, 0.6, 0.1);
  BraitenbergController b(spec.epuck);
  SensorFrame frame;
  frame.ir_raw = {3000, 2500, 100, 70, 70, 100, 200, 300};
  EXPECT_EQ(f.act(frame), b.act(frame));
}

}  // namespace
}  // namespace swarm
