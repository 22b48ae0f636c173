// The job file's fields (configs/jobs/*.json), each described once: job_from_json reads by this
// table, job_to_json writes by it, and the JSON Schema (docs/schemas/job.json), the mapping of
// the engine's problem paths and the field table of docs/file-formats.md are made from it.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "config/field_table.h"
#include "swarm/evaluation.h"

namespace swarm::config {

// How a document is read: from a file (arena, suite and robot-model files may be named, beside
// it) or from the network (built-in names only); with the engine's range checks or without (a
// stored spec's structure only).
struct JobReading {
  bool allow_files = true;
  bool check_ranges = true;
};

const Table<Experiment>& job_table(JobReading reading = {});
// What a job that says nothing of a field runs with (the swarm talks: R&B is on).
const Experiment& job_defaults();

// The job file's JSON Schema, as served at /v1/schemas/job.json.
Schema job_schema();
// The docs' field table (docs/file-formats.md, between its job-fields markers).
std::string job_fields_markdown();

// The job file's path for a path of validate(Experiment), which names the Experiment's fields
// (sim.robots -> swarm.robots, network.hidden -> controller.hidden, sim.arena.x_min_m ->
// arena.bounds_m.x, ...), from the table.
std::string job_path(const std::string& engine_path);
// job_path for the document `doc` it came from: a problem of an arena given by name (or in a
// list) names that arena's key, not keys inside it.
std::string job_problem_path(const nlohmann::json& doc, const std::string& engine_path);
// What the engine does not bound and a server must: the robot-steps of one generation.
Problems job_limits(const Experiment& e);
// Whether the job's arena (or arenas) was read: no problem lies under either.
bool arenas_read(const Problems& problems);

}  // namespace swarm::config
