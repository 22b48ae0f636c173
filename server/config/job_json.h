// Job files (configs/jobs/*.json) <-> Experiment: strict, every problem listed by its path.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "config/arena_json.h"
#include "config/arena_set_json.h"
#include "config/connectivity_json.h"
#include "config/job_table.h"
#include "swarm/evaluation.h"

namespace swarm::config {

constexpr int kJobSchemaVersion = 1;
// a generation may not ask for more simulated robot-steps than this (population x trials x
// steps x robots); the report's settings need 2e6
constexpr double kMaxRobotStepsPerGeneration = 2e9;
// POST /v1/jobs's request_id (beside the spec): 1 to 128 of these characters
constexpr size_t kMaxRequestIdBytes = 128;
constexpr const char* kRequestIdPattern = "^[A-Za-z0-9._:-]+$";

// Parses and validates a job document. With allow_arena_files false (documents from the
// network), "arena" must be a built-in name or an inline arena, never a path to read.
Result<Experiment> parse_job(std::string_view text, bool allow_arena_files = true);
// check_ranges false: the structure and types only, without the engine's range checks (for
// specs the store holds, which were valid when submitted: read_stored_job).
Result<Experiment> job_from_json(const nlohmann::json& j, bool allow_arena_files = true,
                                 bool check_ranges = true);

// A job spec as the store holds it (job_to_json of a spec valid when it was submitted), read
// through the upgrades of its schema version and never through the range checks, which a
// later swarmmap may tighten: a job stays readable, and its generations served, whatever the
// validator says of new submissions. Refuses a spec of a newer schema version, or one whose
// structure is damaged.
Result<Experiment> read_stored_job(std::string_view spec_json);
// How many stored specs this process has read (a test's evidence that pictures read none).
uint64_t stored_job_reads();
// The fully resolved document: every field, the arena inline (round-trips through parse_job).
nlohmann::json job_to_json(const Experiment& e);

// The job presets shipped in configs/jobs, embedded at build time.
const std::vector<EmbeddedFile>& builtin_job_files();
// A preset name or a path to a .json file (as load_arena).
Result<Experiment> load_job(const std::string& name_or_file);
// A built-in preset by name only (what requests may name: never a path).
Result<Experiment> load_builtin_job(const std::string& name);

}  // namespace swarm::config
