#include "config/job_entries.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>

#include "config/archive_json.h"
#include "config/arena_json.h"
#include "config/arena_set_json.h"
#include "config/connectivity_json.h"
#include "config/genome_json.h"
#include "config/job_json.h"
#include "config/localisation_json.h"
#include "config/robot_model_json.h"
#include "config/suite_json.h"

namespace swarm::config {

using nlohmann::json;
using E = Experiment;

namespace {
json never_written(const E&) {
  return nullptr;
}
// a shipped suite's name, a suite file's path or a suite document
json one_or_suite() {
  return {{"oneOf",
           {{{"anyOf", {{{"enum", embedded_names(builtin_suite_files())}}, file_path_schema()}}},
            {{"$ref", "suite.json"}}}}};
}
}  // namespace

// "preset" is merged before the table is read (merged_over_preset): the table only names it.
JobField preset_entry() {
  return custom<E>(
      "preset", "name", {}, {{"enum", embedded_names(builtin_job_files())}}, [](Reader&, E&) {},
      never_written,
      "A shipped job preset as the base: the document's other keys are merged over it (a JSON "
      "merge patch, RFC 7386: objects key by key, null removes a key). The stored spec says "
      "which in from_preset. With it, schema_version and the arena may come from the preset.");
}

JobField schema_version_entry() {
  return custom<E>(
      "schema_version", "integer", {}, {{"const", kJobSchemaVersion}},
      [](Reader& r, E&) {
        int64_t version = 0;
        r.integer_in("schema_version", version, kJobSchemaVersion, kJobSchemaVersion, true);
      },
      [](const E&) { return json(kJobSchemaVersion); },
      "The job format's version: 1. Required unless the document gives preset.");
}

JobField seed_entry() {
  return custom<E>(
      "seed", "integer", {"seed"},
      {{"type", "integer"}, {"minimum", 0}, {"maximum", std::numeric_limits<uint64_t>::max()}},
      [](Reader& r, E& e) {
        const json& s = r.at("seed");
        if (s.is_number_unsigned() || (s.is_number_integer() && s.get<int64_t>() >= 0))
          e.seed = s.get<uint64_t>();
        else
          r.problem("seed", "must be an integer in [0, 2^64)");
      },
      [](const E& e) { return json(e.seed); },
      "The job seed: every trial's, the optimiser's and the first population's streams derive "
      "from it.");
}

// arena: a built-in name or an inline arena document (or, in a file, an arena file's path)
JobField arena_entry(JobReading reading) {
  return custom<E>(
      "arena", "name or arena", {"sim.arena"},
      Schema::parse(
          R"json({"oneOf": [{"$ref": "#/$defs/arena_name"}, {"$ref": "arena.json"}]})json"),
      [reading](Reader& r, E& e) {
        if (r.has("arenas"))
          return r.problem("arena", "give either \"arena\" or \"arenas\", not both");
        const json& v = r.at("arena");
        if (!v.is_string()) {
          auto a = arena_from_json(v, "arena", reading.check_ranges);
          if (a.ok()) e.sim.arena = a.value;
          for (const Problem& p : a.problems) r.problems().push_back(p);
          return;
        }
        const std::string name = v.get<std::string>();
        if (!reading.allow_files && names_a_file(name))
          return r.problem("arena",
                           "must be a built-in arena name or an inline arena object, not a file "
                           "path");
        auto a = reading.allow_files ? load_arena(beside_document(name)) : load_builtin_arena(name);
        if (a.ok()) e.sim.arena = a.value;
        for (const Problem& p : a.problems) r.problem("arena", to_string(p));
      },
      [](const E& e) { return e.training.empty() ? arena_to_json(e.sim.arena) : json(); },
      "The arena every trial runs in: a built-in name (swarmmap arenas lists them; on the command "
      "line also an arena file) or an inline arena. Give this or arenas.");
}

JobField arenas_entry(JobReading reading) {
  return custom<E>(
      "arenas", "list of names, arenas and generators", {"training"}, arena_set_schema(),
      [reading](Reader& r, E& e) {
        if (r.has("arena")) return;  // (the arena's problem)
        if (arena_set_from_json(r.at("arenas"), "arenas", reading.allow_files, e.training,
                                r.problems(), reading.check_ranges))
          e.sim.arena = e.training.at(0);
      },
      [](const E& e) { return e.training.empty() ? json() : arena_set_to_json(e.training); },
      "Training arenas instead of one: names, inline arenas and generators; each trial runs in "
      "one drawn by (seed, generation, trial).");
}

// a swarm size, or a list of sizes each trial draws one of (the swarm is specified for the
// largest)
JobField robots_entry() {
  Schema schema = {{"oneOf",
                    {{{"type", "integer"}, {"minimum", 1}, {"maximum", kMaxRobots}},
                     {{"type", "array"},
                      {"minItems", 1},
                      {"maxItems", kMaxRobotCounts},
                      {"items", {{"type", "integer"}, {"minimum", 1}, {"maximum", kMaxRobots}}}}}}};
  return custom<E>(
      "robots", "integer or list", {"sim.robots", "robot_counts"}, schema,
      [](Reader& s, E& e) {
        if (!s.at("robots").is_array()) {
          int64_t v = e.sim.robots;
          s.integer_in("robots", v, INT32_MIN, INT32_MAX);  // (the range is the engine's)
          e.sim.robots = static_cast<int>(v);
          return;
        }
        const json& list = s.at("robots");
        bool ok = !list.empty() && list.size() <= static_cast<size_t>(kMaxRobotCounts);
        for (const json& v : list)
          ok = ok && v.is_number_integer() && v.get<int64_t>() >= 1 &&
               v.get<int64_t>() <= kMaxRobots;
        if (!ok)
          return s.problem("robots", "must be an integer or a list of 1 to " +
                                         std::to_string(kMaxRobotCounts) + " integers in [1, " +
                                         std::to_string(kMaxRobots) + "]");
        e.robot_counts.clear();
        for (const json& v : list) e.robot_counts.push_back(v.get<int>());
        e.sim.robots = *std::max_element(e.robot_counts.begin(), e.robot_counts.end());
      },
      [](const E& e) { return e.robot_counts.empty() ? json(e.sim.robots) : json(e.robot_counts); },
      "Swarm size, or a list of sizes each trial draws from.");
}

JobField ir_table_entry() {
  JobField f = custom<E>(
      "table", "list of rows", {"sim.ir.table"}, ir_table_schema(),
      [](Reader& r, E& e) {
        read_ir_table(r.at("table"), r.path_of("table"), e.sim.ir.table, r.problems());
      },
      [](const E& e) { return e.sim.ir.table.empty() ? json() : ir_table_to_json(e.sim.ir.table); },
      "The sensors' distance -> reading table (rows from 0 m, readings falling strictly); "
      "default: Webots' e-puck table. A robot model's re-fit (swarmmap calibrate).");
  return f;
}

JobField connectivity_entry() {
  return std::move(
             custom<E>(
                 "connectivity", "mode or object", {"connectivity"}, connectivity_schema(),
                 [](Reader& r, E& e) { read_connectivity(r, "connectivity", e.connectivity); },
                 [](const E& e) { return connectivity_to_json(e.connectivity); },
                 "The connectivity layer every robot's controller runs under "
                 "(docs/connectivity.md): a mode name or an object; needs R&B."))
      .written_when([](const E& e) { return e.connectivity.mode != ConnectivityMode::kNone; });
}

JobField selection_entry() {
  return custom<E>(
      "selection", "`roulette`", {}, {{"const", "roulette"}},
      [](Reader& r, E&) {
        std::string selection = "roulette";
        r.string("selection", selection);
        if (selection != "roulette") r.problem("selection", "must be \"roulette\"");
      },
      [](const E&) { return json("roulette"); }, "GA: selection (roulette).");
}

// a shipped genome's name, grown into this job's network (which may add inputs: grow_genes); or,
// as a resolved spec writes it, {"name", "genes"} with the genes in this network's layout. Only
// shipped names: a request names no file.
JobField initial_genome_entry() {
  Schema schema = Schema::parse(R"json({"oneOf": [{"enum": []},
      {"type": "object", "additionalProperties": false, "required": ["genes"],
       "properties": {"name": {"type": "string", "maxLength": 256},
                      "genes": {"type": "array",
                                "items": {"type": "number", "minimum": 0, "maximum": 1}}}}]})json");
  schema["oneOf"][0]["enum"] = embedded_names(builtin_genome_files());  // (requests name no file)
  return custom<E>(
      "initial_genome", "name or object", {"initial_genes"}, schema,
      [](Reader& v, E& e) {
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
        Reader r(g, v.path_of("initial_genome"), v.problems());
        if (r.expect_object({"name", "genes"})) {
          r.string("name", e.initial_genome);
          read_genes(r, "genes", e.network, e.initial_genes);
        }
      },
      [](const E& e) {
        return e.initial_genes.empty()
                   ? json()
                   : json{{"name", e.initial_genome}, {"genes", e.initial_genes}};
      },
      "Start from a shipped genome (grown into this network); a resolved spec writes "
      "{\"name\", \"genes\"} with the genes in [0, 1] in this network's layout.");
}

const Table<ValidationSpec>& validation_table() {
  using V = ValidationSpec;
  auto none = [](Reader&, V&) {};  // (the suites are validation_entry's: they need the reading)
  auto no_write = [](const V&) { return json(); };
  static const Table<V> table{
      "A champion chosen on validation (docs/evolution.md): every `every` generations the top "
      "`top` genomes by training fitness (CMA-ES and xNES: also the samples' centroid) run on "
      "each suite's first `seeds` seeds; a candidate's score is its mean coverage while "
      "connected averaged over the suites, its connected fraction the lowest suite's mean; the "
      "champion is the best score among the eligible (connected fraction >= min_connected).",
      {
          custom<V>("suite", "name or suite", {}, one_or_suite(), none, no_write,
                    "A shipped suite's name (a job file may give a path), or a suite document "
                    "(a resolved spec writes it inline). Give suite or suites."),
          custom<V>("suites", "list of suites", {},
                    {{"type", "array"},
                     {"minItems", 1},
                     {"maxItems", kMaxValidationSuites},
                     {"items", one_or_suite()}},
                    none, no_write,
                    "Several suites at once (e.g. 4, 8 and 16 robots), each as suite takes it."),
          field<V>("every", SWARM_AT(every),
                   "Generations between two validations (the last generation is always "
                   "validated).")
              .in(kValidationEveryRange),
          field<V>("top", SWARM_AT(top), "Genomes by training fitness.").in(kValidationTopRange),
          field<V>("seeds", SWARM_AT(seeds),
                   "Each suite's first seeds (at most as many as the suite with fewest has).")
              .in(kValidationSeedsRange),
          field<V>("min_connected", SWARM_AT(min_connected),
                   "A candidate below this mean connected fraction is not eligible.")
              .in(kMinConnectedRange),
      }};
  return table;
}

JobField validation_entry(JobReading reading) {
  Schema schema = table_schema(validation_table(), ValidationSpec{});
  schema.erase("description");
  schema["oneOf"] = Schema::parse(R"json([{"required": ["suite"], "not": {"required": ["suites"]}},
      {"required": ["suites"], "not": {"required": ["suite"]}}])json");
  return custom<E>(
      "validation", "object", {"validation"}, schema,
      [reading](Reader& v, E& e) {
        Reader r(v.at("validation"), v.path_of("validation"), v.problems());
        const size_t before = r.problems().size();
        auto spec = std::make_shared<ValidationSpec>();
        if (!read_table(r, validation_table(), *spec)) return;
        auto one = [&](const json& doc, const std::string& path) {
          Result<BenchmarkSuite> suite;
          if (doc.is_string()) {
            const std::string name = doc.get<std::string>();
            suite =
                reading.allow_files ? load_suite(beside_document(name)) : load_builtin_suite(name);
            if (!suite.ok()) return r.problem(path, suite.problems.front().message);
          } else {
            suite = suite_from_json(doc, false);
            for (Problem p : suite.problems) r.problem(join(path, p.path), p.message);
          }
          if (suite.ok()) spec->suites.push_back(suite.value);
        };
        if (r.has("suite") == r.has("suites")) {
          r.problem(r.has("suite") ? "suites" : "suite",
                    r.has("suite") ? "give \"suite\" or \"suites\", not both"
                                   : "is required (a suite's name, e.g. \"validation_floors\", "
                                     "or \"suites\": a list of them)");
        } else if (r.has("suite")) {
          one(r.at("suite"), "suite");
        } else if (!r.at("suites").is_array() || r.at("suites").empty() ||
                   r.at("suites").size() > kMaxValidationSuites) {
          r.problem("suites", "must be a list of 1 to " + std::to_string(kMaxValidationSuites) +
                                  " suites (names or suite documents)");
        } else {
          for (size_t k = 0; k < r.at("suites").size(); ++k)
            one(r.at("suites")[k], index("suites", k));
        }
        if (r.problems().size() == before) e.validation = spec;
      },
      [](const E& e) {
        if (!e.validation) return json();
        json v = write_table(validation_table(), *e.validation, ValidationSpec{});
        // one suite as "suite", as jobs have written it (their spec hashes stay)
        if (e.validation->suites.size() == 1) {
          v["suite"] = suite_to_json(e.validation->suites[0]);
        } else {
          v["suites"] = json::array();
          for (const BenchmarkSuite& s : e.validation->suites)
            v["suites"].push_back(suite_to_json(s));
        }
        return v;
      },
      validation_table().doc.c_str());
}

JobField archive_entry() {
  return custom<E>(
      "archive", "object", {"archive"}, archive_schema(),
      [](Reader& v, E& e) {
        auto archive = std::make_shared<ArchiveSpec>();
        const size_t before = v.problems().size();
        read_archive(v.at("archive"), v.path_of("archive"), *archive, v.problems());
        if (v.problems().size() == before) e.archive = archive;
      },
      [](const E& e) { return e.archive ? archive_to_json(*e.archive) : json(); },
      "MAP-Elites' grid (algorithm map_elites only): the best genome per cell of 1 to 3 "
      "behaviour descriptors, each a mean over a genome's trials (docs/evolution.md).");
}

JobField localisation_entry() {
  return custom<E>(
      "localisation", "mode or object", {"sim.localisation"}, localisation_schema(),
      [](Reader& r, E& e) {
        read_localisation(r.at("localisation"), "localisation", e.sim.localisation, r.problems());
      },
      [](const E& e) {
        // (written only when not the default, as every field added after schema 1)
        const json j = localisation_to_json(e.sim.localisation);
        return j == json(localisation_name(Localisation::kGroundTruth)) ? json() : j;
      },
      "Where the robots believe they are: what the shared mapper and the map-aware inputs use "
      "(docs/localisation.md). A mode name, or an object with the mode and the error "
      "parameters.");
}

// a robot's own calibration (swarmmap calibrate): a file from the command line, or inline;
// applied over "sensors", and written back resolved into them
JobField robot_model_entry(JobReading reading) {
  return custom<E>(
      "robot_model", "file or robot model", {},
      Schema::parse(R"json({"oneOf": [{"type": "string"}, {"$ref": "robot-model.json"}]})json"),
      [reading](Reader& r, E& e) {
        const json& m = r.at("robot_model");
        if (m.is_string() && !reading.allow_files)
          return r.problem("robot_model",
                           "must be an inline robot model here (requests name no files)");
        Result<RobotModel> model = m.is_string()
                                       ? load_robot_model(beside_document(m.get<std::string>()))
                                       : robot_model_from_json(m, "robot_model");
        if (m.is_string())  // (a file's problems name the file's own keys: under robot_model)
          for (Problem& p : model.problems)
            p = {"robot_model", (p.path.empty() ? "" : p.path + ": ") + p.message};
        r.problems().insert(r.problems().end(), model.problems.begin(), model.problems.end());
        if (model.ok()) apply_robot_model(model.value, e.sim);
      },
      never_written,
      "A robot's own calibration (swarmmap calibrate, docs/reality-gap.md), applied over "
      "sensors; a robot-model file on the command line, or inline. A stored spec carries it "
      "resolved into sensors.ir.table and sensors.rab.");
}

}  // namespace swarm::config
