// Shared by the rooms generator's two files (rooms.cc: the grid of rooms; floor_layouts.cc:
// the occlusion-heavy layouts). Not part of the engine's public surface.
#pragma once

#include <cmath>
#include <string>

#include "swarm/arena.h"
#include "swarm/rng.h"

namespace swarm::rooms_detail {

inline double round_to(double v, double step) {
  return std::round(v / step) * step;
}

// A wall along one axis from a to b at `at` (vertical: x = at, y from a to b), with an optional
// door [d0, d1]; pieces overlap their neighbours by half a thickness to seal the corners.
inline void add_wall(ArenaSpec& arena, bool vertical, double at, double a, double b, double d0,
                     double d1, bool door, const std::string& name) {
  const double t = kInnerWallThickness_m;
  auto piece = [&](double from, double to, const char* suffix) {
    if (to - from < 0.01) return;
    const double len = to - from;
    const double mid = 0.5 * (from + to);
    ObstacleSpec o;
    o.name = name + suffix;
    o.center_m = vertical ? Vec2{at, mid} : Vec2{mid, at};
    o.size_m = vertical ? Vec2{t, len} : Vec2{len, t};
    arena.obstacles.push_back(o);
  };
  const double lo = a - 0.5 * t, hi = b + 0.5 * t;
  if (!door) {
    piece(lo, hi, "");
  } else {
    piece(lo, d0, "_a");
    piece(d1, hi, "_b");
  }
}

// A box as both generators draw it: 6-20 cm a side, any rotation, rounded to 1 mm; `r` is the
// radius of the disc around it.
struct BoxShape {
  double w, d, rot, r;
};
inline BoxShape draw_box(Rng& rng) {
  BoxShape b;
  b.w = round_to(rng.uniform(0.06, 0.20), 0.001);
  b.d = round_to(rng.uniform(0.06, 0.20), 0.001);
  b.rot = round_to(rng.uniform(0.0, kPi), 0.001);
  b.r = 0.5 * std::hypot(b.w, b.d);
  return b;
}
inline void add_box(ArenaSpec& a, int& id, Vec2 centre, const BoxShape& b) {
  ObstacleSpec o;
  o.name = "box" + std::to_string(id++);
  o.center_m = centre;
  o.size_m = {b.w, b.d};
  o.rotation_rad = b.rot;
  a.obstacles.push_back(o);
}

// Lays out the floor of `a` (its bounds set) in an occlusion-heavy layout: walls, the spawn
// region, boxes (floor_layouts.cc).
void lay_out(FloorLayout layout, const RoomsParams& p, ArenaSpec& a, Rng& rng);

}  // namespace swarm::rooms_detail
