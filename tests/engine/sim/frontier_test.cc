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

TEST(Frontier, TwoRobotsThatHearEachOtherDoNotAnnounceTheSameGoal) {
  // the claims: goals travel in R&B messages, heard the next step, so two robots in range of
  // each other announce goals a claim radius apart at nearly every step (they may share one
  // only when every frontier is claimed); robots out of range know nothing of each other's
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
  int heard_pairs_with_goals = 0, close = 0;
  for (int k = 0; k < e.steps; ++k) {
    sim.value->step();
    // what each broadcast after this step, and who heard whom this step
    std::vector<Vec2> goals;
    for (uint64_t p : sim.value->state().payloads)
      goals.push_back(announced_goal(p, mapper.geometry()));
    for (size_t i = 0; i < goals.size(); ++i)
      for (const RabMessage& m : sim.value->frames()[i].rab) {
        const size_t j = static_cast<size_t>(m.sender);
        if (j <= i || !std::isfinite(goals[i].x) || !std::isfinite(goals[j].x)) continue;
        ++heard_pairs_with_goals;
        close += length(goals[i] - goals[j]) < fp.claim_radius_m;
      }
  }
  EXPECT_GT(heard_pairs_with_goals, e.steps);
  EXPECT_LT(close, heard_pairs_with_goals / 20) << close << " of " << heard_pairs_with_goals;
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
