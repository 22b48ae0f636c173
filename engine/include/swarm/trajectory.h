// Records every robot's pose and IR readings at every step (an observer).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "swarm/simulation.h"

namespace swarm {

struct TrajectoryRow {
  int64_t step = 0;  // 1-based: the row of step k holds the pose at the end of step k
  int robot = 0;
  Pose2 pose;
  std::array<double, kNumIr> ir_raw{};  // the readings the controller acted on during step k
};

class TrajectoryRecorder final : public StepObserver {
 public:
  void on_step(const Simulation& sim) override;
  const std::vector<TrajectoryRow>& rows() const { return rows_; }
  // FNV-1a over the bit patterns of every recorded number: equal hashes = identical runs.
  uint64_t hash() const;

 private:
  std::vector<TrajectoryRow> rows_;
};

}  // namespace swarm
