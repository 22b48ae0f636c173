#include "swarm/benchmark.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>

#include "swarm/base.h"

namespace swarm {

std::string ValidationSpec::name() const {
  std::string out;
  for (const BenchmarkSuite& s : suites) out += (out.empty() ? "" : "+") + s.name;
  return out;
}

Problems validate(const ValidationSpec& v) {
  Problems out;
  if (v.suites.empty() || v.suites.size() > kMaxValidationSuites)
    out.push_back({"suites", "must hold 1 to " + std::to_string(kMaxValidationSuites) + " suites"});
  size_t fewest_seeds = SIZE_MAX;
  for (size_t k = 0; k < v.suites.size(); ++k) {
    Problems suite = validate(v.suites[k]);
    prefix_paths(suite, v.suites.size() == 1 ? "suite" : "suites[" + std::to_string(k) + "]");
    out.insert(out.end(), suite.begin(), suite.end());
    fewest_seeds = std::min(fewest_seeds, v.suites[k].seeds.size());
  }
  if (v.suites.empty()) fewest_seeds = 0;
  check_in(out, "every", v.every, kValidationEveryRange);
  check_in(out, "top", v.top, kValidationTopRange);
  if (v.seeds < 1 || v.seeds > static_cast<int>(fewest_seeds))
    out.push_back({"seeds", "must be in [1, " + std::to_string(fewest_seeds) +
                                "] (the fewest seeds of a suite)"});
  check_in(out, "min_connected", v.min_connected, kMinConnectedRange);
  return out;
}

bool validates_at(const Experiment& e, int generation) {
  if (!e.validation) return false;
  return (generation + 1) % e.validation->every == 0 || generation + 1 == e.generations;
}

bool beats(const ValidationCandidate& a, int ga, const ValidationCandidate& b, int gb) {
  if (a.eligible != b.eligible) return a.eligible;
  if (a.score != b.score) return a.score > b.score;
  return ga < gb;  // (within a generation the first listed wins: callers keep it)
}

std::vector<ValidationCandidate> validation_candidates(const Experiment& e,
                                                       const std::vector<Genome>& population,
                                                       const std::vector<double>& fitness) {
  std::vector<ValidationCandidate> out;
  if (!e.validation || population.empty()) return out;
  std::vector<int> order(population.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return fitness[a] > fitness[b]; });
  const size_t top = std::min<size_t>(e.validation->top, order.size());
  for (size_t k = 0; k < top; ++k) {
    ValidationCandidate c;
    c.index = order[k];
    c.fitness = fitness[order[k]];
    c.genes = population[order[k]];
    out.push_back(std::move(c));
  }
  const Algorithm a = e.optimizer.algorithm;
  if (a == Algorithm::kCmaes || a == Algorithm::kXnes) {
    ValidationCandidate c;
    c.index = kCentroidCandidate;
    c.genes.assign(population[0].size(), 0.0);
    for (const Genome& g : population)
      for (size_t i = 0; i < g.size(); ++i) c.genes[i] += g[i];
    for (double& v : c.genes) v = std::clamp(v / static_cast<double>(population.size()), 0.0, 1.0);
    out.push_back(std::move(c));
  }
  return out;
}

ValidationResult run_validation(const Experiment& e, int generation,
                                std::vector<ValidationCandidate> candidates,
                                const TaskRunner& run) {
  SWARM_ASSERT(e.validation, "run_validation needs evolution.validation");
  const ValidationSpec& spec = *e.validation;
  std::vector<BenchmarkSuite> suites = spec.suites;
  for (BenchmarkSuite& s : suites) s.seeds.resize(std::min<size_t>(s.seeds.size(), spec.seeds));
  for (ValidationCandidate& c : candidates) c.per_suite.assign(suites.size(), {});
  // (the genome as it was trained, its network and layer: run_benchmark's suite_experiment
  // drops the job's training floors, swarm sizes and randomisation for the suite's task)
  std::vector<std::function<void()>> tasks;
  for (ValidationCandidate& c : candidates)
    for (size_t k = 0; k < suites.size(); ++k)
      tasks.push_back([&e, &suite = suites[k], &out = c.per_suite[k], &c] {
        const BenchmarkResults r = run_benchmark(e, suite, {genome_contender(c.genes)});
        double score = 0.0, connected = 0.0;
        for (const TrialResult& t : r.runs[0]) {
          score += metric_of(t, BenchMetric::kCoverageWhileConnected);
          connected += t.connected_fraction;
        }
        const double n = std::max<size_t>(1, r.runs[0].size());
        out = {score / n, connected / n};
      });
  run_tasks(tasks, run);
  for (ValidationCandidate& c : candidates) {
    // (one suite: its figures as they are, bit for bit)
    double score = 0.0;
    c.connected = c.per_suite.empty() ? 0.0 : c.per_suite[0].connected;
    for (const SuiteScore& s : c.per_suite) {
      score += s.score;
      c.connected = std::min(c.connected, s.connected);
    }
    c.score = score / static_cast<double>(std::max<size_t>(1, c.per_suite.size()));
    c.eligible = c.connected >= spec.min_connected;
  }
  ValidationResult out;
  out.generation = generation;
  out.candidates = std::move(candidates);
  for (size_t k = 1; k < out.candidates.size(); ++k)
    if (beats(out.candidates[k], generation, out.candidates[out.best], generation))
      out.best = static_cast<int>(k);
  return out;
}

std::vector<std::vector<Elite>> validate_elites(const Experiment& e,
                                                const std::vector<BenchmarkSuite>& suites,
                                                const std::vector<Genome>& genomes,
                                                const TaskRunner& run) {
  SWARM_ASSERT(e.archive, "validate_elites needs the archive's job (evolution.archive)");
  std::vector<std::vector<Elite>> out(genomes.size(), std::vector<Elite>(suites.size()));
  std::vector<std::function<void()>> tasks;
  for (size_t g = 0; g < genomes.size(); ++g)
    for (size_t k = 0; k < suites.size(); ++k)
      tasks.push_back([&e, &suite = suites[k], &genes = genomes[g], &elite = out[g][k]] {
        const BenchmarkResults r = run_benchmark(e, suite, {genome_contender(genes)});
        GenomeResult runs;
        runs.trials = r.runs[0];
        for (const TrialResult& t : runs.trials) {
          runs.fitness += t.fitness;
          if (t.failure != TrialFailure::kNone) ++runs.failed_trials;
        }
        // (as in training: a run that broke the physics makes the genome the worst)
        runs.fitness =
            runs.failed_trials > 0
                ? 0.0
                : runs.fitness / static_cast<double>(std::max<size_t>(1, runs.trials.size()));
        elite = elite_of(*e.archive, genes, runs, 0, 0);
      });
  run_tasks(tasks, run);
  return out;
}

Elite mean_over_suites(const std::vector<Elite>& per_suite) {
  SWARM_ASSERT(!per_suite.empty(), "mean_over_suites of no suite");
  Elite m = per_suite[0];
  m.trials = 0;
  m.quality = 0.0;
  m.descriptors.assign(m.descriptors.size(), 0.0);
  for (const Elite& s : per_suite) {
    m.quality += s.quality;
    for (size_t k = 0; k < m.descriptors.size(); ++k) m.descriptors[k] += s.descriptors[k];
    m.trials += s.trials;
  }
  const double n = static_cast<double>(per_suite.size());
  m.quality /= n;
  for (double& d : m.descriptors) d /= n;
  return m;
}

}  // namespace swarm
