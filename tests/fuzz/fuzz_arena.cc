// Fuzz target: arena files (config/arena_json): answered, never a crash; an accepted arena
// round-trips.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "config/arena_json.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto arena = swarm::config::parse_arena(text);
  if (!arena.ok()) {
    if (arena.problems.empty())
      swarm::fuzz::violated("a refusal names a problem", std::string(text));
    return 0;
  }
  swarm::fuzz::check_round_trip(
      arena.value, [](const auto& a) { return swarm::config::arena_to_json(a); },
      [](const nlohmann::json& j) { return swarm::config::arena_from_json(j); });
  return 0;
}
