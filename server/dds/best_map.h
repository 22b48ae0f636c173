// Publishing a generation's best map: what swarmmapd and `swarmmap evolve --dds` both do after
// every generation. It reads the generation's recorded trial; it never simulates.
#pragma once

#include <string>

#include "dds/publisher.h"
#include "swarm/generation_result.h"

namespace swarm::dds {

// Publishes the recorded map of the generation's best genome; false on a failed write.
bool publish_best_map(Publisher& publisher, const std::string& job_id,
                      const GenerationResult& result);

}  // namespace swarm::dds
