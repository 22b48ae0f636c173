// Rank 0's side of MPI evaluation: one thread that alone talks MPI, hands the generations it is
// asked to evaluate to the worker ranks in batches, and collects their results. Any number of
// evaluators (one per running job) share it.
//
// Scheduling: a worker with T threads holds at most T + cap genomes sent and not answered
// (cap = T genomes, or the --mpi-batch size): one for each thread and a batch queued behind
// them, so that its threads never wait for a round trip. A batch is at most the worker's share
// of half of what is left (guided), so batches shrink near a generation's end and a slow node
// does not hold the generation back. Which worker evaluated what never changes a result: a
// genome's result depends only on (spec, genes, generation, index).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "mpi/coordinator_stats.h"
#include "mpi/session.h"
#include "swarm/evaluation.h"

namespace swarm::mpi {

struct CoordinatorOptions {
  int max_batch = 0;  // genomes per batch at most; 0 = each worker's thread count
};

class Coordinator {
 public:
  // On rank 0 of a run with at least one worker: waits for every worker's hello, then starts
  // the thread. Throws std::runtime_error otherwise.
  Coordinator(Session& session, CoordinatorOptions options);
  ~Coordinator();  // tells every worker to stop and waits for their replies
  Coordinator(const Coordinator&) = delete;
  Coordinator& operator=(const Coordinator&) = delete;

  // A generation's genomes, evaluated by the workers; results in genome order. While *cancel
  // is true (checked at every poll, at most 10 ms apart) it hands out nothing more and throws
  // jobs::EvaluationCancelled at once: the workers finish the batch they hold and their results
  // are dropped.
  std::vector<GenomeResult> evaluate(const ExperimentModel& m, int generation,
                                     const std::vector<Genome>& genomes,
                                     const std::atomic<bool>* cancel);
  CoordinatorStats stats() const;
  const std::vector<std::string>& worker_hosts() const { return hosts_; }

 private:
  struct Request;
  struct Worker {
    int rank = 0;
    int threads = 1;
    int outstanding = 0;         // genomes sent and not answered
    std::deque<uint64_t> specs;  // the spec ids it holds, most recently used first
  };
  struct InFlight {
    std::shared_ptr<Request> request;
    size_t worker = 0;
    size_t first = 0;  // the batch is genomes first..first+count-1 of its request
    size_t count = 0;
  };
  void loop();
  bool receive();
  bool dispatch();
  bool drop_cancelled();
  uint64_t spec_id(const std::string& spec_json);
  void send_spec_if_needed(Worker& w, uint64_t id);

  Session& session_;
  CoordinatorOptions options_;
  std::vector<Worker> workers_;
  std::vector<std::string> hosts_;
  int total_threads_ = 0;
  Outbox out_;       // (the thread's)
  PollPause pause_;  // (the thread's)

  mutable std::mutex mu_;
  std::condition_variable wake_;  // a request came or stop
  std::condition_variable done_;  // a request finished or was cancelled
  bool stop_ = false;
  std::deque<std::shared_ptr<Request>> requests_;  // waiting for their genomes
  std::map<uint64_t, InFlight> in_flight_;         // by batch id
  uint64_t next_batch_ = 1;
  size_t next_worker_ = 0;  // where the round robin starts
  // spec texts sent so far, by id (ids are never reused); the oldest are forgotten
  std::map<std::string, uint64_t> spec_ids_;
  std::map<uint64_t, std::string> specs_;
  uint64_t next_spec_ = 1;
  CoordinatorStats stats_;
  std::thread thread_;
};

}  // namespace swarm::mpi
