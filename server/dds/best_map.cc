#include "dds/best_map.h"

namespace swarm::dds {

bool publish_best_map(Publisher& publisher, const std::string& job_id,
                      const GenerationResult& result) {
  const TrialRecord& t = result.best_trial;
  MapSample m;
  m.job_id = job_id;
  m.generation = t.generation;
  m.genome_index = t.genome_index;
  m.metrics = t.result.map;
  m.grid = &t.grid;
  m.generation_end_ns = result.end_unix_ns;
  return publisher.publish(m);
}

}  // namespace swarm::dds
