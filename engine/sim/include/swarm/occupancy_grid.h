// The swarm's shared map: an occupancy grid in log-odds, in world coordinates with an explicit
// resolution and origin. Cell (i, j) covers x in [origin_x + i res, origin_x + (i+1) res) and
// likewise in y; cells are stored row-major with i (x) fastest, as nav_msgs/OccupancyGrid does.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "swarm/arena.h"
#include "swarm/assert.h"
#include "swarm/geometry.h"

namespace swarm {

// Log-odds are stored as integers in thousandths: exact, deterministic arithmetic and half the
// memory of floats (the grid of a 1.2 x 2 m arena at 1 cm then fits in 50 KB).
constexpr double kLogOddsScale = 1000.0;

struct OccupancyGrid {
  double origin_x_m = 0.0;  // world position of the corner of cell (0, 0)
  double origin_y_m = 0.0;
  double resolution_m = 0.01;
  int width = 0;                  // cells along x
  int height = 0;                 // cells along y
  std::vector<int16_t> log_odds;  // x 1/1000; 0 = unknown, > 0 occupied, < 0 free
  std::vector<uint8_t> visited;   // 1 where a robot's footprint has been

  int index(int i, int j) const {
    SWARM_ASSERT(contains(i, j), "a cell outside the grid");
    return j * width + i;
  }
  bool contains(int i, int j) const { return i >= 0 && j >= 0 && i < width && j < height; }
  // the cell containing a world point (may be outside the grid)
  int cell_x(double x) const {
    return static_cast<int>(std::floor((x - origin_x_m) / resolution_m));
  }
  int cell_y(double y) const {
    return static_cast<int>(std::floor((y - origin_y_m) / resolution_m));
  }
  Vec2 cell_center(int i, int j) const {
    return {origin_x_m + (i + 0.5) * resolution_m, origin_y_m + (j + 0.5) * resolution_m};
  }
  size_t size() const { return static_cast<size_t>(width) * height; }

  bool is_known(size_t k) const {
    SWARM_ASSERT(k < log_odds.size() && k < visited.size(), "a cell index outside the grid");
    return log_odds[k] != 0 || visited[k] != 0;
  }
  bool is_occupied(size_t k) const {
    SWARM_ASSERT(k < log_odds.size(), "a cell index outside the grid");
    return log_odds[k] > 0;
  }
  bool is_free(size_t k) const { return !is_occupied(k) && is_known(k); }
};

// A grid covering the arena and its walls, all cells unknown.
OccupancyGrid make_grid(const ArenaSpec& arena, double resolution_m);

// Exports.
// Occupancy probability 1 - 1 / (1 + e^l); 0.5 for unknown cells, 0 for visited free cells.
std::vector<float> probability_map(const OccupancyGrid& grid);
// The report's ternary form: 0 unexplored, 1 occupied, 2 explored free (visited or seen free).
std::vector<uint8_t> ternary_map(const OccupancyGrid& grid);
// The ROS convention (nav_msgs/OccupancyGrid): -1 unknown, else round(100 p) in 0..100.
std::vector<int8_t> ros_map(const OccupancyGrid& grid);

// Ground truth of the arena on the grid's cells: 1 where a cell's centre lies in a wall or an
// obstacle, else 0.
std::vector<uint8_t> ground_truth_occupancy(const OccupancyGrid& grid, const ArenaSpec& arena);

}  // namespace swarm
