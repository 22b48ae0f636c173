#include "config/suite_json.h"

#include "config/job_json.h"
#include "config/json_reader.h"

namespace swarm::config {

Result<BenchmarkSuite> suite_from_json(const json& j, bool allow_arena_files) {
  Result<BenchmarkSuite> res;
  BenchmarkSuite& s = res.value;
  Problems& pr = res.problems;
  Reader r(j, "", pr);
  if (!r.expect_object({"schema_version", "name", "description", "arenas", "seeds", "robots",
                        "steps", "rab_range_m"}))
    return res;
  int64_t version = 0;
  r.integer_in("schema_version", version, kSuiteSchemaVersion, kSuiteSchemaVersion, true);
  r.string("name", s.name, true, 64);
  r.string("description", s.description, false, 4096);
  if (!r.has("arenas"))
    r.problem("arenas", "is required");
  else
    arena_set_from_json(r.at("arenas"), "arenas", allow_arena_files, s.arenas, pr);
  if (!r.has("seeds") || !r.at("seeds").is_array()) {
    r.problem("seeds", "must be an array of integers in [0, 2^63)");
  } else {
    const json& seeds = r.at("seeds");
    for (size_t i = 0; i < seeds.size(); ++i) {
      if (!seeds[i].is_number_integer() ||
          (!seeds[i].is_number_unsigned() && seeds[i].get<int64_t>() < 0))
        pr.push_back({index("seeds", i), "must be an integer in [0, 2^63)"});
      else
        s.seeds.push_back(seeds[i].get<uint64_t>());
    }
  }
  int64_t v = s.robots;
  r.integer_in("robots", v, 1, kMaxRobots);
  s.robots = static_cast<int>(v);
  v = s.steps;
  r.integer_in("steps", v, 1, kMaxSteps);
  s.steps = static_cast<int>(v);
  r.number_in("rab_range_m", s.rab_range_m, 0.0, 10.0);
  if (pr.empty()) {
    Problems more = validate(s);
    pr.insert(pr.end(), more.begin(), more.end());
  }
  return res;
}

Result<BenchmarkSuite> parse_suite(std::string_view text, bool allow_arena_files) {
  return parse_with<BenchmarkSuite>(
      text, [&](const json& j) { return suite_from_json(j, allow_arena_files); });
}

json suite_to_json(const BenchmarkSuite& s) {
  return {{"schema_version", kSuiteSchemaVersion},
          {"name", s.name},
          {"description", s.description},
          {"arenas", arena_set_to_json(s.arenas)},
          {"seeds", s.seeds},
          {"robots", s.robots},
          {"steps", s.steps},
          {"rab_range_m", s.rab_range_m}};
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
