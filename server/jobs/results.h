// What a finished generation or replay run is worth, as JSON: shared by `swarmmap evolve`,
// `swarmmap replay` and `swarmmapd`, so that files and API answers say the same thing.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "swarm/evaluation.h"
#include "swarm/evolution.h"
#include "swarm/mapping.h"

namespace swarm::jobs {

// A genome's evaluation: fitness, failures, per-trial map quality and their means.
nlohmann::json genome_metrics_json(const GenomeResult& r);

// A time that may not have been reached (T50, T90: negative when not): the seconds, or null.
inline nlohmann::json time_or_null(double t_s) {
  return t_s >= 0.0 ? nlohmann::json(t_s) : nlohmann::json();
}

// A validated generation's candidates: [{"index" (-1: the centroid), "fitness" (null for the
// centroid), "score", "connected_fraction", "eligible"}, ...], the generation's best first.
nlohmann::json validation_candidates_json(const ValidationResult& v);

// What a validation champion's genome file says of how it was chosen: {"chosen", "validation":
// {"suite", "generation", "candidate" ("centroid" for -1), "score", "connected_fraction",
// "eligible"}} (the API's genomes/champion and evolve's champion_genome.json).
nlohmann::json champion_provenance(const ValidationSpec& v, int generation, int candidate,
                                   double score, double connected, bool eligible);

// MAP-Elites: a generation's archive figures in its metrics ({"filled", "filled_share",
// "qd_score", "changed"}), and read back from a stored generation's metrics (nullopt for a job
// that is not map_elites).
nlohmann::json archive_metrics_json(const ArchiveStats& a);
struct ArchiveFigures {
  double qd_score = 0.0, filled_share = 0.0;
};
std::optional<ArchiveFigures> archive_figures(const std::string& metrics_json);

// A generation's Pareto front (NSGA-II): per genome its index, coverage, connected fraction and
// fitness (not its genes: a front is recorded every generation).
nlohmann::json front_json(const std::vector<FrontPoint>& front);

// One replay run: the metrics of a trial on `seed` (fitness, failure, coverage, precision,
// recall, connectivity, path lengths).
nlohmann::json replay_run_json(int64_t seed, const TrialResult& r);
// Means of replay_run_json() documents' numeric metrics.
nlohmann::json replay_mean_json(const nlohmann::json& runs);

}  // namespace swarm::jobs
