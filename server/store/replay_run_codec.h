// A replay run's large parts as stored (table replay_runs): its map in the ROS convention and
// its trajectories (JSON text), each deflated, so that a replay's result is never held or sent
// as one document: the API streams them run by run.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "swarm/mapping.h"

namespace swarm::store {

// A map in the ROS convention (nav_msgs/OccupancyGrid): row-major cells, x fastest; -1 unknown,
// else occupancy in percent.
struct RosMap {
  int width = 0;
  int height = 0;
  double resolution_m = 0.0;
  double origin_x_m = 0.0;
  double origin_y_m = 0.0;
  std::vector<int8_t> cells;
};

RosMap ros_map_of(const OccupancyGrid& grid);

// Deflated: "RMAP", format, then width, height (int32), resolution, origin (doubles), cells.
std::string encode_ros_map(const RosMap& map);
// nullopt for bytes that are not an encoded map (or one with impossible sizes or values).
std::optional<RosMap> decode_ros_map(std::string_view bytes);

// Text deflated with its length in front; inflate_text gives nullopt for anything else.
std::string deflate_text(std::string_view text);
std::optional<std::string> inflate_text(std::string_view bytes);
// The same, in pieces of at most 64 KiB (never the whole text at once); false for bytes that
// are not deflated text, or when `out` returns false.
bool inflate_text_to(std::string_view bytes, const std::function<bool(std::string_view)>& out);

}  // namespace swarm::store
