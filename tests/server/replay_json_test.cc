// Tests for server/config/replay_json.cc: what a replay request's problems say.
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

}  // namespace
}  // namespace swarm::config
