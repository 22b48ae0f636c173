// The held-out benchmark: a controller and the baselines on a fixed suite of arenas and seeds,
// paired by (arena, seed) (the same start poses for every controller), with per-arena and
// overall statistics and a paired test of the first controller against each of the others.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "swarm/evaluation.h"
#include "swarm/statistics.h"

namespace swarm {

// Ours, then the field's (field_metrics.h): LCN over the run and at its end, the overlap rate;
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

}  // namespace swarm
