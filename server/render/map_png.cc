#include "render/map_png.h"

#include <png.h>

#include <cstdio>
#include <memory>
#include <vector>

namespace swarm::render {

bool write_map_png(const OccupancyGrid& g, const std::string& path, std::string* error, int scale) {
  if (scale < 1) scale = 1;
  const int w = g.width * scale, h = g.height * scale;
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
  std::vector<png_byte> row(static_cast<size_t>(w) * 3);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    if (error) *error = "libpng: cannot write " + path;
    return false;
  }
  png_init_io(png, f.get());
  png_set_IHDR(png, info, w, h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < h; ++y) {
    const int j = y / scale;
    for (int x = 0; x < w; ++x) {
      const size_t k = g.index(x / scale, j);
      png_byte c[3];
      if (g.is_occupied(k)) {
        c[0] = c[1] = c[2] = 0;
      } else if (g.visited[k]) {
        c[0] = 190, c[1] = 215, c[2] = 255;
      } else if (g.is_known(k)) {
        c[0] = c[1] = c[2] = 255;
      } else {
        c[0] = c[1] = c[2] = 150;
      }
      row[3 * x] = c[0];
      row[3 * x + 1] = c[1];
      row[3 * x + 2] = c[2];
    }
    png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace swarm::render
