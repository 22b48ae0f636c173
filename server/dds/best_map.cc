#include "dds/best_map.h"

#include "jobs/results.h"

namespace swarm::dds {

bool publish_best_map(Publisher& publisher, const std::string& job_id, const Experiment& e,
                      const GenerationStats& s, int64_t generation_end_ns) {
  MapSample m;
  m.job_id = job_id;
  m.generation = s.generation;
  m.genome_index = s.best_index;
  const OccupancyGrid grid =
      jobs::best_genome_map(e, s.best_genome, s.generation, s.best_index, &m.metrics);
  m.grid = &grid;
  m.generation_end_ns = generation_end_ns;
  return publisher.publish(m);
}

}  // namespace swarm::dds
