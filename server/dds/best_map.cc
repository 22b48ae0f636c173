#include "dds/best_map.h"

namespace swarm::dds {

bool publish_recorded_map(Publisher& publisher, const std::string& job_id, const TrialRecord& t,
                          int64_t generation_end_ns) {
  MapSample m;
  m.job_id = job_id;
  m.generation = t.generation;
  m.genome_index = t.genome_index;
  m.metrics = t.result.map;
  m.grid = &t.grid;
  m.generation_end_ns = generation_end_ns;
  return publisher.publish(m);
}

bool publish_best_map(Publisher& publisher, const std::string& job_id,
                      const GenerationResult& result) {
  return publish_recorded_map(publisher, job_id, result.best_trial, result.end_unix_ns);
}

}  // namespace swarm::dds
