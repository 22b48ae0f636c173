// What every fuzz target shares: a failed property stops the run with a message (libFuzzer then
// saves the input as a crash).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

namespace swarm::fuzz {

[[noreturn]] inline void violated(const char* property, const std::string& detail) {
  std::fprintf(stderr, "property violated: %s\n%s\n", property, detail.substr(0, 2000).c_str());
  std::abort();
}

}  // namespace swarm::fuzz
