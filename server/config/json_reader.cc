#include "config/json_reader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <vector>

namespace swarm::config {

namespace {

// Rejects deep nesting before nlohmann's recursive parser sees it.
// Depth and size of the structure, before it is parsed: a document's values cost some 16-50
// bytes each as a JSON value (a megabyte of "[0,0,..." would be 10+ MB per request).
enum class Structure { kOk, kTooDeep, kTooMany };
Structure check_structure(std::string_view text, int max_depth, size_t max_values) {
  int depth = 0;
  size_t values = 0;  // containers and separators: about the values and keys
  bool in_string = false;
  bool escaped = false;
  for (char c : text) {
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) return Structure::kTooDeep;
      ++values;
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (c == ',' || c == ':') {
      if (++values > max_values) return Structure::kTooMany;
    }
  }
  return values > max_values ? Structure::kTooMany : Structure::kOk;
}

// Strict UTF-8 (no overlongs, no surrogates, at most U+10FFFF): JSON text must be UTF-8
// (RFC 8259), and the parser would pass invalid bytes inside strings through.
bool valid_utf8(std::string_view text) {
  const auto* p = reinterpret_cast<const unsigned char*>(text.data());
  const auto* end = p + text.size();
  while (p < end) {
    const unsigned c = *p;
    if (c < 0x80) {
      ++p;
      continue;
    }
    int n = 0;
    unsigned cp = 0, min = 0;
    if ((c & 0xE0) == 0xC0) {
      n = 1, cp = c & 0x1F, min = 0x80;
    } else if ((c & 0xF0) == 0xE0) {
      n = 2, cp = c & 0x0F, min = 0x800;
    } else if ((c & 0xF8) == 0xF0) {
      n = 3, cp = c & 0x07, min = 0x10000;
    } else {
      return false;
    }
    if (end - p <= n) return false;
    for (int k = 1; k <= n; ++k) {
      if ((p[k] & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (p[k] & 0x3F);
    }
    if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    p += n + 1;
  }
  return true;
}

// Levenshtein distance (insertions, deletions, substitutions), for "did you mean".
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string closest_name(const std::string& given, const std::vector<std::string>& names) {
  std::string best;
  size_t best_d = std::max<size_t>(2, given.size() / 3) + 1;  // a typo, not another word
  for (const std::string& n : names) {
    const size_t d = edit_distance(given, n);
    if (d < best_d) best = n, best_d = d;
  }
  return best;
}

bool parse_document(std::string_view text, json& out, Problems& problems, size_t max_bytes,
                    size_t max_values) {
  if (text.size() > max_bytes) {
    problems.push_back({"", "document larger than " + std::to_string(max_bytes) + " bytes"});
    return false;
  }
  if (!valid_utf8(text)) {
    problems.push_back({"", "not valid UTF-8"});
    return false;
  }
  switch (check_structure(text, kMaxNestingDepth, max_values)) {
    case Structure::kTooDeep:
      problems.push_back(
          {"", "nesting deeper than " + std::to_string(kMaxNestingDepth) + " levels"});
      return false;
    case Structure::kTooMany:
      problems.push_back(
          {"", "more than " + std::to_string(kMaxDocumentValues) + " values (keys included)"});
      return false;
    case Structure::kOk:
      break;
  }
  // A key twice in one object is refused, naming it: JSON leaves which one counts undefined, and
  // nlohmann's last-wins would silently drop the other (RFC 8259, 4).
  struct Frame {
    bool array = false;
    size_t index = 0;  // (an array's values seen)
    std::string key;   // (an object's latest key)
    std::set<std::string> keys;
  };
  std::vector<Frame> open;
  std::string duplicate;
  auto where = [&](const std::string& key) {
    std::string path;
    for (size_t k = 0; k + 1 < open.size(); ++k)
      path = open[k].array ? index(path, open[k].index - 1) : join(path, open[k].key);
    return join(path, key);
  };
  auto seen = [&](int, json::parse_event_t event, json& parsed) {
    using E = json::parse_event_t;
    if ((event == E::object_start || event == E::array_start || event == E::value) &&
        !open.empty() && open.back().array)
      ++open.back().index;
    if (event == E::object_start || event == E::array_start) {
      open.push_back({event == E::array_start, 0, {}, {}});
    } else if (event == E::object_end || event == E::array_end) {
      if (!open.empty()) open.pop_back();
    } else if (event == E::key && !open.empty()) {
      const std::string key = parsed.get<std::string>();
      open.back().key = key;
      if (!open.back().keys.insert(key).second && duplicate.empty()) duplicate = where(key);
    }
    return true;
  };
  try {
    out = json::parse(text.begin(), text.end(), seen);
    if (!duplicate.empty()) {
      problems.push_back({duplicate, "is given twice in one object (give each key once)"});
      return false;
    }
  } catch (const json::exception& e) {
    // e.what() reads "[json.exception.parse_error.101] parse error at line 3, column 5: ..."
    std::string what = e.what();
    auto pos = what.find("] ");
    if (pos != std::string::npos) pos += 2;
    problems.push_back(
        {"", "invalid JSON: " + (pos == std::string::npos ? what : what.substr(pos))});
    return false;
  }
  return true;
}

std::string join(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string index(const std::string& parent, size_t i) {
  return parent + "[" + std::to_string(i) + "]";
}

const char* type_name(const json& v) {
  switch (v.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::object:
      return "an object";
    case json::value_t::array:
      return "an array";
    case json::value_t::string:
      return "a string";
    case json::value_t::boolean:
      return "a boolean";
    case json::value_t::binary:
      return "binary";
    case json::value_t::discarded:
      return "invalid";
    default:
      return "a number";
  }
}

const json* Reader::find(const char* key, bool required) {
  if (!has(key)) {
    if (required) problem(key, "is required");
    return nullptr;
  }
  return &j_.at(key);
}

void Reader::problem(const std::string& sub_path, const std::string& message) {
  problems_.push_back({sub_path.empty() ? path_ : join(path_, sub_path), message});
}

bool Reader::expect_object(const std::vector<const char*>& allowed) {
  if (!j_.is_object()) {
    problems_.push_back({path_, std::string("must be an object, got ") + type_name(j_)});
    return false;
  }
  const std::vector<std::string> keys(allowed.begin(), allowed.end());
  for (const auto& item : j_.items()) {
    if (std::find(keys.begin(), keys.end(), item.key()) == keys.end()) {
      std::string list;
      for (const char* k : allowed) list += (list.empty() ? "" : ", ") + std::string(k);
      const std::string near = closest_name(item.key(), keys);
      problems_.push_back({join(path_, item.key()),
                           "unknown key" + (near.empty() ? "" : "; did you mean '" + near + "'?") +
                               " (allowed: " + list + ")"});
    }
  }
  return true;
}

void Reader::number(const char* key, double& out, bool required) {
  const json* found = find(key, required);
  if (!found) return;
  const json& v = *found;
  if (!v.is_number()) {
    problem(key, std::string("must be a number, got ") + type_name(v));
    return;
  }
  const double d = v.get<double>();
  if (!std::isfinite(d)) {
    problem(key, "must be finite");
    return;
  }
  out = d;
}

void Reader::number_in(const char* key, double& out, double lo, double hi, bool required) {
  double v = out;
  const size_t before = problems_.size();
  number(key, v, required);
  if (problems_.size() != before || !has(key)) return;
  if (v < lo || v > hi) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "must be in [%g, %g], got %g", lo, hi, v);
    problem(key, buf);
    return;
  }
  out = v;
}

void Reader::integer_in(const char* key, int64_t& out, int64_t lo, int64_t hi, bool required) {
  const json* found = find(key, required);
  if (!found) return;
  const json& v = *found;
  if (!v.is_number_integer()) {
    if (v.is_number()) {
      // 1e30 or 2.5: a number, but not written as an integer
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.17g", v.get<double>());
      const bool bounded = lo > std::numeric_limits<int32_t>::min() ||
                           hi < std::numeric_limits<int32_t>::max();  // (else the engine's)
      problem(key, "must be an integer (digits only, no fraction or exponent)" +
                       (bounded ? " in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]"
                                : std::string()) +
                       ", got " + buf);
    } else {
      problem(key, std::string("must be an integer, got ") + type_name(v));
    }
    return;
  }
  int64_t x;
  if (v.is_number_unsigned()) {
    const uint64_t u = v.get<uint64_t>();
    if (u > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())) {
      problem(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      return;
    }
    x = static_cast<int64_t>(u);
  } else {
    x = v.get<int64_t>();
  }
  if (x < lo || x > hi) {
    problem(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                     std::to_string(x));
    return;
  }
  out = x;
}

void Reader::boolean(const char* key, bool& out, bool required) {
  const json* found = find(key, required);
  if (!found) return;
  const json& v = *found;
  if (!v.is_boolean()) {
    problem(key, std::string("must be true or false, got ") + type_name(v));
    return;
  }
  out = v.get<bool>();
}

void Reader::string(const char* key, std::string& out, bool required, size_t max_len) {
  const json* found = find(key, required);
  if (!found) return;
  const json& v = *found;
  if (!v.is_string()) {
    problem(key, std::string("must be a string, got ") + type_name(v));
    return;
  }
  const auto& s = v.get_ref<const std::string&>();
  if (s.size() > max_len) {
    problem(key, "must be at most " + std::to_string(max_len) + " characters");
    return;
  }
  out = s;
}

void Reader::pair(const char* key, double& a, double& b, bool required) {
  const json* found = find(key, required);
  if (!found) return;
  const json& v = *found;
  if (!v.is_array() || v.size() != 2) {
    problem(key, std::string("must be an array of two numbers, got ") + type_name(v) +
                     (v.is_array() ? " of " + std::to_string(v.size()) : ""));
    return;
  }
  bool ok = true;
  double out[2];
  for (size_t k = 0; k < 2; ++k) {
    const std::string p = index(key, k);
    if (!v[k].is_number()) {
      problem(p, std::string("must be a number, got ") + type_name(v[k]));
      ok = false;
    } else {
      out[k] = v[k].get<double>();
      if (!std::isfinite(out[k])) {
        problem(p, "must be finite");
        ok = false;
      }
    }
  }
  if (ok) {
    a = out[0];
    b = out[1];
  }
}

}  // namespace swarm::config
