#include "swarm/benchmark.h"

#include <algorithm>
#include <string>

#include "swarm/arena.h"
#include "swarm/base.h"

namespace swarm {

namespace {
constexpr EnumName<BenchMetric> kMetricNames[] = {
    {BenchMetric::kCoverage, "coverage"},
    {BenchMetric::kOccupiedRecall, "occupied_recall"},
    {BenchMetric::kConnected, "connected_fraction"},
    {BenchMetric::kCoverageWhileConnected, "coverage_while_connected"},
    {BenchMetric::kLcnMean, "lcn_mean_m2"},
    {BenchMetric::kLcnFinal, "lcn_final_m2"},
    {BenchMetric::kOverlap, "overlap_rate"},
    {BenchMetric::kOccupiedPrecision, "occupied_precision"},
    {BenchMetric::kPoseErrorMean, "pose_error_mean_m"},
    {BenchMetric::kPoseErrorFinal, "pose_error_final_m"},
    {BenchMetric::kLayerIntervention, "layer_intervention"}};
}  // namespace

const char* metric_name(BenchMetric m) {
  return name_of(kMetricNames, m);
}

double metric_of(const TrialResult& r, BenchMetric m) {
  switch (m) {
    case BenchMetric::kCoverage:
      return r.map.coverage;
    case BenchMetric::kOccupiedRecall:
      return r.map.occupied_recall;
    case BenchMetric::kConnected:
      return r.connected_fraction;
    case BenchMetric::kCoverageWhileConnected:
      return r.coverage_while_connected;
    case BenchMetric::kLcnMean:
      return r.field.lcn_mean_m2;
    case BenchMetric::kLcnFinal:
      return r.field.lcn_final_m2;
    case BenchMetric::kOverlap:
      return r.field.overlap_rate;
    case BenchMetric::kOccupiedPrecision:
      return r.map.occupied_precision;
    case BenchMetric::kPoseErrorMean:
      return r.pose_error.mean_m;
    case BenchMetric::kPoseErrorFinal:
      return r.pose_error.final_m;
    case BenchMetric::kLayerIntervention:
      return r.layer_intervention;
  }
  return 0.0;
}

ControllerFactory baseline_controllers(const std::string& name, const Experiment& e,
                                       const ConnectivityParams& layer) {
  ControllerFactory bare = baseline_controllers(name, e.sim.epuck, e.sim.rab.range_m, e.sim.robots,
                                                e.sim.physics.control_period_s);
  if (name == "frontier_tethered") return bare;
  return with_connectivity(std::move(bare), layer, e.sim.epuck, e.sim.rab.range_m,
                           e.sim.physics.control_period_s);
}

Contender baseline_contender(const std::string& name, const ConnectivityParams& layer) {
  Contender c;
  c.name = name;
  c.controllers = [name, layer](const Experiment& e) {
    return baseline_controllers(name, e, layer);
  };
  return c;
}

Contender genome_contender(const Genome& genes, const std::string& name) {
  Contender c;
  c.name = name;
  c.controllers = [genes](const Experiment& e) { return genome_controllers(e, genes); };
  return c;
}

Problems validate(const BenchmarkSuite& s) {
  Problems out;
  if (s.arenas.empty()) out.push_back({"arenas", "must list at least one arena"});
  Problems arenas = validate(s.arenas);
  out.insert(out.end(), arenas.begin(), arenas.end());
  if (s.seeds.empty() || s.seeds.size() > static_cast<size_t>(kMaxSuiteSeeds))
    out.push_back({"seeds", "must list 1 to " + std::to_string(kMaxSuiteSeeds) + " seeds"});
  check_in(out, "robots", s.robots, kRobotsRange);
  check_in(out, "steps", s.steps, kStepsRange);
  check_in(out, "rab_range_m", s.rab_range_m, BenchmarkSuite::kRabRangeRange,
           "(0: the controller's own)");
  // the swarm must fit every arena (with the e-puck's body; a job's own is checked with it)
  if (out.empty())
    for (int a = 0; a < s.arenas.size(); ++a)
      for (Problem& p : validate_placement(s.arenas.at(a), s.robots, EpuckParams{}.body_radius_m))
        out.push_back(p);
  return out;
}

Experiment suite_experiment(const Experiment& base, const BenchmarkSuite& suite,
                            const ArenaSpec& arena) {
  Experiment e = base;
  e.sim.arena = arena;
  // the suite fixes the task: one swarm size, nominal sensors and motors (a job's training-time
  // randomisation and its list of sizes do not apply)
  e.robot_counts.clear();
  e.randomisation.enabled = false;
  e.training = {};
  e.sim.start_poses.clear();
  e.sim.robots = suite.robots;
  e.steps = suite.steps;
  e.sim.rab.enabled = true;
  if (suite.rab_range_m > 0.0) e.sim.rab.range_m = suite.rab_range_m;
  return e;
}

BenchmarkResults run_benchmark(const Experiment& base, const BenchmarkSuite& suite,
                               const std::vector<Contender>& contenders,
                               const std::function<bool()>& keep_going) {
  SWARM_ASSERT(!contenders.empty(), "a benchmark needs a contender");
  BenchmarkResults out;
  out.seeds = suite.seeds;
  for (const Contender& c : contenders) out.contenders.push_back(c.name);
  out.runs.resize(contenders.size());
  out.coverage_curves.resize(contenders.size());
  for (int a = 0; a < suite.arenas.size(); ++a) {
    const ArenaSpec arena = suite.arenas.at(a);
    out.arenas.push_back(arena.name);
    // one model per arena (its ground truth), shared by every contender and seed
    const ExperimentModel model(suite_experiment(base, suite, arena));
    out.curve_interval_s = kCoverageCurveSteps * model.experiment().sim.physics.control_period_s;
    for (size_t c = 0; c < contenders.size(); ++c) {
      const ControllerFactory factory = contenders[c].controllers(model.experiment());
      for (uint64_t seed : suite.seeds) {
        if (keep_going && !keep_going()) return out;
        TrialOutputs outputs;
        outputs.map_metrics = true;
        outputs.physics = contenders[c].physics;
        std::vector<float> curve;
        outputs.coverage_curve = &curve;
        out.runs[c].push_back(run_trial(model, factory, seed, outputs));
        out.coverage_curves[c].push_back(std::move(curve));
      }
    }
  }
  return out;
}

int BenchmarkSummary::total_failed_runs() const {
  int n = 0;
  for (int f : failed_runs) n += f;
  return n;
}

BenchmarkSummary summarize(const BenchmarkResults& r) {
  SWARM_ASSERT(r.runs.size() == r.contenders.size(), "one list of runs per contender");
  BenchmarkSummary s;
  const size_t seeds = r.seeds.size();
  for (size_t c = 0; c < r.runs.size(); ++c) {
    std::vector<MeanStd> overall;
    std::vector<std::vector<MeanStd>> arenas(r.arenas.size());
    for (BenchMetric m : kBenchMetrics) {
      std::vector<double> all;
      for (size_t a = 0; a < r.arenas.size(); ++a) {
        std::vector<double> v;
        for (size_t k = a * seeds; k < (a + 1) * seeds && k < r.runs[c].size(); ++k)
          v.push_back(metric_of(r.runs[c][k], m));
        all.insert(all.end(), v.begin(), v.end());
        arenas[a].push_back(mean_std(v));
      }
      overall.push_back(mean_std(all));
    }
    s.overall.push_back(overall);
    s.per_arena.push_back(arenas);
    s.failed_runs.push_back(static_cast<int>(
        std::count_if(r.runs[c].begin(), r.runs[c].end(),
                      [](const TrialResult& t) { return t.failure != TrialFailure::kNone; })));
  }
  for (size_t c = 1; c < r.runs.size(); ++c)
    for (BenchMetric m : kBenchMetrics) {
      PairedComparison p;
      p.against = r.contenders[c];
      p.metric = m;
      std::vector<double> d;
      const size_t n = std::min(r.runs[0].size(), r.runs[c].size());
      for (size_t k = 0; k < n; ++k)
        d.push_back(metric_of(r.runs[0][k], m) - metric_of(r.runs[c][k], m));
      p.mean_difference = mean_std(d).mean;
      for (double x : d) {
        if (x > 1e-12)
          ++p.wins;
        else if (x < -1e-12)
          ++p.losses;
        else
          ++p.ties;
      }
      p.wilcoxon = wilcoxon_signed_rank(d);
      p.sign_p = sign_test_p(p.wins, p.losses);
      s.comparisons.push_back(p);
    }
  return s;
}

TimeToShare time_to_share(const std::vector<TrialResult>& runs, bool t90) {
  TimeToShare out;
  std::vector<double> times;
  for (const TrialResult& r : runs) {
    ++out.runs;
    const double t = t90 ? r.field.t90_s : r.field.t50_s;
    if (t >= 0.0) times.push_back(t);
  }
  out.reached = static_cast<int>(times.size());
  if (!times.empty()) {
    std::sort(times.begin(), times.end());
    const size_t m = times.size() / 2;
    out.median_s = times.size() % 2 ? times[m] : 0.5 * (times[m - 1] + times[m]);
  }
  return out;
}

}  // namespace swarm
