#include "swarm/arena.h"

#include <cmath>
#include <string>

#include "swarm/base.h"
#include "swarm/rng.h"

namespace swarm {

namespace {

constexpr double kClearanceM = 0.001;
constexpr int kAttemptsPerRobot = 20000;

bool clear_of_boxes(Vec2 p, double r, const std::vector<Box2>& boxes) {
  for (const Box2& b : boxes)
    if (circle_overlaps_box(p, r, b, kClearanceM)) return false;
  return true;
}

// Calls site(p) for every free site of a hexagonal lattice over the spawn region (rows
// sqrt(3)/2 spacings apart, every other row shifted by half a spacing) until it returns false.
// The spacing keeps neighbours the random placement's distance apart, with a margin against
// rounding.
template <class Site>
void for_each_lattice_site(const ArenaSpec& arena, double r, const std::vector<Box2>& boxes,
                           Site site) {
  const SpawnRegion& s = arena.spawn;
  const double d = 2.0 * r + kClearanceM + 1e-9;
  const double row = d * std::sqrt(3.0) / 2.0 + 1e-9;
  const int rows = static_cast<int>(std::floor((s.y_max_m - s.y_min_m) / row)) + 1;
  for (int j = 0; j < rows; ++j) {
    const double y = s.y_min_m + j * row;
    const double x0 = s.x_min_m + ((j & 1) ? 0.5 * d : 0.0);
    if (x0 > s.x_max_m) continue;
    const int cols = static_cast<int>(std::floor((s.x_max_m - x0) / d)) + 1;
    for (int i = 0; i < cols; ++i) {
      const Vec2 p{x0 + i * d, y};
      if (clear_of_boxes(p, r, boxes) && !site(p)) return;
    }
  }
}

double draw_yaw(const SpawnRegion& s, Rng& rng) {
  const double yaw =
      s.yaw_max_rad > s.yaw_min_rad ? rng.uniform(s.yaw_min_rad, s.yaw_max_rad) : s.yaw_min_rad;
  return wrap_angle(yaw);
}

bool place_at_random(const ArenaSpec& arena, int robots, double r, const std::vector<Box2>& boxes,
                     Rng& rng, std::vector<Pose2>& out) {
  const SpawnRegion& s = arena.spawn;
  for (int i = 0; i < robots; ++i) {
    bool placed = false;
    for (int k = 0; k < kAttemptsPerRobot && !placed; ++k) {
      const Vec2 p{rng.uniform(s.x_min_m, s.x_max_m), rng.uniform(s.y_min_m, s.y_max_m)};
      bool ok = clear_of_boxes(p, r, boxes);
      for (int j = 0; ok && j < i; ++j)
        if (length(out[j].position() - p) < 2.0 * r + kClearanceM) ok = false;
      if (ok) {
        out.push_back({p.x, p.y, draw_yaw(s, rng)});
        placed = true;
      }
    }
    if (!placed) return false;
  }
  return true;
}

std::string too_many(const ArenaSpec& arena, int robots, int capacity) {
  return std::to_string(robots) + " robots do not fit the spawn region of arena '" + arena.name +
         "': at most " + std::to_string(capacity) + " fit without overlap";
}

}  // namespace

int spawn_capacity(const ArenaSpec& arena, double radius_m, int limit) {
  int n = 0;
  for_each_lattice_site(arena, radius_m, static_boxes(arena), [&](Vec2) { return ++n < limit; });
  return n;
}

Problems validate_placement(const ArenaSpec& arena, int robots, double radius_m) {
  const int capacity = spawn_capacity(arena, radius_m, robots);
  if (capacity >= robots) return {};
  return {{"robots", too_many(arena, robots, capacity)}};
}

Result<std::vector<Pose2>> place_robots(const ArenaSpec& arena, int robots, double r,
                                        uint64_t seed) {
  SWARM_ASSERT(robots >= 0 && r > 0.0, "place_robots: robots >= 0 of a radius > 0");
  Result<std::vector<Pose2>> res;
  Rng rng(seed);
  const auto boxes = static_boxes(arena);
  if (place_at_random(arena, robots, r, boxes, rng, res.value)) return res;
  // jammed: a random choice of lattice sites (a partial Fisher-Yates shuffle), random yaws
  std::vector<Vec2> sites;
  for_each_lattice_site(arena, r, boxes, [&](Vec2 p) {
    sites.push_back(p);
    return true;
  });
  res.value.clear();
  if (static_cast<int>(sites.size()) < robots) {
    res.problems.push_back({"robots", too_many(arena, robots, static_cast<int>(sites.size()))});
    return res;
  }
  for (int i = 0; i < robots; ++i) {
    const size_t k = i + static_cast<size_t>(rng.below(sites.size() - i));
    std::swap(sites[i], sites[k]);
    res.value.push_back({sites[i].x, sites[i].y, draw_yaw(arena.spawn, rng)});
  }
  return res;
}

}  // namespace swarm
