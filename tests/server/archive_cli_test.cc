// Tests for server/cli/archive.cc and server/config/archive_json.cc: `swarmmap archive` on a
// small archive.json written by hand (its front and its pick known), and archive.json itself.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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
