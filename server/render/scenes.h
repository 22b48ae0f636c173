// What the off-screen renderer draws: plain value types, no GL.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "swarm/arena.h"
#include "swarm/geometry.h"

namespace swarm::render {

constexpr int kMinImagePx = 16;
constexpr int kMaxImagePx = 4096;

// A shared map with what happened on it.
struct MapScene {
  int width = 0, height = 0;  // cells
  double resolution_m = 0.01;
  Vec2 origin_m;              // corner of cell (0, 0)
  std::vector<int8_t> cells;  // ROS convention, row-major, x fastest
  bool has_arena = false;     // the true walls and obstacles, for the overlay
  ArenaSpec arena;
  std::vector<std::vector<Vec2>> trajectories;  // per robot, in order
  std::vector<Pose2> final_poses;
  double robot_radius_m = 0.037;
};

struct MapImageOptions {
  int long_side_px = 512;  // the other side follows the map's aspect ratio
  bool overlay = true;     // the arena's true walls and obstacles
  bool trajectories = true;
  bool scale_bar = true;
};

// An arena in perspective with e-pucks at given poses.
struct ArenaScene {
  ArenaSpec arena;
  std::vector<Pose2> robots;
  double robot_radius_m = 0.037;
  double robot_height_m = 0.05;
};

struct ArenaImageOptions {
  int width_px = 800, height_px = 600;
  int supersample = 2;  // rendered this many times larger, then averaged down (anti-aliasing)
};

struct PlotSeries {
  std::string name;
  std::array<uint8_t, 3> colour{0, 0, 0};
  std::vector<double> y;  // one value per generation
  std::vector<double> x;  // the generations of y (empty: 0, 1, 2, ...): a sparse series
};

struct PlotOptions {
  int width_px = 800, height_px = 450;
};

// A chart of series over x: lines (with an optional band from lo to hi), dots (one per point,
// e.g. a run), or markers (one large square per point, e.g. a mean). Axes span the data unless
// a range is given (lo < hi).
struct ChartSeries {
  enum class Style { kLine, kDots, kMarker };
  std::string name;  // "": not in the legend
  std::array<uint8_t, 3> colour{0, 0, 0};
  Style style = Style::kLine;
  std::vector<double> x, y;
  std::vector<double> lo, hi;  // kLine: a band under the line (empty: none; else as long as x)
};
struct Chart {
  std::string x_label, y_label;
  std::vector<ChartSeries> series;
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;  // lo < hi: fixed; else the data's
  bool integer_x = false;                         // ticks on whole numbers (generations)
};

// A grid of values over two axes (a MAP-Elites archive: quality over two descriptors), coloured
// on a scale from v_lo to v_hi (viridis), empty cells (NaN) left white; `marked` cells are
// outlined (e.g. a Pareto front).
struct Heatmap {
  std::string x_label, y_label, value_label;
  int columns = 1, rows = 1;  // bins along x and y
  double x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
  std::vector<double> values;  // columns x rows, column-major: values[x * rows + y]
  double v_lo = 0, v_hi = 0;   // lo < hi: fixed; else the values'
  std::vector<int> marked;     // indices into values
};

// The colour of robot i's trajectory and pose (distinct for the first ten, then repeating).
std::array<uint8_t, 3> robot_colour(int i);

}  // namespace swarm::render
