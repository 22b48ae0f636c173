// Tests for server/config/suite_json.cc: the shipped suite and strict reading.
#include "config/suite_json.h"

#include <gtest/gtest.h>

#include <set>

#include "config/job_json.h"
#include "problems_matchers.h"

namespace swarm::config {
namespace {

using swarm::testing::all_problems;
using swarm::testing::has_problem;

TEST(SuiteJson, HeldoutIsWhatTheReadmePromises) {
  auto s = load_suite("heldout");
  ASSERT_TRUE(s.ok()) << all_problems(s.problems);
  EXPECT_EQ(s.value.arenas.size(), 7);
  EXPECT_EQ(s.value.arenas.fixed.size(), 2u);
  EXPECT_EQ(s.value.seeds.size(), 10u);
  EXPECT_EQ(s.value.robots, 4);
  EXPECT_EQ(s.value.steps, 1000);
  // round trip
  auto back = suite_from_json(suite_to_json(s.value));
  ASSERT_TRUE(back.ok()) << all_problems(back.problems);
  EXPECT_EQ(suite_to_json(back.value), suite_to_json(s.value));
}

TEST(SuiteJson, NoPresetTrainsInAHeldOutArena) {
  const BenchmarkSuite suite = load_suite("heldout").value;
  std::set<std::string> held;
  for (int k = 0; k < suite.arenas.size(); ++k) held.insert(suite.arenas.at(k).name);
  std::set<uint64_t> held_seeds;
  for (const RoomsParams& g : suite.arenas.generated) held_seeds.insert(g.seed);
  for (const auto& f : builtin_job_files()) {
    const Experiment e = parse_job(f.text).value;
    SCOPED_TRACE(f.name);
    EXPECT_EQ(held.count(e.sim.arena.name), 0u);
    for (int k = 0; k < e.training.size(); ++k)
      EXPECT_EQ(held.count(e.training.at(k).name), 0u) << e.training.at(k).name;
    for (const RoomsParams& g : e.training.generated) EXPECT_EQ(held_seeds.count(g.seed), 0u);
  }
}

TEST(SuiteJson, ValidationIsExploresTrainingSet) {
  // choosing a genome on it never looks at the held-out arenas
  auto v = load_suite("validation");
  ASSERT_TRUE(v.ok()) << all_problems(v.problems);
  const Experiment e = load_job("explore").value;
  ASSERT_EQ(v.value.arenas.size(), e.training.size());
  for (int k = 0; k < e.training.size(); ++k)
    EXPECT_EQ(v.value.arenas.at(k).name, e.training.at(k).name);
  EXPECT_EQ(v.value.robots, e.sim.robots);
  EXPECT_EQ(v.value.steps, e.steps);
}

TEST(SuiteJson, ProblemsByPathAndNamesNotPaths) {
  auto r = parse_suite(R"({"schema_version": 1, "name": "x", "arenas": [],
                           "seeds": [1, -2], "robots": 0, "colour": 1})");
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(has_problem(r.problems, "colour", "unknown key")) << all_problems(r.problems);
  EXPECT_TRUE(has_problem(r.problems, "arenas", "")) << all_problems(r.problems);
  EXPECT_TRUE(has_problem(r.problems, "seeds[1]", "")) << all_problems(r.problems);
  EXPECT_TRUE(has_problem(r.problems, "robots", "")) << all_problems(r.problems);
  EXPECT_FALSE(load_builtin_suite("../configs/suites/heldout.json").ok());
  EXPECT_FALSE(load_builtin_suite("nope").ok());
}

}  // namespace
}  // namespace swarm::config
