// Evaluating genomes: trials of a swarm that shares one genome, with seeds from identities.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "swarm/fitness.h"
#include "swarm/genetic_algorithm.h"
#include "swarm/map_metrics.h"
#include "swarm/mapper.h"
#include "swarm/neural_network.h"
#include "swarm/simulation.h"

namespace swarm {

// Everything one evolution job needs (immutable once validated; share it between threads).
struct Experiment {
  SimulationSpec sim;  // arena, swarm, sensors, physics; sim.seed is set per trial
  NetworkShape network;
  GaParams ga;
  int generations = 100;
  int trials = 5;    // per genome, each from its own start poses
  int steps = 1000;  // per trial
  FitnessSpec fitness;
  MappingParams mapping;
  uint64_t seed = 1;  // the job seed every other seed derives from
  std::string name;   // for humans
};

constexpr int kMaxGenerations = 100000;
constexpr int kMaxTrials = 100;
constexpr int kMaxSteps = 100000;

Problems validate(const Experiment& e);

// Seeds from identities: the same (job seed, generation, genome, trial) gives the same trial.
uint64_t trial_seed(uint64_t job_seed, int generation, int genome, int trial);
uint64_t ga_seed(uint64_t job_seed, int generation);

enum class TrialFailure { kNone = 0, kInvalidCommand, kEscaped, kNoStartPoses };
const char* failure_name(TrialFailure f);

struct TrialResult {
  double fitness = 0.0;  // 0 (the worst) when the trial failed
  TrialFailure failure = TrialFailure::kNone;
  MapMetrics map;
  double connected_fraction = 0.0;
  std::vector<double> path_length_m;  // per robot
  StepHealth health;
};

// What a trial can hand back besides its result (each optional).
struct TrialOutputs {
  OccupancyGrid* grid = nullptr;
  StepObserver* observer = nullptr;  // e.g. a trajectory recorder, called after the others
};

// Runs one trial of `controllers` (a fresh simulation: reset = rebuild).
TrialResult run_trial(const Experiment& e, const ControllerFactory& controllers, uint64_t seed,
                      TrialOutputs outputs = {});

struct GenomeResult {
  double fitness = 0.0;  // mean over trials
  int failed_trials = 0;
  std::vector<TrialResult> trials;
};

// All trials of one genome of one generation.
GenomeResult evaluate_genome(const Experiment& e, const Genome& genes, int generation, int index);

// Evaluates a batch of genomes; results in genome order. Implementations may use threads,
// processes or machines: each result depends only on (experiment, genes, generation, index).
class Evaluator {
 public:
  virtual ~Evaluator() = default;
  virtual std::vector<GenomeResult> evaluate(const Experiment& e, int generation,
                                             const std::vector<Genome>& genomes) = 0;
};

class SerialEvaluator final : public Evaluator {
 public:
  std::vector<GenomeResult> evaluate(const Experiment& e, int generation,
                                     const std::vector<Genome>& genomes) override;
};

}  // namespace swarm
