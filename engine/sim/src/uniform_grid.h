// A uniform grid of points, rebuilt whenever they move: the candidates near a point without a
// test against every other.
#pragma once

#include <vector>

#include "swarm/geometry.h"

namespace swarm {

// Cell-bucketed points (robot centres), rebuilt every step. Iteration order is deterministic:
// cells in row-major order, points in index order within a cell.
class UniformGrid {
 public:
  UniformGrid() = default;
  UniformGrid(Aabb2 bounds, double cell_m);
  void build(const std::vector<Vec2>& points);
  int num_cells() const { return nx_ * ny_; }
  // Calls f(index) for every point in the cells overlapping the square [p - r, p + r].
  template <class F>
  void query(Vec2 p, double r, F&& f) const {
    const int x0 = cell_x(p.x - r), x1 = cell_x(p.x + r);
    const int y0 = cell_y(p.y - r), y1 = cell_y(p.y + r);
    for (int cy = y0; cy <= y1; ++cy)
      for (int cx = x0; cx <= x1; ++cx) {
        const int c = cy * nx_ + cx;
        for (int k = start_[c]; k < start_[c + 1]; ++k) f(items_[k]);
      }
  }

 private:
  int cell_x(double x) const;
  int cell_y(double y) const;
  Aabb2 bounds_{};
  double inv_cell_ = 1.0;
  int nx_ = 1, ny_ = 1;
  std::vector<int> start_;  // nx*ny + 1 offsets into items_
  std::vector<int> items_;
  std::vector<int> cell_of_;
};

}  // namespace swarm
