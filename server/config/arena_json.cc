#include "config/arena_json.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "config/json_reader.h"

namespace swarm::config {

namespace {
constexpr double kDegToRad = kPi / 180.0;
}  // namespace

std::string arena_path(const std::string& engine_path) {
  // the engine's field -> the file's key (the engine names the first field of a range)
  static const std::pair<const char*, const char*> kNames[] = {
      {"x_min_m", "bounds_m.x"},
      {"y_min_m", "bounds_m.y"},
      {"spawn.x_min_m", "spawn.x_m"},
      {"spawn.y_min_m", "spawn.y_m"},
      {"spawn.yaw_min_rad", "spawn.yaw_deg"},
  };
  for (const auto& [from, to] : kNames)
    if (engine_path == from) return to;
  // obstacles[i].rotation_rad -> obstacles[i].rotation_deg
  const std::string rad = ".rotation_rad";
  if (engine_path.size() > rad.size() &&
      engine_path.compare(engine_path.size() - rad.size(), rad.size(), rad) == 0)
    return engine_path.substr(0, engine_path.size() - rad.size()) + ".rotation_deg";
  return engine_path;
}

Result<ArenaSpec> arena_from_json(const json& j, const std::string& path, bool check_ranges) {
  Result<ArenaSpec> res;
  ArenaSpec& a = res.value;
  Problems& pr = res.problems;
  Reader r(j, path, pr);
  if (!r.expect_object({"schema_version", "name", "description", "bounds_m", "wall_thickness_m",
                        "obstacles", "spawn"}))
    return res;
  int64_t version = 0;
  r.integer_in("schema_version", version, kArenaSchemaVersion, kArenaSchemaVersion, true);
  r.string("name", a.name, true, 64);
  r.string("description", a.description, false, 4096);
  r.number("wall_thickness_m", a.wall_thickness_m);

  if (r.has("bounds_m")) {
    Reader b(r.at("bounds_m"), r.path_of("bounds_m"), pr);
    if (b.expect_object({"x", "y"})) {
      b.pair("x", a.x_min_m, a.x_max_m, true);
      b.pair("y", a.y_min_m, a.y_max_m, true);
    }
  } else {
    r.problem("bounds_m", "is required");
  }

  if (r.has("obstacles")) {
    const json& list = r.at("obstacles");
    if (!list.is_array()) {
      r.problem("obstacles", std::string("must be an array, got ") + type_name(list));
    } else if (list.size() > static_cast<size_t>(kMaxObstacles)) {
      r.problem("obstacles", "at most " + std::to_string(kMaxObstacles) + " obstacles");
    } else {
      for (size_t i = 0; i < list.size(); ++i) {
        ObstacleSpec o;
        Reader ob(list[i], index(r.path_of("obstacles"), i), pr);
        if (!ob.expect_object({"name", "center_m", "size_m", "rotation_deg"})) continue;
        ob.string("name", o.name, false, 64);
        ob.vec2("center_m", o.center_m, true);
        ob.vec2("size_m", o.size_m, true);
        double deg = 0.0;
        ob.number("rotation_deg", deg);
        o.rotation_rad = deg * kDegToRad;
        a.obstacles.push_back(o);
      }
    }
  }

  if (r.has("spawn")) {
    Reader s(r.at("spawn"), r.path_of("spawn"), pr);
    if (s.expect_object({"x_m", "y_m", "yaw_deg"})) {
      s.pair("x_m", a.spawn.x_min_m, a.spawn.x_max_m, true);
      s.pair("y_m", a.spawn.y_min_m, a.spawn.y_max_m, true);
      double lo = -180.0, hi = 180.0;
      s.pair("yaw_deg", lo, hi);
      a.spawn.yaw_min_rad = lo * kDegToRad;
      a.spawn.yaw_max_rad = hi * kDegToRad;
    }
  } else {
    r.problem("spawn", "is required");
  }

  // semantic checks only on a structurally sound document, so that paths stay meaningful
  if (pr.empty() && check_ranges) {
    Problems sem = validate(a);
    for (Problem& p : sem) p.path = arena_path(p.path);
    if (!path.empty()) prefix_paths(sem, path);
    pr.insert(pr.end(), sem.begin(), sem.end());
  }
  return res;
}

Result<ArenaSpec> parse_arena(std::string_view text) {
  return parse_with<ArenaSpec>(text, [](const json& j) { return arena_from_json(j); });
}

json arena_to_json(const ArenaSpec& a) {
  json j;
  j["schema_version"] = kArenaSchemaVersion;
  j["name"] = a.name;
  if (!a.description.empty()) j["description"] = a.description;
  j["bounds_m"] = {{"x", {a.x_min_m, a.x_max_m}}, {"y", {a.y_min_m, a.y_max_m}}};
  j["wall_thickness_m"] = a.wall_thickness_m;
  json obs = json::array();
  for (const ObstacleSpec& o : a.obstacles) {
    json jo;
    if (!o.name.empty()) jo["name"] = o.name;
    jo["center_m"] = {o.center_m.x, o.center_m.y};
    jo["size_m"] = {o.size_m.x, o.size_m.y};
    jo["rotation_deg"] = o.rotation_rad / kDegToRad;
    obs.push_back(jo);
  }
  j["obstacles"] = obs;
  j["spawn"] = {{"x_m", {a.spawn.x_min_m, a.spawn.x_max_m}},
                {"y_m", {a.spawn.y_min_m, a.spawn.y_max_m}},
                {"yaw_deg", {a.spawn.yaw_min_rad / kDegToRad, a.spawn.yaw_max_rad / kDegToRad}}};
  return j;
}

const EmbeddedFile* find_embedded(const std::vector<EmbeddedFile>& files, const std::string& name) {
  for (const auto& f : files)
    if (f.name == name) return &f;
  return nullptr;
}

std::vector<std::string> embedded_names(const std::vector<EmbeddedFile>& files) {
  std::vector<std::string> names;
  for (const auto& f : files) names.push_back(f.name);
  return names;
}

std::string joined_names(const std::vector<EmbeddedFile>& files) {
  std::string known;
  for (const auto& f : files) known += (known.empty() ? "" : ", ") + f.name;
  return known;
}

std::vector<std::string> builtin_arena_names() {
  return embedded_names(builtin_arena_files());
}

namespace {
// A built-in arena by name; an unknown name lists the built-ins, then `hint`.
Result<ArenaSpec> builtin_arena(const std::string& name, const std::string& hint) {
  Result<ArenaSpec> res;
  if (const EmbeddedFile* f = find_embedded(builtin_arena_files(), name)) {
    res = parse_arena(f->text);
    prefix_paths(res.problems, "arena '" + name + "'");
    return res;
  }
  res.problems.push_back({"", "unknown arena '" + name + "' (built-in: " +
                                  joined_names(builtin_arena_files()) + hint + ")"});
  return res;
}
}  // namespace

Result<ArenaSpec> load_builtin_arena(const std::string& name) {
  return builtin_arena(name, "");
}

Result<ArenaSpec> load_arena(const std::string& arg) {
  if (!names_a_file(arg)) return builtin_arena(arg, "; or give a path to a .json file");
  Result<ArenaSpec> res;
  std::string text;
  if (!read_text_file(arg, "arena", text, res.problems)) return res;
  res = parse_arena(text);
  for (auto& p : res.problems) p.path = arg + (p.path.empty() ? "" : ": " + p.path);
  return res;
}

}  // namespace swarm::config
