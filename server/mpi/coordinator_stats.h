// What rank 0's MPI coordinator counts (apart from it so that code built without MPI can
// carry the figures).
#pragma once

#include <cstdint>

namespace swarm::mpi {

// Counters since the coordinator started.
struct CoordinatorStats {
  int workers = 0;
  int worker_threads = 0;  // in all
  uint64_t batches = 0;
  uint64_t genomes = 0;         // evaluated and answered
  uint64_t specs_sent = 0;      // job specs sent (once per job and worker)
  uint64_t bytes_sent = 0;      // specs and batches
  uint64_t bytes_received = 0;  // results
  double busy_s = 0.0;          // evaluation time the workers reported, summed over genomes
  double thread_cpu_s = 0.0;    // the coordinator thread's own CPU time
};

}  // namespace swarm::mpi
