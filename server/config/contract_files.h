// The machine-readable contracts, embedded from docs/: the OpenAPI document of the REST API and
// the JSON Schemas of the files swarmmap reads (served under /v1/openapi.json and /v1/schemas/).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "config/arena_json.h"
#include "config/json_reader.h"

namespace swarm::config {

// docs/openapi.json, named "openapi"
const std::vector<EmbeddedFile>& builtin_openapi_files();
// docs/schemas/*.json: job, arena, genome, suite, server-config, robot-model, replay-request
const std::vector<EmbeddedFile>& builtin_schema_files();

// The schemas the code makes (contract_files.cc), by kind: job, arena, genome, suite,
// server-config and robot-model from their field tables, replay-request from its reader's names
// and limits; nullopt for another kind. A test keeps docs/schemas/ equal to them.
std::optional<Schema> generated_schema(const std::string& kind);
// Their kinds, in that order.
std::vector<std::string> generated_schema_kinds();
// The docs' field table of a kind made from a field table (all but replay-request).
std::optional<std::string> generated_fields_markdown(const std::string& kind);

}  // namespace swarm::config
