// Records every robot's pose and IR readings at every step (an observer).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "swarm/base.h"
#include "swarm/simulation.h"

namespace swarm {

struct TrajectoryRow {
  int64_t step = 0;  // 1-based: the row of step k holds the pose at the end of step k
  int robot = 0;
  Pose2 pose;
  std::array<double, kNumIr> ir_raw{};  // the readings the controller acted on during step k
};

// FNV-1a over the bit patterns of every row's numbers, updated row by row: equal hashes mean
// bit-identical trajectories.
class TrajectoryHash {
 public:
  void add(const TrajectoryRow& row);
  uint64_t value() const { return h_; }

 private:
  uint64_t h_ = kFnv1aBasis;
};

// The rows of the step that just ended, in robot order.
void current_rows(const Simulation& sim, std::vector<TrajectoryRow>& out);

// Keeps every row in memory (tests, replays); see TrajectoryHash for long runs.
class TrajectoryRecorder final : public StepObserver {
 public:
  void on_step(const Simulation& sim) override;
  const std::vector<TrajectoryRow>& rows() const { return rows_; }
  uint64_t hash() const { return hash_.value(); }

 private:
  std::vector<TrajectoryRow> rows_;
  std::vector<TrajectoryRow> step_rows_;
  TrajectoryHash hash_;
};

}  // namespace swarm
