// Defences against other web pages and DNS rebinding, for a server without authentication:
// a browser lets any page send "simple" cross-site POSTs (text/plain, forms) without asking the
// server first, and a rebound DNS name makes a foreign page same-origin with us.
#pragma once

#include <httplib.h>

#include <optional>
#include <string>

#include "api/errors.h"

namespace swarm::api {

// True for the names of this machine's loopback interface (127.0.0.0/8, ::1, localhost).
bool is_loopback_host(const std::string& host);

// The host part of a Host header or an origin's authority ("[::1]:8080" -> "[::1]").
std::string host_without_port(const std::string& authority);

// Why the request is refused (nullopt: serve it):
// - with `loopback_only` (the server listens on a loopback address), a Host that is not a
//   loopback name: a page whose DNS name was rebound to 127.0.0.1 (421);
// - a mutating method (POST, PUT, PATCH, DELETE) from another origin: an Origin header whose
//   authority is not the Host (403);
// - a POST, PUT or PATCH whose Content-Type is not application/json (415): such a request cannot
//   come cross-site without a CORS preflight, which this server never grants.
std::optional<ApiError> refuse_cross_site(const httplib::Request& req, bool loopback_only);

}  // namespace swarm::api
