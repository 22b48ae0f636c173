// The evolution loop: evaluate a generation through an Evaluator, record its statistics, breed
// the next one. The whole state is (generation, population): the GA's generator is derived from
// (job seed, generation), so a checkpoint needs nothing else.
#pragma once

#include <memory>
#include <vector>

#include "swarm/evaluation.h"

namespace swarm {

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
};

class Evolution {
 public:
  explicit Evolution(const Experiment& e);  // generation 0, random population
  Evolution(const Experiment& e, int generation, std::vector<Genome> population);  // resume
  // the same on a model shared with others (built once per job)
  explicit Evolution(std::shared_ptr<const ExperimentModel> model);
  Evolution(std::shared_ptr<const ExperimentModel> model, int generation,
            std::vector<Genome> population);

  // Evaluates the current generation, then breeds the next.
  GenerationStats step(Evaluator& evaluator);

  int generation() const { return generation_; }
  const std::vector<Genome>& population() const { return population_; }
  bool done() const { return generation_ >= model_->experiment().generations; }
  const ExperimentModel& model() const { return *model_; }

 private:
  std::shared_ptr<const ExperimentModel> model_;
  int generation_ = 0;
  std::vector<Genome> population_;
};

// Summary statistics of a generation's fitness values (population standard deviation).
GenerationStats summarize(int generation, const std::vector<Genome>& population,
                          std::vector<GenomeResult> results);

}  // namespace swarm
