#include "api/errors.h"

namespace swarm::api {

const char* status_name(int code, bool aborted) {
  switch (code) {
    case 400:
      return "INVALID_ARGUMENT";
    case 401:
      return "UNAUTHENTICATED";
    case 403:
      return "PERMISSION_DENIED";
    case 404:
      return "NOT_FOUND";
    case 405:
      return "UNIMPLEMENTED";
    case 408:
      return "DEADLINE_EXCEEDED";
    case 409:
      return aborted ? "ABORTED" : "FAILED_PRECONDITION";
    case 411:
    case 413:
    case 415:
    case 421:
    case 431:
      return "INVALID_ARGUMENT";
    case 429:
      return "RESOURCE_EXHAUSTED";
    case 503:
      return "UNAVAILABLE";
    case 507:
      return "RESOURCE_EXHAUSTED";
    default:
      return code >= 500 ? "INTERNAL" : "UNKNOWN";
  }
}

nlohmann::json error_body(const ApiError& e, bool aborted) {
  nlohmann::json details = nlohmann::json::array();
  for (const Problem& p : e.fields)
    details.push_back({{"@type", "type.googleapis.com/google.rpc.BadRequest.FieldViolation"},
                       {"field", p.path},
                       {"description", p.message}});
  nlohmann::json err = {{"code", e.code},
                        {"status", e.status ? e.status : status_name(e.code, aborted)},
                        {"message", e.message}};
  if (!details.empty()) err["details"] = details;
  return {{"error", err}};
}

}  // namespace swarm::api
