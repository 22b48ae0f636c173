#include "uniform_grid.h"

#include <algorithm>
#include <cmath>

#include "swarm/base.h"

namespace swarm {

UniformGrid::UniformGrid(Aabb2 bounds, double cell_m) : bounds_(bounds), inv_cell_(1.0 / cell_m) {
  SWARM_ASSERT(cell_m > 0.0, "a grid's cells must have a size");
  nx_ = std::max(1, static_cast<int>(std::ceil((bounds.max.x - bounds.min.x) * inv_cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((bounds.max.y - bounds.min.y) * inv_cell_)));
  start_.assign(static_cast<size_t>(nx_) * ny_ + 1, 0);
}

int UniformGrid::cell_x(double x) const {
  const int c = static_cast<int>(std::floor((x - bounds_.min.x) * inv_cell_));
  return std::clamp(c, 0, nx_ - 1);
}

int UniformGrid::cell_y(double y) const {
  const int c = static_cast<int>(std::floor((y - bounds_.min.y) * inv_cell_));
  return std::clamp(c, 0, ny_ - 1);
}

void UniformGrid::build(const std::vector<Vec2>& points) {
  // counting sort by cell: stable, so points stay in index order within a cell
  const int n = static_cast<int>(points.size());
  cell_of_.resize(n);
  items_.resize(n);
  std::fill(start_.begin(), start_.end(), 0);
  for (int i = 0; i < n; ++i) {
    const int c = cell_y(points[i].y) * nx_ + cell_x(points[i].x);
    cell_of_[i] = c;
    ++start_[c + 1];
  }
  for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  // place using a moving cursor per cell (start_[c] shifts, then is restored)
  for (int i = 0; i < n; ++i) items_[start_[cell_of_[i]]++] = i;
  for (size_t c = start_.size() - 1; c > 0; --c) start_[c] = start_[c - 1];
  start_[0] = 0;
}

}  // namespace swarm
