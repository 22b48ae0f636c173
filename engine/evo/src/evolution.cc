#include "swarm/evolution.h"

#include <cmath>

#include "swarm/archive.h"
#include "swarm/base.h"
#include "swarm/optimizer.h"

namespace swarm {

Evolution::Evolution(const Experiment& e) : Evolution(std::make_shared<ExperimentModel>(e)) {}

Evolution::Evolution(const Experiment& e, int generation, std::vector<Genome> population,
                     const std::string& optimizer_state)
    : Evolution(std::make_shared<ExperimentModel>(e), generation, std::move(population),
                optimizer_state) {}

namespace {
std::unique_ptr<Optimizer> optimizer_of(const Experiment& e) {
  if (e.optimizer.algorithm == Algorithm::kMapElites) {
    SWARM_ASSERT(e.archive, "map_elites needs evolution.archive");
    return make_map_elites(*e.archive, e.ga.population, e.seed, weight_count(e.network));
  }
  return make_optimizer(e.optimizer, e.ga, e.seed, weight_count(e.network));
}
}  // namespace

Evolution::Evolution(std::shared_ptr<const ExperimentModel> model)
    : model_(std::move(model)), optimizer_(optimizer_of(model_->experiment())) {
  const Experiment& e = model_->experiment();
  Rng rng(derive_seed(e.seed, {stream_id(Stream::kInitialPopulation)}));
  population_ = random_population(e.ga.population, weight_count(e.network), rng);
  if (!e.initial_genes.empty() && !population_.empty()) population_[0] = e.initial_genes;
}

Evolution::Evolution(std::shared_ptr<const ExperimentModel> model, int generation,
                     std::vector<Genome> population, const std::string& optimizer_state)
    : model_(std::move(model)),
      optimizer_(optimizer_of(model_->experiment())),
      generation_(generation),
      population_(std::move(population)) {
  optimizer_->restore(optimizer_state);
}

GenerationStats summarize(int generation, const std::vector<Genome>& pop,
                          std::vector<GenomeResult> results) {
  GenerationStats s;
  s.generation = generation;
  const int n = static_cast<int>(results.size());
  std::vector<double> f(n);
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    f[i] = results[i].fitness;
    sum += f[i];
    if (results[i].failed_trials > 0) ++s.failed_genomes;
    for (const TrialResult& t : results[i].trials) {
      if (t.failure == TrialFailure::kInvalidCommand) ++s.failed_trials_invalid;
      if (t.failure == TrialFailure::kEscaped) ++s.failed_trials_escaped;
      if (t.failure == TrialFailure::kNoStartPoses) ++s.failed_trials_placement;
    }
  }
  s.mean = n ? sum / n : 0.0;
  double var = 0.0;
  s.best_index = 0;
  s.best = n ? f[0] : 0.0;
  s.worst = n ? f[0] : 0.0;
  for (int i = 0; i < n; ++i) {
    var += (f[i] - s.mean) * (f[i] - s.mean);
    if (f[i] > s.best) {  // first best wins ties: deterministic
      s.best = f[i];
      s.best_index = i;
    }
    if (f[i] < s.worst) s.worst = f[i];
  }
  s.std = n ? std::sqrt(var / n) : 0.0;
  if (n) {
    s.best_genome = pop[s.best_index];
    s.best_result = std::move(results[s.best_index]);
  }
  return s;
}

Objectives objectives(Algorithm a, const GenomeResult& r) {
  if (a != Algorithm::kNsga2) return {r.fitness};
  if (r.failed_trials > 0 || r.trials.empty()) return {0.0, 0.0};
  double coverage = 0.0, connected = 0.0;
  for (const TrialResult& t : r.trials) {
    coverage += t.map.coverage;
    connected += t.connected_fraction;
  }
  const double n = static_cast<double>(r.trials.size());
  return {coverage / n, connected / n};
}

GenerationStats Evolution::step(Evaluator& evaluator) {
  std::vector<GenomeResult> results = evaluator.evaluate(*model_, generation_, population_);
  SWARM_ASSERT(results.size() == population_.size(),
               "an evaluator must give one result per genome");
  const Algorithm algorithm = model_->experiment().optimizer.algorithm;
  std::vector<Objectives> objs;
  for (const GenomeResult& r : results)
    objs.push_back(algorithm == Algorithm::kMapElites
                       ? map_elites_objectives(*model_->experiment().archive, r)
                       : objectives(algorithm, r));
  std::vector<FrontPoint> front;
  if (algorithm == Algorithm::kNsga2)
    for (int i : non_dominated(objs))
      front.push_back({i, objs[i][0], objs[i][1], results[i].fitness, population_[i]});
  std::vector<ValidationCandidate> candidates;
  if (validates_at(model_->experiment(), generation_)) {
    std::vector<double> fitness;
    for (const GenomeResult& r : results) fitness.push_back(r.fitness);
    candidates = validation_candidates(model_->experiment(), population_, fitness);
  }
  GenerationStats stats = summarize(generation_, population_, std::move(results));
  stats.front = std::move(front);
  stats.validation_candidates = std::move(candidates);
  population_ = optimizer_->next(population_, objs, generation_);
  if (const Archive* a = optimizer_->archive()) {
    stats.archive.emplace();
    stats.archive->filled = static_cast<int>(a->cells().size());
    stats.archive->filled_share = a->filled_share();
    stats.archive->qd_score = a->qd_score();
    for (int cell : optimizer_->changed_cells()) {
      const Elite* e = a->at(cell);
      stats.archive->changes.push_back({cell, e != nullptr, e ? *e : Elite{}});
    }
  }
  ++generation_;
  return stats;
}

}  // namespace swarm
