#include "config/contract_files.h"

#include "config/genome_json.h"
#include "config/job_table.h"
#include "config/replay_json.h"
#include "config/robot_model_json.h"
#include "config/server_json.h"
#include "config/suite_json.h"

namespace swarm::config {

namespace {
// each kind the code makes a schema for, once: its schema and its docs' field table
struct MadeKind {
  const char* name;
  Schema (*schema)();
  std::string (*markdown)();
};
constexpr MadeKind kMadeKinds[] = {
    {"job", job_schema, job_fields_markdown},
    {"arena", arena_schema, arena_fields_markdown},
    {"genome", genome_schema, genome_fields_markdown},
    {"suite", suite_schema, suite_fields_markdown},
    {"server-config", server_config_schema, server_config_fields_markdown},
    {"robot-model", robot_model_schema, robot_model_fields_markdown},
    {"replay-request", replay_request_schema, replay_request_fields_markdown},
};

const MadeKind* made_kind(const std::string& kind) {
  for (const MadeKind& k : kMadeKinds)
    if (kind == k.name) return &k;
  return nullptr;
}
}  // namespace

std::vector<std::string> generated_schema_kinds() {
  std::vector<std::string> out;
  for (const MadeKind& k : kMadeKinds) out.push_back(k.name);
  return out;
}

std::optional<Schema> generated_schema(const std::string& kind) {
  const MadeKind* k = made_kind(kind);
  if (!k) return std::nullopt;
  return k->schema();
}

std::optional<std::string> generated_fields_markdown(const std::string& kind) {
  const MadeKind* k = made_kind(kind);
  if (!k || !k->markdown) return std::nullopt;
  return k->markdown();
}

}  // namespace swarm::config
