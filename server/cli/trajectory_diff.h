// Where two trajectories.csv files part: the first step at which they differ and the largest
// pose difference over the whole run (`swarmmap diverge`). A commit that changes a golden shows
// with it that the old and new trajectories agree within a stated tolerance.
#pragma once

#include <cstdint>
#include <istream>
#include <string>

namespace swarm::cli {

// Where a largest difference was found (step 0: nowhere, the runs are equal there).
struct DiffAt {
  double value = 0.0;
  int64_t step = 0;
  int robot = 0;
};

struct TrajectoryDiff {
  int64_t steps_a = 0, steps_b = 0;  // the last step of each file
  int robots = 0;                    // rows per step (equal in both files)
  int64_t rows_compared = 0;         // rows of the steps both files have
  // the first step with a row that differs in any bit: in the pose, in an IR reading
  int64_t first_pose_step = 0, first_ir_step = 0;  // 0: none
  int first_pose_robot = 0;
  DiffAt position_m;  // the largest distance between a robot's two positions
  DiffAt yaw_rad;     // the largest difference of its headings, wrapped to [0, pi]
  DiffAt ir_raw;      // the largest difference of one IR reading

  bool identical() const {
    return steps_a == steps_b && first_pose_step == 0 && first_ir_step == 0;
  }
  // Same length, and every pose within the tolerances (IR readings are not judged).
  bool within(double position_tol_m, double yaw_tol_rad) const {
    return steps_a == steps_b && position_m.value <= position_tol_m && yaw_rad.value <= yaw_tol_rad;
  }
};

// Compares two trajectories.csv streams (header step,robot,x,y,yaw,ir0..ir7) row by row, over
// the steps both have. Throws std::invalid_argument naming the file (`name_a` or `name_b`) and
// line of a malformed row, or when the two files do not hold the same robots.
TrajectoryDiff diff_trajectories(std::istream& a, std::istream& b, const std::string& name_a = "a",
                                 const std::string& name_b = "b");

}  // namespace swarm::cli
