// A job's "arenas": a list of built-in names, inline arena objects and generator objects.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "config/json_reader.h"
#include "swarm/evaluation.h"

namespace swarm::config {

// False, with problems under `path`, when any entry is bad. Without `check_ranges`, the
// structure only (a stored spec's list; see arena_from_json).
bool arena_set_from_json(const nlohmann::json& list, const std::string& path,
                         bool allow_arena_files, ArenaSet& out, Problems& problems,
                         bool check_ranges = true);
nlohmann::json arena_set_to_json(const ArenaSet& set);
// Its JSON Schema (arenas by name, arena.json's documents, generators). Names refer to
// #/$defs/arena_name, which job_schema defines as arena_name_schema().
Schema arena_set_schema();
Schema arena_name_schema();

}  // namespace swarm::config
