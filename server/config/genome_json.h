// Self-describing genome files: topology, activation, weight bounds, genes and weights, fitness,
// and the fully resolved job (with its hash and seed), so that a genome replays anywhere.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config/arena_json.h"
#include "config/json_reader.h"

#include "swarm/evaluation.h"

namespace swarm::config {

constexpr const char* kEngineVersion = "0.1.0";
constexpr const char* kGenomeFormat = "swarmmap.genome";

class Reader;

// `key` of r: exactly weight_count(network) genes, each a number in [0, 1], into `out`; false,
// with a problem for each that is not, otherwise. What a genome file holds, and a resolved
// spec's evolution.initial_genome.
bool read_genes(Reader& r, const char* key, const NetworkShape& network, Genome& out);

struct GenomeFile {
  Experiment job;  // the job that evolved it (sensors, swarm, mapping as evolved)
  Genome genes;
  double fitness = 0.0;
  int generation = 0;
  int index = 0;
  // how it was made, for shipped genomes (the command, the generations run, the time taken, a
  // note); kept as given, an object of at most a few keys
  nlohmann::json provenance;
};

// FNV-1a of the canonical resolved job document, as 16 hex digits.
std::string spec_hash(const Experiment& e);

nlohmann::json genome_to_json(const GenomeFile& g);
// allow_arena_files as for job_from_json (false for documents from the network)
Result<GenomeFile> genome_from_json(const nlohmann::json& j, bool allow_arena_files = true);
// The file's JSON Schema, made from its field table (docs/schemas/genome.json).
Schema genome_schema();
std::string genome_fields_markdown();  // (its docs' field table)
// A path to a genome file, or the name of a shipped genome (configs/genomes).
Result<GenomeFile> load_genome(const std::string& path_or_name);

// The genomes shipped in configs/genomes, embedded at build time.
const std::vector<EmbeddedFile>& builtin_genome_files();
std::vector<std::string> builtin_genome_names();
// A shipped genome by name only (what requests and job files may name); `otherwise` ends the
// message for an unknown name (load_genome's: "; or give a path to a .json file").
Result<GenomeFile> load_builtin_genome(const std::string& name, const char* otherwise = "");

}  // namespace swarm::config
