// The job file's field table: the schema and the docs it makes are the ones the repository
// holds, each key is described once, and what it reads, writes and maps agrees with itself.
#include "config/job_table.h"
#include "config/contract_files.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "config/arena_json.h"
#include "config/job_json.h"

namespace swarm::config {
namespace {

std::string source_file(const std::string& path) {
  std::ifstream in(std::string(SWARM_SOURCE_DIR) + "/" + path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

template <class T>
void collect_keys(const Table<T>& t, const std::string& prefix, std::vector<std::string>& paths,
                  std::set<std::string>& keys) {
  std::set<std::string> here;
  for (const Field<T>& f : t.fields) {
    EXPECT_TRUE(here.insert(f.key).second) << "key " << f.key << " twice in " << prefix;
    paths.push_back(join(prefix, f.key));
    keys.insert(f.key);
    if (f.type == FieldType::kSection) collect_keys(*f.section, join(prefix, f.key), paths, keys);
  }
}

TEST(JobTable, TheSchemasInDocsAreTheOnesTheCodeMakes) {
  // (regenerate with: build/swarmmap schema KIND > docs/schemas/KIND.json)
  for (const std::string& kind : generated_schema_kinds())
    EXPECT_EQ(source_file("docs/schemas/" + kind + ".json"), generated_schema(kind)->dump(2) + "\n")
        << kind;
  EXPECT_EQ(generated_schema_kinds(),
            (std::vector<std::string>{"job", "arena", "genome", "suite", "server-config",
                                      "robot-model", "replay-request"}));
}

TEST(JobTable, TheDocsFieldTablesAreTheOnesTheTablesMake) {
  for (const auto& [kind, page] : {std::pair<std::string, std::string>{"job", "file-formats.md"},
                                   {"arena", "file-formats.md"},
                                   {"robot-model", "file-formats.md"},
                                   {"genome", "file-formats.md"},
                                   {"suite", "file-formats.md"},
                                   {"server-config", "operations.md"},
                                   {"replay-request", "rest-api.md"}}) {
    const std::string doc = source_file("docs/" + page);
    const std::string table = *generated_fields_markdown(kind);
    const std::string begin =
        "<!-- " + kind + "-fields: swarmmap schema " + kind + " --markdown -->\n";
    const std::string end = "<!-- " + kind + "-fields end -->";
    const size_t a = doc.find(begin), b = doc.find(end);
    ASSERT_NE(a, std::string::npos) << kind;
    ASSERT_NE(b, std::string::npos) << kind;
    EXPECT_EQ(doc.substr(a + begin.size(), b - a - begin.size()), table) << kind;
  }
}

TEST(JobTable, EachKeyOnceAndTheReaderSpellsNone) {
  std::vector<std::string> paths;
  std::set<std::string> keys;
  collect_keys(job_table(), "", paths, keys);
  EXPECT_GE(paths.size(), 80u);
  // job_json.cc reads and writes by the table: of the job's keys it spells only those of the
  // document as a whole (a preset's merge, a stored spec's version)
  const std::string reader = source_file("server/config/job_json.cc");
  const std::set<std::string> whole_document = {"preset", "from_preset", "schema_version"};
  for (const std::string& k : keys) {
    if (whole_document.count(k)) continue;
    EXPECT_EQ(reader.find("\"" + k + "\""), std::string::npos)
        << "job_json.cc spells \"" << k << "\"";
  }
}

TEST(JobTable, EveryFieldTheEngineChecksMapsToItsKey) {
  // a problem of validate(Experiment) at a field's member path comes back at the field's key
  EXPECT_EQ(job_path("sim.ir.range_m"), "sensors.ir.range_m");
  EXPECT_EQ(job_path("sim.motors.wheel_noise_fraction"), "swarm.wheel_noise_fraction");
  EXPECT_EQ(job_path("sim.physics.control_period_s"), "evaluation.control_period_s");
  EXPECT_EQ(job_path("ga.population"), "evolution.population");
  EXPECT_EQ(job_path("optimizer.population"), "evolution.population");
  EXPECT_EQ(job_path("network.map_inputs.sectors"), "controller.map_inputs.sectors");
  EXPECT_EQ(job_path("network.weight_bounds"), "controller.weight_bounds");
  EXPECT_EQ(job_path("robot_counts"), "swarm.robots");
  EXPECT_EQ(job_path("sim.ir.table[3].value"), "sensors.ir.table[3].value");
  EXPECT_EQ(job_path("connectivity.safe_fraction"), "controller.connectivity.safe_fraction");
  EXPECT_EQ(job_path("initial_genes"), "evolution.initial_genome");
  EXPECT_EQ(job_path("validation.seeds"), "evolution.validation.seeds");
  EXPECT_EQ(job_path("sim.arena.x_min_m"), "arena.bounds_m.x");
  EXPECT_EQ(job_path("training.size"), "arenas");
  // and a field out of its range, read from a file, is named by its key
  for (const auto& [key, value, path] : std::vector<std::tuple<std::string, json, std::string>>{
           {"/sensors/ir/range_m", 0.9, "sensors.ir.range_m"},
           {"/evolution/mutation_rate", -1, "evolution.mutation_rate"},
           {"/controller/hidden", -4, "controller.hidden"},
           {"/evaluation/trials", -7, "evaluation.trials"},
           {"/mapping/resolution_m", 1e12, "mapping.resolution_m"},
           {"/evolution/population", 0, "evolution.population"}}) {
    json doc = job_to_json(load_builtin_job("quick").value);
    doc[json::json_pointer(key)] = value;
    const Result<Experiment> r = job_from_json(doc);
    ASSERT_FALSE(r.ok()) << key;
    bool named = false;
    for (const Problem& p : r.problems) named = named || p.path == path;
    EXPECT_TRUE(named) << key << ": " << to_string(r.problems.front());
  }
}

TEST(JobTable, AFieldGivenWhereItDoesNotApplyIsNamed) {
  json doc = job_to_json(load_builtin_job("quick").value);
  doc["evolution"]["algorithm"] = "cmaes";
  doc["evolution"]["sigma0"] = 0.2;  // (cmaes's own) but the GA's elite stays
  const Result<Experiment> r = job_from_json(doc);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.problems.front().path, "evolution.elite");
  EXPECT_EQ(r.problems.front().message, "only for algorithm \"ga\"");
}

TEST(JobTable, EveryShippedPresetWritesWhatItReads) {
  for (const EmbeddedFile& f : builtin_job_files()) {
    const Result<Experiment> e = load_builtin_job(f.name);
    ASSERT_TRUE(e.ok()) << f.name;
    const json written = job_to_json(e.value);
    const Result<Experiment> back = job_from_json(written);
    ASSERT_TRUE(back.ok()) << f.name << ": " << to_string(back.problems.front());
    EXPECT_EQ(job_to_json(back.value), written) << f.name;
  }
}

TEST(JobTable, EnumsTakeTheEngineNamesInOrder) {
  const Table<Experiment>& t = job_table();
  const Field<Experiment>* fitness = nullptr;
  for (const auto& f : t.fields)
    if (f.key == "fitness") fitness = &f.section->fields.front();
  ASSERT_NE(fitness, nullptr);
  ASSERT_EQ(fitness->type, FieldType::kEnum);
  ASSERT_EQ(fitness->names.size(), 6u);
  for (size_t k = 0; k < fitness->names.size(); ++k)
    EXPECT_EQ(fitness->names[k], fitness_name(static_cast<FitnessKind>(k)));
}

// Every bound the served schemas state is the one the reader and validate() hold (both read the
// engine's Range constants): a bounded number's ends are taken, and a step beyond either end is
// refused at its own key. Each field is tried on the first shipped document where it applies.
struct Bound {
  std::string pointer;  // "/sensors/ir/range_m"; a pair's element: "/bounds_m/x" and its index
  int item = -1;        // the element of a [min, max] pair, or -1
  bool integer = false;
  Schema limits;  // minimum, maximum, exclusiveMinimum, exclusiveMaximum
};

void bounded(const Schema& s, const std::string& pointer, std::vector<Bound>& out) {
  if (!s.is_object()) return;
  if (s.contains("properties"))
    for (const auto& [key, sub] : s["properties"].items()) bounded(sub, pointer + "/" + key, out);
  const auto has_limits = [](const Schema& x) {
    return x.contains("minimum") || x.contains("maximum") || x.contains("exclusiveMinimum") ||
           x.contains("exclusiveMaximum");
  };
  const std::string type = s.contains("type") && s["type"].is_array()
                               ? s["type"][0].get<std::string>()
                               : s.value("type", std::string());
  if ((type == "number" || type == "integer") && has_limits(s))
    out.push_back({pointer, -1, type == "integer", s});
  if (type == "array" && s.value("minItems", 0) == 2 && s.value("maxItems", 0) == 2 &&
      s.contains("items") && has_limits(s["items"]))
    for (int k = 0; k < 2; ++k)
      out.push_back({pointer, k, s["items"].value("type", "") == "integer", s["items"]});
}

// A value a step beyond `b` (outward: `up` beyond a maximum), as a float field stores it too.
double beyond(double b, bool up, bool integer) {
  if (integer) return up ? b + 1 : b - 1;
  const double step = std::max(std::fabs(b) * 1e-6, 1e-9);
  return up ? b + step : b - step;
}

std::string dotted(const Bound& b) {
  std::string path = b.pointer.substr(1);
  for (char& c : path)
    if (c == '/') c = '.';
  return path;
}

bool named_at(const Problems& problems, const std::string& path) {
  for (const Problem& p : problems)
    if (p.path == path) return true;
  return false;
}

void expect_bounds_hold(const Schema& schema, const std::vector<json>& documents,
                        const std::function<Problems(const json&)>& read,
                        const std::set<std::string>& rule_at_the_end, size_t at_least) {
  std::vector<Bound> bounds;
  bounded(schema, "", bounds);
  EXPECT_GE(bounds.size(), at_least);
  for (const Bound& b : bounds) {
    const std::string path = dotted(b);
    // a document with the field at `v` (a pair's other element left inside)
    auto with = [&](const json& base, double v) {
      json doc = base;
      const json::json_pointer at(b.pointer);
      if (b.item < 0) {
        doc[at] = b.integer ? json(static_cast<int64_t>(v)) : json(v);
      } else {
        // (the other element just inside it, so that min < max and a short span hold)
        json pair = json::array({v, v});
        pair[1 - b.item] = b.item == 0 ? v + 1e-3 : v - 1e-3;
        doc[at] = pair;
      }
      return doc;
    };
    for (const bool upper : {false, true}) {
      const char* closed_key = upper ? "maximum" : "minimum";
      const char* open_key = upper ? "exclusiveMaximum" : "exclusiveMinimum";
      if (!b.limits.contains(closed_key) && !b.limits.contains(open_key)) continue;
      // (a pair's min at the top or its max at the bottom leaves no room for the other)
      if (b.item == (upper ? 0 : 1)) continue;
      const bool open = b.limits.contains(open_key);
      const double end = b.limits[open ? open_key : closed_key].get<double>();
      if (std::fabs(end) > 9007199254740992.0) continue;  // (an integer type's own span)
      const double inside = open ? beyond(end, !upper, b.integer) : end;
      const double outside = open ? end : beyond(end, upper, b.integer);
      // (the first document it leaves valid; else the first it leaves valid at its key)
      const json* base = nullptr;
      for (const json& d : documents)
        if (read(with(d, inside)).empty()) {
          base = &d;
          break;
        }
      for (const json& d : documents)
        if (!base && !named_at(read(with(d, inside)), path)) base = &d;
      if (rule_at_the_end.count(path) && upper) continue;  // (a rule between fields ends it)
      ASSERT_NE(base, nullptr) << path << " = " << inside << " is refused in every document";
      EXPECT_TRUE(named_at(read(with(*base, outside)), path))
          << path << " = " << outside << " is taken, beyond the schema's " << closed_key;
    }
  }
}

TEST(JobTable, TheSchemasBoundsAreTheEnginesOwn) {
  std::vector<json> jobs;
  for (const EmbeddedFile& f : builtin_job_files())
    jobs.push_back(job_to_json(load_builtin_job(f.name).value));
  // (elite's and the validation seeds' upper ends are the population's and the suites')
  expect_bounds_hold(
      job_schema(), jobs, [](const json& d) { return job_from_json(d).problems; },
      {"evolution.elite", "evolution.validation.seeds"}, 50);
  std::vector<json> arenas;
  for (const EmbeddedFile& f : builtin_arena_files())
    arenas.push_back(arena_to_json(load_builtin_arena(f.name).value));
  expect_bounds_hold(
      arena_schema(), arenas, [](const json& d) { return arena_from_json(d).problems; }, {}, 6);
}

}  // namespace
}  // namespace swarm::config
