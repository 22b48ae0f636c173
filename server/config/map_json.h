// A shared map as JSON, in the ROS convention (nav_msgs/OccupancyGrid): resolution, origin,
// width, height and row-major cells (x fastest), -1 unknown, else occupancy in percent.
#pragma once

#include <nlohmann/json.hpp>

#include "swarm/occupancy_grid.h"

namespace swarm::config {

nlohmann::json map_to_json(const OccupancyGrid& grid);

}  // namespace swarm::config
