#include "render/map_raster.h"

#include <algorithm>
#include <cmath>

namespace swarm::render {

uint8_t occupancy_grey(int8_t cell) {
  if (cell < 0) return kUnknownGrey;
  const int p = std::min<int>(cell, 100);
  return static_cast<uint8_t>(255 - (p * 255 + 50) / 100);
}

Image grid_to_rgba(int width, int height, const std::vector<int8_t>& cells) {
  Image img;
  img.width = width;
  img.height = height;
  img.rgba.assign(static_cast<size_t>(width) * height * 4, 255);
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) {
      const uint8_t g = occupancy_grey(cells[static_cast<size_t>(j) * width + i]);
      uint8_t* p = img.pixel(i, height - 1 - j);
      p[0] = p[1] = p[2] = g;
    }
  return img;
}

Viewport fit_viewport(double x0, double y0, double x1, double y1, int long_side_px) {
  Viewport v;
  v.x0 = x0, v.y0 = y0, v.x1 = x1, v.y1 = y1;
  const double w = x1 - x0, h = y1 - y0;
  v.px_per_m = long_side_px / std::max(w, h);
  v.width_px = std::max(1, static_cast<int>(std::lround(w * v.px_per_m)));
  v.height_px = std::max(1, static_cast<int>(std::lround(h * v.px_per_m)));
  return v;
}

double scale_bar_length(double max_m) {
  if (!(max_m > 0)) return 0;
  const double p = std::pow(10.0, std::floor(std::log10(max_m)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * p <= max_m) return m * p;
  return p;
}

}  // namespace swarm::render
