// Self-describing genome files: topology, activation, weight bounds, genes and weights, fitness,
// and the fully resolved job (with its hash and seed), so that a genome replays anywhere.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "swarm/evaluation.h"

namespace swarm::config {

constexpr const char* kEngineVersion = "0.1.0";

struct GenomeFile {
  Experiment job;  // the job that evolved it (sensors, swarm, mapping as evolved)
  Genome genes;
  double fitness = 0.0;
  int generation = 0;
  int index = 0;
};

// FNV-1a of the canonical resolved job document, as 16 hex digits.
std::string spec_hash(const Experiment& e);

nlohmann::json genome_to_json(const GenomeFile& g);
// allow_arena_files as for job_from_json (false for documents from the network)
Result<GenomeFile> genome_from_json(const nlohmann::json& j, bool allow_arena_files = true);
Result<GenomeFile> load_genome(const std::string& path);

}  // namespace swarm::config
