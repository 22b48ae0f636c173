#include "api/auth.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>

namespace swarm::api {

namespace {
constexpr size_t kMinTokenChars = 16;
constexpr size_t kMaxTokenChars = 4096;

bool mutating(const std::string& method) {
  return method == "POST" || method == "PUT" || method == "PATCH" || method == "DELETE";
}
}  // namespace

bool token_matches(std::string_view given, std::string_view token) {
  // every byte of the longer one is looked at, whatever differs first
  const size_t n = std::max(given.size(), token.size());
  unsigned char diff = given.size() == token.size() ? 0 : 1;
  for (size_t i = 0; i < n; ++i) {
    const unsigned char a = i < given.size() ? static_cast<unsigned char>(given[i]) : 0;
    const unsigned char b = i < token.size() ? static_cast<unsigned char>(token[i]) : 0;
    diff |= static_cast<unsigned char>(a ^ b);
  }
  return diff == 0 && !token.empty();
}

std::string presented_token(const httplib::Request& req) {
  const std::string auth = req.get_header_value("Authorization");
  // "Bearer TOKEN"; the scheme is case-insensitive (RFC 7235, 2.1) and may be followed by more
  // than one space
  constexpr std::string_view kBearer = "bearer";
  const size_t scheme_end = auth.find(' ');
  if (scheme_end == kBearer.size() &&
      std::equal(kBearer.begin(), kBearer.end(), auth.begin(),
                 [](char a, char b) { return a == std::tolower(static_cast<unsigned char>(b)); })) {
    const size_t start = auth.find_first_not_of(' ', scheme_end);
    if (start != std::string::npos) return auth.substr(start);
  }
  if (req.method == "GET" && req.has_param("access_token"))
    return req.get_param_value("access_token");
  return "";
}

bool needs_token(const httplib::Request& req, const AuthPolicy& policy) {
  if (policy.token.empty()) return false;
  if (mutating(req.method)) return true;
  if (!policy.reads || req.path == "/v1/auth") return false;  // (which says what is needed)
  return req.path.rfind("/v1/", 0) == 0 || req.path == "/metrics";
}

std::optional<ApiError> refuse_unauthenticated(const httplib::Request& req,
                                               const AuthPolicy& policy) {
  if (!needs_token(req, policy)) return std::nullopt;
  const std::string given = presented_token(req);
  if (given.empty())
    return ApiError{401,
                    std::string(mutating(req.method) ? "this call" : "reading") +
                        " needs the server's token: send 'Authorization: Bearer TOKEN'",
                    {}};
  if (!token_matches(given, policy.token))
    return ApiError{401, "the token presented is not the server's", {}};
  return std::nullopt;
}

std::string www_authenticate(const httplib::Request& req) {
  return presented_token(req).empty() ? "Bearer realm=\"swarmmapd\""
                                      : "Bearer realm=\"swarmmapd\", error=\"invalid_token\"";
}

bool read_token_file(const std::string& path, std::string& token, std::string& error) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) {
    error = "token file " + path + " is not a readable file";
    return false;
  }
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) {
    error = "token file " + path + " is empty or unreadable";
    return false;
  }
  const size_t a = line.find_first_not_of(" \t\r");
  const size_t b = line.find_last_not_of(" \t\r");
  token = a == std::string::npos ? "" : line.substr(a, b - a + 1);
  if (token.size() < kMinTokenChars || token.size() > kMaxTokenChars) {
    error = "token file " + path + ": the token must have " + std::to_string(kMinTokenChars) +
            " to " + std::to_string(kMaxTokenChars) + " characters, it has " +
            std::to_string(token.size());
    return false;
  }
  for (char c : token)
    if (c <= ' ' || c > '~') {
      error = "token file " + path + ": the token must be printable ASCII without spaces";
      return false;
    }
  if (st.st_mode & (S_IRWXG | S_IRWXO))
    std::fprintf(stderr, "swarmmapd: warning: token file %s is readable by others (chmod 600)\n",
                 path.c_str());
  return true;
}

}  // namespace swarm::api
