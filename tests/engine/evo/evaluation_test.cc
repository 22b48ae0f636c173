// Tests for engine/evo/src/evaluation.cc: a Trial stepped by hand is run_trial, and a copy of it
// at step K (a snapshot of the simulation, the map and every tracker) finishes as the original.
#include "swarm/evaluation.h"

#include <gtest/gtest.h>

#include <memory>

#include "swarm/archive.h"
#include "swarm/benchmark.h"
#include "swarm/neural_network.h"

namespace swarm {
namespace {

// Every part a trial measures with: a map-reading Elman network under the tether layer, the
// exploration fitness, the field's metrics with the overlap, the coverage curve and dispersion.
Experiment every_tracker(FitnessKind fitness) {
  Experiment e;
  RoomsParams rooms;
  rooms.seed = 31;
  rooms.boxes_max = 3;
  e.sim.arena = generate_rooms(rooms, 0);
  e.sim.robots = 5;
  e.sim.rab.enabled = true;
  e.sim.rab.loss_probability = 0.05;
  e.sim.motors.wheel_noise_fraction = 0.05;
  e.network.type = NetworkType::kElman;
  e.network.rab_inputs = true;
  e.network.map.sectors = 4;
  e.network.inputs = input_count(e.network);
  e.connectivity.mode = ConnectivityMode::kTether;
  e.fitness.kind = fitness;
  auto archive = std::make_shared<ArchiveSpec>();
  archive->descriptors = {Descriptor::kDispersion, Descriptor::kOverlapRate};
  archive->bins = {4, 4};
  e.archive = archive;
  e.steps = 600;
  return e;
}

ControllerFactory some_genome(const Experiment& e) {
  Rng rng(8);
  Genome genes(weight_count(e.network));
  for (double& g : genes) g = rng.uniform01();
  return genome_controllers(e, genes);
}

void expect_same(const TrialResult& a, const TrialResult& b) {
  EXPECT_EQ(a.fitness, b.fitness);
  EXPECT_EQ(a.failure, b.failure);
  EXPECT_EQ(a.mapped, b.mapped);
  EXPECT_EQ(a.map.coverage, b.map.coverage);
  EXPECT_EQ(a.map.occupied_precision, b.map.occupied_precision);
  EXPECT_EQ(a.map.mapped_occupied, b.map.mapped_occupied);
  EXPECT_EQ(a.coverage_while_connected, b.coverage_while_connected);
  EXPECT_EQ(a.field.lcn_mean_m2, b.field.lcn_mean_m2);
  EXPECT_EQ(a.field.t50_s, b.field.t50_s);
  EXPECT_EQ(a.field.overlap_rate, b.field.overlap_rate);
  EXPECT_EQ(a.connected_fraction, b.connected_fraction);
  EXPECT_EQ(a.layer_intervention, b.layer_intervention);
  EXPECT_EQ(a.path_length_m, b.path_length_m);
  EXPECT_EQ(a.dispersion_m, b.dispersion_m);
  EXPECT_EQ(a.health.projection_passes, b.health.projection_passes);
}

// counts the steps it is called after
struct StepCounter final : StepObserver {
  void on_step(const Simulation&) override { ++steps; }
  int steps = 0;
};

TEST(Trial, ACopyAtStepKFinishesAsTheOriginalAndAsRunTrial) {
  for (FitnessKind kind :
       {FitnessKind::kExploration, FitnessKind::kCoverage, FitnessKind::kGradedComms}) {
    SCOPED_TRACE(fitness_name(kind));
    const Experiment e = every_tracker(kind);
    const ExperimentModel m(e);
    const ControllerFactory controllers = some_genome(e);
    std::vector<float> curve;
    OccupancyGrid grid;
    TrialOutputs out;
    out.coverage_curve = &curve;
    out.grid = &grid;
    const TrialResult whole = run_trial(m, controllers, 1234, out);
    ASSERT_EQ(whole.failure, TrialFailure::kNone);
    ASSERT_GT(whole.map.coverage, 0.0);
    ASSERT_GT(whole.field.overlap_rate, 0.0);
    ASSERT_GT(whole.dispersion_m, 0.0);
    ASSERT_EQ(curve.size(), 60u);

    StepCounter counted;
    std::vector<float> unused;
    out.coverage_curve = &unused;
    out.grid = nullptr;
    out.observer = &counted;
    Trial trial(m, controllers, 1234, out);
    trial.run_to(250);
    const Trial copy(trial);
    // every trial of the experiment's arena, and every copy, reads the model's one scene
    ASSERT_NE(m.simulation_model(0), nullptr);
    EXPECT_EQ(trial.simulation().model(), m.simulation_model(0));
    EXPECT_EQ(copy.simulation().model(), m.simulation_model(0));
    trial.run();
    EXPECT_TRUE(trial.done());
    expect_same(trial.result(), whole);
    EXPECT_EQ(trial.coverage_curve(), curve);
    EXPECT_EQ(counted.steps, 600);

    Trial branch(copy);  // (a copy of the copy: the snapshot stays as it was taken)
    StepCounter own;
    branch.set_observer(&own);
    EXPECT_EQ(branch.simulation().steps_done(), 250);
    branch.run();
    expect_same(branch.result(), whole);
    EXPECT_EQ(branch.coverage_curve(), curve);
    EXPECT_EQ(branch.mapper()->grid().log_odds, grid.log_odds);
    EXPECT_EQ(own.steps, 350);      // its own observer, from the snapshot on
    EXPECT_EQ(counted.steps, 600);  // and none of the original's
  }
}

TEST(Trial, ABranchWithOtherControllersGoesAnotherWay) {
  const Experiment e = every_tracker(FitnessKind::kExploration);
  const ExperimentModel m(e);
  Trial trial(m, some_genome(e), 99);
  for (int k = 0; k < 300; ++k) trial.step();
  Trial branch(trial);
  // from the same state, every robot hands over to the frontier planner
  SimulationState s = branch.simulation().snapshot();
  const ControllerFactory frontier = baseline_controllers("frontier", e, {});
  for (int i = 0; i < e.sim.robots; ++i) s.controllers[i] = frontier(i, 7);
  branch.simulation().restore(s);
  trial.run();
  branch.run();
  EXPECT_EQ(branch.simulation().steps_done(), 600);
  EXPECT_NE(branch.result().map.coverage, trial.result().map.coverage);
  EXPECT_NE(branch.result().path_length_m, trial.result().path_length_m);
  // the first 300 steps are shared: the branch's map holds what the trunk's held then
  EXPECT_GT(branch.result().map.coverage, 0.0);
}

TEST(Trial, ATrialWhoseRobotsCannotBePlacedFailsAsRunTrialSays) {
  Experiment e;
  e.sim.arena.spawn = {-0.05, 0.05, -0.05, 0.05, 0.0, 0.0};  // room for one robot
  e.sim.robots = 4;
  const ExperimentModel m(e);
  Trial trial(m, baseline_controllers("braitenberg", e, {}), 1);
  EXPECT_FALSE(trial.ok());
  EXPECT_TRUE(trial.done());
  EXPECT_EQ(trial.result().failure, TrialFailure::kNoStartPoses);
  EXPECT_THROW(trial.step(), AssertionFailure);
}

}  // namespace
}  // namespace swarm
