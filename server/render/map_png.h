// A shared map as a plain PNG (libpng): one pixel per cell (times `scale`), unknown grey, free
// white, occupied black, visited cells light blue; north up (the top row is the highest y), as
// gl_renderer.h draws the server's pictures (the CLI's replay map.png and `swarmmap sub --png`;
// best_map.png is drawn by gl_renderer.h, and by this only where OSMesa cannot start).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "swarm/mapping.h"

namespace swarm::render {

// Each returns false (and a message in `error`) on failure.
bool write_map_png(const OccupancyGrid& grid, const std::string& path, std::string* error,
                   int scale = 2);
// A map in the ROS convention (as received over DDS): -1 grey, 0..100 from white to black.
bool write_ros_map_png(int width, int height, const std::vector<int8_t>& cells,
                       const std::string& path, std::string* error, int scale = 2);
// width x height RGB pixels, row-major.
bool write_rgb_png(int width, int height, const std::vector<uint8_t>& rgb, const std::string& path,
                   std::string* error);

}  // namespace swarm::render
