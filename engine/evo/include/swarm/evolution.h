// The evolution loop: evaluate a generation through an Evaluator, record its statistics, breed
// the next one with the job's optimiser. The whole state is (generation, population, optimiser
// state): the GA's generator is derived from (job seed, generation), so for it the state is
// empty; CMA-ES and xNES remember their distribution.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "swarm/archive.h"
#include "swarm/evaluation.h"
#include "swarm/optimizer.h"
#include "swarm/validation.h"

namespace swarm {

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

}  // namespace swarm
