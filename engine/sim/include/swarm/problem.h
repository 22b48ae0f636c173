// Validation results: every problem with the path of the field it concerns.
#pragma once

#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace swarm {

struct Problem {
  std::string path;     // JSON-pointer-like, e.g. "obstacles[2].size_m[0]"
  std::string message;  // e.g. "must be > 0"
};

using Problems = std::vector<Problem>;

inline std::string to_string(const Problem& p) {
  return p.path.empty() ? p.message : p.path + ": " + p.message;
}

// Prefixes every problem's path, e.g. "arena" + "obstacles[0]" -> "arena.obstacles[0]".
inline void prefix_paths(Problems& problems, const std::string& prefix) {
  for (auto& p : problems) {
    if (p.path.empty() || p.path[0] == '[')
      p.path = prefix + p.path;
    else
      p.path = prefix + "." + p.path;
  }
}

// The check most ranges need: a finite v with lo <= v <= hi.
inline bool finite_in(double v, double lo, double hi) {
  return std::isfinite(v) && v >= lo && v <= hi;
}

// A value or the problems that prevented it.
template <class T>
struct Result {
  T value{};
  Problems problems;
  bool ok() const { return problems.empty(); }
};

}  // namespace swarm
