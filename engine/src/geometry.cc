#include "swarm/geometry.h"

#include <algorithm>
#include <limits>

namespace swarm {

Aabb2 aabb_of(const Box2& box) {
  const double ex = std::abs(box.cos_yaw) * box.half_extents.x + std::abs(box.sin_yaw) * box.half_extents.y;
  const double ey = std::abs(box.sin_yaw) * box.half_extents.x + std::abs(box.cos_yaw) * box.half_extents.y;
  return {{box.center.x - ex, box.center.y - ey}, {box.center.x + ex, box.center.y + ey}};
}

double ray_circle(Vec2 origin, Vec2 dir, double max_t, Vec2 center, double radius) {
  const Vec2 oc = origin - center;
  const double c = dot(oc, oc) - radius * radius;
  if (c <= 0.0) return 0.0;  // starts inside or on the circle
  const double b = dot(dir, oc);
  if (b >= 0.0) return -1.0;  // pointing away
  const double disc = b * b - c;
  if (disc < 0.0) return -1.0;
  // c / (-b + sqrt) is the stable form of -b - sqrt(disc) for the near root
  const double t = c / (-b + std::sqrt(disc));
  return t <= max_t ? t : -1.0;
}

namespace {

// Slab test in the box frame; returns the entry parameter in [0, max_t] or -1.
double slab_entry(Vec2 lo, Vec2 ld, double max_t, Vec2 h) {
  double t_enter = 0.0;
  double t_exit = max_t;
  const double o[2] = {lo.x, lo.y};
  const double d[2] = {ld.x, ld.y};
  const double e[2] = {h.x, h.y};
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (o[k] < -e[k] || o[k] > e[k]) return -1.0;
      continue;
    }
    const double inv = 1.0 / d[k];
    double t0 = (-e[k] - o[k]) * inv;
    double t1 = (e[k] - o[k]) * inv;
    if (t0 > t1) std::swap(t0, t1);
    t_enter = std::max(t_enter, t0);
    t_exit = std::min(t_exit, t1);
    if (t_enter > t_exit) return -1.0;
  }
  return t_enter;
}

}  // namespace

double ray_box(Vec2 origin, Vec2 dir, double max_t, const Box2& box) {
  const Vec2 lo = box.to_local(origin);
  const Vec2 ld{box.cos_yaw * dir.x + box.sin_yaw * dir.y, -box.sin_yaw * dir.x + box.cos_yaw * dir.y};
  return slab_entry(lo, ld, max_t, box.half_extents);
}

bool segment_hits_box(Vec2 a, Vec2 b, const Box2& box) {
  const Vec2 la = box.to_local(a);
  const Vec2 lb = box.to_local(b);
  return slab_entry(la, lb - la, 1.0, box.half_extents) >= 0.0;
}

double point_box_distance(Vec2 p, const Box2& box) {
  const Vec2 l = box.to_local(p);
  const double dx = std::abs(l.x) - box.half_extents.x;
  const double dy = std::abs(l.y) - box.half_extents.y;
  const double outside = std::hypot(std::max(dx, 0.0), std::max(dy, 0.0));
  const double inside = std::min(std::max(dx, dy), 0.0);
  return outside + inside;
}

}  // namespace swarm
