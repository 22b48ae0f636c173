// What a finished generation or replay run is worth, as JSON: shared by `swarmmap evolve`,
// `swarmmap replay` and `swarmmapd`, so that files and API answers say the same thing.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>

#include "swarm/evaluation.h"
#include "swarm/occupancy_grid.h"

namespace swarm::jobs {

// A genome's evaluation: fitness, failures, per-trial map quality and their means.
nlohmann::json genome_metrics_json(const GenomeResult& r);

// The map of a generation's best genome: its first trial run again (trials are seeded from
// identities, so this is the very trial the GA scored). `metrics` (if given) gets its metrics.
OccupancyGrid best_genome_map(const Experiment& e, const Genome& genes, int generation, int index,
                              MapMetrics* metrics = nullptr);

// The same trial with every robot's path recorded (for map pictures).
struct BestTrial {
  OccupancyGrid grid;
  MapMetrics metrics;
  std::vector<std::vector<Pose2>> paths;  // per robot: its pose after each step
};
BestTrial best_genome_trial(const Experiment& e, const Genome& genes, int generation, int index);

// One replay run: the metrics of a trial on `seed` (fitness, failure, coverage, precision,
// recall, connectivity, path lengths).
nlohmann::json replay_run_json(int64_t seed, const TrialResult& r);
// Means of replay_run_json() documents' numeric metrics.
nlohmann::json replay_mean_json(const nlohmann::json& runs);

}  // namespace swarm::jobs
