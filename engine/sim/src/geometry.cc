#include "swarm/geometry.h"

#include <algorithm>
#include <limits>

namespace swarm {

Aabb2 aabb_of(const Box2& box) {
  const double ex =
      std::abs(box.cos_yaw) * box.half_extents.x + std::abs(box.sin_yaw) * box.half_extents.y;
  const double ey =
      std::abs(box.sin_yaw) * box.half_extents.x + std::abs(box.cos_yaw) * box.half_extents.y;
  return {{box.center.x - ex, box.center.y - ey}, {box.center.x + ex, box.center.y + ey}};
}

}  // namespace swarm
