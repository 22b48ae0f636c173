#include "config/contract_files.h"

#include "config/genome_json.h"
#include "config/job_table.h"
#include "config/replay_json.h"
#include "config/robot_model_json.h"
#include "config/server_json.h"
#include "config/suite_json.h"

namespace swarm::config {

std::vector<std::string> generated_schema_kinds() {
  return {"job", "arena", "genome", "suite", "server-config", "robot-model", "replay-request"};
}

std::optional<Schema> generated_schema(const std::string& kind) {
  if (kind == "job") return job_schema();
  if (kind == "arena") return arena_schema();
  if (kind == "genome") return genome_schema();
  if (kind == "suite") return suite_schema();
  if (kind == "server-config") return server_config_schema();
  if (kind == "robot-model") return robot_model_schema();
  if (kind == "replay-request") return replay_request_schema();
  return std::nullopt;
}

std::optional<std::string> generated_fields_markdown(const std::string& kind) {
  if (kind == "job") return job_fields_markdown();
  if (kind == "arena") return arena_fields_markdown();
  if (kind == "genome") return genome_fields_markdown();
  if (kind == "suite") return suite_fields_markdown();
  if (kind == "server-config") return server_config_fields_markdown();
  if (kind == "robot-model") return robot_model_fields_markdown();
  return std::nullopt;
}

}  // namespace swarm::config
