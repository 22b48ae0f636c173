// What rank 0's MPI coordinator counts (apart from it so that code built without MPI can
// carry the figures).
#pragma once

#include <cstdint>

#include "metrics/registry.h"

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

// The counters as metric families (swarmmapd's GET /metrics under --evaluator mpi).
inline void collect(const CoordinatorStats& s, metrics::Writer& out) {
  out.gauge("swarmmap_mpi_workers", "Worker ranks evaluating for this server.", s.workers);
  out.gauge("swarmmap_mpi_worker_threads", "Evaluation threads of the worker ranks.",
            s.worker_threads);
  out.counter("swarmmap_mpi_batches_total", "Batches of genomes answered.",
              static_cast<double>(s.batches));
  out.counter("swarmmap_mpi_genomes_total", "Genomes evaluated by the workers.",
              static_cast<double>(s.genomes));
  out.counter("swarmmap_mpi_specs_sent_total", "Job specs sent (once per job and worker).",
              static_cast<double>(s.specs_sent));
  out.family("swarmmap_mpi_bytes_total", "Bytes rank 0 sent and received.", metrics::Type::kCounter)
      .sample(static_cast<double>(s.bytes_sent), {{"direction", "sent"}})
      .sample(static_cast<double>(s.bytes_received), {{"direction", "received"}});
  out.counter("swarmmap_mpi_worker_busy_seconds_total", "Evaluation time the workers reported.",
              s.busy_s);
  out.counter("swarmmap_mpi_coordinator_cpu_seconds_total", "CPU time of rank 0's MPI thread.",
              s.thread_cpu_s);
}

}  // namespace swarm::mpi
