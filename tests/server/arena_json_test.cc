// Tests for server/config/arena_json.cc and json_reader.cc.
#include "config/arena_json.h"

#include <gtest/gtest.h>

#include "problems_matchers.h"

#include <fstream>

#include "swarm/arena.h"
#include "swarm/simulation.h"

namespace swarm::config {
namespace {

const char* kMinimal = R"({
  "schema_version": 1, "name": "t",
  "bounds_m": {"x": [0, 1], "y": [0, 2]},
  "obstacles": [{"center_m": [0.5, 1.0], "size_m": [0.1, 0.2], "rotation_deg": 90}],
  "spawn": {"x_m": [0.1, 0.9], "y_m": [0.1, 0.4]}
})";

using swarm::testing::all_problems;
using swarm::testing::has_problem;

TEST(ArenaJson, ParsesAMinimalArena) {
  auto r = parse_arena(kMinimal);
  ASSERT_TRUE(r.ok()) << all_problems(r.problems);
  EXPECT_EQ(r.value.name, "t");
  EXPECT_DOUBLE_EQ(r.value.y_max_m, 2.0);
  ASSERT_EQ(r.value.obstacles.size(), 1u);
  EXPECT_NEAR(r.value.obstacles[0].rotation_rad, kPi / 2, 1e-15);
  EXPECT_DOUBLE_EQ(r.value.wall_thickness_m, 0.02);  // default
  EXPECT_NEAR(r.value.spawn.yaw_min_rad, -kPi, 1e-15);
}

TEST(ArenaJson, RoundTripsThroughItsCanonicalForm) {
  auto r = parse_arena(kMinimal);
  ASSERT_TRUE(r.ok());
  auto again = parse_arena(arena_to_json(r.value).dump());
  ASSERT_TRUE(again.ok()) << all_problems(again.problems);
  EXPECT_EQ(arena_to_json(again.value), arena_to_json(r.value));
}

TEST(ArenaJson, EveryBuiltinArenaIsValidAndSpawnsFourRobots) {
  const auto names = builtin_arena_names();
  for (const char* want : {"environment_1", "test_corridor", "env_a_angled", "env_b_corridor",
                           "env_c_central", "empty", "bench"})
    EXPECT_NE(std::find(names.begin(), names.end(), want), names.end()) << want;
  for (const auto& name : names) {
    auto a = load_arena(name);
    ASSERT_TRUE(a.ok()) << name << ": " << all_problems(a.problems);
    EXPECT_EQ(a.value.name, name);
    const int robots = name == "test_corridor" ? 2 : 4;
    auto placed = place_robots(a.value, robots, 0.037, 1);
    EXPECT_TRUE(placed.ok()) << name;
  }
}

TEST(ArenaJson, BenchArenaHoldsAHundredRobotsAndTheSixBoxes) {
  auto a = load_arena("bench");
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a.value.obstacles.size(), 6u);
  EXPECT_DOUBLE_EQ(a.value.x_max_m - a.value.x_min_m, 1.2);
  EXPECT_DOUBLE_EQ(a.value.obstacles[2].center_m.y, 0.8);
  EXPECT_TRUE(place_robots(a.value, 100, 0.037, 1).ok());
}

TEST(ArenaJson, TestCorridorGapLetsOneRobotThrough) {
  auto a = load_arena("test_corridor");
  ASSERT_TRUE(a.ok());
  const auto& o = a.value.obstacles;
  ASSERT_EQ(o.size(), 2u);
  const double gap =
      (o[1].center_m.x - 0.5 * o[1].size_m.x) - (o[0].center_m.x + 0.5 * o[0].size_m.x);
  EXPECT_GT(gap, 0.074);
  EXPECT_LT(gap, 0.1);
}

TEST(ArenaJson, RejectsUnknownKeysWithTheirPath) {
  auto r = parse_arena(R"({"schema_version": 1, "name": "t", "colour": "red",
    "bounds_m": {"x": [0, 1], "y": [0, 1], "z": [0, 1]},
    "obstacles": [{"center_m": [0.5, 0.5], "size_m": [0.1, 0.1], "rotate": 3}],
    "spawn": {"x_m": [0.1, 0.9], "y_m": [0.1, 0.4]}})");
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(has_problem(r.problems, "colour", "unknown key")) << all_problems(r.problems);
  EXPECT_TRUE(has_problem(r.problems, "bounds_m.z", "unknown key"));
  EXPECT_TRUE(has_problem(r.problems, "obstacles[0].rotate", "unknown key"));
}

TEST(ArenaJson, RejectsBadValuesAndTypes) {
  auto r = parse_arena(R"({"schema_version": 2, "name": 5,
    "bounds_m": {"x": [1, 0], "y": [0]},
    "obstacles": [{"center_m": [0.5, "a"], "size_m": [0.1, -0.1]}],
    "spawn": {"x_m": [0.1, 0.9]}})");
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(has_problem(r.problems, "schema_version", "must be in [1, 1]"))
      << all_problems(r.problems);
  EXPECT_TRUE(has_problem(r.problems, "name", "must be a string"));
  EXPECT_TRUE(has_problem(r.problems, "bounds_m.y", "two numbers"));
  EXPECT_TRUE(has_problem(r.problems, "obstacles[0].center_m[1]", "must be a number"));
  EXPECT_TRUE(has_problem(r.problems, "spawn.y_m", "is required"));
}

TEST(ArenaJson, SemanticProblemsCarryPaths) {
  auto r = parse_arena(R"({"schema_version": 1, "name": "t",
    "bounds_m": {"x": [1, 0], "y": [0, 1]},
    "obstacles": [{"center_m": [0.5, 0.5], "size_m": [0.1, -0.1]}],
    "spawn": {"x_m": [0.1, 0.9], "y_m": [0.1, 0.4]}})");
  EXPECT_TRUE(has_problem(r.problems, "bounds_m.x", "minimum must be less"))
      << all_problems(r.problems);
  EXPECT_TRUE(has_problem(r.problems, "obstacles[0].size_m[1]"));
}

TEST(ArenaJson, RejectsMalformedAndHostileDocuments) {
  auto bad = parse_arena("{\"schema_version\": 1,");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.problems[0].message.find("invalid JSON"), std::string::npos);
  EXPECT_FALSE(parse_arena(std::string(100000, '[')).ok());
  EXPECT_NE(parse_arena(std::string(100000, '[')).problems[0].message.find("nesting"),
            std::string::npos);
  EXPECT_FALSE(parse_arena("[1, 2]").ok());
  EXPECT_FALSE(parse_arena(std::string(2 << 20, ' ')).ok());
  auto huge = parse_arena(R"({"schema_version": 1e400})");
  EXPECT_FALSE(huge.ok());
  EXPECT_FALSE(parse_arena("\xff\xfe").ok());
}

TEST(ArenaJson, LoadArenaNamesUnknownArenasAndFiles) {
  auto r = load_arena("no_such_arena");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.problems[0].message.find("environment_1"), std::string::npos);
  auto f = load_arena("/nonexistent/arena.json");
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.problems[0].message.find("cannot read"), std::string::npos);
}

TEST(ArenaJson, LoadsAFileByPath) {
  const std::string path = ::testing::TempDir() + "/arena_test.json";
  std::ofstream(path) << kMinimal;
  auto r = load_arena(path);
  ASSERT_TRUE(r.ok()) << all_problems(r.problems);
  EXPECT_EQ(r.value.name, "t");
}

}  // namespace
}  // namespace swarm::config
