#include "config/job_json.h"

#include <algorithm>
#include <atomic>
#include <climits>
#include <fstream>
#include <iterator>
#include <utility>

#include "config/job_table.h"
#include "config/json_reader.h"

namespace swarm::config {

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
  res.value = job_defaults();
  Problems& pr = res.problems;
  Reader r(j, "", pr);
  if (!read_table(r, job_table({allow_arena_files, check_ranges}), res.value)) return res;

  // the engine's own checks, with paths as the job file spells them (fields that failed to read
  // keep their defaults, so this adds no duplicates); not of a job without its arena
  const Experiment& e = res.value;
  if (arenas_read(pr) && check_ranges) {
    for (Problem p : validate(e)) pr.push_back({job_problem_path(j, p.path), p.message});
    for (const Problem& p : job_limits(e)) pr.push_back(p);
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
  return write_table(job_table(), e, job_defaults());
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
