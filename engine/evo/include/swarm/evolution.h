// Evolution and what one generation records.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "swarm/archive.h"
#include "swarm/benchmark.h"
#include "swarm/evaluation.h"
#include "swarm/mapping.h"
#include "swarm/optimizer.h"

namespace swarm {

// ---------------------------------------------------------------------------------------------
// The evolution loop: evaluate a generation through an Evaluator, record its statistics, breed
// the next one with the job's optimiser. The whole state is (generation, population, optimiser
// state): the GA's generator is derived from (job seed, generation), so for it the state is
// empty; CMA-ES and xNES remember their distribution.

// A genome on a generation's Pareto front (NSGA-II): its place in the generation and its
// objectives, the means over its trials.
struct FrontPoint {
  int index = 0;
  double coverage = 0.0;
  double connected_fraction = 0.0;
  double fitness = 0.0;  // the job's fitness, for reference
  Genome genes;
};

// MAP-Elites: the archive after a generation was offered to it, and what changed in it.
struct ArchiveStats {
  int filled = 0;
  double filled_share = 0.0;
  double qd_score = 0.0;
  std::vector<ArchiveChange> changes;  // by cell
};

struct GenerationStats {
  int generation = 0;
  double best = 0.0, mean = 0.0, worst = 0.0, std = 0.0;
  int best_index = 0;
  Genome best_genome;
  GenomeResult best_result;
  int failed_genomes = 0;
  int failed_trials_invalid = 0;  // by reason
  int failed_trials_escaped = 0;
  int failed_trials_placement = 0;
  // NSGA-II: the generation's genomes no other of the generation dominates in (coverage,
  // connected fraction), by index; empty for the other algorithms
  std::vector<FrontPoint> front;
  // the genomes to validate when this generation is one of those validated (validates_at)
  std::vector<ValidationCandidate> validation_candidates;
  std::optional<ArchiveStats> archive;  // MAP-Elites only
};

// What the optimiser is told of a genome: {fitness}, or for NSGA-II {mean coverage, mean
// connected fraction} over its trials ({0, 0} when a trial failed, as the fitness is then 0).
Objectives objectives(Algorithm a, const GenomeResult& r);

class Evolution {
 public:
  explicit Evolution(const Experiment& e);  // generation 0, random population
  // resume: the population to evaluate next and the optimiser's state() as it was then
  Evolution(const Experiment& e, int generation, std::vector<Genome> population,
            const std::string& optimizer_state = {});
  // the same on a model shared with others (built once per job)
  explicit Evolution(std::shared_ptr<const ExperimentModel> model);
  Evolution(std::shared_ptr<const ExperimentModel> model, int generation,
            std::vector<Genome> population, const std::string& optimizer_state = {});

  // Evaluates the current generation, then breeds the next.
  GenerationStats step(Evaluator& evaluator);

  int generation() const { return generation_; }
  const std::vector<Genome>& population() const { return population_; }
  // what a checkpoint keeps besides the population (empty for the GA)
  std::string optimizer_state() const { return optimizer_->state(); }
  bool done() const { return generation_ >= model_->experiment().generations; }
  const ExperimentModel& model() const { return *model_; }

 private:
  std::shared_ptr<const ExperimentModel> model_;
  std::unique_ptr<Optimizer> optimizer_;
  int generation_ = 0;
  std::vector<Genome> population_;
};

// Summary statistics of a generation's fitness values (population standard deviation).
GenerationStats summarize(int generation, const std::vector<Genome>& population,
                          std::vector<GenomeResult> results);

// ---------------------------------------------------------------------------------------------
// What a generation leaves behind: its statistics and its best genome's first trial recorded in
// full (map, paths, final poses, metrics). Made once, inside the job, right after the
// generation is evaluated; everything that shows a generation (HTTP, pictures, DDS) reads it.

// Recorded paths are thinned to at most this many poses in all (every k-th step, the last
// step always), so a big swarm's long trial still gives a bounded record.
constexpr int64_t kMaxRecordedPoses = 200'000;

struct TrialRecord {
  int generation = 0;
  int genome_index = 0;
  int trial = 0;
  uint64_t seed = 0;   // trial_seed(job seed, generation, genome, trial)
  TrialResult result;  // with its map scored
  OccupancyGrid grid;  // the shared map at the end
  int path_stride_steps = 1;
  // per robot: the start pose, then the pose after every path_stride_steps-th step, and always
  // the pose after the last step
  std::vector<std::vector<Pose2>> paths;
  std::vector<Pose2> final_poses;
  int64_t steps = 0;  // steps the trial ran (fewer than asked when it failed)
};

struct GenerationResult {
  GenerationStats stats;  // best_result: every trial of the best genome with its map scored
  TrialRecord best_trial;
  // the recording gave exactly the fitness the evaluation gave (it must: trials are seeded
  // from identities); false points at nondeterminism and is reported, not hidden
  bool reproduced = true;
  // the generation's validation (evolution.validation), when it was one of those validated
  std::optional<ValidationResult> validation;
  // set by the runner that timed it
  double wall_s = 0.0;
  double record_s = 0.0;  // of wall_s, the recording (after the evaluation, which waits for it)
  int64_t end_unix_ns = 0;
  // set by the runner that recorded it: the recorded trial as a file (an MCAP recording,
  // server/mcap/); null for none
  std::shared_ptr<const std::string> recording;
};

// Runs the trials of `stats`' best genome again where their maps were not built (fitness that
// does not read the map), scoring every map, and records the first trial in full; and runs
// stats.validation_candidates on the validation suite (benchmark.h): one task per trial and per
// candidate, given to `run` (empty: one after the other on this thread). The result does not
// depend on how they ran. `best_trial_observer` is called each step of the recorded trial.
GenerationResult record_generation(const ExperimentModel& model, GenerationStats stats,
                                   const TaskRunner& run = {},
                                   StepObserver* best_trial_observer = nullptr);

// Records one trial of a genome in full (what record_generation() does for trial 0);
// `observer` is called each step as well.
TrialRecord record_trial(const ExperimentModel& model, const Genome& genes, int generation,
                         int genome_index, int trial, StepObserver* observer = nullptr);

}  // namespace swarm
