#include "box_index.h"

#include <algorithm>
#include <cmath>

#include "swarm/base.h"

namespace swarm {

BoxIndex::BoxIndex(const std::vector<Box2>& boxes, Aabb2 bounds, double cell_m, double margin_m)
    : bounds_(bounds), cell_m_(cell_m), inv_cell_(1.0 / cell_m) {
  SWARM_ASSERT(cell_m > 0.0 && margin_m >= 0.0, "a box index needs cells of a size");
  margin_m += kSlack_m;
  nx_ = std::max(1, static_cast<int>(std::ceil((bounds.max.x - bounds.min.x) / cell_m_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((bounds.max.y - bounds.min.y) / cell_m_)));
  // a box belongs to every cell that its box, grown by the margin, touches (closed: a cell
  // whose edge the grown box just reaches counts); two passes, counts then items in box order
  auto cells_of = [&](const Box2& b, auto&& f) {
    const Aabb2 a = aabb_of(b);
    auto lo = [&](double v, double min, int n) {
      return std::clamp(static_cast<int>(std::ceil((v - min) / cell_m_)) - 1, 0, n - 1);
    };
    auto hi = [&](double v, double min, int n) {
      return std::clamp(static_cast<int>(std::floor((v - min) / cell_m_)), 0, n - 1);
    };
    const int x0 = lo(a.min.x - margin_m, bounds_.min.x, nx_);
    const int x1 = hi(a.max.x + margin_m, bounds_.min.x, nx_);
    const int y0 = lo(a.min.y - margin_m, bounds_.min.y, ny_);
    const int y1 = hi(a.max.y + margin_m, bounds_.min.y, ny_);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) f(y * nx_ + x);
  };
  start_.assign(static_cast<size_t>(nx_) * ny_ + 1, 0);
  for (const Box2& b : boxes) cells_of(b, [&](int c) { ++start_[c + 1]; });
  for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  items_.resize(start_.back());
  std::vector<int> cursor(start_.begin(), start_.end() - 1);
  for (size_t k = 0; k < boxes.size(); ++k)
    cells_of(boxes[k], [&](int c) { items_[cursor[c]++] = static_cast<int>(k); });
}

}  // namespace swarm
