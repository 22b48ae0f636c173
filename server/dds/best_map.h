// Publishing a generation's best map: what swarmmapd and `swarmmap evolve --dds` both do after
// every generation. It reads the generation's recorded trial; it never simulates.
#pragma once

#include <cstdint>
#include <string>

#include "dds/publisher.h"
#include "swarm/evolution.h"

namespace swarm::dds {

// Publishes a recorded trial's map (generation_end_ns 0 when unknown); false on a failed write.
bool publish_recorded_map(Publisher& publisher, const std::string& job_id, const TrialRecord& t,
                          int64_t generation_end_ns);
// Publishes the recorded map of the generation's best genome; false on a failed write.
bool publish_best_map(Publisher& publisher, const std::string& job_id,
                      const GenerationResult& result);

}  // namespace swarm::dds
