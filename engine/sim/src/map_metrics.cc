#include "swarm/mapping.h"

#include <algorithm>
#include <numeric>

#include "swarm/base.h"

namespace swarm {

namespace {

bool near_value(const std::vector<uint8_t>& v, const OccupancyGrid& g, int i, int j,
                bool (*test)(const OccupancyGrid&, const std::vector<uint8_t>&, size_t)) {
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di)
      if (g.contains(i + di, j + dj) && test(g, v, g.index(i + di, j + dj))) return true;
  return false;
}

}  // namespace

MapMetrics score_map(const OccupancyGrid& g, const std::vector<uint8_t>& truth) {
  SWARM_ASSERT(truth.size() == g.size() && g.log_odds.size() == g.size(),
               "score_map: the grid and its ground truth differ in size");
  MapMetrics m;
  int64_t free_cells = 0, explored = 0, precise = 0, recalled = 0;
  auto is_true = [](const OccupancyGrid&, const std::vector<uint8_t>& t, size_t k) {
    return t[k] != 0;
  };
  auto is_free_truth = [](const OccupancyGrid&, const std::vector<uint8_t>& t, size_t k) {
    return t[k] == 0;
  };
  auto is_mapped = [](const OccupancyGrid& grid, const std::vector<uint8_t>&, size_t k) {
    return grid.is_occupied(k);
  };
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i) {
      const size_t k = g.index(i, j);
      if (truth[k] == 0) {
        ++free_cells;
        explored += g.is_known(k) && !g.is_occupied(k);
      } else if (near_value(truth, g, i, j, is_free_truth)) {
        // an obstacle cell next to free floor: the part of an obstacle a sensor can see
        ++m.true_surface;
        recalled += near_value(truth, g, i, j, is_mapped);
      }
      if (g.is_occupied(k)) {
        ++m.mapped_occupied;
        precise += near_value(truth, g, i, j, is_true);
      }
    }
  m.coverage = free_cells ? static_cast<double>(explored) / free_cells : 0.0;
  m.occupied_precision = m.mapped_occupied ? static_cast<double>(precise) / m.mapped_occupied : 1.0;
  m.occupied_recall = m.true_surface ? static_cast<double>(recalled) / m.true_surface : 0.0;
  return m;
}

bool comm_connected(const std::vector<SensorFrame>& frames, std::vector<int>* scratch) {
  const int n = static_cast<int>(frames.size());
  if (n <= 1) return true;
  // union-find over the links
  std::vector<int> local;
  std::vector<int>& parent = scratch ? *scratch : local;
  parent.resize(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  int components = n;
  for (const SensorFrame& f : frames)
    for (const RabMessage& m : f.rab) {
      const int a = find(f.robot), b = find(m.sender);
      if (a != b) {
        parent[a] = b;
        --components;
      }
    }
  return components == 1;
}

ExplorationTracker::ExplorationTracker(const SharedMapper& mapper, const ConnectivityTracker& links,
                                       const std::vector<uint8_t>& truth, int interval_steps)
    : mapper_(&mapper),
      links_(&links),
      truth_(&truth),
      interval_steps_(std::max(1, interval_steps)) {
  for (uint8_t t : truth) free_cells_ += t == 0;
}

double ExplorationTracker::coverage() const {
  return free_cells_ ? static_cast<double>(mapper_->explored_free_cells(*truth_)) / free_cells_
                     : 0.0;
}

void ExplorationTracker::on_step(const Simulation&) {
  ++steps_;
  connected_ += links_->last_connected();
  if (steps_ < interval_steps_) return;
  const double c = coverage();
  sum_ += (c - last_coverage_) * connected_ / steps_;
  last_coverage_ = c;
  steps_ = connected_ = 0;
}

double ExplorationTracker::value() const {
  if (steps_ == 0) return sum_;
  return sum_ + (coverage() - last_coverage_) * connected_ / steps_;
}

}  // namespace swarm
