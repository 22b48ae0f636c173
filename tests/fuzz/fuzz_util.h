// What every fuzz target shares: a failed property stops the run with a message (libFuzzer then
// saves the input as a crash).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

namespace swarm::fuzz {

[[noreturn]] inline void violated(const char* property, const std::string& detail) {
  std::fprintf(stderr, "property violated: %s\n%s\n", property, detail.substr(0, 2000).c_str());
  std::abort();
}

// An accepted document, written back (`write`: value -> JSON), is read back (`read`: JSON ->
// Result) to the same document.
template <class Value, class Write, class Read>
void check_round_trip(const Value& value, Write write, Read read) {
  const nlohmann::json written = write(value);
  auto again = read(written);
  if (!again.ok()) violated("a written document is read back", written.dump());
  if (write(again.value) != written) violated("read back, it is the same document", written.dump());
}

}  // namespace swarm::fuzz
