// Planar geometry in the world frame: x, y in metres, yaw in radians counter-clockwise from +x.
//
// The exact 2D queries here are the reference for the IR caster and the R&B line of sight: they
// work on the same boxes and circles that the Bullet world holds.
#pragma once

#include <cmath>
#include <utility>

namespace swarm {

constexpr double kPi = 3.14159265358979323846;

struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  Vec2 operator*(double s) const { return {x * s, y * s}; }
  Vec2& operator+=(Vec2 o) {
    x += o.x;
    y += o.y;
    return *this;
  }
  Vec2& operator-=(Vec2 o) {
    x -= o.x;
    y -= o.y;
    return *this;
  }
  bool operator==(Vec2 o) const { return x == o.x && y == o.y; }
  bool operator!=(Vec2 o) const { return !(*this == o); }
};

inline double dot(Vec2 a, Vec2 b) {
  return a.x * b.x + a.y * b.y;
}
inline double cross(Vec2 a, Vec2 b) {
  return a.x * b.y - a.y * b.x;
}
inline double length(Vec2 v) {
  return std::sqrt(dot(v, v));
}
inline Vec2 rotate(Vec2 v, double c, double s) {
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}

// Wraps an angle to [-pi, pi).
inline double wrap_angle(double a) {
  // the common cases (within one turn) without fmod
  if (a >= -kPi && a < kPi) return a;
  if (a >= kPi && a < 3.0 * kPi) return a - 2.0 * kPi;
  if (a < -kPi && a >= -3.0 * kPi) return a + 2.0 * kPi;
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  return a - kPi;
}

struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;  // counter-clockwise from +x, in [-pi, pi)

  Vec2 position() const { return {x_m, y_m}; }
  bool operator==(const Pose2& o) const {
    return x_m == o.x_m && y_m == o.y_m && yaw_rad == o.yaw_rad;
  }
};

// A rectangle with centre, half extents and rotation (an oriented box seen from above).
struct Box2 {
  Vec2 center;
  Vec2 half_extents;  // > 0
  double yaw_rad = 0.0;
  double cos_yaw = 1.0;  // cached; use make_box() to keep them consistent
  double sin_yaw = 0.0;

  Vec2 to_local(Vec2 p) const {
    const Vec2 d = p - center;
    return {cos_yaw * d.x + sin_yaw * d.y, -sin_yaw * d.x + cos_yaw * d.y};
  }
  Vec2 to_world(Vec2 local) const { return center + rotate(local, cos_yaw, sin_yaw); }
};

inline Box2 make_box(Vec2 center, Vec2 half_extents, double yaw_rad) {
  return Box2{center, half_extents, yaw_rad, std::cos(yaw_rad), std::sin(yaw_rad)};
}

struct Aabb2 {
  Vec2 min;
  Vec2 max;
};

Aabb2 aabb_of(const Box2& box);

// Distance along a ray (unit direction) to the first boundary point of a circle, or a negative
// value when there is none within [0, max_t]. A ray starting inside the circle hits at 0.
inline double ray_circle(Vec2 origin, Vec2 dir, double max_t, Vec2 center, double radius) {
  const Vec2 oc = origin - center;
  const double c = dot(oc, oc) - radius * radius;
  if (c <= 0.0) return 0.0;  // starts inside or on the circle
  const double b = dot(dir, oc);
  if (b >= 0.0) return -1.0;  // pointing away
  const double disc = b * b - c;
  if (disc < 0.0) return -1.0;
  // c / (-b + sqrt(disc)) is the cancellation-free form of the near root -b - sqrt(disc)
  const double t = c / (-b + std::sqrt(disc));
  return t <= max_t ? t : -1.0;
}

// Clips [t_enter, t_exit] to the parameters where o + t d lies in [-h, h] along one axis; false
// when nothing is left.
inline bool clip_slab(double o, double d, double h, double& t_enter, double& t_exit) {
  if (d == 0.0) return o >= -h && o <= h;
  const double inv = 1.0 / d;
  double t0 = (-h - o) * inv;
  double t1 = (h - o) * inv;
  if (t0 > t1) std::swap(t0, t1);
  if (t0 > t_enter) t_enter = t0;
  if (t1 < t_exit) t_exit = t1;
  return t_enter <= t_exit;
}

// Slab test of the ray lo + t ld, t in [0, max_t], against the box [-h, h] in its own frame:
// the entry parameter, or -1 when the ray misses.
inline double slab_entry(Vec2 lo, Vec2 ld, double max_t, Vec2 h) {
  double t_enter = 0.0;
  double t_exit = max_t;
  if (!clip_slab(lo.x, ld.x, h.x, t_enter, t_exit)) return -1.0;
  if (!clip_slab(lo.y, ld.y, h.y, t_enter, t_exit)) return -1.0;
  return t_enter;
}

// Same for a box. A ray starting inside the box hits at 0.
inline double ray_box(Vec2 origin, Vec2 dir, double max_t, const Box2& box) {
  const Vec2 lo = box.to_local(origin);
  const Vec2 ld{box.cos_yaw * dir.x + box.sin_yaw * dir.y,
                -box.sin_yaw * dir.x + box.cos_yaw * dir.y};
  return slab_entry(lo, ld, max_t, box.half_extents);
}

// True when the segment a-b intersects the (closed) box.
inline bool segment_hits_box(Vec2 a, Vec2 b, const Box2& box) {
  const Vec2 la = box.to_local(a);
  const Vec2 lb = box.to_local(b);
  return slab_entry(la, lb - la, 1.0, box.half_extents) >= 0.0;
}

// Signed distance from a point to the box boundary: negative inside.
inline double point_box_distance(Vec2 p, const Box2& box) {
  const Vec2 l = box.to_local(p);
  const double dx = std::abs(l.x) - box.half_extents.x;
  const double dy = std::abs(l.y) - box.half_extents.y;
  const double ox = dx > 0.0 ? dx : 0.0;
  const double oy = dy > 0.0 ? dy : 0.0;
  const double inside = dx > dy ? dx : dy;
  return std::sqrt(ox * ox + oy * oy) + (inside < 0.0 ? inside : 0.0);
}

// The largest q with sqrt(q) <= r (r >= 0): since sqrt is correctly rounded, hence monotone,
// "q <= max_square_within(r)" decides "sqrt(q) <= r" exactly, without the square root.
double max_square_within(double r);

// point_box_distance(p, box) <= r, exactly, given q_max = max_square_within(r) and r >= 0: the
// candidate tests of the IR rays and the contact pre-test, without a square root per box.
inline bool point_box_within(Vec2 p, const Box2& box, double r, double q_max) {
  const Vec2 l = box.to_local(p);
  const double dx = std::abs(l.x) - box.half_extents.x;
  const double dy = std::abs(l.y) - box.half_extents.y;
  const double ox = dx > 0.0 ? dx : 0.0;
  const double oy = dy > 0.0 ? dy : 0.0;
  const double q = ox * ox + oy * oy;
  if (q > 0.0) return q <= q_max;  // outside: the distance is sqrt(q)
  // on or inside the box (or a NaN): the distance is sqrt(q) plus the negative depth
  const double inside = dx > dy ? dx : dy;
  return std::sqrt(q) + (inside < 0.0 ? inside : 0.0) <= r;
}

// True when the circle overlaps the box (touching counts as overlap when clearance_m > 0).
inline bool circle_overlaps_box(Vec2 c, double r, const Box2& box, double clearance_m = 0.0) {
  return point_box_distance(c, box) < r + clearance_m;
}

}  // namespace swarm
