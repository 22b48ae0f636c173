// A champion chosen on validation (evolution.validation). Every `every` generations (and at the
// last), the generation's `top` genomes by training fitness, and for CMA-ES and xNES also the
// centroid of the generation's samples (the distribution's mean as the samples estimate it:
// pagmo keeps the mean itself private), run on fixed validation suites with fixed seeds (each
// suite's first `seeds`), as the benchmark runs them. A candidate's score is its mean coverage
// while connected, averaged over the suites (each suite counts the same, whatever its runs: a
// 16-robot suite is not outvoted by a 4-robot one); its connected fraction is the lowest suite's
// mean, and below `min_connected` it is not eligible (the floor holds at every swarm size).
// The job's champion is the best validated candidate of all its generations: eligible first,
// then the higher score, then the earlier generation, then the candidate's order (the best by
// fitness first). Every run's seed comes from the suite, so a validation depends only on the
// genomes: the same whatever the threads, the ranks, or a resume.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "swarm/archive.h"
#include "swarm/benchmark.h"

namespace swarm {

struct ValidationSpec {
  std::vector<BenchmarkSuite> suites;  // arenas, seeds, robots, steps, range of each
  int every = 10;                      // generations between two validations
  int top = 3;                         // genomes by training fitness
  int seeds = 2;                       // each suite's first seeds
  double min_connected = 0.0;
  std::string name() const;  // the suites' names, joined by '+'
};

constexpr int kMaxValidationTop = 10;
constexpr int kMaxValidationSuites = 4;

Problems validate(const ValidationSpec& v);

// Whether generation `generation` (0-based) of `e` is validated.
bool validates_at(const Experiment& e, int generation);

constexpr int kCentroidCandidate = -1;

struct SuiteScore {
  double score = 0.0;      // mean coverage while connected over the suite's runs
  double connected = 0.0;  // mean connected fraction
};

struct ValidationCandidate {
  int index = 0;  // its genome index in the generation; kCentroidCandidate for the centroid
  double fitness = std::numeric_limits<double>::quiet_NaN();  // training (NaN: the centroid)
  Genome genes;
  double score = 0.0;                 // the suites' mean coverage while connected, averaged
  double connected = 0.0;             // the lowest suite's mean connected fraction
  bool eligible = true;               // connected >= min_connected
  std::vector<SuiteScore> per_suite;  // in the spec's order
};

struct ValidationResult {
  int generation = 0;
  std::vector<ValidationCandidate> candidates;  // scored
  int best = 0;                                 // the generation's best candidate
  const ValidationCandidate& champion() const { return candidates[best]; }
};

// Whether candidate a of generation ga beats b of generation gb (a listed before b in its
// generation when they share one).
bool beats(const ValidationCandidate& a, int ga, const ValidationCandidate& b, int gb);

// The candidates of a generation: its `top` genomes by training fitness (ties: lower index
// first), then the centroid for CMA-ES and xNES. Not yet scored.
std::vector<ValidationCandidate> validation_candidates(const Experiment& e,
                                                       const std::vector<Genome>& population,
                                                       const std::vector<double>& fitness);

// Scores the candidates on the suites (one task per candidate and suite, given to `run`; empty:
// in turn).
ValidationResult run_validation(const Experiment& e, int generation,
                                std::vector<ValidationCandidate> candidates,
                                const TaskRunner& run = {});

// MAP-Elites' elites measured again on validation suites (swarmmap archive --validate), so that
// a front or a pick is chosen on fixed re-evaluation, not on the training evaluations the archive
// selected for luck. Per genome, per suite: its figures as the archive takes them (quality = the
// mean fitness, descriptors = the means over the suite's runs, trials = its runs), on every seed
// of the suite, run as the validation of a champion runs them. One task per genome and suite.
// `e` is the archive's job (e.archive describes the descriptors).
std::vector<std::vector<Elite>> validate_elites(const Experiment& e,
                                                const std::vector<BenchmarkSuite>& suites,
                                                const std::vector<Genome>& genomes,
                                                const TaskRunner& run = {});

// The suites' figures of one genome as one: each the mean of the suites' means (every suite
// counts the same, as in a champion's validation score), trials summed.
Elite mean_over_suites(const std::vector<Elite>& per_suite);

}  // namespace swarm
