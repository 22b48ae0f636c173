// How good a shared map is, against the arena's ground truth, and how connected the swarm was.
#pragma once

#include <cstdint>
#include <vector>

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
    connected_ += comm_connected(sim.frames(), &scratch_);
  }
  double fraction() const { return steps_ ? static_cast<double>(connected_) / steps_ : 0.0; }
  int64_t steps() const { return steps_; }

 private:
  int64_t steps_ = 0;
  int64_t connected_ = 0;
  std::vector<int> scratch_;
};

}  // namespace swarm
