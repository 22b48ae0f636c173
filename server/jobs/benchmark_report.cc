#include "jobs/benchmark_report.h"

#include "jobs/results.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace swarm::jobs {

namespace {

nlohmann::json mean_std_json(const MeanStd& m) {
  return {{"mean", m.mean}, {"std", m.std}, {"n", m.n}};
}

nlohmann::json metrics_json(const std::vector<MeanStd>& v) {
  nlohmann::json j = nlohmann::json::object();
  for (size_t k = 0; k < v.size(); ++k) j[metric_name(kBenchMetrics[k])] = mean_std_json(v[k]);
  return j;
}

std::string cell(const MeanStd& m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f +- %.3f", m.mean, m.std);
  return buf;
}

std::string fmt(const char* f, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char* f, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, f);
  std::vsnprintf(buf, sizeof buf, f, ap);
  va_end(ap);
  return buf;
}

// Whether any run mapped from beliefs (its pose error is not 0): else the pose-error metrics are
// rows of 0.000 with p = 1, and are left out of the text (and marked for the dashboard).
bool localised(const BenchmarkResults& r) {
  for (const auto& runs : r.runs)
    for (const TrialResult& t : runs)
      if (t.pose_error.mean_m != 0.0 || t.pose_error.final_m != 0.0) return true;
  return false;
}

// Every how many samples a run's coverage curve is written: at most kCurvePoints a run (a suite
// of 1,000-step runs keeps all its 100; one of 100,000-step runs would have stored 10,000 a run,
// megabytes in a replay's result).
constexpr size_t kCurvePoints = 200;
size_t curve_stride(const BenchmarkResults& r) {
  size_t n = 0;
  for (const auto& runs : r.coverage_curves)
    for (const auto& curve : runs) n = std::max(n, curve.size());
  return std::max<size_t>(1, (n + kCurvePoints - 1) / kCurvePoints);
}

// Whether any run ran under a connectivity layer that changed a command (else its share is a row
// of 0.000, left out as the pose errors are).
bool layered(const BenchmarkResults& r) {
  for (const auto& runs : r.runs)
    for (const TrialResult& t : runs)
      if (t.layer_intervention != 0.0) return true;
  return false;
}

struct Shown {
  bool pose_error, layer;
  bool operator()(BenchMetric m) const {
    if (m == BenchMetric::kPoseErrorMean || m == BenchMetric::kPoseErrorFinal) return pose_error;
    if (m == BenchMetric::kLayerIntervention) return layer;
    return true;
  }
};

}  // namespace

nlohmann::json benchmark_json(const BenchmarkResults& r, const BenchmarkSummary& s) {
  nlohmann::json overall = nlohmann::json::object();
  for (size_t c = 0; c < r.contenders.size(); ++c)
    overall[r.contenders[c]] = metrics_json(s.overall[c]);
  nlohmann::json per_arena = nlohmann::json::array();
  for (size_t a = 0; a < r.arenas.size(); ++a) {
    nlohmann::json row = {{"arena", r.arenas[a]}};
    for (size_t c = 0; c < r.contenders.size(); ++c)
      row[r.contenders[c]] = metrics_json(s.per_arena[c][a]);
    per_arena.push_back(row);
  }
  nlohmann::json comparisons = nlohmann::json::array();
  for (const PairedComparison& p : s.comparisons)
    comparisons.push_back({{"contender", r.contenders.front()},
                           {"against", p.against},
                           {"metric", metric_name(p.metric)},
                           {"mean_difference", p.mean_difference},
                           {"wins", p.wins},
                           {"losses", p.losses},
                           {"ties", p.ties},
                           {"wilcoxon",
                            {{"n", p.wilcoxon.n},
                             {"w_plus", p.wilcoxon.w_plus},
                             {"w_minus", p.wilcoxon.w_minus},
                             {"p_two_sided", p.wilcoxon.p_two_sided}}},
                           {"sign_test_p", p.sign_p}});
  nlohmann::json runs = nlohmann::json::array();
  const size_t seeds = r.seeds.size();
  const size_t stride = curve_stride(r);
  for (size_t c = 0; c < r.contenders.size(); ++c)
    for (size_t k = 0; k < r.runs[c].size(); ++k) {
      const TrialResult& t = r.runs[c][k];
      nlohmann::json run = {{"contender", r.contenders[c]},
                            {"arena", r.arenas[k / seeds]},
                            {"seed", r.seeds[k % seeds]},
                            {"failure", failure_name(t.failure)}};
      for (BenchMetric m : kBenchMetrics) run[metric_name(m)] = metric_of(t, m);
      run["t50_s"] = time_or_null(t.field.t50_s);
      run["t90_s"] = time_or_null(t.field.t90_s);
      if (c < r.coverage_curves.size() && k < r.coverage_curves[c].size()) {
        // (4 decimals: the plot's resolution, and a suite's 350 runs stay a few hundred KB; the
        // sample at the end of each stride)
        const std::vector<float>& v = r.coverage_curves[c][k];
        nlohmann::json curve = nlohmann::json::array();
        for (size_t i = stride - 1; i < v.size(); i += stride)
          curve.push_back(std::round(v[i] * 1e4) / 1e4);
        run["coverage_curve"] = std::move(curve);
      }
      runs.push_back(run);
    }
  nlohmann::json failed = nlohmann::json::object();
  for (size_t c = 0; c < r.contenders.size(); ++c) failed[r.contenders[c]] = s.failed_runs[c];
  nlohmann::json times = nlohmann::json::object();
  for (size_t c = 0; c < r.contenders.size(); ++c)
    for (bool t90 : {false, true}) {
      const TimeToShare t = time_to_share(r.runs[c], t90);
      times[r.contenders[c]][t90 ? "t90_s" : "t50_s"] = {
          {"reached", t.reached}, {"runs", t.runs}, {"median_s", time_or_null(t.median_s)}};
    }
  return {{"contenders", r.contenders},
          {"localised", localised(r)},
          {"layered", layered(r)},
          {"curve_interval_s", r.curve_interval_s * static_cast<double>(stride)},
          {"failed_runs", failed},
          {"arenas", r.arenas},
          {"seeds", r.seeds},
          {"overall", overall},
          {"per_arena", per_arena},
          {"comparisons", comparisons},
          {"time_to_coverage", times},
          {"runs", runs}};
}

std::string benchmark_text(const BenchmarkResults& r, const BenchmarkSummary& s) {
  std::string out;
  const bool with_pose_error = localised(r);
  const Shown shown{with_pose_error, layered(r)};
  for (size_t k = 0; k < std::size(kBenchMetrics); ++k) {
    if (!shown(kBenchMetrics[k])) continue;
    out += fmt("\n%s (mean +- std: per arena over %zu seeds, overall over %zu runs)\n",
               metric_name(kBenchMetrics[k]), r.seeds.size(), r.seeds.size() * r.arenas.size());
    out += fmt("  %-18s", "arena");
    for (const auto& c : r.contenders) out += fmt(" %17s", c.c_str());
    out += "\n";
    for (size_t a = 0; a < r.arenas.size(); ++a) {
      out += fmt("  %-18s", r.arenas[a].c_str());
      for (size_t c = 0; c < r.contenders.size(); ++c)
        out += fmt(" %17s", cell(s.per_arena[c][a][k]).c_str());
      out += "\n";
    }
    out += fmt("  %-18s", "overall");
    for (size_t c = 0; c < r.contenders.size(); ++c)
      out += fmt(" %17s", cell(s.overall[c][k]).c_str());
    out += "\n";
  }
  out += "\ntime to 50% / 90% coverage (runs that reached it; median of those)\n";
  for (size_t c = 0; c < r.contenders.size(); ++c) {
    const TimeToShare a = time_to_share(r.runs[c], false), b = time_to_share(r.runs[c], true);
    auto one = [](const TimeToShare& t) {
      return t.reached ? fmt("%d/%d, %.0f s", t.reached, t.runs, t.median_s)
                       : fmt("%d/%d", t.reached, t.runs);
    };
    out +=
        fmt("  %-18s T50 %-16s T90 %s\n", r.contenders[c].c_str(), one(a).c_str(), one(b).c_str());
  }
  if (!s.comparisons.empty()) {
    out += fmt("\npaired: %s against each, over arenas x seeds (two-sided exact p)\n",
               r.contenders.front().c_str());
    out += fmt("  %-12s %-26s %10s %12s %12s %12s\n", "against", "metric", "mean diff",
               "wins/losses", "Wilcoxon p", "sign test p");
    for (const PairedComparison& p : s.comparisons)
      if (shown(p.metric))
        out += fmt("  %-12s %-26s %+10.4f %5d/%-6d %12.3g %12.3g\n", p.against.c_str(),
                   metric_name(p.metric), p.mean_difference, p.wins, p.losses,
                   p.wilcoxon.p_two_sided, p.sign_p);
  }
  if (!with_pose_error)
    out +=
        "\n(every run mapped from the true poses: the pose-error metrics, all 0, are left out)\n";
  for (size_t c = 0; c < r.contenders.size(); ++c)
    if (s.failed_runs[c] > 0)
      out +=
          fmt("\nFAILED: %d of %zu runs of %s failed (see the runs' \"failure\" in --json); "
              "their metrics are in the tables as they stood\n",
              s.failed_runs[c], r.runs[c].size(), r.contenders[c].c_str());
  return out;
}

}  // namespace swarm::jobs
