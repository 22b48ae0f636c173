// API errors in the AIP-193 shape: {"error": {"code", "status", "message", "details"}}, each
// detail naming a field. Messages never carry stack traces or file system paths.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "swarm/base.h"

namespace swarm::api {

struct ApiError {
  int code = 500;
  std::string message;
  Problems fields;               // -> details [{"field", "description"}]
  const char* status = nullptr;  // the canonical status when not the code's own (DATA_LOSS)
};

// The canonical status name of an HTTP code: 400 INVALID_ARGUMENT, 404 NOT_FOUND, ...; 409 is
// FAILED_PRECONDITION unless `aborted` (a conflict with another request).
const char* status_name(int code, bool aborted = false);
nlohmann::json error_body(const ApiError& e, bool aborted = false);

inline ApiError invalid(const std::string& message, Problems fields = {}) {
  return {400, message, std::move(fields)};
}
inline ApiError invalid_field(const std::string& field, const std::string& description) {
  return {400, field + ": " + description, {{field, description}}};
}
inline ApiError not_found(const std::string& what) {
  return {404, what + " not found", {}};
}
// A write the storage refused: 507 Insufficient Storage when the disk or the database quota is
// full, 503 for another storage failure (both pass when the storage recovers).
inline ApiError storage_unavailable(bool full, const std::string& reason) {
  return {full ? 507 : 503,
          std::string(full ? "insufficient storage" : "storage unavailable") +
              ": the request could not be saved (" + reason + "); try again later",
          {}};
}

// A stored record that fails its checksum (store::DataLoss): 500 DATA_LOSS naming it.
inline ApiError data_loss(const std::string& record, const std::string& message) {
  return {500, message, {{"record", record}}, "DATA_LOSS"};
}

}  // namespace swarm::api
