// Arena files (configs/arenas/*.json) <-> ArenaSpec, and the catalog of built-in arenas.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "config/json_reader.h"
#include "swarm/arena.h"
#include "swarm/base.h"

namespace swarm::config {

constexpr int kArenaSchemaVersion = 1;

// Parses and validates an arena document; every problem is reported with its path.
Result<ArenaSpec> parse_arena(std::string_view text);
// The path of an arena file's key for an engine problem's path (validate(ArenaSpec) names the
// engine's fields: x_min_m -> bounds_m.x, spawn.yaw_min_rad -> spawn.yaw_deg, ...).
std::string arena_path(const std::string& engine_path);
// Reads an arena from an already parsed JSON value (paths are prefixed with `path`). Without
// `check_ranges` only its structure is checked, not the engine's rules (a stored spec's arena:
// a rule tightened later must not make a stored job unreadable).
Result<ArenaSpec> arena_from_json(const nlohmann::json& j, const std::string& path = "",
                                  bool check_ranges = true);
// The canonical document of an arena (round-trips through parse_arena).
nlohmann::json arena_to_json(const ArenaSpec& arena);
// The arena file's JSON Schema (docs/schemas/arena.json) and the docs' field table, from the
// arena's field table (arena_json.cc).
Schema arena_schema();
std::string arena_fields_markdown();

// The arenas shipped in configs/arenas, embedded in the binary at build time.
struct EmbeddedFile {
  std::string name;  // file name without .json
  std::string_view text;
};
const std::vector<EmbeddedFile>& builtin_arena_files();
std::vector<std::string> builtin_arena_names();

// For every kind of embedded file (arenas, jobs, suites, genomes): the one named `name` (null if
// none), their names in order, and those names joined for a message ("a, b, c").
const EmbeddedFile* find_embedded(const std::vector<EmbeddedFile>& files, const std::string& name);
std::vector<std::string> embedded_names(const std::vector<EmbeddedFile>& files);
std::string joined_names(const std::vector<EmbeddedFile>& files);

// Resolves a built-in arena name, or reads a JSON file when the argument is a path (contains a
// '/' or ends in ".json"). Problems name the argument.
Result<ArenaSpec> load_arena(const std::string& name_or_file);
// A built-in arena by name only (for documents from the network: no files).
Result<ArenaSpec> load_builtin_arena(const std::string& name);

}  // namespace swarm::config
