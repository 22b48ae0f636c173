// The static boxes near each cell of a uniform grid: every box within a margin of some point of
// the cell, in box order, so that a point finds its candidates without a test against every box.
#pragma once

#include <vector>

#include "swarm/geometry.h"

namespace swarm {

class BoxIndex {
 public:
  BoxIndex() = default;
  BoxIndex(const std::vector<Box2>& boxes, Aabb2 bounds, double cell_m, double margin_m);
  // True when p lies inside the bounds (outside, the nearest cell's list may miss boxes).
  bool contains(Vec2 p) const {
    return p.x >= bounds_.min.x && p.x < bounds_.max.x && p.y >= bounds_.min.y &&
           p.y < bounds_.max.y;
  }
  // Calls f(box index) for the boxes listed for p's cell (the nearest cell outside the bounds).
  template <class F>
  void for_each_near(Vec2 p, F&& f) const {
    const int c = cell_y(p.y) * nx_ + cell_x(p.x);
    for (int k = start_[c]; k < start_[c + 1]; ++k) f(items_[k]);
  }

 private:
  int cell_x(double x) const;
  int cell_y(double y) const;
  Aabb2 bounds_{};
  double cell_m_ = 1.0;
  int nx_ = 1, ny_ = 1;
  std::vector<int> start_ = {0, 0};  // nx*ny + 1 offsets into items_
  std::vector<int> items_;
};

}  // namespace swarm
