// Publishing a generation's best map: what swarmmapd and `swarmmap evolve --dds` both do after
// every generation.
#pragma once

#include <cstdint>
#include <string>

#include "dds/publisher.h"
#include "swarm/evolution.h"

namespace swarm::dds {

// Runs the best genome's first trial again for its map and publishes it; false on a failed write.
bool publish_best_map(Publisher& publisher, const std::string& job_id, const Experiment& e,
                      const GenerationStats& stats, int64_t generation_end_ns);

}  // namespace swarm::dds
