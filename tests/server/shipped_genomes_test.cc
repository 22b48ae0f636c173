// The genomes shipped in configs/genomes: each still replays to the fitness recorded in it (the
// engine has not drifted under them), and says how it was made.
#include <gtest/gtest.h>

#include "config/genome_json.h"
#include "swarm/evaluation.h"

namespace swarm::config {
namespace {

TEST(ShippedGenomes, ExploreExploreMapReportAndCoverageAreShipped) {
  const std::vector<std::string> names = builtin_genome_names();
  for (const char* want : {"explore", "explore_map", "report", "coverage"})
    EXPECT_NE(std::find(names.begin(), names.end(), want), names.end()) << want;
}

TEST(ShippedGenomes, EachReplaysToItsRecordedFitness) {
  for (const std::string& name : builtin_genome_names()) {
    SCOPED_TRACE(name);
    auto g = load_builtin_genome(name);
    ASSERT_TRUE(g.ok()) << to_string(g.problems.front());
    EXPECT_TRUE(g.value.provenance.is_object());
    EXPECT_EQ(g.value.job.name, name);
    const ExperimentModel model(g.value.job);
    const GenomeResult r = evaluate_genome(model, g.value.genes, g.value.generation, g.value.index);
    EXPECT_EQ(r.failed_trials, 0);
    EXPECT_EQ(r.fitness, g.value.fitness);  // bit for bit
  }
}

TEST(ShippedGenomes, NamesAreNotPaths) {
  EXPECT_FALSE(load_builtin_genome("../configs/genomes/explore").ok());
  auto missing = load_genome("no_such_genome");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.problems.front().message.find("shipped"), std::string::npos);
}

}  // namespace
}  // namespace swarm::config
