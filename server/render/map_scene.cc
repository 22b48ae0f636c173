#include "render/map_scene.h"

namespace swarm::render {

MapScene map_scene(const OccupancyGrid& g) {
  MapScene s;
  s.width = g.width;
  s.height = g.height;
  s.resolution_m = g.resolution_m;
  s.origin_m = {g.origin_x_m, g.origin_y_m};
  s.cells = ros_map(g);
  return s;
}

Result<MapScene> map_scene_from_json(const nlohmann::json& j) {
  Result<MapScene> res;
  MapScene& s = res.value;
  auto bad = [&](const std::string& field, const std::string& msg) {
    res.problems.push_back({field, msg});
  };
  if (!j.is_object()) {
    bad("", "a map must be a JSON object");
    return res;
  }
  auto positive_int = [&](const char* key, int& out) {
    if (!j.contains(key) || !j[key].is_number_integer() || j[key].get<int64_t>() < 1 ||
        j[key].get<int64_t>() > 100000)
      bad(key, "must be an integer in [1, 100000]");
    else
      out = j[key].get<int>();
  };
  positive_int("width", s.width);
  positive_int("height", s.height);
  if (!j.contains("resolution_m") || !j["resolution_m"].is_number() ||
      !(j["resolution_m"].get<double>() > 0))
    bad("resolution_m", "must be a number > 0");
  else
    s.resolution_m = j["resolution_m"].get<double>();
  if (!j.contains("origin_m") || !j["origin_m"].is_array() || j["origin_m"].size() != 2 ||
      !j["origin_m"][0].is_number() || !j["origin_m"][1].is_number())
    bad("origin_m", "must be [x, y]");
  else
    s.origin_m = {j["origin_m"][0].get<double>(), j["origin_m"][1].get<double>()};
  if (!res.ok()) return res;
  if (!j.contains("cells") || !j["cells"].is_array() ||
      j["cells"].size() != static_cast<size_t>(s.width) * s.height) {
    bad("cells", "must be an array of width x height values");
    return res;
  }
  s.cells.reserve(j["cells"].size());
  for (const auto& c : j["cells"]) {
    if (!c.is_number_integer() || c.get<int>() < -1 || c.get<int>() > 100) {
      bad("cells", "values must be -1 or 0..100");
      return res;
    }
    s.cells.push_back(static_cast<int8_t>(c.get<int>()));
  }
  return res;
}

void set_paths(MapScene& s, const std::vector<std::vector<Pose2>>& paths) {
  s.trajectories.clear();
  s.final_poses.clear();
  for (const auto& path : paths) {
    std::vector<Vec2> line;
    line.reserve(path.size());
    for (const Pose2& p : path) line.push_back(p.position());
    s.trajectories.push_back(std::move(line));
    if (!path.empty()) s.final_poses.push_back(path.back());
  }
}

MapScene recorded_trial_scene(const TrialRecord& t, const ArenaSpec& arena, double robot_radius_m) {
  MapScene scene = map_scene(t.grid);
  scene.arena = arena;
  scene.has_arena = true;
  scene.robot_radius_m = robot_radius_m;
  set_paths(scene, t.paths);
  return scene;
}

}  // namespace swarm::render
