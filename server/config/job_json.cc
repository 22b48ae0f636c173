#include "config/job_json.h"

#include <algorithm>
#include <atomic>
#include <climits>
#include <fstream>
#include <iterator>
#include <utility>

#include "config/archive_json.h"
#include "config/genome_json.h"
#include "config/json_reader.h"
#include "config/localisation_json.h"
#include "config/robot_model_json.h"
#include "config/suite_json.h"
#include "swarm/benchmark.h"

namespace swarm::config {

namespace {

constexpr int64_t kIntMax = INT_MAX;
constexpr int64_t kIntMin = INT_MIN;

// The engine's names in validate(Experiment) -> the job file's keys, each for a field and what
// lies under it (the first that applies)
const std::pair<const char*, const char*> kPathMap[] = {
    {"sim.robots", "swarm.robots"},
    {"sim.epuck", "swarm.epuck"},
    {"sim.motors.wheel_noise_fraction", "swarm.wheel_noise_fraction"},
    {"sim.motors.wheel_gain", "swarm.wheel_gain"},
    {"sim.ir", "sensors.ir"},
    {"sim.rab", "sensors.rab"},
    {"sim.physics.control_period_s", "evaluation.control_period_s"},
    {"sim.physics", "evaluation.physics"},
    {"sim.start_poses", "swarm.start_poses"},
    {"sim.localisation", "localisation"},
    {"robot_counts", "swarm.robots"},
    {"network", "controller"},
    {"connectivity", "controller.connectivity"},
    {"ga", "evolution"},
    {"optimizer", "evolution"},
    {"initial_genes", "evolution.initial_genome"},
    {"validation", "evolution.validation"},
    {"archive", "evolution.archive"},
    {"generations", "evolution.generations"},
    {"trials", "evaluation.trials"},
    {"steps", "evaluation.steps"},
};

// `path` is `field` or lies under it (field.x, field[k])
bool under(const std::string& path, const std::string& field) {
  return path.compare(0, field.size(), field) == 0 &&
         (path.size() == field.size() || path[field.size()] == '.' || path[field.size()] == '[');
}

}  // namespace

void read_connectivity(Reader& parent, const char* key, ConnectivityParams& out) {
  const json& v = parent.at(key);
  std::string mode = connectivity_mode_name(out.mode);
  auto set_mode = [&](const std::string& sub) {
    if (!parse_connectivity_mode(mode, out.mode))
      parent.problem(
          sub, "must be \"none\", \"tether\" or \"k_nearest\"; got \"" + mode.substr(0, 32) + "\"");
  };
  if (v.is_string()) {
    mode = v.get<std::string>();
    set_mode(key);
    return;
  }
  Problems& pr = parent.problems();
  Reader c(v, parent.path_of(key), pr);
  if (!c.expect_object({"mode", "safe_fraction", "gain_per_s", "memory_s", "stale_s", "retrace_s",
                        "search_s", "overshoot_s", "turn_gain"}))
    return;
  c.string("mode", mode, false, 32);
  set_mode(join(key, "mode"));
  c.number("safe_fraction", out.safe_fraction);
  c.number("gain_per_s", out.gain_per_s);
  c.number("memory_s", out.memory_s);
  c.number("stale_s", out.stale_s);
  c.number("retrace_s", out.retrace_s);
  c.number("search_s", out.search_s);
  c.number("overshoot_s", out.overshoot_s);
  c.number("turn_gain", out.turn_gain);
}

Problems connectivity_from_text(const std::string& text, ConnectivityParams& out) {
  Problems pr;
  json doc = {{"connectivity", text}};
  if (!text.empty() && text.front() == '{') {
    doc["connectivity"] = json::parse(text, nullptr, false);
    if (doc["connectivity"].is_discarded()) return {{"connectivity", "is not valid JSON"}};
  }
  Reader r(doc, "", pr);
  read_connectivity(r, "connectivity", out);
  Problems more = validate(out);
  prefix_paths(more, "connectivity");
  pr.insert(pr.end(), more.begin(), more.end());
  return pr;
}

json connectivity_to_json(const ConnectivityParams& p) {
  return {{"mode", connectivity_mode_name(p.mode)},
          {"safe_fraction", p.safe_fraction},
          {"gain_per_s", p.gain_per_s},
          {"memory_s", p.memory_s},
          {"stale_s", p.stale_s},
          {"retrace_s", p.retrace_s},
          {"search_s", p.search_s},
          {"overshoot_s", p.overshoot_s},
          {"turn_gain", p.turn_gain}};
}

std::string job_path(const std::string& engine_path) {
  // the arena: its own keys (arena_path), under "arena"
  if (under(engine_path, "sim.arena")) {
    const std::string rest = engine_path.substr(std::string("sim.arena").size());
    return rest.empty() ? "arena" : "arena." + arena_path(rest.substr(1));
  }
  // (the file's list mixes names, inline arenas and generators in its own order: a problem of the
  // training set names the list)
  if (under(engine_path, "training")) return "arenas";
  for (const auto& [from, to] : kPathMap)
    if (under(engine_path, from)) return to + engine_path.substr(std::string(from).size());
  return engine_path;
}

namespace {

void read_int(Reader& r, const char* key, int& out) {
  int64_t v = out;
  r.integer_in(key, v, kIntMin, kIntMax);  // ranges are the engine's to check
  out = static_cast<int>(v);
}

void read_float(Reader& r, const char* key, float& out) {
  double v = out;
  r.number(key, v);
  out = static_cast<float>(v);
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
      if (b.is_array() && b.size() == 2 && b[0].is_number_integer() && b[1].is_number_integer() &&
          b[0].get<int64_t>() >= 0 && b[1].get<int64_t>() <= 6) {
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

// evolution.initial_genome: a shipped genome's name, grown into this job's network (which may
// add inputs: grow_genes); or, as a resolved spec writes it, {"name", "genes"} with the genes in
// this network's layout. Only shipped names: a request names no file.
void read_initial_genome(Reader& v, Problems& pr, Experiment& e) {
  const json& g = v.at("initial_genome");
  if (g.is_string()) {
    const std::string name = g.get<std::string>();
    Result<GenomeFile> file = load_builtin_genome(name);
    if (!file.ok()) return v.problem("initial_genome", file.problems.front().message);
    Problems grown =
        grow_genes(file.value.job.network, file.value.genes, e.network, e.initial_genes);
    for (const Problem& p : grown)
      v.problem("initial_genome",
                "genome '" + name + "' does not fit controller." + p.path + ": " + p.message);
    if (grown.empty()) e.initial_genome = name;
    return;
  }
  if (!g.is_object())
    return v.problem("initial_genome",
                     "must be a shipped genome's name or {\"name\", \"genes\": [...]}");
  Reader r(g, v.path_of("initial_genome"), pr);
  if (r.expect_object({"name", "genes"})) {
    r.string("name", e.initial_genome);
    read_genes(r, "genes", e.network, e.initial_genes);
  }
}

// evolution.validation: {"suite": NAME | {suite document} or "suites": [...], "every", "top",
// "seeds", "min_connected"}; a resolved spec writes the suites inline, so a stored job needs no
// file. A request names only shipped suites.
void read_validation(Reader& v, Problems& pr, bool allow_files, Experiment& e) {
  Reader r(v.at("validation"), v.path_of("validation"), pr);
  if (!r.expect_object({"suite", "suites", "every", "top", "seeds", "min_connected"})) return;
  auto spec = std::make_shared<ValidationSpec>();
  auto one = [&](const nlohmann::json& doc, const std::string& path) {
    if (doc.is_string()) {
      const std::string name = doc.get<std::string>();
      auto suite = allow_files ? load_suite(beside_document(name)) : load_builtin_suite(name);
      if (!suite.ok())
        r.problem(path, suite.problems.front().message);
      else
        spec->suites.push_back(suite.value);
    } else {
      auto suite = suite_from_json(doc, false);
      for (Problem p : suite.problems) r.problem(join(path, p.path), p.message);
      if (suite.ok()) spec->suites.push_back(suite.value);
    }
  };
  if (r.has("suite") == r.has("suites")) {
    r.problem(r.has("suite") ? "suites" : "suite",
              r.has("suite") ? "give \"suite\" or \"suites\", not both"
                             : "is required (a suite's name, e.g. \"validation_floors\", or "
                               "\"suites\": a list of them)");
  } else if (r.has("suite")) {
    one(r.at("suite"), "suite");
  } else if (!r.at("suites").is_array() || r.at("suites").empty() ||
             r.at("suites").size() > kMaxValidationSuites) {
    r.problem("suites", "must be a list of 1 to " + std::to_string(kMaxValidationSuites) +
                            " suites (names or suite documents)");
  } else {
    for (size_t k = 0; k < r.at("suites").size(); ++k)
      one(r.at("suites")[k], "suites[" + std::to_string(k) + "]");
  }
  read_int(r, "every", spec->every);
  read_int(r, "top", spec->top);
  read_int(r, "seeds", spec->seeds);
  r.number("min_connected", spec->min_connected);
  if (pr.empty()) e.validation = spec;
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

namespace {
// "preset": a shipped job preset as the base, with the document's other keys merged over it (a
// JSON merge patch, RFC 7386: an object merges key by key, null removes a key); the result says
// which preset it came from in "from_preset" (a label, which the resolved spec keeps).
bool merged_over_preset(const json& j, json& out, Problems& pr) {
  const json& p = j.at("preset");
  const EmbeddedFile* f =
      p.is_string() ? find_embedded(builtin_job_files(), p.get<std::string>()) : nullptr;
  if (!f) {
    pr.push_back({"preset", "must be the name of a shipped job preset (" +
                                joined_names(builtin_job_files()) + ")"});
    return false;
  }
  if (j.contains("from_preset")) {
    pr.push_back({"from_preset", "is what a resolved spec says it came from: give \"preset\""});
    return false;
  }
  if (!parse_document(f->text, out, pr)) return false;
  json patch = j;
  patch.erase("preset");
  out.merge_patch(patch);
  out["from_preset"] = p;
  return true;
}
}  // namespace

Result<Experiment> job_from_json(const json& j, bool allow_arena_files, bool check_ranges) {
  if (j.is_object() && j.contains("preset")) {
    json merged;
    Result<Experiment> res;
    if (!merged_over_preset(j, merged, res.problems)) return res;
    return job_from_json(merged, allow_arena_files, check_ranges);
  }
  Result<Experiment> res;
  Experiment& e = res.value;
  Problems& pr = res.problems;
  // the swarm communicates: R&B is on unless a job turns it off
  e.sim.rab.enabled = true;
  Reader r(j, "", pr);
  if (!r.expect_object({"schema_version", "name", "description", "seed", "arena", "arenas", "swarm",
                        "sensors", "controller", "evolution", "evaluation", "fitness", "mapping",
                        "randomisation", "localisation", "robot_model", "output", "from_preset"}))
    return res;
  int64_t version = 0;
  r.integer_in("schema_version", version, kJobSchemaVersion, kJobSchemaVersion, true);
  r.string("name", e.name, false, 64);
  r.string("from_preset", e.preset, false, 64);
  std::string description;
  r.string("description", description, false, 4096);
  if (r.has("seed")) {
    const json& s = r.at("seed");
    if (s.is_number_unsigned() || (s.is_number_integer() && s.get<int64_t>() >= 0))
      e.seed = s.get<uint64_t>();
    else
      r.problem("seed", "must be an integer in [0, 2^64)");
  }

  // arena: a built-in name or an inline arena document; or arenas: a list of those and of
  // generators, for training on many
  bool arena_ok = false;
  if (r.has("arenas")) {
    if (r.has("arena")) {
      r.problem("arena", "give either \"arena\" or \"arenas\", not both");
    } else if (arena_set_from_json(r.at("arenas"), "arenas", allow_arena_files, e.training, pr,
                                   check_ranges)) {
      e.sim.arena = e.training.at(0);
      arena_ok = true;
    }
  } else if (!r.has("arena")) {
    r.problem("arena", "is required (a built-in name or an arena object), or give \"arenas\"");
  } else if (r.at("arena").is_string() && !allow_arena_files &&
             names_a_file(r.at("arena").get<std::string>())) {
    r.problem("arena", "must be a built-in arena name or an inline arena object, not a file path");
  } else if (r.at("arena").is_string()) {
    const std::string name = r.at("arena").get<std::string>();
    auto a = allow_arena_files ? load_arena(beside_document(name)) : load_builtin_arena(name);
    if (a.ok()) {
      e.sim.arena = a.value;
      arena_ok = true;
    } else {
      for (auto p : a.problems) pr.push_back({"arena", to_string(p)});
    }
  } else {
    auto a = arena_from_json(r.at("arena"), "arena", check_ranges);
    if (a.ok()) {
      e.sim.arena = a.value;
      arena_ok = true;
    }
    pr.insert(pr.end(), a.problems.begin(), a.problems.end());
  }

  if (r.has("swarm")) {
    Reader s(r.at("swarm"), "swarm", pr);
    if (s.expect_object({"robots", "wheel_noise_fraction", "wheel_gain", "epuck"})) {
      if (s.has("robots") && s.at("robots").is_array()) {
        // a list of swarm sizes: each trial draws one; the swarm is specified for the largest
        const json& list = s.at("robots");
        bool ok = !list.empty() && list.size() <= static_cast<size_t>(kMaxRobotCounts);
        for (const json& v : list)
          ok = ok && v.is_number_integer() && v.get<int64_t>() >= 1 &&
               v.get<int64_t>() <= kMaxRobots;
        if (!ok) {
          s.problem("robots", "must be an integer or a list of 1 to " +
                                  std::to_string(kMaxRobotCounts) + " integers in [1, " +
                                  std::to_string(kMaxRobots) + "]");
        } else {
          e.robot_counts.clear();
          for (const json& v : list) e.robot_counts.push_back(v.get<int>());
          e.sim.robots = *std::max_element(e.robot_counts.begin(), e.robot_counts.end());
        }
      } else {
        read_int(s, "robots", e.sim.robots);
      }
      s.number("wheel_noise_fraction", e.sim.motors.wheel_noise_fraction);
      s.number("wheel_gain", e.sim.motors.wheel_gain);
      if (s.has("epuck")) {
        Reader ep(s.at("epuck"), "swarm.epuck", pr);
        if (ep.expect_object(
                {"body_radius_m", "wheel_radius_m", "axle_length_m", "max_wheel_speed_rad_s"})) {
          ep.number("body_radius_m", e.sim.epuck.body_radius_m);
          ep.number("wheel_radius_m", e.sim.epuck.wheel_radius_m);
          ep.number("axle_length_m", e.sim.epuck.axle_length_m);
          ep.number("max_wheel_speed_rad_s", e.sim.epuck.max_wheel_speed_rad_s);
        }
      }
    }
  }
  if (r.has("sensors")) {
    Reader s(r.at("sensors"), "sensors", pr);
    if (s.expect_object({"ir", "rab"})) {
      if (s.has("ir")) {
        Reader ir(s.at("ir"), "sensors.ir", pr);
        if (ir.expect_object({"range_m", "noise_scale", "gain", "table"})) {
          ir.number("range_m", e.sim.ir.range_m);
          ir.number("noise_scale", e.sim.ir.noise_scale);
          ir.number("gain", e.sim.ir.gain);
          if (ir.has("table"))
            read_ir_table(ir.at("table"), "sensors.ir.table", e.sim.ir.table, pr);
        }
      }
      if (s.has("rab")) {
        Reader rb(s.at("rab"), "sensors.rab", pr);
        if (rb.expect_object({"enabled", "range_m", "range_noise_sd_m", "bearing_noise_rad",
                              "loss_probability", "occlusion", "range_scale", "range_offset_m"})) {
          rb.number("range_scale", e.sim.rab.range_scale);
          rb.number("range_offset_m", e.sim.rab.range_offset_m);
          rb.boolean("enabled", e.sim.rab.enabled);
          rb.number("range_m", e.sim.rab.range_m);
          rb.number("range_noise_sd_m", e.sim.rab.range_noise_sd_m);
          rb.number("bearing_noise_rad", e.sim.rab.bearing_noise_rad);
          rb.number("loss_probability", e.sim.rab.loss_probability);
          rb.boolean("occlusion", e.sim.rab.occlusion);
        }
      }
    }
  }
  if (r.has("controller")) {
    Reader c(r.at("controller"), "controller", pr);
    if (c.expect_object(
            {"type", "hidden", "rab_inputs", "map_inputs", "weight_bounds", "connectivity"})) {
      std::string type = network_type_name(e.network.type);
      c.string("type", type);
      if (!parse_network_type(type, e.network.type))
        c.problem("type", "must be \"feedforward\" or \"elman\"; got \"" + type + "\"");
      read_int(c, "hidden", e.network.hidden);
      c.boolean("rab_inputs", e.network.rab_inputs);
      if (c.has("map_inputs")) {
        Reader m(c.at("map_inputs"), "controller.map_inputs", pr);
        if (m.expect_object({"sectors", "radius_m"})) {
          read_int(m, "sectors", e.network.map.sectors);
          m.number("radius_m", e.network.map.radius_m);
        }
      }
      e.network.inputs = input_count(e.network);
      c.pair("weight_bounds", e.network.weight_min, e.network.weight_max);
      if (c.has("connectivity")) read_connectivity(c, "connectivity", e.connectivity);
    }
  }
  if (r.has("evolution")) {
    Reader v(r.at("evolution"), "evolution", pr);
    if (v.expect_object({"algorithm", "population", "elite", "mutation_rate", "crossover_rate",
                         "selection", "sigma0", "generations", "initial_genome", "validation",
                         "archive"})) {
      std::string algorithm = algorithm_name(e.optimizer.algorithm);
      v.string("algorithm", algorithm);
      if (!parse_algorithm(algorithm, e.optimizer.algorithm))
        v.problem("algorithm",
                  "must be one of ga, cmaes, xnes, nsga2, map_elites; got \"" + algorithm + "\"");
      v.number("sigma0", e.optimizer.sigma0);
      const bool ga = e.optimizer.algorithm == Algorithm::kGa;
      for (const char* key : {"elite", "mutation_rate", "crossover_rate", "selection"})
        if (!ga && v.has(key)) v.problem(key, "only for algorithm \"ga\"");
      const bool sampler =
          e.optimizer.algorithm == Algorithm::kCmaes || e.optimizer.algorithm == Algorithm::kXnes;
      if (!sampler && v.has("sigma0")) v.problem("sigma0", "only for algorithms cmaes and xnes");
      read_int(v, "population", e.ga.population);
      read_int(v, "elite", e.ga.elite);
      v.number("mutation_rate", e.ga.mutation_rate);
      v.number("crossover_rate", e.ga.crossover_rate);
      std::string selection = "roulette";
      v.string("selection", selection);
      if (selection != "roulette") v.problem("selection", "must be \"roulette\"");
      read_int(v, "generations", e.generations);
      if (v.has("initial_genome")) read_initial_genome(v, pr, e);
      if (v.has("validation")) read_validation(v, pr, allow_arena_files, e);
      if (v.has("archive")) {
        auto archive = std::make_shared<ArchiveSpec>();
        const size_t before = pr.size();
        read_archive(v.at("archive"), v.path_of("archive"), *archive, pr);
        if (pr.size() == before) e.archive = archive;
      }
    }
  }
  if (r.has("evaluation")) {
    Reader v(r.at("evaluation"), "evaluation", pr);
    if (v.expect_object({"trials", "steps", "control_period_s"})) {
      read_int(v, "trials", e.trials);
      read_int(v, "steps", e.steps);
      v.number("control_period_s", e.sim.physics.control_period_s);
    }
  }
  if (r.has("fitness")) {
    Reader f(r.at("fitness"), "fitness", pr);
    if (f.expect_object({"name", "soft_range_m", "max_range_m", "progress", "connected_power"})) {
      std::string name = fitness_name(e.fitness.kind);
      f.string("name", name, true);
      if (!parse_fitness_name(name, e.fitness.kind))
        f.problem("name",
                  "must be one of floreano, floreano_progress, report_final, "
                  "graded_comms, coverage, exploration; got \"" +
                      name + "\"");
      f.number("soft_range_m", e.fitness.soft_range_m);
      f.number("max_range_m", e.fitness.max_range_m);
      f.boolean("progress", e.fitness.progress);
      f.number("connected_power", e.fitness.connected_power);
    }
  }
  if (r.has("mapping")) {
    Reader m(r.at("mapping"), "mapping", pr);
    if (m.expect_object({"resolution_m", "hit_log_odds", "free_log_odds", "min_log_odds",
                         "max_log_odds", "teammate_margin_m"})) {
      m.number("resolution_m", e.mapping.resolution_m);
      read_float(m, "hit_log_odds", e.mapping.hit_log_odds);
      read_float(m, "free_log_odds", e.mapping.free_log_odds);
      read_float(m, "min_log_odds", e.mapping.min_log_odds);
      read_float(m, "max_log_odds", e.mapping.max_log_odds);
      m.number("teammate_margin_m", e.mapping.teammate_margin_m);
    }
  }
  if (r.has("randomisation")) {
    Reader d(r.at("randomisation"), "randomisation", pr);
    Randomisation& dr = e.randomisation;
    if (d.expect_object({"enabled", "ir_gain", "ir_noise_scale", "wheel_gain", "wheel_noise",
                         "rab_range_noise_m", "rab_loss"})) {
      dr.enabled = true;  // (naming the section turns it on unless it says otherwise)
      d.boolean("enabled", dr.enabled);
      d.pair("ir_gain", dr.ir_gain[0], dr.ir_gain[1]);
      d.pair("ir_noise_scale", dr.ir_noise_scale[0], dr.ir_noise_scale[1]);
      d.pair("wheel_gain", dr.wheel_gain[0], dr.wheel_gain[1]);
      d.pair("wheel_noise", dr.wheel_noise[0], dr.wheel_noise[1]);
      d.pair("rab_range_noise_m", dr.rab_range_noise_m[0], dr.rab_range_noise_m[1]);
      d.pair("rab_loss", dr.rab_loss[0], dr.rab_loss[1]);
    }
  }
  if (r.has("localisation"))
    read_localisation(r.at("localisation"), "localisation", e.sim.localisation, pr);
  // a robot's own calibration (swarmmap calibrate): a file from the command line, or inline;
  // applied over "sensors", and written back resolved into them
  if (r.has("robot_model")) {
    const json& m = r.at("robot_model");
    if (m.is_string() && !allow_arena_files) {
      r.problem("robot_model", "must be an inline robot model here (requests name no files)");
    } else {
      Result<RobotModel> model = m.is_string()
                                     ? load_robot_model(beside_document(m.get<std::string>()))
                                     : robot_model_from_json(m, "robot_model");
      if (m.is_string())  // (a file's problems name the file's own keys: under robot_model)
        for (Problem& p : model.problems)
          p = {"robot_model", (p.path.empty() ? "" : p.path + ": ") + p.message};
      pr.insert(pr.end(), model.problems.begin(), model.problems.end());
      if (model.ok()) apply_robot_model(model.value, e.sim);
    }
  }
  if (r.has("output")) {
    Reader o(r.at("output"), "output", pr);
    o.expect_object({});  // nothing configurable yet
  }

  // the engine's own checks, with paths as the job file spells them (fields that failed to read
  // keep their defaults, so this adds no duplicates)
  if (arena_ok && check_ranges) {
    for (Problem p : validate(e)) {
      p.path = job_path(p.path);
      if (p.path.compare(0, 6, "arena.") == 0 && r.has("arena") && r.at("arena").is_string())
        p.path = "arena";
      else if (p.path.compare(0, 6, "arena.") == 0 && r.has("arenas"))
        p.path = "arenas";  // (the problem names the arena)
      pr.push_back(p);
    }
    const double work = static_cast<double>(e.ga.population) * e.trials * e.steps * e.sim.robots;
    // (with a list of swarm sizes, bounded by the largest)
    if (work > kMaxRobotStepsPerGeneration)
      pr.push_back({"evaluation", "population x trials x steps x robots must be at most 2e9"});
  }
  return res;
}

namespace {
std::atomic<uint64_t> g_stored_job_reads{0};

// The upgrades of stored specs: kStoredUpgrades[v - 1] turns a spec of schema version v into
// one of version v + 1; the last entry, the current version's, is none. Version 1 is the only
// one so far: a change of the job format adds its upgrade here, and the stored specs of older
// versions keep reading.
using Upgrade = void (*)(json&);
constexpr Upgrade kStoredUpgrades[] = {nullptr};
static_assert(std::size(kStoredUpgrades) == kJobSchemaVersion, "one upgrade per older version");
}  // namespace

Result<Experiment> read_stored_job(std::string_view spec_json) {
  ++g_stored_job_reads;
  Result<Experiment> res;
  json j;
  if (!parse_document(spec_json, j, res.problems)) return res;
  const int64_t version =
      j.is_object() && j.contains("schema_version") && j["schema_version"].is_number_integer()
          ? j["schema_version"].get<int64_t>()
          : 0;
  if (version < 1 || version > kJobSchemaVersion) {
    res.problems.push_back({"schema_version", "a stored spec of version " +
                                                  std::to_string(version) +
                                                  "; this swarmmap reads versions 1 to " +
                                                  std::to_string(kJobSchemaVersion)});
    return res;
  }
  for (int64_t v = version; v < kJobSchemaVersion; ++v) kStoredUpgrades[v - 1](j);
  return job_from_json(j, false, false);
}

uint64_t stored_job_reads() {
  return g_stored_job_reads.load();
}

Result<Experiment> parse_job(std::string_view text, bool allow_arena_files) {
  return parse_with<Experiment>(text,
                                [&](const json& j) { return job_from_json(j, allow_arena_files); });
}

json job_to_json(const Experiment& e) {
  json j;
  j["schema_version"] = kJobSchemaVersion;
  j["name"] = e.name;
  if (!e.preset.empty()) j["from_preset"] = e.preset;
  j["seed"] = e.seed;
  if (e.training.empty()) {
    j["arena"] = arena_to_json(e.sim.arena);
  } else {
    j["arenas"] = arena_set_to_json(e.training);
  }
  j["swarm"] = {{"robots", e.robot_counts.empty() ? json(e.sim.robots) : json(e.robot_counts)},
                {"wheel_noise_fraction", e.sim.motors.wheel_noise_fraction},
                {"epuck",
                 {{"body_radius_m", e.sim.epuck.body_radius_m},
                  {"wheel_radius_m", e.sim.epuck.wheel_radius_m},
                  {"axle_length_m", e.sim.epuck.axle_length_m},
                  {"max_wheel_speed_rad_s", e.sim.epuck.max_wheel_speed_rad_s}}}};
  j["sensors"] = {{"ir", {{"range_m", e.sim.ir.range_m}, {"noise_scale", e.sim.ir.noise_scale}}},
                  {"rab",
                   {{"enabled", e.sim.rab.enabled},
                    {"range_m", e.sim.rab.range_m},
                    {"range_noise_sd_m", e.sim.rab.range_noise_sd_m},
                    {"bearing_noise_rad", e.sim.rab.bearing_noise_rad},
                    {"loss_probability", e.sim.rab.loss_probability},
                    {"occlusion", e.sim.rab.occlusion}}}};
  j["controller"] = {{"type", network_type_name(e.network.type)},
                     {"hidden", e.network.hidden},
                     {"weight_bounds", {e.network.weight_min, e.network.weight_max}}};
  // fields added after schema 1 are written only when they differ from their default, so a spec
  // that does not use them keeps its text (and spec_hash)
  if (e.network.rab_inputs) j["controller"]["rab_inputs"] = true;
  if (e.network.map.sectors > 0)
    j["controller"]["map_inputs"] = {{"sectors", e.network.map.sectors},
                                     {"radius_m", e.network.map.radius_m}};
  if (e.connectivity.mode != ConnectivityMode::kNone)
    j["controller"]["connectivity"] = connectivity_to_json(e.connectivity);
  j["evolution"] = {{"population", e.ga.population},
                    {"elite", e.ga.elite},
                    {"mutation_rate", e.ga.mutation_rate},
                    {"crossover_rate", e.ga.crossover_rate},
                    {"selection", "roulette"},
                    {"generations", e.generations}};
  if (e.optimizer.algorithm != Algorithm::kGa) {  // (the GA's own fields do not apply)
    j["evolution"] = {{"algorithm", algorithm_name(e.optimizer.algorithm)},
                      {"population", e.ga.population},
                      {"generations", e.generations}};
    if (e.optimizer.algorithm == Algorithm::kCmaes || e.optimizer.algorithm == Algorithm::kXnes)
      j["evolution"]["sigma0"] = e.optimizer.sigma0;
  }
  if (!e.initial_genes.empty())
    j["evolution"]["initial_genome"] = {{"name", e.initial_genome}, {"genes", e.initial_genes}};
  if (e.archive) j["evolution"]["archive"] = archive_to_json(*e.archive);
  if (e.validation) {
    nlohmann::json& v = j["evolution"]["validation"];
    v = {{"every", e.validation->every},
         {"top", e.validation->top},
         {"seeds", e.validation->seeds},
         {"min_connected", e.validation->min_connected}};
    // one suite as "suite", as jobs have written it (their spec hashes stay)
    if (e.validation->suites.size() == 1) {
      v["suite"] = suite_to_json(e.validation->suites[0]);
    } else {
      v["suites"] = nlohmann::json::array();
      for (const BenchmarkSuite& s : e.validation->suites) v["suites"].push_back(suite_to_json(s));
    }
  }
  j["evaluation"] = {{"trials", e.trials},
                     {"steps", e.steps},
                     {"control_period_s", e.sim.physics.control_period_s}};
  j["fitness"] = {{"name", fitness_name(e.fitness.kind)},
                  {"soft_range_m", e.fitness.soft_range_m},
                  {"max_range_m", e.fitness.max_range_m},
                  {"progress", e.fitness.progress}};
  if (e.fitness.connected_power != 0.0) j["fitness"]["connected_power"] = e.fitness.connected_power;
  j["mapping"] = {{"resolution_m", e.mapping.resolution_m},
                  {"hit_log_odds", e.mapping.hit_log_odds},
                  {"free_log_odds", e.mapping.free_log_odds},
                  {"min_log_odds", e.mapping.min_log_odds},
                  {"max_log_odds", e.mapping.max_log_odds},
                  {"teammate_margin_m", e.mapping.teammate_margin_m}};
  if (e.sim.ir.gain != 1.0) j["sensors"]["ir"]["gain"] = e.sim.ir.gain;
  if (!e.sim.ir.table.empty()) j["sensors"]["ir"]["table"] = ir_table_to_json(e.sim.ir.table);
  if (e.sim.rab.range_scale != 1.0) j["sensors"]["rab"]["range_scale"] = e.sim.rab.range_scale;
  if (e.sim.rab.range_offset_m != 0.0)
    j["sensors"]["rab"]["range_offset_m"] = e.sim.rab.range_offset_m;
  if (e.sim.motors.wheel_gain != 1.0) j["swarm"]["wheel_gain"] = e.sim.motors.wheel_gain;
  if (e.randomisation.enabled) {
    const Randomisation& d = e.randomisation;
    auto pair = [](const double* v) { return json::array({v[0], v[1]}); };
    j["randomisation"] = {{"enabled", true},
                          {"ir_gain", pair(d.ir_gain)},
                          {"ir_noise_scale", pair(d.ir_noise_scale)},
                          {"wheel_gain", pair(d.wheel_gain)},
                          {"wheel_noise", pair(d.wheel_noise)},
                          {"rab_range_noise_m", pair(d.rab_range_noise_m)},
                          {"rab_loss", pair(d.rab_loss)}};
  }
  // (written only when not the default, as every field added after schema 1)
  const json localisation = localisation_to_json(e.sim.localisation);
  if (localisation != json(localisation_name(Localisation::kGroundTruth)))
    j["localisation"] = localisation;
  j["output"] = json::object();
  return j;
}

namespace {
Result<Experiment> builtin_job(const std::string& name, const char* hint) {
  if (const EmbeddedFile* f = find_embedded(builtin_job_files(), name)) return parse_job(f->text);
  Result<Experiment> res;
  res.problems.push_back({"", "unknown job preset '" + name + "' (built-in: " +
                                  joined_names(builtin_job_files()) + hint + ")"});
  return res;
}
}  // namespace

Result<Experiment> load_builtin_job(const std::string& name) {
  return builtin_job(name, "");
}

Result<Experiment> load_job(const std::string& arg) {
  Result<Experiment> res;
  if (!names_a_file(arg)) return builtin_job(arg, "; or give a path to a .json file");
  std::string text;
  if (!read_text_file(arg, "job", text, res.problems)) return res;
  const DocumentFolder folder(arg);  // (its arena and robot_model files are beside it)
  return parse_job(text);
}

}  // namespace swarm::config
