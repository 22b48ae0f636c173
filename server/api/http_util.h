// Small pieces every route uses: JSON answers and errors, strict query parameters, page tokens.
// Included only by the api/*.cc files (it brings in httplib.h).
#pragma once

// httplib.h defines _res (resolv.h): keep it out of headers that other code includes
#include <httplib.h>

#include <charconv>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <string>

#include "api/errors.h"
#include "config/json_reader.h"
#include "config/server_json.h"
#include "store/job_state.h"

namespace swarm::api {

using httplib::Request;
using httplib::Response;
using nlohmann::json;

inline constexpr const char* kJson = "application/json";
inline constexpr const char* kId = "([A-Za-z0-9_-]{1,64})";
inline constexpr double kMaxTrajectoryRows =
    5e5;  // robots x steps x runs kept in a replay's result
inline constexpr size_t kTrialCacheBytes = 64u << 20;       // decoded recorded trials
inline constexpr size_t kRosMapCacheBytes = 32u << 20;      // their maps' cells (ROS convention)
inline constexpr size_t kExperimentCacheBytes = 16u << 20;  // jobs' experiments, from their specs

// JSON text of an answer: bytes from the request that are not UTF-8 (a path, a header value
// echoed in an error, one cut at a length limit) become U+FFFD instead of an exception, which
// from an error handler ended the process.
inline std::string json_text(const json& j) {
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

inline void send_json(Response& res, int code, const json& body) {
  res.status = code;
  res.set_content(json_text(body), kJson);
}

// A run's recording (an MCAP file), as a download named `filename`
inline constexpr const char* kMcap = "application/octet-stream";
inline void send_recording(Response& res, const std::string& filename, std::string bytes) {
  res.status = 200;
  res.set_header("Content-Disposition", "attachment; filename=\"" + filename + "\"");
  res.set_content(std::move(bytes), kMcap);
}

inline void send_error(Response& res, const ApiError& e, bool aborted = false) {
  send_json(res, e.code, error_body(e, aborted));
}

// A conflict with the resource's current state (409 FAILED_PRECONDITION) or with another
// request (409 ABORTED).
struct Conflict {
  std::string message;
  bool aborted = false;
};

// What a request's headers already say is wrong with its body (nullopt: read it): a body needs
// Content-Length (chunked request bodies are refused: their length, and so the time they may
// take, is unknown), which must be a plain decimal number within the limit; a request with
// neither has no body.
// (The connection loop, guarded_server.h, answers an announced body over the limit itself.)
inline std::optional<ApiError> refuse_before_body(const Request& req, size_t max_body_bytes) {
  if (req.has_header("Transfer-Encoding"))
    return ApiError{411, "Content-Length required (chunked request bodies are not accepted)", {}};
  // neither Content-Length nor Transfer-Encoding: no body (RFC 9112, 6.3), as curl and most
  // clients send an action without one
  if (!req.has_header("Content-Length")) return std::nullopt;
  const std::string v = req.get_header_value("Content-Length");
  uint64_t n = 0;
  const auto r = std::from_chars(v.data(), v.data() + v.size(), n);
  if (v.empty() || r.ec != std::errc() || r.ptr != v.data() + v.size())
    return ApiError{
        400, "Content-Length must be a decimal number of bytes, got '" + v.substr(0, 32) + "'", {}};
  if (n > max_body_bytes)
    return ApiError{413,
                    "request body of " + v + " bytes is larger than the server's limit of " +
                        std::to_string(max_body_bytes),
                    {}};
  return std::nullopt;
}

// Strict non-negative integer query parameters; absent = fallback.
inline int64_t query_int(const Request& req, const char* name, int64_t fallback, int64_t lo,
                         int64_t hi) {
  if (!req.has_param(name)) return fallback;
  const std::string v = req.get_param_value(name);
  int64_t x = 0;
  const auto r = std::from_chars(v.data(), v.data() + v.size(), x);
  if (r.ec != std::errc() || r.ptr != v.data() + v.size() || x < lo || x > hi)
    throw invalid_field(
        name, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return x;
}

// AIP-158: page_size 0 or absent = the default, larger than the maximum = the maximum.
inline int page_size(const Request& req, const config::ServerLimits& l) {
  const int64_t n = query_int(req, "page_size", 0, 0, INT32_MAX);
  if (n == 0) return l.default_page_size;
  return static_cast<int>(std::min<int64_t>(n, l.max_page_size));
}

// Page tokens are opaque to clients: hex of "<kind>/<position>/<context>", where the context
// (the filter) must be the same as in the request that produced the token.
inline std::string make_token(const std::string& kind, int64_t position,
                              const std::string& context) {
  const std::string plain = kind + "/" + std::to_string(position) + "/" + context;
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned char c : plain) {
    out += hex[c >> 4];
    out += hex[c & 15];
  }
  return out;
}

// The filter of GET /v1/jobs and /v1/replays: empty, or state=NAME (AIP-160's equality on one
// field).
inline std::optional<store::JobState> parse_filter(const std::string& text) {
  static const std::regex re(R"re(^\s*state\s*=\s*"?([A-Za-z]+)"?\s*$)re");
  std::smatch m;
  if (text.find_first_not_of(" \t") == std::string::npos) return std::nullopt;
  if (!std::regex_match(text, m, re))
    throw invalid_field("filter", "must be empty or state=STATE (e.g. state=RUNNING)");
  std::string name = m[1];
  for (char& c : name) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  auto s = store::parse_state(name);
  if (!s)
    throw invalid_field("filter",
                        "unknown state '" + std::string(m[1]) +
                            "' (QUEUED, RUNNING, PAUSED, SUCCEEDED, FAILED or CANCELLED)");
  return s;
}

// order_by of a list (AIP-132): "seq" (submission order, the default) or "seq desc" (newest
// first); "create_time" is the same order.
inline bool newest_first(const Request& req) {
  std::string v = req.has_param("order_by") ? req.get_param_value("order_by") : "";
  for (char& c : v) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  static const std::regex re(R"re(^\s*(?:(seq|create_time)(\s+(asc|desc))?)?\s*$)re");
  std::smatch m;
  if (v.size() > 64 || !std::regex_match(v, m, re))
    throw invalid_field("order_by", "must be seq, seq desc, create_time or create_time desc");
  return m[3] == "desc";
}

inline int64_t read_token(const Request& req, const std::string& kind, const std::string& context) {
  if (!req.has_param("page_token") || req.get_param_value("page_token").empty()) return -1;
  const std::string t = req.get_param_value("page_token");
  const ApiError bad = invalid_field("page_token", "is not a token this list returned");
  if (t.size() % 2 || t.size() > 512) throw bad;
  std::string plain;
  for (size_t i = 0; i < t.size(); i += 2) {
    int v = 0;
    const auto r = std::from_chars(t.data() + i, t.data() + i + 2, v, 16);
    if (r.ec != std::errc() || r.ptr != t.data() + i + 2) throw bad;
    plain += static_cast<char>(v);
  }
  const std::string prefix = kind + "/";
  if (plain.rfind(prefix, 0) != 0) throw bad;
  const size_t slash = plain.find('/', prefix.size());
  if (slash == std::string::npos) throw bad;
  if (plain.substr(slash + 1) != context)
    throw invalid_field("page_token", "was made for a different filter");
  int64_t pos = 0;
  const char* b = plain.data() + prefix.size();
  const char* e = plain.data() + slash;
  const auto r = std::from_chars(b, e, pos);
  if (r.ec != std::errc() || r.ptr != e || pos < 0) throw bad;
  return pos;
}

// The query value of `key` as sent, up to the next '&' and percent-decoded: httplib splits
// values at '=', and a filter is itself "state=RUNNING".
inline std::string raw_query_value(const Request& req, const std::string& key) {
  const size_t q = req.target.find('?');
  if (q == std::string::npos) return "";
  const std::string query = req.target.substr(q + 1);
  for (size_t at = 0; at <= query.size();) {
    size_t amp = query.find('&', at);
    if (amp == std::string::npos) amp = query.size();
    const std::string part = query.substr(at, amp - at);
    if (part.rfind(key + "=", 0) == 0) {
      std::string v = part.substr(key.size() + 1), out;
      for (size_t i = 0; i < v.size(); ++i) {
        int hex = 0;
        if (v[i] == '%' && i + 2 < v.size() &&
            std::from_chars(v.data() + i + 1, v.data() + i + 3, hex, 16).ptr == v.data() + i + 3) {
          out += static_cast<char>(hex);
          i += 2;
        } else {
          out += v[i] == '+' ? ' ' : v[i];
        }
      }
      return out;
    }
    at = amp + 1;
  }
  return "";
}

inline json parse_body(const Request& req) {
  Problems problems;
  json j;
  if (!config::parse_document(req.body, j, problems)) {
    const Problem& p = problems.front();
    if (p.path.empty()) throw invalid("request body: " + p.message);
    throw invalid("request body: " + to_string(p), problems);  // (a key given twice)
  }
  if (!j.is_object()) throw invalid("request body: must be a JSON object");
  return j;
}

inline ApiError invalid_problems(const std::string& what, const Problems& problems) {
  std::string msg = what + ": " + std::to_string(problems.size()) + " problem" +
                    (problems.size() == 1 ? "" : "s") + " (" + to_string(problems.front()) +
                    (problems.size() > 1 ? ", ..." : "") + ")";
  return invalid(msg, problems);
}

}  // namespace swarm::api
