// `--evaluator threads|mpi` for the commands that evolve (swarmmap evolve, swarmmapd, bench):
// under mpirun every rank runs the same command line; rank 0 goes on with the command and
// evaluates through the workers, ranks 1..K-1 serve as workers and end with it. Builds without
// MPI accept `--evaluator threads` only.
#pragma once

#include <atomic>
#include <memory>
#include <string>

#include "app/args.h"
#include "mpi/coordinator_stats.h"
#include "swarm/evaluation.h"

namespace swarm::app {

// The option names this adds to a command's Args.
inline const std::vector<std::string> kEvaluatorOptions = {"evaluator", "mpi-batch"};

// True when this binary was built with the MPI evaluator.
bool mpi_built();

class MpiRun {
 public:
  // Reads --evaluator (threads by default) and --mpi-batch N (genomes per batch at most;
  // default: a worker's thread count); with mpi, starts MPI. Throws UsageError naming the
  // option (mpi in a build without it, or run without worker ranks).
  explicit MpiRun(const Args& args);
  ~MpiRun();  // rank 0: stops the workers; then MPI_Finalize
  MpiRun(const MpiRun&) = delete;
  MpiRun& operator=(const MpiRun&) = delete;

  bool mpi() const { return mpi_; }
  // A worker rank: call serve() and end the command with its result.
  bool worker() const;
  // worker_threads: evaluation threads per worker (0 = its cores); sleep_per_genome_s > 0:
  // the benchmark's sleeping stand-in for evaluation
  int serve(int worker_threads, double sleep_per_genome_s = 0.0);
  // Rank 0, after the workers said hello (the first call waits for them): an evaluator for one
  // job; while *cancel is true it throws jobs::EvaluationCancelled.
  std::unique_ptr<Evaluator> evaluator(const std::atomic<bool>* cancel);
  // "3 workers, 6 threads (host-a, host-b)" (rank 0, after evaluator())
  std::string describe() const;
  mpi::CoordinatorStats stats() const;

 private:
  struct Impl;
  bool mpi_ = false;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarm::app
