// Tests for server/jobs/benchmark_report.cc: the benchmark's text table and JSON.
#include "jobs/benchmark_report.h"

#include <gtest/gtest.h>

namespace swarm::jobs {
namespace {

// Two contenders on one arena and three seeds, with coverage that differs and, when asked, a
// pose error (runs mapped from beliefs).
BenchmarkResults results(bool with_pose_error) {
  BenchmarkResults r;
  r.contenders = {"genome", "braitenberg"};
  r.arenas = {"a", "b"};
  r.seeds = {1, 2, 3};
  r.runs.resize(2);
  for (int c = 0; c < 2; ++c)
    for (int k = 0; k < 6; ++k) {
      TrialResult t;
      t.mapped = true;
      t.map.coverage = 0.1 * (c + 1) + 0.01 * k;
      if (with_pose_error) t.pose_error = {0.05 * (k + 1), 0.1, 0.0};
      r.runs[c].push_back(t);
    }
  return r;
}

// Every run on the true poses: the pose-error metrics (rows of 0.000, p = 1) are left out and
// said to be; the heading says what each row is over (10 seeds sat above 70 runs' overall).
TEST(BenchmarkReport, PoseErrorIsShownOnlyWhenARunMappedFromBeliefs) {
  const BenchmarkResults truth = results(false);
  const std::string text = benchmark_text(truth, summarize(truth));
  EXPECT_EQ(text.find("pose_error"), std::string::npos) << text;
  EXPECT_NE(text.find("pose-error metrics, all 0, are left out"), std::string::npos);
  EXPECT_NE(text.find("coverage (mean +- std: per arena over 3 seeds, overall over 6 runs)"),
            std::string::npos)
      << text;
  EXPECT_EQ(benchmark_json(truth, summarize(truth))["localised"], false);
  const BenchmarkResults beliefs = results(true);
  const std::string with = benchmark_text(beliefs, summarize(beliefs));
  EXPECT_NE(with.find("pose_error_mean_m (mean"), std::string::npos) << with;
  EXPECT_EQ(with.find("are left out"), std::string::npos);
  EXPECT_EQ(benchmark_json(beliefs, summarize(beliefs))["localised"], true);
}

// A run's coverage curve is written with at most 200 points (long runs' curves are thinned to
// the sample at the end of each stride, and the interval says so): a replay's result stays small.
TEST(BenchmarkReport, CoverageCurvesAreThinnedToTwoHundredPoints) {
  BenchmarkResults r = results(false);
  r.curve_interval_s = 1.0;
  r.coverage_curves.assign(2, std::vector<std::vector<float>>(6));
  for (auto& runs : r.coverage_curves)
    for (auto& curve : runs)
      for (int k = 0; k < 1000; ++k) curve.push_back(static_cast<float>(k) / 1000.0f);
  const nlohmann::json doc = benchmark_json(r, summarize(r));
  EXPECT_EQ(doc["curve_interval_s"], 5.0);
  const auto& curve = doc["runs"][0]["coverage_curve"];
  ASSERT_EQ(curve.size(), 200u);
  EXPECT_NEAR(curve[0].get<double>(), 0.004, 1e-9);  // the 5th sample (t = 5 s)
  EXPECT_NEAR(curve[199].get<double>(), 0.999, 1e-9);
  // short curves are kept whole
  for (auto& runs : r.coverage_curves)
    for (auto& c : runs) c.resize(100);
  const nlohmann::json short_doc = benchmark_json(r, summarize(r));
  EXPECT_EQ(short_doc["curve_interval_s"], 1.0);
  EXPECT_EQ(short_doc["runs"][0]["coverage_curve"].size(), 100u);
}

}  // namespace
}  // namespace swarm::jobs
