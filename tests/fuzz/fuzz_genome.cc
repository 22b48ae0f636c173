// Fuzz target: genome files (config/genome_json): answered, never a crash; an accepted genome
// round-trips.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "config/genome_json.h"
#include "config/json_reader.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  nlohmann::json j;
  swarm::Problems problems;
  if (!swarm::config::parse_document(text, j, problems)) return 0;
  auto g = swarm::config::genome_from_json(j, false);
  if (!g.ok()) {
    if (g.problems.empty()) swarm::fuzz::violated("a refusal names a problem", std::string(text));
    return 0;
  }
  swarm::fuzz::check_round_trip(
      g.value, [](const auto& v) { return swarm::config::genome_to_json(v); },
      [](const nlohmann::json& j) { return swarm::config::genome_from_json(j, false); });
  return 0;
}
