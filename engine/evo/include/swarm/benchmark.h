// Measuring genomes: statistics, the held-out benchmark and validation.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "swarm/archive.h"
#include "swarm/evaluation.h"

namespace swarm {

// ---------------------------------------------------------------------------------------------
// Paired statistics for benchmarks: mean and standard deviation, the Wilcoxon signed-rank test
// and the sign test, both exact and two-sided.

struct MeanStd {
  double mean = 0.0;
  double std = 0.0;  // sample standard deviation (n - 1); 0 for n < 2
  int n = 0;
};

MeanStd mean_std(const std::vector<double>& values);

struct SignedRankResult {
  int n = 0;             // non-zero differences (zeros are dropped, Wilcoxon's convention)
  int positive = 0;      // of them, > 0
  double w_plus = 0.0;   // sum of the ranks of the positive differences (ties: mean ranks)
  double w_minus = 0.0;  // the same for the negative ones
  double p_two_sided = 1.0;
};

// The Wilcoxon signed-rank test of differences d (H0: symmetric about 0). The p-value is exact,
// from the permutation distribution of W+ given the ranks (ties and all, by dynamic programming
// over doubled ranks), for any n: 2 x the smaller tail, at most 1. Differences within 1e-12 of
// 0 count as zero.
SignedRankResult wilcoxon_signed_rank(const std::vector<double>& d);

// The exact two-sided sign test: p of at most min(positive, negative) successes of
// positive + negative fair coin flips, doubled, at most 1.
double sign_test_p(int positive, int negative);

// ---------------------------------------------------------------------------------------------
// The held-out benchmark: a controller and the baselines on a fixed suite of arenas and seeds,
// paired by (arena, seed) (the same start poses for every controller), with per-arena and
// overall statistics and a paired test of the first controller against each of the others.

// Ours, then the field's (mapping.h): LCN over the run and at its end, the overlap rate;
// then the map's precision and the localisation's error (both meaningful once the robots map
// from odometry: under ground truth the error is 0), then the connectivity layer's share. T50 and
// T90 are per run (not reached in many runs, so no mean): see time_to_share().
enum class BenchMetric {
  kCoverage,
  kOccupiedRecall,
  kConnected,
  kCoverageWhileConnected,
  kLcnMean,
  kLcnFinal,
  kOverlap,
  kOccupiedPrecision,
  kPoseErrorMean,
  kPoseErrorFinal,
  kLayerIntervention  // the share of robot-steps a connectivity layer changed the command
};
constexpr BenchMetric kBenchMetrics[] = {
    BenchMetric::kCoverage,         BenchMetric::kOccupiedRecall,
    BenchMetric::kConnected,        BenchMetric::kCoverageWhileConnected,
    BenchMetric::kLcnMean,          BenchMetric::kLcnFinal,
    BenchMetric::kOverlap,          BenchMetric::kOccupiedPrecision,
    BenchMetric::kPoseErrorMean,    BenchMetric::kPoseErrorFinal,
    BenchMetric::kLayerIntervention};
const char* metric_name(BenchMetric m);
double metric_of(const TrialResult& r, BenchMetric m);

// What a suite fixes: the arenas, the seeds, and the task (swarm size, length, comm range).
struct BenchmarkSuite {
  std::string name;
  std::string description;
  ArenaSet arenas;
  std::vector<uint64_t> seeds;
  int robots = 4;
  int steps = 1000;
  double rab_range_m = 0.0;  // 0: the controller's job's own

  static constexpr Range kRabRangeRange = closed(0, 10);
};

constexpr int kMaxSuiteSeeds = 100;

Problems validate(const BenchmarkSuite& s);

// The experiment a suite run uses: `base` (the genome's job: sensors, physics, mapping) in arena
// `arena` with the suite's swarm size, steps and range.
Experiment suite_experiment(const Experiment& base, const BenchmarkSuite& suite,
                            const ArenaSpec& arena);

struct Contender {
  std::string name;  // "genome", "braitenberg", ...
  // its controllers in a given experiment (a genome's network needs the swarm size and range)
  std::function<ControllerFactory(const Experiment&)> controllers;
  PhysicsFactory physics;  // empty: ours (another engine's for the gap between engines)
};

// A baseline's controllers in experiment `e` under `layer` (frontier_tethered keeps its own
// tether; null for an unknown name).
ControllerFactory baseline_controllers(const std::string& name, const Experiment& e,
                                       const ConnectivityParams& layer);

// The usual contenders: a baseline by name (braitenberg, random, cohesive, ...), under `layer`
// (frontier_tethered keeps its own tether), or a genome (under its experiment's connectivity).
Contender baseline_contender(const std::string& name, const ConnectivityParams& layer = {});
Contender genome_contender(const Genome& genes, const std::string& name = "genome");

struct BenchmarkResults {
  std::vector<std::string> contenders;
  std::vector<std::string> arenas;  // names, in suite order
  std::vector<uint64_t> seeds;
  // runs[c][a * seeds.size() + s]
  std::vector<std::vector<TrialResult>> runs;
  // coverage_curves[c][a * seeds.size() + s]: the run's coverage every curve_interval_s
  // (TrialOutputs::coverage_curve), for coverage-over-time plots
  std::vector<std::vector<std::vector<float>>> coverage_curves;
  double curve_interval_s = 0.0;
};

// Runs every contender on every (arena, seed); `keep_going` (optional) is asked before each run
// and stops the benchmark early (the results are then partial: check runs' sizes).
BenchmarkResults run_benchmark(const Experiment& base, const BenchmarkSuite& suite,
                               const std::vector<Contender>& contenders,
                               const std::function<bool()>& keep_going = {});

struct PairedComparison {
  std::string against;  // the other contender
  BenchMetric metric;
  double mean_difference = 0.0;  // first - other, over all pairs
  int wins = 0, losses = 0, ties = 0;
  SignedRankResult wilcoxon;
  double sign_p = 1.0;
};

struct BenchmarkSummary {
  // [c][metric index]: over all runs; [c][a][metric index]: per arena
  std::vector<std::vector<MeanStd>> overall;
  std::vector<std::vector<std::vector<MeanStd>>> per_arena;
  // the first contender against each other one, for every metric
  std::vector<PairedComparison> comparisons;
  // [c]: runs that failed (a non-finite command, a robot out of the arena, ...): their metrics
  // enter the tables as they stood, so a benchmark with any is not a result
  std::vector<int> failed_runs;
  int total_failed_runs() const;
};

BenchmarkSummary summarize(const BenchmarkResults& r);

// T50 or T90 of a contender's runs: how many reached the share, and the median time of those.
struct TimeToShare {
  int reached = 0, runs = 0;
  double median_s = -1.0;  // -1 when none reached
};
TimeToShare time_to_share(const std::vector<TrialResult>& runs, bool t90);

// ---------------------------------------------------------------------------------------------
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
// what validate() accepts (the job file's schema and docs state the same ranges; the seeds'
// upper end is the suites' fewest, a rule between fields)
constexpr Range kValidationEveryRange = closed(1, kMaxGenerations);
constexpr Range kValidationTopRange = closed(1, kMaxValidationTop);
constexpr Range kValidationSeedsRange = closed(1, kMaxSuiteSeeds);
constexpr Range kMinConnectedRange = closed(0, 1);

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
