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
  const nlohmann::json written = swarm::config::arena_to_json(arena.value);
  auto again = swarm::config::arena_from_json(written);
  if (!again.ok()) swarm::fuzz::violated("a written arena is read back", written.dump());
  if (swarm::config::arena_to_json(again.value) != written)
    swarm::fuzz::violated("read back, it is the same arena", written.dump());
  return 0;
}
