#include "config/arena_json.h"

#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <utility>

#include "config/field_table.h"
#include "config/json_reader.h"

namespace swarm::config {

namespace {
constexpr double kDegToRad = kPi / 180.0;
}  // namespace

namespace {

using A = ArenaSpec;
using O = ObstacleSpec;

// An angle the file gives in degrees and the engine holds in radians.
template <class T, class Get>
Field<T> degrees(const char* key, Get get, const char* engine, const char* doc) {
  Field<T> f = field<T>(key, get, engine, doc);
  f.unit = "deg";
  f.read = [key, get](Reader& r, T& t) {
    double deg = 0.0;
    r.number(key, deg);
    get(t) = deg * kDegToRad;
  };
  f.write = [get](const T& t) { return json(get(t) / kDegToRad); };
  return f;
}

const Table<O>& obstacle_table() {
  static const Table<O> table{
      "A box: walls inside the arena, furniture, pillars.",
      {
          std::move(text<O>("name", SWARM_AT(name), 64, "For humans."))
              .written_when([](const O& o) { return !o.name.empty(); }),
          std::move(pair_of<O>("center_m", SWARM_AT(center_m.x), SWARM_AT(center_m.y), "center_m",
                               "Its centre, world frame.")
                        .unit_is("m"))
              .is_required(),
          std::move(pair_of<O>("size_m", SWARM_AT(size_m.x), SWARM_AT(size_m.y), "size_m",
                               "Full width (local x) and depth (local y).")
                        .in(kObstacleSideRange)
                        .unit_is("m"))
              .is_required(),
          degrees<O>("rotation_deg", SWARM_AT(rotation_rad), "Counter-clockwise."),
      }};
  return table;
}

Field<A> obstacles_entry() {
  Schema schema = {{"type", "array"},
                   {"maxItems", kMaxObstacles},
                   {"items", table_schema(obstacle_table(), O{})}};
  schema["items"].erase("description");
  return custom<A>(
      "obstacles", "list of boxes", {"obstacles"}, schema,
      [](Reader& r, A& a) {
        const json& list = r.at("obstacles");
        if (!list.is_array())
          return r.problem("obstacles", std::string("must be an array, got ") + type_name(list));
        if (list.size() > static_cast<size_t>(kMaxObstacles))
          return r.problem("obstacles", "at most " + std::to_string(kMaxObstacles) + " obstacles");
        for (size_t i = 0; i < list.size(); ++i) {
          O o;
          Reader ob(list[i], index(r.path_of("obstacles"), i), r.problems());
          if (read_table(ob, obstacle_table(), o)) a.obstacles.push_back(o);
        }
      },
      [](const A& a) {
        json list = json::array();
        for (const O& o : a.obstacles) list.push_back(write_table(obstacle_table(), o, O{}));
        return list;
      },
      "The boxes inside the arena (at most 1000), each inside its bounds at least in part.");
}

std::shared_ptr<Table<A>> arena_part(const char* doc, std::vector<Field<A>> fields) {
  auto t = std::make_shared<Table<A>>();
  t->doc = doc;
  t->fields = std::move(fields);
  return t;
}

const Table<A>& arena_table() {
  static const Table<A> table = [] {
    auto bounds = arena_part(
        "The free floor inside the outer walls, world frame: [min, max] per axis, min < max, "
        "at most 50 m across.",
        {std::move(
             pair_of<A>("x", SWARM_AT(x_min_m), SWARM_AT(x_max_m), "x_min_m", "[min, max] in x.")
                 .in(kArenaCoordinateRange)
                 .unit_is("m"))
             .is_required(),
         std::move(
             pair_of<A>("y", SWARM_AT(y_min_m), SWARM_AT(y_max_m), "y_min_m", "[min, max] in y.")
                 .in(kArenaCoordinateRange)
                 .unit_is("m"))
             .is_required()});
    Field<A> yaw =
        pair_of<A>("yaw_deg", SWARM_AT(spawn.yaw_min_rad), SWARM_AT(spawn.yaw_max_rad),
                   "spawn.yaw_min_rad", "[min, max] start heading, a span of at most 360 deg.");
    yaw.unit = "deg";
    yaw.read = [](Reader& r, A& a) {
      double lo = -180.0, hi = 180.0;
      r.pair("yaw_deg", lo, hi);
      a.spawn.yaw_min_rad = lo * kDegToRad;
      a.spawn.yaw_max_rad = hi * kDegToRad;
    };
    yaw.write = [](const A& a) {
      return json::array({a.spawn.yaw_min_rad / kDegToRad, a.spawn.yaw_max_rad / kDegToRad});
    };
    auto spawn =
        arena_part("Where robots start: a rectangle inside the bounds and a heading range.",
                   {std::move(pair_of<A>("x_m", SWARM_AT(spawn.x_min_m), SWARM_AT(spawn.x_max_m),
                                         "spawn.x_min_m", "[min, max] in x.")
                                  .in(kArenaCoordinateRange)
                                  .unit_is("m"))
                        .is_required(),
                    std::move(pair_of<A>("y_m", SWARM_AT(spawn.y_min_m), SWARM_AT(spawn.y_max_m),
                                         "spawn.y_min_m", "[min, max] in y.")
                                  .in(kArenaCoordinateRange)
                                  .unit_is("m"))
                        .is_required(),
                    std::move(yaw)});
    // (a heading range not given is the whole turn, as the degrees make it)
    spawn->before_read = [](A& a) {
      a.spawn.yaw_min_rad = -180.0 * kDegToRad;
      a.spawn.yaw_max_rad = 180.0 * kDegToRad;
    };
    Table<A> t;
    t.doc = "A swarmmap arena (configs/arenas/*.json, a job's inline arena).";
    t.fields.push_back(
        custom<A>(
            "schema_version", "integer", {}, {{"const", kArenaSchemaVersion}},
            [](Reader& r, A&) {
              int64_t version = 0;
              r.integer_in("schema_version", version, kArenaSchemaVersion, kArenaSchemaVersion);
            },
            [](const A&) { return json(kArenaSchemaVersion); }, "The arena format's version: 1.")
            .is_required());
    t.fields.push_back(text<A>("name", SWARM_AT(name), 64, "The arena's name.").is_required());
    t.fields.push_back(std::move(text<A>("description", SWARM_AT(description), 4096, "Free text."))
                           .written_when([](const A& a) { return !a.description.empty(); }));
    t.fields.push_back(std::move(section<A>("bounds_m", bounds)).is_required());
    t.fields.push_back(field<A>("wall_thickness_m", SWARM_AT(wall_thickness_m),
                                "The outer walls' thickness, outside the bounds.")
                           .in(kWallThicknessRange)
                           .unit_is("m"));
    t.fields.push_back(obstacles_entry());
    t.fields.push_back(std::move(section<A>("spawn", spawn)).is_required());
    return t;
  }();
  return table;
}

}  // namespace

std::string arena_path(const std::string& engine_path) {
  // the engine's field -> the file's key, from the table (the engine names a range by its first
  // field: x_min_m -> bounds_m.x)
  static const std::vector<std::pair<std::string, std::string>> pairs = [] {
    std::vector<std::pair<std::string, std::string>> p;
    path_pairs(arena_table(), "", p);
    return p;
  }();
  for (const auto& [from, to] : pairs)
    if (engine_path == from) return to;
  // obstacles[i].rotation_rad -> obstacles[i].rotation_deg (the list's own entries)
  const std::string rad = ".rotation_rad";
  if (engine_path.size() > rad.size() &&
      engine_path.compare(engine_path.size() - rad.size(), rad.size(), rad) == 0)
    return engine_path.substr(0, engine_path.size() - rad.size()) + ".rotation_deg";
  return engine_path;
}

Schema arena_schema() {
  return document_schema("arena.json", "swarmmap arena", arena_table(), ArenaSpec{});
}

std::string arena_fields_markdown() {
  return fields_markdown(arena_table(), ArenaSpec{});
}

Result<ArenaSpec> arena_from_json(const json& j, const std::string& path, bool check_ranges) {
  Result<ArenaSpec> res;
  Reader r(j, path, res.problems);
  if (!read_table(r, arena_table(), res.value)) return res;
  // semantic checks only on a structurally sound document, so that paths stay meaningful
  if (res.problems.empty() && check_ranges) {
    Problems sem = validate(res.value);
    for (Problem& p : sem) p.path = arena_path(p.path);
    if (!path.empty()) prefix_paths(sem, path);
    res.problems.insert(res.problems.end(), sem.begin(), sem.end());
  }
  return res;
}

Result<ArenaSpec> parse_arena(std::string_view text) {
  return parse_with<ArenaSpec>(text, [](const json& j) { return arena_from_json(j); });
}

json arena_to_json(const ArenaSpec& a) {
  return write_table(arena_table(), a, ArenaSpec{});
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
