#include "config/arena_set_json.h"

#include <cstdint>
#include <vector>

#include "config/arena_json.h"
#include "config/field_table.h"
#include "config/json_reader.h"

namespace swarm::config {

using nlohmann::json;

namespace {

using P = RoomsParams;

std::string layouts_problem() {
  std::string names;
  for (const std::string& n : enum_names<FloorLayout>(layout_name))
    names += (names.empty() ? "" : ", ") + n;
  return "must be a list of 1 to " + std::to_string(P::kMaxLayouts) + " of " + names;
}

// A generator entry's fields (their [min, max] orders and counts are validate(RoomsParams)'s).
const Table<P>& rooms_table() {
  static const Table<P> table = [] {
    Table<P> t;
    t.doc = "A generator entry: arenas drawn by the rooms generator.";
    auto& f = t.fields;
    f.push_back(custom<P>(
                    "generator", "\"rooms\"", {}, {{"const", "rooms"}},
                    [](Reader& g, P&) {
                      std::string kind;
                      g.string("generator", kind, true, 32);
                      if (kind != "rooms")
                        g.problem("generator", "must be \"rooms\"; got \"" + kind + "\"");
                    },
                    [](const P&) { return json("rooms"); }, "The rooms generator.")
                    .is_required()
                    .read_in_turn(0, true));  // (another generator's keys would mislead)
    f.push_back(custom<P>(
                    "seed", "integer", {},
                    {{"type", "integer"}, {"minimum", 0}, {"maximum", INT64_MAX}},
                    [](Reader& g, P& p) {
                      int64_t seed = 0;
                      g.integer_in("seed", seed, 0, INT64_MAX);
                      p.seed = static_cast<uint64_t>(seed);
                    },
                    [](const P& p) { return json(p.seed); },
                    "Generator seed: rooms-SEED-K is reproducible from (seed, K).")
                    .is_required());
    f.push_back(ranged<P>("count", SWARM_AT(count), kGeneratedCountRange, "How many arenas."));
    f.push_back(pair_of<P>("size_m", SWARM_AT(size_min_m), SWARM_AT(size_max_m), "size_m",
                           "[min, max] width and depth.")
                    .in(P::kSizeRange)
                    .unit_is("m"));
    f.push_back(custom<P>(
        "boxes", "[a, b] of integers", {},
        {{"type", "array"},
         {"items", value_schema(FieldType::kInteger, P::kBoxesRange, {}, 0)},
         {"minItems", 2},
         {"maxItems", 2}},
        [](Reader& g, P& p) {
          const json& b = g.at("boxes");
          // (each in the range: a larger one would not fit an int; the order is validate()'s)
          auto box_count = [](const json& n) {
            return n.is_number_integer() && P::kBoxesRange.contains(n.get<double>());
          };
          if (b.is_array() && b.size() == 2 && box_count(b[0]) && box_count(b[1])) {
            p.boxes_min = b[0].get<int>();
            p.boxes_max = b[1].get<int>();
          } else {
            g.problem("boxes", "must be [min, max], integers with " +
                                   range_number(P::kBoxesRange.min) +
                                   " <= min <= max <= " + range_number(P::kBoxesRange.max));
          }
        },
        [](const P& p) {
          return json::array({p.boxes_min, p.boxes_max});
        },
        "[min, max] boxes per room."));
    f.push_back(pair_of<P>("door_m", SWARM_AT(door_min_m), SWARM_AT(door_max_m), "door_m",
                           "[min, max] door width.")
                    .in(P::kDoorRange)
                    .unit_is("m"));
    f.push_back(field<P>("open_wall_probability", SWARM_AT(open_wall_probability),
                         "Probability that a wall between two rooms is left out.")
                    .in(kOpenWallProbabilityRange));
    f.push_back(custom<P>(
                    "layouts", "list of names", {},
                    {{"type", "array"},
                     {"minItems", 1},
                     {"maxItems", P::kMaxLayouts},
                     {"items", {{"enum", enum_names<FloorLayout>(layout_name)}}}},
                    [](Reader& g, P& p) {
                      const json& l = g.at("layouts");
                      std::vector<FloorLayout> layouts;
                      bool ok = l.is_array() && !l.empty() && l.size() <= P::kMaxLayouts;
                      for (size_t k = 0; ok && k < l.size(); ++k) {
                        FloorLayout one;
                        ok = l[k].is_string() && parse_layout(l[k].get<std::string>(), one);
                        layouts.push_back(one);
                      }
                      if (ok)
                        p.layouts = layouts;
                      else
                        g.problem("layouts", layouts_problem());
                    },
                    [](const P& p) {
                      json l = json::array();
                      for (FloorLayout x : p.layouts) l.push_back(layout_name(x));
                      return l;
                    },
                    "Floor layouts drawn from.")
                    .omitted_when_default());  // (the grid alone: older specs keep their text)
    return t;
  }();
  return table;
}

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
    RoomsParams p;
    if (!read_table(g, rooms_table(), p) || v["generator"] != "rooms") return;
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
  for (const RoomsParams& p : set.generated)
    list.push_back(write_table(rooms_table(), p, RoomsParams{}));
  return list;
}

Schema arena_name_schema() {
  return {{"anyOf", {{{"enum", builtin_arena_names()}}, file_path_schema()}},
          {"description",
           "A built-in arena's name (swarmmap arenas lists them), or on the command line an "
           "arena file's path."}};
}

Schema arena_set_schema() {
  Schema entry = {{"oneOf",
                   {{{"$ref", "#/$defs/arena_name"}},
                    {{"$ref", "arena.json"}},
                    table_schema(rooms_table(), RoomsParams{})}}};
  return {{"type", "array"}, {"minItems", 1}, {"maxItems", kMaxTrainingArenas}, {"items", entry}};
}

}  // namespace swarm::config
