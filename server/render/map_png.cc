#include "render/map_png.h"

#include <png.h>

#include <cstdio>
#include <memory>

namespace swarm::render {

namespace {

// Scales a width x height cell colouring up by `scale` into RGB pixels, north up: the top row
// is the grid's highest y, as every other picture of swarmmap draws it.
template <class Colour>
std::vector<uint8_t> paint(int width, int height, int scale, Colour&& colour) {
  const int w = width * scale, h = height * scale;
  std::vector<uint8_t> rgb(static_cast<size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      colour(x / scale, height - 1 - y / scale, &rgb[(static_cast<size_t>(y) * w + x) * 3]);
  return rgb;
}

}  // namespace

bool write_rgb_png(int w, int h, const std::vector<uint8_t>& rgb, const std::string& path,
                   std::string* error) {
  if (w <= 0 || h <= 0 || rgb.size() != static_cast<size_t>(w) * h * 3) {
    if (error) *error = "png: bad image size";
    return false;
  }
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!f) {
    if (error) *error = "cannot open " + path;
    return false;
  }
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    if (error) *error = "libpng: out of memory";
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    if (error) *error = "libpng: cannot write " + path;
    return false;
  }
  png_init_io(png, f.get());
  png_set_IHDR(png, info, w, h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < h; ++y)
    png_write_row(png, const_cast<png_bytep>(&rgb[static_cast<size_t>(y) * w * 3]));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

bool write_map_png(const OccupancyGrid& g, const std::string& path, std::string* error, int scale) {
  if (scale < 1) scale = 1;
  const auto rgb = paint(g.width, g.height, scale, [&](int i, int j, uint8_t* c) {
    const size_t k = g.index(i, j);
    if (g.is_occupied(k)) {
      c[0] = c[1] = c[2] = 0;
    } else if (g.visited[k]) {
      c[0] = 190, c[1] = 215, c[2] = 255;
    } else if (g.is_known(k)) {
      c[0] = c[1] = c[2] = 255;
    } else {
      c[0] = c[1] = c[2] = 150;
    }
  });
  return write_rgb_png(g.width * scale, g.height * scale, rgb, path, error);
}

bool write_ros_map_png(int width, int height, const std::vector<int8_t>& cells,
                       const std::string& path, std::string* error, int scale) {
  if (scale < 1) scale = 1;
  if (width <= 0 || height <= 0 || cells.size() != static_cast<size_t>(width) * height) {
    if (error) *error = "map: width x height does not match the cells";
    return false;
  }
  const auto rgb = paint(width, height, scale, [&](int i, int j, uint8_t* c) {
    const int v = cells[static_cast<size_t>(j) * width + i];
    const uint8_t grey = v < 0 ? 150 : static_cast<uint8_t>(255 - (v > 100 ? 100 : v) * 255 / 100);
    c[0] = c[1] = c[2] = grey;
  });
  return write_rgb_png(width * scale, height * scale, rgb, path, error);
}

}  // namespace swarm::render
