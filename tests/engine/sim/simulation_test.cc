// Tests for engine/sim/src/simulation.cc: validation, Range & Bearing, health, snapshots.
#include "swarm/simulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "swarm/base.h"
#include "swarm/benchmark.h"
#include "swarm/evaluation.h"
#include "swarm/mapping.h"
#include "swarm/neural_network.h"
#include "test_util.h"

namespace swarm {
namespace {

using testing::open_room;
using testing::quiet_spec;

std::unique_ptr<Simulation> still(SimulationSpec spec) {
  auto sim = Simulation::create(spec, constant_controllers({0.0, 0.0}));
  EXPECT_TRUE(sim.ok()) << (sim.ok() ? "" : to_string(sim.problems.front()));
  return std::move(sim.value);
}

TEST(RangeAndBearing, RangeLimit) {
  auto spec = quiet_spec(open_room(), {{0.0, 0.0, 0.0}, {0.59, 0.0, 0.0}, {0.0, 0.61, 0.0}});
  spec.rab.enabled = true;
  spec.rab.range_m = 0.6;
  auto sim = still(spec);
  sim->sense();
  const auto& f0 = sim->frames()[0].rab;
  ASSERT_EQ(f0.size(), 1u);
  EXPECT_EQ(f0[0].sender, 1);
  EXPECT_NEAR(f0[0].range_m, 0.59, 1e-12);
  EXPECT_NEAR(f0[0].bearing_rad, 0.0, 1e-12);
  // robot 2 hears nobody: 0.61 m from robot 0 and farther from robot 1
  EXPECT_TRUE(sim->frames()[2].rab.empty());
}

TEST(RangeAndBearing, ARobotModelsRangeCalibrationBiasesTheRange) {
  // a board that reports 0.02 m + 1.1 x the true range (swarmmap calibrate's line), never < 0
  auto spec = quiet_spec(open_room(), {{0.0, 0.0, 0.0}, {0.5, 0.0, 0.0}});
  spec.rab.enabled = true;
  spec.rab.range_scale = 1.1;
  spec.rab.range_offset_m = 0.02;
  auto sim = still(spec);
  sim->sense();
  ASSERT_EQ(sim->frames()[0].rab.size(), 1u);
  EXPECT_NEAR(sim->frames()[0].rab[0].range_m, 0.02 + 1.1 * 0.5, 1e-12);
  spec.rab.range_offset_m = -0.5;
  spec.rab.range_scale = 0.5;
  auto low = still(spec);
  low->sense();
  EXPECT_EQ(low->frames()[0].rab[0].range_m, 0.0);
}

TEST(RangeAndBearing, BearingIsInTheReceiversFrame) {
  // receiver faces +y; the sender lies on the +x axis, i.e. on the receiver's right
  auto spec = quiet_spec(open_room(), {{0.0, 0.0, kPi / 2}, {0.3, 0.0, 0.0}});
  spec.rab.enabled = true;
  auto sim = still(spec);
  sim->sense();
  ASSERT_EQ(sim->frames()[0].rab.size(), 1u);
  EXPECT_NEAR(sim->frames()[0].rab[0].bearing_rad, -kPi / 2, 1e-12);
  ASSERT_EQ(sim->frames()[1].rab.size(), 1u);
  EXPECT_NEAR(std::abs(sim->frames()[1].rab[0].bearing_rad), kPi, 1e-12);
}

TEST(RangeAndBearing, BoxesOccludeTheLineOfSight) {
  ArenaSpec a = open_room();
  a.obstacles = {{"wall", {0.0, 0.0}, {0.05, 0.4}, 0.0}};
  auto spec = quiet_spec(a, {{-0.3, 0.0, 0.0}, {0.3, 0.0, 0.0}, {-0.3, 0.5, 0.0}});
  spec.rab.enabled = true;
  auto sim = still(spec);
  sim->sense();
  // 0 and 1 are hidden from each other; 2 sees both over the box's end
  auto senders = [&](int i) {
    std::vector<int> s;
    for (const auto& m : sim->frames()[i].rab) s.push_back(m.sender);
    return s;
  };
  EXPECT_EQ(senders(0), std::vector<int>{2});
  EXPECT_EQ(senders(1), std::vector<int>{2});
  EXPECT_EQ(senders(2), (std::vector<int>{0, 1}));
  // without occlusion everyone hears everyone
  spec.rab.occlusion = false;
  sim = still(spec);
  sim->sense();
  EXPECT_EQ(senders(0), (std::vector<int>{1, 2}));
}

TEST(RangeAndBearing, NoiseAndLossFollowTheirParameters) {
  auto spec = quiet_spec(open_room(), {{0.0, 0.0, 0.0}, {0.4, 0.0, 0.0}});
  spec.rab.enabled = true;
  spec.rab.range_noise_sd_m = 0.02;
  spec.rab.bearing_noise_rad = 0.15;
  spec.rab.loss_probability = 0.25;
  auto sim = still(spec);
  const int n = 20000;
  int received = 0;
  double sum = 0, sum2 = 0, max_bearing = 0;
  for (int k = 0; k < n; ++k) {
    sim->sense();
    for (const auto& m : sim->frames()[0].rab) {
      ++received;
      sum += m.range_m;
      sum2 += m.range_m * m.range_m;
      max_bearing = std::max(max_bearing, std::abs(m.bearing_rad));
    }
  }
  EXPECT_NEAR(received / double(n), 0.75, 0.015);
  const double mean = sum / received;
  EXPECT_NEAR(mean, 0.4, 0.001);
  EXPECT_NEAR(std::sqrt(sum2 / received - mean * mean), 0.02, 0.001);
  EXPECT_LE(max_bearing, 0.15);
  EXPECT_GT(max_bearing, 0.14);  // the uniform noise reaches its bounds
}

TEST(RangeAndBearing, OffByDefault) {
  auto spec = quiet_spec(open_room(), {{0.0, 0.0, 0.0}, {0.1, 0.0, 0.0}});
  auto sim = still(spec);
  sim->sense();
  EXPECT_TRUE(sim->frames()[0].rab.empty());
}

TEST(Validation, ListsEveryProblemWithItsPath) {
  SimulationSpec s;
  s.arena = open_room();
  s.arena.obstacles = {{"bad", {0, 0}, {-1, 0.1}, 0}};
  s.robots = 0;
  s.ir.range_m = -1;
  s.rab.loss_probability = 2;
  s.physics.control_period_s = 0;
  const Problems p = validate(s);
  auto has = [&](const std::string& path) {
    for (const auto& q : p)
      if (q.path == path) return true;
    return false;
  };
  EXPECT_TRUE(has("arena.obstacles[0].size_m[0]"));
  EXPECT_TRUE(has("robots"));
  EXPECT_TRUE(has("ir.range_m"));
  EXPECT_TRUE(has("rab.loss_probability"));
  EXPECT_TRUE(has("physics.control_period_s"));
}

TEST(Validation, RejectsOverlappingStartPoses) {
  auto spec = quiet_spec(open_room(), {{0.0, 0.0, 0.0}, {0.05, 0.0, 0.0}, {0.99, 0.0, 0.0}});
  const Problems p = validate(spec);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].path, "start_poses[1]");
  EXPECT_EQ(p[1].path, "start_poses[2]");
  auto sim = Simulation::create(spec, constant_controllers({}));
  EXPECT_FALSE(sim.ok());
  EXPECT_EQ(sim.value, nullptr);
}

TEST(SimulationModel, ServesSpecsOfItsGeometryAndRefusesOthersByName) {
  SimulationSpec spec;
  spec.arena = testing::open_room(0.5);
  spec.arena.obstacles = {{"a", {0.1, 0.1}, {0.1, 0.2}, 0.3}};
  spec.robots = 3;
  auto built = SimulationModel::create(spec);
  ASSERT_TRUE(built.ok());
  const auto model = built.value;
  EXPECT_EQ(model->statics().size(), static_boxes(spec.arena).size());
  // what changes from trial to trial fits: robots, seed, noise, gains, the spawn region
  SimulationSpec other = spec;
  other.robots = 7;
  other.seed = 99;
  other.ir.gain = 1.2;
  other.ir.noise_scale = 0.5;
  other.motors.wheel_noise_fraction = 0.05;
  other.arena.spawn.x_max_m = 0.1;
  EXPECT_TRUE(model->fits(other));
  auto sim = Simulation::create(other, constant_controllers({1.0, 1.0}), model);
  ASSERT_TRUE(sim.ok());
  EXPECT_EQ(sim.value->model(), model);
  EXPECT_EQ(sim.value->static_geometry().data(), model->statics().data());
  // the geometry does not, to the last bit
  std::vector<SimulationSpec> refused(4, spec);
  refused[0].arena.obstacles[0].rotation_rad = std::nextafter(0.3, 1.0);
  refused[1].arena.x_max_m += 0.01;
  refused[2].epuck.body_radius_m *= 1.01;
  refused[3].ir.range_m = 0.05;
  for (const SimulationSpec& s : refused) {
    EXPECT_FALSE(model->fits(s));
    auto bad = Simulation::create(s, constant_controllers({1.0, 1.0}), model);
    ASSERT_EQ(bad.problems.size(), 1u);
    EXPECT_EQ(bad.problems[0].path, "model");
  }
  // a spec's own problems come first, and a model is not built for a bad arena
  SimulationSpec broken = spec;
  broken.arena.x_max_m = broken.arena.x_min_m;
  broken.ir.range_m = -1.0;
  auto none = SimulationModel::create(broken);
  EXPECT_FALSE(none.ok());
  EXPECT_EQ(none.value, nullptr);
  bool arena = false, range = false;
  for (const Problem& p : none.problems) {
    arena = arena || p.path.rfind("arena.", 0) == 0;
    range = range || p.path == "ir.range_m";
  }
  EXPECT_TRUE(arena);
  EXPECT_TRUE(range);
}

TEST(Simulation, FramesCarryTheStepTheyWereSensedAt) {
  auto spec = quiet_spec(open_room(), {{0.0, 0.0, 0.0}});
  auto sim = still(spec);
  sim->run(3);
  EXPECT_EQ(sim->steps_done(), 3);
  EXPECT_EQ(sim->frames()[0].step, 2);
  EXPECT_DOUBLE_EQ(sim->time_s(), 0.3);
}

struct CountingObserver : StepObserver {
  std::vector<int64_t> steps;
  void on_step(const Simulation& sim) override { steps.push_back(sim.steps_done()); }
};

TEST(Simulation, StepWithAnotherPhysicsKeepsTheRestOfTheTick) {
  auto spec = quiet_spec(open_room(), {{0.0, 0.0, 0.0}, {0.3, 0.0, kPi / 2}});
  spec.rab.enabled = true;
  spec.motors.wheel_noise_fraction = 0.0;
  // commands beyond the motors' limit: actuate() clips them before the other physics sees them
  auto created = Simulation::create(spec, constant_controllers({100.0, 50.0}));
  ASSERT_TRUE(created.ok());
  Simulation& sim = *created.value;
  CountingObserver obs;
  sim.add_observer(&obs);
  std::vector<WheelCommand> seen;
  auto edit = [&](std::vector<SensorFrame>& frames) {
    ASSERT_EQ(frames.size(), 2u);
    EXPECT_EQ(frames[0].rab.size(), 1u);  // our R&B, from the current poses
    frames[0].ir_raw[0] = 1234.0;         // the other engine's IR
  };
  // the other physics: every robot 1 cm along +x per step, turning 0.1 rad
  auto physics = [&](const std::vector<WheelCommand>& c) {
    seen = c;
    std::vector<Pose2> next = sim.poses();
    for (Pose2& p : next) {
      p.x_m += 0.01;
      p.yaw_rad += 0.1;
    }
    return next;
  };
  for (int k = 0; k < 5; ++k) sim.step_with(edit, physics);
  EXPECT_EQ(sim.steps_done(), 5);
  EXPECT_EQ(obs.steps, (std::vector<int64_t>{1, 2, 3, 4, 5}));
  EXPECT_NEAR(sim.poses()[0].x_m, 0.05, 1e-12);
  EXPECT_NEAR(sim.poses()[1].yaw_rad, kPi / 2 + 0.5, 1e-12);
  EXPECT_NEAR(sim.robot_stats()[0].distance_m, 0.05, 1e-12);
  EXPECT_EQ(sim.frames()[0].ir_raw[0], 1234.0);  // what the controller acted on
  EXPECT_EQ(sim.frames()[0].step, 4);
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].left_rad_s, spec.epuck.max_wheel_speed_rad_s);
  EXPECT_EQ(seen[0].right_rad_s, spec.epuck.max_wheel_speed_rad_s);
  EXPECT_FALSE(sim.health().failed());
  // a robot the other physics puts outside the walls has escaped
  sim.step_with(nullptr, [&](const std::vector<WheelCommand>&) {
    std::vector<Pose2> next = sim.poses();
    next[1].x_m = 5.0;
    return next;
  });
  EXPECT_EQ(sim.health().escaped_robots, 1);
}

// A caller's mistake at an entry point stops with SWARM_ASSERT's message; it was clipped or
// answered with an empty value before.
TEST(Simulation, AnotherPhysicsThatLosesARobotAndABadArenaIndexAreRefused) {
  auto spec = quiet_spec(open_room(), {{0.0, 0.0, 0.0}, {0.3, 0.0, 0.0}});
  auto created = Simulation::create(spec, constant_controllers({1.0, 1.0}));
  ASSERT_TRUE(created.ok());
  Simulation& sim = *created.value;
  try {
    sim.step_with(nullptr, [&](const std::vector<WheelCommand>&) {
      return std::vector<Pose2>{sim.poses()[0]};
    });
    ADD_FAILURE() << "one pose for two robots was taken";
  } catch (const AssertionFailure& e) {
    EXPECT_NE(std::string(e.what()).find("one pose per robot"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("simulation.cc"), std::string::npos) << e.what();
  }
  EXPECT_THROW(sim.step_with(nullptr, Simulation::ExternalPhysics()), AssertionFailure);
  ArenaSet set;
  set.fixed = {open_room()};
  set.generated.push_back(RoomsParams{});
  set.generated.back().count = 2;
  ASSERT_EQ(set.size(), 3);
  EXPECT_EQ(set.at(0).name, open_room().name);
  EXPECT_EQ(set.at(2).name, "rooms-1-1");
  EXPECT_THROW(set.at(3), AssertionFailure);
  EXPECT_THROW(set.at(-1), AssertionFailure);
  // its problems name the engine's fields (the config layer maps them to the file's keys)
  set.generated.back().count = 0;
  const Problems p = validate(set);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p.front().path, "generated[0].count");
}

TEST(Simulation, ObserversRunAfterPhysicsOncePerStep) {
  auto spec = quiet_spec(open_room(), {{0.0, 0.0, 0.0}});
  auto sim = still(spec);
  CountingObserver obs;
  sim->add_observer(&obs);
  sim->run(4);
  EXPECT_EQ(obs.steps, (std::vector<int64_t>{1, 2, 3, 4}));
}

}  // namespace
}  // namespace swarm

namespace swarm {
namespace {

TEST(RangeAndBearing, GridAndBruteForceAgreeInALargeArena) {
  // 80 robots in a 6 x 6 m arena with boxes: the spatial grid is used; the messages must be
  // exactly the pairs that exact geometry says are within range and in line of sight
  SimulationSpec spec;
  spec.arena = testing::open_room(3.0);
  spec.arena.obstacles = {{"a", {0.0, 0.0}, {1.0, 0.1}, 0.3}, {"b", {1.5, -1.0}, {0.2, 1.5}, 0.0}};
  spec.robots = 80;
  spec.seed = 31;
  spec.rab.enabled = true;
  spec.rab.range_m = 0.7;
  spec.rab.range_noise_sd_m = 0.0;
  spec.rab.bearing_noise_rad = 0.0;
  auto sim = Simulation::create(spec, random_walk_controllers(spec.epuck, 0.1));
  ASSERT_TRUE(sim.ok());
  int links = 0;
  for (int k = 0; k < 20; ++k) {
    sim.value->step();
    // frames are sensed at the start of a step: sense again at the current poses
    const auto& p = sim.value->poses();
    sim.value->sense();
    for (int i = 0; i < spec.robots; ++i) {
      std::vector<int> want;
      for (int j = 0; j < spec.robots; ++j) {
        if (j == i || length(p[j].position() - p[i].position()) > 0.7) continue;
        bool blocked = false;
        for (const Box2& b : sim.value->static_geometry())
          blocked = blocked || segment_hits_box(p[i].position(), p[j].position(), b);
        if (!blocked) want.push_back(j);
      }
      std::vector<int> got;
      for (const auto& m : sim.value->frames()[i].rab) {
        got.push_back(m.sender);
        EXPECT_NEAR(m.range_m, length(p[m.sender].position() - p[i].position()), 1e-12);
      }
      EXPECT_EQ(got, want) << "robot " << i << " step " << k;
      links += static_cast<int>(got.size());
    }
  }
  EXPECT_GT(links, 100);
}

// ---------------------------------------------------------------------------------------------
// Snapshots: a state copied at step K and stepped on gives the uninterrupted run.

// A simulation of `spec` with `controllers` and a shared map the controllers read.
struct MappedRun {
  std::unique_ptr<Simulation> sim;
  SharedMapper map;
  MappedRun(const SimulationSpec& spec, const ControllerFactory& controllers)
      : map(spec.arena, MappingParams{}, spec.epuck, spec.ir) {
    auto created = Simulation::create(spec, controllers);
    EXPECT_TRUE(created.ok()) << (created.ok() ? "" : to_string(created.problems.front()));
    sim = std::move(created.value);
    map.mark_footprints(sim->poses());
    sim->add_observer(&map);
    sim->set_shared_map(&map);
  }
  // the poses after each of `steps` steps
  std::vector<std::vector<Pose2>> run(int steps) {
    std::vector<std::vector<Pose2>> out;
    for (int k = 0; k < steps; ++k) {
      sim->step();
      out.push_back(sim->poses());
    }
    return out;
  }
};

// Six robots in a rooms floor with every noise on and R&B loss: what each controller kind does
// over 300 steps from a snapshot at step 200.
SimulationSpec noisy_rooms_spec(Localisation localisation) {
  SimulationSpec spec;
  RoomsParams rooms;
  rooms.seed = 4242;
  rooms.boxes_max = 3;
  spec.arena = generate_rooms(rooms, 0);
  spec.robots = 6;
  spec.rab.enabled = true;
  spec.rab.loss_probability = 0.1;
  spec.motors.wheel_noise_fraction = 0.05;
  spec.localisation.mode = localisation;
  spec.seed = 77;
  return spec;
}

void expect_snapshot_resumes(const SimulationSpec& spec, const ControllerFactory& controllers,
                             const std::string& what) {
  SCOPED_TRACE(what);
  constexpr int kBefore = 200, kAfter = 300;
  MappedRun a(spec, controllers);
  a.run(kBefore);
  const SimulationState snap = a.sim->snapshot();
  const SharedMapper map_snap = a.map;
  EXPECT_EQ(state_hash(snap), state_hash(a.sim->state()));
  const auto want = a.run(kAfter);
  ASSERT_NE(want.front(), want.back());  // (the robots move: the comparison means something)

  // a fresh simulation of the same spec, restored, steps as the original went on
  MappedRun b(spec, controllers);
  b.map = map_snap;
  b.sim->restore(snap);
  EXPECT_EQ(b.sim->steps_done(), kBefore);
  const auto got = b.run(kAfter);
  for (int k = 0; k < kAfter; ++k) ASSERT_EQ(got[k], want[k]) << "step " << kBefore + k + 1;
  EXPECT_EQ(state_hash(b.sim->state()), state_hash(a.sim->state()));
  EXPECT_EQ(b.map.grid().log_odds, a.map.grid().log_odds);
  EXPECT_EQ(b.sim->robot_stats()[0].collisions, a.sim->robot_stats()[0].collisions);
  EXPECT_EQ(b.sim->pose_error().mean_m, a.sim->pose_error().mean_m);

  // the snapshot is a copy: neither run going on changed it, so the original branches again
  a.sim->restore(snap);
  a.map = map_snap;
  EXPECT_EQ(a.run(kAfter), want);
}

TEST(Snapshot, EveryControllerKindResumesBitForBitFromAStateCopiedAtStepK) {
  Experiment e;
  e.sim = noisy_rooms_spec(Localisation::kGroundTruth);
  for (const char* name : kBaselineNames)
    expect_snapshot_resumes(e.sim, baseline_controllers(name, e, {}), name);
  // an Elman network (its context is memory) under the tether layer (more memory)
  e.network.type = NetworkType::kElman;
  Rng rng(5);
  Genome genes(weight_count(e.network));
  for (double& g : genes) g = rng.uniform01();
  e.connectivity.mode = ConnectivityMode::kTether;
  expect_snapshot_resumes(e.sim, genome_controllers(e, genes), "elman genome under tether");
}

TEST(Snapshot, BeliefsAndOdometryResumeToo) {
  Experiment e;
  e.sim = noisy_rooms_spec(Localisation::kOdometryRab);
  expect_snapshot_resumes(e.sim, baseline_controllers("cohesive", e, {}), "odometry_rab");
  e.sim.localisation.mode = Localisation::kOdometry;
  expect_snapshot_resumes(e.sim, baseline_controllers("random", e, {}), "odometry");
}

TEST(Snapshot, ControllersThatStartAfreshGoAnotherWay) {
  // what the test above relies on: the controllers' memory is in the state, and it matters
  Experiment e;
  e.sim = noisy_rooms_spec(Localisation::kGroundTruth);
  const ControllerFactory random = baseline_controllers("random", e, {});
  MappedRun a(e.sim, random);
  a.run(200);
  SimulationState snap = a.sim->snapshot();
  const SharedMapper map_snap = a.map;
  const auto want = a.run(300);
  for (int i = 0; i < e.sim.robots; ++i) snap.controllers[i] = random(i, 12345);
  MappedRun b(e.sim, random);
  b.map = map_snap;
  b.sim->restore(snap);
  EXPECT_NE(b.run(300), want);
}

TEST(Snapshot, TheHashSeesEveryArrayAndARestoreChecksTheSwarm) {
  Experiment e;
  e.sim = noisy_rooms_spec(Localisation::kOdometry);
  MappedRun a(e.sim, baseline_controllers("braitenberg", e, {}));
  a.run(50);
  const SimulationState s = a.sim->snapshot();
  const uint64_t h = state_hash(s);
  auto changed = [&](const std::function<void(SimulationState&)>& edit) {
    SimulationState c = s;
    edit(c);
    return state_hash(c) != h;
  };
  EXPECT_TRUE(changed([](SimulationState& c) { c.poses[3].yaw_rad += 1e-15; }));
  EXPECT_TRUE(changed([](SimulationState& c) { c.frames[1].ir_raw[4] += 1.0; }));
  EXPECT_TRUE(changed([](SimulationState& c) { c.ir_rng[2].next_u64(); }));
  EXPECT_TRUE(changed([](SimulationState& c) { ++c.stats[0].collisions; }));
  EXPECT_TRUE(changed([](SimulationState& c) { c.touching[5].push_back(9); }));
  EXPECT_TRUE(changed([](SimulationState& c) { c.beliefs[0].cov[4] = 0.5; }));
  EXPECT_TRUE(changed([](SimulationState& c) { ++c.step; }));
  EXPECT_FALSE(changed([](SimulationState&) {}));
  // a snapshot of another swarm (or localisation) is refused, not half restored
  SimulationSpec other = e.sim;
  other.robots = 5;
  MappedRun b(other, baseline_controllers("braitenberg", e, {}));
  EXPECT_THROW(b.sim->restore(s), AssertionFailure);
  other.robots = 6;
  other.localisation.mode = Localisation::kGroundTruth;
  MappedRun c(other, baseline_controllers("braitenberg", e, {}));
  EXPECT_THROW(c.sim->restore(s), AssertionFailure);
}

TEST(Snapshot, ReseededNoiseAndNewControllersAreSeededAsASimulationOfThatSeed) {
  Experiment e;
  e.sim = noisy_rooms_spec(Localisation::kOdometry);
  const ControllerFactory random = baseline_controllers("random", e, {});
  MappedRun a(e.sim, random);
  const SimulationState start = a.sim->snapshot();
  const auto want = a.run(200);
  // at step 0, the spec's own seed gives the streams and controllers the simulation has
  SimulationState same = start;
  reseed_noise(same, e.sim.seed);
  replace_controllers(same, random, e.sim.seed);
  EXPECT_EQ(state_hash(same), state_hash(start));
  MappedRun b(e.sim, random);
  b.sim->restore(same);
  EXPECT_EQ(b.run(200), want);
  // another seed: another draw of the noise, the same controllers (a branch)
  SimulationState other = start;
  reseed_noise(other, e.sim.seed + 1);
  EXPECT_NE(state_hash(other), state_hash(start));
  MappedRun c(e.sim, random);
  c.sim->restore(other);
  EXPECT_NE(c.run(200), want);
  EXPECT_EQ(c.sim->odometry()[0].believed_left_radius_m(),
            a.sim->odometry()[0].believed_left_radius_m());  // (its hardware stays)
}

// Controllers see only their own frames: the control stage gives the same, step for step,
// whatever the robots' split among threads and the order the ranges run in.
TEST(Simulation, TheControlStageGivesTheSameWhateverTheSplit) {
  Experiment e;
  e.sim = noisy_rooms_spec(Localisation::kOdometryRab);
  e.network.type = NetworkType::kElman;
  e.network.rab_inputs = true;
  e.network.map.sectors = 4;
  e.network.inputs = input_count(e.network);
  Rng rng(3);
  Genome genes(weight_count(e.network));
  for (double& g : genes) g = rng.uniform01();
  e.connectivity.mode = ConnectivityMode::kTether;
  const std::vector<std::pair<std::string, ControllerFactory>> kinds = {
      {"frontier", baseline_controllers("frontier", e, {})},
      {"frontier_tethered", baseline_controllers("frontier_tethered", e, {})},
      {"cohesive", baseline_controllers("cohesive", e, {})},
      {"map-reading Elman genome under tether", genome_controllers(e, genes)}};
  // `parts` ranges, the last first, each on a thread of its own
  auto threads = [](int parts) {
    return [parts](int n, const std::function<void(int, int)>& body) {
      std::vector<std::thread> running;
      for (int p = parts - 1; p >= 0; --p)
        running.emplace_back(body, n * p / parts, n * (p + 1) / parts);
      for (std::thread& t : running) t.join();
    };
  };
  for (const auto& [name, controllers] : kinds) {
    SCOPED_TRACE(name);
    MappedRun serial(e.sim, controllers);
    const auto want = serial.run(300);
    ASSERT_NE(want.front(), want.back());
    for (int parts : {2, 3, 6}) {
      MappedRun split(e.sim, controllers);
      split.sim->set_control_split(threads(parts));
      EXPECT_EQ(split.run(300), want) << parts << " parts";
      EXPECT_EQ(state_hash(split.sim->state()), state_hash(serial.sim->state()));
    }
  }
}

}  // namespace
}  // namespace swarm
