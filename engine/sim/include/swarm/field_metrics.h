// The field's own exploration metrics, beside ours (coverage, coverage while connected), so that
// results can be read against published work:
// - AutoMoDe's LCN (Francesca et al. 2014): the area covered by the largest connected group of
//   robots, each a disc of disc_radius_m (0.25 m) around its centre, two robots linked when
//   closer than link_m. AutoMoDe links at 0.35 m; ours defaults to the R&B range, the link the
//   swarm really has. The area is exact along x and integrated over rows 5 mm apart along y
//   (error below 0.5%); discs are not clipped by walls, as in AutoMoDe's open arena. Reported
//   at the end of the run and averaged over the run (sampled every interval).
// - Explore-Bench's T50 and T90 (Xu et al. 2022): the time at which coverage first reaches 50%
//   and 90% of the free floor, to the interval (1 s); -1 when it never does.
// - Explore-Bench's overlap rate: sum over robots of the floor each one's footprint covered,
//   over the floor all footprints covered, minus 1 (0 when no two robots covered the same cell).
#pragma once

#include <cstdint>
#include <vector>

#include "swarm/geometry.h"
#include "swarm/occupancy_grid.h"
#include "swarm/simulation.h"

namespace swarm {

struct FieldMetrics {
  double lcn_final_m2 = 0.0;
  double lcn_mean_m2 = 0.0;
  double t50_s = -1.0;  // -1: not reached
  double t90_s = -1.0;
  double overlap_rate = 0.0;
};

constexpr double kLcnDiscRadius_m = 0.25;

// The area covered by the largest connected group (see above) of robots at these positions.
double largest_covering_network_m2(const std::vector<Pose2>& poses, double link_m,
                                   double disc_radius_m = kLcnDiscRadius_m);

class ExplorationTracker;

class FieldMetricsTracker final : public StepObserver {
 public:
  // `coverage` (optional) gives T50 and T90 (register this tracker after it: it reads the
  // coverage the tracker sampled this step); the overlap is tracked on the map's grid of
  // `arena` when `overlap` is set.
  FieldMetricsTracker(const ArenaSpec& arena, double resolution_m, double body_radius_m,
                      double link_m, const ExplorationTracker* coverage, bool overlap,
                      int interval_steps);
  void on_step(const Simulation& sim) override;
  FieldMetrics result() const;

 private:
  void mark(int robot, const Pose2& p);

  double link_m_;
  const ExplorationTracker* coverage_;
  int interval_steps_;
  int steps_ = 0;
  double lcn_sum_ = 0.0;
  int lcn_samples_ = 0;
  FieldMetrics m_;
  // the overlap: per robot and in all, the cells under a footprint, one bit each
  bool overlap_;
  OccupancyGrid grid_;  // geometry only
  double radius_m_;
  int words_ = 0;
  std::vector<std::vector<uint64_t>> own_;
  std::vector<uint64_t> any_;
  int64_t own_cells_ = 0, any_cells_ = 0;
};

}  // namespace swarm
