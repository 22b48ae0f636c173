// Benchmark suites (configs/suites/*.json) <-> BenchmarkSuite, strict like every document.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "config/arena_json.h"
#include "swarm/benchmark.h"

namespace swarm::config {

constexpr int kSuiteSchemaVersion = 1;

Result<BenchmarkSuite> suite_from_json(const nlohmann::json& j, bool allow_arena_files = true);
Result<BenchmarkSuite> parse_suite(std::string_view text, bool allow_arena_files = true);
nlohmann::json suite_to_json(const BenchmarkSuite& s);
// The file's JSON Schema, made from its field table (docs/schemas/suite.json).
Schema suite_schema();
std::string suite_fields_markdown();  // (its docs' field table)

// The suites shipped in configs/suites, embedded at build time.
const std::vector<EmbeddedFile>& builtin_suite_files();
std::vector<std::string> builtin_suite_names();
// A suite name or a path to a .json file.
Result<BenchmarkSuite> load_suite(const std::string& name_or_file);
// A built-in suite by name only (what requests may name).
Result<BenchmarkSuite> load_builtin_suite(const std::string& name);

}  // namespace swarm::config
