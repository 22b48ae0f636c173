// The rooms generator's occlusion-heavy layouts (arena.h). Each is drawn in a frame (u, v) with
// u along the floor's longer side, then mapped to (x, y).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "rooms_internal.h"

namespace swarm::rooms_detail {

namespace {

constexpr double kWallMargin_m = 0.06;  // the spawn region to the walls around it
constexpr double kSpawnAcross_m = 0.35;
constexpr double kSpawnAlong_m = 0.45;
constexpr double kMinChannel_m = 0.55;  // between parallel walls, and a room's side
constexpr int kBoxAttempts = 40;

struct Frame {
  bool swap = false;  // u is y (the floor is deeper than wide)
  double u0, u1, v0, v1;
  ArenaSpec& a;
  // a wall across the floor at u = at from v = from to v = to, with an optional door
  void cross(double at, double from, double to, double d0, double d1, bool door,
             const std::string& name) const {
    add_wall(a, !swap, at, from, to, d0, d1, door, name);
  }
  // a wall along the floor at v = at from u = from to u = to
  void along(double at, double from, double to, double d0, double d1, bool door,
             const std::string& name) const {
    add_wall(a, swap, at, from, to, d0, d1, door, name);
  }
  Vec2 xy(double u, double v) const { return swap ? Vec2{v, u} : Vec2{u, v}; }
  void spawn(double ua, double ub, double va, double vb) const {
    const Vec2 p = xy(ua, va), q = xy(ub, vb);
    a.spawn.x_min_m = round_to(std::min(p.x, q.x), 0.001);
    a.spawn.x_max_m = round_to(std::max(p.x, q.x), 0.001);
    a.spawn.y_min_m = round_to(std::min(p.y, q.y), 0.001);
    a.spawn.y_max_m = round_to(std::max(p.y, q.y), 0.001);
  }
  void block(double ua, double ub, double va, double vb, const std::string& name) const {
    const Vec2 p = xy(ua, va), q = xy(ub, vb);
    ObstacleSpec o;
    o.name = name;
    o.center_m = {0.5 * (p.x + q.x), 0.5 * (p.y + q.y)};
    o.size_m = {std::abs(q.x - p.x), std::abs(q.y - p.y)};
    a.obstacles.push_back(o);
  }
};

double door_width(const RoomsParams& p, Rng& rng) {
  return round_to(rng.uniform(p.door_min_m, p.door_max_m), 0.001);
}

// A door of width w somewhere in [from, to], away from the ends.
double door_start(double from, double to, double w, Rng& rng) {
  return round_to(rng.uniform(from + 0.06, std::max(from + 0.06, to - 0.06 - w)), 0.001);
}

// A spawn patch kSpawnAlong_m x kSpawnAcross_m (or less) at a random place in the rectangle
// [ua, ub] x [va, vb], kWallMargin_m from the walls around it.
void spawn_in(const Frame& f, double ua, double ub, double va, double vb, Rng& rng) {
  ua += kWallMargin_m;
  ub -= kWallMargin_m;
  va += kWallMargin_m;
  vb -= kWallMargin_m;
  // the patch's longer side goes along the rectangle's longer side
  const bool wide = ub - ua >= vb - va;
  const double du = std::min(ub - ua, wide ? kSpawnAlong_m : kSpawnAcross_m);
  const double dv = std::min(vb - va, wide ? kSpawnAcross_m : kSpawnAlong_m);
  const double su = rng.uniform(ua, ub - du), sv = rng.uniform(va, vb - dv);
  f.spawn(su, su + du, sv, sv + dv);
}

void long_walls(const Frame& f, const RoomsParams& p, Rng& rng, std::string& what) {
  const double len = f.u1 - f.u0, depth = f.v1 - f.v0;
  const int most = std::clamp(static_cast<int>(len / kMinChannel_m) - 1, 1, 4);
  const int n = 1 + static_cast<int>(rng.below(most));
  const double part = len / (n + 1);
  const double jitter = std::min(0.05, 0.5 * (part - kMinChannel_m));
  bool open_high = rng.bernoulli(0.5);
  std::vector<double> at{f.u0};
  for (int k = 0; k < n; ++k) {
    const double u = round_to(f.u0 + (k + 1) * part + rng.uniform(-jitter, jitter), 0.01);
    const double gap = std::max(door_width(p, rng), 0.2);
    if (open_high)
      f.cross(u, f.v0, f.v1 - gap, 0, 0, false, "long_wall" + std::to_string(k));
    else
      f.cross(u, f.v0 + gap, f.v1, 0, 0, false, "long_wall" + std::to_string(k));
    open_high = !open_high;
    at.push_back(u);
  }
  at.push_back(f.u1);
  const int channel = rng.bernoulli(0.5) ? 0 : n;
  spawn_in(f, at[channel], at[channel + 1], f.v0, f.v0 + depth, rng);
  what = n == 1 ? "1 long wall open at one end"
                : std::to_string(n) + " long walls open at alternate ends";
}

void corridors(const Frame& f, const RoomsParams& p, Rng& rng, std::string& what) {
  const double len = f.u1 - f.u0, depth = f.v1 - f.v0;
  double c = rng.uniform(0.35, 0.5);
  const bool two_sided = depth >= c + 2 * kMinChannel_m;
  if (!two_sided) c = std::min(c, depth - kMinChannel_m);
  const double vc =
      two_sided ? rng.uniform(f.v0 + kMinChannel_m + 0.5 * c, f.v1 - kMinChannel_m - 0.5 * c)
                : (rng.bernoulli(0.5) ? f.v0 + 0.5 * c : f.v1 - 0.5 * c);
  const double lo = round_to(vc - 0.5 * c, 0.01), hi = round_to(vc + 0.5 * c, 0.01);
  const int rooms = 1 + static_cast<int>(rng.below(std::clamp(static_cast<int>(len / 0.6), 1, 5)));
  std::vector<double> e{f.u0};
  for (int k = 1; k < rooms; ++k)
    e.push_back(round_to(f.u0 + k * len / rooms + rng.uniform(-0.04, 0.04), 0.01));
  e.push_back(f.u1);
  // the rooms beside the corridor: one side or both, each with one door onto it
  struct Side {
    double edge, outer;
  };
  std::vector<Side> sides;
  if (lo - f.v0 > 0.1) sides.push_back({lo, f.v0});
  if (f.v1 - hi > 0.1) sides.push_back({hi, f.v1});
  int s_id = 0;
  for (const Side& s : sides) {
    for (int k = 0; k < rooms; ++k) {
      const double w = door_width(p, rng);
      const double d0 = door_start(e[k], e[k + 1], w, rng);
      f.along(s.edge, e[k], e[k + 1], d0, d0 + w, true,
              "corridor" + std::to_string(s_id) + "_" + std::to_string(k));
      if (k > 0)
        f.cross(e[k], std::min(s.edge, s.outer), std::max(s.edge, s.outer), 0, 0, false,
                "room_wall" + std::to_string(s_id) + "_" + std::to_string(k));
    }
    ++s_id;
  }
  // the swarm starts in one of the rooms
  const Side& s = sides[rng.below(sides.size())];
  const int k = static_cast<int>(rng.below(rooms));
  spawn_in(f, e[k], e[k + 1], std::min(s.edge, s.outer), std::max(s.edge, s.outer), rng);
  what = "a corridor with " + std::to_string(rooms) + (rooms == 1 ? " room" : " rooms") + " on " +
         (sides.size() == 2 ? "both sides" : "one side");
}

void l_shape(const Frame& f, const RoomsParams& p, Rng& rng, std::string& what) {
  const double len = f.u1 - f.u0, depth = f.v1 - f.v0;
  const double cu = round_to(rng.uniform(0.35, 0.55) * len, 0.01);
  const double cv = round_to(rng.uniform(0.35, 0.55) * depth, 0.01);
  const bool high_u = rng.bernoulli(0.5), high_v = rng.bernoulli(0.5);
  const double bu0 = high_u ? f.u1 - cu : f.u0, bu1 = bu0 + cu;
  const double bv0 = high_v ? f.v1 - cv : f.v0, bv1 = bv0 + cv;
  f.block(bu0, bu1, bv0, bv1, "l_block");
  what = "an L-shaped floor";
  // the leg along u (beside the block in v) may be cut by a wall with a door
  const double lv0 = high_v ? f.v0 : bv1, lv1 = high_v ? bv0 : f.v1;
  if (rng.bernoulli(0.5) && cu > 0.3) {
    const double at = round_to(rng.uniform(bu0 + 0.1, bu1 - 0.1), 0.01);
    const double w = door_width(p, rng);
    const double d0 = door_start(lv0, lv1, w, rng);
    f.cross(at, lv0, lv1, d0, d0 + w, true, "leg_wall");
    what += " with a door across one leg";
  }
  // the swarm starts in the corner opposite the block
  const double su0 = high_u ? f.u0 : bu1, su1 = high_u ? bu0 : f.u1;
  spawn_in(f, su0, su1, lv0, lv1, rng);
}

void divided(const Frame& f, const RoomsParams& p, Rng& rng, std::string& what) {
  const double len = f.u1 - f.u0;
  const double at = round_to(f.u0 + rng.uniform(0.35, 0.65) * len, 0.01);
  const double w = door_width(p, rng);
  const double d0 = door_start(f.v0, f.v1, w, rng);
  f.cross(at, f.v0, f.v1, d0, d0 + w, true, "divide");
  if (rng.bernoulli(0.5))
    spawn_in(f, f.u0, at, f.v0, f.v1, rng);
  else
    spawn_in(f, at, f.u1, f.v0, f.v1, rng);
  what = "a floor divided by one wall with one door";
}

// A hall of square pillars on a regular grid, none within kBoxClearance_m of a wall or the spawn
// patch (in a corner region of the floor).
void pillars(const Frame& f, Rng& rng, std::string& what) {
  spawn_in(f, f.u0, f.u0 + 0.6 * (f.u1 - f.u0), f.v0, f.v1, rng);
  const double pitch = round_to(rng.uniform(0.40, 0.50), 0.01);
  const double side = round_to(rng.uniform(0.10, 0.14), 0.005);
  const SpawnRegion& s = f.a.spawn;
  const Box2 spawn = make_box({0.5 * (s.x_min_m + s.x_max_m), 0.5 * (s.y_min_m + s.y_max_m)},
                              {0.5 * (s.x_max_m - s.x_min_m), 0.5 * (s.y_max_m - s.y_min_m)}, 0.0);
  const double margin = kBoxClearance_m + side;
  const double u_start = f.u0 + rng.uniform(margin, margin + pitch / 2);
  const double v_start = f.v0 + rng.uniform(margin, margin + pitch / 2);
  int n = 0;
  for (double u = u_start; u < f.u1 - margin; u += pitch)
    for (double v = v_start; v < f.v1 - margin; v += pitch) {
      const Vec2 c = f.xy(u, v);
      if (circle_overlaps_box(c, kBoxClearance_m + side, spawn)) continue;
      f.block(u - side / 2, u + side / 2, v - side / 2, v + side / 2,
              "pillar" + std::to_string(n++));
    }
  what = "a hall of " + std::to_string(n) + " pillars";
}

// Boxes anywhere kBoxClearance_m clear of every wall, obstacle, box and the spawn region (so
// no box closes a passage).
void place_boxes(ArenaSpec& a, Rng& rng, int n) {
  std::vector<Box2> solid = static_boxes(a);
  const SpawnRegion& s = a.spawn;
  solid.push_back(make_box({0.5 * (s.x_min_m + s.x_max_m), 0.5 * (s.y_min_m + s.y_max_m)},
                           {0.5 * (s.x_max_m - s.x_min_m), 0.5 * (s.y_max_m - s.y_min_m)}, 0.0));
  struct Disc {
    Vec2 c;
    double r;
  };
  std::vector<Disc> placed;
  int id = 0;
  for (int b = 0; b < n; ++b)
    for (int attempt = 0; attempt < kBoxAttempts; ++attempt) {
      const BoxShape box = draw_box(rng);
      const double rb = box.r;
      const double m = rb + kBoxClearance_m;
      if (a.x_max_m - a.x_min_m <= 2 * m || a.y_max_m - a.y_min_m <= 2 * m) break;
      const Vec2 c{round_to(rng.uniform(a.x_min_m + m, a.x_max_m - m), 0.001),
                   round_to(rng.uniform(a.y_min_m + m, a.y_max_m - m), 0.001)};
      bool ok = true;
      for (const Box2& q : solid) ok = ok && !circle_overlaps_box(c, m, q);
      for (const Disc& q : placed)
        ok = ok && std::hypot(c.x - q.c.x, c.y - q.c.y) > rb + q.r + kBoxClearance_m;
      if (!ok) continue;
      placed.push_back({c, rb});
      add_box(a, id, c, box);
      break;
    }
}

}  // namespace

void lay_out(FloorLayout layout, const RoomsParams& p, ArenaSpec& a, Rng& rng) {
  const bool swap = a.y_max_m - a.y_min_m > a.x_max_m - a.x_min_m;
  Frame f{swap,
          swap ? a.y_min_m : a.x_min_m,
          swap ? a.y_max_m : a.x_max_m,
          swap ? a.x_min_m : a.y_min_m,
          swap ? a.x_max_m : a.y_max_m,
          a};
  std::string what;
  switch (layout) {
    case FloorLayout::kLongWalls:
      long_walls(f, p, rng, what);
      break;
    case FloorLayout::kCorridors:
      corridors(f, p, rng, what);
      break;
    case FloorLayout::kLShape:
      l_shape(f, p, rng, what);
      break;
    case FloorLayout::kDivided:
    case FloorLayout::kGrid:  // (the grid is rooms.cc's own)
      divided(f, p, rng, what);
      break;
    case FloorLayout::kCluttered:
      spawn_in(f, f.u0, f.u1, f.v0, f.v1, rng);
      what = "a cluttered floor";
      break;
    case FloorLayout::kPillars:
      pillars(f, rng, what);
      break;
  }
  int n = 2 * (p.boxes_min + static_cast<int>(rng.below(p.boxes_max - p.boxes_min + 1)));
  // (furniture: about one box per 0.15 m2, whatever the entry's boxes say)
  if (layout == FloorLayout::kCluttered)
    n = std::clamp(static_cast<int>((f.u1 - f.u0) * (f.v1 - f.v0) / 0.15), 6, 60);
  place_boxes(a, rng, n);
  a.description = what + ", and boxes.";
}

}  // namespace swarm::rooms_detail
