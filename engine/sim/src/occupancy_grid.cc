#include "swarm/mapping.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace swarm {

OccupancyGrid make_grid(const ArenaSpec& a, double res) {
  OccupancyGrid g;
  const double t = a.wall_thickness_m;
  g.origin_x_m = a.x_min_m - t;
  g.origin_y_m = a.y_min_m - t;
  g.resolution_m = res;
  g.width = static_cast<int>(std::ceil((a.x_max_m - a.x_min_m + 2 * t) / res - 1e-9));
  g.height = static_cast<int>(std::ceil((a.y_max_m - a.y_min_m + 2 * t) / res - 1e-9));
  g.log_odds.assign(g.size(), 0);
  g.visited.assign(g.size(), 0);
  return g;
}

namespace {
double probability(int16_t l) {
  return 1.0 - 1.0 / (1.0 + std::exp(l / kLogOddsScale));
}
}  // namespace

std::vector<float> probability_map(const OccupancyGrid& g) {
  std::vector<float> p(g.size());
  for (size_t k = 0; k < g.size(); ++k)
    p[k] =
        g.visited[k] && !g.is_occupied(k) ? 0.0f : static_cast<float>(probability(g.log_odds[k]));
  return p;
}

std::vector<uint8_t> ternary_map(const OccupancyGrid& g) {
  std::vector<uint8_t> t(g.size());
  for (size_t k = 0; k < g.size(); ++k) t[k] = g.is_occupied(k) ? 1 : (g.is_known(k) ? 2 : 0);
  return t;
}

std::vector<int8_t> ros_map(const OccupancyGrid& g) {
  // the percent probability_map() and lround give each log-odds value, worked out once (a
  // recording converts a map every simulated second: the exp per cell was most of its cost)
  static const std::array<int8_t, 65536> kPercent = [] {
    std::array<int8_t, 65536> t{};
    for (int l = -32768; l <= 32767; ++l)
      t[static_cast<size_t>(l + 32768)] = static_cast<int8_t>(
          std::lround(100.0 * static_cast<float>(probability(static_cast<int16_t>(l)))));
    return t;
  }();
  std::vector<int8_t> r(g.size());
  const int16_t* lo = g.log_odds.data();
  const uint8_t* seen = g.visited.data();
  SWARM_ASSERT(g.log_odds.size() == g.size() && g.visited.size() == g.size(), "a torn grid");
  // (is_known: log-odds not 0 or visited; is_occupied: log-odds above 0)
  for (size_t k = 0; k < g.size(); ++k)
    r[k] = lo[k] == 0 && !seen[k]  ? int8_t{-1}
           : seen[k] && lo[k] <= 0 ? int8_t{0}
                                   : kPercent[static_cast<size_t>(lo[k] + 32768)];
  return r;
}

std::vector<uint8_t> ground_truth_occupancy(const OccupancyGrid& g, const ArenaSpec& a) {
  std::vector<uint8_t> truth(g.size(), 0);
  for (const Box2& b : static_boxes(a)) {
    const Aabb2 bb = aabb_of(b);
    const int i0 = std::max(0, g.cell_x(bb.min.x)), i1 = std::min(g.width - 1, g.cell_x(bb.max.x));
    const int j0 = std::max(0, g.cell_y(bb.min.y)), j1 = std::min(g.height - 1, g.cell_y(bb.max.y));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
        if (point_box_distance(g.cell_center(i, j), b) <= 0.0) truth[g.index(i, j)] = 1;
  }
  return truth;
}

}  // namespace swarm
