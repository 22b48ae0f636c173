// The machine-readable contracts, embedded from docs/: the OpenAPI document of the REST API and
// the JSON Schemas of the files swarmmap reads (served under /v1/openapi.json and /v1/schemas/).
#pragma once

#include <vector>

#include "config/arena_json.h"

namespace swarm::config {

// docs/openapi.json, named "openapi"
const std::vector<EmbeddedFile>& builtin_openapi_files();
// docs/schemas/*.json: job, arena, genome, suite, server-config
const std::vector<EmbeddedFile>& builtin_schema_files();

}  // namespace swarm::config
