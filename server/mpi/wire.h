// The MPI evaluator's messages as bytes (no MPI here, so that the format is tested without it).
// Rank 0 sends a worker each job's spec once (kSpec), then batches of genomes that name the spec
// (kBatch); the worker answers each batch with its results, indexed (kResults). Doubles travel
// as their 8 bytes, so a result is the worker's to the bit.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "swarm/evaluation.h"

namespace swarm::mpi {

// Message tags (MPI_COMM_WORLD). A worker handles what rank 0 sends in the order it was sent.
enum Tag : int {
  kHello = 1,    // worker -> 0 at start: its threads and host
  kSpec = 2,     // 0 -> worker: a job spec (JSON) under an id
  kBatch = 3,    // 0 -> worker: genomes to evaluate for a spec id and a generation
  kResults = 4,  // worker -> 0: the batch's results
  kStop = 5,     // 0 -> worker: end; worker -> 0: its last message, the reply
};

struct Hello {
  int threads = 0;
  std::string host;
};

struct SpecMessage {
  uint64_t spec_id = 0;
  uint64_t forget_id = 0;  // a spec the worker may drop (it holds a few), 0 = none
  std::string spec_json;
};

struct BatchMessage {
  uint64_t batch_id = 0;
  uint64_t spec_id = 0;
  int generation = 0;
  std::vector<int> indices;  // each genome's index in its generation (its identity)
  std::vector<Genome> genomes;
};

struct ResultsMessage {
  uint64_t batch_id = 0;
  std::vector<int> indices;
  std::vector<GenomeResult> results;
  std::vector<double> eval_s;  // each genome's evaluation time on the worker (for the figures)
};

std::string encode(const Hello& m);
std::string encode(const SpecMessage& m);
std::string encode(const BatchMessage& m);
std::string encode(const ResultsMessage& m);
// nullopt on anything malformed (truncated, trailing bytes, counts beyond the engine's limits)
std::optional<Hello> decode_hello(const std::string& bytes);
std::optional<SpecMessage> decode_spec(const std::string& bytes);
std::optional<BatchMessage> decode_batch(const std::string& bytes);
std::optional<ResultsMessage> decode_results(const std::string& bytes);

}  // namespace swarm::mpi
