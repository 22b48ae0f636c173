// A shared map as a plain PNG (libpng): one pixel per cell (times `scale`), unknown grey, free
// white, occupied black, visited cells light blue. Row 0 is the lowest y, so y grows downwards as
// the report draws its arena (the CLI's best_map.png; the server's pictures come from
// gl_renderer.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "swarm/occupancy_grid.h"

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
