// A worker rank (1..K-1) of an MPI evaluation: it says hello to rank 0, keeps the job specs
// rank 0 sends (a few at a time), evaluates the batches of genomes it is given on its own
// threads and sends back their results, until rank 0 says stop.
#pragma once

#include "mpi/session.h"

namespace swarm::mpi {

struct WorkerOptions {
  int threads = 0;  // evaluation threads; 0 = one per CPU this process may run on
  // > 0: the benchmark's stand-in for evaluation (`swarmmap bench --mpi --sleep-ms`): each
  // genome sleeps this long and answers zeros of a real result's size
  double sleep_per_genome_s = 0.0;
};

// Runs until rank 0 sends kStop; returns the process exit code. A message it cannot read ends
// the whole run (Session::abort) with the reason.
int serve_worker(const Session& session, const WorkerOptions& options);

}  // namespace swarm::mpi
