#include "swarm/arena.h"

#include <cmath>
#include <string>

namespace swarm {

namespace {

bool finite(double v) {
  return std::isfinite(v);
}

void check_range(Problems& out, const std::string& path, double lo_m, double hi_m) {
  if (!finite(lo_m) || !finite(hi_m)) {
    out.push_back({path, "must be finite"});
  } else if (!(lo_m < hi_m)) {
    out.push_back({path, "minimum must be less than maximum"});
  } else if (hi_m - lo_m > kMaxArenaSide_m || !kArenaCoordinateRange.contains(lo_m) ||
             !kArenaCoordinateRange.contains(hi_m)) {
    out.push_back({path, "must span at most " + range_number(kMaxArenaSide_m) + " m within +-" +
                             range_number(kArenaCoordinateRange.max) + " m"});
  }
}

}  // namespace

Problems validate(const ArenaSpec& a) {
  Problems out;
  // (problems name the engine's fields: [x_min_m, x_max_m] is "x_min_m"; the config layer
  // maps them to the file's names)
  check_range(out, "x_min_m", a.x_min_m, a.x_max_m);
  check_range(out, "y_min_m", a.y_min_m, a.y_max_m);
  check_in(out, "wall_thickness_m", a.wall_thickness_m, kWallThicknessRange);
  if (static_cast<int>(a.obstacles.size()) > kMaxObstacles)
    out.push_back({"obstacles", "at most " + std::to_string(kMaxObstacles) + " obstacles"});
  const bool bounds_ok = out.empty();
  for (size_t i = 0; i < a.obstacles.size() && i < static_cast<size_t>(kMaxObstacles); ++i) {
    const ObstacleSpec& o = a.obstacles[i];
    const std::string p = "obstacles[" + std::to_string(i) + "]";
    bool ok = true;
    if (!finite(o.center_m.x) || !finite(o.center_m.y)) {
      out.push_back({p + ".center_m", "must be finite"});
      ok = false;
    }
    for (int k = 0; k < 2; ++k) {
      const double s = k == 0 ? o.size_m.x : o.size_m.y;
      ok = check_in(out, p + ".size_m[" + std::to_string(k) + "]", s, kObstacleSideRange) && ok;
    }
    if (!finite(o.rotation_rad)) {
      out.push_back({p + ".rotation_rad", "must be finite"});
      ok = false;
    }
    if (ok && bounds_ok) {
      const Aabb2 bb = aabb_of(make_box(o.center_m, o.size_m * 0.5, o.rotation_rad));
      if (bb.max.x <= a.x_min_m || bb.min.x >= a.x_max_m || bb.max.y <= a.y_min_m ||
          bb.min.y >= a.y_max_m)
        out.push_back({p, "lies entirely outside the arena bounds"});
    }
  }
  const SpawnRegion& s = a.spawn;
  check_range(out, "spawn.x_min_m", s.x_min_m, s.x_max_m);
  check_range(out, "spawn.y_min_m", s.y_min_m, s.y_max_m);
  if (bounds_ok && finite(s.x_min_m) && finite(s.x_max_m) && finite(s.y_min_m) &&
      finite(s.y_max_m) &&
      (s.x_min_m < a.x_min_m || s.x_max_m > a.x_max_m || s.y_min_m < a.y_min_m ||
       s.y_max_m > a.y_max_m))
    out.push_back({"spawn", "must lie inside the arena bounds"});
  if (!finite(s.yaw_min_rad) || !finite(s.yaw_max_rad) || s.yaw_min_rad > s.yaw_max_rad ||
      s.yaw_max_rad - s.yaw_min_rad > 2.0 * kPi + 1e-9)
    out.push_back(
        {"spawn.yaw_min_rad", "must be [min, max] with min <= max and a span <= 360 deg"});
  return out;
}

std::vector<Box2> static_boxes(const ArenaSpec& a) {
  std::vector<Box2> boxes;
  boxes.reserve(kNumWalls + a.obstacles.size());
  const double t = a.wall_thickness_m;
  const double cx = 0.5 * (a.x_min_m + a.x_max_m);
  const double cy = 0.5 * (a.y_min_m + a.y_max_m);
  const double hx = 0.5 * (a.x_max_m - a.x_min_m);
  const double hy = 0.5 * (a.y_max_m - a.y_min_m);
  // side walls run the full height including the corners, so the enclosure has no seam
  boxes.push_back(make_box({a.x_min_m - 0.5 * t, cy}, {0.5 * t, hy + t}, 0.0));
  boxes.push_back(make_box({a.x_max_m + 0.5 * t, cy}, {0.5 * t, hy + t}, 0.0));
  boxes.push_back(make_box({cx, a.y_min_m - 0.5 * t}, {hx, 0.5 * t}, 0.0));
  boxes.push_back(make_box({cx, a.y_max_m + 0.5 * t}, {hx, 0.5 * t}, 0.0));
  for (const ObstacleSpec& o : a.obstacles)
    boxes.push_back(make_box(o.center_m, o.size_m * 0.5, o.rotation_rad));
  return boxes;
}

}  // namespace swarm
