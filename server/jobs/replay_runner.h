// Runs replay requests (a controller on seeds x arenas) one after another on a thread of its
// own, next to the evolution jobs. Requests are stored resolved, so one that was queued or
// running when the server stopped runs again from scratch at the next start, with the same
// result.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "config/replay_json.h"
#include "jobs/event_hub.h"
#include "jobs/listeners.h"
#include "store/store.h"

namespace swarm::jobs {

// Runs a resolved request to its result: a summary document (per run (arena x seed) the
// metrics; per arena the means, the generalisation matrix; the overall mean) and per run its map
// in the ROS convention and, if asked, its trajectories, encoded as stored
// (store/replay_run_codec.h): a run's map is never held as a JSON value. `stop` is checked
// between runs (nullptr: never); `listener` hears of every step, as replay `replay_id`.
struct ReplayOutput {
  nlohmann::json summary;
  std::vector<store::ReplayRunBlobs> runs;
};
ReplayOutput run_replay(const config::ReplayRequest& request,
                        const std::atomic<bool>* stop = nullptr, ReplayListener* listener = nullptr,
                        const std::string& replay_id = "");

enum class ReplayActionResult { kOk, kNotFound, kIllegal };

class ReplayRunner {
 public:
  ReplayRunner(store::Store& store, EventHub& hub, int max_queued);
  ~ReplayRunner();  // stop()
  void start();     // re-queues stored QUEUED and RUNNING replays, starts the thread
  void stop();
  // Before start(): who hears of every step of every replay.
  void set_listener(ReplayListener* listener) { listener_ = listener; }
  // Stores a resolved request and queues it; false when the queue is full.
  bool submit(const config::ReplayRequest& request, store::ReplayRecord& out);
  int64_t completed() const { return completed_.load(); }
  // A queued replay is CANCELLED at once; a running one stops between its runs and is
  // CANCELLED; an ended one cannot be (kIllegal).
  ReplayActionResult cancel(const std::string& id, store::ReplayRecord& out);
  // Removes an ended or queued replay and its result; a running one cannot be (kIllegal).
  ReplayActionResult remove(const std::string& id);

 private:
  void run();

  store::Store& store_;
  EventHub& hub_;
  int max_queued_;
  std::mutex mu_;
  std::condition_variable wake_;
  std::deque<std::string> queue_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> interrupt_{false};  // the running replay stops: stop_ or its cancel
  std::string running_;                 // guarded by mu_: the replay being run, "" = none
  bool running_cancelled_ = false;      // guarded by mu_
  bool started_ = false;
  std::thread thread_;
  std::atomic<int64_t> completed_{0};
  ReplayListener* listener_ = nullptr;
};

}  // namespace swarm::jobs
