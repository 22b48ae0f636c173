// Helpers for tests that check validation problems.
#pragma once

#include <string>

#include "swarm/base.h"

namespace swarm::testing {

// True when some problem has exactly this path and a message containing `words`.
inline bool has_problem(const Problems& p, const std::string& path, const std::string& words = "") {
  for (const auto& q : p)
    if (q.path == path && q.message.find(words) != std::string::npos) return true;
  return false;
}

// All problems, one per line (for failure messages).
inline std::string all_problems(const Problems& p) {
  std::string s;
  for (const auto& q : p) s += to_string(q) + "\n";
  return s;
}

}  // namespace swarm::testing
