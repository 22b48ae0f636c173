#include "config/suite_json.h"

#include <cstdint>
#include <limits>

#include "config/arena_set_json.h"
#include "config/field_table.h"
#include "config/job_json.h"
#include "config/json_reader.h"

namespace swarm::config {

namespace {

using S = BenchmarkSuite;

// (one table per reading: whether the arenas may name files)
Table<S> make_suite_table(bool allow_arena_files) {
  Table<S> t;
  t.doc =
      "A benchmark suite: the arenas and seeds swarmmap benchmark runs each contender on "
      "(configs/suites/*.json).";
  t.fields.push_back(custom<S>(
                         "schema_version", "1", {}, {{"const", kSuiteSchemaVersion}},
                         [](Reader& r, S&) {
                           int64_t version = 0;
                           r.integer_in("schema_version", version, kSuiteSchemaVersion,
                                        kSuiteSchemaVersion);
                         },
                         [](const S&) { return json(kSuiteSchemaVersion); }, "Always 1.")
                         .is_required());
  t.fields.push_back(text<S>("name", SWARM_AT(name), 64, "The suite's name.").is_required());
  t.fields.push_back(text<S>("description", SWARM_AT(description), 4096, "Free text."));
  t.fields.push_back(custom<S>(
                         "arenas", "list", {"arenas"}, arena_set_schema(),
                         [allow_arena_files](Reader& r, S& s) {
                           arena_set_from_json(r.at("arenas"), "arenas", allow_arena_files,
                                               s.arenas, r.problems());
                         },
                         [](const S& s) { return arena_set_to_json(s.arenas); },
                         "Names, inline arenas and generators, as a job's arenas.")
                         .is_required());
  Schema seeds = {
      {"type", "array"},
      {"minItems", 1},
      {"maxItems", kMaxSuiteSeeds},
      {"items",
       {{"type", "integer"}, {"minimum", 0}, {"maximum", std::numeric_limits<uint64_t>::max()}}}};
  t.fields.push_back(
      custom<S>(
          "seeds", "list of integers", {"seeds"}, seeds,
          [](Reader& r, S& s) {
            const json& list = r.at("seeds");
            if (!list.is_array())
              return r.problem("seeds", "must be an array of integers in [0, 2^63)");
            for (size_t i = 0; i < list.size(); ++i)
              if (!list[i].is_number_integer() ||
                  (!list[i].is_number_unsigned() && list[i].get<int64_t>() < 0))
                r.problems().push_back({index("seeds", i), "must be an integer in [0, 2^63)"});
              else
                s.seeds.push_back(list[i].get<uint64_t>());
          },
          [](const S& s) { return json(s.seeds); }, "Simulation seeds, run in every arena.")
          .is_required());
  t.fields.push_back(ranged<S>("robots", SWARM_AT(robots), kRobotsRange, "Swarm size."));
  t.fields.push_back(ranged<S>("steps", SWARM_AT(steps), kStepsRange, "Control steps per run."));
  t.fields.push_back(ranged<S>("rab_range_m", SWARM_AT(rab_range_m), BenchmarkSuite::kRabRangeRange,
                               "R&B range (0: the controller's job's own).")
                         .unit_is("m"));
  return t;
}

const Table<S>& suite_table(bool allow_arena_files) {
  static const Table<S> tables[2] = {make_suite_table(false), make_suite_table(true)};
  return tables[allow_arena_files ? 1 : 0];
}

}  // namespace

Result<BenchmarkSuite> suite_from_json(const json& j, bool allow_arena_files) {
  Result<BenchmarkSuite> res;
  Reader r(j, "", res.problems);
  if (!read_table(r, suite_table(allow_arena_files), res.value)) return res;
  if (res.problems.empty()) res.problems = validate(res.value);
  return res;
}

Schema suite_schema() {
  Schema out = document_schema("suite.json", "swarmmap benchmark suite", suite_table(true), S{});
  out["$defs"] = {{"arena_name", arena_name_schema()}};
  return out;
}

std::string suite_fields_markdown() {
  return fields_markdown(suite_table(true), S{});
}

Result<BenchmarkSuite> parse_suite(std::string_view text, bool allow_arena_files) {
  return parse_with<BenchmarkSuite>(
      text, [&](const json& j) { return suite_from_json(j, allow_arena_files); });
}

json suite_to_json(const BenchmarkSuite& s) {
  return write_table(suite_table(true), s, S{});
}

std::vector<std::string> builtin_suite_names() {
  return embedded_names(builtin_suite_files());
}

Result<BenchmarkSuite> load_builtin_suite(const std::string& name) {
  if (const EmbeddedFile* f = find_embedded(builtin_suite_files(), name))
    return parse_suite(f->text);
  Result<BenchmarkSuite> res;
  res.problems.push_back(
      {"", "unknown suite '" + name + "' (built-in: " + joined_names(builtin_suite_files()) + ")"});
  return res;
}

Result<BenchmarkSuite> load_suite(const std::string& arg) {
  if (!names_a_file(arg)) return load_builtin_suite(arg);
  Result<BenchmarkSuite> res;
  std::string text;
  if (!read_text_file(arg, "suite", text, res.problems)) return res;
  const DocumentFolder folder(arg);  // (its arena files are beside it)
  return parse_suite(text);
}

}  // namespace swarm::config
