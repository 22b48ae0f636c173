// How good a shared map is, against the arena's ground truth, and how connected the swarm was.
#pragma once

#include <cstdint>
#include <vector>

#include "swarm/mapper.h"
#include "swarm/occupancy_grid.h"
#include "swarm/simulation.h"

namespace swarm {

struct MapMetrics {
  double coverage = 0.0;            // explored share of the free floor (truth-free cells)
  double occupied_precision = 0.0;  // mapped-occupied cells within one cell of a true obstacle
  double occupied_recall = 0.0;     // true obstacle surface cells with a mapped-occupied cell
                                    // within one cell (surface: next to free floor)
  int64_t mapped_occupied = 0;
  int64_t true_surface = 0;
};

// Scores a map. Precision is 1 for a map with no occupied cells (nothing claimed, nothing wrong);
// recall is 0 then.
MapMetrics score_map(const OccupancyGrid& grid, const std::vector<uint8_t>& truth);

// True when the R&B links of these frames join every robot (a link = either robot heard the
// other). One robot alone is connected. `scratch` (optional) is reused to avoid allocation.
bool comm_connected(const std::vector<SensorFrame>& frames, std::vector<int>* scratch = nullptr);

// Counts the steps whose comm graph is connected (an observer).
class ConnectivityTracker final : public StepObserver {
 public:
  void on_step(const Simulation& sim) override {
    ++steps_;
    last_ = comm_connected(sim.frames(), &scratch_);
    connected_ += last_;
  }
  double fraction() const { return steps_ ? static_cast<double>(connected_) / steps_ : 0.0; }
  int64_t steps() const { return steps_; }
  bool last_connected() const { return last_; }

 private:
  int64_t steps_ = 0;
  int64_t connected_ = 0;
  bool last_ = false;
  std::vector<int> scratch_;
};

// Coverage while connected: the share of the free floor the swarm explored while its comm graph
// was connected. The trial is cut into intervals of interval_steps steps (the last may be
// shorter); the coverage an interval added counts in proportion to the share of its steps that
// were connected:
//   E = sum_i (C_i - C_(i-1)) k_i / K_i
// with C_i the explored share at the end of interval i (C_0 = 0: the start footprints count in
// the first interval), k_i its connected steps and K_i its steps. E is the final coverage when
// the swarm was connected throughout, 0 when it never was. Sampling the map every second (10
// steps), not every step, keeps it at a few per cent of a trial. Register after the mapper and the
// tracker.
class ExplorationTracker final : public StepObserver {
 public:
  static constexpr int kDefaultIntervalSteps = 10;
  ExplorationTracker(const SharedMapper& mapper, const ConnectivityTracker& links,
                     const std::vector<uint8_t>& truth, int interval_steps = kDefaultIntervalSteps);
  void on_step(const Simulation& sim) override;
  // E so far (the interval under way included)
  double value() const;
  // C at the end of the last whole interval
  double last_coverage() const { return last_coverage_; }

 private:
  double coverage() const;
  const SharedMapper& mapper_;
  const ConnectivityTracker& links_;
  const std::vector<uint8_t>& truth_;
  int interval_steps_;
  int64_t free_cells_ = 0;
  double sum_ = 0.0;
  double last_coverage_ = 0.0;  // C at the end of the last whole interval (C_0 = 0)
  int steps_ = 0;               // in the interval under way
  int connected_ = 0;
};

}  // namespace swarm
