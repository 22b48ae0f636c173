// Fuzz target: job specs (config/job_json). Any input is answered (a spec or problems, never a
// crash); a spec it accepts, written back, is read back to the same spec.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "config/job_json.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto job = swarm::config::parse_job(text, false);  // (never a file: names only)
  if (!job.ok()) {
    if (job.problems.empty()) swarm::fuzz::violated("a refusal names a problem", std::string(text));
    return 0;
  }
  swarm::fuzz::check_round_trip(
      job.value, [](const auto& e) { return swarm::config::job_to_json(e); },
      [](const nlohmann::json& j) { return swarm::config::job_from_json(j, false); });
  return 0;
}
