#include "config/arena_set_json.h"

#include <cstdint>
#include <vector>

#include "config/arena_json.h"
#include "config/field.h"
#include "config/json_reader.h"

namespace swarm::config {

using nlohmann::json;

namespace {

// One entry of "arenas": a built-in name, an inline arena or a generator.
void read_arena_entry(const json& v, const std::string& path, bool allow_arena_files,
                      bool check_ranges, ArenaSet& set, Problems& pr) {
  if (v.is_string()) {
    const std::string name = v.get<std::string>();
    if (!allow_arena_files && names_a_file(name)) {
      pr.push_back({path, "must be a built-in arena name, an inline arena or a generator"});
      return;
    }
    auto a = allow_arena_files ? load_arena(beside_document(name)) : load_builtin_arena(name);
    if (a.ok())
      set.fixed.push_back(a.value);
    else
      for (auto& p : a.problems) pr.push_back({path, to_string(p)});
    return;
  }
  if (v.is_object() && v.contains("generator")) {
    Reader g(v, path, pr);
    if (!g.expect_object({"generator", "seed", "count", "size_m", "boxes", "door_m",
                          "open_wall_probability", "layouts"}))
      return;
    std::string kind;
    g.string("generator", kind, true, 32);
    if (kind != "rooms") {
      g.problem("generator", "must be \"rooms\"; got \"" + kind + "\"");
      return;
    }
    RoomsParams p;
    int64_t seed = 0, count = 1;
    g.integer_in("seed", seed, 0, INT64_MAX, true);
    g.integer_in("count", count, 1, kMaxGeneratedArenas);
    p.seed = static_cast<uint64_t>(seed);
    p.count = static_cast<int>(count);
    g.pair("size_m", p.size_min_m, p.size_max_m);
    if (g.has("boxes")) {
      const json& b = g.at("boxes");
      auto box_count = [](const json& n) {  // (each in [0, 6]: a larger one would not fit an int)
        return n.is_number_integer() && n.get<int64_t>() >= 0 && n.get<int64_t>() <= 6;
      };
      if (b.is_array() && b.size() == 2 && box_count(b[0]) &&
          box_count(b[1])) {  // (order: validate)
        p.boxes_min = b[0].get<int>();
        p.boxes_max = b[1].get<int>();
      } else {
        g.problem("boxes", "must be [min, max], integers with 0 <= min <= max <= 6");
      }
    }
    g.pair("door_m", p.door_min_m, p.door_max_m);
    g.number("open_wall_probability", p.open_wall_probability);
    if (g.has("layouts")) {
      const json& l = g.at("layouts");
      std::vector<FloorLayout> layouts;
      bool ok = l.is_array() && !l.empty() && l.size() <= 16;
      for (size_t k = 0; ok && k < l.size(); ++k) {
        FloorLayout one;
        ok = l[k].is_string() && parse_layout(l[k].get<std::string>(), one);
        layouts.push_back(one);
      }
      if (ok)
        p.layouts = layouts;
      else
        g.problem("layouts",
                  "must be a list of 1 to 16 of grid, long_walls, corridors, l_shape, divided, "
                  "cluttered, pillars");
    }
    if (check_ranges) {
      Problems more = validate(p);
      prefix_paths(more, path);
      pr.insert(pr.end(), more.begin(), more.end());
    }
    set.generated.push_back(p);
    return;
  }
  auto a = arena_from_json(v, path, check_ranges);
  pr.insert(pr.end(), a.problems.begin(), a.problems.end());
  if (a.ok()) set.fixed.push_back(a.value);
}

json arena_entry_json(const RoomsParams& p) {
  json j = {{"generator", "rooms"},
            {"seed", p.seed},
            {"count", p.count},
            {"size_m", {p.size_min_m, p.size_max_m}},
            {"boxes", {p.boxes_min, p.boxes_max}},
            {"door_m", {p.door_min_m, p.door_max_m}},
            {"open_wall_probability", p.open_wall_probability}};
  // (written only when not the grid alone, so older specs keep their text)
  if (p.layouts != std::vector<FloorLayout>{FloorLayout::kGrid}) {
    json l = json::array();
    for (FloorLayout x : p.layouts) l.push_back(layout_name(x));
    j["layouts"] = l;
  }
  return j;
}

}  // namespace

bool arena_set_from_json(const json& list, const std::string& path, bool allow_arena_files,
                         ArenaSet& out, Problems& pr, bool check_ranges) {
  if (!list.is_array() || list.empty() || list.size() > static_cast<size_t>(kMaxTrainingArenas)) {
    pr.push_back({path, "must be an array of 1 to " + std::to_string(kMaxTrainingArenas) +
                            " arenas (names, arena objects or generators)"});
    return false;
  }
  const size_t before = pr.size();
  ArenaSet set;
  // index k runs over the fixed arenas (names, inline) first, then the generated ones
  for (size_t i = 0; i < list.size(); ++i)
    read_arena_entry(list[i], index(path, i), allow_arena_files, check_ranges, set, pr);
  if (pr.size() != before) return false;
  // (each entry is valid by now: what is left is the count in all)
  Problems more = check_ranges ? validate(set) : Problems{};
  for (Problem& p : more) pr.push_back({path, p.message});
  if (!more.empty()) return false;
  out = std::move(set);
  return true;
}

json arena_set_to_json(const ArenaSet& set) {
  json list = json::array();
  for (const ArenaSpec& a : set.fixed) list.push_back(arena_to_json(a));
  for (const RoomsParams& p : set.generated) list.push_back(arena_entry_json(p));
  return list;
}

Schema arena_name_schema() {
  return {{"anyOf", {{{"enum", builtin_arena_names()}}, file_path_schema()}},
          {"description",
           "A built-in arena's name (swarmmap arenas lists them), or on the command line an "
           "arena file's path."}};
}

Schema arena_set_schema() {
  static const Schema schema = Schema::parse(R"json({
    "type": "array", "minItems": 1, "maxItems": 200,
    "items": {"oneOf": [
      {"$ref": "#/$defs/arena_name"},
      {"$ref": "arena.json"},
      {"type": "object", "additionalProperties": false, "required": ["generator", "seed"],
       "description": "A generator entry: arenas drawn by the rooms generator.",
       "properties": {
         "generator": {"const": "rooms", "description": "The rooms generator."},
         "seed": {"type": "integer", "minimum": 0, "maximum": 9223372036854775807,
                  "description": "Generator seed: rooms-SEED-K is reproducible from (seed, K)."},
         "count": {"type": "integer", "minimum": 1, "maximum": 200,
                   "description": "How many arenas. Default: 1."},
         "size_m": {"type": "array", "items": {"type": "number", "minimum": 0.8, "maximum": 10},
                    "minItems": 2, "maxItems": 2,
                    "description": "[min, max] width and depth. Unit: m. Default: [1.2, 2.4]."},
         "boxes": {"type": "array", "items": {"type": "integer", "minimum": 0, "maximum": 6},
                   "minItems": 2, "maxItems": 2,
                   "description": "[min, max] boxes per room. Default: [0, 2]."},
         "door_m": {"type": "array", "items": {"type": "number", "minimum": 0.15, "maximum": 0.35},
                    "minItems": 2, "maxItems": 2,
                    "description": "[min, max] door width. Unit: m. Default: [0.18, 0.3]."},
         "open_wall_probability": {"type": "number", "minimum": 0, "maximum": 1,
           "description": "Probability that a wall between two rooms is left out. Default: 0.2."},
         "layouts": {"type": "array", "minItems": 1, "maxItems": 16,
                     "items": {"enum": ["grid", "long_walls", "corridors", "l_shape", "divided",
                                        "cluttered", "pillars"]},
                     "description": "Floor layouts drawn from. Default: [\"grid\"]."}}}]}})json");
  return schema;
}

}  // namespace swarm::config
