#include "api/request_guard.h"

#include <algorithm>
#include <cctype>

namespace swarm::api {

namespace {
std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}
}  // namespace

std::string host_without_port(const std::string& authority) {
  if (!authority.empty() && authority[0] == '[') {
    const size_t end = authority.find(']');
    return end == std::string::npos ? authority : authority.substr(0, end + 1);
  }
  return authority.substr(0, authority.find(':'));
}

bool is_loopback_host(const std::string& host) {
  const std::string h = lower(host);
  if (h == "localhost" || h == "[::1]" || h == "::1") return true;
  // 127.0.0.0/8, dotted quad only
  if (h.rfind("127.", 0) != 0) return false;
  int dots = 0;
  for (char c : h) {
    if (c == '.')
      ++dots;
    else if (!std::isdigit(static_cast<unsigned char>(c)))
      return false;
  }
  return dots == 3;
}

std::optional<ApiError> refuse_cross_site(const httplib::Request& req, bool loopback_only) {
  const std::string host = req.get_header_value("Host");
  if (loopback_only && !is_loopback_host(host_without_port(host)))
    return ApiError{421,
                    "this server answers only to its loopback names (127.0.0.1, localhost, "
                    "[::1]); the request's Host was '" +
                        host.substr(0, 64) + "'",
                    {}};
  const bool mutating = req.method == "POST" || req.method == "PUT" || req.method == "PATCH" ||
                        req.method == "DELETE";
  if (!mutating) return std::nullopt;
  if (req.has_header("Origin")) {
    const std::string origin = req.get_header_value("Origin");
    const size_t scheme = origin.find("://");
    const std::string authority = scheme == std::string::npos ? "" : origin.substr(scheme + 3);
    if (authority.empty() || lower(authority) != lower(host))
      return ApiError{
          403,
          "cross-origin request refused: Origin '" + origin.substr(0, 64) + "' is not this server",
          {}};
  }
  if (req.method != "DELETE") {
    std::string type = lower(req.get_header_value("Content-Type"));
    type = type.substr(0, type.find(';'));
    type.erase(std::remove(type.begin(), type.end(), ' '), type.end());
    if (type != "application/json")
      return ApiError{415,
                      "Content-Type must be application/json (also for an action without a "
                      "body), got '" +
                          req.get_header_value("Content-Type").substr(0, 64) + "'",
                      {}};
  }
  return std::nullopt;
}

}  // namespace swarm::api
