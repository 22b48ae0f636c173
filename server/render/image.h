// An RGBA image in memory, row 0 at the top, and its PNG encoding (libpng, into memory).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace swarm::render {

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // width * height * 4, row-major from the top row
  const uint8_t* pixel(int x, int y) const {
    return &rgba[(static_cast<size_t>(y) * width + x) * 4];
  }
  uint8_t* pixel(int x, int y) { return &rgba[(static_cast<size_t>(y) * width + x) * 4]; }
};

// PNG bytes (RGB, the alpha dropped: every image here is opaque). Level 1 favours speed: map
// images are mostly flat areas, which compress well even so.
std::string encode_png(const Image& image, int compression_level = 1);

}  // namespace swarm::render
