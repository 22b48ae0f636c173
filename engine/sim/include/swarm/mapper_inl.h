// Template implementation for mapper.h.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>

namespace swarm {

template <class F>
void for_each_cell_on_segment(const OccupancyGrid& g, Vec2 a, Vec2 b, F&& f) {
  int i = g.cell_x(a.x), j = g.cell_y(a.y);
  const int i_end = g.cell_x(b.x), j_end = g.cell_y(b.y);
  const Vec2 d = b - a;
  const int step_i = d.x > 0 ? 1 : -1;
  const int step_j = d.y > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  // parameter t in [0, 1] along the segment at which the next x / y cell boundary is crossed
  const double next_x = g.origin_x_m + (i + (step_i > 0 ? 1 : 0)) * g.resolution_m;
  const double next_y = g.origin_y_m + (j + (step_j > 0 ? 1 : 0)) * g.resolution_m;
  double t_max_x = d.x != 0.0 ? (next_x - a.x) / d.x : inf;
  double t_max_y = d.y != 0.0 ? (next_y - a.y) / d.y : inf;
  const double t_delta_x = d.x != 0.0 ? g.resolution_m / std::abs(d.x) : inf;
  const double t_delta_y = d.y != 0.0 ? g.resolution_m / std::abs(d.y) : inf;
  // a segment crosses at most |di| + |dj| boundaries; the bound also guards against rounding
  const int max_cells = std::abs(i_end - i) + std::abs(j_end - j) + 1;
  // steps left on each axis: rounding can then never walk past the end cell
  int left_x = std::abs(i_end - i), left_y = std::abs(j_end - j);
  for (int n = 0; n < max_cells; ++n) {
    if (g.contains(i, j)) f(i, j);
    if (left_x == 0 && left_y == 0) return;
    if (left_x > 0 && (left_y == 0 || t_max_x < t_max_y)) {
      i += step_i;
      t_max_x += t_delta_x;
      --left_x;
    } else {
      j += step_j;
      t_max_y += t_delta_y;
      --left_y;
    }
  }
}

template <class F>
int64_t fast_cell_walk(double fx, double fy, double tx, double ty, int width, F&& f) {
  const int i = static_cast<int>(fx), j = static_cast<int>(fy);
  const int ie = static_cast<int>(tx), je = static_cast<int>(ty);
  const double dx = tx - fx, dy = ty - fy;
  // the directions are as random as the headings: arithmetic, not branches
  const int px = dx > 0, py = dy > 0;
  const int si = 2 * px - 1, sj = 2 * py - 1;
  // parameters beyond the segment's end (t > 1) all act alike: cap them so they fit
  constexpr double kOne = 1099511627776.0;  // 2^40
  constexpr double kCap = 4.0;
  auto fixed = [&](double t) { return static_cast<int64_t>(std::min(t, kCap) * kOne); };
  const double ax = std::abs(dx), ay = std::abs(dy);
  const double rx = fx - i, ry = fy - j;  // position within the first cell, [0, 1)
  // distance to the first boundary ahead: 1 - r going up, r going down
  const double bx = px ? 1.0 - rx : rx, by = py ? 1.0 - ry : ry;
  int64_t t_x = fixed(ax > 0 ? bx / ax : kCap);
  int64_t t_y = fixed(ay > 0 ? by / ay : kCap);
  const int64_t d_x = fixed(ax > 0 ? 1.0 / ax : kCap), d_y = fixed(ay > 0 ? 1.0 / ay : kCap);
  const int64_t step_x = si, step_y = static_cast<int64_t>(sj) * width;
  const int n = std::abs(ie - i) + std::abs(je - j);
  int64_t at = 0;
  for (int k = n; k > 0; --k) {
    f(at);
    const int64_t x_next = -static_cast<int64_t>(t_x < t_y);  // all ones when x steps next
    at += (step_x & x_next) | (step_y & ~x_next);
    t_x += d_x & x_next;
    t_y += d_y & ~x_next;
  }
  return at;
}

}  // namespace swarm
