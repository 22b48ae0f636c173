#include "swarm/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swarm {

double max_square_within(double r) {
  const double inf = std::numeric_limits<double>::infinity();
  double q = r * r;  // within an ulp or two of the answer
  while (q > 0.0 && std::sqrt(q) > r) q = std::nextafter(q, 0.0);
  while (std::sqrt(std::nextafter(q, inf)) <= r) q = std::nextafter(q, inf);
  return q;
}

Aabb2 aabb_of(const Box2& box) {
  const double ex =
      std::abs(box.cos_yaw) * box.half_extents.x + std::abs(box.sin_yaw) * box.half_extents.y;
  const double ey =
      std::abs(box.sin_yaw) * box.half_extents.x + std::abs(box.cos_yaw) * box.half_extents.y;
  return {{box.center.x - ex, box.center.y - ey}, {box.center.x + ex, box.center.y + ey}};
}

}  // namespace swarm
