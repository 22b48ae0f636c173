// The pure part of map rendering: an occupancy grid (ROS convention) to one RGBA texel per cell,
// and the geometry that maps world metres to image pixels with the arena's aspect ratio kept.
#pragma once

#include <cstdint>
#include <vector>

#include "render/image.h"
#include "swarm/geometry.h"

namespace swarm::render {

// Cell colours: unknown (-1) grey 160; occupancy p in 0..100 from white (free) to black, so
// probabilities show as shades. Row 0 of the image is the grid's highest row (y up on screen).
constexpr uint8_t kUnknownGrey = 160;
uint8_t occupancy_grey(int8_t cell);
Image grid_to_rgba(int width, int height, const std::vector<int8_t>& cells);

// Where the world rectangle [x0, x1] x [y0, y1] lands in an image of at most `long_side_px` on
// its long side, aspect ratio kept.
struct Viewport {
  double x0 = 0, y0 = 0, x1 = 1, y1 = 1;  // world metres
  int width_px = 1, height_px = 1;
  double px_per_m = 1;
  // world -> pixel (x right, y down, pixel centres at +0.5)
  Vec2 to_px(Vec2 w) const { return {(w.x - x0) * px_per_m, (y1 - w.y) * px_per_m}; }
};
Viewport fit_viewport(double x0, double y0, double x1, double y1, int long_side_px);

// A "nice" scale bar length (1, 2 or 5 x 10^k metres) of at most max_m.
double scale_bar_length(double max_m);

}  // namespace swarm::render
