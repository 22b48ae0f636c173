// Tests for server/cli/trajectory_diff: where two trajectories.csv files part.
#include "cli/trajectory_diff.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace swarm::cli {
namespace {

const std::string kHeader = "step,robot,x,y,yaw,ir0,ir1,ir2,ir3,ir4,ir5,ir6,ir7\n";

// `steps` steps of two robots; robot r at step s sits at (s + r, 2r) with heading 0.1 s
std::string run(int steps) {
  std::string t = kHeader;
  for (int s = 1; s <= steps; ++s)
    for (int r = 0; r < 2; ++r)
      t += std::to_string(s) + "," + std::to_string(r) + "," + std::to_string(s + r) + "," +
           std::to_string(2 * r) + "," + std::to_string(0.1 * s) + ",1,2,3,4,5,6,7,8\n";
  return t;
}

TrajectoryDiff diff(const std::string& a, const std::string& b) {
  std::istringstream x(a), y(b);
  return diff_trajectories(x, y);
}

// Replaces line `line` of a CSV text (0: the header, which is line 1 of the file).
std::string with_line(const std::string& text, int line, const std::string& row) {
  size_t at = 0;
  for (int k = 0; k < line; ++k) at = text.find('\n', at) + 1;
  const size_t end = text.find('\n', at);
  return text.substr(0, at) + row + text.substr(end);
}

TEST(TrajectoryDiff, EqualRunsAreIdentical) {
  const TrajectoryDiff d = diff(run(5), run(5));
  EXPECT_TRUE(d.identical());
  EXPECT_TRUE(d.within(0, 0));
  EXPECT_EQ(d.steps_a, 5);
  EXPECT_EQ(d.robots, 2);
  EXPECT_EQ(d.rows_compared, 10);
  EXPECT_EQ(d.first_pose_step, 0);
  EXPECT_EQ(d.position_m.value, 0.0);
}

TEST(TrajectoryDiff, FindsTheFirstDifferingStepAndTheLargestDifference) {
  std::string b = run(6);
  // step 3 robot 1 (line 6) moved by one ulp in x; step 5 robot 0 (line 9) by 3-4-5
  b = with_line(b, 6, "3,1," + std::string("4.000000000000001") + ",2,0.3,1,2,3,4,5,6,7,8");
  b = with_line(b, 9, "5,0,8,4,0.5,1,2,3,4,5,6,7,8");
  const TrajectoryDiff d = diff(run(6), b);
  EXPECT_FALSE(d.identical());
  EXPECT_EQ(d.first_pose_step, 3);
  EXPECT_EQ(d.first_pose_robot, 1);
  EXPECT_EQ(d.first_ir_step, 0);
  EXPECT_DOUBLE_EQ(d.position_m.value, 5.0);
  EXPECT_EQ(d.position_m.step, 5);
  EXPECT_EQ(d.position_m.robot, 0);
  EXPECT_TRUE(d.within(5.0, 0.0));
  EXPECT_FALSE(d.within(4.9, 0.0));
}

TEST(TrajectoryDiff, HeadingsAreComparedAroundTheCircle) {
  std::string a = with_line(run(2), 1, "1,0,1,0,3.1,1,2,3,4,5,6,7,8");
  std::string b = with_line(run(2), 1, "1,0,1,0,-3.1,1,2,3,4,5,6,7,8");
  const TrajectoryDiff d = diff(a, b);
  EXPECT_EQ(d.first_pose_step, 1);
  EXPECT_NEAR(d.yaw_rad.value, 2 * M_PI - 6.2, 1e-12);  // not 6.2
}

TEST(TrajectoryDiff, IrReadingsAreReportedApart) {
  const std::string b = with_line(run(3), 4, "2,1,3,2,0.2,1,2,3,4,5,6,7,9.5");
  const TrajectoryDiff d = diff(run(3), b);
  EXPECT_FALSE(d.identical());
  EXPECT_EQ(d.first_pose_step, 0);
  EXPECT_EQ(d.first_ir_step, 2);
  EXPECT_DOUBLE_EQ(d.ir_raw.value, 1.5);
  EXPECT_TRUE(d.within(0, 0));  // IR readings are not judged
}

TEST(TrajectoryDiff, RunsOfDifferentLengthsAreNotWithinAnyTolerance) {
  const TrajectoryDiff d = diff(run(4), run(7));
  EXPECT_EQ(d.steps_a, 4);
  EXPECT_EQ(d.steps_b, 7);
  EXPECT_EQ(d.first_pose_step, 0);
  EXPECT_FALSE(d.identical());
  EXPECT_FALSE(d.within(1e9, 4));
}

TEST(TrajectoryDiff, MalformedFilesAndOtherSwarmsAreNamed) {
  auto message = [](const std::string& a, const std::string& b) {
    try {
      diff(a, b);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("step,robot,x\n", run(1)).rfind("a, line 1: its header", 0), 0u);
  EXPECT_EQ(message(run(2), with_line(run(2), 3, "2,0,3,0,0.2,1,2,3")),
            "b, line 4: expected 13 fields");
  EXPECT_EQ(message(run(2), with_line(run(2), 2, "1,1,x,2,0.1,1,2,3,4,5,6,7,8")),
            "b, line 3: field 3 is not a number");
  // three robots against two
  std::string three = kHeader;
  for (int r = 0; r < 3; ++r) three += "1," + std::to_string(r) + ",0,0,0,1,2,3,4,5,6,7,8\n";
  three += "2,0,0,0,0,1,2,3,4,5,6,7,8\n";
  EXPECT_NE(message(run(2), three).find("not hold the same robots"), std::string::npos);
}

}  // namespace
}  // namespace swarm::cli
