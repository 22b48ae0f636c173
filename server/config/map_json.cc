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

namespace swarm::config {

bool write_map_json(int width, int height, double resolution_m, double origin_x_m,
                    double origin_y_m, const int8_t* cells, const nlohmann::json& extra,
                    const std::function<bool(std::string_view)>& out) {
  constexpr size_t kPiece = 64 * 1024;
  std::string buf = "{";
  for (auto it = extra.begin(); it != extra.end(); ++it)
    buf += nlohmann::json(it.key()).dump() + ":" + it.value().dump() + ",";
  buf += "\"convention\":\"ros\",\"frame\":\"map\",\"resolution_m\":" +
         nlohmann::json(resolution_m).dump() + ",\"origin_m\":[" +
         nlohmann::json(origin_x_m).dump() + "," + nlohmann::json(origin_y_m).dump() +
         "],\"width\":" + std::to_string(width) + ",\"height\":" + std::to_string(height) +
         ",\"cells\":[";
  const size_t n = static_cast<size_t>(width) * static_cast<size_t>(height);
  for (size_t i = 0; i < n; ++i) {
    if (i) buf += ',';
    const int c = cells[i];
    if (c < 0) {
      buf += "-1";
    } else if (c < 10) {
      buf += static_cast<char>('0' + c);
    } else if (c < 100) {
      buf += static_cast<char>('0' + c / 10);
      buf += static_cast<char>('0' + c % 10);
    } else {
      buf += "100";
    }
    if (buf.size() >= kPiece) {
      if (!out(buf)) return false;
      buf.clear();
    }
  }
  buf += "]}";
  return out(buf);
}

}  // namespace swarm::config
