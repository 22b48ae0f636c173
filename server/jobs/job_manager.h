// Runs evolution jobs from a FIFO queue, persisting every generation with its checkpoint, and
// recovers after a restart: jobs that were running resume from their last committed generation
// and end with exactly the history an uninterrupted run (or `swarmmap evolve`) produces.
#pragma once

#include <atomic>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "jobs/event_hub.h"
#include "jobs/listeners.h"
#include "store/store.h"
#include "swarm/evaluation.h"

namespace swarm::jobs {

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
  // Why a running job is waiting for the storage (a write failed: disk or quota full, I/O
  // error), or "" when it is not. It retries every second and goes on when a write succeeds,
  // with nothing lost: the generation waiting to be committed is held in memory.
  std::string waiting_for_storage(const std::string& id);
  int64_t generations_committed() const { return generations_committed_.load(); }

 private:
  struct Runner {
    std::thread thread;
    std::unique_ptr<Evaluator> evaluator;
    std::atomic<bool> interrupt{false};
    std::string job_id;   // guarded by mu_
    std::string waiting;  // guarded by mu_: why it waits for the storage, "" = it does not
  };
  // Runs a store write for the runner's job; while the storage cannot take it, waits and
  // retries. False when the runner was told to stop while waiting (the write did not happen).
  template <class F>
  bool write_or_wait(Runner& runner, F&& write);
  class CommitSink;
  void run(Runner& runner);
  void run_job(Runner& runner, const std::string& id);
  Runner* runner_of(const std::string& id);
  void tell_state(const std::string& id);

  store::Store& store_;
  EventHub& hub_;
  JobManagerOptions options_;
  std::mutex mu_;
  std::condition_variable wake_;
  std::deque<std::string> queue_;
  std::vector<std::unique_ptr<Runner>> runners_;
  bool stopping_ = false;
  bool started_ = false;
  std::atomic<int64_t> generations_committed_{0};
  std::vector<JobListener*> listeners_;
};

}  // namespace swarm::jobs
