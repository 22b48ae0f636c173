// Tests for server/config/robot_model_json.cc and `swarmmap calibrate` (server/cli/calibrate.cc):
// a model re-fitted from synthetic measurements of a known robot recovers it, jobs name it, and
// bad measurements are refused by line.
#include "config/robot_model_json.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>

#include "cli_helpers.h"
#include "config/arena_json.h"
#include "config/job_json.h"
#include "problems_matchers.h"

namespace swarm::config {
namespace {

using swarm::testing::all_problems;
using swarm::testing::has_problem;
using swarm::testing::cli::swarmmap;

std::string temp_dir(const std::string& name) {
  const std::string d = swarm::testing::cli::temp_dir(name);
  std::filesystem::create_directories(d);
  return d;
}

// A robot whose IR reads 20% below Webots' table (with 5% noise), and whose R&B board reports
// 0.02 m + 1.1 x the true range (sd 0.01 m), measured as a user would: 50 readings at each of
// the table's distances, 60 R&B pairs.
std::string write_measurements(const std::string& dir) {
  std::mt19937_64 gen(5);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> range(0.1, 0.8);
  const std::string path = dir + "/pairs.csv";
  std::ofstream f(path);
  f << "kind,distance_m,reading\n";
  for (const IrTableRow& r : webots_ir_table()) {
    if (r.distance_m == 0.0) continue;
    for (int k = 0; k < 50; ++k)
      f << "ir," << r.distance_m << ","
        << std::lround(0.8 * r.value * (1 + 0.05 * n01(gen)) - 67.19) << "\n";
  }
  for (int k = 0; k < 60; ++k) {
    const double d = range(gen);
    f << "rab," << d << "," << 0.02 + 1.1 * d + 0.01 * n01(gen) << "\n";
  }
  return path;
}

TEST(RobotModel, CalibrateRecoversAKnownRobot) {
  const std::string dir = temp_dir("calibrate");
  const auto run = swarmmap("calibrate " + write_measurements(dir) + " --out " + dir +
                            "/robot.json --name lab_robot_3");
  ASSERT_EQ(run.code, 0) << run.output;
  const auto m = load_robot_model(dir + "/robot.json");
  ASSERT_TRUE(m.ok()) << all_problems(m.problems);
  EXPECT_EQ(m.value.name, "lab_robot_3");
  ASSERT_TRUE(m.value.rab);
  EXPECT_NEAR(m.value.rab->range_scale, 1.1, 0.01);
  EXPECT_NEAR(m.value.rab->range_offset_m, 0.02, 0.006);
  EXPECT_NEAR(m.value.rab->range_noise_sd_m, 0.01, 0.003);
  ASSERT_TRUE(m.value.ir_table);
  const IrTable& t = *m.value.ir_table;
  ASSERT_EQ(t.size(), 10u);  // the saturated row at 0 m, then the 9 distances measured
  EXPECT_EQ(t[0].value, kIrMaxValue);
  for (size_t k = 1; k < t.size(); ++k) {
    const IrTableRow& truth = webots_ir_table()[k];
    EXPECT_EQ(t[k].distance_m, truth.distance_m);
    EXPECT_NEAR(t[k].value, 0.8 * truth.value, 0.03 * truth.value) << "row " << k;
    EXPECT_NEAR(t[k].relative_noise_sd, 0.05, 0.02) << "row " << k;
  }
}

TEST(RobotModel, CalibrateRefusesBadMeasurementsByLine) {
  const std::string dir = temp_dir("calibrate_bad");
  auto write = [&](const std::string& text) {
    std::ofstream(dir + "/m.csv") << text;
    return swarmmap("calibrate " + dir + "/m.csv --out " + dir + "/x.json");
  };
  auto r = write("kind,distance_m,reading\nir,0.01,1000\nir,0.02,abc\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("m.csv:3: reading"), std::string::npos) << r.output;
  r = write("kind,distance,reading\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(":1: the header"), std::string::npos) << r.output;
  r = write("kind,distance_m,reading\nsonar,0.1,3\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("kind: expected ir or rab"), std::string::npos) << r.output;
  r = write("kind,distance_m,reading\nir,0.01,1000\n");  // one distance: no table
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("two distances"), std::string::npos) << r.output;
}

TEST(RobotModel, AJobNamesItAndCarriesItResolved) {
  const std::string dir = temp_dir("robot_model_job");
  ASSERT_EQ(swarmmap("calibrate " + write_measurements(dir) + " --out " + dir + "/robot.json").code,
            0);
  const json job = {
      {"schema_version", 1}, {"arena", "env_c_central"}, {"robot_model", dir + "/robot.json"}};
  auto e = job_from_json(job, true);
  ASSERT_TRUE(e.ok()) << all_problems(e.problems);
  EXPECT_EQ(e.value.sim.ir.table.size(), 10u);
  EXPECT_NEAR(e.value.sim.rab.range_scale, 1.1, 0.01);
  // written back resolved into the sensors: the stored spec needs no file
  const json written = job_to_json(e.value);
  EXPECT_FALSE(written.contains("robot_model"));
  EXPECT_EQ(written["sensors"]["ir"]["table"].size(), 10u);
  auto again = job_from_json(written, false);
  ASSERT_TRUE(again.ok()) << all_problems(again.problems);
  EXPECT_EQ(job_to_json(again.value), written);
  // a request names no file, but may give the model inline
  auto from_request = job_from_json(job, false);
  EXPECT_TRUE(has_problem(from_request.problems, "robot_model", "inline"));
  json inline_job = job;
  inline_job["robot_model"] = robot_model_to_json(load_robot_model(dir + "/robot.json").value);
  EXPECT_TRUE(job_from_json(inline_job, false).ok());
  // a broken table is named row by row
  inline_job["robot_model"]["ir"]["table"][3]["value"] = 5000;
  EXPECT_TRUE(
      has_problem(job_from_json(inline_job, false).problems, "robot_model.ir.table[3].value"));
}

// A job file's robot_model and arena files are read beside the job file, whatever the working
// directory (they were read from the working directory); a file that is not there is named with
// the place looked at. validate --as robot-model checks a model file alone.
TEST(RobotModel, AJobFilesFilesAreReadBesideIt) {
  const std::string dir = temp_dir("robot_model_beside");
  std::filesystem::create_directories(dir + "/jobs/arenas");
  ASSERT_EQ(
      swarmmap("calibrate " + write_measurements(dir) + " --out " + dir + "/jobs/robot.json").code,
      0);
  std::filesystem::copy_file(std::string(SWARM_SOURCE_DIR) + "/configs/arenas/env_c_central.json",
                             dir + "/jobs/arenas/room.json",
                             std::filesystem::copy_options::overwrite_existing);
  std::ofstream(dir + "/jobs/job.json")
      << R"({"schema_version": 1, "arena": "arenas/room.json", "robot_model": "robot.json"})";
  auto e = load_job(dir + "/jobs/job.json");  // (the tests run in the build directory)
  ASSERT_TRUE(e.ok()) << all_problems(e.problems);
  EXPECT_EQ(e.value.sim.ir.table.size(), 10u);
  EXPECT_EQ(e.value.sim.arena.obstacles.size(), load_arena("env_c_central").value.obstacles.size());
  // the same through the CLI, from another directory
  const auto v = swarmmap("validate " + dir + "/jobs/job.json");
  EXPECT_EQ(v.code, 0) << v.output;
  std::ofstream(dir + "/jobs/missing.json")
      << R"({"schema_version": 1, "arena": "empty", "robot_model": "nowhere.json"})";
  auto missing = load_job(dir + "/jobs/missing.json");
  // (named where it was looked for: beside the job file)
  EXPECT_TRUE(
      has_problem(missing.problems, "robot_model",
                  std::filesystem::path(dir).lexically_normal().string() + "/jobs/nowhere.json"))
      << all_problems(missing.problems);
  auto m = swarmmap("validate " + dir + "/jobs/robot.json --as robot-model");
  EXPECT_EQ(m.code, 0) << m.output;
  EXPECT_NE(m.output.find("IR table of 10 rows, R&B range line"), std::string::npos) << m.output;
  m = swarmmap("validate " + dir + "/jobs/job.json --as robot-model");
  EXPECT_EQ(m.code, 2) << m.output;
}

// calibrate writes what was measured, not the arithmetic's last bits (3068.790000000001): every
// number in the file has at most 10 significant digits.
TEST(RobotModel, CalibrateWritesShortNumbers) {
  const std::string dir = temp_dir("calibrate_short");
  ASSERT_EQ(swarmmap("calibrate " + write_measurements(dir) + " --out " + dir + "/robot.json").code,
            0);
  std::ifstream f(dir + "/robot.json");
  const json doc = json::parse(f);
  int numbers = 0;
  std::function<void(const json&)> walk = [&](const json& v) {
    if (v.is_number_float()) {
      ++numbers;
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.10g", v.get<double>());
      EXPECT_EQ(std::strtod(buf, nullptr), v.get<double>()) << v.dump();
    }
    if (v.is_structured())
      for (const json& c : v) walk(c);
  };
  for (const json& c : doc) walk(c);
  EXPECT_GT(numbers, 20);
}

}  // namespace
}  // namespace swarm::config
