// A shared map as JSON, in the ROS convention (nav_msgs/OccupancyGrid): resolution, origin,
// width, height and row-major cells (x fastest), -1 unknown, else occupancy in percent.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string_view>

#include "swarm/mapping.h"

namespace swarm::config {

nlohmann::json map_to_json(const OccupancyGrid& grid);

// The same document written as text in pieces of at most about 64 KiB, never held whole (a map
// of 4M cells is 12 MB of text, and 64 MB as a JSON value): the members of `extra` (an object)
// first, then the map's. Stops and returns false when `out` does.
bool write_map_json(int width, int height, double resolution_m, double origin_x_m,
                    double origin_y_m, const int8_t* cells, const nlohmann::json& extra,
                    const std::function<bool(std::string_view)>& out);

}  // namespace swarm::config
