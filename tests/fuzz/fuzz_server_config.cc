// Fuzz target: server configs (config/server_json): answered, never a crash.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "config/server_json.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto c = swarm::config::parse_server_config(text);
  if (!c.ok() && c.problems.empty())
    swarm::fuzz::violated("a refusal names a problem", std::string(text));
  if (c.ok() && (c.value.limits.max_event_streams > c.value.limits.http_threads - 8))
    swarm::fuzz::violated("an accepted config leaves threads for requests", std::string(text));
  return 0;
}
