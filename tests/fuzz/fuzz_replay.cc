// Fuzz target: replay requests (config/replay_json), as POST /v1/replays reads them: answered,
// never a crash; an accepted request round-trips.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "config/json_reader.h"
#include "config/replay_json.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  nlohmann::json j;
  swarm::Problems problems;
  if (!swarm::config::parse_document(text, j, problems)) return 0;
  auto q = swarm::config::replay_request_from_json(j);
  if (!q.ok()) {
    if (q.problems.empty()) swarm::fuzz::violated("a refusal names a problem", std::string(text));
    return 0;
  }
  (void)swarm::config::validate_replay(q.value);
  swarm::fuzz::check_round_trip(
      q.value, [](const auto& r) { return swarm::config::replay_request_to_json(r); },
      [](const nlohmann::json& j) { return swarm::config::replay_request_from_json(j); });
  return 0;
}
