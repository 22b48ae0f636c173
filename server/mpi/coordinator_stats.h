// What rank 0's MPI coordinator counts (apart from it so that code built without MPI can
// carry the figures).
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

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

// The counters as Prometheus families (swarmmapd's GET /metrics under --evaluator mpi).
inline std::string prometheus_text(const CoordinatorStats& s) {
  char text[2048];
  std::snprintf(
      text, sizeof text,
      "# HELP swarmmap_mpi_workers Worker ranks evaluating for this server.\n"
      "# TYPE swarmmap_mpi_workers gauge\nswarmmap_mpi_workers %d\n"
      "# HELP swarmmap_mpi_worker_threads Evaluation threads of the worker ranks.\n"
      "# TYPE swarmmap_mpi_worker_threads gauge\nswarmmap_mpi_worker_threads %d\n"
      "# HELP swarmmap_mpi_batches_total Batches of genomes answered.\n"
      "# TYPE swarmmap_mpi_batches_total counter\nswarmmap_mpi_batches_total %llu\n"
      "# HELP swarmmap_mpi_genomes_total Genomes evaluated by the workers.\n"
      "# TYPE swarmmap_mpi_genomes_total counter\nswarmmap_mpi_genomes_total %llu\n"
      "# HELP swarmmap_mpi_specs_sent_total Job specs sent (once per job and worker).\n"
      "# TYPE swarmmap_mpi_specs_sent_total counter\nswarmmap_mpi_specs_sent_total %llu\n"
      "# HELP swarmmap_mpi_bytes_total Bytes rank 0 sent and received.\n"
      "# TYPE swarmmap_mpi_bytes_total counter\n"
      "swarmmap_mpi_bytes_total{direction=\"sent\"} %llu\n"
      "swarmmap_mpi_bytes_total{direction=\"received\"} %llu\n"
      "# HELP swarmmap_mpi_worker_busy_seconds_total Evaluation time the workers reported.\n"
      "# TYPE swarmmap_mpi_worker_busy_seconds_total counter\n"
      "swarmmap_mpi_worker_busy_seconds_total %.6f\n"
      "# HELP swarmmap_mpi_coordinator_cpu_seconds_total CPU time of rank 0's MPI thread.\n"
      "# TYPE swarmmap_mpi_coordinator_cpu_seconds_total counter\n"
      "swarmmap_mpi_coordinator_cpu_seconds_total %.6f\n",
      s.workers, s.worker_threads, static_cast<unsigned long long>(s.batches),
      static_cast<unsigned long long>(s.genomes), static_cast<unsigned long long>(s.specs_sent),
      static_cast<unsigned long long>(s.bytes_sent),
      static_cast<unsigned long long>(s.bytes_received), s.busy_s, s.thread_cpu_s);
  return text;
}

}  // namespace swarm::mpi
