// Evaluating genomes: trials of a swarm that shares one genome, with seeds from identities.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "swarm/arena.h"
#include "swarm/base.h"
#include "swarm/controller.h"
#include "swarm/fitness.h"
#include "swarm/mapping.h"
#include "swarm/neural_network.h"
#include "swarm/optimizer.h"
#include "swarm/simulation.h"

namespace swarm {

struct ValidationSpec;  // benchmark.h
struct ArchiveSpec;     // archive.h

// Runs independent tasks, in any order and on any threads, and returns when all are done. The
// engine starts no threads: the job loop passes a runner that runs them in parallel.
using TaskRunner = std::function<void(const std::vector<std::function<void()>>& tasks)>;
// The tasks given to `run`, or in turn when it is empty.
void run_tasks(const std::vector<std::function<void()>>& tasks, const TaskRunner& run);

// The arenas a job trains on, when more than its one: fixed arenas (built-in or inline), then
// the arenas of each generator entry, in order. Index k runs over all of them.
struct ArenaSet {
  std::vector<ArenaSpec> fixed;
  std::vector<RoomsParams> generated;
  int size() const;
  ArenaSpec at(int k) const;  // 0 <= k < size()
  bool empty() const { return size() == 0; }
};

constexpr int kMaxTrainingArenas = 200;

// Every generator valid (paths "generated[k]...") and at most kMaxTrainingArenas arenas in all
// ("size").
Problems validate(const ArenaSet& set);

// Domain randomisation: each trial draws its sensor and motor parameters uniformly from these
// ranges (from its own seed), so that a controller does not learn one simulator's exact numbers.
// A range [a, a] fixes the value; disabled, the trial keeps the job's own values.
struct Randomisation {
  bool enabled = false;
  double ir_gain[2] = {0.8, 1.2};             // sensors.ir.gain
  double ir_noise_scale[2] = {0.5, 2.0};      // sensors.ir.noise_scale
  double wheel_gain[2] = {0.9, 1.1};          // swarm.wheel_gain
  double wheel_noise[2] = {0.0, 0.1};         // swarm.wheel_noise_fraction
  double rab_range_noise_m[2] = {0.0, 0.05};  // sensors.rab.range_noise_sd_m
  double rab_loss[2] = {0.0, 0.2};            // sensors.rab.loss_probability

  // where each [min, max] must lie (min <= max is a rule between the two)
  static constexpr Range kIrGainRange = closed(0.1, 10);
  static constexpr Range kIrNoiseScaleRange = closed(0, 10);
  static constexpr Range kWheelGainRange = closed(0.1, 10);
  static constexpr Range kWheelNoiseRange = closed(0, 0.99);
  static constexpr Range kRabRangeNoiseRange = closed(0, 10);
  static constexpr Range kRabLossRange = closed(0, 1);
};

Problems validate(const Randomisation& r);
// The spec of one trial under `r` (sim unchanged when r is disabled).
SimulationSpec randomised(const SimulationSpec& sim, const Randomisation& r, uint64_t trial_seed);

// Everything one evolution job needs (immutable once validated; share it between threads).
struct Experiment {
  SimulationSpec sim;  // arena, swarm, sensors, physics; sim.seed is set per trial
  // when not empty, each trial runs in training.at(trial_arena(...)) and sim.arena is
  // training.at(0) (what a picture of the job shows by default)
  ArenaSet training;
  // when not empty, each trial's swarm size is drawn from these (as arenas are: the same for
  // every genome of a generation) and sim.robots is the largest
  std::vector<int> robot_counts;
  Randomisation randomisation;
  NetworkShape network;
  // the layer every robot's controller runs under (the genome's; a benchmark may set the
  // baselines' own): mode none by default
  ConnectivityParams connectivity;
  GaParams ga;  // population (all optimisers); elite, rates (the GA)
  OptimizerParams optimizer;
  // when not empty, genome 0 of generation 0 (the others are random): an evolution that goes on
  // from an evolved genome (CMA-ES and xNES centre their first distribution on generation 0's
  // best); initial_genome names where it came from
  Genome initial_genes;
  std::string initial_genome;
  int generations = 100;
  int trials = 5;    // per genome, each from its own start poses
  int steps = 1000;  // per trial
  FitnessSpec fitness;
  // evolution.validation: the suite the job's champion is chosen on (null: none; the champion is
  // then the best training fitness)
  std::shared_ptr<const ValidationSpec> validation;
  // evolution.archive: the grid MAP-Elites fills (required by map_elites, refused otherwise)
  std::shared_ptr<const ArchiveSpec> archive;
  MappingParams mapping;
  uint64_t seed = 1;   // the job seed every other seed derives from
  std::string name;    // for humans
  std::string preset;  // the shipped job preset it was made from ("": none), for humans
};

constexpr int kMaxGenerations = 100000;
constexpr int kMaxTrials = 100;
constexpr int kMaxSteps = 100000;
constexpr Range kGenerationsRange = closed(1, kMaxGenerations);
constexpr Range kTrialsRange = closed(1, kMaxTrials);
constexpr Range kStepsRange = closed(1, kMaxSteps);

Problems validate(const Experiment& e);

// Runs every robot of `e` under the connectivity layer `p`, with R&B on when the layer has a mode
// (it hears the team-mates), as replays and benchmarks given --connectivity do.
void set_connectivity(Experiment& e, const ConnectivityParams& p);

// Seeds from identities: the same (job seed, generation, genome, trial) gives the same trial.
uint64_t trial_seed(uint64_t job_seed, int generation, int genome, int trial);
uint64_t ga_seed(uint64_t job_seed, int generation);
// The training arena of a trial: the same for every genome of a generation (they are compared
// on the same arenas), drawn from (job seed, generation, trial). 0 without a training set.
int trial_arena(const Experiment& e, int generation, int trial);
// That arena itself (sim.arena without a training set).
ArenaSpec trial_arena_spec(const Experiment& e, int generation, int trial);
// The swarm size of a trial: drawn from robot_counts by (job seed, generation, trial), or
// sim.robots without a list.
int trial_robots(const Experiment& e, int generation, int trial);
constexpr int kMaxRobotCounts = 16;

enum class TrialFailure { kNone = 0, kInvalidCommand, kEscaped, kNoStartPoses };
const char* failure_name(TrialFailure f);

struct TrialResult {
  double fitness = 0.0;  // 0 (the worst) when the trial failed
  TrialFailure failure = TrialFailure::kNone;
  bool mapped = false;  // the map was built: `map` holds its scores (else zeros)
  MapMetrics map;
  double coverage_while_connected = 0.0;  // ExplorationTracker's E (when mapped)
  FieldMetrics field;                     // (when mapped; the overlap when map_metrics)
  int arena = 0;                          // index in the experiment's arenas
  int robots = 0;                         // swarm size
  double connected_fraction = 0.0;
  // the share of robot-steps in which a connectivity layer changed the command (0 without one)
  double layer_intervention = 0.0;
  PoseError pose_error;               // beliefs against the truth (zeros under ground truth)
  std::vector<double> path_length_m;  // per robot
  // the mean distance of a robot to the swarm's centroid over the steps (true poses), m: only
  // computed when an archive describes behaviours by it (else 0)
  double dispersion_m = 0.0;
  StepHealth health;
};

// What every trial of an experiment shares, built once and then only read (by any number of
// threads): the experiment itself, each arena's SimulationModel (its boxes, their indexes,
// Bullet's shapes) and the ground truth on the map's grid. A trial's own state (the
// simulation, its mapper) holds only what changes; so does Bullet's world (its collision
// objects, dispatcher and pools: 11 us a simulation in all, engine_bench).
class ExperimentModel {
 public:
  explicit ExperimentModel(const Experiment& e);
  const Experiment& experiment() const { return e_; }
  // the arenas trials run in (sim.arena alone without a training set)
  int num_arenas() const { return static_cast<int>(arenas_.size()); }
  const ArenaSpec& arena(int k) const {
    SWARM_ASSERT(k >= 0 && k < num_arenas(), "an arena index outside the experiment's");
    return arenas_[k];
  }
  // 1 where a map cell's centre lies in a wall or an obstacle (the metrics' reference)
  const std::vector<uint8_t>& truth(int k = 0) const {
    SWARM_ASSERT(k >= 0 && k < static_cast<int>(truths_.size()), "no ground truth for that arena");
    return truths_[k];
  }
  // what the simulations of arena k share (null for an arena that does not make one: its
  // trials' simulations report its problems)
  const std::shared_ptr<const SimulationModel>& simulation_model(int k) const {
    SWARM_ASSERT(k >= 0 && k < num_arenas(), "an arena index outside the experiment's");
    return models_[k];
  }

 private:
  Experiment e_;
  std::vector<ArenaSpec> arenas_;
  std::vector<std::vector<uint8_t>> truths_;
  std::vector<std::shared_ptr<const SimulationModel>> models_;
};

// True for the fitness functions that read the shared map (coverage, exploration): the others
// are evaluated without a mapper.
bool fitness_reads_map(FitnessKind kind);
// ...and the experiments whose trials build the map: those, and NSGA-II's (its objectives are
// coverage and connected fraction)
bool reads_map(const Experiment& e);

// Another physics engine for a trial (the Enki replay): given the simulation just created (its
// arena, start poses), returns what takes each control step (by Simulation::step_with()).
using PhysicsFactory = std::function<std::function<void(Simulation&)>(const Simulation&)>;

// What a trial can hand back besides its result (each optional), and the physics it steps with.
struct TrialOutputs {
  OccupancyGrid* grid = nullptr;     // the final map (turns mapping on)
  StepObserver* observer = nullptr;  // e.g. a trajectory recorder, called after the others
  bool map_metrics = false;          // map and score it even if the fitness does not need it
  std::vector<Pose2>* initial_poses = nullptr;  // where the robots started
  PhysicsFactory physics;                       // empty: ours (Simulation::step())
  // the explored share of the free floor every kCoverageCurveSteps steps (ExplorationTracker's
  // C at each interval's end; turns mapping on): coverage over time, as exploration papers draw
  std::vector<float>* coverage_curve = nullptr;
};
constexpr int kCoverageCurveSteps = 10;

// One trial as run_trial runs it, a control step at a time: the simulation with its shared map
// and the trackers its result comes from. A value: a copy is a snapshot of all of it, and
// stepping the copy branches the run (the copy writes to none of the caller's outputs but the
// coverage curve it keeps; give it an observer of its own). A trial on another engine's physics
// is not copied.
class Trial {
 public:
  // Trial `seed` of `controllers` in the model's arena `arena` with `robots` robots (0:
  // sim.robots); the model must outlive it. ok() is false when the robots could not be placed.
  Trial(const ExperimentModel& m, const ControllerFactory& controllers, uint64_t seed,
        TrialOutputs outputs = {}, int arena = 0, int robots = 0);
  Trial(const Trial& other);
  Trial& operator=(const Trial&) = delete;
  ~Trial();

  bool ok() const;
  // its steps are done, or a broken simulation ended it (a broken trial is not worth finishing)
  bool done() const;
  void step();
  void run();                 // until done()
  void run_to(int64_t step);  // until `step` steps are done, or done()
  // what it measured so far (at done(): run_trial's result)
  TrialResult result() const;

  Simulation& simulation();  // (e.g. to restore an edited state: other controllers, reseeded noise)
  const Simulation& simulation() const;
  const SharedMapper* mapper() const;  // null when the trial builds no map
  // the explored share every kCoverageCurveSteps steps so far (when the outputs asked for it)
  const std::vector<float>& coverage_curve() const;
  // called after the trial's own observers each step, in place of the outputs' observer
  void set_observer(StepObserver* observer);

  // Makes this trial (a copy of a run at its current step) a branch of that run: with `draw`
  // b >= 1 its noise streams are drawn anew from (seed, step, b), with 0 they go on as the
  // run's; with `then`, every robot's controller is made anew by it (seeded from the same).
  // (swarmmap replay --from-step, a replay request's "branch")
  void branch(const ControllerFactory& then, int draw);

 private:
  struct Parts;
  void wire();
  const ExperimentModel* m_;
  std::unique_ptr<Parts> p_;
};

// Runs one trial of `controllers` (a fresh simulation: reset = rebuild) in the model's arena
// `arena` with `robots` robots (0: sim.robots). The map is built, and TrialResult::map scored,
// only where the fitness or the controllers read it or `outputs` asks for it.
TrialResult run_trial(const ExperimentModel& m, const ControllerFactory& controllers, uint64_t seed,
                      TrialOutputs outputs = {}, int arena = 0, int robots = 0);
// The same with a model built for this one trial (replays).
TrialResult run_trial(const Experiment& e, const ControllerFactory& controllers, uint64_t seed,
                      TrialOutputs outputs = {});

struct GenomeResult {
  double fitness = 0.0;  // mean over trials
  int failed_trials = 0;
  std::vector<TrialResult> trials;
};

// All trials of one genome of one generation (`outputs` applies to every trial).
GenomeResult evaluate_genome(const ExperimentModel& m, const Genome& genes, int generation,
                             int index, TrialOutputs outputs = {});

// The controllers of a genome: every robot runs the same network, under e.connectivity.
ControllerFactory genome_controllers(const Experiment& e, const Genome& genes);

// Evaluates a batch of genomes; results in genome order. Implementations may use threads,
// processes or machines: each result depends only on (experiment, genes, generation, index).
class Evaluator {
 public:
  virtual ~Evaluator() = default;
  virtual std::vector<GenomeResult> evaluate(const ExperimentModel& m, int generation,
                                             const std::vector<Genome>& genomes) = 0;
};

class SerialEvaluator final : public Evaluator {
 public:
  std::vector<GenomeResult> evaluate(const ExperimentModel& m, int generation,
                                     const std::vector<Genome>& genomes) override;
};

}  // namespace swarm
