// Template implementation for mapper.h.
#pragma once

#include <cmath>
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

}  // namespace swarm
