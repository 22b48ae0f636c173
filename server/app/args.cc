#include "app/args.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace swarm::app {

Args::Args(const std::vector<std::string>& argv, const std::vector<std::string>& with_value,
           const std::vector<std::string>& switches) {
  auto listed = [](const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  };
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a.size() < 3 || a.compare(0, 2, "--") != 0)
      throw UsageError("unexpected argument '" + a + "'");
    std::string name = a.substr(2);
    std::string value;
    bool inline_value = false;
    const auto eq = name.find('=');
    if (eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      inline_value = true;
    }
    if (listed(switches, name)) {
      if (inline_value) throw UsageError("--" + name + " takes no value");
      flags_[name] = true;
    } else if (listed(with_value, name)) {
      if (!inline_value) {
        if (i + 1 >= argv.size()) throw UsageError("--" + name + " needs a value");
        value = argv[++i];
      }
      if (values_.count(name)) throw UsageError("--" + name + " given twice");
      values_[name] = value;
    } else {
      throw UsageError("unknown option --" + name);
    }
  }
}

std::string Args::str(const std::string& name, const std::string& fallback) const {
  auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

std::string Args::required(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw UsageError("--" + name + " is required");
  if (it->second.empty()) throw UsageError("--" + name + " must not be empty");
  return it->second;
}

int64_t parse_integer(const std::string& t, const std::string& what, int64_t lo, int64_t hi) {
  const std::string range = " in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (t.empty() || t.size() > 20)
    throw UsageError(what + ": expected an integer" + range + ", got '" + t + "'");
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(t.c_str(), &end, 10);
  if (errno != 0 || end != t.c_str() + t.size())
    throw UsageError(what + ": expected an integer" + range + ", got '" + t + "'");
  if (v < lo || v > hi) throw UsageError(what + ": must be" + range + ", got " + t);
  return v;
}

double parse_number(const std::string& t, const std::string& what, double lo, double hi) {
  char range[96];
  std::snprintf(range, sizeof range, " in [%g, %g]", lo, hi);
  errno = 0;
  char* end = nullptr;
  const double v = t.empty() ? 0.0 : std::strtod(t.c_str(), &end);
  if (t.empty() || errno != 0 || end != t.c_str() + t.size() || !std::isfinite(v))
    throw UsageError(what + ": expected a number" + range + ", got '" + t + "'");
  if (v < lo || v > hi) throw UsageError(what + ": must be" + std::string(range) + ", got " + t);
  return v;
}

int64_t Args::integer(const std::string& name, int64_t fallback, int64_t lo, int64_t hi) const {
  auto it = values_.find(name);
  return it == values_.end() ? fallback : parse_integer(it->second, "--" + name, lo, hi);
}

uint64_t Args::u64(const std::string& name, uint64_t fallback) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  const std::string& t = it->second;
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(t.c_str(), &end, 10);
  if (t.empty() || t[0] == '-' || errno != 0 || end != t.c_str() + t.size())
    throw UsageError("--" + name + ": expected an integer in [0, 2^64), got '" + t + "'");
  return v;
}

double Args::number(const std::string& name, double fallback, double lo, double hi) const {
  auto it = values_.find(name);
  return it == values_.end() ? fallback : parse_number(it->second, "--" + name, lo, hi);
}

namespace {
std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    const size_t pos = s.find(sep, start);
    out.push_back(s.substr(start, pos == std::string::npos ? std::string::npos : pos - start));
    if (pos == std::string::npos) break;
    start = pos + 1;
  }
  return out;
}
}  // namespace

std::vector<int64_t> Args::integer_list(const std::string& name,
                                        const std::vector<int64_t>& fallback, int64_t lo,
                                        int64_t hi, size_t max_items) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  const auto parts = split(it->second, ',');
  if (parts.size() > max_items)
    throw UsageError("--" + name + ": at most " + std::to_string(max_items) + " values");
  std::vector<int64_t> out;
  for (const auto& p : parts) out.push_back(parse_integer(p, "--" + name, lo, hi));
  return out;
}

std::vector<std::string> Args::names(const std::string& name, const std::string& fallback,
                                     size_t max_items) const {
  std::vector<std::string> out;
  for (std::string& p : split(str(name, fallback), ','))
    if (!p.empty()) out.push_back(std::move(p));
  if (out.size() > max_items)
    throw UsageError("--" + name + ": at most " + std::to_string(max_items) + " names");
  return out;
}

std::vector<double> Args::number_list(const std::string& name, size_t count, double lo,
                                      double hi) const {
  const auto parts = split(required(name), ',');
  if (parts.size() != count)
    throw UsageError("--" + name + ": expected " + std::to_string(count) +
                     " comma-separated numbers, got '" + str(name, "") + "'");
  std::vector<double> out;
  for (const auto& p : parts) out.push_back(parse_number(p, "--" + name, lo, hi));
  return out;
}

bool Args::on_off(const std::string& name, bool fallback) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  if (it->second == "on") return true;
  if (it->second == "off") return false;
  throw UsageError("--" + name + ": expected 'on' or 'off', got '" + it->second + "'");
}

}  // namespace swarm::app
