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

TEST(SuiteJson, NoPresetTrainsInAHeldOutArenaAndNoValidationSuiteHoldsOne) {
  std::set<std::string> held;
  std::set<uint64_t> held_seeds;
  for (const char* name : {"heldout", "heldout8", "heldout16"}) {
    auto suite = load_suite(name);
    ASSERT_TRUE(suite.ok()) << name << ": " << all_problems(suite.problems);
    for (int k = 0; k < suite.value.arenas.size(); ++k) held.insert(suite.value.arenas.at(k).name);
    for (const RoomsParams& g : suite.value.arenas.generated) held_seeds.insert(g.seed);
  }
  EXPECT_GE(held.size(), 7u + 8u + 6u - 2u);  // (heldout8 shares the two hand-made floors)
  for (const auto& f : builtin_job_files()) {
    const Experiment e = parse_job(f.text).value;
    SCOPED_TRACE(f.name);
    EXPECT_EQ(held.count(e.sim.arena.name), 0u);
    for (int k = 0; k < e.training.size(); ++k)
      EXPECT_EQ(held.count(e.training.at(k).name), 0u) << e.training.at(k).name;
    for (const RoomsParams& g : e.training.generated) EXPECT_EQ(held_seeds.count(g.seed), 0u);
  }
  // the suites a genome is chosen on look at no held-out floor either, nor at training floors
  const Experiment map_job = load_job("explore_map").value;
  std::set<std::string> trained;
  for (int k = 0; k < map_job.training.size(); ++k) trained.insert(map_job.training.at(k).name);
  for (const char* name : {"validation_floors", "validation8", "validation16"}) {
    auto v = load_suite(name);
    ASSERT_TRUE(v.ok()) << name << ": " << all_problems(v.problems);
    for (int k = 0; k < v.value.arenas.size(); ++k) {
      EXPECT_EQ(held.count(v.value.arenas.at(k).name), 0u) << name;
      EXPECT_EQ(trained.count(v.value.arenas.at(k).name), 0u) << name;
    }
  }
  EXPECT_EQ(load_suite("heldout8").value.robots, 8);
  EXPECT_EQ(load_suite("heldout16").value.robots, 16);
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
