// Tests for server/cli/archive.cc and server/config/archive_json.cc: `swarmmap archive` on a
// small archive.json written by hand (its front and its pick known), and archive.json itself.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_helpers.h"
#include "config/archive_json.h"
#include "config/genome_json.h"
#include "config/job_json.h"

namespace swarm {
namespace {

using swarm::testing::cli::swarmmap;
using swarm::testing::cli::temp_dir;

// A map_elites job of the quick preset's network (43 genes), 5 x 5 over coverage and
// connected fraction.
Experiment qd_job() {
  Experiment e = config::load_job("quick").value;
  e.optimizer.algorithm = Algorithm::kMapElites;
  auto spec = std::make_shared<ArchiveSpec>();
  spec->descriptors = {Descriptor::kCoverage, Descriptor::kConnectedFraction};
  spec->bins = {5, 5};
  e.archive = spec;
  return e;
}

// Cells (coverage, connected, quality): the front of (coverage, connected) is a, b and d;
// c is beaten by b in both.
std::string write_archive(const std::string& dir) {
  const Experiment e = qd_job();
  Archive a(*e.archive);
  const double cells[][3] = {{0.1, 0.95, 0.2}, {0.5, 0.7, 0.4}, {0.3, 0.5, 0.3}, {0.9, 0.1, 0.5}};
  for (int k = 0; k < 4; ++k) {
    Elite el;
    el.descriptors = {cells[k][0], cells[k][1]};
    el.quality = cells[k][2];
    el.genes.assign(weight_count(e.network), 0.1 * (k + 1));
    el.generation = k;
    el.trials = 2;
    EXPECT_TRUE(a.offer(el));
  }
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/archive.json";
  std::ofstream(file) << config::archive_file_json(e, a, 7).dump();
  return file;
}

TEST(ArchiveCli, TheFrontIsTheCellsNoOtherBeatsInBothDescriptors) {
  const std::string dir = temp_dir("archive_front");
  const std::string file = write_archive(dir);
  const auto run = swarmmap("archive " + file + " --front --out " + dir + "/front");
  ASSERT_EQ(run.code, 0) << run.output;
  std::vector<double> genes;
  for (int k = 0; k < 3; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "/front/front_%02d.json", k);
    const auto g = config::load_genome(dir + name);
    ASSERT_TRUE(g.ok()) << name;
    genes.push_back(g.value.genes[0]);
    EXPECT_EQ(g.value.job.archive->bins[0], 5);  // (the job it came from, to replay it)
    EXPECT_TRUE(g.value.provenance["cell"].contains("descriptors"));
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/front/front_03.json"));
  // in order of coverage: a (0.1), b (0.5), d (0.9)
  EXPECT_DOUBLE_EQ(genes[0], 0.1);
  EXPECT_DOUBLE_EQ(genes[1], 0.2);
  EXPECT_DOUBLE_EQ(genes[2], 0.4);
  // of quality and coverage instead: d beats every other
  const auto q =
      swarmmap("archive " + file + " --front --descriptors quality,coverage --out " + dir + "/q");
  ASSERT_EQ(q.code, 0) << q.output;
  EXPECT_TRUE(std::filesystem::exists(dir + "/q/front_00.json"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/q/front_01.json"));
  const auto bad =
      swarmmap("archive " + file + " --front --descriptors coverage,speed --out " + dir + "/x");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find("speed"), std::string::npos) << bad.output;
}

TEST(ArchiveCli, PickWritesTheOneCellAUserAsksFor) {
  const std::string dir = temp_dir("archive_pick");
  const std::string file = write_archive(dir);
  auto run = swarmmap("archive " + file + " --pick 'connected_fraction>=0.6' --maximise coverage" +
                      " --out " + dir + "/p.json");
  ASSERT_EQ(run.code, 0) << run.output;
  auto g = config::load_genome(dir + "/p.json");
  ASSERT_TRUE(g.ok());
  EXPECT_DOUBLE_EQ(g.value.genes[0], 0.2);  // b: the most coverage at >= 0.6 connected
  run = swarmmap("archive " + file + " --pick 'coverage<0.4,connected_fraction>0.4' --out " + dir +
                 "/q.json");  // (quality by default: c beats a)
  ASSERT_EQ(run.code, 0) << run.output;
  g = config::load_genome(dir + "/q.json");
  ASSERT_TRUE(g.ok());
  EXPECT_DOUBLE_EQ(g.value.genes[0], 0.3);
  run = swarmmap("archive " + file + " --maximise coverage --out " + dir + "/r.json");
  ASSERT_EQ(run.code, 0) << run.output;  // (over every cell)
  g = config::load_genome(dir + "/r.json");
  ASSERT_TRUE(g.ok());
  EXPECT_DOUBLE_EQ(g.value.genes[0], 0.4);
  EXPECT_EQ(swarmmap("archive " + file + " --pick 'coverage>=0.99'").code, 1);
  EXPECT_EQ(swarmmap("archive " + file + " --pick 'coverage=0.5'").code, 2);
  EXPECT_EQ(swarmmap("archive " + file + " --pick 'coverage>=x'").code, 2);
  EXPECT_EQ(swarmmap("archive " + dir + "/nothing.json").code, 2);
  const auto summary = swarmmap("archive " + file);
  EXPECT_EQ(summary.code, 0);
  EXPECT_NE(summary.output.find("4 of 25 cells"), std::string::npos) << summary.output;
}

// A suite of one arena and two seeds, short enough for a test.
std::string write_suite(const std::string& dir) {
  const std::string file = dir + "/tiny_suite.json";
  std::ofstream(file) << R"({"schema_version": 1, "name": "tiny", "description": "for tests",
    "arenas": ["environment_1"], "seeds": [5, 6], "robots": 3, "steps": 150,
    "rab_range_m": 0.6})";
  return file;
}

TEST(ArchiveCli, ValidateChoosesTheFrontOnTheSuitesFiguresAsTheBenchmarkMeasuresThem) {
  const std::string dir = temp_dir("archive_validate");
  const std::string file = write_archive(dir);
  const std::string suite = write_suite(dir);
  const auto run = swarmmap("archive " + file + " --front --validate " + suite + "," + suite +
                            " --threads 2 --out " + dir + "/front");
  ASSERT_EQ(run.code, 0) << run.output;
  // validation.csv: every cell, with its training figures as the archive holds them
  std::ifstream csv(dir + "/front/validation.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("cell,generation,evaluations,training_quality,training_coverage,", 0), 0u)
      << header;
  EXPECT_NE(header.find("validation_coverage,validation_connected_fraction,tiny_quality"),
            std::string::npos)
      << header;
  std::vector<std::pair<double, double>> validated;  // (coverage, connected) per cell
  while (std::getline(csv, line)) {
    std::vector<double> v;
    std::stringstream in(line);
    for (std::string item; std::getline(in, item, ',');) v.push_back(std::stod(item));
    ASSERT_EQ(v.size(), 3u + 3u * 4u) << line;  // training, mean, two suites
    validated.emplace_back(v[7], v[8]);
    EXPECT_DOUBLE_EQ(v[7], v[10]);  // (the same suite twice: the mean is either)
  }
  ASSERT_EQ(validated.size(), 4u);
  // the front files are the cells no other beats in both validated figures
  size_t front = 0;
  for (auto [c, k] : validated) {
    bool beaten = false;
    for (auto [c2, k2] : validated) beaten |= c2 >= c && k2 >= k && (c2 > c || k2 > k);
    front += beaten ? 0 : 1;
  }
  for (size_t k = 0; k < front; ++k) {
    char name[48];
    std::snprintf(name, sizeof name, "/front/front_%02zu.json", k);
    ASSERT_TRUE(std::filesystem::exists(dir + name)) << name << "\n" << run.output;
  }
  char past[48];
  std::snprintf(past, sizeof past, "/front/front_%02zu.json", front);
  EXPECT_FALSE(std::filesystem::exists(dir + past));
  // a front genome's validated figures are what `swarmmap benchmark` measures on the suite
  const auto g = config::load_genome(dir + "/front/front_00.json");
  ASSERT_TRUE(g.ok());
  const nlohmann::json& val = g.value.provenance["validation"];
  ASSERT_EQ(val["per_suite"].size(), 2u);
  EXPECT_EQ(val["per_suite"][0]["suite"], "tiny");
  EXPECT_EQ(val["mean"]["trials"], 4);
  const auto bench = swarmmap("benchmark " + dir + "/front/front_00.json --suite " + suite +
                              " --baselines '' --quiet --json " + dir + "/bench.json");
  ASSERT_EQ(bench.code, 0) << bench.output;
  const nlohmann::json b = nlohmann::json::parse(std::ifstream(dir + "/bench.json"));
  double coverage = 0.0, connected = 0.0;
  int runs = 0;
  for (const auto& r : b["runs"]) {
    coverage += r["coverage"].get<double>();
    connected += r["connected_fraction"].get<double>();
    ++runs;
  }
  ASSERT_EQ(runs, 2);
  EXPECT_DOUBLE_EQ(val["mean"]["descriptors"]["coverage"].get<double>(), coverage / runs);
  EXPECT_DOUBLE_EQ(val["mean"]["descriptors"]["connected_fraction"].get<double>(),
                   connected / runs);
  EXPECT_GT(coverage, 0.0);
  // --seeds 1: each suite's first seed only
  const auto one = swarmmap("archive " + file + " --pick 'coverage>=0' --maximise coverage" +
                            " --validate " + suite + " --seeds 1 --out " + dir + "/p.json");
  ASSERT_EQ(one.code, 0) << one.output;
  const auto p = config::load_genome(dir + "/p.json");
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p.value.provenance["validation"]["mean"]["trials"], 1);
  // bad input is named before anything runs
  auto bad = swarmmap("archive " + file + " --front --validate nowhere --out " + dir + "/x");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find("--validate"), std::string::npos) << bad.output;
  bad = swarmmap("archive " + file + " --validate " + suite);
  EXPECT_EQ(bad.code, 2);
  bad = swarmmap("archive " + file + " --front --seeds 2 --out " + dir + "/x");
  EXPECT_EQ(bad.code, 2);
  bad = swarmmap("archive " + file + " --pick 'speed>1' --validate " + suite);
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.output.find("validating"), std::string::npos) << bad.output;
}

TEST(ArchiveJson, TheFileReadsBackAndDamagedCellsAreNamed) {
  const std::string dir = temp_dir("archive_json");
  const std::string file = write_archive(dir);
  auto f = config::load_archive_file(file);
  ASSERT_TRUE(f.ok()) << to_string(f.problems.front());
  EXPECT_EQ(f.value.generation, 7);
  EXPECT_EQ(f.value.archive.cells().size(), 4u);
  nlohmann::json doc = nlohmann::json::parse(std::ifstream(file));
  doc["cells"][2]["genes"][0] = 3.0;
  auto bad = config::archive_file_from_json(doc);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.problems.front().path, "cells[2].genes");
  doc = nlohmann::json::parse(std::ifstream(file));
  doc["cells"][1]["index"] = 25;
  bad = config::archive_file_from_json(doc);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.problems.front().path, "cells[1].index");
}

TEST(ArchiveJson, TheShippedArchiveReadsBackWithItsPresetsJob) {
  // configs/archives/explore_qd.json: what `swarmmap evolve explore_qd` wrote
  auto f = config::load_archive_file(std::string(SWARM_SOURCE_DIR) +
                                     "/configs/archives/explore_qd.json");
  ASSERT_TRUE(f.ok()) << to_string(f.problems.front());
  EXPECT_EQ(f.value.job.name, "explore_qd");
  EXPECT_EQ(config::spec_hash(f.value.job),
            config::spec_hash(config::load_job("explore_qd").value));
  EXPECT_EQ(f.value.archive.cell_count(), 400);
  EXPECT_GT(f.value.archive.filled_share(), 0.5);
  for (const auto& [cell, e] : f.value.archive.cells())
    ASSERT_EQ(f.value.archive.cell_of(e.descriptors), cell) << "an elite outside its cell";
}

}  // namespace
}  // namespace swarm
