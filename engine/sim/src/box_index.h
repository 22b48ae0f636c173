// The static boxes near each cell of a uniform grid: every box within a margin of some point of
// the cell (and a nanometre more), in box order, so that a point finds its candidates without a
// test against every box.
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
    const int c = cell(p.y, bounds_.min.y, ny_) * nx_ + cell(p.x, bounds_.min.x, nx_);
    for (int k = start_[c]; k < start_[c + 1]; ++k) f(items_[k]);
  }

 private:
  // (a multiply, where a division was a tenth of a robot-step's IR casting: a point that it
  // rounds into the neighbouring cell still finds its boxes, as the lists are grown by kSlack_m)
  int cell(double v, double min, int n) const {
    const int c = static_cast<int>((v - min) * inv_cell_);
    return c < 0 ? 0 : c >= n ? n - 1 : c;
  }
  static constexpr double kSlack_m = 1e-9;
  Aabb2 bounds_{};
  double cell_m_ = 1.0;
  double inv_cell_ = 1.0;
  int nx_ = 1, ny_ = 1;
  std::vector<int> start_ = {0, 0};  // nx*ny + 1 offsets into items_
  std::vector<int> items_;
};

}  // namespace swarm
