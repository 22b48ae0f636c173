#include "config/map_json.h"

namespace swarm::config {

nlohmann::json map_to_json(const OccupancyGrid& g) {
  const std::vector<int8_t> cells = ros_map(g);
  nlohmann::json data = nlohmann::json::array();
  for (int8_t c : cells) data.push_back(static_cast<int>(c));
  return {{"convention", "ros"},
          {"frame", "map"},
          {"resolution_m", g.resolution_m},
          {"origin_m", {g.origin_x_m, g.origin_y_m}},
          {"width", g.width},
          {"height", g.height},
          {"cells", data}};
}

}  // namespace swarm::config
