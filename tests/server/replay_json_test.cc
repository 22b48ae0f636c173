// Tests for server/config/replay_json.cc and replay_table.cc: what a replay request's problems
// say, and the request the server stores.
#include "config/replay_json.h"

#include <gtest/gtest.h>

#include "problems_matchers.h"

namespace swarm::config {
namespace {

using swarm::testing::all_problems;
using swarm::testing::has_problem;

// An inline suite that does not read is named alone: "arenas: is required" came beside it,
// though a suite fixes the arenas.
TEST(ReplayJson, AnInvalidInlineSuiteIsItsOwnProblem) {
  const auto r = replay_request_from_json(nlohmann::json::parse(
      R"({"genome": "explore", "suite": {"schema_version": 1, "name": "s", "seeds": [1]}})"));
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(has_problem(r.problems, "suite.arenas", "required")) << all_problems(r.problems);
  for (const Problem& p : r.problems) EXPECT_NE(p.path, "arenas") << all_problems(r.problems);
  // without a suite the arenas are required
  const auto none = replay_request_from_json(nlohmann::json::parse(R"({"genome": "explore"})"));
  EXPECT_TRUE(has_problem(none.problems, "arenas", "required")) << all_problems(none.problems);
}

// A replay names a shipped genome by name; paths are refused, so the message offers none.
TEST(ReplayJson, AnUnknownGenomeNameOffersNoPath) {
  const auto r = replay_request_from_json(
      nlohmann::json::parse(R"({"genome": "no_such", "arenas": ["empty"]})"));
  EXPECT_TRUE(has_problem(r.problems, "genome", "unknown genome")) << all_problems(r.problems);
  EXPECT_FALSE(has_problem(r.problems, "genome", "path")) << all_problems(r.problems);
}

// Each rule between fields is named at the key it is about (the table reads each field alone;
// replay_fields::check and the fields' own readers say what one field cannot).
TEST(ReplayJson, EachRuleBetweenFieldsNamesItsKey) {
  struct Case {
    const char* body;
    const char* path;
    const char* mention;
  };
  for (
      const Case& c : std::vector<Case>{
          {R"({"genome": "explore", "suite": "heldout", "arenas": ["empty"]})", "arenas",
           "the suite fixes it"},
          {R"({"genome": "explore", "suite": "heldout", "seeds": [1]})", "seeds", "suite fixes"},
          {R"({"genome": "explore", "suite": "heldout", "robots": 2})", "robots", "suite fixes"},
          {R"({"genome": "explore", "suite": "heldout", "steps": 9})", "steps", "suite fixes"},
          {R"({"genome": "explore", "suite": "heldout", "trajectories": true})", "trajectories",
           "not kept for a suite"},
          {R"({"genome": "explore", "suite": "heldout", "branch": {"from_step": 2, "branches": 2}})",
           "branch", "does not branch"},
          {R"({"genome": "explore", "arenas": ["empty"], "baselines": ["random"]})", "baselines",
           "only with \"suite\""},
          {R"({"arenas": ["empty"]})", "genome", "exactly one of"},
          {R"({"genome": "explore", "job": "job-000001", "arenas": ["empty"]})", "genome",
           "exactly one of"},
          {R"({"genome": "explore", "spec": {"preset": "quick"}, "arenas": ["empty"]})", "spec",
           "only for baseline controllers"},
          {R"({"controller": "random", "genome": "explore", "arenas": ["empty"]})", "genome",
           "only for controller"},
          {R"({"genome": "explore", "generation": 3, "arenas": ["empty"]})", "generation",
           "needs \"job\""},
          {R"({"genome": "explore"})", "arenas", "is required"},
          {R"({"genome": "explore", "arenas": ["empty"], "branch": {"from_step": 2}})", "branch",
           "give \"then\""},
          // (the schema's minLength 1: an empty id named no job and was taken as none)
          {R"({"controller": "random", "job": "", "arenas": ["empty"]})", "job", "not empty"},
      }) {
    const auto r = replay_request_from_json(nlohmann::json::parse(c.body));
    EXPECT_TRUE(has_problem(r.problems, c.path, c.mention)) << c.body << all_problems(r.problems);
  }
}

// The stored request says what ran: the job, generation and preset resolved (not written), a
// suite without arenas, seeds and trajectories; and it reads back to itself.
TEST(ReplayJson, TheStoredRequestReadsBackToItself) {
  for (const char* body : {
           R"({"controller": "cohesive", "preset": "quick", "arenas": ["empty", "bench"],
               "robots": 3, "steps": 20, "seeds": [4, 5], "trajectories": false})",
           R"({"genome": "explore_map", "arenas": ["empty"], "steps": 40, "localisation":
               "odometry", "connectivity": "tether", "branch": {"from_step": 10, "branches": 2}})",
           R"({"genome": "report", "arenas": ["environment_1"], "branch": {"from_step": 5,
               "then": "frontier"}})",
           R"({"genome": "explore", "suite": "validation_floors", "baselines": ["random"]})",
       }) {
    const auto first = replay_request_from_json(nlohmann::json::parse(body));
    ASSERT_TRUE(first.ok()) << body << all_problems(first.problems);
    const nlohmann::json stored = replay_request_to_json(first.value);
    for (const char* key : {"job", "generation", "preset"}) EXPECT_FALSE(stored.contains(key));
    EXPECT_TRUE(stored.contains("genome") || stored.contains("spec")) << stored.dump();
    if (first.value.suite) {
      for (const char* key : {"arenas", "seeds", "trajectories", "branch"})
        EXPECT_FALSE(stored.contains(key)) << key;
      EXPECT_EQ(stored["baselines"], nlohmann::json::array({"random"}));
    } else {
      EXPECT_EQ(stored["arenas"].size(), first.value.arenas.size());
    }
    const auto again = replay_request_from_json(stored);
    ASSERT_TRUE(again.ok()) << all_problems(again.problems);
    EXPECT_EQ(replay_request_to_json(again.value), stored) << body;
  }
}

}  // namespace
}  // namespace swarm::config
