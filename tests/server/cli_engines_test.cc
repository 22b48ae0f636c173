// Tests for server/cli: `swarmmap bench` and the runs in Enki beside ours (the ratio, the
// paired gap).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_helpers.h"
#include "swarm/benchmark.h"
#include "swarm/trajectory.h"

namespace swarm::testing::cli {
namespace {

TEST(Cli, BenchPrintsJsonLines) {
  const CliRun r = swarmmap("bench --robots 4,8 --seconds 0.05 --runs 1 --json");
  ASSERT_EQ(r.code, 0) << r.output;
  int n = 0;
  for (const nlohmann::json& j : json_lines(r.output)) {
    EXPECT_EQ(j["robots"].get<int>(), n == 0 ? 4 : 8);
    EXPECT_FALSE(j["rab"].get<bool>());
    EXPECT_GT(j["robot_steps_per_s"].get<double>(), 0.0);
    EXPECT_LE(j["max_overlap_m"].get<double>(), 2e-4);
    ++n;
  }
  EXPECT_EQ(n, 2);
}

TEST(Cli, BenchTimesMappingAndWholeGenerations) {
  const CliRun m = swarmmap("bench --robots 4 --seconds 0.05 --runs 1 --mapping on --json");
  ASSERT_EQ(m.code, 0) << m.output;
  const auto jm = nlohmann::json::parse(m.output.substr(m.output.find('{')));
  EXPECT_TRUE(jm["mapping"].get<bool>());
  EXPECT_GT(jm["robot_steps_per_s"].get<double>(), 0.0);
  const CliRun g = swarmmap("bench --generation quick --runs 1 --threads 2 --json");
  ASSERT_EQ(g.code, 0) << g.output;
  const auto jg = nlohmann::json::parse(g.output.substr(g.output.find('{')));
  EXPECT_EQ(jg["job"], "quick");
  EXPECT_EQ(jg["threads"], 2);
  EXPECT_DOUBLE_EQ(jg["robot_steps"].get<double>(), 24.0 * 2 * 300 * 3);
  EXPECT_GT(jg["generation_s"].get<double>(), 0.0);
  EXPECT_EQ(swarmmap("bench --generation nosuchjob").code, 2);
}

TEST(Cli, BenchComparesWithEnkiOnTheSameWorkload) {
#ifndef SWARM_HAVE_ENKI
  GTEST_SKIP() << "built without Enki (libenki-dev; scripts/setup-deps installs it)";
#endif
  // a few hundred steps of both engines: both really drive the robots, at about the e-puck's
  // Braitenberg speed (0.8 x 0.129 m/s, less the turns); no timing is asserted
  const CliRun r = swarmmap("bench --compare enki --robots 4,20 --steps 300 --runs 1 --json");
  ASSERT_EQ(r.code, 0) << r.output;
  int n = 0;
  for (const nlohmann::json& j : json_lines(r.output)) {
    EXPECT_EQ(j["robots"].get<int>(), n == 0 ? 4 : 20);
    for (const char* engine : {"swarmmap", "enki"}) {
      EXPECT_EQ(j[engine]["steps"].get<int>(), 300) << engine;
      EXPECT_GT(j[engine]["mean_speed_m_s"].get<double>(), 0.06) << engine << ": " << j.dump();
      EXPECT_LT(j[engine]["mean_speed_m_s"].get<double>(), 0.13) << engine << ": " << j.dump();
      EXPECT_GT(j[engine]["robot_steps_per_s"].get<double>(), 0.0) << engine;
    }
    EXPECT_LE(j["swarmmap"]["max_overlap_m"].get<double>(), 2e-4);
    ++n;
  }
  EXPECT_EQ(n, 2);
  EXPECT_EQ(swarmmap("bench --compare argos").code, 2);
}

// bench --generation --compare enki: Enki's N = 4 bench run after each generation and each
// generation's ratio to it; a generation's robot-steps count each trial at its own swarm size.
TEST(Cli, BenchGenerationComparesWithEnkiAndCountsEachTrialsSwarmSize) {
#ifndef SWARM_HAVE_ENKI
  GTEST_SKIP() << "built without Enki (libenki-dev; scripts/setup-deps installs it)";
#endif
  const std::string dir = temp_dir("bench_sizes");
  std::filesystem::create_directories(dir);
  nlohmann::json job =
      nlohmann::json::parse(std::ifstream(SWARM_SOURCE_DIR "/configs/jobs/quick.json"));
  job["swarm"]["robots"] = {1, 3};
  job["evaluation"]["trials"] = 6;
  std::ofstream(dir + "/sizes.json") << job.dump();
  const CliRun r = swarmmap("bench --generation " + dir +
                            "/sizes.json --generations 2 --runs 1 --compare enki --seconds 0.05 "
                            "--json");
  ASSERT_EQ(r.code, 0) << r.output;
  std::vector<double> robot_steps;
  for (const nlohmann::json& j : json_lines(r.output)) {
    EXPECT_GT(j["enki_n4_robot_steps_per_s"].get<double>(), 0.0);
    EXPECT_DOUBLE_EQ(
        j["ratio_to_enki_n4"].get<double>(),
        j["robot_steps_per_s"].get<double>() / j["enki_n4_robot_steps_per_s"].get<double>());
    robot_steps.push_back(j["robot_steps"].get<double>());
  }
  ASSERT_EQ(robot_steps.size(), 2u);
  for (double steps : robot_steps) {
    // 24 genomes x 300 steps x six trials of 1 or 3 robots each, not all of 3
    const double robots = steps / (24.0 * 300);
    EXPECT_EQ(robots, std::round(robots));
    EXPECT_GE(robots, 6.0);
    EXPECT_LT(robots, 18.0);
  }
}

// The first data row of each robot in a trajectories.csv: x, y.
std::vector<std::array<double, 2>> first_positions(const std::string& csv_path) {
  std::ifstream in(csv_path);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::array<double, 2>> out;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string step, robot, x, y;
    std::getline(row, step, ',');
    std::getline(row, robot, ',');
    std::getline(row, x, ',');
    std::getline(row, y, ',');
    if (step != "1") break;
    out.push_back({std::stod(x), std::stod(y)});
  }
  return out;
}

TEST(Cli, ReplayInEnkiMovesTheRobotsAndMaps) {
#ifndef SWARM_HAVE_ENKI
  GTEST_SKIP() << "built without Enki (libenki-dev; scripts/setup-deps installs it)";
#endif
  const std::string ours = temp_dir("enki_ours"), enki = temp_dir("enki_enki"),
                    value = temp_dir("enki_value");
  const std::string common = "replay explore --arena heldout_office --steps 300 --seeds 1,2 ";
  ASSERT_EQ(swarmmap(common + "--out " + ours).code, 0);
  const CliRun r = swarmmap(common + "--engine enki --out " + enki);
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream s(enki + "/summary.json");
  const auto summary = nlohmann::json::parse(s);
  EXPECT_EQ(summary["engine"], "enki");
  EXPECT_EQ(summary["enki_ir"], "distance");
  for (const auto& run : summary["seeds"]) {
    EXPECT_EQ(run["failure"], "none");
    // 30 s at up to 0.129 m/s: the robots really drive in Enki...
    EXPECT_GT(run["mean_path_length_m"].get<double>(), 1.0) << run.dump();
    EXPECT_LT(run["mean_path_length_m"].get<double>(), 3.9) << run.dump();
    // ...and our mapper maps from what Enki's robots sensed where Enki moved them
    EXPECT_GT(run["coverage"].get<double>(), 0.05) << run.dump();
    EXPECT_GT(run["occupied_recall"].get<double>(), 0.0) << run.dump();
  }
  // the same start poses as ours: after one step (at most 1.3 cm each) both are near them
  const auto a = first_positions(ours + "/seed_1/trajectories.csv");
  const auto b = first_positions(enki + "/seed_1/trajectories.csv");
  ASSERT_EQ(a.size(), 4u);
  ASSERT_EQ(b.size(), a.size());
  for (size_t i = 0; i < a.size(); ++i)
    EXPECT_LT(std::hypot(a[i][0] - b[i][0], a[i][1] - b[i][1]), 0.027) << "robot " << i;
  // another physics: not our trajectory
  std::ifstream ta(ours + "/seed_1/trajectories.csv"), tb(enki + "/seed_1/trajectories.csv");
  std::stringstream sa, sb;
  sa << ta.rdbuf();
  sb << tb.rdbuf();
  EXPECT_NE(sa.str(), sb.str());
  EXPECT_EQ(swarmmap(common + "--engine enki --enki-ir value --out " + value).code, 0);
  EXPECT_EQ(swarmmap(common + "--engine bullet --out " + value).code, 2);
  EXPECT_EQ(swarmmap(common + "--enki-ir value --out " + value).code, 2);  // needs --engine enki
  EXPECT_EQ(swarmmap(common + "--engine enki --enki-ir raw --out " + value).code, 2);
}

TEST(Cli, BenchmarkComparesTheEnginesPairedBySeed) {
#ifndef SWARM_HAVE_ENKI
  GTEST_SKIP() << "built without Enki (libenki-dev; scripts/setup-deps installs it)";
#endif
  const std::string dir = temp_dir("enki_gap");
  std::filesystem::create_directories(dir);
  const CliRun r = swarmmap(
      "benchmark explore --compare enki --baselines cohesive --quiet --json " + dir + "/gap.json");
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(dir + "/gap.json");
  const auto doc = nlohmann::json::parse(in);
  EXPECT_EQ(doc["contenders"], nlohmann::json({"genome", "genome@enki", "cohesive"}));
  EXPECT_EQ(doc["enki_ir"], "distance");
  int gaps = 0;
  for (const auto& c : doc["comparisons"])
    if (c["against"] == "genome@enki") {
      ++gaps;
      EXPECT_GT(c["wilcoxon"]["p_two_sided"].get<double>(), 0.0);
      EXPECT_LE(c["wilcoxon"]["p_two_sided"].get<double>(), 1.0);
      EXPECT_EQ(c["wins"].get<int>() + c["losses"].get<int>() + c["ties"].get<int>(), 70);
    }
  EXPECT_EQ(gaps, static_cast<int>(std::size(swarm::kBenchMetrics)));  // one per metric
  EXPECT_EQ(doc["failed_runs"],
            nlohmann::json({{"genome", 0}, {"genome@enki", 0}, {"cohesive", 0}}));
  EXPECT_EQ(swarmmap("benchmark explore --compare argos").code, 2);
  EXPECT_EQ(swarmmap("benchmark explore --enki-ir value").code, 2);
}

}  // namespace
}  // namespace swarm::testing::cli
