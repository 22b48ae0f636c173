// Runs evolution jobs from a FIFO queue, persisting every generation with its checkpoint, and
// recovers after a restart: jobs that were running resume from their last committed generation
// and end with exactly the history an uninterrupted run (or `swarmmap evolve`) produces.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "service/event_hub.h"
#include "service/listeners.h"
#include "service/work_queue.h"
#include "store/store.h"
#include "swarm/evaluation.h"

namespace swarm::service {

// Makes a running job's evaluator: `threads` is its share of the workers, and while *cancel is
// true its evaluate() throws EvaluationCancelled.
using EvaluatorFactory =
    std::function<std::unique_ptr<Evaluator>(int threads, const std::atomic<bool>* cancel)>;

struct JobManagerOptions {
  int workers = 0;                 // evaluation threads in all; 0 = one per hardware thread
  int max_running_jobs = 1;        // jobs evolving at once (the workers are split between them)
  int max_queued_jobs = 100;       // jobs not ended beyond this: submissions refused (HTTP 429)
  int log_every_generations = 10;  // a log line every N generations (and the last); 0 = none
  EvaluatorFactory evaluator;      // empty: a thread pool of `threads` threads (all in-process)
  // each generation's recorded trial also stored as an MCAP file (its recording.mcap download)
  bool record_mcap = true;
  int record_every_generations = 1;  // (generations 0, k, 2k, ... and the last)
};

// The outcome of an API action on a job.
enum class ActionResult { kOk, kNotFound, kIllegal, kQueueFull };

class JobManager {
 public:
  JobManager(store::Store& store, EventHub& hub, JobManagerOptions options);
  ~JobManager();  // stop()
  JobManager(const JobManager&) = delete;
  JobManager& operator=(const JobManager&) = delete;

  // Before start(): another party to tell of state changes and generations.
  void add_listener(JobListener* listener) { listeners_.push_back(listener); }
  // Re-queues the jobs the store says were running or queued, then starts the runners.
  void start();
  // Interrupts running jobs after the genomes being evaluated (their last committed generation
  // stays their checkpoint and they stay RUNNING, to resume at the next start), joins threads.
  void stop();

  // A new job from a validated experiment, stored once as its resolved spec document
  // (config::job_to_json). With a request id that was already used, returns that job instead
  // (idempotent retry; `created` false).
  ActionResult submit(const Experiment& e, const std::string& request_id, store::JobRecord& out,
                      bool& created);
  ActionResult act(const std::string& id, store::JobAction action, store::JobRecord& out);
  ActionResult remove(const std::string& id);

  // 1-based position in the queue (0 when not queued).
  int queue_position(const std::string& id);
  int running_jobs();
  int max_running_jobs() const { return options_.max_running_jobs; }
  // Why a running job is waiting for the storage (a write failed: disk or quota full, I/O
  // error), or "" when it is not. It retries every second and goes on when a write succeeds,
  // with nothing lost: the generation waiting to be committed is held in memory.
  std::string waiting_for_storage(const std::string& id);
  int64_t generations_committed() const { return generations_committed_.load(); }

 private:
  using Slot = WorkQueue::Slot;
  class CommitSink;
  void run_job(Slot& slot, const std::string& id);
  void tell_state(const std::string& id);

  store::Store& store_;
  EventHub& hub_;
  JobManagerOptions options_;
  WorkQueue queue_;  // one slot per running job; its mutex orders actions and runs
  std::vector<std::unique_ptr<Evaluator>> evaluators_;  // per slot
  std::atomic<int64_t> generations_committed_{0};
  std::vector<JobListener*> listeners_;
};

}  // namespace swarm::service
