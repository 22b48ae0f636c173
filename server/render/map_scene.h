// Building map scenes from what the rest of swarmmap produces: a grid, a map document (the ROS
// convention JSON of the API and of `swarmmap evolve`/`replay`), robot paths.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "render/scenes.h"
#include "swarm/base.h"
#include "swarm/evolution.h"
#include "swarm/mapping.h"

namespace swarm::render {

MapScene map_scene(const OccupancyGrid& grid);
// From a map document: width, height, resolution_m, origin_m, cells (checked: sizes, values).
Result<MapScene> map_scene_from_json(const nlohmann::json& map);
// Per robot, its poses in order: the trajectories and the final poses.
void set_paths(MapScene& scene, const std::vector<std::vector<Pose2>>& paths);
// A generation's recorded trial as the server's map.png and the CLI's best_map.png draw it: its
// map, the arena it ran in (true walls and obstacles), the robots' paths and final poses.
MapScene recorded_trial_scene(const TrialRecord& t, const ArenaSpec& arena, double robot_radius_m);

}  // namespace swarm::render
