// Bearer-token authentication (RFC 6750): an optional token, required for every mutating call
// and, if the operator says so, for reads too. The token is compared in constant time.
#pragma once

#include <httplib.h>

#include <optional>
#include <string>
#include <string_view>

#include "api/errors.h"

namespace swarm::api {

struct AuthPolicy {
  std::string token;   // empty: no authentication (the cross-site checks still apply)
  bool reads = false;  // also for GET /v1/... and /metrics (never /healthz or the dashboard)
};

// Equal strings, in a time that depends on the lengths only.
bool token_matches(std::string_view given, std::string_view token);

// The token a request presents: "Authorization: Bearer T", or for a GET the query parameter
// access_token=T (EventSource and <img> cannot set headers). Empty if none.
std::string presented_token(const httplib::Request& req);

// Whether the request needs the token under the policy.
bool needs_token(const httplib::Request& req, const AuthPolicy& policy);

// Why the request is refused (nullopt: it may go on): 401 without a token or with a wrong one.
// The caller adds the WWW-Authenticate header (www_authenticate()).
std::optional<ApiError> refuse_unauthenticated(const httplib::Request& req,
                                               const AuthPolicy& policy);
std::string www_authenticate(const httplib::Request& req);

// Reads a token file: its first line without surrounding white space, at least 16 characters
// of printable ASCII without spaces. False with `error` naming the problem.
bool read_token_file(const std::string& path, std::string& token, std::string& error);

}  // namespace swarm::api
